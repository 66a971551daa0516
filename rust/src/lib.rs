//! gapath_rs: genetic-algorithm path planning for mobile robots in 2D workspaces with obstacles.
//!
//! The paper's planner mirrors `gapath_rs.reference` module for module; none of them knows about Python
//! (the PyO3 bindings live in `bindings`, compiled only with the `python` feature).
#![warn(clippy::too_many_lines)]
pub mod arc;
pub mod blocking;
pub mod broad_phase;
pub mod clearance;
pub mod config;
pub mod contact;
pub mod corner_edges;
pub mod distance;
pub mod dominance;
pub mod driving;
pub mod edge_grid;
pub mod environment;
pub mod exact_paths;
pub mod fillet;
pub mod fitness;
pub mod footprint;
pub mod ga;
pub mod geometry;
pub mod grid;
pub mod grid_edges;
pub mod grid_landmarks;
pub mod grid_search;
pub mod grid_table;
pub mod hypervolume;
pub mod map_paths;
pub mod memo;
pub mod metrics;
pub mod motion;
pub mod nsga2;
pub mod operators;
pub mod outcome;
pub mod par;
pub mod poses;
pub mod reversing;
pub mod rng;
pub mod roadmap;
pub mod safe_states;
pub mod schedule;
pub mod shadow;
pub mod sipp;
pub mod smoothing;
pub mod steering;
pub mod sweep;
pub mod taut;
pub mod timing;
pub mod tolerance;
pub mod visibility;

#[cfg(feature = "python")]
mod bindings;

pub use config::{Config, Method};
pub use environment::Environment;
pub use ga::{run, Problem, RunResult, Status};
pub use geometry::{Shape, P2};

/// The crate's modules import only downwards: the order is ARCHITECTURE.md's "Crate layers" line.
#[cfg(test)]
mod layers {
    use std::collections::HashMap;
    use std::path::Path;

    /// Module names in backticks on the line that starts with `prefix`.
    fn listed(text: &str, prefix: &str) -> Vec<String> {
        let line = text
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("ARCHITECTURE.md has no line starting with {prefix:?}"));
        line.split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    }

    /// The crate modules named by `crate::name` in `source`, outside comments and test modules.
    fn uses(source: &str) -> Vec<String> {
        let mut out = Vec::new();
        for line in source.lines() {
            if line.trim_start().starts_with("#[cfg(test)]") {
                break; // test code may use anything
            }
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(i) = rest.find("crate::") {
                rest = &rest[i + 7..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if rest.starts_with('{') {
                    let inner = &rest[1..rest.find('}').unwrap_or(rest.len())];
                    out.extend(
                        inner
                            .split(',')
                            .map(|s| s.trim().split("::").next().unwrap_or("").to_string()),
                    );
                } else if !name.is_empty() {
                    out.push(name);
                }
            }
        }
        out
    }

    #[test]
    fn no_module_uses_one_above_it() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let arch = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
        let order = listed(&arch, "Crate layers, lowest first:");
        let rank: HashMap<&str, usize> = order
            .iter()
            .enumerate()
            .map(|(i, m)| (m.as_str(), i))
            .collect();
        let mut found = Vec::new();
        let mut bad = Vec::new();
        for entry in std::fs::read_dir(root.join("rust/src")).unwrap() {
            let path = entry.unwrap().path();
            let Some(name) = path.file_stem().and_then(|s| s.to_str()) else {
                continue;
            };
            if path.extension().is_none_or(|e| e != "rs") || name == "lib" {
                continue;
            }
            found.push(name.to_string());
            let Some(&me) = rank.get(name) else {
                bad.push(format!("{name}: not in the layer list"));
                continue;
            };
            for used in uses(&std::fs::read_to_string(&path).unwrap()) {
                match rank.get(used.as_str()) {
                    Some(&r) if r < me => {}
                    Some(_) => bad.push(format!("{name} uses {used}, which is not below it")),
                    None if used == "Shape" || used == "Environment" => {} // re-exports
                    None => bad.push(format!("{name} uses {used}, not in the layer list")),
                }
            }
        }
        for m in &order {
            if !found.contains(m) {
                bad.push(format!("{m}: listed but no such module"));
            }
        }
        assert!(
            bad.is_empty(),
            "upward or unknown uses:\n{}",
            bad.join("\n")
        );
    }

    /// One idea per module: a module's file (its tests apart, in `<module>/tests.rs`) stays short
    /// enough to read whole.
    #[test]
    fn no_module_is_longer_than_800_lines() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("rust/src");
        let mut long = Vec::new();
        for entry in std::fs::read_dir(&root).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "rs") {
                let n = std::fs::read_to_string(&path).unwrap().lines().count();
                if n > 800 {
                    long.push(format!("{}: {n} lines", path.display()));
                }
            }
        }
        assert!(
            long.is_empty(),
            "modules over 800 lines:\n{}",
            long.join("\n")
        );
    }

    #[test]
    fn the_judge_sees_an_upward_use() {
        let src = "use crate::geometry::P2;\nfn f() { crate::ga::run(); }\n#[cfg(test)]\nuse crate::nsga2;";
        assert_eq!(uses(src), vec!["geometry".to_string(), "ga".to_string()]);
        assert_eq!(
            uses("use crate::{fitness, sweep};"),
            vec!["fitness", "sweep"]
        );
    }
}

//! A grid map's exact engine (`grid`, the GPPC rules) as the shortest paths of the workspace made
//! from that map's rectangles (`exact_paths`): a map's point-robot `Workspace` plans method ours
//! from it. Judged in `tests/test_workspace_grid.py` by the GPPC-rules judge and the engine.

use std::sync::Arc;

use crate::exact_paths::ExactPaths;
use crate::geometry::P2;
use crate::grid::{Grid, Pt};

/// Where the grid's cells lie in the workspace: cell (x, y) spans `origin + scale * [x, x+1]`
/// across, and `origin.y + scale * [y, y+1]` up, or `top - scale * [y, y+1]` with rows down
/// from `top` (a ROS map's image).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub origin: P2,
    pub scale: f64,
    /// The workspace's y of row 0's upper side when rows run down (`None`: row y is up).
    pub top: Option<f64>,
}

impl Placement {
    fn to_cells(self, p: P2) -> Pt {
        let x = (p.x - self.origin.x) / self.scale;
        match self.top {
            Some(top) => (x, (top - p.y) / self.scale),
            None => (x, (p.y - self.origin.y) / self.scale),
        }
    }

    fn to_world(self, c: Pt) -> P2 {
        let x = self.origin.x + c.0 * self.scale;
        match self.top {
            Some(top) => P2::new(x, top - c.1 * self.scale),
            None => P2::new(x, self.origin.y + c.1 * self.scale),
        }
    }
}

/// The engine of one grid, placed in a workspace.
pub struct MapPaths {
    pub grid: Arc<Grid>,
    pub placement: Placement,
}

impl ExactPaths for MapPaths {
    fn corners(&self, a: P2, b: P2, halted: &dyn Fn() -> bool) -> Option<Option<Vec<P2>>> {
        let (ca, cb) = (self.placement.to_cells(a), self.placement.to_cells(b));
        // A point the rules refuse (inside a cell, or on its own blocked double corner): the
        // roadmap's question, not the engine's.
        self.grid.check_point(ca).ok()?;
        self.grid.check_point(cb).ok()?;
        let found = self.grid.shortest(ca, cb, halted).ok()?;
        Some(found.map(|f| {
            let n = f.path.len();
            let inner = if n > 2 { &f.path[1..n - 1] } else { &[] };
            inner.iter().map(|&c| self.placement.to_world(c)).collect()
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::Environment;
    use crate::geometry::Shape;
    use crate::roadmap::roadmap_path;

    #[test]
    fn a_placed_grid_answers_the_roadmap_exactly_and_refuses_what_it_cannot_take() {
        // A 6 x 4 grid, one wall of three cells: x = 2, rows 0..3 (up from y = 10).
        let (w, h) = (6usize, 4usize);
        let mut cells = vec![false; w * h];
        for y in 0..3 {
            cells[y * w + 2] = true;
        }
        let grid = Arc::new(Grid::new(w, h, &cells).unwrap());
        let placement = Placement {
            origin: P2::new(100.0, 10.0),
            scale: 0.5,
            top: None,
        };
        let wall = Shape::rect(P2::new(101.0, 10.0), P2::new(101.5, 11.5)).unwrap();
        let env = Environment::new([100.0, 10.0, 103.0, 12.0], vec![wall], 0.0).unwrap();
        let (a, b) = (P2::new(100.25, 10.25), P2::new(102.75, 10.25));
        let offset = roadmap_path(&env, a, b).unwrap();
        assert_eq!(offset.len(), 2);
        assert!(offset.iter().all(|c| c.y > 11.5)); // its corners sit off the wall's
        let paths = MapPaths { grid, placement };
        assert!(env.set_exact(Box::new(paths)));
        let exact = roadmap_path(&env, a, b).unwrap();
        assert_eq!(exact, vec![P2::new(101.0, 11.5), P2::new(101.5, 11.5)]);
        // Inside the wall: the engine does not answer, and the roadmap finds no start there.
        let inside = P2::new(101.25, 10.75);
        assert!(env.exact().unwrap().corners(inside, b, &|| false).is_none());
    }

    #[test]
    fn rows_down_from_the_top_place_as_a_ros_image_does() {
        let p = Placement {
            origin: P2::new(-1.0, -2.0),
            scale: 0.25,
            top: Some(3.0),
        };
        assert_eq!(p.to_cells(P2::new(-0.5, 2.5)), (2.0, 2.0));
        assert_eq!(p.to_world((2.0, 2.0)), P2::new(-0.5, 2.5));
    }
}

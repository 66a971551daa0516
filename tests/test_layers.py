"""The Python package imports only downwards, lazy imports (inside functions) included: every
relative import of every module against the "Package layers" line of ARCHITECTURE.md. (The crate's
twin of this test is ``layers::no_module_uses_one_above_it`` in ``rust/src/lib.rs``.)"""

import ast
from pathlib import Path

from scenes import ROOT

PKG = ROOT / "python" / "gapath_rs"


def node_of(path: Path) -> str:
    parts = list(path.relative_to(PKG).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts) if parts else "gapath_rs"


def group(name: str) -> str:
    """The oracle's modules are one layer (they import only each other, see test_backends)."""
    if name.startswith("reference."):
        return "reference.*"
    if name.startswith("examples."):
        return "examples"
    return name


def is_module(parts) -> bool:
    p = PKG.joinpath(*parts)
    return any(
        q.exists() for q in (p.with_suffix(".py"), p.with_suffix(".pyi"), p / "__init__.py")
    ) or (p.is_dir() and p.name != "__pycache__")


def imports(path: Path, source: str) -> set:
    """The package modules a file imports, wherever the import statement is."""
    me = node_of(path)
    parts = [] if me == "gapath_rs" else me.split(".")
    base = parts if path.name == "__init__.py" else parts[:-1]
    out = set()
    for n in ast.walk(ast.parse(source)):
        if isinstance(n, ast.ImportFrom) and n.level >= 1:
            b = base[: len(base) - (n.level - 1)]
            mod = b + (n.module.split(".") if n.module else [])
            for a in n.names:
                target = mod + [a.name] if is_module(mod + [a.name]) else mod
                out.add(".".join(target) if target else "gapath_rs")
    return out


def layers():
    text = (ROOT / "ARCHITECTURE.md").read_text(encoding="utf-8")
    (line,) = [ln for ln in text.splitlines() if ln.startswith("Package layers, lowest first:")]
    return line.split("`")[1::2]


def upward(sources) -> list:
    """'a imports b' for each import of a module not below it (sources: path -> text)."""
    order = layers()
    rank = {m: i for i, m in enumerate(order)}
    bad = []
    for path, source in sources.items():
        me = group(node_of(path))
        if me not in rank:
            bad.append(f"{me}: not in the layer list")
            continue
        for t in sorted(group(x) for x in imports(path, source)):
            if t != me and rank.get(t, len(order)) >= rank[me]:
                bad.append(f"{me} imports {t}")
    return bad


def test_no_module_imports_one_above_it():
    files = {p: p.read_text(encoding="utf-8") for p in sorted(PKG.rglob("*.py"))}
    assert upward(files) == []
    listed = set(layers()) - {"_core"}  # the compiled module: no Python source
    present = {group(node_of(p)) for p in files}
    assert listed == present, (listed - present, present - listed)


def test_a_lazy_upward_import_is_seen():
    timing = PKG / "timing.py"
    source = timing.read_text(encoding="utf-8") + "\n\ndef f():\n    from .planner import plan\n"
    assert upward({timing: source}) == ["timing imports planner"]

"""Regenerate what the README and docs/*.md show: the output under every Python block that has
one, every ``$ gapath ...`` transcript (whose ``--plot docs/...`` writes its figure), and the
figures listed in FIGURES. Run from anywhere: ``python docs/make_figures.py [--check]``; with
``--check`` nothing is written and the exit status says whether everything is current (the
tests run the same comparison, block by block)."""

from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import blocks as doc

ROOT = doc.ROOT
#: Figures no transcript draws: (the figure, the command that writes it, run from the root).
FIGURES = [
    (
        "docs/depot.png",
        "gapath plan --map examples/depot.yaml --start 3.3 0.7 --goal 29.65 14.5"
        " --robot-radius 0.2 --method ours --plot docs/depot.png",
    ),
]


def _run_python(code: str) -> str:
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, env=env
    )
    if p.returncode:
        raise SystemExit(f"a block failed:\n{code}\n{p.stderr[-2000:]}")
    return p.stdout


def _run_gapath(command: str) -> str:
    args = shlex.split(command)
    assert args[0] == "gapath", command
    p = subprocess.run(
        [sys.executable, "-m", "gapath_rs", *args[1:]], cwd=ROOT, capture_output=True, text=True
    )
    if p.returncode:
        raise SystemExit(f"{command} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return p.stdout


def _experiment() -> None:
    """The paper's experiment (docs/experiment.md): its figures and tables' JSON from one run of
    ``gapath experiment`` with all three methods (a minute or two); the page's tables are the
    run's table1.md and table2.md, pasted by hand (the page comments on them)."""
    import shutil
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        _run_gapath(f"gapath experiment --methods traditional,proposed,ours --out {tmp} --quiet")
        for name in ("fig_n5.png", "fig_n8.png", "fig_n10.png"):
            shutil.copy(Path(tmp) / name, ROOT / "docs" / name)
        shutil.copy(Path(tmp) / "tables.json", ROOT / "docs" / "experiment_tables.json")
        print("docs/fig_n*.png, docs/experiment_tables.json: written; the run's tables:")
        for name in ("table1.md", "table2.md"):
            print((Path(tmp) / name).read_text(encoding="utf-8"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 if stale")
    args = ap.parse_args()
    stale = 0
    for page in doc.PAGES:
        text = page.read_text(encoding="utf-8")
        edits = []  # (start, end, new) in the page's text
        for b in doc.blocks(page):
            if b.lang == "python" and b.output is not None:
                new = _run_python(b.code)
                if doc.comparable(new) != doc.comparable(b.output):
                    edits.append((*b.output_span, new))
            elif b.lang == "text" and b.code.startswith("$ gapath "):
                command, _, shown = b.code.partition("\n")
                new = _run_gapath(command[2:])
                if doc.comparable(new) != doc.comparable(shown):
                    start = text.index(b.code)
                    edits.append((start, start + len(b.code), f"{command}\n{new}"))
        for start, end, new in sorted(edits, reverse=True):
            text = text[:start] + new + text[end:]
        if edits:
            stale += len(edits)
            print(
                f"{page.relative_to(ROOT)}: {len(edits)} output(s) {'stale' if args.check else 'rewritten'}"
            )
            if not args.check:
                page.write_text(text, encoding="utf-8")
    if not args.check:
        for figure, command in FIGURES:
            _run_gapath(command)
            print(f"{figure}: written")
        _experiment()
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    raise SystemExit(main())

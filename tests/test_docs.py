"""The README and docs/*.md as a reader meets them: every Python block run alone, in a fresh
interpreter, from a folder laid out as a checkout's root (examples/ in it), its printed output
compared with the ```text block under it; every runnable ``gapath`` line of the shell blocks run;
every ``$ gapath ...`` transcript run and compared (times by their label only). Regenerate the
outputs with ``python docs/make_figures.py``."""

import os
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import blocks as doc  # docs/ is on the test path (pyproject.toml)
import pytest
from scenes import EXAMPLES, ROOT, run_cli

# Every test here waits on the module's one pool of runs (``runs``): they stay on one worker.
pytestmark = pytest.mark.xdist_group("docs")

PY = doc.python_blocks()
SHELL = doc.shell_commands()
TRANSCRIPTS = doc.transcripts()


def workdir(tmp_path):
    """A fresh folder with the checkout's examples/ in it, as a reader's clone has."""
    (tmp_path / "examples").symlink_to(EXAMPLES.resolve())
    return tmp_path


def test_the_pages_have_what_these_tests_run():
    readme = [b for b in PY if b.page.name == "README.md"]
    assert len(readme) >= 6 and sum(b.output is not None for b in readme) >= 5
    assert len(SHELL) >= 10 and TRANSCRIPTS
    assert len((ROOT / "README.md").read_text(encoding="utf-8").splitlines()) <= 400


def test_a_block_with_wrong_output_is_caught():
    """The comparison is not vacuous: a changed digit in an output fails it."""
    b = next(b for b in PY if b.output)
    wrong = b.output.replace(b.output.strip()[0], "X", 1)
    assert doc.comparable(wrong) != doc.comparable(b.output)


def _run_python(block, cwd):
    return subprocess.run(
        [sys.executable, "-c", block.code],
        cwd=cwd,
        capture_output=True,
        text=True,
        env=dict(os.environ, MPLBACKEND="Agg"),
        timeout=600,
    )


def _run_shell(command, cwd):
    return run_cli(*shlex.split(command)[1:], cwd=cwd, timeout=600)


def _run_transcript(block, cwd):
    return _run_shell(block.code.partition("\n")[0][2:], cwd)


RUNNERS = {
    "test_python_block_runs_alone": ("block", _run_python),
    "test_shell_command_runs_as_pasted": ("command", _run_shell),
    "test_transcript_is_what_the_command_prints": ("block", _run_transcript),
}


@pytest.fixture(scope="module")
def runs(request, tmp_path_factory):
    """Every selected block's run, started at once on a pool of one worker per core: each still
    runs alone, in a fresh interpreter and a fresh folder, and its test waits for its own."""
    pool = ThreadPoolExecutor(max_workers=os.cpu_count() or 2)
    futures = {}
    for item in request.session.items:
        kind = RUNNERS.get(getattr(item, "originalname", ""))
        if kind is None or item.module is not request.module:
            continue
        arg, run = kind
        what = item.callspec.params[arg]
        futures[item.nodeid] = pool.submit(run, what, workdir(tmp_path_factory.mktemp("doc")))
    yield futures
    pool.shutdown(wait=True, cancel_futures=True)


@pytest.mark.parametrize("block", PY, ids=[b.where for b in PY])
def test_python_block_runs_alone(runs, request, block):
    p = runs[request.node.nodeid].result()
    assert p.returncode == 0, (block.where, p.stderr[-3000:])
    if block.output is not None:
        assert doc.comparable(p.stdout) == doc.comparable(block.output), (
            f"{block.where}: the output shown is not what the block prints now "
            "(python docs/make_figures.py rewrites it)"
        )


@pytest.mark.parametrize("command", [c for _, c in SHELL], ids=[b.where for b, _ in SHELL])
def test_shell_command_runs_as_pasted(runs, request, command):
    p = runs[request.node.nodeid].result()
    assert p.returncode == 0, (command, p.stderr[-2000:])


@pytest.mark.parametrize("block", TRANSCRIPTS, ids=[b.where for b in TRANSCRIPTS])
def test_transcript_is_what_the_command_prints(runs, request, block):
    command, _, shown = block.code.partition("\n")
    p = runs[request.node.nodeid].result()
    assert p.returncode == 0, (command, p.stderr[-2000:])
    assert doc.comparable(p.stdout) == doc.comparable(shown), block.where

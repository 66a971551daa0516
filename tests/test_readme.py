"""The README's code, run as pasted: every Python block (in order, one interpreter, as a reader
would paste them) and every `gapath` command of its shell blocks that names real files."""

import os
import re
import shlex
import subprocess
import sys

import pytest
from conftest import EXAMPLES, ROOT, run_cli

README = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"```(\w+)\n(.*?)```", README, flags=re.S)
#: Words that mark a synopsis line (a placeholder to fill in) rather than a command to run.
PLACEHOLDER = re.compile(r"\[|\b[A-Z][A-Z_.]{2,}\b|tcp://|--scheduler")


def workdir(tmp_path):
    """A fresh folder with the checkout's examples/ in it, as a reader's clone has."""
    (tmp_path / "examples").symlink_to(EXAMPLES.resolve())
    return tmp_path


def shell_commands():
    cmds = []
    for lang, body in BLOCKS:
        if lang != "sh":
            continue
        for line in body.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("gapath ") and not PLACEHOLDER.search(line):
                cmds.append(line)
    return cmds


def test_the_readme_has_what_this_test_runs():
    langs = [lang for lang, _ in BLOCKS]
    assert langs.count("python") >= 4 and len(shell_commands()) >= 8


def test_python_blocks_run_as_pasted(tmp_path):
    code = "\n\n".join(body for lang, body in BLOCKS if lang == "python")
    script = tmp_path / "readme_blocks.py"
    script.write_text(code)
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run(
        [sys.executable, str(script)],
        cwd=workdir(tmp_path),
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert p.returncode == 0, p.stderr[-3000:]
    assert (tmp_path / "out" / "mine.json").is_file() and (
        tmp_path / "out" / "sweep.jsonl"
    ).is_file()


@pytest.mark.parametrize("command", shell_commands())
def test_shell_commands_run_as_pasted(tmp_path, command):
    args = shlex.split(command)[1:]
    p = run_cli(*args, cwd=workdir(tmp_path), timeout=600)
    assert p.returncode == 0, (command, p.stderr[-2000:])

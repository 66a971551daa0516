"""The wheel a user installs: built by `maturin build --release --zig` (abi3, manylinux2014),
installed in a fresh venv with no Rust toolchain on PATH, then the README's quick start and
`gapath plan` run from it. Slow (a release build and a venv): `python3 -m pytest -m slow`."""

import os
import re
import shutil
import subprocess
import sys
import zipfile

import pytest
from scenes import EXAMPLES, ROOT

pytestmark = pytest.mark.slow


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1200, **kw)
    assert p.returncode == 0, (cmd, p.stdout[-2000:], p.stderr[-3000:])
    return p


def test_the_release_wheel_installs_and_runs_without_rust(tmp_path):
    if shutil.which("maturin") is None:
        pytest.skip("maturin not installed")
    try:
        import ziglang  # noqa: F401
    except ImportError:
        pytest.skip("ziglang not installed (pip install ziglang)")
    wheels = tmp_path / "wheels"
    run(["maturin", "build", "--release", "--zig", "-o", str(wheels)], cwd=ROOT)
    (wheel,) = wheels.glob("*.whl")
    # One wheel for every CPython >= 3.9 on glibc >= 2.17 (x86_64).
    assert re.search(r"-cp39-abi3-manylinux2014_x86_64\.manylinux_2_17_x86_64\.whl$", wheel.name)
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in (
        "gapath_rs/py.typed",
        "gapath_rs/_core/__init__.pyi",
        "gapath_rs/_core.abi3.so",
        "gapath_rs/examples/paper_n5.json",
    ):
        assert f in names, f
    entry = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("entry_points.txt")))
    assert b"gapath=gapath_rs.cli:main" in entry.replace(b" ", b"")
    print(f"\nwheel {wheel.name}: {wheel.stat().st_size / 1024:.0f} KiB")
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", str(venv)])
    py = venv / "bin" / "python"
    run([str(py), "-m", "pip", "install", "-q", f"{wheel}[cli]"])
    # No Rust toolchain reachable: only the venv and the system's binaries.
    path = f"{venv / 'bin'}:/usr/bin:/bin"
    assert shutil.which("cargo", path=path) is None and shutil.which("rustc", path=path) is None
    env = {"PATH": path, "HOME": str(tmp_path), "MPLBACKEND": "Agg"}
    # The README's quick start, with the installed examples in a reader's examples/ folder.
    readme = (ROOT / "README.md").read_text()
    quick = re.search(r"## Quick start.*?```python\n(.*?)```\n\n```text\n(.*?)```", readme, re.S)
    (tmp_path / "examples").symlink_to(EXAMPLES.resolve())
    out = run([str(py), "-c", quick.group(1)], env=env, cwd=tmp_path).stdout
    assert out == quick.group(2), out
    sample = run([str(venv / "bin" / "gapath"), "examples"], env=env).stdout.split()[0]
    assert sample.startswith(str(venv))
    out = run(
        [
            str(venv / "bin" / "gapath"),
            "plan",
            os.path.join(os.path.dirname(sample), "paper_n5.json"),
            "--plot",
            "out/p.png",
        ],
        env=env,
        cwd=tmp_path,
    ).stdout
    assert "feasible     True" in out and (tmp_path / "out" / "p.png").stat().st_size > 10_000

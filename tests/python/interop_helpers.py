"""Shared pieces of the interoperability tests: where the FMUs and the `ballbot` binary are, how to
run the binary, how to read its CSV files, and what a process needs to load a PythonFMU FMU.

Prerequisites (a missing one fails the test with the command to run, it never skips):
    cargo run --release -p fmu-build          # FMUs  -> $FMU_DIR or <target>/fmu
    cargo build --release --bin ballbot       # master -> $BALLBOT_BIN or <target>/release/ballbot
with <target> = $CARGO_TARGET_DIR (relative to the repo if relative), else <repo>/target.
"""

import csv
import os
import pathlib
import subprocess
import sys
import sysconfig

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEG = np.pi / 180.0
LOOP_FMUS = ("BalanceController", "SpeedLoops", "BallbotPlant")
# The balance scenario as the interop tests run it: 5 s at a 1 ms base step from a 2 deg tilt.
STOP = 5.0
H = 1e-3
TILT0 = 2.0 * DEG
# The plant's state outputs compared between masters.
STATES = ["theta_x", "omega_x", "y_k", "v_y", "theta_y", "x_k", "theta_z", "psi_dot_1", "psi_dot_2", "psi_dot_3"]


def target_dir() -> pathlib.Path:
    t = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or "target")
    return t if t.is_absolute() else ROOT / t


def fmu_dir() -> pathlib.Path:
    if os.environ.get("FMU_DIR"):
        return pathlib.Path(os.environ["FMU_DIR"])
    return target_dir() / "fmu"


def loop_fmus() -> pathlib.Path:
    """The directory holding the three loop FMUs, or a failure naming what is missing."""
    d = fmu_dir()
    missing = [n for n in LOOP_FMUS if not (d / f"{n}.fmu").is_file()]
    if missing:
        pytest.fail(f"{', '.join(missing)}.fmu not in {d}: run `cargo run --release -p fmu-build` (or set FMU_DIR)")
    return d


def ballbot_bin() -> pathlib.Path:
    b = pathlib.Path(os.environ["BALLBOT_BIN"]) if os.environ.get("BALLBOT_BIN") else target_dir() / "release" / "ballbot"
    if not b.is_file():
        pytest.fail(f"no ballbot binary at {b}: run `cargo build --release --bin ballbot` (or set BALLBOT_BIN)")
    return b


def run_ballbot(*args, env=None, timeout=120):
    """Runs `ballbot ARGS --fmu-dir <fmu dir>`; fails the test with its stderr if it fails."""
    cmd = [str(ballbot_bin()), *map(str, args), "--fmu-dir", str(loop_fmus())]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if p.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} exited with {p.returncode}:\n{p.stderr[-4000:]}")
    return p.stdout


def read_csv(path) -> dict:
    """A CSV with a "time",... header (ours, FMPy's, examples/fmpy_loop.py's) as name -> array."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        data = np.array([[float(x) for x in row] for row in r])
    if header[0] != "time":
        pytest.fail(f"{path}: first column is {header[0]!r}, not time")
    return {name: data[:, k] for k, name in enumerate(header)}


def max_abs_diff(a: dict, b: dict, names) -> dict:
    """Largest |a - b| per column, on rows of equal time (both recordings on the same grid)."""
    assert len(a["time"]) == len(b["time"]), (len(a["time"]), len(b["time"]))
    assert np.max(np.abs(a["time"] - b["time"])) < 1e-9
    return {n: float(np.max(np.abs(a[n] - b[n]))) for n in names}


def libpython() -> pathlib.Path:
    """The shared libpython of the interpreter running the tests (PythonFMU FMUs need it)."""
    if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        pytest.fail(f"{sys.executable} is not built with a shared libpython: a PythonFMU FMU cannot run outside Python")
    lib = pathlib.Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    if not lib.is_file():
        pytest.fail(f"shared libpython not found at {lib}")
    return lib


def pythonfmu_env() -> dict:
    """Environment for a non-Python process (our master) that loads a PythonFMU FMU.

    PythonFMU's binary leaves the CPython API symbols undefined (it expects to be loaded into a
    process that has libpython), so LD_PRELOAD puts libpython into the process's global symbol
    scope before the FMU's library is opened. The embedded interpreter then finds its standard
    library from the prefix it was built with; PYTHONHOME/PYTHONPATH pin the interpreter and the
    venv's site-packages so a controller script that imports installed packages finds them (ours
    imports only `pythonfmu`, which the FMU carries in its resources).
    """
    env = dict(os.environ)
    env["LD_PRELOAD"] = " ".join(x for x in [str(libpython()), env.get("LD_PRELOAD", "")] if x)
    env["PYTHONHOME"] = sys.base_prefix
    site = sysconfig.get_paths()["purelib"]
    env["PYTHONPATH"] = os.pathsep.join(x for x in [site, env.get("PYTHONPATH", "")] if x)
    return env

"""The FMI Cross-Check layout of `fmu-build --cross-check DIR` (docs/FMI.md, "FMI Cross-Check"):
FMPy's checker of a vendor repository (fmpy.cross_check.validate_vendor_repo) finds no problem
in it, every file is within the rules' size limits, and FMPy's own simulation of each FMU with
the directory's options and inputs matches its `_ref.csv` within the cross-check's tolerance
(fmpy.cross_check.validate_result), for FMI 2.0 and 3.0, Co-Simulation and Model Exchange.

Run after `cargo run --release -p fmu-build` (the test packages the libraries of that build
again, into a directory of its own, with `fmu-build --no-compile`).
"""

import os
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_repo, validate_test_fmu
from fmpy.util import read_ref_opt_file

from interop_helpers import target_dir

LOOP = ("BallbotPlant", "SpeedLoops", "BalanceController")


@pytest.fixture(scope="module")
def xc(tmp_path_factory):
    root = tmp_path_factory.mktemp("cross_check")
    exe = target_dir() / "release" / "fmu-build"
    if not exe.is_file():
        pytest.fail(f"no fmu-build at {exe}: run `cargo run --release -p fmu-build`")
    p = subprocess.run([str(exe), "--no-compile", "--out", str(root / "fmu"), "--cross-check", str(root / "xc")],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-4000:]
    return root / "xc"


def model_dirs(xc):
    return sorted(p.parent for p in xc.glob("fmus/*/*/*/ballbot-fmu/*/*/*.fmu"))


def test_the_layout_holds_every_fmu_in_both_versions_and_interfaces(xc):
    dirs = model_dirs(xc)
    found = {tuple(d.relative_to(xc / "fmus").parts) for d in dirs}
    version = dirs[0].parent.name
    for v in ("2.0", "3.0"):
        for kind in ("cs", "me"):
            for m in LOOP:
                assert (v, kind, "linux64", "ballbot-fmu", version, m) in found, (v, kind, m)
    for d in dirs:
        m = d.name
        for f in (f"{m}.fmu", f"{m}_ref.csv", f"{m}_ref.opt", "ReadMe.txt"):
            assert (d / f).is_file(), d / f
        md = read_model_description(str(d / f"{m}.fmu"))
        has_inputs = any(v.causality == "input" for v in md.modelVariables)
        # The plant, the speed loops and the controller all have inputs their experiment drives.
        assert (d / f"{m}_in.csv").is_file() == has_inputs, d
        for f in d.iterdir():
            limit = 10e6 if f.suffix == ".fmu" else 1e6
            assert f.stat().st_size <= limit, (f, f.stat().st_size)


def test_fmpys_vendor_repository_checker_finds_no_problem(xc):
    fmu_count, result_count, problems = validate_repo(str(xc))
    assert problems == [], problems
    assert fmu_count == len(model_dirs(xc)) and result_count == 0
    # validate_repo walks FMI 3.0 directories but checks only 1.0 and 2.0 ones: check those too.
    for d in model_dirs(xc):
        if d.parts[-6] == "3.0":
            assert validate_test_fmu(str(d)) == [], d


def simulate(d: pathlib.Path):
    m = d.name
    opts = read_ref_opt_file(str(d / f"{m}_ref.opt"))
    ref = read_csv(str(d / f"{m}_ref.csv"))
    inp = read_csv(str(d / f"{m}_in.csv")) if (d / f"{m}_in.csv").is_file() else None
    kind = "CoSimulation" if d.parts[-5] == "cs" else "ModelExchange"
    res = simulate_fmu(str(d / f"{m}.fmu"), fmi_type=kind, start_time=opts["StartTime"], stop_time=opts["StopTime"],
                       step_size=opts["StepSize"] if kind == "CoSimulation" else None,
                       relative_tolerance=opts["RelTol"], output_interval=opts["StepSize"], input=inp,
                       output=list(ref.dtype.names[1:]))
    return opts, ref, res


@pytest.fixture(scope="module")
def runs(xc):
    return {str(d.relative_to(xc / "fmus")): (d, *simulate(d)) for d in model_dirs(xc)}


def test_fmpys_simulation_of_every_fmu_matches_the_reference(runs):
    bad = {}
    for key, (d, opts, ref, res) in runs.items():
        problem = validate_result(result=res, reference=ref, t_start=opts["StartTime"], t_stop=opts["StopTime"])
        if problem is not None:
            bad[key] = problem
    assert not bad, bad


def test_the_tolerance_check_can_fail(runs):
    """The same check refuses a reference that is off: its band is not so wide that anything fits."""
    key = next(k for k in runs if k.startswith("2.0/cs/") and k.endswith("/BallbotPlant"))
    d, opts, ref, res = runs[key]
    off = ref.copy()
    name = "theta_x"
    span = float(np.ptp(ref[name]))
    assert span > 0
    off[name] = ref[name] + 0.5 * span
    assert validate_result(result=res, reference=off, t_start=opts["StartTime"], t_stop=opts["StopTime"]) is not None


def test_co_simulation_matches_the_reference_closely(runs):
    """Beyond the cross-check's band: FMPy's Co-Simulation of our FMUs is the reference (the Rust
    model stepped the same way), to rounding. Measured: below 1e-12 relative to each output's range."""
    for key, (d, opts, ref, res) in runs.items():
        if "/cs/" not in f"/{key}":
            continue
        t = res["time"]
        keep = np.append(t[1:] != t[:-1], True)
        res = res[keep]
        assert len(res) == len(ref), key
        for name in ref.dtype.names[1:]:
            r = ref[name].astype(float)
            dev = float(np.max(np.abs(res[name].astype(float) - r))) / max(1.0, float(np.ptp(r)))
            assert dev < 1e-9, (key, name, dev)

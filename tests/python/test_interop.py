"""Interoperability of the ballbot FMUs with other tools (docs/INTEROP.md).

1. The loop as an SSP file, run by FMPy's simulate_ssp, against our master with the same (Jacobi)
   algorithm and against our default Gauss-Seidel master.
2. examples/fmpy_loop.py (the loop wired by hand with FMPy's FMU2Slave, Gauss-Seidel) against
   `ballbot scenario balance`.
3. A third-party controller FMU built with PythonFMU from examples/python_controller/ in place of
   BalanceController in our master.
4. The plant alone, balanced by an LQR written here in plain Python driving it through FMPy.

Tolerances are the measured differences with a margin; docs/INTEROP.md lists the measured values.
Run after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`.
"""

import math
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from interop_helpers import (
    H,
    STATES,
    STOP,
    TILT0,
    DEG,
    ROOT,
    loop_fmus,
    max_abs_diff,
    pythonfmu_env,
    read_csv,
    run_ballbot,
)



@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("interop")


def open_input_connectors(ssp):
    """Input connectors of components that no connection drives. FMPy's simulate_ssp needs a
    connection for every declared input: on an open one it raises UnboundLocalError, or (after
    another input) silently feeds it from the previous input's source."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    driven = {(c.get("endElement"), c.get("endConnector")) for c in root.iterfind(".//ssd:Connection", ns)}
    return [
        f"{comp.get('name')}.{k.get('name')}"
        for comp in root.iterfind(".//ssd:Component", ns)
        for k in comp.iterfind("ssd:Connectors/ssd:Connector", ns)
        if k.get("kind") == "input" and (comp.get("name"), k.get("name")) not in driven
    ]


@pytest.fixture(scope="module")
def ssp_file(work):
    path = work / "balance.ssp"
    run_ballbot("export-ssp", "balance", path)
    return path


def test_exported_ssp_declares_only_driven_inputs(ssp_file):
    open_ = open_input_connectors(ssp_file)
    assert not open_, f"`ballbot export-ssp` (src/master/ssp.rs) declares input connectors with no connection, which FMPy cannot run: {open_}"


@pytest.fixture(scope="module")
def fmpy_ssp(ssp_file):
    """FMPy's simulate_ssp on our .ssp with the start values also given as a parameter_set (FMPy
    applies no binding of the .ssd; the FMU copies in the file carry the same values, so the
    parameter_set sets them again; without it: test_third_party.py)."""
    if open_input_connectors(ssp_file):
        pytest.fail("FMPy cannot run the exported SSP: see test_exported_ssp_declares_only_driven_inputs")
    params = ParameterSet(
        parameters=[
            Parameter(name="plant.theta_x", type="Real", value=TILT0),
            Parameter(name="controller.mode", type="Integer", value=2),
        ]
    )
    return simulate_ssp(str(ssp_file), stop_time=STOP, step_size=H, parameter_set=params)


@pytest.fixture(scope="module")
def master_jacobi(ssp_file, work):
    out = work / "jacobi"
    run_ballbot("ssp", ssp_file, "--jacobi=zero", "--stop", STOP, "--out", out)
    return read_csv(out / "balance.csv")


@pytest.fixture(scope="module")
def master_gauss_seidel(ssp_file, work):
    out = work / "gs"
    run_ballbot("ssp", ssp_file, "--stop", STOP, "--out", out)
    return read_csv(out / "balance.csv")


@pytest.fixture(scope="module")
def scenario_balance(work):
    out = work / "scenario"
    run_ballbot("scenario", "balance", "--stop", STOP, "--out", out)
    return read_csv(out / "balance.csv")


def fmpy_on_master_grid(res, rec):
    """FMPy's row k is labelled k*h but holds the values after the step, i.e. at (k+1)*h: pick the
    rows at our recording's times (after t = 0)."""
    k = np.rint(rec["time"][1:] / H).astype(int) - 1
    assert np.allclose(res["time"][k] + H, rec["time"][1:], atol=1e-9)
    return {name: res[name][k] for name in res.dtype.names}


def tail(rec, name, after):
    return np.abs(rec[name][rec["time"] >= after])


def test_ssp_in_fmpy_matches_our_jacobi_master(fmpy_ssp, master_jacobi):
    fm = fmpy_on_master_grid(fmpy_ssp, master_jacobi)
    ours = {n: master_jacobi[n][1:] for n in STATES}
    d = {n: float(np.max(np.abs(fm[f"plant.{n}"] - ours[n]))) for n in STATES}
    # FMPy's connectors all start at 0, so its controller's first sample (t = 0) sees theta = 0
    # and commands nothing; `--jacobi=zero` must do the same to be FMPy's algorithm.
    first = (float(fm["controller.u_x"][0]), float(master_jacobi["u_x"][1]))
    assert first[0] == first[1], (
        f"first controller sample u_x: FMPy {first[0]}, ours {first[1]}: our Jacobi master "
        "(src/master/system.rs) does not start the connections at 0 as FMPy does"
    )
    # Same algorithm, same FMUs: only the CSV's shortest round-trip printing may differ. Measured:
    # 0 (bit-identical) on every column.
    assert max(d.values()) < 1e-9, d
    # And it balances: FMPy's run is not a trivially equal pair of crashes.
    assert np.max(tail(master_jacobi, "theta_x", 4.0)) < 0.05 * DEG


def test_system_inputs_driven_alike_in_fmpy_and_our_master(work):
    """A reference on a system input: FMPy's `input=` and `ballbot ssp --input` give the same run."""
    ssp = work / "two_loop_lowpass.ssp"
    run_ballbot("export-ssp", "two_loop_lowpass", ssp, "--system-inputs")
    out = work / "tll"
    run_ballbot("ssp", ssp, "--jacobi=zero", "--stop", STOP, "--input", "y_ref=0.5", "--out", out)
    ours = read_csv(out / "two_loop_lowpass.csv")
    params = ParameterSet(parameters=[Parameter(name="controller.mode", type="Integer", value=3)])
    fm = simulate_ssp(str(ssp), stop_time=STOP, step_size=H, parameter_set=params,
                      input={"y_ref": lambda t: 0.5})
    fm = fmpy_on_master_grid(fm, ours)
    d = {n: float(np.max(np.abs(fm[f"plant.{n}"] - ours[n][1:]))) for n in ("theta_x", "y_k")}
    assert max(d.values()) < 1e-9, d
    # The reference moved the robot (within 10 cm of 0.5 m by 5 s): the input was not left at 0.
    assert abs(ours["y_k"][-1] - 0.5) < 0.1, ours["y_k"][-1]


def test_ssp_jacobi_close_to_gauss_seidel(master_jacobi, master_gauss_seidel, scenario_balance):
    # The SSP read back by our master is the scenario itself (same components, order, values).
    same = max_abs_diff(master_gauss_seidel, scenario_balance, STATES)
    assert max(same.values()) < 1e-12, same
    # Jacobi is a slightly different loop: a base step of delay on every connection, and (FMPy's
    # zero start) the first controller sample sees theta = 0, so the correction starts 8 ms late.
    # Measured: max |theta_x| difference 0.063 deg (0.011 deg of it from the delays alone, with
    # the loop started from the initialized outputs), max |y_k| difference 0.95 mm.
    d = max_abs_diff(master_jacobi, master_gauss_seidel, ["theta_x", "y_k"])
    assert d["theta_x"] < 0.1 * DEG, d
    assert d["y_k"] < 2e-3, d
    for rec in (master_jacobi, master_gauss_seidel):
        assert np.max(np.abs(rec["theta_x"])) < 2.5 * DEG  # never leaves the start by much
        assert np.max(tail(rec, "theta_x", 4.0)) < 0.05 * DEG


def test_jacobi_from_initial_outputs(ssp_file, work, master_jacobi, master_gauss_seidel):
    """`--jacobi` alone is `--jacobi=initial-outputs`: the first step sees the initialized outputs
    (libcosim's, OMSimulator's behaviour), so the controller's t = 0 sample sees the tilt."""
    out = work / "jacobi_init"
    run_ballbot("ssp", ssp_file, "--jacobi", "--stop", STOP, "--out", out)
    init = read_csv(out / "balance.csv")
    # Row 1 (t = 8 ms) holds the command of the controller's first sample (t = 0).
    assert master_jacobi["u_x"][1] == 0.0, "zero start: the first sample sees theta = 0"
    assert abs(init["u_x"][1]) > 0.0, "initial outputs: the first sample must see the 2 deg tilt"
    # What is left against Gauss-Seidel is the base step of delay on every connection. Measured:
    # theta_x 0.011 deg, y_k 0.2 mm (the zero start adds the rest of the 0.063 deg).
    d = max_abs_diff(init, master_gauss_seidel, ["theta_x", "y_k"])
    assert d["theta_x"] < 0.025 * DEG and d["y_k"] < 0.5e-3, d
    assert np.max(tail(init, "theta_x", 4.0)) < 0.05 * DEG


def test_hand_wired_fmpy_loop_matches_our_master(work, scenario_balance):
    out = work / "fmpy_loop.csv"
    cmd = [sys.executable, str(ROOT / "examples" / "fmpy_loop.py"), "--fmu-dir", str(loop_fmus()), "--stop", str(STOP), "--out", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-4000:]
    fm = read_csv(out)
    assert sorted(fm) == sorted(scenario_balance), "the same columns as `ballbot scenario`"
    d = max_abs_diff(fm, scenario_balance, [n for n in fm if n != "time"])
    # Same Gauss-Seidel algorithm through the same FMUs. Measured: 0 on every column.
    assert max(d.values()) < 1e-9, {k: v for k, v in d.items() if v >= 1e-9}
    assert np.max(tail(fm, "theta_x", 4.0)) < 0.05 * DEG


@pytest.fixture(scope="module")
def python_controller_fmu(work):
    """examples/python_controller/BallbotLqr.py built with `pythonfmu build -f`."""
    src = ROOT / "examples" / "python_controller" / "BallbotLqr.py"
    dest = work / "pythonfmu"
    p = subprocess.run(
        [sys.executable, "-m", "pythonfmu", "build", "-f", str(src), "-d", str(dest)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, f"pythonfmu build failed (pip install -r tests/python/requirements.txt?):\n{p.stderr[-4000:]}"
    fmu = dest / "BallbotLqr.fmu"
    assert fmu.is_file(), p.stdout
    return fmu


def test_pythonfmu_controller_validates_in_fmpy(python_controller_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(python_controller_fmu)) == []
    md = read_model_description(str(python_controller_fmu))
    names = {v.name: v for v in md.modelVariables}
    # The names our master wires, and sample_period so that it steps the FMU at 8 ms.
    for n in ["theta_x", "omega_x", "psi_1", "psi_dot_3", "x_ref", "theta_z_ref"]:
        assert names[n].causality == "input", n
    for n in ["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"]:
        assert names[n].causality == "output", n
    assert names["sample_period"].causality == "parameter"
    assert float(names["sample_period"].start) == 0.008


def test_pythonfmu_controller_balances_our_plant_in_our_master(python_controller_fmu, work, scenario_balance):
    out = work / "pythonfmu_run"
    run_ballbot(
        "scenario", "balance", "--controller", python_controller_fmu, "--stop", STOP, "--out", out, env=pythonfmu_env()
    )
    rec = read_csv(out / "balance.csv")
    assert abs(rec["time"][-1] - STOP) < 1e-9
    assert np.max(tail(rec, "theta_x", 4.9)) < 0.2 * DEG
    assert np.max(tail(rec, "theta_x", 3.0)) < 0.05 * DEG
    assert np.max(np.abs(rec["y_k"])) < 0.1
    # It implements BalanceController's mode 2 (eq. 27 + heading LQR, eq. 10-11 estimate, Fig. 12
    # integration and J^-1) from the documented interface alone: the runs agree up to rounding.
    # Measured max |theta_x| difference: about 1e-15 rad.
    d = max_abs_diff(rec, scenario_balance, STATES)
    assert d["theta_x"] < 1e-9, d


def test_pythonfmu_controller_balances_the_3d_plant_as_balance_controller_does(python_controller_fmu, work):
    """A user's controller FMU runs unchanged on the fully coupled 3-D plant (`--plant 3d`), as
    the project's BalanceController does, with the same result."""
    theirs, ours = work / "pythonfmu_3d", work / "scenario_3d"
    run_ballbot("scenario", "tilt_5", "--plant", "3d", "--controller", python_controller_fmu, "--stop", STOP,
                "--out", theirs, env=pythonfmu_env())
    run_ballbot("scenario", "tilt_5", "--plant", "3d", "--stop", STOP, "--out", ours)
    rec, ref = read_csv(theirs / "tilt_5.csv"), read_csv(ours / "tilt_5.csv")
    assert np.max(tail(rec, "theta_x", 4.0)) < 0.05 * DEG and np.max(tail(rec, "theta_y", 4.0)) < 0.05 * DEG
    d = max_abs_diff(rec, ref, ["theta_x", "theta_y", "x_k", "y_k", "theta_z", "q_w"])
    assert max(d.values()) < 1e-9, d


def test_a_controller_without_sample_period_is_stepped_at_the_base_step(python_controller_fmu, work):
    """Our master steps a component that has no `sample_period` parameter every 1 ms. The same
    controller with that parameter renamed samples at 8 ms by its own count inside fmi2DoStep, so
    the loop is unchanged: it does not need the name, only a correct sample clock."""
    src = (ROOT / "examples" / "python_controller" / "BallbotLqr.py").read_text()
    renamed = src.replace('("sample_period", 0.008', '("Ts", 0.008').replace("self.sample_period", "self.Ts")
    renamed = renamed.replace("class BallbotLqr(", "class BallbotLqrTs(")
    assert renamed.count("self.Ts") >= 2 and "class BallbotLqrTs(" in renamed, "the example changed: update this test"
    script = work / "ts" / "BallbotLqrTs.py"
    script.parent.mkdir()
    script.write_text(renamed)
    p = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(script), "-d", str(script.parent)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-4000:]
    fmu = script.parent / "BallbotLqrTs.fmu"
    names = {v.name for v in read_model_description(str(fmu)).modelVariables}
    assert "sample_period" not in names and "Ts" in names
    runs = {}
    for name, f in [("ts", fmu), ("sp", python_controller_fmu)]:
        run_ballbot("scenario", "balance", "--controller", f, "--stop", 2.0, "--out", work / f"run_{name}", env=pythonfmu_env())
        runs[name] = read_csv(work / f"run_{name}" / "balance.csv")
    d = max_abs_diff(runs["ts"], runs["sp"], STATES + ["psi_dot_ref_1", "u_x"])
    # Measured: 0 (bit-identical).
    assert max(d.values()) < 1e-12, d


# --- 4. the plant balanced by a controller written here -------------------------------------

K_LQR = np.array([-18.07, -5.20, -3.53, -2.39])  # eq. 27 gains, u = -K [theta, omega, pos, vel]
K_HEADING = np.array([1.2910, 1.4318])
ALPHA = math.pi / 4


def j_inv():
    """Wheel i at azimuth (i-1)*120 deg: rows [cos a cos b_i, cos a sin b_i, -sin a]."""
    b = np.arange(3) * 2 * math.pi / 3
    return np.column_stack([math.cos(ALPHA) * np.cos(b), math.cos(ALPHA) * np.sin(b), -math.sin(ALPHA) * np.ones(3)])


def test_plant_alone_balanced_by_a_plain_python_lqr(work):
    """BallbotPlant (CS, 1 ms steps) with an LQR on its state outputs sampled at 8 ms (zero-order
    hold), u mapped to the wheel accelerations psi_ddot = J^-1 u: balances from 2 deg in both
    planes and returns the heading from 10 deg."""
    fmu = loop_fmus() / "BallbotPlant.fmu"
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(str(fmu), unzipdir=str(work / "plant_alone"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant")
    planes = [["theta_x", "omega_x", "y_k", "v_y"], ["theta_y", "omega_y", "x_k", "v_x"], ["theta_z", "omega_z"]]
    out_vrs = [vr[n] for p in planes for n in p]
    in_vrs = [vr[f"psi_ddot_{i}"] for i in (1, 2, 3)]
    m = j_inv()
    try:
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["theta_x"], vr["theta_y"], vr["theta_z"]], [TILT0, -TILT0, 10 * DEG])
        s.exitInitializationMode()
        log = []
        for n in range(int(STOP / H)):
            t = n * H
            y = np.array(s.getReal(out_vrs))
            if n % 8 == 0:
                u = np.array([-K_LQR @ y[0:4], -K_LQR @ y[4:8], -K_HEADING @ y[8:10]])
                s.setReal(in_vrs, list(m @ u))
            s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            log.append([t, *y])
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)
    log = np.array(log)
    t, theta_x, y_k, theta_y, x_k, theta_z = log[:, 0], log[:, 1], log[:, 3], log[:, 5], log[:, 7], log[:, 9]
    late = t >= 4.0
    assert np.max(np.abs(theta_x)) < 2.5 * DEG and np.max(np.abs(theta_y)) < 2.5 * DEG
    assert np.max(np.abs(theta_x[late])) < 0.05 * DEG
    assert np.max(np.abs(theta_y[late])) < 0.05 * DEG
    assert np.max(np.abs(theta_z[late])) < 0.5 * DEG
    # Station keeping: the ball comes back toward the origin it started at.
    assert abs(y_k[-1]) < 0.02 and abs(x_k[-1]) < 0.02
    # The controller did something: the ball moved on the way.
    assert np.max(np.abs(y_k)) > 0.005

"""BallbotPlant3D, the fully coupled 3-D plant (docs/MODEL3D.md), in FMPy: the initial tilt set as on
BallbotPlant (a start value of theta_x, an output with initial="exact" here), the loop through
FMPy's own SSP master (simulate_ssp) and wired by hand with FMPy's FMU2Slave
(examples/fmpy_loop.py), each against our master on the same algorithm.

Run after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`.
"""

import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from interop_helpers import DEG, H, ROOT, fmu_dir, loop_fmus, max_abs_diff, read_csv, run_ballbot

TILT = 5.0 * DEG
STOP = 5.0


def plant(version, name):
    d = fmu_dir() if version == 2 else fmu_dir() / "fmi3"
    path = d / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run --release -p fmu-build`")
    return str(path)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("plant3d")


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_start_value_of_theta_x_sets_the_initial_tilt(version, fmi_type):
    kw = dict(fmi_type=fmi_type, stop_time=0.5, output_interval=0.01, start_values={"theta_x": 0.0349})
    r3 = simulate_fmu(plant(version, "BallbotPlant3D"), **kw)
    r2 = simulate_fmu(plant(version, "BallbotPlant"), **kw)
    assert r3["theta_x"][0] == 0.0349
    assert abs(r3["q_w"][0] - np.cos(0.0349 / 2)) < 1e-15
    # A fall in one vertical plane is the planar model's motion: the same to rounding in
    # Co-Simulation (both RK4 at 1 ms; measured 4e-14 rad), to CVode's tolerance in Model Exchange.
    tol = 1e-12 if fmi_type == "CoSimulation" else 1e-3
    for name in ["theta_x", "y_k", "psi_1", "psi_dot_2"]:
        d = float(np.max(np.abs(r3[name] - r2[name])))
        assert d < tol * max(1.0, float(np.max(np.abs(r2[name])))), (name, d)
    assert float(np.max(np.abs(r3["theta_y"]))) < 1e-12


@pytest.fixture(scope="module")
def ssp_3d(work):
    path = work / "tilt_5_3d.ssp"
    run_ballbot("export-ssp", "tilt_5", path, "--plant", "3d")
    return path


def test_fmpy_simulate_ssp_balances_the_3d_plant_as_our_jacobi_master(ssp_3d, work):
    # FMPy applies no binding of the .ssd: the start values again as a parameter set.
    params = ParameterSet(
        parameters=[
            Parameter(name="plant.theta_x", type="Real", value=TILT),
            Parameter(name="plant.theta_y", type="Real", value=TILT),
            Parameter(name="controller.mode", type="Integer", value=2),
        ]
    )
    res = simulate_ssp(str(ssp_3d), stop_time=STOP, step_size=H, parameter_set=params)
    out = work / "jacobi"
    run_ballbot("ssp", ssp_3d, "--jacobi=zero", "--stop", STOP, "--out", out)
    ours = read_csv(out / "tilt_5_3d.csv")
    # FMPy's row k holds the values after step k, at (k+1) h: our recording's rows after t = 0.
    k = np.rint(ours["time"][1:] / H).astype(int) - 1
    for name in ["theta_x", "theta_y", "x_k", "y_k", "theta_z", "q_w", "q_z"]:
        d = float(np.max(np.abs(res[f"plant.{name}"][k] - ours[name][1:])))
        # Same algorithm, same FMUs. Measured: 0 on every column.
        assert d < 1e-9, (name, d)
    late = res["time"] >= 4.0
    assert np.max(np.abs(res["plant.theta_x"][late])) < 0.05 * DEG
    assert np.max(np.abs(res["plant.theta_y"][late])) < 0.05 * DEG


def test_hand_wired_fmpy_loop_with_the_3d_plant_matches_our_master(work):
    out = work / "fmpy_loop_3d.csv"
    cmd = [
        sys.executable, str(ROOT / "examples" / "fmpy_loop.py"), "--fmu-dir", str(loop_fmus()), "--plant", "3d",
        "--theta-x-deg", "5", "--theta-y-deg", "5", "--stop", str(STOP), "--out", str(out),
    ]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-4000:]
    fm = read_csv(out)
    scen = work / "scenario"
    run_ballbot("scenario", "tilt_5", "--plant", "3d", "--stop", STOP, "--out", scen)
    ours = read_csv(scen / "tilt_5.csv")
    assert sorted(fm) == sorted(ours), "the same columns as `ballbot scenario --plant 3d`"
    d = max_abs_diff(fm, ours, [n for n in fm if n != "time"])
    # Same Gauss-Seidel algorithm through the same FMUs. Measured: 0 on every column.
    assert max(d.values()) < 1e-9, {k: v for k, v in d.items() if v >= 1e-9}
    assert np.max(np.abs(fm["theta_x"][fm["time"] >= 4.0])) < 0.05 * DEG

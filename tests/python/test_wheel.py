"""The pip-installable wheel (README, "Python"; docs/PYTHON.md) in a fresh venv that has only the
wheel and its declared dependencies, no Rust on PATH and no repository around it:

1. the FMU zips of both FMI versions are there (`fmu_path`) and validate in FMPy;
2. `run("balance")` gives the binary's CSV bit for bit, and `python -m ballbot_fmu` is the same
   command line (the same CSV, byte for byte);
3. a PythonFMU controller built here runs through `run(..., controller=)` and through the `ballbot`
   binary without LD_PRELOAD, and both equal FMPy's own loop (examples/fmpy_loop.py);
4. a sweep of that controller's gain gives the binary's table, with the expected verdicts;
5. a controller with a misspelt input (thetaX) is refused before the run, naming theta_x;
6. a controller that outputs psi_ddot_1..3 drives the plant without SpeedLoops;
7. ballbot_dask runs a sweep on a LocalCluster from the wheel alone.

Run after `bash .ci/wheel` (which needs `cargo run --release -p fmu-build`); the venv is made once
per session from the wheel in <target>/wheels (extras pandas and dask).
"""

import json
import os
import pathlib
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from interop_helpers import ROOT, ballbot_bin, loop_fmus, read_csv, run_ballbot, target_dir

STOP = 3.0


def wheel_file() -> pathlib.Path:
    wheels = sorted((target_dir() / "wheels").glob("ballbot_fmu-*.whl"))
    if not wheels:
        pytest.fail(f"no ballbot_fmu wheel in {target_dir() / 'wheels'}: run `bash .ci/wheel`")
    return wheels[-1]


def clean_env(venv: pathlib.Path) -> dict:
    """The environment of a user who has Python and the wheel only: no cargo on PATH, no
    variable pointing into this repository, no LD_PRELOAD."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("CARGO_TARGET_DIR", "FMU_DIR", "BALLBOT_BIN", "LD_PRELOAD", "PYTHONPATH", "PYTHONHOME",
                        "VIRTUAL_ENV", "CARGO_HOME", "RUSTUP_HOME")}
    env["PATH"] = os.pathsep.join([str(venv / "bin"), "/usr/bin", "/bin"])
    return env


@pytest.fixture(scope="session")
def venv(tmp_path_factory):
    """A fresh venv with the wheel (and its extras pandas and dask) installed."""
    root = tmp_path_factory.mktemp("wheel_venv")
    v = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(v)], check=True, timeout=120)
    env = clean_env(v)
    assert shutil.which("cargo", path=env["PATH"]) is None, "cargo is on the fresh venv's PATH"
    p = subprocess.run([str(v / "bin" / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                        f"{wheel_file()}[pandas,dask]"], capture_output=True, text=True, timeout=600, env=env,
                       cwd=root)
    assert p.returncode == 0, p.stderr[-4000:]
    return v


def py(venv, code: str, *args, check=True, timeout=300):
    """Runs `code` in the fresh venv, in an empty directory outside the repository."""
    work = venv.parent / "work"
    work.mkdir(exist_ok=True)
    p = subprocess.run([str(venv / "bin" / "python"), "-c", textwrap.dedent(code), *map(str, args)],
                       capture_output=True, text=True, timeout=timeout, env=clean_env(venv), cwd=work)
    if check and p.returncode != 0:
        pytest.fail(f"in the wheel's venv:\n{textwrap.dedent(code)}\nexited with {p.returncode}:\n{p.stderr[-4000:]}")
    return p


def exact_csv(path) -> tuple[list, np.ndarray]:
    """A CSV's header and values, each number parsed to the double it prints (shortest round trip)."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = [h.strip('"') for h in lines[0].split(",")]
    return header, np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


def run_in_wheel(venv, out: pathlib.Path, **kw) -> tuple[list, np.ndarray]:
    """ballbot_fmu.run(**kw) in the wheel's venv, its DataFrame saved as .npy and columns as JSON."""
    py(venv, """
        import json, sys, numpy as np, ballbot_fmu
        df = ballbot_fmu.run(**json.loads(sys.argv[1]))
        assert type(df).__name__ == "DataFrame", type(df)
        np.save(sys.argv[2] + ".npy", df.to_numpy())
        json.dump({"columns": list(df.columns), "units": df.attrs["units"]}, open(sys.argv[2] + ".json", "w"))
    """, json.dumps(kw), out)
    meta = json.loads(out.with_suffix(".json").read_text())
    return meta["columns"], np.load(out.with_suffix(".npy")), meta["units"]


# --- 1. the FMUs -------------------------------------------------------------------------------

def test_fmu_paths_of_both_versions_validate_in_fmpy(venv):
    p = py(venv, """
        import json, ballbot_fmu
        print(json.dumps({v: {n: ballbot_fmu.fmu_path(n, fmi_version=v) for n in ballbot_fmu.fmu_names(v)}
                          for v in (2, 3)}))
    """)
    paths = json.loads(p.stdout)
    for v in ("2", "3"):
        assert {"BallbotPlant", "SpeedLoops", "BalanceController"} <= set(paths[v]), paths
        for name, path in paths[v].items():
            assert path.startswith(str(venv)), path  # inside the installed package
            assert validate_fmu(path) == [], (v, name)
            # The very zips fmu-build wrote.
            built = loop_fmus() / ("fmi3" if v == "3" else "") / f"{name}.fmu"
            assert pathlib.Path(path).read_bytes() == built.read_bytes(), (v, name)


def test_an_unknown_fmu_name_raises_with_the_known_ones(venv):
    p = py(venv, """
        import ballbot_fmu
        try:
            ballbot_fmu.fmu_path("BallbotPlnat")
        except ballbot_fmu.BallbotError as e:
            print(e)
    """)
    assert "BallbotPlnat" in p.stdout and "BallbotPlant" in p.stdout, p.stdout


# --- 2. run() and the command line ------------------------------------------------------------

def test_run_balance_equals_the_cli_csv_bit_for_bit(venv, tmp_path):
    run_ballbot("scenario", "balance", "--out", tmp_path / "cli")
    header, cli = exact_csv(tmp_path / "cli" / "balance.csv")
    columns, data, units = run_in_wheel(venv, tmp_path / "wheel", scenario="balance")
    assert columns == header
    assert data.shape == cli.shape == (1251, len(header))
    # Bit for bit: the same doubles (the CSV prints each as its shortest round trip).
    assert data.tobytes() == cli.tobytes()
    assert units["time"] == "s" and units["theta_x"] == "rad" and units["y_k"] == "m", units


def test_run_on_the_3d_plant_equals_the_cli_csv_bit_for_bit(venv, tmp_path):
    run_ballbot("scenario", "diagonal_turn", "--plant", "3d", "--stop", STOP, "--out", tmp_path / "cli")
    header, cli = exact_csv(tmp_path / "cli" / "diagonal_turn.csv")
    columns, data, _ = run_in_wheel(venv, tmp_path / "wheel", scenario="diagonal_turn", plant="3d", stop_time=STOP)
    assert columns == header
    assert data.tobytes() == cli.tobytes()
    # And it is not the planar run: the coupled plant turns the path.
    _, planar, _ = run_in_wheel(venv, tmp_path / "planar", scenario="diagonal_turn", stop_time=STOP)
    assert planar.shape == data.shape and planar.tobytes() != data.tobytes()
    p = py(venv, """
        import ballbot_fmu
        try:
            ballbot_fmu.run("balance", plant="3D")
        except ballbot_fmu.BallbotError as e:
            print(e)
    """)
    assert 'plant=unknown plant "3D"' in p.stdout, p.stdout


def test_python_m_ballbot_fmu_is_the_command_line(venv, tmp_path):
    run_ballbot("scenario", "balance", "--stop", STOP, "--out", tmp_path / "cli")
    out = tmp_path / "module"
    p = subprocess.run([str(venv / "bin" / "python"), "-m", "ballbot_fmu", "scenario", "balance", "--stop", str(STOP),
                        "--out", str(out)], capture_output=True, text=True, env=clean_env(venv), timeout=120,
                       cwd=venv.parent)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("balance "), p.stdout
    assert (out / "balance.csv").read_bytes() == (tmp_path / "cli" / "balance.csv").read_bytes()
    # The installed `ballbot` script is the same command, and its errors are the binary's.
    bad = subprocess.run([str(venv / "bin" / "ballbot"), "scenario", "nope"], capture_output=True, text=True,
                         env=clean_env(venv), timeout=60)
    ref = subprocess.run([str(ballbot_bin()), "scenario", "nope"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == ref.returncode == 1
    assert bad.stderr == ref.stderr and "unknown scenario" in bad.stderr, (bad.stderr, ref.stderr)


def test_errors_are_exceptions_with_the_cli_message(venv, tmp_path):
    ref = subprocess.run([str(ballbot_bin()), "scenario", "balance", "--stop", "-1", "--fmu-dir", str(loop_fmus())],
                         capture_output=True, text=True, timeout=60)
    p = py(venv, """
        import ballbot_fmu
        try:
            ballbot_fmu.run("balance", stop_time=-1)
        except ballbot_fmu.BallbotError as e:
            print(e)
    """)
    assert ref.returncode == 1 and ref.stderr.startswith("ballbot: --stop -1: must be a positive")
    assert p.stdout.strip() == "stop_time=-1: must be a positive number of seconds", p.stdout
    p = py(venv, """
        import ballbot_fmu
        try:
            ballbot_fmu.run("balanse")
        except ballbot_fmu.BallbotError as e:
            print(e)
    """)
    ref = subprocess.run([str(ballbot_bin()), "scenario", "balanse", "--fmu-dir", str(loop_fmus())],
                         capture_output=True, text=True, timeout=60)
    assert ref.stderr.strip() == f"ballbot: {p.stdout.strip()}", (ref.stderr, p.stdout)


def test_summary_gives_the_readme_metrics(venv):
    p = py(venv, """
        import json, ballbot_fmu
        s = ballbot_fmu.summary(ballbot_fmu.run("balance"))
        d = ballbot_fmu.summary(ballbot_fmu.run("balance", as_frame=False))
        assert s == d, (s, d)
        print(json.dumps(s))
    """)
    s = json.loads(p.stdout)
    # README, Scenarios: balance 2.000 deg, 1.46 s, 0.0040 m, 0.000 deg, 0.85 rad/s.
    assert round(s["peak_tilt_deg"], 3) == 2.0
    assert round(s["settling_time_s"], 2) == 1.46
    assert round(s["final_position_error_m"], 4) == 0.0040
    assert round(s["peak_wheel_speed_rad_s"], 2) == 0.85
    assert s["fell_at_s"] is None


# --- 3. a PythonFMU controller -----------------------------------------------------------------

def build_pythonfmu(script: pathlib.Path) -> pathlib.Path:
    p = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(script), "-d", str(script.parent)],
                       capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stderr[-4000:]
    fmu = script.parent / f"{script.stem}.fmu"
    assert fmu.is_file(), p.stdout
    return fmu


@pytest.fixture(scope="module")
def lqr_fmu(tmp_path_factory):
    """examples/python_controller/BallbotLqr.py, built with PythonFMU."""
    d = tmp_path_factory.mktemp("lqr")
    shutil.copy(ROOT / "examples" / "python_controller" / "BallbotLqr.py", d)
    return build_pythonfmu(d / "BallbotLqr.py")


def no_python_env() -> dict:
    """The binary's environment with nothing that points it at libpython."""
    return {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH")}


def test_pythonfmu_controller_in_run_and_in_the_binary_equals_fmpys_loop(venv, lqr_fmu, tmp_path):
    cols, wheel, _ = run_in_wheel(venv, tmp_path / "wheel", scenario="balance", controller=str(lqr_fmu),
                                  stop_time=STOP)
    run_ballbot("scenario", "balance", "--controller", lqr_fmu, "--stop", STOP, "--out", tmp_path / "bin",
                env=no_python_env())
    header, binary = exact_csv(tmp_path / "bin" / "balance.csv")
    assert cols == header and wheel.tobytes() == binary.tobytes()
    out = tmp_path / "fmpy.csv"
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "fmpy_loop.py"), "--fmu-dir", str(loop_fmus()),
                        "--controller", str(lqr_fmu), "--stop", str(STOP), "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-4000:]
    fm = read_csv(out)
    assert sorted(fm) == sorted(header)
    d = {n: float(np.max(np.abs(fm[n] - binary[:, k]))) for k, n in enumerate(header)}
    # The same Gauss-Seidel loop through the same FMUs. Measured: 0 on every column.
    assert max(d.values()) < 1e-12, {k: v for k, v in d.items() if v >= 1e-12}
    theta_x = binary[:, header.index("theta_x")]
    assert np.max(np.abs(theta_x[binary[:, 0] >= 2.5])) < 0.05 * np.pi / 180  # it balances


SWEEP_GAIN = """
scenario = "balance"
controller = "{fmu}"
stop_time = 3.0
[[grid]]
name = "K_theta"
values = [-18.07, -12.0, -2.0]
"""


def test_a_sweep_of_the_controllers_gain_gives_the_binarys_table(venv, lqr_fmu, tmp_path):
    sweep = tmp_path / "gain.toml"
    sweep.write_text(SWEEP_GAIN.format(fmu=lqr_fmu))
    run_ballbot("sweep", sweep, "--out", tmp_path / "bin", "--jobs", "2", "--quiet", env=no_python_env())
    table = (tmp_path / "bin" / "runs.csv").read_text()
    p = py(venv, """
        import sys, ballbot_fmu
        df = ballbot_fmu.sweep({"scenario": "balance", "controller": sys.argv[1], "stop_time": 3.0,
                                "grid": [{"name": "K_theta", "values": [-18.07, -12.0, -2.0]}]},
                               jobs=2, out=sys.argv[2])
        print(df[["K_theta", "status", "settling_time_s"]].to_json(orient="records"))
    """, lqr_fmu, tmp_path / "wheel")
    assert (tmp_path / "wheel" / "runs.csv").read_text() == table
    rows = json.loads(p.stdout)
    assert [r["K_theta"] for r in rows] == [-18.07, -12.0, -2.0]
    # The nominal gain is the example's LQR: settled at 1.46 s as BalanceController's mode 2; a
    # sixth of it loses the station keeping (final position error above 5 cm).
    assert [r["status"] for r in rows] == ["ok", "ok", "failed"], rows
    assert round(rows[0]["settling_time_s"], 2) == 1.46
    # A mode for this controller (which has none) is refused by --check, naming it.
    bad = tmp_path / "mode.toml"
    bad.write_text(SWEEP_GAIN.format(fmu=lqr_fmu).replace('stop_time', 'mode = "lqr"\nstop_time'))
    ref = subprocess.run([str(ballbot_bin()), "sweep", str(bad), "--check", "--fmu-dir", str(loop_fmus())],
                         capture_output=True, text=True, timeout=120, env=no_python_env())
    assert ref.returncode == 1 and 'has no parameter "mode"' in ref.stderr, ref.stderr


# --- 5. a controller that does not fit ---------------------------------------------------------

@pytest.fixture(scope="module")
def typo_fmu(tmp_path_factory):
    """BallbotLqr with its input theta_x misspelt thetaX."""
    d = tmp_path_factory.mktemp("typo")
    src = (ROOT / "examples" / "python_controller" / "BallbotLqr.py").read_text()
    typo = src.replace('("theta_x", "rad")', '("thetaX", "rad")').replace("self.theta_x,", "self.thetaX,")
    typo = typo.replace("class BallbotLqr(", "class BallbotTypo(")
    assert typo.count("thetaX") == 2, "the example changed: update this test"
    (d / "BallbotTypo.py").write_text(typo)
    return build_pythonfmu(d / "BallbotTypo.py")


def test_a_misspelt_input_is_refused_with_the_closest_name(venv, typo_fmu, tmp_path):
    cmd = [str(ballbot_bin()), "scenario", "balance", "--controller", str(typo_fmu), "--fmu-dir", str(loop_fmus()),
           "--out", str(tmp_path / "bin")]
    ref = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=no_python_env())
    assert ref.returncode == 1
    assert "input thetaX" in ref.stderr and "the closest is theta_x" in ref.stderr, ref.stderr
    assert "--allow-unconnected thetaX" in ref.stderr
    assert not (tmp_path / "bin" / "balance.csv").exists(), "refused before the run"
    p = py(venv, """
        import sys, ballbot_fmu
        try:
            ballbot_fmu.run("balance", controller=sys.argv[1])
        except ballbot_fmu.BallbotError as e:
            print(e)
    """, typo_fmu)
    assert ref.stderr.strip() == f"ballbot: {p.stdout.strip()}"
    # Allowed, the run goes on with thetaX at 0 and the robot falls: the line says so.
    ok = subprocess.run(cmd + ["--allow-unconnected", "thetaX"], capture_output=True, text=True, timeout=120,
                        env=no_python_env())
    assert ok.returncode == 0, ok.stderr
    assert "fell at t = " in ok.stdout, ok.stdout


# --- 6. a controller without SpeedLoops ------------------------------------------------------

DIRECT = '''
"""An LQR that outputs the plant's wheel accelerations psi_ddot = J^-1 u, sampled every 8 ms."""
import math
from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real

K = (-18.07, -5.20, -3.53, -2.39)
KZ = (1.2910, 1.4318)
IN = ["theta_x", "omega_x", "y_k", "v_y", "theta_y", "omega_y", "x_k", "v_x", "theta_z", "omega_z"]


class DirectLqr(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for n in IN:
            setattr(self, n, 0.0)
            self.register_variable(Real(n, causality=Fmi2Causality.input))
        self.sample_period = 0.008
        self.register_variable(Real("sample_period", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        for i in (1, 2, 3):
            setattr(self, f"psi_ddot_{i}", 0.0)
            self.register_variable(Real(f"psi_ddot_{i}", causality=Fmi2Causality.output,
                                        variability=Fmi2Variability.discrete, initial=Fmi2Initial.exact))

    def do_step(self, t, h):
        lqr = lambda th, om, p, v: -(K[0] * th + K[1] * om + K[2] * p + K[3] * v)
        u = [lqr(self.theta_x, self.omega_x, self.y_k, self.v_y), lqr(self.theta_y, self.omega_y, self.x_k, self.v_x),
             -(KZ[0] * self.theta_z + KZ[1] * self.omega_z)]
        a = math.pi / 4
        for i in range(3):
            b = i * 2 * math.pi / 3
            row = (math.cos(a) * math.cos(b), math.cos(a) * math.sin(b), -math.sin(a))
            setattr(self, f"psi_ddot_{i + 1}", sum(r * x for r, x in zip(row, u)))
        return True
'''


def test_a_controller_that_outputs_psi_ddot_drives_the_plant_without_speed_loops(venv, tmp_path):
    (tmp_path / "DirectLqr.py").write_text(DIRECT)
    fmu = build_pythonfmu(tmp_path / "DirectLqr.py")
    run_ballbot("scenario", "balance", "--controller", fmu, "--stop", STOP, "--out", tmp_path / "bin",
                env=no_python_env())
    header, binary = exact_csv(tmp_path / "bin" / "balance.csv")
    # No SpeedLoops in the loop: none of its outputs is recorded.
    assert "psi_dot_ref_1" not in header and "psi_ddot_1" in header, header
    theta_x = binary[:, header.index("theta_x")]
    assert np.max(np.abs(theta_x)) <= 2.0 * np.pi / 180 + 1e-12
    assert np.max(np.abs(theta_x[binary[:, 0] >= 2.5])) < 0.05 * np.pi / 180, "it balances"
    cols, wheel, _ = run_in_wheel(venv, tmp_path / "wheel", scenario="balance", controller=str(fmu), stop_time=STOP)
    assert cols == header and wheel.tobytes() == binary.tobytes()


# --- 7. Dask from the wheel alone ----------------------------------------------------------------

def test_ballbot_dask_runs_on_a_local_cluster_from_the_wheel_alone(venv, lqr_fmu, tmp_path):
    sweep = tmp_path / "gain.toml"
    sweep.write_text(SWEEP_GAIN.format(fmu=lqr_fmu))
    run_ballbot("sweep", sweep, "--out", tmp_path / "local", "--jobs", "1", "--quiet", env=no_python_env())
    py(venv, """
        import sys
        from distributed import Client, LocalCluster
        from ballbot_dask import run_sweep
        if __name__ == "__main__":
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \\
                    Client(c) as client:
                results = run_sweep(sys.argv[1], chunks=3, out=sys.argv[2], client=client)
            assert [r.k for r in results] == [1, 2, 3]
    """, sweep, tmp_path / "dask", timeout=600)
    assert (tmp_path / "dask" / "runs.csv").read_bytes() == (tmp_path / "local" / "runs.csv").read_bytes()

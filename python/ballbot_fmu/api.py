"""The functions of the package: where its FMUs are, one scenario run, its summary, a sweep."""

from __future__ import annotations

import csv
import json
import os
import pathlib
import tempfile

import numpy as np

from . import FMUS, _native
from ._native import BallbotError


def _fmu_dir(fmi_version: int) -> pathlib.Path:
    if fmi_version == 2:
        return FMUS
    if fmi_version == 3:
        return FMUS / "fmi3"
    raise BallbotError(f"fmi_version={fmi_version!r}: the FMUs are FMI 2.0 or 3.0 (give 2 or 3)")


def fmu_names(fmi_version: int = 2) -> list[str]:
    """The model identifiers of the package's FMUs of that FMI version."""
    return sorted(p.stem for p in _fmu_dir(fmi_version).glob("*.fmu"))


def fmu_path(name: str, fmi_version: int = 2) -> str:
    """The path of the package's FMU `name` (a modelIdentifier: BallbotPlant, SpeedLoops,
    BalanceController, ...) of FMI version 2 or 3, for FMPy's simulate_fmu or any FMI tool."""
    path = _fmu_dir(fmi_version) / f"{name}.fmu"
    if not path.is_file():
        known = fmu_names(fmi_version)
        if not known:
            raise BallbotError(f"this ballbot_fmu has no FMUs in {path.parent}: it was not built as a wheel "
                               "(README, Python: build the FMUs, then the wheel)")
        raise BallbotError(f"no FMU named {name!r} (FMI {fmi_version}.0); known: {', '.join(known)}")
    return str(path)


def _table(columns, values: bytes, rows: int):
    return np.frombuffer(values, dtype=np.float64).reshape(rows, len(columns))


def _frame(columns, data: np.ndarray, attrs: dict, as_frame):
    """A DataFrame when pandas is there (or as_frame=True), else a dict of numpy arrays."""
    if as_frame is not False:
        try:
            import pandas as pd
        except ImportError:
            if as_frame:
                raise
        else:
            df = pd.DataFrame(data.copy(), columns=columns)
            df.attrs.update(attrs)
            return df
    return {c: data[:, k].copy() for k, c in enumerate(columns)}


def run(scenario: str = "balance", controller=None, plant_me: bool = False, params=None, stop_time=None,
        start_values=None, output_interval=None, *, fmi_version: int = 2, fmu_dir=None, step: float = 1e-3,
        controllers_me: bool = False, no_speed_loops: bool = False, allow_unconnected=(), plant: str = "planar",
        as_frame=None):
    """Runs a scenario of `ballbot list` through the FMUs in this process and returns its
    recording: a pandas DataFrame with the columns of `ballbot scenario`'s CSV (time first; units
    in df.attrs["units"]), or without pandas a dict of numpy arrays.

    controller: a controller FMU of yours in place of BalanceController (a PythonFMU one too; one
    that outputs psi_ddot_1..3 drives the plant without SpeedLoops). plant_me: the plant as Model
    Exchange. params: plant parameters, a file (as `ballbot identify -o` writes) or a dict by
    name. stop_time [s]. start_values: by variable name, `plant.X`/`controller.X` or a bare
    name (the plant's, else the controller's). output_interval [s] between rows (default 0.008).
    The rest as the command line's options: fmi_version 2 or 3 (the package's FMUs of that
    version), fmu_dir, step, controllers_me, no_speed_loops, allow_unconnected (input names).
    """
    params_file, params_map = None, None
    if isinstance(params, (str, os.PathLike)):
        params_file = os.fspath(params)
    elif params is not None:
        params_map = {str(k): float(v) for k, v in dict(params).items()}
    columns, values, rows, units = _native.run_scenario(
        scenario,
        fmu_dir=os.fspath(fmu_dir) if fmu_dir is not None else str(_fmu_dir(fmi_version)),
        controller=os.fspath(controller) if controller is not None else None,
        plant=str(plant),
        plant_me=bool(plant_me),
        controllers_me=bool(controllers_me),
        params_file=params_file,
        params=params_map,
        stop_time=None if stop_time is None else float(stop_time),
        start_values=None if start_values is None else {str(k): float(v) for k, v in dict(start_values).items()},
        step=float(step),
        output_interval=None if output_interval is None else float(output_interval),
        no_speed_loops=bool(no_speed_loops),
        allow_unconnected=[str(a) for a in allow_unconnected],
    )
    return _frame(columns, _table(columns, values, rows), {"units": units, "scenario": scenario}, as_frame)


def summary(recording, name: str | None = None) -> dict:
    """The README's metrics of a recording (a run's DataFrame or dict, or any table with our
    column names: time, theta_x, theta_y, theta_z, x_k, y_k; psi_dot_1..3 and the references if
    there): peak_tilt_deg, settling_time_s (None: not settled), final_position_error_m,
    final_heading_error_deg, peak_wheel_speed_rad_s, fell_at_s (None: it did not fall)."""
    columns = [str(c) for c in (recording.columns if hasattr(recording, "columns") else recording.keys())]
    if "time" not in columns:
        raise BallbotError("summary: the recording has no time column")
    columns.remove("time")
    columns.insert(0, "time")
    data = np.column_stack([np.asarray(recording[c], dtype=np.float64) for c in columns])
    if name is None:
        name = getattr(recording, "attrs", {}).get("scenario", "recording")
    return _native.summarize(name, columns, np.ascontiguousarray(data).tobytes(), data.shape[0])


def _read_runs(path: pathlib.Path, as_frame):
    """runs.csv: a DataFrame (exact floats), or a dict of numpy arrays."""
    if as_frame is not False:
        try:
            import pandas as pd
        except ImportError:
            if as_frame:
                raise
        else:
            return pd.read_csv(path, float_precision="round_trip", keep_default_na=False,
                               na_values={"settling_time_s": [""], "fall_time_s": [""]})
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in body]
        if name == "fell_over":
            out[name] = np.array([c == "true" for c in cells])
            continue
        try:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:
            out[name] = np.array(cells, dtype=object)
    return out


def sweep(file_or_dict, jobs=None, *, out=None, controller=None, fmu_dir=None, chunk=None, resume: bool = False,
          merge=None, check: bool = False, as_frame=None):
    """Runs a robustness sweep (docs/SWEEPS.md) in this process and returns the runs table
    (runs.csv: a DataFrame, or a dict of numpy arrays without pandas).

    file_or_dict: a SWEEP.toml, or a dict of the same keys (relative paths in it from the current
    directory). jobs: worker threads (default: the cores). out: where runs.csv, summary.md and
    the figures go (default: a temporary directory, removed after the table is read).
    controller: a controller FMU of yours (as `controller =` in the file). chunk=(k, n), resume,
    merge=[dirs]: as `ballbot sweep --chunk/--resume/--merge`. check=True runs nothing and
    returns the line `ballbot sweep --check` prints.
    """
    if isinstance(file_or_dict, dict):
        text = _native.toml_of_json(json.dumps(file_or_dict))
        file, base = "sweep dict", os.getcwd()
    else:
        text, file, base = None, os.fspath(file_or_dict), None
    if chunk is not None and not isinstance(chunk, str):
        k, n = chunk
        chunk = f"{k}/{n}"
    kw = dict(text=text, base_dir=base, jobs=None if jobs is None else int(jobs), chunk=chunk,
              resume=bool(resume), merge=[os.fspath(m) for m in merge or []],
              controller=os.fspath(controller) if controller is not None else None,
              fmu_dir=os.fspath(fmu_dir) if fmu_dir is not None else str(FMUS), check=bool(check))
    if check:
        return _native.sweep(file, out=None, **kw)
    if out is not None:
        _native.sweep(file, out=os.fspath(out), **kw)
        return _read_runs(pathlib.Path(out) / "runs.csv", as_frame)
    with tempfile.TemporaryDirectory(prefix="ballbot-sweep-") as tmp:
        _native.sweep(file, out=tmp, **kw)
        return _read_runs(pathlib.Path(tmp) / "runs.csv", as_frame)

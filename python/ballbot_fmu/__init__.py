"""The ballbot FMUs (FMI 2.0 and 3.0) and their co-simulation master, in one package.

    import ballbot_fmu
    df = ballbot_fmu.run("balance")                      # as `ballbot scenario balance`
    ballbot_fmu.summary(df)                              # peak tilt, settling time, ... (README)
    ballbot_fmu.fmu_path("BallbotPlant", fmi_version=2)  # the zip, for FMPy or any FMI tool
    ballbot_fmu.sweep("SWEEP.toml")                      # the runs table of a sweep

`python -m ballbot_fmu ...` (and the `ballbot` script) is the `ballbot` command line. The
functions run the package's FMUs unless `fmu_dir=` names others; the command line's default is
$FMU_DIR, else the package's. Errors raise BallbotError with the message the command line
prints. docs/PYTHON.md describes the API.
"""

import pathlib

from . import _native
from ._native import BallbotError

# The FMUs the wheel carries: fmus/<id>.fmu (FMI 2.0) and fmus/fmi3/<id>.fmu (FMI 3.0), the
# layout `cargo run --release -p fmu-build` writes.
FMUS = pathlib.Path(__file__).resolve().parent / "fmus"
_native.set_fmu_dir(str(FMUS))

__all__ = ["BallbotError", "FMUS", "fmu_names", "fmu_path", "run", "summary", "sweep"]


def __getattr__(name):
    # The functions (and numpy with them) load on first use, so that `python -m ballbot_fmu`
    # starts no thread before it installs its interrupt handling.
    if name in ("fmu_names", "fmu_path", "run", "summary", "sweep"):
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'ballbot_fmu' has no attribute {name!r}")

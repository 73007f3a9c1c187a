"""Run a `ballbot sweep` on a dask.distributed cluster (docs/SWEEPS.md, "On a Dask cluster").

The sweep file is split into n chunks; each chunk is one task that calls
`ballbot sweep SWEEP.toml --chunk k/n` on a worker and returns the chunk's table; the client
writes the tables and combines them with `ballbot sweep SWEEP.toml --merge ...`, which checks
them and writes the same runs.csv, summary.md and figures as a local run of the whole sweep
(run i's parameters depend only on the seed and i, so the table is the same byte for byte).

    from ballbot_dask import run_sweep
    run_sweep("examples/sweep_lqr_identified.toml", chunks=16, out="out/lqr_dask",
              scheduler="tcp://scheduler:8786")

Where the workers have the `ballbot-fmu` wheel installed (`pip install ballbot_fmu-*.whl`), each
task runs its chunk in-process through `ballbot_fmu.sweep` on the wheel's FMUs: nothing else to
copy. Otherwise (or with `ballbot=PATH`) every worker needs the `ballbot` binary and the three
FMUs at the paths given (or on PATH and in $FMU_DIR). Either way the sweep file, with the files
it names, must be at the same path as the client sees it.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass

__all__ = ["ChunkResult", "SweepFailed", "run_chunk", "run_sweep"]


class SweepFailed(RuntimeError):
    """A `ballbot sweep` call exited with an error (its stderr is the message)."""


@dataclass
class ChunkResult:
    k: int
    n: int
    table: bytes
    seconds: float
    worker_host: str


def _package():
    """The installed ballbot_fmu package, or None."""
    try:
        import ballbot_fmu
    except ImportError:
        return None
    return ballbot_fmu


def _sweep_in_process(what: str, file: str, **kw):
    """ballbot_fmu.sweep(file, **kw), its error as SweepFailed."""
    import ballbot_fmu

    try:
        return ballbot_fmu.sweep(file, **kw)
    except ballbot_fmu.BallbotError as e:
        raise SweepFailed(f"{what}: {e}") from None


def _ballbot(ballbot: str | os.PathLike | None) -> str:
    b = str(ballbot) if ballbot else (shutil.which("ballbot") or "ballbot")
    return b


def _call(cmd: list[str], what: str) -> subprocess.CompletedProcess:
    try:
        p = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError as e:
        raise SweepFailed(f"{what}: cannot start {cmd[0]}: {e}") from None
    if p.returncode != 0:
        raise SweepFailed(f"{what}: {' '.join(cmd)} exited with {p.returncode}:\n{p.stderr.strip()}")
    return p


def run_chunk(sweep_file: str, k: int, n: int, ballbot: str | None = None, fmu_dir: str | None = None,
              jobs: int = 1) -> dict:
    """Runs chunk k of n of the sweep here (on a worker) in a temporary directory and returns its
    table and timing as a plain dict (no class of this package travels back, so the workers need
    not have it installed). Runs on whatever machine calls it: this is the Dask task."""
    import socket

    start = time.perf_counter()
    what = f"chunk {k}/{n} on {socket.gethostname()}"
    with tempfile.TemporaryDirectory(prefix="ballbot-dask-") as tmp:
        if ballbot is None and _package() is not None:
            # The wheel on this worker: the chunk runs in this process on the wheel's FMUs.
            _sweep_in_process(what, str(sweep_file), chunk=(k, n), out=tmp, jobs=jobs, fmu_dir=fmu_dir)
        else:
            cmd = [_ballbot(ballbot), "sweep", str(sweep_file), "--chunk", f"{k}/{n}", "--out", tmp,
                   "--jobs", str(jobs), "--quiet"]
            if fmu_dir:
                cmd += ["--fmu-dir", str(fmu_dir)]
            _call(cmd, what)
        table = pathlib.Path(tmp, "runs.csv").read_bytes()
    return {"k": k, "n": n, "table": table, "seconds": time.perf_counter() - start,
            "worker_host": socket.gethostname()}


def run_sweep(sweep_file, chunks: int, out, client=None, scheduler: str | None = None,
              ballbot=None, fmu_dir=None, jobs_per_task: int = 1, merge_ballbot=None) -> list[ChunkResult]:
    """Runs the sweep as `chunks` Dask tasks and writes out/runs.csv, out/summary.md and the figures.

    The cluster is `client` (a distributed.Client), else a client of `scheduler` (an address such as
    "tcp://host:8786"). `ballbot` and `fmu_dir` are the paths on the workers (default: the installed
    ballbot_fmu package where there is one, else `ballbot` on their PATH and their $FMU_DIR);
    `merge_ballbot` the binary here (default: the package here, else `ballbot`). Returns the chunks'
    results (with the time each task took on its worker) in chunk order.
    """
    import sys

    import cloudpickle
    from distributed import Client

    # The task function travels by value: workers need the wheel (or the binary and the FMUs), not
    # this package.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    if chunks < 1:
        raise ValueError(f"chunks = {chunks}: must be at least 1")
    sweep_file = str(pathlib.Path(sweep_file).resolve())
    out = pathlib.Path(out)
    # Check and merge here: through the package when it is installed and no binary is named.
    here_in_process = merge_ballbot is None and ballbot is None and _package() is not None
    # A bad file is refused here, naming the field, before any task starts.
    if here_in_process:
        _sweep_in_process("check", sweep_file, check=True, fmu_dir=fmu_dir)
    else:
        check = [_ballbot(merge_ballbot or ballbot), "sweep", sweep_file, "--check"]
        _call(check + (["--fmu-dir", str(fmu_dir)] if fmu_dir else []), "check")
    import tomllib

    with open(sweep_file, "rb") as f:
        if tomllib.load(f).get("plant") == "both":
            raise ValueError(f'{sweep_file}: plant = "both" makes two tables; run it on the cluster once '
                             'with plant = "planar" and once with plant = "3d" (docs/SWEEPS.md)')
    own = None
    if client is None:
        if scheduler is None:
            raise ValueError("give a distributed.Client or a scheduler address")
        client = own = Client(scheduler)
    try:
        futures = [client.submit(run_chunk, sweep_file, k, chunks, None if ballbot is None else str(ballbot),
                                 None if fmu_dir is None else str(fmu_dir), jobs_per_task,
                                 key=f"ballbot-sweep-chunk-{k}-of-{chunks}-{os.getpid()}-{time.time_ns()}",
                                 pure=False)
                   for k in range(1, chunks + 1)]
        results = client.gather(futures)
    finally:
        if own is not None:
            own.close()
    results = sorted((ChunkResult(**r) for r in results), key=lambda r: r.k)
    out.mkdir(parents=True, exist_ok=True)
    chunk_dirs = []
    for r in results:
        d = out / "chunks" / f"{r.k}-of-{r.n}"
        d.mkdir(parents=True, exist_ok=True)
        (d / "runs.csv").write_bytes(r.table)
        chunk_dirs.append(str(d))
    if here_in_process:
        _sweep_in_process("merge", sweep_file, out=str(out), merge=chunk_dirs, fmu_dir=fmu_dir)
    else:
        cmd = [_ballbot(merge_ballbot or ballbot), "sweep", sweep_file, "--out", str(out), "--merge", *chunk_dirs]
        if fmu_dir:
            cmd += ["--fmu-dir", str(fmu_dir)]
        _call(cmd, "merge")
    return results

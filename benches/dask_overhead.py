"""What a Dask task adds to a chunk of a sweep, against running the same chunks locally.

A sweep of N short runs (the balance scenario for 0.05 s over N values of B_vk) is split into N
chunks; the bench times
  - the N `ballbot sweep --chunk k/N` calls one after another in this process (the local cost of a
    chunk: process start, loading the FMUs, the run, the table),
  - the merge of their tables,
  - the same N chunks as tasks of a dask.distributed LocalCluster of 2 single-threaded worker
    processes (python/ballbot_dask), twice,
and reports the Dask overhead per task: (wall time on 2 workers - merge) * 2 - the local total,
over N. Every Dask table is checked to equal the local one byte for byte.

Usage (after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`):
    .venv/bin/python benches/dask_overhead.py [--tasks 40]
Results: BENCHMARKS.md, section "Sweeps".
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))


def target_dir():
    t = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or "target")
    return t if t.is_absolute() else ROOT / t


def main():
    ap = argparse.ArgumentParser(description="Dask overhead per sweep task")
    ap.add_argument("--tasks", type=int, default=40)
    a = ap.parse_args()
    from distributed import Client, LocalCluster

    from ballbot_dask import run_sweep

    ballbot = str(target_dir() / "release" / "ballbot")
    fmus = os.environ.get("FMU_DIR") or str(target_dir() / "fmu")
    n = a.tasks
    d = pathlib.Path(tempfile.mkdtemp(prefix="dask_overhead"))
    sweep = d / "sweep.toml"
    sweep.write_text(
        'scenario = "balance"\nmode = "lqr"\nstop_time = 0.05\n'
        f'[[grid]]\nname = "B_vk"\nfrom = 1.0\nto = 15.0\nsteps = {n}\n'
    )
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        subprocess.run([ballbot, "sweep", str(sweep), "--chunk", f"{k}/{n}", "--out", str(d / f"c{k}"),
                        "--jobs", "1", "--quiet", "--fmu-dir", fmus], check=True, capture_output=True)
    local = time.perf_counter() - t0
    t0 = time.perf_counter()
    subprocess.run([ballbot, "sweep", str(sweep), "--out", str(d / "merged"), "--fmu-dir", fmus, "--merge",
                    *[str(d / f"c{k}") for k in range(1, n + 1)]], check=True, capture_output=True)
    merge = time.perf_counter() - t0
    print(f"{n} chunks one after another: {local:.2f} s ({local / n * 1e3:.0f} ms each); merge {merge:.2f} s")
    reference = (d / "merged" / "runs.csv").read_bytes()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.submit(lambda: 1).result()
        for rep in range(2):
            t0 = time.perf_counter()
            run_sweep(sweep, n, d / f"dask{rep}", client=client, ballbot=ballbot, fmu_dir=fmus)
            wall = time.perf_counter() - t0
            if (d / f"dask{rep}" / "runs.csv").read_bytes() != reference:
                sys.exit("the Dask table differs from the local one")
            per_task = ((wall - merge) * 2 - local) / n
            print(f"Dask, {n} tasks on 2 workers: {wall:.2f} s, table identical; overhead per task {per_task * 1e3:.0f} ms")


if __name__ == "__main__":
    main()

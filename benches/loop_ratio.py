"""Cost of one full balance scenario in our master against the same loop driven from FMPy.

Runs, alternately and `--reps` times each, in this one process's session:
    ballbot scenario balance --stop T                (Rust master, the FMUs through the C ABI)
    python examples/fmpy_loop.py --stop T            (FMPy's FMU2Slave, same Gauss-Seidel loop)
each as a fresh process (wall clock with time.perf_counter, so process start, unpacking the FMUs
and writing the CSV are included in both; ours also writes the SVG plot), and prints the medians
and their ratio. Also times FMPy's loop inside this process (interpreter start and imports
excluded) to show what the process start costs. On a machine with slow phases, the ratio per
repetition (FMPy over the mean of our runs just before and just after it) and the ratio of the
fastest runs are steadier than the ratio of the medians; all three are printed.

Usage (after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`):
    .venv/bin/python benches/loop_ratio.py [--stop 60] [--reps 5] [--before BIN --before-fmu-dir DIR]
`--before` adds another ballbot binary (with its own FMUs), an earlier version say, to the same
rounds; each run is checked to write the same CSV rows as ours (`--output-interval` of 8 ms).
Results: BENCHMARKS.md, section "FMUs and the co-simulation loop".
"""

import argparse
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
import fmpy_loop  # noqa: E402


def target_dir():
    t = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or "target")
    return t if t.is_absolute() else ROOT / t


def machine():
    model = "unknown"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except FileNotFoundError:
        pass
    return f"{model}, nproc {os.cpu_count()}, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def values(csv_path):
    """The CSV's rows as numbers (the two versions may spell a number differently)."""
    with open(csv_path) as f:
        next(f)
        return [[float(x) for x in line.split(",")] for line in f]


def timed(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed:\n{p.stderr[-3000:]}")
    return dt


def main():
    ap = argparse.ArgumentParser(description="ballbot master vs FMPy loop, same run")
    ap.add_argument("--stop", type=float, default=60.0)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--fmu-dir", default=os.environ.get("FMU_DIR") or str(target_dir() / "fmu"))
    ap.add_argument("--ballbot", default=os.environ.get("BALLBOT_BIN") or str(target_dir() / "release" / "ballbot"))
    ap.add_argument("--before", help="an earlier ballbot binary to time in the same rounds")
    ap.add_argument("--before-fmu-dir", help="the FMUs of --before (default: --fmu-dir)")
    a = ap.parse_args()
    for f in ["BallbotPlant.fmu", "SpeedLoops.fmu", "BalanceController.fmu"]:
        if not (pathlib.Path(a.fmu_dir) / f).is_file():
            sys.exit(f"{f} not in {a.fmu_dir}: run `cargo run --release -p fmu-build` first")
    if not pathlib.Path(a.ballbot).is_file():
        sys.exit(f"no ballbot binary at {a.ballbot}: run `cargo build --release --bin ballbot` first")

    ours, ours_after, fmpy, fmpy_in, before = [], [], [], [], []
    ratios, ratios_in = [], []
    with tempfile.TemporaryDirectory(prefix="loop_ratio") as d:
        for r in range(a.reps):
            ours.append(timed([a.ballbot, "scenario", "balance", "--stop", str(a.stop), "--fmu-dir", a.fmu_dir, "--out", d]))
            if a.before:
                ours_rows = values(f"{d}/balance.csv")
                os.remove(f"{d}/balance.csv")
                os.remove(f"{d}/balance.svg")
                before.append(timed([a.before, "scenario", "balance", "--stop", str(a.stop), "--fmu-dir", a.before_fmu_dir or a.fmu_dir, "--out", d]))
                if values(f"{d}/balance.csv") != ours_rows:
                    sys.exit("--before wrote other results than ours")
            os.remove(f"{d}/balance.csv")
            os.remove(f"{d}/balance.svg")
            fmpy.append(timed([sys.executable, str(ROOT / "examples" / "fmpy_loop.py"), "--stop", str(a.stop), "--fmu-dir", a.fmu_dir, "--out", f"{d}/fmpy.csv"]))
            t0 = time.perf_counter()
            fmpy_loop.run_loop(a.fmu_dir, stop=a.stop)
            fmpy_in.append(time.perf_counter() - t0)
            # Ours once more right after FMPy: each repetition's ratio is FMPy's time over the
            # mean of the two runs of ours around it, so a slow phase of the machine that hits
            # one repetition moves both sides of its ratio.
            ours_after.append(timed([a.ballbot, "scenario", "balance", "--stop", str(a.stop), "--fmu-dir", a.fmu_dir, "--out", d]))
            os.remove(f"{d}/balance.csv")
            os.remove(f"{d}/balance.svg")
            around = (ours[-1] + ours_after[-1]) / 2
            ratios.append(fmpy[-1] / around)
            ratios_in.append(fmpy_in[-1] / around)
            print(f"rep {r + 1}: ballbot {ours[-1]:.3f} s, fmpy_loop.py {fmpy[-1]:.3f} s, fmpy in-process {fmpy_in[-1]:.3f} s", flush=True)
    mo, mf, mi = statistics.median(ours), statistics.median(fmpy), statistics.median(fmpy_in)
    steps = round(a.stop / 1e-3)
    print(f"machine: {machine()}")
    print(f"{a.stop:g} s balance scenario, 1 ms base step ({steps} plant steps), {a.reps} repetitions, medians:")
    print(f"  ballbot scenario balance : {mo:.3f} s  ({mo / steps * 1e6:.2f} us per base step)")
    print(f"  examples/fmpy_loop.py    : {mf:.3f} s  ({mf / steps * 1e6:.2f} us per base step)")
    print(f"  FMPy loop in-process     : {mi:.3f} s")
    print(f"  ratio FMPy / ballbot     : {mf / mo:.1f} (process to process), {mi / mo:.1f} (in-process FMPy)")
    print(f"  per repetition           : {statistics.median(ratios):.1f} (median of FMPy / our runs around it; "
          f"{min(ratios):.1f}-{max(ratios):.1f}), {statistics.median(ratios_in):.1f} in-process")
    print(f"  best runs                : {min(fmpy) / min(ours + ours_after):.1f} (fastest FMPy / fastest ours)")
    if before:
        mb = statistics.median(before)
        print(f"  --before ({a.before})   : {mb:.3f} s  ({mb / steps * 1e6:.2f} us per base step), {mb / mo:.1f} x ours")


if __name__ == "__main__":
    main()

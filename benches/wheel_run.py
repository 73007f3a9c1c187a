"""The wheel against the binary: `ballbot_fmu.run("balance")` in a Python process against
`ballbot scenario balance` (a process of its own, which also writes the CSV, SVG and replay
page), plus what installing the wheel costs (docs/PYTHON.md, "Costs").

Alternating, `--reps` times each: (a) run("balance") in one warm interpreter (the first call of
the process is reported apart: it loads the FMUs' libraries once); (b) the binary as a user
calls it; (c) `python -m ballbot_fmu scenario balance` (interpreter start, import, the same run
and files). Then the wheel's size and the time of `pip install` into a fresh venv (numpy from
pip's cache; best of --installs).

Usage (after `bash .ci/wheel` and `cargo build --release --bin ballbot`):
    .venv/bin/python benches/wheel_run.py [--reps 15] [--installs 3]
Results: BENCHMARKS.md, section "The Python wheel".
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")

IN_PROCESS = """
import sys, time, ballbot_fmu
t = time.perf_counter(); ballbot_fmu.run("balance"); first = time.perf_counter() - t
times = []
for _ in range(int(sys.argv[1])):
    t = time.perf_counter(); ballbot_fmu.run("balance"); times.append(time.perf_counter() - t)
print(first, *times)
"""


def wall(cmd, **kw) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, **kw)
    return time.perf_counter() - t


def ms(xs):
    return f"median {1e3 * statistics.median(xs):.1f} ms (min {1e3 * min(xs):.1f}, max {1e3 * max(xs):.1f}, n = {len(xs)})"


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--reps", type=int, default=15)
    a.add_argument("--installs", type=int, default=3)
    args = a.parse_args()
    wheel = sorted((TARGET / "wheels").glob("ballbot_fmu-*.whl"))[-1]
    binary = TARGET / "release" / "ballbot"
    with tempfile.TemporaryDirectory(prefix="wheel-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        installs = []
        for k in range(args.installs):
            v = tmp / f"venv{k}"
            subprocess.run([sys.executable, "-m", "venv", str(v)], check=True)
            installs.append(wall([str(v / "bin" / "python"), "-m", "pip", "install", "--quiet",
                                  "--disable-pip-version-check", str(wheel)]))
        py = tmp / "venv0" / "bin" / "python"
        env = {k: v for k, v in os.environ.items() if k not in ("FMU_DIR", "CARGO_TARGET_DIR")}
        cli, module, in_process, first = [], [], [], []
        for _ in range(args.reps):
            cli.append(wall([str(binary), "scenario", "balance", "--fmu-dir", str(TARGET / "fmu"),
                             "--out", str(tmp / "cli")], env=env))
            module.append(wall([str(py), "-m", "ballbot_fmu", "scenario", "balance", "--out", str(tmp / "module")],
                               env=env))
        p = subprocess.run([str(py), "-c", IN_PROCESS, str(args.reps)], check=True, capture_output=True, text=True,
                           env=env, cwd=tmp)
        xs = [float(x) for x in p.stdout.split()]
        first, in_process = [xs[0]], xs[1:]
    print(f"wheel {wheel.name}: {wheel.stat().st_size / 1e6:.2f} MB")
    print(f"pip install of the wheel into a fresh venv: best {min(installs):.2f} s of {len(installs)} "
          f"({', '.join(f'{x:.2f}' for x in installs)} s)")
    print(f"ballbot_fmu.run('balance'), warm interpreter: {ms(in_process)}; first call {1e3 * first[0]:.1f} ms")
    print(f"ballbot scenario balance (binary, CSV+SVG+HTML): {ms(cli)}")
    print(f"python -m ballbot_fmu scenario balance: {ms(module)}")


if __name__ == "__main__":
    main()

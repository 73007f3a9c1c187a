"""Size and load time of the replay page of a 60 s run at 125 Hz (docs/VIEWER.md).

Makes `ballbot scenario push --stop 60` (7501 rows, the push columns included) and, as the anchor
measured in the same rounds, the page of a one-row recording (the same script and scene with no
data to speak of). Then, alternately and `--reps` times each, opens each page in a fresh headless
Chromium (Debian's, empty profile, the flags of the browser tests) and reads the page's own clock
(`ballbotView.timing`, milliseconds since the navigation started): when its script starts, when
the data are decoded, when the scene is built, when the first frame is drawn. A second load of the
same page in the same browser ("warm": compiled script and shaders cached) follows each cold one.

Usage (after `cargo run --release -p fmu-build` and `cargo build --release --bin ballbot`):
    .venv/bin/python benches/viewer_load.py [--reps 7]
Results: BENCHMARKS.md, section "The replay page".
"""

import argparse
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from viewer_helpers import Browser  # noqa: E402

STAGES = ["script", "data", "scene", "plots", "firstFrame"]


def target_dir():
    t = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or "target")
    return t if t.is_absolute() else ROOT / t


def machine():
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    chromium = subprocess.run(["/usr/bin/chromium", "--version"], capture_output=True, text=True).stdout.strip()
    return f"{os.cpu_count()} CPU {cpu}, {platform.system()} {platform.release()}, {chromium}, load {os.getloadavg()[0]:.1f}"


def pages(work):
    ballbot = target_dir() / "release" / "ballbot"
    fmus = target_dir() / "fmu"
    subprocess.run(
        [str(ballbot), "scenario", "push", "--stop", "60", "--out", str(work), "--fmu-dir", str(fmus)],
        check=True,
        capture_output=True,
    )
    one = work / "one_row.csv"
    one.write_text('"time","theta_x","theta_y","theta_z","x_k","y_k"\n0,0.0349,0,0,0,0\n')
    subprocess.run([str(ballbot), "view", str(one)], check=True, capture_output=True)
    return {"60 s run": work / "push.html", "one row (anchor)": work / "one_row.html"}


def load(path):
    b = Browser()
    try:
        cold = b.open(path)
        assert not cold.errors and not cold.requests, (cold.errors, cold.requests)
        t_cold = cold.evaluate("ballbotView.timing")
        warm = b.open(path)
        t_warm = warm.evaluate("ballbotView.timing")
        return t_cold, t_warm
    finally:
        b.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        work = pathlib.Path(d)
        ps = pages(work)
        print(machine())
        for name, p in ps.items():
            print(f"{name}: {p.stat().st_size / 1e6:.3f} MB ({p.stat().st_size} bytes)")
        runs = {(name, kind): [] for name in ps for kind in ("cold", "warm")}
        for _ in range(args.reps):
            for name, p in ps.items():
                cold, warm = load(p)
                runs[(name, "cold")].append(cold)
                runs[(name, "warm")].append(warm)
        print(f"\nmilliseconds since navigation start, median (min-max) of {args.reps}:")
        print(f"{'page':<18} {'load':<5} " + " ".join(f"{s:>20}" for s in STAGES))
        for (name, kind), rs in runs.items():
            cells = []
            for s in STAGES:
                v = [r[s] for r in rs]
                cells.append(f"{statistics.median(v):6.0f} ({min(v):4.0f}-{max(v):4.0f})")
            print(f"{name:<18} {kind:<5} " + " ".join(f"{c:>20}" for c in cells))


if __name__ == "__main__":
    main()

"""The ballbot's three-FMU loop wired by hand with FMPy's low-level FMU2Slave.

Same algorithm as our `ballbot` master's default (Gauss-Seidel, src/master/system.rs):

- components in the order controller, speed_loops, plant; an input takes the one output of the
  same name in another component (wiring by name);
- a component with a `sample_period` parameter steps with that period (the controller: 8 ms),
  the others at the base step (1 ms); a component due at t = n*h reads the newest outputs of the
  others, steps, and its outputs are seen at once by the components after it;
- start values are set in initialization mode; before leaving it, each component (in order) gets
  the outputs known so far (those of the components initialized before it, zeros otherwise);
- every `record_every`-th communication point is recorded, rows at (n+1)*h after the step.

Usage:
    python examples/fmpy_loop.py --fmu-dir target/fmu --stop 10 --out out/fmpy_balance.csv
    python examples/fmpy_loop.py --controller BallbotLqr.fmu ...   # your own controller FMU
    python examples/fmpy_loop.py --plant 3d ...   # the fully coupled 3-D plant, BallbotPlant3D.fmu

The CSV has FMPy's header ("time","name",...), one column per output (prefixed by the component,
"plant.x", only where two components have an output of that name), like `ballbot scenario`.
"""

import argparse
import csv
import math
import os
import pathlib
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]


def default_fmu_dir():
    """$FMU_DIR, else $CARGO_TARGET_DIR/fmu, else <repo>/target/fmu (where fmu-build writes)."""
    if os.environ.get("FMU_DIR"):
        return pathlib.Path(os.environ["FMU_DIR"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or "target")
    return (target if target.is_absolute() else ROOT / target) / "fmu"


class Component:
    """One FMU instance with its variables by name."""

    def __init__(self, name, path, start):
        if not pathlib.Path(path).is_file():
            raise FileNotFoundError(f"{name}: no FMU at {path}")
        self.name = name
        self.md = read_model_description(str(path))
        if self.md.coSimulation is None:
            raise ValueError(f"{name}: {path} has no Co-Simulation interface")
        self.vars = {v.name: v for v in self.md.modelVariables}
        for k in start:
            if k not in self.vars:
                raise KeyError(f"{name}: {path} has no variable {k!r}")
        self.start = start
        self.unzip = extract(str(path))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        # Real outputs, sorted by name (the column order of our master's recording).
        self.outputs = sorted(v.name for v in self.md.modelVariables if v.causality == "output" and v.type == "Real")
        self.out_vrs = [self.vars[n].valueReference for n in self.outputs]
        self.values = [0.0] * len(self.outputs)
        self.in_vrs = []  # filled by wire()
        self.sources = []  # (component, output index) per entry of in_vrs
        sp = self.vars.get("sample_period")
        self.period = float(start.get("sample_period", sp.start)) if sp is not None and sp.causality == "parameter" else None

    def set_start_values(self):
        for k, x in self.start.items():
            v = self.vars[k]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(x)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(round(x))])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [x != 0])
            else:
                raise TypeError(f"{self.name}.{k}: cannot set a {v.type}")

    def apply_inputs(self):
        if self.in_vrs:
            self.fmu.setReal(self.in_vrs, [c.values[k] for c, k in self.sources])

    def read_outputs(self):
        self.values = list(self.fmu.getReal(self.out_vrs))
        for n, x in zip(self.outputs, self.values):
            if not math.isfinite(x):
                raise FloatingPointError(f"{self.name}: output {n} is {x}")

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def wire(comps):
    """Each Real input takes the one output of the same name in another component."""
    for c in comps:
        for v in c.md.modelVariables:
            if v.causality != "input" or v.type != "Real":
                continue
            src = [(o, o.outputs.index(v.name)) for o in comps if o is not c and v.name in o.outputs]
            if len(src) > 1:
                raise ValueError(f"input {c.name}.{v.name} is ambiguous: outputs in {[o.name for o, _ in src]}")
            if src:
                c.in_vrs.append(v.valueReference)
                c.sources.append(src[0])


def columns(comps):
    count = {}
    for c in comps:
        for n in c.outputs:
            count[n] = count.get(n, 0) + 1
    return [f"{c.name}.{n}" if count[n] > 1 else n for c in comps for n in c.outputs]


PLANTS = {"planar": "BallbotPlant.fmu", "3d": "BallbotPlant3D.fmu"}


def run_loop(fmu_dir, stop=10.0, step=1e-3, theta_x=2.0 * math.pi / 180, theta_y=0.0, mode=2, controller=None, record_every=8, plant="planar"):
    """Runs the loop; returns (column names, rows [time, values...]). `plant` is "planar" or
    "3d": both plant FMUs take the initial tilt as the start value of theta_x, theta_y."""
    fmu_dir = pathlib.Path(fmu_dir)
    plant_start = {"theta_x": theta_x}
    if theta_y:
        plant_start["theta_y"] = theta_y
    # A controller of your own gets no parameters (as `ballbot scenario --controller`).
    ctrl_start = {} if controller else {"mode": mode}
    comps = [
        Component("controller", controller or fmu_dir / "BalanceController.fmu", ctrl_start),
        Component("speed_loops", fmu_dir / "SpeedLoops.fmu", {}),
        Component("plant", fmu_dir / PLANTS[plant], plant_start),
    ]
    try:
        wire(comps)
        every = []
        for c in comps:
            if c.period is None:
                every.append(1)
                continue
            n = round(c.period / step)
            if n < 1 or abs(n * step - c.period) > 1e-9 * max(c.period, 1.0):
                raise ValueError(f"{c.name}: sample_period {c.period} s is not a whole multiple of {step} s")
            every.append(n)
        for c in comps:
            c.fmu.instantiate()
            c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            c.fmu.enterInitializationMode()
            c.set_start_values()
        for c in comps:
            c.apply_inputs()
            c.fmu.exitInitializationMode()
            c.read_outputs()
        rows = [[0.0] + [x for c in comps for x in c.values]]
        steps = round(stop / step)
        for n in range(steps):
            t = n * step  # integer step counting, never accumulated
            for c, e in zip(comps, every):
                if n % e:
                    continue
                c.apply_inputs()
                c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=e * step)
                c.read_outputs()
            if (n + 1) % record_every == 0:
                rows.append([(n + 1) * step] + [x for c in comps for x in c.values])
        return columns(comps), rows
    finally:
        for c in comps:
            try:
                c.free()
            except Exception as e:  # an FMU that failed to instantiate has nothing to free
                print(f"fmpy_loop: freeing {c.name}: {e}", file=sys.stderr)


def write_csv(path, cols, rows):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONE, lineterminator="\n")
        f.write(",".join(f'"{c}"' for c in ["time"] + cols) + "\n")
        for r in rows:
            w.writerow([repr(x) for x in r])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu-dir", default=str(default_fmu_dir()), help="directory with BallbotPlant.fmu (or BallbotPlant3D.fmu), SpeedLoops.fmu, BalanceController.fmu")
    p.add_argument("--stop", type=float, default=10.0, help="stop time [s]")
    p.add_argument("--step", type=float, default=1e-3, help="base communication step [s]")
    p.add_argument("--theta-x-deg", type=float, default=2.0, help="initial tilt about x [deg]")
    p.add_argument("--theta-y-deg", type=float, default=0.0, help="initial tilt about y [deg]")
    p.add_argument("--mode", type=int, default=2, help="BalanceController mode (1 PD, 2 LQR, 3 two-loop, 4 double loop)")
    p.add_argument("--controller", help="a controller FMU of your own instead of BalanceController.fmu")
    p.add_argument("--record-every", type=int, default=8, help="record every n-th communication point")
    p.add_argument("--plant", choices=sorted(PLANTS), default="planar", help="the plant FMU: planar (BallbotPlant) or 3d (BallbotPlant3D)")
    p.add_argument("--out", default="out/fmpy_loop.csv", help="CSV file to write")
    a = p.parse_args(argv)
    cols, rows = run_loop(
        a.fmu_dir,
        stop=a.stop,
        step=a.step,
        theta_x=math.radians(a.theta_x_deg),
        theta_y=math.radians(a.theta_y_deg),
        mode=a.mode,
        controller=a.controller,
        record_every=a.record_every,
        plant=a.plant,
    )
    write_csv(a.out, cols, rows)
    k = cols.index("theta_x")
    print(f"written: {a.out} ({len(rows)} rows, final theta_x {math.degrees(rows[-1][k + 1]):.4f} deg)")


if __name__ == "__main__":
    main()

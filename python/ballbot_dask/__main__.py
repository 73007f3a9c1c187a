"""python -m ballbot_dask SWEEP.toml --chunks N --out DIR (--scheduler ADDR | --local-workers W)"""

import argparse
import sys
import time

from . import SweepFailed, run_sweep


def main(argv=None) -> int:
    a = argparse.ArgumentParser(prog="python -m ballbot_dask", description=__doc__)
    a.add_argument("sweep_file")
    a.add_argument("--chunks", type=int, required=True, help="number of tasks")
    a.add_argument("--out", required=True, help="output directory (runs.csv, summary.md, figures)")
    where = a.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="address of a running scheduler, e.g. tcp://host:8786")
    where.add_argument("--local-workers", type=int, help="start a LocalCluster of this many workers")
    a.add_argument("--ballbot", help="the ballbot binary on the workers (default: on their PATH)")
    a.add_argument("--fmu-dir", help="the FMU directory on the workers (default: their $FMU_DIR)")
    a.add_argument("--jobs-per-task", type=int, default=1, help="threads of each task's ballbot")
    args = a.parse_args(argv)
    start = time.perf_counter()
    try:
        if args.local_workers:
            from distributed import Client, LocalCluster

            with LocalCluster(n_workers=args.local_workers, threads_per_worker=1, processes=True) as cluster, \
                    Client(cluster) as client:
                results = run_sweep(args.sweep_file, args.chunks, args.out, client=client, ballbot=args.ballbot,
                                    fmu_dir=args.fmu_dir, jobs_per_task=args.jobs_per_task)
        else:
            results = run_sweep(args.sweep_file, args.chunks, args.out, scheduler=args.scheduler,
                                ballbot=args.ballbot, fmu_dir=args.fmu_dir, jobs_per_task=args.jobs_per_task)
    except SweepFailed as e:
        print(f"ballbot_dask: {e}", file=sys.stderr)
        return 1
    wall = time.perf_counter() - start
    busy = sum(r.seconds for r in results)
    print(f"{len(results)} tasks in {wall:.1f} s (tasks busy {busy:.1f} s in all); written: {args.out}/runs.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())

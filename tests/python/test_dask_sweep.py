"""The Dask path of `ballbot sweep` (python/ballbot_dask): a sweep split into chunks run as tasks on a
LocalCluster of 2 worker processes gives the local run's table byte for byte, and its summary; a
bad sweep file comes back as an error naming the field."""

import pathlib
import sys
import time

import pytest
from distributed import Client, LocalCluster

from interop_helpers import ROOT, ballbot_bin, loop_fmus, run_ballbot

sys.path.insert(0, str(ROOT / "python"))
from ballbot_dask import SweepFailed, run_sweep  # noqa: E402

SWEEP = """
scenario = "push"
mode = "lqr"
stop_time = 3.0
seed = 11

[monte_carlo]
runs = 24

[[monte_carlo.parameter]]
name = "B_vk"
distribution = "uniform"
low = 0.5
high = 20.0

[[monte_carlo.parameter]]
name = "added_mass"
distribution = "log-normal"
median = 0.8
sigma = 0.7
max = 6.0
"""


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as c:
        yield c


def test_dask_table_equals_the_local_table_byte_for_byte(client, tmp_path):
    sweep = tmp_path / "mc.toml"
    sweep.write_text(SWEEP)
    local = tmp_path / "local"
    t0 = time.perf_counter()
    run_ballbot("sweep", sweep, "--out", local, "--jobs", "2", "--quiet")
    t_local = time.perf_counter() - t0
    dask_out = tmp_path / "dask"
    t0 = time.perf_counter()
    results = run_sweep(sweep, chunks=5, out=dask_out, client=client, ballbot=ballbot_bin(), fmu_dir=loop_fmus())
    t_dask = time.perf_counter() - t0
    assert [r.k for r in results] == [1, 2, 3, 4, 5]
    table = (local / "runs.csv").read_bytes()
    assert table.count(b"\n") == 25
    assert (dask_out / "runs.csv").read_bytes() == table
    assert (dask_out / "summary.md").read_bytes() == (local / "summary.md").read_bytes()
    # The chunks are the table's slices, in order.
    body = b"".join(r.table.split(b"\n", 1)[1] for r in results)
    assert body == table.split(b"\n", 1)[1]
    print(f"local {t_local:.2f} s, dask {t_dask:.2f} s for 5 tasks")


def test_a_bad_sweep_is_an_error_naming_the_field(client, tmp_path):
    sweep = tmp_path / "bad.toml"
    sweep.write_text(SWEEP.replace('name = "B_vk"', 'name = "B_xx"'))
    with pytest.raises(SweepFailed, match=r"(?s)check: .*monte_carlo.parameter\[0\] \(B_xx\)"):
        run_sweep(sweep, chunks=2, out=tmp_path / "out", client=client, ballbot=ballbot_bin(), fmu_dir=loop_fmus())
    # Refused on the client: no task ran, nothing was written.
    assert not (tmp_path / "out").exists()

"""Sweeps: resumable JSON-lines results, local process pool and a real local Dask cluster."""

import concurrent.futures as cf
import json

import pytest

from ddecont.simulate import read_results, run_sweep, sweep_points
from ddecont.simulate.sweep import run_point

COMMON = dict(state="ring", N=10, t_end=4.0, mean_field=True, snapshots=0)


class CountingExecutor(cf.ThreadPoolExecutor):
    def __init__(self):
        super().__init__(max_workers=2)
        self.submitted = 0

    def submit(self, fn, *a, **k):
        self.submitted += 1
        return super().submit(fn, *a, **k)


def test_resume_skips_finished_runs_and_survives_a_torn_line(tmp_path):
    path = tmp_path / "res.jsonl"
    pts = sweep_points([1.0, 2.0], [0.5], seeds=[0, 1], **COMMON)
    ex = CountingExecutor()
    first = run_sweep(pts[:2], path, executor=ex, progress=False)
    assert ex.submitted == 2 and len(first) == 2
    with open(path, "a") as fh:                  # an interrupted write
        fh.write('{"key": "trunc')
    ex2 = CountingExecutor()
    recs = run_sweep(pts, path, executor=ex2, progress=False)
    assert ex2.submitted == 2                    # only the two new points ran
    assert [r["point"]["a"] for r in recs] == [p["a"] for p in pts]
    lines = path.read_text().splitlines()
    assert len(lines) == 4 and all(json.loads(x) for x in lines)
    # the results are those of an independent single run
    direct = run_point(pts[3])
    assert recs[3]["growth_rate"] == direct["growth_rate"]
    ex3 = CountingExecutor()
    run_sweep(pts, path, executor=ex3, progress=False)
    assert ex3.submitted == 0
    ex.shutdown(); ex2.shutdown(); ex3.shutdown()


def test_errors_are_recorded_not_raised(tmp_path):
    path = tmp_path / "res.jsonl"
    pts = [dict(COMMON, state="rotating", a=1.0, tau=0.5, seed=0)]   # does not exist
    with cf.ThreadPoolExecutor(1) as ex:
        recs = run_sweep(pts, path, executor=ex, progress=False)
    assert recs[0]["status"] == "error" and "StateDoesNotExist" in recs[0]["error"]
    assert read_results(path)[0]["status"] == "error"


def test_local_process_pool_default(tmp_path):
    path = tmp_path / "res.jsonl"
    pts = sweep_points([1.0], [0.5, 0.6], **COMMON)
    recs = run_sweep(pts, path, max_workers=2, progress=False)
    assert [r["status"] for r in recs] == ["ok", "ok"]
    assert [r["parameters"]["tau"] for r in recs] == [0.5, 0.6]


def test_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    path = tmp_path / "res.jsonl"
    pts = sweep_points([1.0, 3.243], [0.5], seeds=[0, 1], **COMMON)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        recs = run_sweep(pts, path, executor=client.get_executor(), progress=False)
    assert len(recs) == 4 and all(r["status"] == "ok" for r in recs)
    assert len(read_results(path)) == 4
    assert recs[0]["growth_rate"] == run_point(pts[0])["growth_rate"]

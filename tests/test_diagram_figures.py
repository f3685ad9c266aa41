"""The diagram's figures drawn in parallel worker processes: the same files as drawn serially,
failures reported as serially (type, message, exit code), and the serial path where there is
one core or no ``fork``."""

import itertools
import math
import os
import signal
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from _diagram_synthetic import BOUND, RING, synthetic_curve, synthetic_diagram  # noqa: E402

from ddecont import plotting  # noqa: E402
from ddecont._io import OutputError  # noqa: E402
from ddecont.models.swarm.diagram import stability_diagram  # noqa: E402
from ddecont.plotting import workers  # noqa: E402

NAMES = ("stability_diagram", "appendix_zoom", "frequencies")
needs_fork = pytest.mark.skipif(not workers.can_fork(), reason="no fork start method here")


@pytest.fixture(autouse=True)
def no_hang():
    """A test that would wait for a worker forever fails after 120 s instead."""
    def boom(*_):
        raise TimeoutError("a figure worker hung")
    old = signal.signal(signal.SIGALRM, boom)
    signal.alarm(120)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def diagram():
    return synthetic_diagram()


def _spectrum(peak):
    om = np.linspace(0.0, 2.0 * peak, 81)
    return {"omega": om.tolist(), "P": np.exp(-((om - peak) / 0.1) ** 2).tolist()}


@pytest.fixture(scope="module")
def spectra():
    """Fig. 2 overlay records on the synthetic lines (omega_c = 0.5 + 0.1 a, omega_1 = 0.3 a)."""
    a_r, a_t = 3.243, 3.5
    return [{"state": "ring", "a": a_r, "tau": RING(a_r), "omega_c": 0.5 + 0.1 * a_r,
             "peak_frequency": 0.5 + 0.1 * a_r, "predicted": 0.5 + 0.1 * a_r,
             "resolution": 0.02, "spectrum": _spectrum(0.5 + 0.1 * a_r)},
            {"state": "rotating", "a": a_t, "tau": BOUND(a_t) + 0.05,
             "peak_frequency": 0.3 * a_t, "predicted": 0.3 * a_t, "resolution": 0.02,
             "spectrum": _spectrum(0.3 * a_t)}]


def _pixels(path):
    from matplotlib.image import imread

    return imread(path)


@needs_fork
@pytest.mark.parametrize("with_spectra", [False, True])
def test_parallel_and_serial_figures_are_the_same_files(diagram, spectra, tmp_path,
                                                        with_spectra):
    sp = spectra if with_spectra else None
    fmts = ("png",) if with_spectra else ("png", "svg")
    ser = diagram.save_figures(tmp_path / "serial", fmts, spectra=sp, workers=1)
    par = diagram.save_figures(tmp_path / "parallel", fmts, spectra=sp, workers=3)
    rel = lambda paths, base: [os.path.relpath(p, tmp_path / base) for p in paths]  # noqa: E731
    assert rel(ser, "serial") == rel(par, "parallel") == [f"{n}.{e}" for n in NAMES
                                                         for e in fmts]
    for n in NAMES:
        a, b = tmp_path / "serial" / f"{n}.png", tmp_path / "parallel" / f"{n}.png"
        pa, pb = _pixels(a), _pixels(b)
        assert pa.shape == pb.shape and pa.shape[0] > 300 and pa.shape[1] > 300
        assert np.array_equal(pa, pb)
        assert a.read_bytes() == b.read_bytes()  # Agg and the PNG writer are deterministic
        if "svg" in fmts:  # an SVG carries random ids; its drawing is the same
            sa, sb = ((tmp_path / x / f"{n}.svg").read_text() for x in ("serial", "parallel"))
            assert sa.count("<path") == sb.count("<path") > 0
    for x in ("serial", "parallel"):
        assert not [p for p in os.listdir(tmp_path / x) if ".tmp" in p]


@needs_fork
def test_the_parallel_path_forks_and_the_results_come_back_in_job_order():
    me = os.getpid()
    jobs = [lambda k=k: (k, os.getpid()) for k in range(5)]
    out = workers.draw_jobs(jobs, weights=[1, 3, 1, 2, 1], workers=3)
    assert [k for k, _ in out] == list(range(5))
    pids = {pid for _, pid in out}
    assert me in pids and len(pids) == 3  # this process took one share, two children the rest


def test_one_core_or_no_fork_runs_everything_here(diagram, tmp_path, monkeypatch):
    me = os.getpid()
    jobs = [lambda k=k: (k, os.getpid()) for k in range(3)]
    monkeypatch.setattr(workers, "available_cores", lambda: 1)
    assert workers.draw_jobs(jobs) == [(k, me) for k in range(3)]
    paths = diagram.save_figures(tmp_path / "one", "png")
    assert [os.path.basename(p) for p in paths] == [f"{n}.png" for n in NAMES]
    monkeypatch.setattr(workers, "available_cores", lambda: 4)
    monkeypatch.setattr(workers, "can_fork", lambda: False)
    assert workers.draw_jobs(jobs) == [(k, me) for k in range(3)]
    assert all(_pixels(p).shape[0] > 300 for p in paths)


@needs_fork
def test_a_failing_worker_raises_its_error_type_and_message_here():
    me = os.getpid()

    def job(k):
        if os.getpid() != me and k == 2:
            raise OutputError(f"fig{k}.png: cannot write (no space left on device)")
        return k

    jobs = [lambda k=k: job(k) for k in range(3)]
    with pytest.raises(OutputError, match=r"^fig2\.png: cannot write \(no space left"):
        workers.draw_jobs(jobs, weights=[3, 1, 1], workers=2)  # shares [0] here, [1, 2] forked


@needs_fork
def test_the_first_failure_in_job_order_is_the_one_raised():
    def job(k):
        if k in (1, 2):
            raise ValueError(f"job {k} failed")
        return k

    for w in (1, 2, 3):
        with pytest.raises(ValueError, match="^job 1 failed$"):
            workers.draw_jobs([lambda k=k: job(k) for k in range(4)], workers=w)


@needs_fork
def test_a_worker_that_dies_is_a_clear_output_error_not_a_hang():
    me = os.getpid()

    def job(k):
        if os.getpid() != me:
            os.kill(os.getpid(), signal.SIGKILL)
        return k

    with pytest.raises(OutputError, match=r"^out/b\.png: not written: the worker process "
                                          r"drawing it stopped \(killed by signal SIGKILL\)$"):
        workers.draw_jobs([lambda k=k: job(k) for k in range(2)], workers=2,
                          labels=["out/a.png", "out/b.png"])


@needs_fork
def test_an_unpicklable_error_keeps_its_type_name_and_message():
    me = os.getpid()

    class Local(Exception):  # a local class does not pickle
        pass

    def job(k):
        if os.getpid() != me:
            raise Local("odd failure")
        return k

    with pytest.raises(RuntimeError, match="^Local: odd failure$"):
        workers.draw_jobs([lambda k=k: job(k) for k in range(2)], workers=2)


def _cli(capsys, argv):
    from ddecont.cli import main

    rc = main(["diagram", *argv])
    return rc, capsys.readouterr()


@needs_fork
def test_the_command_reports_a_worker_failure_as_the_serial_run_does(tmp_path, capsys,
                                                                     monkeypatch):
    """A figure that cannot be written in a worker: exit 2 and the same one line as serially."""
    monkeypatch.setattr("ddecont.models.swarm.curves.swarm_curve", synthetic_curve)
    where = tmp_path / "pids"

    def full_disk(*a, **k):
        with open(where, "a") as fh:
            fh.write(f"{os.getpid()}\n")
        raise OutputError("appendix_zoom.png: cannot write (no space left on device)")

    monkeypatch.setattr(plotting.swarm, "appendix_zoom_figure", full_disk)
    got = {}
    for cores in (1, 2, 3):
        monkeypatch.setattr(workers, "available_cores", lambda c=cores: c)
        rc, cap = _cli(capsys, ["--out", str(tmp_path / f"c{cores}"), "--no-progress"])
        got[cores] = rc, cap.err.strip().splitlines()[-1], "Traceback" in cap.err
    assert got[1] == got[2] == got[3] == (
        2, "ddecont diagram: error: appendix_zoom.png: cannot write (no space left on device)",
        False)
    pids = [int(x) for x in where.read_text().split()]
    assert pids[0] == os.getpid() and len(pids) == 3 and os.getpid() not in pids[1:]


def test_every_target_is_checked_before_any_figure_is_drawn(diagram, tmp_path):
    (tmp_path / "frequencies.svg").mkdir()
    with pytest.raises(OutputError, match="frequencies.svg: refusing to replace a folder"):
        diagram.save_figures(tmp_path, "png,svg")
    assert sorted(os.listdir(tmp_path)) == ["frequencies.svg"]  # nothing drawn, nothing left


def _makespan(weights, parts):
    return max(sum(weights[i] for i in p) for p in parts)


def test_shares_partition_the_jobs_within_grahams_bound_of_the_best_split():
    rng = np.random.default_rng(7)
    for n_jobs, n in itertools.product((1, 3, 5, 7), (1, 2, 3)):
        for _ in range(4):
            w = rng.uniform(0.2, 3.0, n_jobs).tolist()
            parts = workers.shares(w, n)
            assert sorted(i for p in parts for i in p) == list(range(n_jobs))
            assert all(p == sorted(p) for p in parts) and len(parts) == min(n, n_jobs)
            best = min(_makespan(w, [[i for i in range(n_jobs) if a[i] == s] for s in range(n)])
                       for a in itertools.product(range(n), repeat=n_jobs))  # brute force
            m = min(n, n_jobs)
            assert _makespan(w, parts) <= (4 / 3 - 1 / (3 * m)) * best + 1e-12
    # the diagram's three figures on two cores: frequencies alone, the other two together
    assert workers.shares([1.0, 1.0, 1.4], 2) == [[2], [0, 1]]
    assert math.isclose(_makespan([1.0, 1.0, 1.4], [[2], [0, 1]]), 2.0)


@needs_fork
def test_prefetch_runs_in_a_thread_here_while_workers_compute_the_curves():
    import threading

    calls = []

    def prefetch():
        calls.append((os.getpid(), threading.current_thread() is threading.main_thread()))
        plotting.warm_up()
        raise RuntimeError("dropped: the figures load it again")

    plain = stability_diagram(curve_function=synthetic_curve, progress=False, workers=1,
                              prefetch=prefetch)
    assert calls == []  # curves computed here: nothing to overlap with
    par = stability_diagram(curve_function=synthetic_curve, progress=False, workers=2,
                            prefetch=prefetch)
    assert calls == [(os.getpid(), False)]
    assert "matplotlib.backends.backend_agg" in sys.modules
    assert par.curves == plain.curves and par.errors == plain.errors == {}


@needs_fork
def test_an_interrupt_here_stops_and_reaps_the_workers(tmp_path):
    import time

    me, where = os.getpid(), tmp_path / "child"

    def job(k):
        if os.getpid() != me:
            where.write_text(str(os.getpid()))
            time.sleep(60)
            (tmp_path / "finished").write_text("")
            return k
        while not where.exists():  # the child is running: now Ctrl-C here
            time.sleep(0.01)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        workers.draw_jobs([lambda k=k: job(k) for k in range(2)], workers=2)
    assert not (tmp_path / "finished").exists()  # stopped, not waited for
    with pytest.raises(ProcessLookupError):  # terminated and reaped, no zombie left
        os.kill(int(where.read_text()), 0)

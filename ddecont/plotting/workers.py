"""Drawing independent figures at once, in forked worker processes, where cores allow.

Saving a figure is CPU work in one thread (layout, text, rasterising, compressing), so
figures that do not depend on each other are drawn faster side by side, each in a process
of its own.  :func:`draw_jobs` runs a list of jobs (callables without arguments that draw
and write one figure each) in up to ``workers`` processes: the calling process takes one
share of the jobs and forked children the others, so matplotlib, the fonts and the data are
loaded once and inherited.  With one core, one job, ``workers=1`` or where ``fork`` is not
available the jobs run one after another in this process, as before.

A job that fails raises its exception in the caller, the same type and message as in a
serial run (the one of the first failing job in job order, as a serial run would stop
there); a worker process that dies without an answer (a signal, out of memory) gives an
:class:`~ddecont._io.OutputError` naming the figure.  Workers never print tracebacks and
ignore ``Ctrl-C`` (the caller stops them), and every child is reaped before return.
"""

from __future__ import annotations

import os
import pickle

__all__ = ["available_cores", "can_fork", "draw_jobs", "shares"]


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the system tells, else the count)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def can_fork() -> bool:
    """Whether worker processes can be forked (``multiprocessing``'s ``fork`` start method)."""
    import multiprocessing

    return "fork" in multiprocessing.get_all_start_methods()


def shares(weights, n: int) -> list[list[int]]:
    """Split job indices into ``n`` shares of nearly equal total weight.

    Longest job first, each to the lightest share so far (ties: the lower share): the
    longest-processing-time rule, within 4/3 of the best split.

    Parameters
    ----------
    weights : sequence of float
        Relative cost of each job.
    n : int
        Number of shares wanted.

    Returns
    -------
    list of list of int
        The shares, each in ascending job order; empty ones dropped.
    """
    loads, out = [0.0] * n, [[] for _ in range(n)]
    for i in sorted(range(len(weights)), key=lambda j: (-float(weights[j]), j)):
        k = min(range(n), key=lambda s: (loads[s], s))
        loads[k] += float(weights[i])
        out[k].append(i)
    return [sorted(s) for s in out if s]


def _run_share(jobs, share) -> list:
    """``[(index, "ok", value)]`` for the jobs of ``share`` in order, stopping at the first
    failure, which is ``(index, "error", exception)``."""
    out = []
    for i in share:
        try:
            out.append((i, "ok", jobs[i]()))
        except Exception as exc:  # noqa: BLE001 - handed to the caller as it is
            out.append((i, "error", exc))
            break
    return out


def _portable(exc: Exception) -> Exception:
    """``exc`` if it survives pickling with its type and message, else a ``RuntimeError``
    carrying both (``TypeName: message``)."""
    try:
        back = pickle.loads(pickle.dumps(exc))
        if type(back) is type(exc) and str(back) == str(exc):
            return exc
    except Exception:  # noqa: BLE001
        pass
    return RuntimeError(f"{type(exc).__name__}: {exc}")


def _child(jobs, share, conn) -> None:
    """Body of a worker process: run ``share``, send its outcomes, never raise."""
    import signal

    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # the caller handles Ctrl-C, stops us
    except ValueError:  # pragma: no cover - not the main thread of this process
        pass
    try:
        out = [(i, st, _portable(v) if st == "error" else v)
               for i, st, v in _run_share(jobs, share)]
        conn.send(out)
    except BaseException:  # noqa: BLE001 - an unsendable answer: the caller reports a death
        os._exit(3)
    finally:
        conn.close()


def _died(proc) -> str:
    code = proc.exitcode
    if code is not None and code < 0:
        import signal

        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


def _start(ctx, jobs, share):
    reader, writer = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(jobs, share, writer), daemon=True)
    proc.start()
    writer.close()  # ours: so that reading sees the end of the pipe when the child dies
    return proc, reader


def _collect(proc, reader, share, labels) -> list:
    from .._io import OutputError

    try:
        out = reader.recv()
    except (EOFError, OSError):
        proc.join()
        return [(share[0], "error", OutputError(
            f"{labels[share[0]]}: not written: the worker process drawing it stopped "
            f"({_died(proc)})"))]
    proc.join()
    return out


def draw_jobs(jobs, *, weights=None, labels=None, workers=None) -> list:
    """Run ``jobs`` (callables without arguments), in parallel where cores allow.

    Parameters
    ----------
    jobs : sequence of callable
        Independent jobs; each returns a picklable value (e.g. the paths it wrote).
    weights : sequence of float, optional
        Relative cost of each job, to balance the shares (default: equal).
    labels : sequence of str, optional
        Name of each job in the message of a worker that dies (default ``job N``).
    workers : int, optional
        Processes at most, this one included (default: the cores available, see
        :func:`available_cores`); 1 runs the jobs serially here.

    Returns
    -------
    list
        The jobs' values, in job order.
    """
    import multiprocessing

    jobs = list(jobs)
    n = len(jobs)
    w = available_cores() if workers is None else int(workers)
    w = max(1, min(w, n))
    if w <= 1 or not can_fork() or multiprocessing.current_process().daemon:
        return [job() for job in jobs]  # (a daemonic process may not have children)
    labels = list(labels) if labels is not None else [f"job {i + 1}" for i in range(n)]
    parts = shares([1.0] * n if weights is None else weights, w)
    ctx = multiprocessing.get_context("fork")
    started, outcomes = [], []
    try:
        for share in parts[1:]:
            started.append((*_start(ctx, jobs, share), share))
        outcomes += _run_share(jobs, parts[0])
        for proc, reader, share in started:
            outcomes += _collect(proc, reader, share, labels)
    finally:
        for proc, reader, _ in started:
            if proc.is_alive():
                proc.terminate()
            proc.join()
            reader.close()
    errors = [(i, v) for i, st, v in outcomes if st == "error"]
    if errors:
        raise min(errors, key=lambda e: e[0])[1]
    values = dict((i, v) for i, _, v in outcomes)
    return [values[i] for i in range(n)]

"""Running the diagram's curves: resume records, and independent curves in parallel processes.

Each curve kind is one deterministic computation (:func:`_curve_job`); :func:`_run_curves`
runs the kinds to do serially or, for a module-level curve function, in forked worker
processes, and yields each result as it finishes.  Before the workers fork, the parent loads
the characteristic functions and the modules the curves use (:data:`PRELOAD_MODULES`) once,
so that the workers inherit them instead of each loading its own copy; while they compute,
an optional ``prefetch`` callable runs in a thread of the parent.  :func:`_load_cached` reads
a resume record ``out/curves/KIND.json`` back (validated; a damaged one is recomputed with a
warning).
"""

from __future__ import annotations

import json
import os
import sys
import time

from ..._io import OutputError, atomic_write, check_input_file

__all__ = ["curves_folder", "load_resume", "resumed", "run_curves", "save_curve", "say"]


def curves_folder(out):
    """``out/curves`` (created), or None without ``out``; ``OutputError`` if it cannot be made."""
    if out is None:
        return None
    cdir = os.path.join(os.fspath(out), "curves")
    try:
        os.makedirs(cdir, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{os.fspath(out)}: cannot create the output folder "
                          f"({exc.strerror or exc})") from None
    return cdir


def resumed(kinds, p, cdir, resume, progress):
    """``(curves, timings, todo)``: the curves reused from ``cdir`` and the kinds left to do.

    ``todo`` holds ``(i, kind, request, path)``; a curve is reused (timing 0) when ``resume``
    and its record in ``cdir`` was computed for the same request (kind and parameters).
    """
    curves, timings, todo = {}, {}, []
    for i, kind in enumerate(kinds):
        req = {"kind": kind, **p}
        path = os.path.join(cdir, f"{kind}.json") if cdir else None
        rec = load_resume(path, req) if (path and resume) else None
        if rec is not None:
            curves[kind], timings[kind] = rec["curve"], 0.0
            say(progress, f"[{i + 1}/{len(kinds)}] {kind}: reused {path}")
            continue
        todo.append((i, kind, req, path))
    return curves, timings, todo


def save_curve(path, request, curve, seconds) -> None:
    """Write the resume record ``{"request", "curve", "elapsed_s"}`` to ``path`` atomically."""
    atomic_write(path, json.dumps({"request": request, "curve": curve, "elapsed_s": seconds}))


def load_resume(path, request):
    """A resume record ``{"request", "curve"}`` of ``path`` if it matches ``request``, else None.

    A missing file or one computed with other parameters is silently recomputed; a damaged one
    (not JSON, not an object, a ``curve`` that is not an object with lists of ``points`` and
    ``special_points``) is recomputed with a warning on stderr.  A folder or device is refused.
    """
    if not os.path.lexists(path):
        return None
    check_input_file(path, what="resume file")
    try:
        with open(path, encoding="utf-8") as fh:
            rec = json.load(fh)
    except (OSError, ValueError, RecursionError) as exc:
        return _damaged(path, f"{type(exc).__name__}: {exc}")
    if not isinstance(rec, dict) or "request" not in rec:
        return _damaged(path, "not a resume record (an object with 'request' and 'curve')")
    if rec.get("request") != request:
        return None
    c = rec.get("curve")
    if not (isinstance(c, dict) and isinstance(c.get("points", []), list)
            and isinstance(c.get("special_points", []), list)
            and all(isinstance(q, dict) for q in c.get("points", []) + c.get("special_points", []))):
        return _damaged(path, "its 'curve' is not a curve object")
    return rec


def _damaged(path, why):
    print(f"ddecont: warning: {path}: damaged resume file ({why}); recomputing", file=sys.stderr)
    return None


def _curve_job(fn, kind, p):
    """One curve: ``("ok", dict, seconds)`` or ``("error", message, short message)``."""
    from ...errors import DdecontError

    t0 = time.perf_counter()
    try:
        c = fn(kind, p["a_min"], p["a_max"], m=p["m"], alpha=p["alpha"], beta=p["beta"],
               tau_max=p["tau_max"])
    except DdecontError as exc:
        return ("error", f"{type(exc).__name__}: {exc}", str(exc))
    c = c.to_dict() if hasattr(c, "to_dict") else dict(c)
    return ("ok", c, time.perf_counter() - t0)


def _module_level(fn) -> bool:
    """Whether ``fn`` pickles by reference (a module-level function), so a worker can run it."""
    mod = sys.modules.get(getattr(fn, "__module__", None) or "")
    qn = getattr(fn, "__qualname__", "")
    return mod is not None and "<locals>" not in qn and getattr(mod, qn, None) is fn


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


#: Modules the curves load on first use, loaded before the workers fork so that each does
#: not load its own copy (``scipy.optimize``, for ``brentq``, is about 0.5 s of CPU a copy).
PRELOAD_MODULES = ("scipy.optimize", "ddecont.roots.crossing", "ddecont.models.swarm.ring_result",
                   "ddecont.models.swarm.states", "ddecont.models.swarm.boundary")


def _preload() -> None:
    """Load the cached numeric functions and the modules the curves use once, before the
    workers fork (they inherit them)."""
    import importlib

    from .characteristic import FAMILIES, characteristic_function

    for mod in PRELOAD_MODULES:
        importlib.import_module(mod)
    from .ring_curves import ring_pq
    from .rotating_curves import rotating_functions

    for state, family in FAMILIES:
        characteristic_function(state, family)
    ring_pq()
    rotating_functions()


def _background(prefetch):
    """Start ``prefetch()`` in a daemon thread (None without one).

    An exception there is dropped on purpose: prefetching only loads early what the caller
    loads later anyway, and that later load raises the same error where it matters."""
    if prefetch is None:
        return None
    import threading

    def run():
        try:
            prefetch()
        except Exception:  # noqa: BLE001 - see the docstring
            pass

    t = threading.Thread(target=run, name="ddecont-prefetch", daemon=True)
    t.start()
    return t


def run_curves(fn, p, todo, workers, progress, tag, prefetch=None):
    """Yield ``(i, kind, request, path, result)`` for each curve of ``todo``, as they finish.

    ``prefetch``: a callable run in a thread of this process while worker processes compute
    the curves (started once they are forked, finished before the last result is yielded);
    not run when the curves are computed here."""
    import multiprocessing

    n = len(todo)
    workers = min(_cores(), n) if workers is None else max(1, min(int(workers), n or 1))
    if workers <= 1 or n <= 1 or not _module_level(fn) or \
            "fork" not in multiprocessing.get_all_start_methods():
        for i, kind, req, path in todo:
            say(progress, f"{tag(i)} {kind}: computing ...")
            yield i, kind, req, path, _curve_job(fn, kind, p)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    if getattr(fn, "__module__", "") == "ddecont.models.swarm.curves":
        _preload()
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        futs = {}
        for i, kind, req, path in todo:
            say(progress, f"{tag(i)} {kind}: computing ... (parallel, {workers} workers)")
            futs[pool.submit(_curve_job, fn, kind, p)] = (i, kind, req, path)
        warm = _background(prefetch)  # the workers are forked at the first submit
        done = as_completed(futs)
        for k, fut in enumerate(done):
            if k == len(futs) - 1 and warm is not None:
                warm.join()
            yield (*futs[fut], fut.result())


def say(progress, msg):
    """One progress line ``diagram: MSG`` on stderr when ``progress``."""
    if progress:
        print(f"diagram: {msg}", file=sys.stderr, flush=True)

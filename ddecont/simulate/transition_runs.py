"""One simulation per ``tau`` for :func:`~ddecont.simulate.transitions.find_transition`, run or
replayed from its JSON-lines ``out`` file.

Records of the ``classify`` method carry ``state, a, tau, final_state`` at the top level, the
format of :func:`ddecont.models.swarm.diagram.read_points` (``ddecont diagram --points FILE``);
``growth`` records keep the outcome of their short runs under ``result`` only.
"""

from __future__ import annotations

import math
import os

from ..errors import StateDoesNotExist
from .result import to_jsonable
from .sweep import point_key, read_results
from .transition_result import RETURNS_TO

__all__ = ["TransitionRuns", "check_resume_path"]


def _check_directory(out) -> None:
    d = os.path.dirname(os.fspath(out))
    if d and not os.path.isdir(d):
        raise ValueError(f"parameter 'out': no such directory {d!r}")


def check_resume_path(out) -> None:
    """Refuse a bad ``out`` before the (costly) predictions: a missing directory, a folder, a
    device or a link; an existing file must be a readable resume file."""
    from .._io import check_input_file, check_output_path

    _check_directory(out)
    check_output_path(out)               # no folder, device or link
    if os.path.lexists(out):
        check_input_file(out, what="resume file")


class TransitionRuns:
    """Runs (or replays from the ``out`` file) one simulation per ``tau``.

    Parameters
    ----------
    state, method : str
    p : dict
        Checked parameters (``a, N, seed, m, alpha, beta, t_end, growth_t_end``); the runs last
        ``t_end`` (classify) or ``growth_t_end`` (growth).
    mean_field : bool
    out : path or None
        JSON-lines file: read (damaged lines dropped with a warning, records validated), then
        every new run appended as it finishes.
    progress : callable or None
        ``progress(run)`` after each run.

    Calling the object with ``tau`` returns the run's ``result`` dict (``final_state``,
    ``returned``, ``growth_rate``, ...); :attr:`runs` lists ``{"tau", "result", "cached"}`` in
    call order.
    """

    def __init__(self, state, method, p, mean_field, out, progress):
        self.state, self.method, self.p = state, method, p
        self.common = {"state": state, "a": p["a"], "N": p["N"], "mean_field": bool(mean_field),
                       "seed": p["seed"], "m": p["m"], "alpha": p["alpha"], "beta": p["beta"],
                       "t_end": p["t_end"] if method == "classify" else p["growth_t_end"]}
        self.out, self.progress = out, progress
        self.runs, self.cache = [], {}
        self.appender = None
        if out is not None:
            from .._io import JsonlAppender, warn_dropped

            out = os.fspath(out)
            _check_directory(out)
            self.appender = JsonlAppender(out)  # refuses folders and devices before reading
            recs = read_results(out, repair=True)
            good = [r for r in recs if _valid_run(r)]
            warn_dropped(out, len(recs) - len(good), "run record")
            self.cache = {r["key"]: r for r in good}

    def __call__(self, tau) -> dict:
        point = dict(self.common, tau=float(tau))
        key = point_key(dict(point, method=self.method))
        rec = self.cache.get(key)
        cached = rec is not None
        if rec is None:
            rec = self._simulate(point, key)
            if self.appender is not None:
                self.appender.append(rec)
            self.cache[key] = rec
        entry = {"tau": float(tau), "result": rec["result"], "cached": cached}
        self.runs.append(entry)
        if self.progress is not None:
            self.progress(entry)
        return rec["result"]

    def _simulate(self, point, key):
        from .driver import simulate

        kw = {k: v for k, v in point.items() if k != "state"}
        try:
            res = simulate(point["state"], snapshots=0, **kw)
            out = {"final_state": res.final_state, "growth_rate": res.growth_rate,
                   "growth_rate_stderr": res.growth_rate_stderr,
                   "growth_window": list(res.growth.window),
                   "peak_frequency": res.peak_frequency, "diverged": res.diverged,
                   "simulated_time": (float(res.parameters["t_end"]) if not res.diverged
                                      else float(res.times[-1])),
                   "wall_time": res.wall_time}
        except StateDoesNotExist as exc:
            out = {"final_state": "absent", "growth_rate": math.nan,
                   "growth_rate_stderr": math.nan, "simulated_time": 0.0, "message": str(exc)}
        out["returned"] = out["final_state"] == RETURNS_TO[self.state]
        rec = {"key": key, "status": "ok", "method": self.method, "point": point,
               "result": to_jsonable(out)}
        if self.method == "classify":           # read_points / ddecont diagram --points
            rec.update(state=point["state"], a=point["a"], tau=point["tau"],
                       final_state=out["final_state"])
        return rec


def _valid_run(rec) -> bool:
    """A resume record of :class:`TransitionRuns`: ``result`` an object with a ``final_state``
    string, a ``returned`` flag and numbers (or null) for the growth rate."""
    r = rec.get("result")
    if not isinstance(r, dict) or not isinstance(r.get("final_state"), str):
        return False
    if not isinstance(r.get("returned"), bool):
        return False
    num = (int, float, type(None))
    return all(isinstance(r.get(k), num) and not isinstance(r.get(k), bool)
               for k in ("growth_rate", "growth_rate_stderr", "simulated_time"))

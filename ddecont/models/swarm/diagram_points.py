"""Simulation points of the swarm's diagram: runs of a sweep results file and their transitions.

:func:`read_points` reads the runs of a results file of :func:`ddecont.simulate.run_sweep`
(JSON lines, validated: junk is never copied into the diagram); :func:`transition_points`
reduces the runs of each ``(state, a)`` to the delays where the final state changes (the
circles and squares of Fig. 1a).
"""

from __future__ import annotations

import os
import sys

from ..._validation import check_positive

__all__ = ["RETURNS_TO", "FINAL_STATES", "read_points", "transition_points"]

#: Which final state counts as "returned to the initial pattern" for each initial state.
RETURNS_TO = {"ring": "ring", "ring-split": "ring", "rotating": "rotating"}


def _field(rec: dict, key: str):
    for src in (rec, rec.get("point"), rec.get("parameters")):
        if isinstance(src, dict) and key in src:
            return src[key]
    return None


#: Final states a simulation record may carry (:func:`ddecont.simulate.observables.classify`).
FINAL_STATES = ("ring", "rotating", "other")


def read_points(path) -> list[dict]:
    """Runs of a sweep results file (JSON lines) as ``{"state", "a", "tau", "final_state"}``.

    Accepts the records of :func:`ddecont.simulate.run_sweep` (fields under ``point``) and flat
    records with ``a, tau, state, final_state``; error records (``status`` other than ``ok``)
    a torn last line and records without a ``final_state`` (growth-rate runs) are skipped, and runs of states without a transition of their own
    (e.g. ``random``) are skipped with a warning on stderr.

    Raises
    ------
    ValueError
        Naming the file and the line: a line that is not JSON, a record that is not an object,
        an unknown ``final_state``, or ``a``/``tau`` that are not finite positive numbers.  Junk is
        never copied into the diagram.
    """
    from ..._io import read_jsonl_lenient

    if not os.path.exists(path):
        raise ValueError(f"no such points file: {os.fspath(path)!r}")
    recs, dropped = read_jsonl_lenient(path, repair=False, what="points file")
    if dropped:
        raise ValueError(f"{os.fspath(path)}: {dropped} line(s) of the points file are not "
                         "valid JSON")
    out, skipped = [], 0
    for i, rec in enumerate(recs, 1):
        where = f"{os.fspath(path)}: record {i}"
        if not isinstance(rec, dict):
            raise ValueError(f"{where} is not a JSON object: {str(rec)[:60]}")
        if rec.get("status", "ok") != "ok":
            continue
        vals = {k: _field(rec, k) for k in ("state", "a", "tau", "final_state")}
        if vals["state"] not in RETURNS_TO:
            skipped += 1
            continue
        if vals["final_state"] is None:  # not a classified run (e.g. transitions --method growth)
            continue
        if vals["final_state"] not in FINAL_STATES:
            raise ValueError(f"{where}: 'final_state' must be one of {', '.join(FINAL_STATES)}, "
                             f"got {str(vals['final_state'])[:60]!r}")
        for k in ("a", "tau"):
            try:
                vals[k] = check_positive(k, vals[k])
            except ValueError as exc:
                raise ValueError(f"{where}: {exc}") from None
        out.append(vals)
    if skipped:
        print(f"ddecont: warning: {os.fspath(path)}: {skipped} run(s) of other states "
              "(not ring, ring-split or rotating) ignored", file=sys.stderr)
    return out


def transition_points(runs: list[dict]) -> list[dict]:
    """Delays where a simulated state stops (or starts) returning to its initial pattern.

    Runs are grouped by ``(state, a)`` and sorted by ``tau``; between each two neighbouring
    delays whose outcomes differ a point is placed at the midpoint, with ``tau_below``,
    ``tau_above`` (the bracketing delays) and ``stable_below`` (outcome at ``tau_below``).
    """
    groups: dict = {}
    for r in runs:
        ok = r["final_state"] == RETURNS_TO[r["state"]]
        groups.setdefault((r["state"], r["a"]), {})[r["tau"]] = ok
    out = []
    for (state, a), by_tau in sorted(groups.items()):
        taus = sorted(by_tau)
        for t0, t1 in zip(taus[:-1], taus[1:]):
            if by_tau[t0] != by_tau[t1]:
                out.append({"state": state, "a": a, "tau": 0.5 * (t0 + t1), "tau_below": t0,
                            "tau_above": t1, "stable_below": by_tau[t0]})
    return out


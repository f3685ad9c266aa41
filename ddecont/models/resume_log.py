"""Resume files of the model-file commands (``curve hopf|fold --model``, ``model equilibria``).

Glue between :class:`ddecont.resume.ResumeLog` (the file: a header keyed by the
request, then one JSON line per finished piece) and the analyses: the request of
a run (what its result depends on) and the checks of what is read back.

A request holds ``command``, the model's fingerprint (SHA-256 of
:meth:`DDEModel.to_dict` as canonical JSON; the CLI adds ``model_sha256``, the
hash of the file's bytes), the free parameters and their box or range, the fixed
values and the options.  Records:

* ``curve hopf|fold``: ``{"record": "starts", "starts": [...]}`` (the start points
  found on the scan lines), ``{"record": "curve", "curve": {...}}`` per finished
  curve (:meth:`BifurcationCurve.to_resume`), and ``{"record": "isola_starts", ...}``
  (the starts of the grid check for isolas, once the scan lines' curves are done);
* ``model equilibria``: ``{"record": "branch", "branch": {...}}`` per finished
  branch (:meth:`EquilibriumBranch.to_resume`).
"""

from __future__ import annotations

import hashlib
import json
import math

from .._json import to_jsonable

__all__ = ["model_fingerprint", "request", "open_log", "check_starts", "leading_pieces"]

#: Bumped when the records' layout or the computation behind them changes.
LAYOUT = 1


def model_fingerprint(model) -> str:
    """SHA-256 of the model's content (:meth:`DDEModel.to_dict`, canonical JSON)."""
    text = json.dumps(to_jsonable(model.to_dict()), sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def request(command: str, model, model_hash=None, **fields) -> dict:
    """The header of a resume file for ``command`` on ``model`` with ``fields``."""
    out = {"command": command, "layout": LAYOUT, "model": model_fingerprint(model)}
    if model_hash is not None:
        out["model_sha256"] = str(model_hash)
    out.update(fields)
    return out


def open_log(path, req, validate, progress=None):
    """The :class:`~ddecont.resume.ResumeLog` of ``path`` for ``req``, or None without a path."""
    if path is None:
        return None
    from ..resume import ResumeLog

    return ResumeLog(path, req, validate=validate, progress=progress)


def leading_pieces(log, kind: str, build, key, label) -> list:
    """The finished pieces ``label(0), label(1), ...`` of ``log``'s ``kind`` records without a
    gap: ``build(record[kind])`` each, the first record of each ``key`` (the pieces after a
    dropped one are recomputed); ``[]`` without a log."""
    if log is None:
        return []
    by_key = {}
    for r in log.of(kind):
        piece = build(r[kind])
        by_key.setdefault(key(piece), piece)
    done = []
    while label(len(done)) in by_key:
        done.append(by_key[label(len(done))])
    return done


def check_starts(starts) -> list:
    """``starts`` read back: a list of ``{name: finite float}`` (raises ``TypeError`` or
    ``ValueError``)."""
    if not isinstance(starts, list):
        raise TypeError("starts is not a list")
    out = []
    for s in starts:
        if not isinstance(s, dict) or not s:
            raise TypeError("a start is not an object")
        for k, v in s.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"start {k!r}: {v!r} is not a finite number")
        out.append({str(k): float(v) for k, v in s.items()})
    return out

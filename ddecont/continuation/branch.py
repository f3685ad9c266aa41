"""The result of a continuation: :class:`Branch` and its :class:`SpecialPoint` records
(:mod:`.special`; ``SpecialPoint``, ``SpecialKind`` and ``Status`` are re-exported here).

A branch is a polyline ``points[0], points[1], ...`` on the curve
``F(x) = 0`` in R^(n+1), with for every point its oriented unit tangent, the
pseudo-arclength step that reached it (``0`` for the start), the residual
``max|F|`` and the Newton iteration count.  Located events are inserted into
the polyline at their place along the curve, so ``points[event.index]`` *is*
the special point.
"""

from __future__ import annotations

import json

import numpy as np

from .special import STATUSES, SpecialKind, SpecialPoint, Status, float_list

__all__ = ["Branch", "SpecialPoint", "SpecialKind", "Status", "STATUSES", "join"]


class Branch:
    """A continued curve with its special points, status and message.

    Attributes
    ----------
    points : ndarray (N, n+1)
    tangents : ndarray (N, n+1)
        Oriented unit tangents (null vectors of ``J``).
    steps : ndarray (N,)
        Pseudo-arclength step that produced each point (0 for the start and
        for inserted special points measure from the previous point).
    residuals : ndarray (N,)
        ``max|F|`` at each point.
    iterations : ndarray (N,)
        Newton iterations of the corrector for each point.
    events : list of SpecialPoint
    status : str
        One of ``"completed"``, ``"bounds"``, ``"max_steps"``,
        ``"closed_loop"``, ``"failed"`` (``"running"`` while it is written).
    message : str
    names : tuple of str or None
        Names of the coordinates (e.g. ``("omega", "a", "b")``).
    meta : dict
        Free JSON-able information (fixed parameters, system description).
    """

    def __init__(self, points, tangents, steps, residuals, iterations=None, events=(),
                 status="running", message="", names=None, meta=None):
        self.points = np.atleast_2d(np.asarray(points, dtype=float))
        self.tangents = np.atleast_2d(np.asarray(tangents, dtype=float))
        self.steps = np.asarray(steps, dtype=float).ravel()
        self.residuals = np.asarray(residuals, dtype=float).ravel()
        if iterations is None:
            iterations = np.zeros(len(self.steps), dtype=int)
        self.iterations = np.asarray(iterations, dtype=int).ravel()
        self.events = list(events)
        if status not in STATUSES:
            raise ValueError(f"unknown status {status!r}; expected one of {STATUSES}")
        self.status = str(status)
        self.message = str(message)
        self.names = None if names is None else tuple(str(n) for n in names)
        self.meta = dict(meta or {})
        n = len(self.points)
        for label, arr in (("tangents", self.tangents), ("steps", self.steps),
                           ("residuals", self.residuals), ("iterations", self.iterations)):
            if len(arr) != n:
                raise ValueError(f"Branch: {label} has {len(arr)} entries for {n} points")
        if self.names is not None and len(self.names) != self.points.shape[1]:
            raise ValueError(f"Branch: {len(self.names)} names for "
                             f"{self.points.shape[1]} coordinates")

    # ------------------------------------------------------------ access
    def __len__(self):
        return len(self.points)

    def index_of(self, coordinate) -> int:
        """Column index of ``coordinate`` (an int, or a name from ``names``)."""
        if isinstance(coordinate, (int, np.integer)):
            return int(coordinate)
        if self.names is None or coordinate not in self.names:
            raise ValueError(f"unknown coordinate {coordinate!r}; names are {self.names}")
        return self.names.index(coordinate)

    def column(self, coordinate) -> np.ndarray:
        """The values of one coordinate along the branch."""
        return self.points[:, self.index_of(coordinate)]

    def special(self, kind=None, parameter=None) -> list:
        """Special points: all, or those of ``kind`` and (if given) in ``parameter``.

        ``parameter`` is a coordinate name or index (a turning point's or boundary
        hit's ``data["parameter"]``/``data["coordinate"]``).  ``kind`` may also be
        an older spelling, ``"turning_point[a]"``, ``"zero_hopf"``, ``"bounds[1]"``
        (:func:`~ddecont.continuation.special.parse_kind`).
        """
        return [e for e in self.events if e.matches(kind, parameter)]

    def arclength(self) -> np.ndarray:
        """Cumulative chord length along the polyline."""
        if len(self.points) < 2:
            return np.zeros(len(self.points))
        d = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(d)])

    # ------------------------------------------------------------ text
    def __repr__(self):
        kinds: dict = {}
        for e in self.events:
            kinds[e.label] = kinds.get(e.label, 0) + 1
        ev = ", ".join(f"{k} x{v}" for k, v in kinds.items()) or "none"
        names = f", names={list(self.names)}" if self.names else ""
        return (f"Branch({len(self)} points in R^{self.points.shape[1]}{names}, "
                f"status={self.status!r}, events: {ev}, message={self.message!r})")

    # ------------------------------------------------------------ JSON
    def to_dict(self) -> dict:
        return {"format": "ddecont.Branch/1",
                "names": None if self.names is None else list(self.names),
                "points": [float_list(p) for p in self.points],
                "tangents": [float_list(t) for t in self.tangents],
                "steps": float_list(self.steps), "residuals": float_list(self.residuals),
                "iterations": [int(i) for i in self.iterations],
                "events": [e.to_dict() for e in self.events],
                "status": self.status, "message": self.message, "meta": self.meta}

    @classmethod
    def from_dict(cls, d: dict) -> "Branch":
        if d.get("format") != "ddecont.Branch/1":
            raise ValueError(f"not a ddecont Branch (format {d.get('format')!r})")
        ncol = len(d["names"]) if d.get("names") else None
        pts = d["points"]
        if not pts:
            pts = np.zeros((0, ncol or 0))
        tans = d["tangents"] or np.zeros_like(np.asarray(pts, dtype=float))
        return cls(pts, tans, d["steps"], d["residuals"], d.get("iterations"),
                   [SpecialPoint.from_dict(e) for e in d.get("events", [])],
                   d["status"], d.get("message", ""), d.get("names"), d.get("meta"))

    def to_json(self, **kw) -> str:
        """JSON text; floats written by ``repr`` so the round trip is exact."""
        return json.dumps(self.to_dict(), **kw)

    @classmethod
    def from_json(cls, text: str) -> "Branch":
        return cls.from_dict(json.loads(text))

    def save(self, path) -> None:
        """Write JSON to ``path`` atomically (:func:`ddecont._io.atomic_write_text`)."""
        from .._io import atomic_write_text

        atomic_write_text(path, self.to_json())

    @classmethod
    def load(cls, path) -> "Branch":
        """Read a file written by :meth:`save`; a malformed one raises ``ValueError`` naming it."""
        from .._io import read_json_object

        return read_json_object(path, cls.from_dict, what="branch file")

    def __eq__(self, other):
        return isinstance(other, Branch) and self.to_json() == other.to_json()

    # ------------------------------------------------------------ picture
    def plot(self, ax=None, x=0, y=1, *, events=True, **kw):
        """Draw the branch in the plane of coordinates ``x`` and ``y`` (indices or names).

        Special points are marked and labelled by kind.  Returns the axes.
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        i, j = self.index_of(x), self.index_of(y)
        ax.plot(self.points[:, i], self.points[:, j], **kw)
        if events:
            for e in self.events:
                ax.plot(e.point[i], e.point[j], "o", ms=5, color="k")
                ax.annotate(e.label, (e.point[i], e.point[j]), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        if self.names:
            ax.set_xlabel(self.names[i])
            ax.set_ylabel(self.names[j])
        return ax


def join(backward: Branch, forward: Branch) -> Branch:
    """One branch from two halves that start at the same point.

    ``backward`` is reversed (points and tangents; tangents negated so that
    the joined branch has one orientation) and ``forward[1:]`` appended.
    Status: ``"failed"`` if either half failed, otherwise the forward status
    unless it is ``"completed"`` in which case the backward one; the message
    names both ends.
    """
    nb = len(backward)
    pts = np.vstack([backward.points[::-1], forward.points[1:]])
    tans = np.vstack([-backward.tangents[::-1], forward.tangents[1:]])
    # step that reached joined point k from point k-1 (0 for the first)
    steps = np.concatenate([[0.0], backward.steps[1:][::-1], forward.steps[1:]])
    res = np.concatenate([backward.residuals[::-1], forward.residuals[1:]])
    its = np.concatenate([backward.iterations[::-1], forward.iterations[1:]])
    events = []
    for e in backward.events:
        tan = None if e.tangent is None else -e.tangent
        events.append(e.moved(nb - 1 - e.index, tan, -e.arclength))
    events.reverse()
    for e in forward.events:
        if e.index == 0:
            continue
        events.append(e.moved(nb - 1 + e.index, e.tangent, e.arclength))
    statuses = (backward.status, forward.status)
    if "failed" in statuses:
        status = "failed"
    elif forward.status != "completed":
        status = forward.status
    else:
        status = backward.status
    msg = f"backward: {backward.message}; forward: {forward.message}"
    meta = dict(backward.meta)
    meta.update(forward.meta)
    meta["start_index"] = nb - 1
    meta["status_backward"] = backward.status
    meta["status_forward"] = forward.status
    return Branch(pts, tans, steps, res, its, events, status, msg, forward.names, meta)


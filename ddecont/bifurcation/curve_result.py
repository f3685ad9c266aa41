"""Results of :mod:`ddecont.bifurcation.curve_search`: one continued curve, all of a box."""

from __future__ import annotations

from .._result import JsonResult
from ..continuation.branch import Branch, Status

__all__ = ["BifurcationCurve", "CurveSet"]

#: Keys of a point record that hold a count (int or None); every other value is a float.
_COUNT_KEYS = ("unstable_left", "unstable_right")


class BifurcationCurve:
    """One continued curve: ``branch`` (a Branch), ``records`` (dicts per point), status."""

    def __init__(self, index, kind, branch, records, status, message):
        self.index, self.kind, self.branch = int(index), kind, branch
        self.records = list(records)
        self.status, self.message = Status(status), str(message)

    def to_dict(self) -> dict:
        return {"curve": self.index, "kind": self.kind, "status": str(self.status),
                "message": self.message, "points": self.records}

    def to_resume(self) -> dict:
        """Everything to rebuild it exactly (:meth:`from_resume`): the branch too."""
        return {"index": self.index, "kind": self.kind, "branch": self.branch.to_dict(),
                "records": self.records, "status": str(self.status), "message": self.message}

    @classmethod
    def from_resume(cls, d: dict) -> "BifurcationCurve":
        """From :meth:`to_resume` as read back from a (possibly damaged) file: raises
        ``ValueError``/``KeyError``/``TypeError`` for anything malformed."""
        br = Branch.from_dict(d["branch"])
        recs = d["records"]
        if not isinstance(recs, list) or len(recs) != len(br):
            raise ValueError("records do not match the branch")
        for r in recs:
            if not isinstance(r, dict):
                raise TypeError("a point record is not an object")
            for k, v in r.items():
                ok = (v is None or (isinstance(v, int) and not isinstance(v, bool))) \
                    if k in _COUNT_KEYS else isinstance(v, (int, float)) and \
                    not isinstance(v, bool)
                if not ok:
                    raise TypeError(f"point record {k!r}: {v!r}")
        if d["kind"] not in ("hopf", "fold") or not isinstance(d["message"], str):
            raise ValueError("bad curve kind or message")
        return cls(int(d["index"]), d["kind"], br, [dict(r) for r in recs], d["status"],
                   d["message"])

    def __repr__(self):
        return (f"BifurcationCurve({self.kind} #{self.index}, {len(self.records)} points, "
                f"status={self.status.value!r})")


class CurveSet(JsonResult):
    """All curves of one kind in a box, with their special points."""

    def __init__(self, kind, p1, p2, box, fixed, curves, special_points, status, message):
        self.kind, self.p1, self.p2 = kind, p1, p2
        self.box = tuple(tuple(float(v) for v in b) for b in box)
        self.fixed = dict(fixed)
        self.curves, self.special_points = list(curves), list(special_points)
        self.status, self.message = Status(status), str(message)

    def __repr__(self):
        kinds = ", ".join(str(s.kind) for s in self.special_points) or "none"
        return (f"CurveSet({self.kind!r} in ({self.p1}, {self.p2}), {len(self.curves)} "
                f"curve(s), special points: {kinds})")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "free": [self.p1, self.p2], "fixed": self.fixed,
                "box": {self.p1: list(self.box[0]), self.p2: list(self.box[1])},
                "curves": [c.to_dict() for c in self.curves],
                "special_points": [s.to_record() for s in self.special_points],
                "status": str(self.status), "message": self.message}

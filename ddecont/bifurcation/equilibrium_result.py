"""Result types of :mod:`ddecont.bifurcation.equilibria`: one branch, and all branches."""

from __future__ import annotations


from .._result import JsonResult
from ..continuation.branch import Branch, SpecialPoint, Status

__all__ = ["EquilibriumBranch", "EquilibriumResult"]


class EquilibriumBranch:
    """One continued branch of equilibria.

    Attributes
    ----------
    name : str
        ``"b0"``, ``"b1"``, ...
    branch : Branch
        Coordinates ``(x_1, ..., x_n, P)`` (names ``state + (free,)``).
    unstable : list of int or None
        Certified unstable count at every point (``None`` where it could not
        be certified).
    special_points : list of SpecialPoint
        ``fold`` and ``hopf`` points, in order along the branch (a ``fold``'s
        ``data["bifurcation"]`` is ``"fold"``, ``"transcritical"``, ``"pitchfork"`` or
        ``"branch-point"``, with ``branch_point`` and ``accuracy``; see
        :mod:`ddecont.bifurcation.zero_eigenvalue`).
    status : Status
    message : str
    """

    def __init__(self, name, branch, unstable, special_points, status, message):
        self.name, self.branch = name, branch
        self.unstable = list(unstable)
        self.special_points = list(special_points)
        self.status, self.message = Status(status), str(message)

    def to_resume(self) -> dict:
        """Everything to rebuild it exactly (:meth:`from_resume`)."""
        return {"name": self.name, "branch": self.branch.to_dict(), "unstable": self.unstable,
                "special_points": [s.to_dict() for s in self.special_points],
                "status": str(self.status), "message": self.message}

    @classmethod
    def from_resume(cls, d: dict) -> "EquilibriumBranch":
        """From :meth:`to_resume` as read back from a (possibly damaged) file: raises
        ``ValueError``/``KeyError``/``TypeError`` for anything malformed."""
        br = Branch.from_dict(d["branch"])
        u = d["unstable"]
        if not isinstance(u, list) or len(u) != len(br) or not all(
                v is None or (isinstance(v, int) and not isinstance(v, bool) and v >= 0)
                for v in u):
            raise ValueError("unstable counts do not match the branch")
        if not isinstance(d["name"], str) or not isinstance(d["message"], str):
            raise TypeError("name and message must be strings")
        return cls(d["name"], br, u, [SpecialPoint.from_dict(s) for s in d["special_points"]],
                   d["status"], d["message"])

    def __repr__(self):
        sp_ = ", ".join(str(s.kind) for s in self.special_points) or "none"
        return (f"EquilibriumBranch({self.name!r}, {len(self.branch)} points, "
                f"status={self.status.value!r}, special points: {sp_})")


class EquilibriumResult(JsonResult):
    """Branches of equilibria in ``free`` over ``[lo, hi]`` (see :func:`continue_equilibria`).

    ``to_dict()`` gives ``points`` (objects keyed by ``free`` and each variable,
    plus ``unstable`` and ``branch``), ``special_points`` (flat records, see
    :meth:`SpecialPoint.to_record`), ``branches`` (name, status, message),
    ``status`` and ``message``.
    """

    def __init__(self, free, variables, state, range_, fixed, branches, status, message):
        self.free, self.variables, self.state = free, tuple(variables), tuple(state)
        self.range = tuple(float(v) for v in range_)
        self.fixed = dict(fixed)
        self.branches = list(branches)
        self.status, self.message = Status(status), str(message)

    @property
    def special_points(self) -> list:
        return [s for b in self.branches for s in b.special_points]

    def points(self) -> list:
        out = []
        for b in self.branches:
            for y, u in zip(b.branch.points, b.unstable):
                rec = {self.free: float(y[-1])}
                rec.update({v: float(c) for v, c in zip(self.variables, y[:-1])})
                rec.update({"unstable": u, "branch": b.name})
                out.append(rec)
        return out

    def __repr__(self):
        return (f"EquilibriumResult({len(self.branches)} branch(es) in {self.free} "
                f"{list(self.range)}, {len(self.special_points)} special point(s), "
                f"status={self.status.value!r})")

    def to_dict(self) -> dict:
        return {"free": self.free, "range": list(self.range), "fixed": self.fixed,
                "variables": list(self.variables), "points": self.points(),
                "special_points": [s.to_record() for s in self.special_points],
                "branches": [{"branch": b.name, "status": str(b.status), "message": b.message,
                              "points": len(b.branch)} for b in self.branches],
                "status": str(self.status), "message": self.message}


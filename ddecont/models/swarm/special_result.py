"""The result of :func:`~ddecont.models.swarm.special_points.special_points`."""

from __future__ import annotations

from ..._result import JsonResult

__all__ = ["SpecialPoints"]


class SpecialPoints(JsonResult):
    """Verified special points of the swarm's diagram.

    Attributes
    ----------
    points : list of dict
        ``{"type", "curve", "curves", "a", "tau", ..., "residual", "verified",
        "reasons", "axis_roots", "unstable_sides", ...}``; coordinates as
        decimal strings of ``digits`` significant digits.
    params : dict
        ``m, alpha, beta, a_min, a_max, tau_max, branch``.
    digits : int
    info : dict
        Timings and messages of the curve computations.
    """

    def __init__(self, points, params, digits, info=None):
        self.points = list(points)
        self.params = dict(params)
        self.digits = int(digits)
        self.info = dict(info or {})

    def __len__(self):
        return len(self.points)

    def __iter__(self):
        return iter(self.points)

    def of_type(self, kind: str) -> list:
        """The points of one ``type``."""
        return [p for p in self.points if p["type"] == kind]

    @property
    def all_verified(self) -> bool:
        return all(p["verified"] for p in self.points)

    def to_dict(self) -> dict:
        from ..._json import to_jsonable
        return to_jsonable({"points": self.points, "params": self.params, "digits": self.digits,
                            "info": self.info})

    @classmethod
    def from_dict(cls, d: dict) -> "SpecialPoints":
        return cls(d["points"], d["params"], d["digits"], d.get("info"))

    def __repr__(self):
        items = ", ".join(f"{p['type']}@a={p['a'][:10]}" + ("" if p["verified"] else "(unverified)")
                          for p in self.points)
        return f"SpecialPoints({len(self.points)} points, digits={self.digits}: [{items}])"

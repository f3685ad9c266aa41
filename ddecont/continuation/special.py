"""Special points of a continuation: :class:`SpecialPoint`, its :class:`SpecialKind`, and
the :class:`Status` enum shared by branches, curves and located points.

One spelling of kinds: the engine's detectors, the driver's events and every JSON
``type`` key use the :class:`SpecialKind` values (``"turning-point"``,
``"bogdanov-takens"``, ``"zero-hopf"``, ...).  Which coordinate a turning point
(or a boundary hit) is in is the point's ``data["parameter"]`` (its name, or its
index as a string when the coordinates have no names) and ``data["coordinate"]``
(the index).  Queries (:meth:`SpecialPoint.matches`, ``Branch.special``) also take
the older spellings ``"turning_point[NAME]"``, ``"zero_hopf"``,
``"bogdanov_takens"``, ``"bounds[I]"`` (:func:`parse_kind`).
"""

from __future__ import annotations

from enum import Enum

import numpy as np

__all__ = ["SpecialPoint", "SpecialKind", "Status", "STATUSES", "parse_kind", "as_kind",
           "float_list"]


class Status(str, Enum):
    """How a computation ended (a branch, a curve, a located point).

    Branch and curve statuses: ``running`` (while written), ``completed``,
    ``bounds`` (left the box), ``max_steps``, ``closed_loop``, ``failed``
    (corrector failure), ``singular`` (the model is not defined there: a
    division by zero, a closed-form equilibrium turning complex).  Point
    statuses: ``located`` (Newton in double precision), ``refined`` (mpmath to
    the digits claimed), ``not_converged``.  Members are strings, so they
    compare equal to (and serialise as) their values.
    """

    RUNNING = "running"
    COMPLETED = "completed"
    BOUNDS = "bounds"
    MAX_STEPS = "max_steps"
    CLOSED_LOOP = "closed_loop"
    FAILED = "failed"
    SINGULAR = "singular"
    LOCATED = "located"
    REFINED = "refined"
    NOT_CONVERGED = "not_converged"

    def __str__(self):
        return self.value


class SpecialKind(str, Enum):
    """Kinds of special points, spelt as in the JSON ``type`` keys (the one spelling)."""

    TURNING_POINT = "turning-point"
    HOPF = "hopf"
    FOLD = "fold"
    BOGDANOV_TAKENS = "bogdanov-takens"
    ZERO_HOPF = "zero-hopf"
    DOUBLE_HOPF = "double-hopf"
    GENERALIZED_HOPF = "generalized-hopf"
    TYPE_CHANGE = "type-change"
    CUSP = "cusp"
    #: The continuation left its parameter box there (the driver's terminal event).
    BOUNDS = "bounds"

    def __str__(self):
        return self.value


#: Every status a continuation can end with.
STATUSES = ("running", "completed", "bounds", "max_steps", "closed_loop", "failed", "singular")

#: Older spellings of kinds, still accepted in queries.
_LEGACY = {"turning_point": SpecialKind.TURNING_POINT,
           "bogdanov_takens": SpecialKind.BOGDANOV_TAKENS, "zero_hopf": SpecialKind.ZERO_HOPF,
           "double_hopf": SpecialKind.DOUBLE_HOPF,
           "generalized_hopf": SpecialKind.GENERALIZED_HOPF,
           "type_change": SpecialKind.TYPE_CHANGE}


def as_kind(kind):
    """``kind`` as a :class:`SpecialKind` when it is one (old spellings included), else a str."""
    if isinstance(kind, SpecialKind):
        return kind
    kind = str(kind)
    try:
        return SpecialKind(kind)
    except ValueError:
        return _LEGACY.get(kind, kind)


def parse_kind(query):
    """``(kind, parameter)`` of a query: ``"turning_point[a]"`` or ``"turning-point[a]"``
    gives ``(SpecialKind.TURNING_POINT, "a")``; a kind without brackets ``(kind, None)``.

    Brackets are split off only when what stands before them is a :class:`SpecialKind`
    (a user's kind such as ``"x[1]=0"`` stays whole).
    """
    text = str(query)
    if text.endswith("]") and "[" in text:
        base, par = text[:-1].split("[", 1)
        k = as_kind(base)
        if isinstance(k, SpecialKind):
            return k, par
    return as_kind(text), None


def float_list(a) -> list:
    """``a`` flattened to a list of Python floats (for JSON)."""
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


class SpecialPoint:
    """A located special point (event, turning point, boundary hit, bifurcation ...).

    One type for every special point: the continuation driver records events
    with ``kind``/``index``/``point``/``value``; analyses that know more
    (a Hopf point of an equilibrium branch, a double-Hopf point of two curves)
    add the named parameter values, frequencies, unstable counts on both
    sides, residual, status and decimal strings, and :meth:`to_record` gives
    the flat JSON object of the model-file commands.

    Attributes
    ----------
    kind : SpecialKind or str
        A :class:`SpecialKind` (``"turning-point"``, ``"bounds"``, ``"hopf"``,
        ``"bogdanov-takens"``, ...) or a user event's own label.
    index : int
        Position in the branch: ``branch.points[index]`` is this point.
    point : ndarray (n+1,)
    value : float
        The test function at the located point (``~0``).
    tangent : ndarray (n+1,)
    arclength : float
        Pseudo-arclength from the branch start.
    data : dict
        Anything else a detector wants to record (JSON-able); for a turning point
        or a boundary hit ``"parameter"`` (the coordinate's name, or its index as
        a string) and ``"coordinate"`` (its index).
    params : dict
        Named parameter values ``{name: float}`` (and equilibrium coordinates
        under ``state``).
    state : dict
        Equilibrium ``{variable: float}`` at the point (empty if not known).
    omegas : list of float
        Frequencies on the imaginary axis (Hopf: one, double-Hopf: two).
    unstable_before, unstable_after : int or None
        Unstable-root counts on both sides (in the direction of the branch or
        curve; for a codimension-two point, ``sides`` may carry more).
    residual : float
        ``max|F|`` of the defining system at the point.
    status : Status
    decimals : dict
        ``{name: decimal string}`` when refined in mpmath.
    """

    def __init__(self, kind, index, point, value, tangent=None, arclength=float("nan"),
                 data=None, *, params=None, state=None, omegas=(), unstable_before=None,
                 unstable_after=None, residual=float("nan"), status=Status.LOCATED,
                 decimals=None):
        self.kind, par = parse_kind(kind)   # an old "turning_point[a]": kind and parameter
        data = dict(data or {})
        if par is not None:
            data.setdefault("parameter", par)
        self.params = {k: float(v) for k, v in dict(params or {}).items()}
        self.state = {k: float(v) for k, v in dict(state or {}).items()}
        self.omegas = [float(w) for w in omegas]
        self.unstable_before = None if unstable_before is None else int(unstable_before)
        self.unstable_after = None if unstable_after is None else int(unstable_after)
        self.residual = float(residual)
        self.status = Status(status)
        self.decimals = dict(decimals or {})
        self.index = int(index)
        self.point = np.asarray(point, dtype=float)
        self.value = float(value)
        self.tangent = None if tangent is None else np.asarray(tangent, dtype=float)
        self.arclength = float(arclength)
        self.data = data

    def __repr__(self):
        pt = ", ".join(f"{v:.6g}" for v in self.point)
        return (f"SpecialPoint({self.label!r}, index={self.index}, point=[{pt}], "
                f"value={self.value:.2g})")

    @property
    def parameter(self):
        """The coordinate of a turning point or boundary hit (``data["parameter"]``), or None."""
        return self.data.get("parameter")

    @property
    def label(self) -> str:
        """``kind`` with its parameter in brackets, e.g. ``"turning-point[a]"`` (for text)."""
        par = self.parameter
        return str(self.kind) if par is None else f"{self.kind}[{par}]"

    def matches(self, kind=None, parameter=None) -> bool:
        """Whether this point is of ``kind`` (any spelling, see :func:`parse_kind`) and, if
        given, in ``parameter`` (a name, or a coordinate index)."""
        if kind is not None:
            kind, par = parse_kind(kind)
            if par is not None:
                if parameter is not None and str(parameter) != par:
                    return False
                parameter = par
            mine = str(self.kind)
            if not (mine == str(kind) or (not isinstance(kind, SpecialKind)
                                          and mine.startswith(f"{kind}["))):
                return False
        if parameter is None:
            return True
        coord = self.data.get("coordinate")
        return self.parameter == str(parameter) or (coord is not None
                                                     and str(coord) == str(parameter))

    def moved(self, index, tangent, arclength) -> "SpecialPoint":
        """A copy at another place of a (joined) branch."""
        out = SpecialPoint.from_dict(self.to_dict())
        out.index, out.arclength = int(index), float(arclength)
        out.tangent = None if tangent is None else np.asarray(tangent, dtype=float)
        return out

    @property
    def omega(self):
        """The (first) frequency, or ``None``."""
        return self.omegas[0] if self.omegas else None

    def to_dict(self) -> dict:
        out = {"kind": str(self.kind), "index": self.index, "point": float_list(self.point),
               "value": self.value,
               "tangent": None if self.tangent is None else float_list(self.tangent),
               "arclength": self.arclength, "data": self.data}
        if self.params or self.state or self.omegas or self.decimals \
                or self.unstable_before is not None or self.status != Status.LOCATED:
            out.update({"params": self.params, "state": self.state, "omegas": self.omegas,
                        "unstable_before": self.unstable_before,
                        "unstable_after": self.unstable_after, "residual": self.residual,
                        "status": str(self.status), "decimals": self.decimals})
        return out

    def to_record(self) -> dict:
        """Flat JSON object: ``type``, the parameter and variable names as keys, ``omega``
        (one frequency) or ``omegas`` (several), ``unstable_before``/``unstable_after``,
        ``residual``, ``status``, and ``decimals`` when refined."""
        out = {"type": str(self.kind), **self.params, **self.state}
        if len(self.omegas) == 1:
            out["omega"] = self.omegas[0]
        elif self.omegas:
            out["omegas"] = list(self.omegas)
        out.update({"unstable_before": self.unstable_before,
                    "unstable_after": self.unstable_after, "residual": self.residual,
                    "status": str(self.status)})
        if self.decimals:
            out["decimals"] = dict(self.decimals)
        for k, v in self.data.items():
            out.setdefault(k, v)
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "SpecialPoint":
        """From :meth:`to_dict` (a ``null`` float, strict JSON's NaN, reads back as NaN)."""
        def num(key):
            v = d.get(key)
            return float("nan") if v is None else v

        return cls(d["kind"], d["index"], d["point"], num("value"), d.get("tangent"),
                   num("arclength"), d.get("data"),
                   params=d.get("params"), state=d.get("state"), omegas=d.get("omegas", ()),
                   unstable_before=d.get("unstable_before"),
                   unstable_after=d.get("unstable_after"), residual=num("residual"),
                   status=d.get("status", "located"), decimals=d.get("decimals"))

    def __eq__(self, other):
        return isinstance(other, SpecialPoint) and self.to_dict() == other.to_dict()



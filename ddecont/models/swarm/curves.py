"""The swarm's bifurcation curves in the ``(a, tau)`` plane: :func:`swarm_curve` -> :class:`SwarmCurve`.

Kinds (Hindes et al.; ``m, alpha, beta`` fixed):

``ring-hopf``
    Ring stability boundary (Fig. 1a blue): lowest-tau Hopf point of the
    first-harmonic function (Eq. 6) for each ``a``; ``omega`` is ``omega_c``
    in the co-rotating frame (Fig. 2a), ``omega_lab = omega_c + sqrt(a/m)``.
    Switches of the lowest Hopf family are ``double-hopf`` special points.
``rotating-saddle-node``
    ``{Eq. 8, c0 = 0}`` (Eq. 12), ``omega = 0``; turning points in ``a``.
``rotating-double-hopf``
    ``{Eq. 8, c3 = 0}``; ``omegas = [w1, w2]`` from ``m^2 W^2 - c2 W + c0``
    (an entry is ``None`` where that pair is not on the axis); segments
    say whether the locus is a true double-Hopf, a single Hopf (``c0 < 0``:
    the other pair is real, the Appendix's magenta curve) or neutral.
``rotating-hopf``
    ``{Eq. 8, m^2 kappa^2 - c2 kappa + c0 = 0}``, ``omega = sqrt(kappa)``.
``rotating-boundary``
    Fig. 1a red: for each ``a`` the largest ``tau`` with an unstable root of
    the quartic (see :mod:`.boundary`).

Scaling: ``(m, alpha, a, tau) -> (m, c alpha, c^2 a, tau/c)`` maps every curve
onto itself with ``omega -> c omega``; ``beta`` only sets the length scale
(``R^2`` is ``1/beta`` times a function of the rest) and drops out of every
characteristic function, so no curve depends on it.
"""

from __future__ import annotations

import math

import numpy as np

from ..._result import JsonResult
from ..._validation import check_params

__all__ = ["KINDS", "SwarmCurve", "swarm_curve"]

KINDS = ("ring-hopf", "rotating-saddle-node", "rotating-double-hopf", "rotating-hopf",
         "rotating-boundary")
SPECIAL_TYPES = ("turning-point", "zero-hopf", "double-hopf", "bogdanov-takens", "type-change")


class SwarmCurve(JsonResult):
    """A bifurcation curve of the swarm: branches of points, special points, segments.

    Attributes
    ----------
    kind : str
    params : dict
        ``m, alpha, beta, a_min, a_max, tau_max, branch``.
    branches : list of list of dict
        Each point ``{"a", "tau", "omega"}`` (double-Hopf: ``"omegas"``),
        rotating loci also ``"Omega"``.
    special_points : list of dict
        ``{"type", "a", "tau", ...}`` with ``type`` in ``SPECIAL_TYPES``.
    segments : list of dict
        ``{"branch", "start", "stop", "unstable_below", "unstable_above",
        "stability_boundary", ...}``: point index range ``[start, stop]``.
    status, message : str
    info : dict
        Anything else (timings, the Appendix explanation, ...).
    """

    def __init__(self, kind, params, branches, special_points=(), segments=(), status="ok",
                 message="", info=None):
        self.kind = kind
        self.params = dict(params)
        self.branches = [list(b) for b in branches]
        self.special_points = list(special_points)
        self.segments = list(segments)
        self.status = status
        self.message = message
        self.info = dict(info or {})

    @property
    def points(self) -> list:
        """All points in order, each with its ``branch`` index."""
        return [dict(p, branch=k) for k, b in enumerate(self.branches) for p in b]

    def arrays(self, branch=None):
        """``(a, tau)`` arrays of one branch (default: all, NaN-separated)."""
        bs = self.branches if branch is None else [self.branches[branch]]
        a, t = [], []
        for b in bs:
            a += [p["a"] for p in b] + [math.nan]
            t += [p["tau"] for p in b] + [math.nan]
        return np.array(a[:-1] if a else []), np.array(t[:-1] if t else [])

    def to_dict(self) -> dict:
        from ..._json import to_jsonable
        return to_jsonable({"kind": self.kind, "params": self.params, "points": self.points,
                            "special_points": self.special_points, "branches": self.branches,
                            "segments": self.segments, "status": self.status,
                            "message": self.message, "info": self.info})


    @classmethod
    def from_dict(cls, d: dict) -> "SwarmCurve":
        return cls(d["kind"], d["params"], d.get("branches", [d.get("points", [])]),
                   d.get("special_points", []), d.get("segments", []), d.get("status", "ok"),
                   d.get("message", ""), d.get("info", {}))

    def __repr__(self):
        n = sum(len(b) for b in self.branches)
        sp = ", ".join(f"{s['type']}@a={s['a']:.4g}" for s in self.special_points[:6])
        more = "..." if len(self.special_points) > 6 else ""
        return (f"SwarmCurve({self.kind!r}, {len(self.branches)} branch(es), {n} points, "
                f"special=[{sp}{more}], status={self.status!r})")

    def plot(self, ax=None, **kw):
        """Plot ``tau`` against ``a`` (branches as lines, special points as markers)."""
        import matplotlib.pyplot as plt
        ax = ax or plt.gca()
        for k, b in enumerate(self.branches):
            ax.plot([p["a"] for p in b], [p["tau"] for p in b],
                    label=self.kind if k == 0 else None, **kw)
        markers = {"turning-point": "v", "zero-hopf": "o", "double-hopf": "s",
                   "bogdanov-takens": "D", "type-change": "x"}
        for s in self.special_points:
            ax.plot(s["a"], s["tau"], markers.get(s["type"], "+"), color="k")
        ax.set_xlabel("a")
        ax.set_ylabel("tau")
        return ax


def _check(kind, a_min, a_max, m, alpha, beta, tau_max, branch):
    if kind not in KINDS:
        raise ValueError(f"parameter 'kind' must be one of {', '.join(KINDS)}, got {kind!r}")
    p = check_params(a_min=a_min, a_max=a_max, m=m, alpha=alpha, beta=beta)
    if not p["a_min"] < p["a_max"]:
        raise ValueError(f"parameter 'a_min' must be smaller than a_max, got a_min={a_min!r}, "
                         f"a_max={a_max!r}")
    if tau_max is None:
        tau_max = 6.0 * p["m"] / p["alpha"]  # tau scales like m/alpha
    tau_max = check_params(tau_max=tau_max)["tau_max"]
    if isinstance(branch, bool) or int(branch) != branch or branch < 0:
        raise ValueError(f"parameter 'branch' must be a non-negative integer, got {branch!r}")
    p.update(tau_max=tau_max, branch=int(branch))
    return p


def swarm_curve(kind, a_min, a_max, *, m=1.0, alpha=1.0, beta=1.0, tau_max=None, branch=0,
                n_envelope=101, progress=None) -> SwarmCurve:
    """Compute one of the swarm's curves in ``a_min <= a <= a_max``, ``0 < tau <= tau_max``.

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    a_min, a_max : float
        Range of the coupling ``a``.
    m, alpha, beta : float
        Model parameters of Eq. (1).
    tau_max : float, optional
        Upper delay bound (default ``6 m/alpha``).
    branch : int
        Rotating-state branch (``Omega tau`` in ``(2 pi n, 2 pi (n+1))``).
    n_envelope : int
        Number of lines ``a = const`` for the envelope kinds (``ring-hopf``,
        ``rotating-boundary``); at least 51 so the gap is below ``span/50``.
    progress : callable, optional
        ``progress(message)`` for progress reports.

    Raises
    ------
    ValueError
        Bad kind or parameters (the message names the parameter).
    """
    p = _check(kind, a_min, a_max, m, alpha, beta, tau_max, branch)
    if int(n_envelope) < 51:
        raise ValueError(f"parameter 'n_envelope' must be at least 51, got {n_envelope!r}")
    params = {k: p[k] for k in ("m", "alpha", "beta", "a_min", "a_max", "tau_max", "branch")}
    if kind == "ring-hopf":
        from .ring_result import ring_hopf_curve
        out = ring_hopf_curve(params, int(n_envelope), progress)
    elif kind == "rotating-boundary":
        from .boundary import rotating_boundary_curve
        out = rotating_boundary_curve(params, int(n_envelope), progress)
    else:
        from .locus_result import rotating_locus_curve
        out = rotating_locus_curve(kind, params, progress)
    return SwarmCurve(kind, params, *out)

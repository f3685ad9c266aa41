"""Result objects of :mod:`.stability`: one point (:class:`StabilityResult`) and a map (:class:`StabilityMap`).

JSON contract (``ddecont stability --json``)
--------------------------------------------
Point: ``state, stable, marginal, unstable, rightmost [re, im], reason, a, tau,
m, alpha, beta, branch, Omega, R`` (``Omega``/``R`` ``null`` for the ring) and
``families``: ``{name: {description, equation, unstable, on_axis [[re, im],
...], rightmost [re, im], status, method, neutral_roots, decides}}``.

Map: ``state, a`` (NA values), ``tau`` (NT values), ``unstable`` (NA lists of
NT integers; ``null`` where the rotating state does not exist or a count
failed), ``status`` (same shape: ``stable | unstable | marginal | absent |
failed``), ``families`` (per-family counts, same shape), ``Omega`` (rotating
state; ``null`` where absent), ``m, alpha, beta, branch``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..._result import JsonResult

__all__ = ["FamilyStability", "StabilityResult", "StabilityMap"]


def _cz(z):
    return None if z is None else [float(complex(z).real), float(complex(z).imag)]


def _zc(v):
    return None if v is None else complex(v[0], v[1])


def _fmt(z):
    z = complex(z)
    return f"{z.real:+.6g}{z.imag:+.6g}i"


@dataclass
class FamilyStability(JsonResult):
    """Verdict of one family of characteristic roots.

    Attributes
    ----------
    name, description, equation : str
    unstable : int
        Roots with ``Re lam > 0`` (each root of the family's equation once).
    on_axis : list of complex
        Non-neutral roots on the imaginary axis (repeated by multiplicity).
    rightmost : complex or None
        Rightmost root that is not a neutral root.
    status : str
        ``"ok"``, ``"on-axis"`` or ``"proved"`` (ring harmonics ``k != +-1``).
    method : str
        How the count was obtained (for ``"proved"``: the proof).
    neutral_roots : list of str
        Symmetry roots excluded from count and ``rightmost``.
    decides : bool
        Whether the family enters ``unstable`` / ``stable`` (all do here).
    """

    name: str
    description: str
    equation: str
    unstable: int
    on_axis: list
    rightmost: complex | None
    status: str
    method: str
    neutral_roots: list = field(default_factory=list)
    decides: bool = True

    def to_dict(self) -> dict:
        return {"description": self.description, "equation": self.equation,
                "unstable": int(self.unstable), "on_axis": [_cz(z) for z in self.on_axis],
                "rightmost": _cz(self.rightmost), "status": self.status, "method": self.method,
                "neutral_roots": list(self.neutral_roots), "decides": bool(self.decides)}

    @classmethod
    def from_dict(cls, d: dict, name: str = "") -> "FamilyStability":
        """Inverse of :meth:`to_dict`; the ``name`` is the key of ``d`` in its result's
        ``families``."""
        return cls(name, d["description"], d["equation"], d["unstable"],
                   [_zc(z) for z in d["on_axis"]], _zc(d["rightmost"]), d["status"], d["method"],
                   d["neutral_roots"], d["decides"])


class StabilityResult(JsonResult):
    """Linear stability of one state at one parameter point.

    Attributes
    ----------
    state : str
    stable : bool
        No non-neutral root with ``Re lam >= 0`` in any deciding family.
    marginal : bool
        No root with ``Re lam > 0`` but a non-neutral one on the imaginary axis.
    unstable : int
        Sum of the deciding families' counts.
    rightmost : complex
        Rightmost non-neutral root over all families.
    families : dict of FamilyStability
    params : dict
        ``a, tau, m, alpha, beta``.
    branch : int
    Omega, R : float or None
        Rotating state (Eqs. 8-9).
    reason : str
    """

    json_indent = 2  # the layout of ``ddecont stability --out``

    def __init__(self, state, stable, marginal, unstable, rightmost, families, params, branch,
                 Omega, R, reason):
        self.state, self.stable, self.marginal = state, bool(stable), bool(marginal)
        self.unstable = int(unstable)
        self.rightmost = None if rightmost is None else complex(rightmost)
        self.families = dict(families)
        self.params = dict(params)
        self.branch, self.Omega, self.R, self.reason = int(branch), Omega, R, reason

    def __getattr__(self, name):
        params = self.__dict__.get("params", {})
        if name in params:
            return params[name]
        raise AttributeError(name)

    @classmethod
    def from_families(cls, state, fams, params, branch, Omega, R) -> "StabilityResult":
        unstable = sum(f.unstable for f in fams if f.decides)
        on_axis = [z for f in fams if f.decides for z in f.on_axis]
        stable = unstable == 0 and not on_axis
        marginal = unstable == 0 and bool(on_axis)
        cands = [f.rightmost for f in fams if f.rightmost is not None]
        rm = max(cands, key=lambda z: (round(z.real, 12), z.imag)) if cands else None
        where = ", ".join(f"{k}={v:g}" for k, v in params.items())
        if Omega is not None:
            where += f"; Omega={Omega:.6g}, R={R:.6g}, branch {branch}"
        if stable:
            head = f"{state} state is linearly stable ({where})"
        elif marginal:
            head = (f"{state} state is not asymptotically stable, marginal case ({where}): "
                    f"non-neutral root(s) on the imaginary axis, none to the right")
        else:
            head = (f"{state} state is linearly unstable ({where}): "
                    f"{unstable} root(s) with Re lam > 0")
        parts = []
        for f in fams:
            if f.status == "proved":
                parts.append(f"{f.name}: no unstable root, proved symbolically for all positive "
                             f"parameters (Routh-Hurwitz), neutral root {', '.join(f.neutral_roots)}"
                             " excluded")
                continue
            s = f"{f.name} ({f.equation}): {f.unstable} with Re lam > 0"
            if f.on_axis:
                s += ", on the axis: " + ", ".join(_fmt(z) for z in f.on_axis)
            s += f"; rightmost non-neutral root {_fmt(f.rightmost)}"
            if f.neutral_roots:
                s += f" (neutral roots {', '.join(f.neutral_roots)} divided out)"
            parts.append(s)
        return cls(state, stable, marginal, unstable, rm, {f.name: f for f in fams}, params,
                   branch, Omega, R, head + ". " + "; ".join(parts) + ".")

    def __repr__(self):
        rm = "None" if self.rightmost is None else _fmt(self.rightmost)
        extra = "" if self.Omega is None else f", Omega={self.Omega:.6g}, R={self.R:.6g}"
        return (f"StabilityResult(state={self.state!r}, stable={self.stable}, "
                f"marginal={self.marginal}, unstable={self.unstable}, rightmost={rm}{extra}, "
                f"families={ {k: f.unstable for k, f in self.families.items()} })")

    def to_dict(self) -> dict:
        return {"state": self.state, "stable": self.stable, "marginal": self.marginal,
                "unstable": self.unstable, "rightmost": _cz(self.rightmost),
                "reason": self.reason, **self.params, "branch": self.branch,
                "Omega": self.Omega, "R": self.R,
                "families": {k: f.to_dict() for k, f in self.families.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> "StabilityResult":
        """Inverse of :meth:`to_dict`."""
        fams = {k: FamilyStability.from_dict(v, k) for k, v in d["families"].items()}
        params = {k: d[k] for k in ("a", "tau", "m", "alpha", "beta")}
        return cls(d["state"], d["stable"], d["marginal"], d["unstable"], _zc(d["rightmost"]),
                   fams, params, d["branch"], d["Omega"], d["R"], d["reason"])

    def plot(self, ax=None):
        """Each family's rightmost and on-axis roots in the complex plane."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots()
        for i, (name, f) in enumerate(self.families.items()):
            pts = [z for z in [f.rightmost] + list(f.on_axis) if z is not None]
            if pts:
                ax.scatter([z.real for z in pts], [z.imag for z in pts], color=f"C{i}",
                           label=f"{name} ({f.unstable} unstable)", zorder=3)
        ax.axvline(0, color="k", lw=0.5)
        ax.set_xlabel("Re λ")
        ax.set_ylabel("Im λ")
        ax.set_title(f"{self.state} state: {'stable' if self.stable else 'not stable'}")
        ax.legend()
        return ax


def _grid_list(arr, valid):
    return [[(int(v) if ok else None) for v, ok in zip(row, vrow)] for row, vrow in zip(arr, valid)]


class StabilityMap(JsonResult):
    """Unstable-root counts of one state on an ``(a, tau)`` grid.

    Attributes
    ----------
    state : str
    a, tau : ndarray
        Axis values, shapes ``(NA,)`` and ``(NT,)``.
    unstable : int ndarray (NA, NT)
        Total count; ``-1`` where absent or failed.
    status : object ndarray (NA, NT)
        ``"stable" | "unstable" | "marginal" | "absent" | "failed"``.
    families : dict of int ndarray (NA, NT)
    params : dict
        ``m, alpha, beta``.
    branch : int
    Omega : ndarray (NA, NT) or None
        Rotating state's angular velocity (NaN where absent).
    """

    def __init__(self, state, a, tau, unstable, status, families, params, branch, Omega=None):
        self.state = state
        self.a, self.tau = np.asarray(a, dtype=float), np.asarray(tau, dtype=float)
        self.unstable = np.asarray(unstable, dtype=int)
        self.status = np.asarray(status, dtype=object)
        self.families = {k: np.asarray(v, dtype=int) for k, v in families.items()}
        self.params, self.branch = dict(params), int(branch)
        self.Omega = None if Omega is None else np.asarray(Omega, dtype=float)

    @property
    def valid(self) -> np.ndarray:
        return np.isin(self.status, ["stable", "unstable", "marginal"])

    @property
    def stable(self) -> np.ndarray:
        return self.status == "stable"

    def summary(self) -> dict:
        vals, cnt = np.unique(self.status.astype(str), return_counts=True)
        return {str(v): int(c) for v, c in zip(vals, cnt)}

    def __repr__(self):
        return (f"StabilityMap(state={self.state!r}, shape={self.unstable.shape}, "
                f"a=[{self.a[0]:g}, {self.a[-1]:g}], tau=[{self.tau[0]:g}, {self.tau[-1]:g}], "
                f"status={self.summary()})")

    def to_dict(self) -> dict:
        v = self.valid
        out = {"state": self.state, "a": self.a.tolist(), "tau": self.tau.tolist(),
               "unstable": _grid_list(self.unstable, v), "status": self.status.tolist(),
               "families": {k: _grid_list(c, c >= 0) for k, c in self.families.items()},
               **self.params, "branch": self.branch}
        if self.Omega is not None:
            out["Omega"] = [[(float(x) if math.isfinite(x) else None) for x in row]
                            for row in self.Omega]
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "StabilityMap":
        """Inverse of :meth:`to_dict` (``null`` counts are ``-1``, a ``null`` Omega ``nan``)."""
        und = lambda g: [[-1 if x is None else x for x in row] for row in g]  # noqa: E731
        Om = d.get("Omega")
        if Om is not None:
            Om = [[np.nan if x is None else x for x in row] for row in Om]
        return cls(d["state"], d["a"], d["tau"], und(d["unstable"]), d["status"],
                   {k: und(v) for k, v in d["families"].items()},
                   {k: d[k] for k in ("m", "alpha", "beta")}, d["branch"], Om)

    def plot(self, ax=None):
        """Counts over ``(a, tau)`` (``a`` horizontal, as Fig. 1a); absent/failed points blank,
        marginal points marked ``x``."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots()
        data = np.ma.masked_where(~self.valid, self.unstable).T
        top = max(1, int(self.unstable.max()))
        cmap = plt.get_cmap("viridis", top + 1)
        mesh = ax.pcolormesh(self.a, self.tau, data, shading="auto", cmap=cmap,
                             vmin=-0.5, vmax=top + 0.5)
        plt.colorbar(mesh, ax=ax, label="unstable roots", ticks=range(top + 1))
        ia, it = np.nonzero(self.status == "marginal")
        if ia.size:
            ax.plot(self.a[ia], self.tau[it], "rx", ms=4, label="marginal")
            ax.legend()
        ax.set_xlabel("a")
        ax.set_ylabel("τ")
        ax.set_title(f"{self.state} state (m={self.params['m']:g}, α={self.params['alpha']:g})")
        return ax

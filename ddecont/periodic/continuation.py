"""Pseudo-arclength continuation of periodic orbits in one parameter.

The engine's :func:`~ddecont.continuation.continue_curve` continues a fixed
``F(x) = 0``; a periodic-orbit branch changes its equations at every step (the
phase condition refers to the previous orbit, the mesh is adapted, so the
number of unknowns is not fixed), so this module runs its own small
predictor-corrector loop.  It reuses the engine's knobs
(:class:`~ddecont.continuation.ContinuationParameters`: ``h_initial``, ``h_min``,
``h_max``, ``max_steps``, ``max_correction``, ``tol_residual`` ...) and its step
controller (:class:`~ddecont.continuation.stepcontrol.StepController`).

One step: secant predictor ``Z_p = Z_k + h t_k`` (``t_k`` the unit secant in the
``W`` norm of :mod:`.corrector`), bordered Newton onto the branch, rejection when
it fails or corrects by more than ``max_correction * h``; Floquet multipliers of
the accepted orbit; bifurcations between consecutive orbits located by the
secant method on the step (:mod:`.detection`); folds where the parameter
component of the tangent changes sign, located the same way; every
``adapt_every`` steps the mesh is re-equidistributed
(:meth:`Mesh.adapted`) and the branch transferred to it.

Stops: leaving ``[lo, hi]`` (the end point is corrected onto the bound,
``"bounds"``), the step budget (``"max_steps"``), the orbit shrinking to the
equilibrium (``"completed"``, a Hopf point reached), the period exceeding
``period_max`` (``"completed"``, a homoclinic/heteroclinic approach), or the
corrector failing at ``h_min`` (``"failed"``).
"""

from __future__ import annotations

import numpy as np

from ..continuation.parameters import ContinuationParameters
from ..continuation.stepcontrol import StepController
from .branch import OrbitBranch, OrbitPoint
from .collocation import CollocationSystem
from .corrector import bordered_correct, tangent, weights
from .detection import crossings, test_functions
from .floquet import floquet

__all__ = ["OrbitStart", "continue_orbits", "ORBIT_PARAMETERS"]

#: Continuation defaults for orbits (steps in the W norm of :mod:`.corrector`).
ORBIT_PARAMETERS = ContinuationParameters(h_initial=0.02, h_min=1e-6, h_max=0.2, max_steps=200,
                                          tol_residual=1e-10, max_iterations=10,
                                          max_correction=0.5)


class OrbitStart:
    """A corrected first orbit ``Z`` on ``mesh`` and a unit direction ``t`` along the
    branch, for the parameter vector ``p`` (free entry ``free``)."""

    def __init__(self, vf, mesh, free, p, Z, t, info=None):
        self.vf, self.mesh, self.free = vf, mesh, int(free)
        self.p, self.Z, self.t, self.info = np.asarray(p, float), Z, t, dict(info or {})


def _pvec(p, free, value):
    q = np.array(p, dtype=float)
    q[free] = value
    return q


def orbit_point(system, name, p, Z, fl, res):
    U, T, _ = system.split(Z[:-1])
    return OrbitPoint(name, Z[-1], T, U.copy(), system.mesh, _pvec(p, system.free, Z[-1]),
                      system.vf.variables, fl, res)


def _wnorm(system, v):
    return float(np.sqrt(v @ (weights(system) * v)))


def _transfer(old, new, Z):
    U, T, mu = old.split(Z[:-1])
    return np.concatenate([old.mesh.transfer(U, new.mesh).ravel(), [T], mu, [Z[-1]]])


class OrbitRunner:
    def __init__(self, start, name, bounds, params, period_max, compute_floquet):
        self.vf, self.name, self.p = start.vf, name, start.p
        self.lo, self.hi = bounds
        self.P = params
        self.period_max, self.do_floquet = period_max, compute_floquet
        N, n = start.mesh.N, self.vf.n
        self.system = CollocationSystem(self.vf, start.mesh, start.free,
                                        start.Z[:N * n].reshape(N, n))

    def correct(self, Z, t, h):
        s = self.system
        s.set_reference(s.split(Z[:-1])[0])
        Zp = Z + h * t
        c = bordered_correct(s, self.p, Zp, t, tol=self.P.tol_residual,
                             max_iterations=self.P.max_iterations, max_step=10 * max(h, 1e-3))
        if c.converged and _wnorm(s, c.Z - Zp) > self.P.max_correction * max(h, self.P.h_min):
            c.converged, c.message = False, "correction too large"
        return c

    def floquet(self, Z):
        if not self.do_floquet:
            return None
        return floquet(self.system, Z[:-1], _pvec(self.p, self.system.free, Z[-1]))

    def fold_test(self, Z, t):
        """The parameter component of the unit tangent at ``Z`` oriented along ``t``
        (zero at a fold of orbits)."""
        return float(tangent(self.system, self.p, Z, t)[-1])

    def test(self, kind, Z, fl, t):
        if kind == "fold":
            return self.fold_test(Z, t)
        return test_functions(fl)[kind]

    def locate(self, Z, t, h, kind, g0, g1, end):
        """Secant method on the step for the test function ``kind`` (:mod:`.detection`,
        or ``"fold"``: :meth:`fold_test`): the iterate with the smallest ``|g|``.  Except
        for a fold (where the parameter turns), an iterate must lie between the step's
        parameter values ``Z[-1]`` and ``end``: near a branch point of orbits the
        corrector can land on the other branch, which ends the search."""
        a, b, ga, gb = 0.0, h, g0, g1
        lo, hi = (-np.inf, np.inf) if kind == "fold" else sorted((Z[-1], end))
        best = None
        for _ in range(10):
            hm = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
            if not min(a, b) < hm < max(a, b):
                hm = 0.5 * (a + b)
            c = self.correct(Z, t, hm)
            if not c.converged or not lo <= c.Z[-1] <= hi:
                break
            fl = self.floquet(c.Z)
            g = self.test(kind, c.Z, fl, t)
            if g is None:
                break
            if best is None or abs(g) < abs(best[2]):
                best = (c, fl, g)
            if abs(g) < 1e-9:
                break
            if (g < 0) == (ga < 0):
                a, ga = hm, g
            else:
                b, gb = hm, g
        return best


def _events(R, name, Z, t, h, fls, gfolds, index, end) -> list:
    """Special points on the step ``Z -> Z + h t`` from the sign changes of the test
    functions between its ends (Floquet results ``fls``, fold tests ``gfolds``; ``end``: the
    parameter at the corrected end).  A located point is kept where ``|g|`` is below
    ``max(1e-6, 1e-3 |g1 - g0|)``: near a branch point the corrector's conditioning limits
    how small ``g`` gets, while at a collision of multipliers off the circle ``g`` jumps
    and stays of the order of the jump."""
    fl, fln = fls
    out = []
    kinds = [] if fl is None or fln is None else crossings(fl, fln)
    if (gfolds[0] < 0) != (gfolds[1] < 0):
        kinds = ["fold"] + [k for k in kinds if k != "branch_point"]  # mu = 1 at the fold
    for kind in kinds:
        g0, g1 = gfolds if kind == "fold" else \
            (test_functions(fl)[kind], test_functions(fln)[kind])
        got = R.locate(Z, t, h, kind, g0, g1, end)
        if got is None:
            continue
        cz, flz, g = got
        if abs(g) > max(1e-6, 1e-3 * abs(g1 - g0)):
            continue  # a collision of multipliers off the circle, not a crossing
        orb = orbit_point(R.system, name, R.p, cz.Z, flz, cz.residual)
        mu = flz.multipliers[np.argmin(np.abs(np.abs(flz.multipliers) - 1))] \
            if flz is not None and len(flz.multipliers) else complex("nan")
        out.append({"kind": kind, "index": index, name: orb.value, "period": orb.period,
                    "multiplier": [mu.real, mu.imag], "test_value": g, "orbit": orb})
    return out


def continue_orbits(start: OrbitStart, name: str, bounds, *, params=None, adapt_every: int = 3,
                    period_max: float | None = None, compute_floquet: bool = True,
                    amplitude_min: float = 1e-7) -> OrbitBranch:
    """Continue the branch of periodic orbits through ``start`` in ``name`` within
    ``bounds = (lo, hi)`` (module doc).  Never raises after input checks: the
    result carries ``status`` and ``message``."""
    P = ORBIT_PARAMETERS if params is None else params
    R = OrbitRunner(start, name, bounds, P, period_max, compute_floquet)
    ctrl = StepController(P)
    Z, t = np.array(start.Z, float), np.array(start.t, float)
    T0 = R.system.split(Z[:-1])[1]
    period_max = 50 * T0 if period_max is None else period_max
    fl = R.floquet(Z)
    pts = [orbit_point(R.system, name, R.p, Z, fl, float(np.max(np.abs(
        R.system.residual(Z[:-1], _pvec(R.p, start.free, Z[-1]))))))]
    special, status, message = [], "max_steps", f"step budget of {P.max_steps} steps used"
    h = P.h_initial
    gfold = R.fold_test(Z, t)
    for step in range(1, P.max_steps):
        c = R.correct(Z, t, h)
        if not c.converged:
            h = ctrl.after_reject(h)
            if h is None:
                status, message = "failed", f"corrector failed at the minimum step: {c.message}"
                break
            continue
        Zn = c.Z
        v = Zn[-1]
        if not R.lo <= v <= R.hi:
            bound = R.hi if v > R.hi else R.lo
            frac = (bound - Z[-1]) / (v - Z[-1])
            e = np.zeros_like(Z)
            e[-1] = 1.0
            Zb = Z + frac * (Zn - Z)
            R.system.set_reference(R.system.split(Z[:-1])[0])
            cb = bordered_correct(R.system, R.p, Zb, e, tol=P.tol_residual)
            if cb.converged:
                pts.append(orbit_point(R.system, name, R.p, cb.Z, R.floquet(cb.Z), cb.residual))
            status, message = "bounds", f"{name} reached {bound:g}"
            break
        fln = R.floquet(Zn)
        gfold_n = R.fold_test(Zn, t)
        special += _events(R, name, Z, t, h, (fl, fln), (gfold, gfold_n), len(pts), v)
        pts.append(orbit_point(R.system, name, R.p, Zn, fln, c.residual))
        fl = fln
        U, T, _ = R.system.split(Zn[:-1])
        if np.max(np.ptp(U, axis=0)) < amplitude_min:
            status, message = "completed", "the orbit shrank to the equilibrium (a Hopf point)"
            break
        if T > period_max:
            status, message = "completed", (f"period {T:.4g} exceeds {period_max:.4g} "
                                            "(approach to a homoclinic orbit?)")
            break
        t = (Zn - Z) / _wnorm(R.system, Zn - Z)
        Z = Zn
        gfold = R.fold_test(Z, t)
        h = ctrl.after_accept(h, c.iterations)
        if adapt_every and step % adapt_every == 0:
            new = CollocationSystem(R.vf, R.system.mesh.adapted(U), start.free, U)
            Zt = _transfer(R.system, new, Z)
            tt = _transfer(R.system, new, Z + 1e-3 * t) - Zt
            Z, t = Zt, tt / _wnorm(new, tt)
            new.set_reference(new.split(Z[:-1])[0])
            R.system = new
            gfold = R.fold_test(Z, t)
    return OrbitBranch(name, pts, special, status, message, start.info)

"""Starting a branch of periodic orbits: from a Hopf point, a simulation or a
period doubling.

* :func:`start_from_hopf` -- the guess ``x* + eps Re(q e^{2 pi i s})``, period
  ``2 pi / omega`` (:mod:`.hopf`), corrected with the parameter free and the
  amplitude fixed along the eigenfunction (bordered condition with ``t = (V, 0,
  0)``); the branch direction is the secant from the Hopf point to that orbit.
* :func:`start_from_profile` -- any approximate orbit (``profile(t)``, period),
  corrected at fixed parameter; the direction is the tangent with increasing
  (``direction=+1``) or decreasing parameter.
* :func:`start_from_simulation` -- integrate (:mod:`.integrate`) past a
  transient, estimate the period from successive upward crossings, take the last
  period as the profile.
* :func:`start_from_period_doubling` -- at a located period doubling with
  multiplier ``-1`` and eigenfunction ``y`` (``y(s + 1) = -y(s)``), the
  doubled-period orbit ``u(2 sigma)`` perturbed by ``eps y(2 sigma - 1)``,
  ``sigma in [0, 1)``, corrected with the amplitude along ``y`` fixed.
"""

from __future__ import annotations

import numpy as np

from ..errors import ContinuationError
from .collocation import CollocationSystem
from .continuation import OrbitStart
from .corrector import bordered_correct, tangent, weights
from .floquet import floquet
from .hopf import hopf_guess
from .integrate import integrate, period_from_crossings
from .mesh import Mesh

__all__ = ["start_from_hopf", "start_from_profile", "start_from_simulation",
           "start_from_period_doubling"]


def _unit(system, v):
    return v / np.sqrt(v @ (weights(system) * v))


def _fail(what, c):
    raise ContinuationError(f"{what}: the first orbit did not converge ({c.message or 'residual '}"
                            f"{c.residual:.2g})")


def default_start_amplitude(hopf) -> float:
    """Amplitude of the first orbit's guess when none is given: ``1e-2 (1 + max|x*|)``."""
    return 1e-2 * (1 + float(np.max(np.abs(hopf.equilibrium))))


def start_from_hopf(vf, hopf, *, L: int = 40, d: int = 4, eps: float | None = None,
                    value: float | None = None) -> OrbitStart:
    """The first orbit near the :class:`HopfPoint` ``hopf`` (module doc).  ``eps``: the
    amplitude of the guess (default :func:`default_start_amplitude`); ``value``: the
    parameter guess for that amplitude (default the Hopf value; the normal form's
    ``mu0 + dmu`` where known, so that the corrector starts on the bifurcating side)."""
    free = vf.index(hopf.name)
    mesh = Mesh.uniform(L, d)
    eps = default_start_amplitude(hopf) if eps is None else float(eps)
    U0, V = hopf_guess(hopf, mesh, eps)
    system = CollocationSystem(vf, mesh, free, U0)
    Z0 = np.concatenate([system.pack(U0, hopf.period),
                         [hopf.value if value is None else float(value)]])
    t = _unit(system, np.concatenate([V.ravel(), np.zeros(2)]))
    c = bordered_correct(system, hopf.params, Z0, t)
    if not c.converged:
        _fail("start from the Hopf point", c)
    Zh = np.concatenate([system.pack(np.broadcast_to(hopf.equilibrium, U0.shape), hopf.period),
                         [hopf.value]])
    return OrbitStart(vf, mesh, free, hopf.params, c.Z, _unit(system, c.Z - Zh),
                      {"from": "hopf", **hopf.to_dict(), "eps": eps})


def start_from_profile(vf, p, name, profile, period, *, L: int = 40, d: int = 4,
                       direction: int = 1, info=None) -> OrbitStart:
    """Correct the approximate orbit ``profile(t)`` (``(len(t), n)``, ``t in [0,
    period)``) at the parameter vector ``p`` and orient the branch (module doc)."""
    free = vf.index(name)
    mesh = Mesh.uniform(L, d)
    U0 = np.asarray(profile(mesh.nodes() * period), dtype=float).reshape(mesh.N, vf.n)
    for _ in range(2):   # correct, adapt the mesh to the orbit, correct again
        system = CollocationSystem(vf, mesh, free, U0)
        Z0 = np.concatenate([system.pack(U0, period), [p[free]]])
        e = np.zeros_like(Z0)
        e[-1] = 1.0
        c = bordered_correct(system, p, Z0, e, max_iterations=15)
        if not c.converged:
            _fail("start from a profile", c)
        U, period, _ = system.split(c.Z[:-1])
        _check_not_constant(U, f"start from a {(info or {}).get('from', 'profile')}")
        newmesh = mesh.adapted(U)
        U0, mesh = mesh.transfer(U, newmesh), newmesh
    system = CollocationSystem(vf, mesh, free, U0)
    c = bordered_correct(system, p, np.concatenate([system.pack(U0, period), [p[free]]]), e)
    if not c.converged:
        _fail("start from a profile", c)
    t = tangent(system, p, c.Z, e) * np.sign(direction or 1)
    return OrbitStart(vf, mesh, free, p, c.Z, t, dict(info or {"from": "profile"}))


def _check_not_constant(U, what):
    """A constant profile solves the collocation system for every period: the corrector
    has converged to an equilibrium, not to a periodic orbit."""
    amp = float(np.max(np.ptp(U, axis=0)))
    if not amp > 1e-8 * (1 + float(np.max(np.abs(U)))):
        raise ContinuationError(f"{what}: the corrector converged to an equilibrium (amplitude "
                                f"{amp:.2g}), not to a periodic orbit")


def start_from_simulation(vf, p, name, *, history=None, t_end: float = 400.0,
                          dt: float | None = None, variable: int = 0, L: int = 40, d: int = 4,
                          direction: int = 1) -> OrbitStart:
    """Simulate, estimate the period, start from the last period (module doc).

    Raises
    ------
    ContinuationError
        If the simulation diverges, does not settle on an oscillation (fewer than
        three crossings or spacings varying by more than 1e-3 relative), or decays to
        an equilibrium (the corrector then converges to the constant solution).
    """
    tau = vf.delays(p)
    dt = float(np.min(tau)) / max(1, int(np.ceil(np.min(tau) / 0.01))) if dt is None else dt
    if history is None:
        history = vf.equilibrium(p) + 0.1 * (1 + np.arange(vf.n))
    with np.errstate(all="ignore"):       # a diverging run is reported below, not warned about
        traj = integrate(vf, p, history, t_end, dt)
    bad = ~np.all(np.isfinite(traj.x), axis=1)
    if np.any(bad):
        raise ContinuationError(f"start from a simulation: the simulation diverged (the state is "
                                f"not finite from t = {traj.t[np.argmax(bad)]:.4g})")
    cr, T = period_from_crossings(traj, variable)
    if len(cr) < 3:
        raise ContinuationError(f"start from a simulation: no settled oscillation by t = {t_end:g} "
                                f"(fewer than three crossings of the mean in the second half)")
    spread = np.ptp(np.diff(cr[-11:])) / T
    if not np.isfinite(T) or spread > 1e-3:
        raise ContinuationError(f"start from a simulation: no settled oscillation by t = {t_end:g} "
                                f"(relative spread of the periods {spread:.2g})")
    t0 = cr[-1] - T
    return start_from_profile(vf, p, name, lambda s: traj(t0 + np.asarray(s)), T, L=L, d=d,
                              direction=direction,
                              info={"from": "simulation", "t_end": t_end, "dt": dt,
                                    "period_estimate": T})


def start_from_period_doubling(vf, special, *, eps: float = 1e-2) -> OrbitStart:
    """The doubled-period branch at a located ``period_doubling`` special point of an
    :class:`OrbitBranch` (module doc)."""
    orb = special["orbit"]
    free = vf.index(orb.parameter)
    sys1 = CollocationSystem(vf, orb.mesh, free, orb.profile)
    z1 = sys1.pack(orb.profile, orb.period)
    fl = floquet(sys1, z1, orb.params, vectors=True)
    k = int(np.argmin(np.abs(fl.multipliers + 1)))
    v = fl.vectors[:, k]
    v = np.real(v / v[np.argmax(np.abs(v))])
    N, n = orb.mesh.N, vf.n
    Y = np.roll(v.reshape(N, n), 1, axis=0)       # y(s_j - 1) at the nodes j = 0..N-1
    t2 = np.concatenate([orb.mesh.t / 2, 0.5 + orb.mesh.t[1:] / 2])
    mesh2 = Mesh(t2, orb.mesh.d)
    U2 = np.vstack([orb.profile, orb.profile])
    Y2 = np.vstack([Y, -Y])
    system = CollocationSystem(vf, mesh2, free, U2)
    Zpd = np.concatenate([system.pack(U2, 2 * orb.period), [orb.value]])
    tdir = _unit(system, np.concatenate([Y2.ravel(), np.zeros(2)]))
    c = bordered_correct(system, orb.params, Zpd + eps * tdir, tdir, max_iterations=15)
    if not c.converged:
        _fail("start at the period doubling", c)
    return OrbitStart(vf, mesh2, free, orb.params, c.Z, _unit(system, c.Z - Zpd),
                      {"from": "period_doubling", orb.parameter: orb.value,
                       "period": 2 * orb.period, "eps": eps})

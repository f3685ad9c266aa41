"""Hopf points of a model's equilibrium along one parameter, and the orbit guess there.

At an equilibrium ``x*(p)`` with linearisation ``A_0, A_1, ..., A_m`` the
characteristic matrix is

.. math:: \\Delta(\\lambda) = \\lambda I - A_0 - \\sum_k A_k e^{-\\lambda \\tau_k}.

A Hopf point is a parameter ``p`` with a root ``lambda = i omega``, ``omega > 0``.
Candidates come from changes of the unstable-root count of the model's
characteristic function along a grid (the engine's ``count_unstable``); each
change is narrowed by bisection on the count and refined by Newton (``fsolve``)
on ``nu(omega, p) = 0``, ``nu`` the eigenvalue of ``Delta(i omega; p)`` of
smallest modulus (well defined also where the kernel is double, e.g. two
identical planar components).  A count change with no root ``i omega``,
``omega > 0``, nearby is a fold of the equilibrium and is skipped.

The right null vector ``q`` (``Delta(i omega) q = 0``) gives the small orbit
``x(t) ~ x* + eps Re(q e^{i omega t})`` of period ``2 pi / omega``.  Where the
kernel is two-dimensional the isotropic null vector (``q^T q = 0``: real and
imaginary parts orthogonal and of equal length) is taken: in a rotationally
symmetric system it starts the rotating wave rather than a standing wave.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import fsolve

from ..bifurcation._nf_arith import characteristic_matrix as delta_matrix

__all__ = ["HopfPoint", "characteristic_matrix", "hopf_points", "refine_hopf", "hopf_guess"]


class HopfPoint:
    """``parameter`` value, ``omega``, null vector ``q`` (max-norm 1) and ``equilibrium``."""

    def __init__(self, name, value, omega, q, equilibrium, params):
        self.name, self.value, self.omega = name, float(value), float(omega)
        self.q, self.equilibrium, self.params = q, equilibrium, params

    @property
    def period(self) -> float:
        return 2 * np.pi / self.omega

    def to_dict(self) -> dict:
        return {"parameter": self.name, "value": self.value, "omega": self.omega,
                "period": self.period}

    def __repr__(self):
        return f"HopfPoint({self.name}={self.value:.8g}, omega={self.omega:.8g})"


def characteristic_matrix(vf, p, lam, xeq=None) -> np.ndarray:
    """``Delta(lam)`` of the equilibrium at the parameter vector ``p`` (module doc), built by
    the engine's :func:`ddecont.bifurcation._nf_arith.characteristic_matrix` from the
    linearisation ``A_0, ..., A_m`` and the delays."""
    xeq = vf.equilibrium(p) if xeq is None else xeq
    return delta_matrix(vf.linearisation(xeq, p), vf.delays(p), lam)


def _smallest_eig(vf, p, omega):
    ev = np.linalg.eigvals(characteristic_matrix(vf, p, 1j * omega))
    return ev[np.argmin(np.abs(ev))]


def _omega_guess(vf, p):
    """The ``omega > 0`` minimising ``sigma_min(Delta(i omega))`` on a grid up to the
    bound ``|omega| <= |A_0| + sum |A_k|``."""
    xeq = vf.equilibrium(p)
    A = vf.linearisation(xeq, p)
    wmax = sum(np.linalg.norm(a, 2) for a in A) * 1.05 + 1e-3
    ws = np.linspace(wmax * 1e-4, wmax, 4000)
    s = np.array([np.linalg.svd(characteristic_matrix(vf, p, 1j * w, xeq), compute_uv=False)[-1]
                  for w in ws])
    return ws[np.argmin(s)], float(np.min(s)) / max(1.0, wmax)


def refine_hopf(vf, free: int, p, omega0, tol: float = 1e-11):
    """Newton for ``(omega, p_free)`` with ``Delta(i omega; p) q = 0``; returns
    ``(value, omega)`` or ``None`` when it does not converge to ``omega > 0``."""
    def F(v):
        pp = np.array(p, dtype=float)
        pp[free] = v[1]
        try:
            nu = _smallest_eig(vf, pp, v[0])
        except Exception:  # noqa: BLE001 -- no equilibrium there: not a Hopf point
            return [1e3, 1e3]
        return [nu.real, nu.imag]
    sol, info, ier, _ = fsolve(F, [omega0, p[free]], full_output=True, xtol=1e-13)
    if ier != 1 or not sol[0] > 1e-8 or np.max(np.abs(info["fvec"])) > tol * (1 + abs(sol[0])):
        return None
    return float(sol[1]), float(sol[0])


def null_vector(D, rel_tol: float = 1e-6) -> np.ndarray:
    """Right null vector of ``D`` (max-norm 1, largest entry real); the isotropic one
    of a two-dimensional kernel (module doc)."""
    _, s, Vh = np.linalg.svd(D)
    k = int(np.sum(s <= rel_tol * max(s[0], 1.0)))
    if k >= 2:
        u, v = Vh[-1].conj(), Vh[-2].conj()
        a, b, c = u @ u, 2 * (u @ v), v @ v
        r = np.roots([a, b, c]) if abs(a) > 1e-14 else np.array([np.inf])
        q = v if not np.isfinite(r[0]) else r[0] * u + v
    else:
        q = Vh[-1].conj()
    i = np.argmax(np.abs(q))
    return q * (abs(q[i]) / q[i]) / abs(q[i])


def hopf_points(model, vf, name: str, lo: float, hi: float, fixed: dict, n_grid: int = 41):
    """Hopf points of the equilibrium for ``name`` in ``[lo, hi]``, and the grid of
    unstable-root counts ``(values, counts)`` (``None`` where uncounted)."""
    from ..roots import count_unstable
    d = model.derive()
    free = vf.index(name)

    def count(v):
        vals = dict(fixed)
        vals[name] = float(v)
        try:
            return count_unstable(d.cf, **d.point(**vals)).count
        except Exception:  # noqa: BLE001 -- reported as an uncounted grid point
            return None
    grid = np.linspace(lo, hi, n_grid)
    counts = [count(v) for v in grid]
    out = []
    for a, b, ca, cb in zip(grid[:-1], grid[1:], counts[:-1], counts[1:]):
        if ca is None or cb is None or ca == cb:
            continue
        for _ in range(12):
            mid = 0.5 * (a + b)
            cm = count(mid)
            if cm is None:
                break
            a, b, ca = (mid, b, cm) if cm == ca else (a, mid, ca)
        p = vf.parameter_vector({**fixed, name: 0.5 * (a + b)})
        w0, _ = _omega_guess(vf, p)
        ref = refine_hopf(vf, free, p, w0)
        slack = 1e-6 + 1e-3 * (b - a)
        if ref is None or not a - slack <= ref[0] <= b + slack:
            continue
        out.append(make_hopf(vf, name, ref[0], ref[1], fixed))
    return out, (grid, counts)


def make_hopf(vf, name, value, omega, fixed) -> HopfPoint:
    """The :class:`HopfPoint` at ``name = value`` with frequency ``omega``."""
    p = vf.parameter_vector({**fixed, name: value})
    xeq = vf.equilibrium(p)
    q = null_vector(characteristic_matrix(vf, p, 1j * omega, xeq))
    return HopfPoint(name, value, omega, q, xeq, p)


def hopf_guess(hopf: HopfPoint, mesh, eps: float):
    """Node values of ``x* + eps Re(q e^{2 pi i s})`` on ``mesh`` and the direction
    ``Re(q e^{2 pi i s})``: ``(U, V)``, both ``(N, n)``."""
    s = mesh.nodes()
    V = np.real(hopf.q[None, :] * np.exp(2j * np.pi * s)[:, None])
    return hopf.equilibrium[None, :] + eps * V, V

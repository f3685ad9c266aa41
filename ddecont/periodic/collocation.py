"""Orthogonal collocation of periodic solutions of DDEs with constant delays.

A periodic solution of period ``T`` of ``x'(t) = F(x(t), x(t - tau_1), ...; p)``
is sought as ``x(t) = u(t / T)``, ``u`` of period 1, which satisfies

.. math::

    u'(s) = T F\\big(u(s), u(s - \\tau_1 / T), \\dots, u(s - \\tau_m / T); p\\big)
            + \\sum_l \\mu_l e_{j_l},                                       (1)

where the delayed arguments are taken modulo 1 (periodic wrap-around).  ``u``
is a continuous piecewise polynomial of degree ``d`` on a mesh (:class:`Mesh`),
(1) is imposed at the ``d`` Gauss-Legendre points of every interval, and the
unknowns are closed by

* the integral phase condition ``int_0^1 u(s) . u_ref'(s) ds = 0`` against a
  reference profile (the previous orbit of a branch), and
* one pinning condition ``int_0^1 (u_j - u_ref,j) ds = 0`` per translation
  symmetry ``j`` of the model (:attr:`VectorField.translations`).

With ``N = L d`` nodes the unknowns are ``z = (u at the nodes (node-major), T)``
(``N n + 1``) and there are ``N n + 1 + s`` equations: with ``s`` translations the
system is overdetermined but consistent (the translated orbits are solutions, the
pins select one), and the correctors solve it in the least-squares sense.  No
unfolding parameters are added: an unfolding ``mu e_j`` of a translation would
admit the drifting (relative periodic) solutions ``x(t) + mu t e_j`` and make
the system singular.  :func:`residual` and :func:`jacobian` also return the
column of the free parameter ``p_j``.  The Jacobian is analytic and sparse
(``scipy.sparse``): blocks of ``d + 1`` columns per row, plus the columns of the
delayed points, which do not make it banded.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

__all__ = ["CollocationSystem"]


def kron_rows(rows, cols, vals, A, n):
    """Triplets of the block matrix ``[A[r] * v]`` for scalar entries ``(r, c, v)``."""
    a = np.arange(n)
    R = (rows[:, None, None] * n + a[None, :, None]) + 0 * a[None, None, :]
    C = (cols[:, None, None] * n + a[None, None, :]) + 0 * a[None, :, None]
    V = vals[:, None, None] * A[rows]
    return R.ravel(), C.ravel(), V.ravel()


class CollocationSystem:
    """The collocation equations (1) on a mesh, for one free parameter.

    Parameters
    ----------
    vf : VectorField
    mesh : Mesh
    free : int
        Index of the free parameter in the parameter vector.
    reference : ndarray (N, n)
        Node values of the reference profile (phase and pinning conditions).
    """

    def __init__(self, vf, mesh, free: int, reference):
        self.vf, self.mesh, self.free = vf, mesh, int(free)
        self.n, self.s = vf.n, len(vf.translations)
        self.cpts, self.w = mesh.gauss()
        N, n = mesh.N, self.n
        c0, v0 = mesh.locate(self.cpts)
        c1, v1 = mesh.locate(self.cpts, derivative=True)
        self._E0 = (c0 % N, v0)
        self._D0 = (c1 % N, v1)
        self.set_reference(reference)
        self.size = N * n + 1
        self.rows = N * n + 1 + self.s

    def set_reference(self, reference) -> None:
        """Use the profile ``reference`` (node values ``(N, n)``) in the phase condition."""
        ref = np.asarray(reference, dtype=float).reshape(self.mesh.N, self.n)
        self.ref = ref
        self.ref_prime = self._apply(self._D0, ref)
        self.ref_mean = self.w @ self._apply(self._E0, ref)

    # -------------------------------------------------------------- helpers
    def split(self, z):
        """``(U (N, n), T, ())`` from the unknown vector ``z``."""
        N, n = self.mesh.N, self.n
        return z[:N * n].reshape(N, n), float(z[N * n]), np.zeros(0)

    def pack(self, U, T, mu=None) -> np.ndarray:
        return np.concatenate([np.asarray(U, dtype=float).ravel(), [float(T)]])

    def node_values(self, U):
        """The solution at the collocation points (the interpolation operator on ``U``)."""
        return self._apply(self._E0, U)

    @staticmethod
    def _apply(op, U):
        cols, vals = op
        return np.einsum("pj,pjn->pn", vals, U[cols])

    def _delayed(self, T, p):
        tau = self.vf.delays(p)
        if np.any(tau <= 0) or not T > 0:
            raise FloatingPointError(f"need positive delays and period (tau={tau}, T={T})")
        N = self.mesh.N
        ops = []
        for tk in tau:
            th = self.cpts - tk / T
            c, v = self.mesh.locate(th)
            cd, vd = self.mesh.locate(th, derivative=True)
            ops.append(((c % N, v), (cd % N, vd)))
        return tau, ops

    def _states(self, U, T, p):
        tau, ops = self._delayed(T, p)
        x = self._apply(self._E0, U)
        ys = [self._apply(E, U) for E, _ in ops]
        return tau, ops, x, ys

    # -------------------------------------------------------------- system
    def residual(self, z, p) -> np.ndarray:
        """Collocation residuals (``N n``, point-major), phase, pins."""
        U, T, _ = self.split(z)
        _, _, x, ys = self._states(U, T, p)
        F = self.vf.f(x.T, [y.T for y in ys], p).T
        R = self._apply(self._D0, U) - T * F
        phase = np.sum(self.w[:, None] * x * self.ref_prime)
        pins = [self.w @ x[:, j] - self.ref_mean[j] for j in self.vf.translations]
        return np.concatenate([R.ravel(), [phase], pins])

    def jacobian(self, z, p):
        """``(J, dR/dp_free)``: the sparse Jacobian in ``z`` (``rows x size``) and the
        parameter column."""
        U, T, _ = self.split(z)
        N, n, s = self.mesh.N, self.n, self.s
        tau, ops, x, ys = self._states(U, T, p)
        Js = self.vf.jacobians(x.T, [y.T for y in ys], p)
        M = len(self.cpts)
        pr = np.repeat(np.arange(M), self.mesh.d + 1)
        rows, cols, vals = [], [], []

        def add(op, A):
            c, v = op
            r_, c_, v_ = kron_rows(pr, c.ravel(), v.ravel(), A, n)
            rows.append(r_), cols.append(c_), vals.append(v_)

        add(self._D0, np.broadcast_to(np.eye(n), (M, n, n)))
        add(self._E0, -T * Js[0])
        dT = -self.vf.f(x.T, [y.T for y in ys], p).T
        dtau = self.vf.delay_gradients(p)[:, self.free]
        dp = -T * self.vf.dfdp(x.T, [y.T for y in ys], p, self.free).T
        for k, (E, Dd) in enumerate(ops):
            add(E, -T * Js[k + 1])
            xp = self._apply(Dd, U)
            Axp = np.einsum("pab,pb->pa", Js[k + 1], xp)
            dT -= Axp * tau[k] / T
            dp += Axp * dtau[k]
        rT = np.arange(M * n)
        rows.append(rT), cols.append(np.full(M * n, N * n)), vals.append(dT.ravel())
        # phase row and pin rows
        c0, v0 = self._E0
        wv = (self.w[:, None] * v0)
        for a in range(n):
            rows.append(np.full(wv.size, M * n)), cols.append((c0 * n + a).ravel())
            vals.append((wv * self.ref_prime[:, a][:, None]).ravel())
        for l, j in enumerate(self.vf.translations):
            rows.append(np.full(wv.size, M * n + 1 + l)), cols.append((c0 * n + j).ravel())
            vals.append(wv.ravel())
        J = sps.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(self.rows, self.size))
        col = np.concatenate([dp.ravel(), np.zeros(1 + s)])
        return J, col

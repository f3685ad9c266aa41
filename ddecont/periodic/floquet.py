"""Floquet multipliers of a periodic orbit from the discretised monodromy operator.

The linearisation about the orbit ``u`` (period ``T``, rescaled time ``s = t/T``)

.. math::

    y'(s) = T \\Big(A_0(s) y(s) + \\sum_k A_k(s) y(s - \\tau_k / T)\\Big)

maps a history segment ``y|[-r, 0]``, ``r = max tau_k / T``, to ``y|[1 - r, 1]``:
the monodromy operator, whose nonzero eigenvalues are the Floquet multipliers.
It is discretised with the orbit's own collocation: the history is the
piecewise polynomial on the periodically repeated mesh over the intervals that
meet ``[-r, 0]``; the collocation equations on ``[0, 1]`` (delayed points *not*
wrapped) give the new nodes as a linear function of the history nodes,
``J_new y_new = -J_hist y_hist`` (one LU of ``J_new``, ``N n`` square); the
shifted history is the matrix whose eigenvalues are returned.

The trivial multiplier 1 (the time shift, ``y = u'``) and one more per
translation symmetry of the model (``y = e_j``) are identified as the ones
nearest 1 and reported apart.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from .collocation import kron_rows

__all__ = ["FloquetResult", "monodromy", "floquet"]


class FloquetResult:
    """Multipliers of one orbit.

    Attributes
    ----------
    multipliers : ndarray of complex
        Non-trivial multipliers, largest modulus first (all computed ones).
    trivial : ndarray of complex
        The multipliers identified as trivial (nearest 1), with ``trivial_error``
        their largest distance from 1 (a check of the discretisation).
    stable : bool
        All non-trivial multipliers strictly inside the unit circle (near a bifurcation
        the answer is only as good as the multipliers, see ``trivial_error``).
    vectors : ndarray
        Eigenfunctions of ``multipliers`` over one period: the values ``y(s - 1)`` at the
        nodes ``s_1, ..., s_N = 1`` (``N n`` rows, node-major).
    K : int
        Number of periods in the history.
    """

    def __init__(self, multipliers, vectors, trivial, K):
        self.multipliers, self.vectors = multipliers, vectors
        self.trivial, self.K = trivial, int(K)
        self.trivial_error = float(np.max(np.abs(trivial - 1))) if len(trivial) else 0.0
        self.stable = bool(len(multipliers) == 0 or np.abs(multipliers[0]) < 1)

    def leading(self, k: int = 6) -> list:
        """The ``k`` largest non-trivial multipliers as ``[re, im]`` pairs."""
        return [[float(z.real), float(z.imag)] for z in self.multipliers[:k]]

    def unstable(self) -> int:
        """Number of non-trivial multipliers outside the unit circle."""
        return int(np.sum(np.abs(self.multipliers) > 1))

    def __repr__(self):
        lead = ", ".join(f"{z:.5g}" for z in self.multipliers[:3])
        return (f"FloquetResult(stable={self.stable}, leading=[{lead}], "
                f"trivial_error={self.trivial_error:.1e})")


def _history_start(mesh, r):
    """Unwrapped index of the first node of the interval containing ``-r``."""
    k = np.floor(-r)
    u = -r - k
    i = min(int(np.searchsorted(mesh.t, u, side="right")) - 1, mesh.L - 1)
    return int(k) * mesh.N + i * mesh.d


def monodromy(system, z, p):
    """The discretised monodromy matrix of the orbit ``z`` of ``system``
    (:class:`CollocationSystem`) at parameters ``p``: ``(Mmat, K, step)`` with
    ``step`` the ``(N n, H)`` map from the history nodes (unwrapped ``g0..0``,
    ``g0`` the first node of the interval containing ``-r``) to the new nodes
    ``1..N``; ``Mmat`` is ``(H, H)``."""
    mesh, vf, n = system.mesh, system.vf, system.n
    U, T, _ = system.split(z)
    N, d = mesh.N, mesh.d
    tau = vf.delays(p)
    r = float(np.max(tau)) / T
    K = max(1, int(math.ceil(r - 1e-12)))
    g0 = _history_start(mesh, r)
    c = system.cpts
    x = system.node_values(U)
    cols_d = [mesh.locate(c - tk / T) for tk in tau]
    ys = [np.einsum("pj,pjn->pn", v, U[cc % N]) for cc, v in cols_d]
    Js = vf.jacobians(x.T, [y.T for y in ys], p)
    M = len(c)
    pr = np.repeat(np.arange(M), d + 1)
    width = N - g0 + 1                     # nodes g0..N
    rows, cls, vals = [], [], []

    def add(op, A):
        cc, v = op
        r_, c_, v_ = kron_rows(pr, (cc - g0).ravel(), v.ravel(), A, n)
        rows.append(r_), cls.append(c_), vals.append(v_)

    add(mesh.locate(c, derivative=True), np.broadcast_to(np.eye(n), (M, n, n)))
    add(mesh.locate(c), -T * Js[0])
    for k, op in enumerate(cols_d):
        add(op, -T * Js[k + 1])
    J = sps.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cls))),
                       shape=(M * n, width * n)).toarray()
    H = (1 - g0) * n
    step = -sla.lu_solve(sla.lu_factor(J[:, H:]), J[:, :H])   # (N n, H)
    Mm = np.zeros((H, H))
    shift = N * n                       # new history node g takes old node g + N
    if H > shift:
        Mm[:H - shift, :] = np.eye(H)[shift:, :]
        Mm[H - shift:, :] = step
    else:
        Mm[:, :] = step[shift - H:, :]
    return Mm, K, step


def floquet(system, z, p, *, vectors: bool = False) -> FloquetResult:
    """Floquet multipliers of the orbit ``z`` (see module doc)."""
    Mm, K, step = monodromy(system, z, p)
    if vectors:
        mu, V = np.linalg.eig(Mm)
        V = (step @ V) / np.where(mu == 0, 1.0, mu)   # y(s - 1) at s = s_1..s_N (nodes 1..N)
    else:
        mu, V = np.linalg.eigvals(Mm), None
    ntriv = 1 + system.s
    near = np.argsort(np.abs(mu - 1))[:ntriv]
    rest = np.setdiff1d(np.arange(len(mu)), near)
    order = rest[np.argsort(-np.abs(mu[rest]), kind="stable")]
    return FloquetResult(mu[order], None if V is None else V[:, order], mu[near], K)

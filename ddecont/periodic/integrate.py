"""A small generic fixed-step integrator for DDEs with constant delays.

Classical fourth-order Runge-Kutta for ``x'(t) = F(x(t), x(t - tau_1), ...)``
with step ``dt <= min tau_k`` (so every delayed argument of a stage lies in the
computed past), delayed values from the cubic Hermite interpolant of the stored
solution and its derivative (``F`` at the grid points): global error
``O(dt^4)`` for smooth solutions (after the initial breaking points).  numpy only;
meant for reference solutions, ``ddecont simulate --model`` and starting periodic-orbit
continuation.  With constant delays and a fixed step the interpolation rows and weights
of every delayed stage value are the same at every step and are computed once.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Trajectory", "hermite_stencil", "integrate", "period_from_crossings"]


class Trajectory:
    """``t`` (grid), ``x`` (``(len(t), n)``), ``dx`` (``F`` on the grid), with
    :meth:`__call__` the Hermite interpolant.

    ``left = (k, d)``: at the grid point ``k`` (``t = 0``, where the history meets the
    solution) the derivative jumps; ``dx[k]`` is the right derivative ``F`` and ``d`` the left
    one (the history's), which the interval ``[t_{k-1}, t_k]`` uses.  Without it the
    interpolant of the history's last interval would bend towards ``F(0)``, an error
    ``O(dt)`` in the delayed values of the step ending at ``t = tau`` and ``O(dt^2)`` in the
    solution.
    """

    def __init__(self, t, x, dx, left=None):
        self.t, self.x, self.dx = t, x, dx
        self.dt = t[1] - t[0]
        self.left = left

    def __call__(self, s) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        i = np.clip(np.floor((s - self.t[0]) / self.dt).astype(int), 0, len(self.t) - 2)
        h = self.dt
        u = ((s - self.t[i]) / h)[:, None]
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        d1 = self.dx[i + 1]
        if self.left is not None:
            at = (i + 1) == self.left[0]
            if at.any():
                d1 = d1.copy()
                d1[at] = self.left[1]
        return (h00 * self.x[i] + h10 * h * self.dx[i] + h01 * self.x[i + 1]
                + h11 * h * d1)


def hermite_stencil(offsets) -> tuple:
    """Rows and weights of the cubic Hermite interpolant at ``t_i + o h`` for fixed offsets.

    For an offset ``o`` (in steps, ``o = c - tau_k / h``) write ``o = q + u`` with ``q``
    integer and ``0 <= u < 1``; the value at ``t_i + o h`` is

    .. math:: h_{00}(u) x_{i+q} + h_{10}(u) h x'_{i+q} + h_{01}(u) x_{i+q+1}
              + h_{11}(u) h x'_{i+q+1}

    whatever ``i``: the interpolation weights are constant along a fixed-step run.  Returns
    ``(q, w)``: ``q`` the integer shifts (``len(offsets)``) and ``w`` (``(len(offsets), 2, 3)``)
    the weights of ``(x, h x'_left-end, h x'_right-end)`` at the rows ``i + q`` (left end of
    the interval) and ``i + q + 1`` (right end); unused entries are 0.  An offset within rounding of an integer is taken as that
    integer (``u = 0``: the grid value itself)."""
    o = np.asarray(offsets, dtype=float)
    r = np.round(o)
    o = np.where(np.abs(o - r) <= 64 * np.finfo(float).eps * np.maximum(1.0, np.abs(o)), r, o)
    q = np.floor(o)
    u = o - q
    w = np.zeros((o.size, 2, 3))
    w[:, 0, 0], w[:, 0, 1] = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
    w[:, 1, 0], w[:, 1, 2] = -2 * u**3 + 3 * u**2, u**3 - u**2
    return q.astype(int), w


def integrate(vf, p, history, t_end: float, dt: float) -> Trajectory:
    """Integrate ``vf`` (a :class:`VectorField`) at the parameter vector ``p``
    from ``t = 0`` to ``t_end`` with step ``dt``.

    ``history``: a constant state (length ``n``) or a callable ``phi(t)`` returning
    ``(len(t), n)`` for ``t <= 0``.  The returned trajectory starts at
    ``-max tau`` (the history, sampled on the same grid).

    The delayed values of the stages (``t_i + c dt - tau_k``, ``c = 0, 1/2, 1``) lie at fixed
    offsets from the grid: their Hermite rows and weights (:func:`hermite_stencil`) are
    computed once, and each step gathers the ``3 m`` delayed states in one product.
    """
    tau = vf.delays(p)
    if not 0 < dt <= np.min(tau) + 1e-15:
        raise ValueError(f"dt must be in (0, min delay = {np.min(tau):g}], got {dt}")
    n, m = vf.n, len(tau)
    kh = int(np.ceil(np.max(tau) / dt))
    steps = int(np.ceil(t_end / dt))
    t = dt * np.arange(-kh, steps + 1)
    # z[j] = (x_j, x'_j as a left end, x'_j as a right end): they differ at j = kh only,
    # where the derivative jumps from the history's to F(0) (:class:`Trajectory`)
    z = np.zeros((len(t), 3, n))
    if callable(history):
        th = t[:kh + 1]
        z[:kh + 1, 0] = history(th)
        eps = 1e-6 * max(dt, 1e-3)
        z[:kh + 1, 1] = (history(th + eps) - history(th - eps)) / (2 * eps)
        z[:kh + 1, 2] = z[:kh + 1, 1]
    else:
        z[:kh + 1, 0] = np.asarray(history, dtype=float)[None, :]
    q, w = hermite_stencil(np.concatenate([c - tau / dt for c in (0.0, 0.5, 1.0)]))
    w[:, :, 1:] *= dt
    rows = np.stack([q, q + 1], axis=1)
    w = w.reshape(3 * m, 1, 6)
    f = vf.point_function(p)

    def F(xs, ys):
        try:
            return f(*xs.tolist(), *ys)
        except ArithmeticError:      # Python floats raise where numpy gives inf or nan
            return f(*xs, *np.asarray(ys))

    def lags(i, lo=0, hi=3 * m):
        g = z[i + rows[lo:hi]].reshape(hi - lo, 6, n)
        return (w[lo:hi] @ g).reshape((hi - lo) * n).tolist()

    # with tau_k <= 2 dt a stage c > 0 reads x'(t_i) = k1: gather those after k1
    late = int(np.max(q[m:])) + 1 >= 0
    h2, h6, b = dt / 2, dt / 6, m * n
    for i in range(kh, kh + steps):
        xi = z[i, 0]
        y = lags(i, 0, m) if late else lags(i)
        k1 = F(xi, y[:b])
        z[i, 1] = k1
        if i > kh:
            z[i, 2] = k1
        if late:
            y = y + lags(i, m)
        k2 = F(xi + h2 * k1, y[b:2 * b])
        k3 = F(xi + h2 * k2, y[b:2 * b])
        k4 = F(xi + dt * k3, y[2 * b:])
        z[i + 1, 0] = xi + h6 * (k1 + 2 * k2 + 2 * k3 + k4)
    z[-1, 1] = F(z[-1, 0], lags(len(t) - 1, 0, m))
    x, dx = np.ascontiguousarray(z[:, 0]), np.ascontiguousarray(z[:, 1])
    return Trajectory(t, x, dx, left=(kh, z[kh, 2].copy()))


def period_from_crossings(traj: Trajectory, variable: int = 0, t_from: float | None = None):
    """Upward crossings of ``x_variable`` through its mean after ``t_from`` (Hermite
    interpolation refined by bisection): ``(crossings, period)`` with the period the
    mean spacing of the last ten crossings (``nan`` with fewer than three)."""
    t0 = traj.t[len(traj.t) // 2] if t_from is None else t_from
    sel = traj.t >= t0
    ts, xs = traj.t[sel], traj.x[sel, variable]
    level = 0.5 * (xs.max() + xs.min())
    idx = np.nonzero((xs[:-1] < level) & (xs[1:] >= level))[0]
    out = []
    for i in idx:
        a, b = ts[i], ts[i + 1]
        for _ in range(60):
            m = 0.5 * (a + b)
            if traj(m)[0, variable] < level:
                a = m
            else:
                b = m
        out.append(0.5 * (a + b))
    out = np.array(out)
    per = float(np.mean(np.diff(out[-11:]))) if len(out) >= 3 else float("nan")
    return out, per

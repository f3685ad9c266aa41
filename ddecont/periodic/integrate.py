"""A small generic fixed-step integrator for DDEs with constant delays.

Classical fourth-order Runge-Kutta for ``x'(t) = F(x(t), x(t - tau_1), ...)``
with step ``dt <= min tau_k`` (so every delayed argument of a stage lies in the
computed past), delayed values from the cubic Hermite interpolant of the stored
solution and its derivative (``F`` at the grid points): global error
``O(dt^4)`` for smooth solutions (after the initial breaking points).  numpy only;
meant for reference solutions and for starting periodic-orbit continuation, not
for speed.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Trajectory", "integrate", "period_from_crossings"]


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


def integrate(vf, p, history, t_end: float, dt: float) -> Trajectory:
    """Integrate ``vf`` (a :class:`VectorField`) at the parameter vector ``p``
    from ``t = 0`` to ``t_end`` with step ``dt``.

    ``history``: a constant state (length ``n``) or a callable ``phi(t)`` returning
    ``(len(t), n)`` for ``t <= 0``.  The returned trajectory starts at
    ``-max tau`` (the history, sampled on the same grid).
    """
    tau = vf.delays(p)
    if not 0 < dt <= np.min(tau) + 1e-15:
        raise ValueError(f"dt must be in (0, min delay = {np.min(tau):g}], got {dt}")
    n = vf.n
    kh = int(np.ceil(np.max(tau) / dt))
    steps = int(np.ceil(t_end / dt))
    t = dt * np.arange(-kh, steps + 1)
    x = np.zeros((len(t), n))
    dx = np.zeros_like(x)
    if callable(history):
        th = t[:kh + 1]
        x[:kh + 1] = history(th)
        eps = 1e-6 * max(dt, 1e-3)
        dx[:kh + 1] = (history(th + eps) - history(th - eps)) / (2 * eps)
    else:
        x[:kh + 1] = np.asarray(history, dtype=float)[None, :]
    traj = Trajectory(t, x, dx, left=(kh, dx[kh].copy()))

    def rhs(s, xs):
        lag = [traj(s - tk).T for tk in tau]
        return vf.f(xs[:, None], lag, p)[:, 0]

    for i in range(kh, kh + steps):
        s, xi = t[i], x[i]
        k1 = rhs(s, xi)
        dx[i] = k1
        k2 = rhs(s + dt / 2, xi + dt / 2 * k1)
        k3 = rhs(s + dt / 2, xi + dt / 2 * k2)
        k4 = rhs(s + dt, xi + dt * k3)
        x[i + 1] = xi + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    dx[-1] = rhs(t[-1], x[-1])
    return traj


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

"""Compiled RK4 kernels for the delay-coupled swarm, Eq. (1) of Hindes et al.

Model (Eq. 1), ``r_i`` in R^2, ``v_i = r_i'``::

    m v_i' = [alpha - beta |v_i|^2] v_i + a/(N-1) sum_{j != i} [r_j(t - tau) - r_i] + xi_i(t)

Two forms of the coupling are integrated:

* **exact** (the default): ``sum_{j != i} r_j(t-tau) = N Rcm(t-tau) - r_i(t-tau)``, so the force is
  ``a/(N-1) [N Rcm(t-tau) - r_i(t-tau)] - a r_i``, O(N) per step;
* **mean field** (``N >> 1``, the paper's Note 2): the sum runs over all ``j``, the force is
  ``a [Rcm(t-tau) - r_i]``.

Both are written as ``a (T_i - r_i)`` with the *delayed target* ``T_i = Rcm(t-tau)`` (mean field)
or ``T_i = [N Rcm(t-tau) - r_i(t-tau)]/(N-1)`` (exact).

Scheme: classical fixed-step RK4 with ``dt = tau/K`` (``K`` a positive integer), so the delayed
times of stages 1 and 4 fall on stored grid points and those of stages 2-3 halfway between two of
them; the half-step value comes from the cubic Hermite interpolant built from the stored positions
*and* velocities (both are state), ``p(1/2) = (p0 + p1)/2 + dt (v0 - v1)/8`` (error O(dt^4)).
The history lives in a ring buffer of ``K + 1`` slots: the centre of mass ``(X, Y, VX, VY)`` only
for the mean-field form (memory O(K)), every agent's ``(x, y, u, v)`` for the exact form (memory
O(N K)); never O(N * steps).

Noise: ``<xi_ik(t) xi_jl(t')> = 2 D delta_ij delta_kl delta(t - t')``, integrated by adding the
Wiener increment ``sqrt(2 D dt)/m * N(0, 1)`` to each velocity component after the deterministic
RK4 step (strong order 1 for additive noise; order 4 when ``D = 0``).  The normals come from the
numpy ``Generator`` passed in, so a seed reproduces a run exactly.

State layout: ``state[0..3, i] = (x_i, y_i, u_i, v_i)``.  Observables recorded (one row, see
:data:`OBSERVABLE_COLUMNS`) are computed by :func:`observe`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["OBSERVABLE_COLUMNS", "observe", "advance_mean_field", "advance_exact",
           "centre_of_mass"]

#: Columns of the observable table, in order.
OBSERVABLE_COLUMNS = (
    "t",                  # time
    "X", "Y",             # centre of mass R(t), lab frame
    "VX", "VY",           # its velocity
    "spread",             # sqrt(<|r_i - R|^2>)
    "mean_radius",        # <|r_i - R|>
    "radius_dispersion",  # std of |r_i - R|
    "milling",            # <|(r_i - R) x (v_i - V)|> / <|r_i - R| |v_i - V|>   (1: circular motion)
    "rotation_sign",      # <(r_i - R) x (v_i - V)> / <|...|>  (+1 all counter-clockwise)
    "polarization",       # |V| / <|v_i|>   (1: all move together)
    "mean_speed",         # <|v_i|>
    "agent_dx", "agent_dy",   # tracked agent relative to the centre of mass
    "agent_radius_dev",   # |r_j| - <|r_k|> (polar radii about the origin)
)
NCOL = len(OBSERVABLE_COLUMNS)

_FM = {"reassoc", "contract", "nsz", "arcp"}  # no nnan/ninf: finiteness checks must survive


@njit(cache=True, fastmath=_FM)
def centre_of_mass(state):
    """Return ``(X, Y, VX, VY)``, the means of the four state rows."""
    n = state.shape[1]
    sx = 0.0
    sy = 0.0
    su = 0.0
    sv = 0.0
    for i in range(n):
        sx += state[0, i]
        sy += state[1, i]
        su += state[2, i]
        sv += state[3, i]
    return sx / n, sy / n, su / n, sv / n


@njit(cache=True)
def observe(state, t, track, out):
    """Fill ``out`` (length ``NCOL``) with the observables of :data:`OBSERVABLE_COLUMNS`."""
    n = state.shape[1]
    X, Y, VX, VY = centre_of_mass(state)
    s_d2 = 0.0
    s_d = 0.0
    s_abscross = 0.0
    s_cross = 0.0
    s_dw = 0.0
    s_speed = 0.0
    s_rho = 0.0
    for i in range(n):
        dx = state[0, i] - X
        dy = state[1, i] - Y
        wx = state[2, i] - VX
        wy = state[3, i] - VY
        d2 = dx * dx + dy * dy
        d = math.sqrt(d2)
        c = dx * wy - dy * wx
        s_d2 += d2
        s_d += d
        s_cross += c
        s_abscross += abs(c)
        s_dw += d * math.sqrt(wx * wx + wy * wy)
        s_speed += math.sqrt(state[2, i] ** 2 + state[3, i] ** 2)
        s_rho += math.sqrt(state[0, i] ** 2 + state[1, i] ** 2)
    out[0] = t
    out[1] = X
    out[2] = Y
    out[3] = VX
    out[4] = VY
    out[5] = math.sqrt(s_d2 / n)
    out[6] = s_d / n
    var = s_d2 / n - (s_d / n) ** 2
    out[7] = math.sqrt(var) if var > 0.0 else 0.0
    out[8] = s_abscross / s_dw if s_dw > 0.0 else 0.0
    out[9] = s_cross / s_abscross if s_abscross > 0.0 else 0.0
    out[10] = math.sqrt(VX * VX + VY * VY) / (s_speed / n) if s_speed > 0.0 else 0.0
    out[11] = s_speed / n
    out[12] = state[0, track] - X
    out[13] = state[1, track] - Y
    out[14] = math.sqrt(state[0, track] ** 2 + state[1, track] ** 2) - s_rho / n


@njit(cache=True, fastmath=_FM, inline="always")
def _accel(x, y, u, v, tx, ty, a, alpha, beta, inv_m):
    s = alpha - beta * (u * u + v * v)
    return (s * u + a * (tx - x)) * inv_m, (s * v + a * (ty - y)) * inv_m


@njit(cache=True, fastmath=_FM, inline="always")
def _rk4_agent(x, y, u, v, tx0, ty0, txm, tym, tx1, ty1, a, alpha, beta, inv_m, dt):
    """One RK4 step of one agent with the delayed targets at t, t + dt/2, t + dt."""
    h2 = 0.5 * dt
    ax1, ay1 = _accel(x, y, u, v, tx0, ty0, a, alpha, beta, inv_m)
    x2 = x + h2 * u
    y2 = y + h2 * v
    u2 = u + h2 * ax1
    v2 = v + h2 * ay1
    ax2, ay2 = _accel(x2, y2, u2, v2, txm, tym, a, alpha, beta, inv_m)
    x3 = x + h2 * u2
    y3 = y + h2 * v2
    u3 = u + h2 * ax2
    v3 = v + h2 * ay2
    ax3, ay3 = _accel(x3, y3, u3, v3, txm, tym, a, alpha, beta, inv_m)
    x4 = x + dt * u3
    y4 = y + dt * v3
    u4 = u + dt * ax3
    v4 = v + dt * ay3
    ax4, ay4 = _accel(x4, y4, u4, v4, tx1, ty1, a, alpha, beta, inv_m)
    h6 = dt / 6.0
    return (x + h6 * (u + 2.0 * (u2 + u3) + u4),
            y + h6 * (v + 2.0 * (v2 + v3) + v4),
            u + h6 * (ax1 + 2.0 * (ax2 + ax3) + ax4),
            v + h6 * (ay1 + 2.0 * (ay2 + ay3) + ay4))


@njit(cache=True)
def _add_noise(state, sigma, rng):
    n = state.shape[1]
    for i in range(n):
        state[2, i] += sigma * rng.standard_normal()
        state[3, i] += sigma * rng.standard_normal()


@njit(cache=True, fastmath=_FM)
def advance_mean_field(state, cm_hist, head, step0, nsteps, dt, a, alpha, beta, m,
                       sigma, rng, rec_every, obs, row0, track):
    """Advance the mean-field form by up to ``nsteps`` RK4 steps.

    Parameters
    ----------
    state : float64[4, N]
        ``(x, y, u, v)`` at step ``step0``; updated in place.
    cm_hist : float64[K+1, 4]
        Ring buffer of the centre of mass ``(X, Y, VX, VY)`` at steps ``step0-K .. step0``;
        slot ``head`` holds step ``step0``.  Updated in place.
    sigma : float
        Velocity noise increment per step, ``sqrt(2 D dt)/m`` (0: deterministic).
    rec_every, obs, row0, track
        Every ``rec_every``-th global step the observables go to ``obs[row]`` (row0 is the row
        of the next record); ``track`` is the agent whose relative motion is recorded.

    Returns
    -------
    (head, steps_done, next_row, ok) : ok is False if the state stopped being finite.
    """
    n = state.shape[1]
    nslot = cm_hist.shape[0]
    inv_m = 1.0 / m
    row = row0
    for k in range(nsteps):
        s0 = (head + 1) % nslot          # step n - K : delayed time of stage 1
        s1 = (head + 2) % nslot          # step n - K + 1 : stage 4
        X0 = cm_hist[s0, 0]
        Y0 = cm_hist[s0, 1]
        X1 = cm_hist[s1, 0]
        Y1 = cm_hist[s1, 1]
        Xm = 0.5 * (X0 + X1) + 0.125 * dt * (cm_hist[s0, 2] - cm_hist[s1, 2])
        Ym = 0.5 * (Y0 + Y1) + 0.125 * dt * (cm_hist[s0, 3] - cm_hist[s1, 3])
        for i in range(n):
            x, y, u, v = _rk4_agent(state[0, i], state[1, i], state[2, i], state[3, i],
                                    X0, Y0, Xm, Ym, X1, Y1, a, alpha, beta, inv_m, dt)
            state[0, i] = x
            state[1, i] = y
            state[2, i] = u
            state[3, i] = v
        if sigma > 0.0:
            _add_noise(state, sigma, rng)
        X, Y, VX, VY = centre_of_mass(state)
        head = s0                        # overwrite the oldest slot with step n + 1
        cm_hist[head, 0] = X
        cm_hist[head, 1] = Y
        cm_hist[head, 2] = VX
        cm_hist[head, 3] = VY
        step = step0 + k + 1
        if step % rec_every == 0:
            observe(state, step * dt, track, obs[row])
            row += 1
            if not (math.isfinite(X) and math.isfinite(VX) and math.isfinite(Y)
                    and math.isfinite(VY)):
                return head, k + 1, row, False
    return head, nsteps, row, True


@njit(cache=True, fastmath=_FM)
def advance_exact(state, hist, cm_hist, head, step0, nsteps, dt, a, alpha, beta, m,
                  sigma, rng, rec_every, obs, row0, track):
    """Advance the exact form (``j != i``) by up to ``nsteps`` RK4 steps.

    As :func:`advance_mean_field`, plus ``hist`` (float64[K+1, 4, N]), the ring buffer of every
    agent's ``(x, y, u, v)``; the delayed target is ``[N Rcm(t-tau) - r_i(t-tau)]/(N-1)``.
    """
    n = state.shape[1]
    nslot = cm_hist.shape[0]
    inv_m = 1.0 / m
    cn = n / (n - 1.0)
    c1 = 1.0 / (n - 1.0)
    q = 0.125 * dt
    row = row0
    for k in range(nsteps):
        s0 = (head + 1) % nslot
        s1 = (head + 2) % nslot
        X0 = cn * cm_hist[s0, 0]
        Y0 = cn * cm_hist[s0, 1]
        X1 = cn * cm_hist[s1, 0]
        Y1 = cn * cm_hist[s1, 1]
        Xm = 0.5 * (X0 + X1) + cn * q * (cm_hist[s0, 2] - cm_hist[s1, 2])
        Ym = 0.5 * (Y0 + Y1) + cn * q * (cm_hist[s0, 3] - cm_hist[s1, 3])
        h0 = hist[s0]
        h1 = hist[s1]
        for i in range(n):
            px0 = h0[0, i]
            py0 = h0[1, i]
            px1 = h1[0, i]
            py1 = h1[1, i]
            pxm = 0.5 * (px0 + px1) + q * (h0[2, i] - h1[2, i])
            pym = 0.5 * (py0 + py1) + q * (h0[3, i] - h1[3, i])
            x, y, u, v = _rk4_agent(state[0, i], state[1, i], state[2, i], state[3, i],
                                    X0 - c1 * px0, Y0 - c1 * py0,
                                    Xm - c1 * pxm, Ym - c1 * pym,
                                    X1 - c1 * px1, Y1 - c1 * py1,
                                    a, alpha, beta, inv_m, dt)
            state[0, i] = x
            state[1, i] = y
            state[2, i] = u
            state[3, i] = v
        if sigma > 0.0:
            _add_noise(state, sigma, rng)
        X, Y, VX, VY = centre_of_mass(state)
        head = s0
        cm_hist[head, 0] = X
        cm_hist[head, 1] = Y
        cm_hist[head, 2] = VX
        cm_hist[head, 3] = VY
        hn = hist[head]
        for i in range(n):
            hn[0, i] = state[0, i]
            hn[1, i] = state[1, i]
            hn[2, i] = state[2, i]
            hn[3, i] = state[3, i]
        step = step0 + k + 1
        if step % rec_every == 0:
            observe(state, step * dt, track, obs[row])
            row += 1
            if not (math.isfinite(X) and math.isfinite(VX) and math.isfinite(Y)
                    and math.isfinite(VY)):
                return head, k + 1, row, False
    return head, nsteps, row, True


def empty_rng():
    """A generator to pass when there is no noise (keeps one compiled signature)."""
    return np.random.default_rng(0)

"""Independent reference computations for the swarm (tests only; no ddecont code is used).

* :func:`ring_f` -- the ring's first-harmonic function (Eq. 6 times its denominators) for
  m = alpha = beta = 1, written out by hand::

      f(lam) = (lam^2 + 2 lam - a/2 E)(lam^2 - a/2 E) + (2w(lam+1) - a/(2i) E)(2 w lam - a/(2i) E),
      E = exp(-tau (lam + i w)),  w = sqrt(a);

* :func:`ring_root` -- Newton on :func:`ring_f` with a central-difference derivative;
* :func:`rotating_single_particle_roots` -- the rotating state's modes with
  sum_j A_j = sum_j B_j = 0 (mean field): the centre of mass is unperturbed, so each agent is a
  single particle pulled towards R e^{i Omega (t - tau)}; the eigenvalues of its 4 x 4
  co-rotating linearisation (finite differences), independent of the paper's quartic.
"""

import cmath
import math

import numpy as np
from scipy.optimize import brentq


def ring_f(lam, a, tau):
    w = math.sqrt(a)
    E = cmath.exp(-tau * (lam + 1j * w))
    return ((lam * lam + 2 * lam - a / 2 * E) * (lam * lam - a / 2 * E)
            + (2 * w * (lam + 1) - a / (2j) * E) * (2 * w * lam - a / (2j) * E))


def ring_root(a, tau, guess, maxiter=100, tol=1e-14):
    """Newton from ``guess``; returns the last iterate (callers check convergence)."""
    lam = complex(guess)
    for _ in range(maxiter):
        h = 1e-7
        d = ring_f(lam, a, tau) / ((ring_f(lam + h, a, tau) - ring_f(lam - h, a, tau)) / (2 * h))
        lam -= d
        if abs(d) < tol:
            break
    return lam


def rotating_single_particle_roots(a, tau):
    """Eigenvalues of the single-particle linearisation about the rotating state (m = alpha = beta = 1)."""
    W = brentq(lambda w: w**2 - a * (1 - math.cos(w * tau)), 1e-6, 2 * math.pi / tau - 1e-9)
    R = math.sqrt(1 - a * math.sin(W * tau) / W) / W

    def F(s):                                 # co-rotating frame, z = e^{i W t} w
        w = s[0] + 1j * s[1]
        wp = s[2] + 1j * s[3]
        zp = wp + 1j * W * w
        wpp = ((1 - abs(zp) ** 2) * zp - a * w + a * R * np.exp(-1j * W * tau)) \
            - 2j * W * wp + W**2 * w
        return np.array([s[2], s[3], wpp.real, wpp.imag])

    s0 = np.array([R, 0, 0, 0.0])
    assert np.abs(F(s0)).max() < 1e-12       # the state is an equilibrium of the frame
    J = np.column_stack([(F(s0 + e) - F(s0 - e)) / 2e-6 for e in 1e-6 * np.eye(4)])
    return np.linalg.eigvals(J)

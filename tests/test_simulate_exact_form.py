"""The exact (j != i) form against its finite-N ring, and its approach to the mean-field form.

For the exact form a uniformly spaced ring rotating at W with radius r solves Eq. (1) iff
    m W^2 = a (1 + cos(W tau)/(N-1)),   r^2 = (alpha + a sin(W tau)/((N-1) W)) / (beta W^2)
(sum_{j != i} r_j(t - tau) = -r_i(t - tau) = -e^{-i W tau} r_i); N -> infinity gives Eq. (7).
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ddecont.simulate import simulate


def finite_n_ring(a, tau, N):
    W = brentq(lambda w: w**2 - a * (1 + math.cos(w * tau) / (N - 1)), 1e-6, 10 * math.sqrt(a))
    r = math.sqrt((1 + a * math.sin(W * tau) / ((N - 1) * W))) / W
    return W, r


def _polar(s):
    x, y, u, v = s
    return np.hypot(x, y), (x * v - y * u) / (x * x + y * y)


@pytest.mark.parametrize("N", [5, 20])
def test_exact_form_relaxes_to_the_finite_n_ring(N):
    a, tau = 1.0, 1.0                         # ring stable here
    W, r = finite_n_ring(a, tau, N)
    res = simulate("ring", a=a, tau=tau, N=N, t_end=120, K=40, perturbation=0.0, snapshots=0)
    rr, ww = _polar(res.final_configuration)
    assert np.allclose(rr, r, rtol=1e-7)
    assert np.allclose(ww, W, rtol=1e-7)
    # and it is not the mean-field ring, which differs by O(1/N)
    assert abs(rr[0] - 1.0) > 0.1 / N


def test_exact_form_tends_to_mean_field_as_n_grows():
    a, tau = 1.0, 1.0
    dev = []
    for N in (10, 40, 160):
        kw = dict(a=a, tau=tau, N=N, t_end=60, K=20, perturbation=0.0, snapshots=0)
        ex = _polar(simulate("ring", **kw).final_configuration)
        mf = _polar(simulate("ring", mean_field=True, **kw).final_configuration)
        dev.append(abs(ex[0][0] - mf[0][0]))
    dev = np.array(dev)
    # O(1/N): each fourfold increase of N shrinks the difference about fourfold
    assert np.all(dev[1:] < dev[:-1])
    assert np.allclose(dev[:-1] / dev[1:], 40 / 10 * (9 / 39) * (39 / 9), rtol=0.15)

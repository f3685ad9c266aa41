"""The fixed-step RK4 of :mod:`ddecont.periodic.integrate` with precomputed Hermite stencils,
checked against independent values.

* :func:`hermite_stencil`: the cubic Hermite interpolant is exact on cubics, so the stencil
  applied to the values and derivatives of a cubic on the grid gives the cubic at every offset
  (integer offsets, offsets within rounding of one, and offsets between grid points);
* :func:`integrate` with a delay that is not a multiple of the step: the linear DDE
  ``x' = a x(t) + b x(t - tau)`` from the history ``e^{lam t}``, ``lam`` a real root of
  ``lam = a + b e^{-lam tau}``, has the smooth solution ``e^{lam t}`` for all ``t`` (no breaking
  points), so the global error is ``O(dt^4)``: halving the step divides it by about 16.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from ddecont.models.file import DDEModel
from ddecont.models.vector_field import vector_field
from ddecont.periodic.integrate import hermite_stencil, integrate


def test_stencil_is_exact_on_cubics():
    P = np.polynomial.Polynomial([0.3, -1.1, 0.7, 0.25])
    dP = P.deriv()
    h, i = 0.1, 40
    tg = h * np.arange(80)
    offsets = np.array([0.0, -1.0, -20.0, 0.5, -0.5, -7.3, -19.999999999999996, 1 - 1e-16,
                        -3.0000000000000004, -12.25, 0.999])
    q, w = hermite_stencil(offsets)
    assert np.array_equal(q[:3], [0, -1, -20]) and q[6] == -20 and q[8] == -3
    assert np.all(w[[0, 1, 2, 6, 8]][:, 0, 0] == 1.0)          # on the grid: the value itself
    for o, qq, ww in zip(offsets, q, w):
        a, b = i + qq, i + qq + 1
        val = (ww[0, 0] * P(tg[a]) + ww[0, 1] * h * dP(tg[a]) + ww[1, 0] * P(tg[b])
               + ww[1, 2] * h * dP(tg[b]))
        assert val == pytest.approx(P(tg[i] + o * h), abs=1e-13)
        assert ww[0, 2] == 0 and ww[1, 1] == 0


LIN = """
name = "linear two-term"
variables = ["x"]
parameters = { a = -1.0, b = 0.5, tau = 1.0 }
equations = ["a*x(t) + b*x(t - tau)"]
equilibrium = { x = 0 }
"""


@pytest.fixture(scope="module")
def linear():
    return vector_field(DDEModel.from_string(LIN))


def exact(tau):
    """``lam`` and the history ``e^{lam t}`` for ``x' = -x + x(t - tau) / 2``."""
    lam = brentq(lambda s: s - (-1.0 + 0.5 * np.exp(-tau * s)), -1.0, 0.0)
    return lam, lambda s: np.exp(lam * np.asarray(s))[:, None]


@pytest.mark.parametrize("tau, steps", [
    (1.0, (0.07, 0.035)),          # tau / dt = 14.29, 28.57
    (0.25, (0.15, 0.075)),         # tau / dt = 1.67, 3.33: stages read x'(t_i) of the same step
    (0.25, (0.25, 0.125)),         # dt = tau: the last stage's delayed value is x_i (offset 0)
])
def test_delay_off_or_on_the_grid_is_fourth_order(linear, tau, steps):
    p = linear.parameter_vector({"tau": tau})
    lam, hist = exact(tau)
    errs = []
    for dt in steps:
        tr = integrate(linear, p, hist, 6.0, dt)
        sel = tr.t >= 0
        errs.append(np.max(np.abs(tr.x[sel, 0] - np.exp(lam * tr.t[sel]))))
    assert errs[0] < 1e-5 and 12 < errs[0] / errs[1] < 20            # 2^4 = 16

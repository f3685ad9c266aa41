"""Convergence of the deterministic scheme: RK4 + cubic Hermite history is order 4 in dt.

With ``dt = tau/K`` the breaking points of the solution (t = 0, tau, 2 tau, ...) are grid points,
so order 4 holds even though the initial history (the unperturbed state's motion) joins the
perturbed initial state with a jump at t = 0 (the integrator uses the history's left limit for
the steps that need t < 0 and the perturbed state afterwards).
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ddecont.simulate import simulate


def _orders(errs):
    e = np.asarray(errs)
    return np.log2(e[:-1] / e[1:])


@pytest.mark.parametrize("mean_field", [True, False])
def test_rotating_state_error_against_closed_form_is_order_4(mean_field):
    a, tau = 1.0, 2.6
    W = brentq(lambda w: w**2 - a * (1 - math.cos(w * tau)), 1e-3, 2 * math.pi / tau - 1e-9)
    R = math.sqrt(1 - a * math.sin(W * tau) / W) / W
    errs = []
    for K in (16, 32, 64):
        r = simulate("rotating", a=a, tau=tau, N=3, t_end=20, K=K, mean_field=mean_field,
                     perturbation=0.0, snapshots=0)
        z = r.final_configuration[0] + 1j * r.final_configuration[1]
        errs.append(np.abs(z - R * np.exp(1j * W * r.parameters["t_end"])).max())
    assert np.all(_orders(errs) > 3.4), errs


@pytest.mark.parametrize("state, mean_field", [("ring", True), ("ring", False),
                                               ("random", True), ("random", False)])
def test_transient_error_against_fine_reference_is_order_4(state, mean_field):
    kw = dict(a=3.243, tau=1.65, N=8, t_end=6 * 1.65, seed=3, snapshots=0,
              mean_field=mean_field)
    if state == "ring":
        kw["perturbation"] = 1e-2          # a large jump at t = 0 to exercise its handling
    ref = simulate(state, K=512, **kw).final_configuration
    errs = [np.abs(simulate(state, K=K, **kw).final_configuration - ref).max()
            for K in (16, 32, 64)]
    o = _orders(errs)
    assert np.all((o > 3.6) & (o < 4.4)), (errs, o)

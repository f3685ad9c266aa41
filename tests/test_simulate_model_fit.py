"""The exponent fit of ``ddecont simulate --model`` (:mod:`ddecont.simulate.model_run`): its
window and its error estimate, against the rightmost characteristic root of ``ddecont stability
--model`` (Chebyshev collocation and Newton on ``det Delta``: another method).

* the default window stays in the linear phase (deviation at most ``SATURATION = 1e-4`` of the
  scale), so the weakly nonlinear terms do not bias the fit: the inertial neuron's growth rate
  to a few 1e-6 (at ``1e-2`` it was off by 1.8e-4);
* ``growth_rate_error`` / ``frequency_error`` (halves of the window plus a half-step rerun) are
  of the size of the actual error: never under half of it, on windows where the discretisation,
  the faster modes or the nonlinear terms dominate;
* a translation-invariant model (the swarm's mean field: the positions carry the neutral root
  0) is fitted on the differenced positions;
* a perturbation larger than the linear-phase bound: a growing one gives no fit and says why, a
  decaying one is fitted once it has decayed below the bound.
"""

import math

import numpy as np
import pytest

from ddecont.models.analysis import stability
from ddecont.models.file import DDEModel
from ddecont.simulate.model_run import SATURATION, segment_norm, simulate_model


def model(name):
    return DDEModel.from_toml(f"examples/models/{name}.toml")


@pytest.fixture(scope="module")
def neuron():
    m = model("inertial_neuron")
    return m, stability(m, 1).rightmost[0]


def honest(r, lam, key="growth_rate"):
    est = getattr(r, key + "_error")
    err = getattr(r, key) - (lam.real if key == "growth_rate" else abs(lam.imag))
    return abs(err) <= 2 * est + 1e-12


def test_default_window_is_linear_and_fits_the_neuron_root(neuron):
    m, lam = neuron
    r = simulate_model(m, t_end=100.0)
    sel = (r.t >= r.growth_window[0]) & (r.t <= r.growth_window[1])
    xeq = np.array(list(r.equilibrium.values()))
    amp = segment_norm(r.t, r.x - xeq, 3.0)[sel]
    assert amp.max() <= SATURATION * 1.0                    # scale max(1, |x*|) = 1
    assert r.growth_rate == pytest.approx(lam.real, abs=5e-6)
    assert r.frequency == pytest.approx(abs(lam.imag), abs=5e-6)
    assert honest(r, lam) and honest(r, lam, "frequency")
    assert r.growth_rate_error < 1e-5 and r.frequency_error < 1e-5


@pytest.mark.parametrize("window", [(2.0, 12.0), (50.0, 66.0)])
def test_error_estimate_sees_faster_modes_and_nonlinear_terms(neuron, window):
    """``(2, 12)``: the root -0.378 +- 2.08i is still there; ``(50, 66)``: the deviation
    reaches 1e-2.  Both fits are off by 1e-4 or more, and the estimate says so."""
    m, lam = neuron
    r = simulate_model(m, t_end=70.0, fit_window=window)
    assert abs(r.growth_rate - lam.real) > 2e-5
    assert honest(r, lam) and honest(r, lam, "frequency")


@pytest.mark.parametrize("name, params, t_end", [
    ("hutchinson", {"r": 1.2}, 60.0),       # decaying pair
    ("hayes", {}, 40.0),                    # real root: the RK4 error dominates
    ("two_delays", {}, 100.0),
    ("nicholson", {}, 400.0),
    ("swarm_meanfield", {}, 60.0),          # translation invariant (root 0 in z1, z2)
])
def test_error_estimate_against_the_rightmost_root(name, params, t_end):
    m = model(name)
    r = simulate_model(m, params, t_end=t_end, seed=1)
    lam = stability(m, 1, params=params).rightmost[0]
    assert r.message == "" and honest(r, lam) and honest(r, lam, "frequency")
    assert abs(r.growth_rate - lam.real) < 1e-5 and r.growth_rate_error < 1e-5


def test_a_perturbation_over_the_bound(neuron):
    m, _ = neuron
    r = simulate_model(m, t_end=30.0, perturbation=1e-2)
    assert math.isnan(r.growth_rate) and "smaller perturbation" in r.message
    h = model("hutchinson")
    lam = stability(h, 1, params={"r": 1.2}).rightmost[0]
    r = simulate_model(h, {"r": 1.2}, t_end=100.0, perturbation=1e-2, seed=1)
    assert r.growth_window[0] > 10 and r.growth_rate == pytest.approx(lam.real, abs=1e-6)

"""Hopf points from rough starts (:func:`ddecont.models.normal_form.refine_hopf`, float stage
:mod:`ddecont.bifurcation.hopf_start`), checked against closed forms.

* Hutchinson ``x' = r x (1 - x(t - tau)/K)`` is Wright's ``y' = -r tau y(t - 1)(1 + y)`` in
  ``y = x/K - 1`` and time ``t/tau``: linearisation ``lam + r exp(-lam tau) = 0``, Hopf
  points ``r tau = pi/2 + 2 pi k`` with ``omega = r``; ``l1 = -2 (3 pi - 2) / (5 (4 + pi^2))
  / K^2`` at ``k = 0`` (Wright; DDE-BIFTOOL's normalisation).
* Two neurons ``(lam + 1)^2 - a b exp(-2 lam tau)`` with ``a b = -2.25``: ``omega =
  sqrt(1.25)``, ``tau = (pi/2 - atan omega + pi k) / omega``.
* Nicholson ``lam + d - c exp(-lam tau)``, ``c = d (1 - ln(p/d))``: ``omega = sqrt(c^2 - d^2)``,
  ``tau = (arccos(d/c) + 2 pi k) / omega``.
* No Hopf point: ``x' = -2 x + x(t - tau)`` (``|i w + 2| > 1`` for every ``w``); a parameter
  the linearisation ignores (Hutchinson's ``K``); ``x' = -x + a x(t - 1)`` crossing at
  ``lam = 0`` for ``a = 1`` (a steady-state bifurcation).
"""

import json
import math

import mpmath
import numpy as np
import pytest

from ddecont.bifurcation.normal_form import NormalFormError
from ddecont.cli import main
from ddecont.models.file import DDEModel
from ddecont.bifurcation.hopf_start import follow_to_hopf
from ddecont.models.normal_form import first_lyapunov, refine_hopf

HUTCH = DDEModel.from_toml("examples/models/hutchinson.toml")
NEURONS = DDEModel.from_toml("examples/models/two_neuron.toml")
NICHOLSON = DDEModel.from_toml("examples/models/nicholson.toml")


def _tiny(dps=30):
    return mpmath.mpf(10) ** (5 - dps)


@pytest.mark.parametrize("r0, w0", [(1.0, 1.0), (2.5, 1.5), (1.2, 2.0), (0.8, 1.3),
                                    (1.5, 0.5)])
def test_hutchinson_free_r_rough_starts_land_on_r_pi_over_2(r0, w0):
    """tau = 1: every start near the first branch (k = 0) lands on r = omega = pi/2 with
    all 30 digits right (a simple root: the polish's last correction is below 1e-30), and
    l1 there is Wright's closed form."""
    params, w = refine_hopf(HUTCH, {"r": r0}, w0, "r", dps=30)
    with mpmath.workdps(40):
        assert abs(params["r"] - mpmath.pi / 2) < mpmath.mpf(10) ** -32
        assert abs(w - mpmath.pi / 2) < mpmath.mpf(10) ** -32
    nf = first_lyapunov(HUTCH, params, w, dps=30, parameter="r")
    with mpmath.workdps(40):
        closed = -2 * (3 * mpmath.pi - 2) / (5 * (4 + mpmath.pi ** 2))
        assert abs(nf.mp["l1"] - closed) < _tiny()


def test_hutchinson_free_r_start_near_the_second_branch():
    """A start near r = omega = 5 pi/2 (k = 1) lands there, not on the first branch."""
    params, w = refine_hopf(HUTCH, {"r": 7.0}, 7.5, "r", dps=30)
    with mpmath.workdps(40):
        assert abs(params["r"] - 5 * mpmath.pi / 2) < _tiny()
        assert abs(w - 5 * mpmath.pi / 2) < _tiny()


@pytest.mark.parametrize("tau0, w0, k", [(3.0, 0.8, 0), (0.4, 1.3, 0), (6.5, 1.1, 1),
                                         (9.0, 0.9, 1)])
def test_hutchinson_free_tau_lands_on_the_nearest_crossing(tau0, w0, k):
    """r = 1: Hopf points tau = pi/2 + 2 pi k, omega = 1; each start lands on the crossing of
    the root nearest i omega nearest to it."""
    params, w = refine_hopf(HUTCH, {"tau": tau0}, w0, "tau", dps=30)
    with mpmath.workdps(40):
        assert abs(params["tau"] - (mpmath.pi / 2 + 2 * mpmath.pi * k)) < _tiny()
        assert abs(w - 1) < _tiny()


def test_two_neuron_start_whose_undamped_newton_step_left_the_domain():
    """From tau = 1, omega = 1.1 the undamped Newton step went to a negative delay; the
    Hopf point is tau = (pi/2 - atan omega)/omega, omega = sqrt(1.25)."""
    params, w = refine_hopf(NEURONS, {}, 1.1, "tau", dps=30)
    with mpmath.workdps(40):
        om = mpmath.sqrt(mpmath.mpf(5) / 4)
        assert abs(w - om) < _tiny()
        assert abs(params["tau"] - (mpmath.pi / 2 - mpmath.atan(om)) / om) < _tiny()


@pytest.mark.parametrize("tau0, w0, k, side", [
    (15.0, 0.45, 1, "Newton"), (15.0, 0.6, 1, "Newton"), (3.0, 0.3, 0, "Newton"),
    (10.0, 0.45, 0, "Newton"), (25.0, 0.6, 2, "Newton"),
    # the root near 0.2i at tau = 15 crossed at tau_0 and Re lam -> 0+ as tau -> inf:
    # Newton heads off to large tau, the root is followed back to tau_0
    (15.0, 0.2, 0, "other"), (40.0, 0.45, 0, "other")])
def test_nicholson_rough_starts(tau0, w0, k, side):
    """The float stage lands on the closed-form Hopf delay tau_k (the crossing nearest the
    start of the root near i omega)."""
    d, p = 0.175, 8.0
    c = d * (1 - math.log(p / d))
    om = math.sqrt(c * c - d * d)
    def matrices(tau):     # y' = -d y + c y(t - tau) about x* = ln(p/d) (x0 = 1)
        return [np.array([[-d]]), np.array([[c]])], [tau]
    tau, w, info = follow_to_hopf(matrices, tau0, w0, "tau")
    assert tau == pytest.approx((math.acos(d / c) + 2 * math.pi * k) / om, rel=1e-9)
    assert w == pytest.approx(om, rel=1e-9)
    assert info["side"] == side and info["steps"] < 20


def test_no_hopf_point_for_any_delay_says_so():
    """x' = -2 x + x(t - tau): |i w + 2| > 1 = |exp(-i w tau)|, no root on the axis."""
    m = DDEModel.from_string('name = "damped"\nvariables = ["x"]\n'
                             'parameters = { tau = 1.0 }\n'
                             'equations = ["-2*x(t) + x(t - tau)"]\nequilibrium = { x = 0 }\n')
    with pytest.raises(NormalFormError) as err:
        refine_hopf(m, {}, 0.5, "tau")
    msg = str(err.value)
    assert msg.startswith("no Hopf point found near omega = 0.5, tau = 1: ")
    assert "last iterate tau = " in msg and "another omega guess" in msg and "got -" not in msg


def test_steady_state_crossing_is_not_a_hopf_point():
    """x' = -x + a x(t - 1): the real root crosses lam = 0 at a = 1."""
    m = DDEModel.from_string('name = "real"\nvariables = ["x"]\n'
                             'parameters = { a = 0.5, tau = 1.0 }\n'
                             'equations = ["-x(t) + a*x(t - tau)"]\nequilibrium = { x = 0 }\n')
    with pytest.raises(NormalFormError, match=r"at lam = 0 \(a = 1\): a steady-state"):
        refine_hopf(m, {}, 0.01, "a")


def test_cli_rough_start_and_impossible_start(capsys):
    """The CLI: Nicholson from tau = 15, omega = 0.45 gives tau_1 = 17.788...; Hutchinson
    with --free K (absent from the linearisation) exits 2 with one line naming the start."""
    assert main(["model", "normal-form", "examples/models/nicholson.toml", "--free", "tau",
                 "--omega", "0.45", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    d, p = 0.175, 8.0
    c = d * (1 - math.log(p / d))
    om = math.sqrt(c * c - d * d)
    assert out["hopf"]["tau"] == pytest.approx((math.acos(d / c) + 2 * math.pi) / om,
                                               rel=1e-13)
    assert out["hopf"]["omega"] == pytest.approx(om, rel=1e-13)
    assert main(["model", "normal-form", "examples/models/hutchinson.toml", "--free", "K",
                 "--omega", "1"]) == 2
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert cap.out == "" and len(err.splitlines()) == 1 and "Traceback" not in err
    assert "no Hopf point found near omega = 1, K = 1" in err and "--omega W" in err

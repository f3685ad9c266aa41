"""A user's own models, second round: the whole CLI workflow, every number checked independently.

Three model files in ``examples/models/`` that the other examples do not cover:

* ``pyragas_stuart_landau.toml``: Pyragas control of a Stuart-Landau oscillator near a subcritical
  Hopf bifurcation (Fiedler, Flunkert, Georgi, Hoevel & Schoell, PRL 98 (2007) 114101),
  ``z' = (mu + i) z + (1 + i gamma)|z|^2 z + b0 e^{i beta} (z(t - tau) - z)`` in real form;
* ``neuron_ring3.toml``: a ring of three neurons with self- and coupling delays and a bias:
  three variables, two delays, an equilibrium with no closed form, a Z3-symmetric spectrum;
* ``delay_coupled_phase_oscillators.toml``: two phase oscillators with delayed sine coupling,
  a family of equilibria (the neutral root lam = 0 found and divided out), roots by Lambert W.

The independent values are computed here, never from ddecont.  Pyragas: the roots about
``z = 0`` by Lambert W (``f(lam) = lam - mu - i + B (1 - e^{-lam tau})``, ``B = b0 e^{i beta}``,
and its conjugate); Hopf points, curves and the first Lyapunov coefficient in closed form
(``z = 0`` is S1-equivariant and the nonlinearity is cubic, so ``c1 = 2 (1 + i gamma)/f'(i w)``
in DDE-BIFTOOL's normalisation, itself checked against the generic normal-form formula of
``test_user_workflows`` that is validated on Wright's equation); every periodic orbit is a
rotating wave ``r e^{i W t}`` with ``(r^2, W)`` from two scalar equations, and its Floquet
multipliers are ``e^{sigma T}`` over the roots ``sigma`` of the rotating-frame linearisation (an
autonomous linear DDE; roots by our own Chebyshev collocation polished by ``mpmath.findroot``);
the transcritical point of Fiedler et al. is ``b0 = -1/(T (cos beta + gamma sin beta))``.
Ring: the equilibrium by ``brentq``, roots by dense collocation of the 3 x 3 system (and each
lies on one circulant factor ``lam + 1 - a s e^{-lam tau_s} - b s e^{2 pi i k/3} e^{-lam
tau_c}``), Hopf crossings of lines in closed form per factor, ``l1`` by the generic formula,
orbits against our own RK4 integration (period, amplitude, the third-of-a-period phase lag).
"""

import functools
import json
import os
from contextlib import redirect_stderr, redirect_stdout
from io import StringIO

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq
from scipy.special import lambertw

from ddecont.cli import main
from test_user_workflows import (HandModel, assert_same_roots, period_and_range,
                                 polyline_crossings, rk4_interp)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "examples", "models")
PYRAGAS = os.path.join(MODELS, "pyragas_stuart_landau.toml")
RING = os.path.join(MODELS, "neuron_ring3.toml")


def _run(args, json_=True):
    out, err = StringIO(), StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(args + (["--json"] if json_ else []))
    return rc, out.getvalue(), err.getvalue()


def _cli(args):
    rc, out, err = _run(args)
    assert rc == 0, err
    return json.loads(out)


# ============================================================================ Pyragas control
MU, GAM, BETA = -0.02, -10.0, np.pi / 4
W0 = 1 - GAM * MU                                      # frequency of the uncontrolled orbit
T0 = 2 * np.pi / W0                                    # the Pyragas delay (the file's tau)
R0 = np.sqrt(-MU)                                      # its radius


def pyr_roots(b0, tau, kmax=12, mu=MU):
    """Every root of f and of its conjugate with |branch| <= kmax (Lambert W)."""
    B = b0 * np.exp(1j * BETA)
    c = mu + 1j - B
    z = [c + complex(lambertw(B * tau * np.exp(-c * tau), k)) / tau for k in range(-kmax, kmax + 1)]
    z += [w.conjugate() for w in z]
    return sorted(z, key=lambda w: (-w.real, -w.imag))


def pyr_f(lam, b0, tau):
    B = b0 * np.exp(1j * BETA)
    return lam - MU - 1j + B * (1 - np.exp(-lam * tau))


def pyr_l1(b0, tau, w):
    """l1 of the Hopf point with root i w of f (w of either sign): Re(2 (1 + i gamma)/f'(i w))/|w|."""
    fp = 1 + b0 * np.exp(1j * BETA) * tau * np.exp(-1j * w * tau)
    return float((2 * (1 + 1j * GAM) / fp).real / abs(w))


def pyr_hopf_b0(tau, wlo=-3.0, whi=3.0):
    """Hopf points (b0 > 0, w) of z = 0 at fixed tau: Re and Im of f(i w) = 0 give
    b0 = -mu/(cos(beta - w tau) - cos beta) and w = 1 + b0 (sin(beta - w tau) - sin beta)."""
    b0of = lambda w: -MU / (np.cos(BETA - w * tau) - np.cos(BETA))
    G = lambda w: 1 + b0of(w) * (np.sin(BETA - w * tau) - np.sin(BETA)) - w
    ws = np.linspace(wlo, whi, 60001)
    with np.errstate(divide="ignore", invalid="ignore"):
        gv = G(ws)
    out = []
    for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]:
        if np.isfinite(gv[i]) and np.isfinite(gv[i + 1]) and abs(gv[i] - gv[i + 1]) < 1:
            w = brentq(G, ws[i], ws[i + 1], xtol=1e-15)
            if b0of(w) > 0:
                out.append((b0of(w), w))
    return sorted(out)


def pyr_hopf_tau(b0, lo, hi):
    """Hopf points (tau, |w|) of z = 0 at fixed b0: |i(w - 1) - mu + B| = b0 gives
    w = 1 - b0 sin beta +- sqrt(b0^2 - (b0 cos beta - mu)^2), then e^{-i w tau} = (i w - mu - i + B)/B."""
    B = b0 * np.exp(1j * BETA)
    disc = b0 ** 2 - (b0 * np.cos(BETA) - MU) ** 2
    if disc < 0:
        return []
    out = []
    for w in {1 - b0 * np.sin(BETA) + s * np.sqrt(disc) for s in (1, -1)}:
        per = 2 * np.pi / abs(w)
        base = (-np.angle((1j * w - MU - 1j + B) / B) / w) % per
        out += [(base + j * per, abs(w)) for j in range(200) if lo <= base + j * per <= hi]
    return sorted(out)


def pyr_hand(b0, tau):
    """The real two-variable model typed in again (for the generic normal-form formula)."""
    X0, Y0, X1, Y1 = sp.symbols("X0 Y0 X1 Y1")
    cb, sb, r2 = np.cos(BETA), np.sin(BETA), X0 ** 2 + Y0 ** 2
    fx = MU * X0 - Y0 + (X0 - GAM * Y0) * r2 + b0 * (cb * (X1 - X0) - sb * (Y1 - Y0))
    fy = X0 + MU * Y0 + (GAM * X0 + Y0) * r2 + b0 * (sb * (X1 - X0) + cb * (Y1 - Y0))
    return HandModel([fx, fy], [[X0, Y0], [X1, Y1]], [tau], [0.0, 0.0])


def rotating_wave(b0, tau, W_guess, width=0.02):
    """The rotating wave z = r e^{i W t} nearest W_guess: 0 = mu + r^2 + b0 (cos(beta - W tau) - cos beta),
    W = 1 + gamma r^2 + b0 (sin(beta - W tau) - sin beta).  Returns (r^2, W)."""
    rho = lambda W: -MU - b0 * (np.cos(BETA - W * tau) - np.cos(BETA))
    G = lambda W: 1 + GAM * rho(W) + b0 * (np.sin(BETA - W * tau) - np.sin(BETA)) - W
    ws = np.linspace(W_guess - width, W_guess + width, 801)
    gv = G(ws)
    i = min(np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0], key=lambda i: abs(ws[i] - W_guess))
    W = brentq(G, ws[i], ws[i + 1], xtol=1e-15)
    return rho(W), W


def _rot(c):                                           # u -> c u as a real 2 x 2 matrix
    return np.array([[c.real, -c.imag], [c.imag, c.real]])


def _conj(c):                                          # u -> c conj(u)
    return np.array([[c.real, c.imag], [c.imag, -c.real]])


def rotating_wave_multipliers(b0, tau, rho, W, n=6):
    """Floquet multipliers of z = r e^{i W t}: with z = e^{i W t}(r + u),
    u' = (mu + i - i W + 2 rho (1 + i gamma) - B) u + rho (1 + i gamma) conj(u) + B e^{-i W tau} u(t - tau),
    an autonomous linear DDE; mu_k = exp(sigma_k 2 pi/W) over its roots sigma_k.  Returns the n
    non-trivial ones of largest modulus (the trivial sigma = 0, the phase, removed)."""
    B = b0 * np.exp(1j * BETA)
    A0 = _rot(MU + 1j - 1j * W + 2 * rho * (1 + 1j * GAM) - B) + _conj(rho * (1 + 1j * GAM))
    A1 = _rot(B * np.exp(-1j * W * tau))
    P0, Q0, P1, Q1 = sp.symbols("P0 Q0 P1 Q1")
    ex = [A0[i, 0] * P0 + A0[i, 1] * Q0 + A1[i, 0] * P1 + A1[i, 1] * Q1 for i in range(2)]
    sig = HandModel(ex, [[P0, Q0], [P1, Q1]], [tau], [0.0, 0.0]).collocation_roots(N=80)
    assert min(abs(s) for s in sig) < 1e-9               # the phase shift
    mus = [np.exp(s * 2 * np.pi / W) for s in sig if abs(s) > 1e-9]
    return sorted(mus, key=lambda m: -abs(m))[:n]


def test_pyragas_l1_closed_form_equals_generic_formula():
    """c1 = 2 (1 + i gamma)/f'(i w) against the generic DDE normal-form formula (validated on
    Wright's equation in test_user_workflows) at each Hopf point of z = 0 at tau = T."""
    pts = pyr_hopf_b0(T0)
    assert len(pts) >= 3
    for b0, w in pts[:3]:
        assert pyr_l1(b0, T0, w) == pytest.approx(pyr_hand(b0, T0).l1(abs(w)), rel=1e-10)


@pytest.mark.parametrize("b0,tau", [(0.15, None), (0.05, 3.0), (0.5, 12.0)])
def test_pyragas_stability_against_lambert_w(b0, tau):
    args = ["model", "stability", PYRAGAS, "--set", f"b0={b0}", "--n-roots", "6"]
    args += [] if tau is None else ["--set", f"tau={tau}"]
    d = _cli(args)
    ref = pyr_roots(b0, T0 if tau is None else tau)
    assert d["equilibrium"] == {"x": 0.0, "y": 0.0}
    assert d["unstable"] == sum(z.real > 0 for z in ref) and d["stable"] == (d["unstable"] == 0)
    assert_same_roots([complex(*z) for z in d["rightmost"]], ref[:6], 1e-9)


def test_pyragas_stability_text_output_and_alias():
    """Without --json the same certified count is printed; ``stability --model`` is the same."""
    rc, out, err = _run(["stability", "--model", PYRAGAS, "--n-roots", "2"], json_=False)
    assert rc == 0, err
    n = sum(z.real > 0 for z in pyr_roots(0.15, T0))
    assert n == 2 and "unstable" in out and str(n) in out
    z = pyr_roots(0.15, T0)[0]
    assert f"{z.real:.6g}"[:6] in out or f"{z.real:.4f}" in out, out


def test_pyragas_hopf_points_in_b0_closed_form():
    d = _cli(["model", "equilibria", PYRAGAS, "--free", "b0", "--range", "b0", "0", "0.5", "--quiet"])
    assert d["status"] == "completed"
    assert all(pt["x"] == 0 and pt["y"] == 0 for pt in d["points"])
    hopf = [s for s in d["special_points"] if s["type"] == "hopf"]
    ref = [(b, w) for b, w in pyr_hopf_b0(T0) if b <= 0.5]
    assert len(hopf) == len(ref) >= 1
    for s, (b, w) in zip(sorted(hopf, key=lambda s: s["b0"]), ref):
        assert s["b0"] == pytest.approx(b, rel=1e-10) and s["omega"] == pytest.approx(abs(w), rel=1e-10)
        assert s["l1"] == pytest.approx(pyr_l1(b, T0, w), rel=1e-7)
        assert s["criticality"] == ("subcritical" if pyr_l1(b, T0, w) > 0 else "supercritical")
        for side, db in (("unstable_before", -1e-4), ("unstable_after", 1e-4)):
            assert s[side] == sum(z.real > 0 for z in pyr_roots(b + db, T0))


@pytest.mark.parametrize("mu_text", [None, "-0.02000000000000000001"])
def test_pyragas_normal_form_to_30_digits(mu_text):
    """The first Hopf point in b0 at tau = T, solved here in mpmath (Re, Im of f(i w) = 0).
    The numbers are the decimals they spell (the file's -0.02 is -1/50, a --set value as typed,
    here one that no double holds), as in ``points --model``.  (``model normal-form`` took
    them as doubles, so its 30 digits and those of ``points --model`` on the same model
    differed from the 17th on.)"""
    extra = [] if mu_text is None else ["--set", f"mu={mu_text}"]
    nf = _cli(["model", "normal-form", PYRAGAS, "--free", "b0", "--omega", "0.93", "--set", "b0=0.07",
               "--digits", "30"] + extra)
    mpmath.mp.dps = 40
    mu, beta, tau = (mpmath.mpf(v) for v in (mu_text or "-0.02", "0.7853981633974483",
                                             "7.853981633974483"))
    F = lambda b, w: [mu + b * (mpmath.cos(beta - w * tau) - mpmath.cos(beta)),
                      1 + b * (mpmath.sin(beta - w * tau) - mpmath.sin(beta)) - w]
    b, w = mpmath.findroot(F, (mpmath.mpf("0.0752"), mpmath.mpf("0.9296")))
    assert abs(mpmath.mpf(nf["hopf"]["mp"]["b0"]) - b) < 1e-27
    assert abs(mpmath.mpf(nf["hopf"]["mp"]["omega"]) - w) < 1e-27
    B = b * mpmath.expjpi(beta / mpmath.pi)
    fp = 1 + B * tau * mpmath.exp(-1j * w * tau)
    l1 = mpmath.re(2 * (1 + 1j * mpmath.mpf(-10)) / fp) / w
    assert nf["l1"] == pytest.approx(float(l1), rel=1e-10)
    assert abs(mpmath.mpf(nf["l1_mp"]) - l1) < 1e-25 * abs(l1)
    assert nf["criticality"] == "subcritical"
    c1 = complex(2 * (1 + 1j * mpmath.mpf(-10)) / fp)
    assert complex(*nf["c1"]) == pytest.approx(c1, rel=1e-10)
    # transversality d lam / d b0 = -e^{i beta} (1 - e^{-i w tau}) / f'(i w), and d lam / d gamma = 0
    dl = complex(-mpmath.expjpi(beta / mpmath.pi) * (1 - mpmath.exp(-1j * w * tau)) / fp)
    assert complex(*nf["transversality"]["b0"]) == pytest.approx(dl, rel=1e-9)
    assert nf["transversality"]["gamma"] == [0, 0]


def _pyr_branch_tau(b0, s, j):
    """tau on the Hopf branch with sign s of the square root and j-th period (nan off it)."""
    B = b0 * np.exp(1j * BETA)
    disc = b0 ** 2 - (b0 * np.cos(BETA) - MU) ** 2
    if disc < 0:
        return np.nan
    w = 1 - b0 * np.sin(BETA) + s * np.sqrt(disc)
    per = 2 * np.pi / abs(w)
    return (-np.angle((1j * w - MU - 1j + B) / B) / w) % per + j * per


def _pyr_branch_of(b0, tau):
    return min(((s, j) for s in (1, -1) for j in range(8)),
               key=lambda sj: abs(_pyr_branch_tau(b0, *sj) - tau))


def test_pyragas_hopf_curves_turning_points_gh_and_double_hopf():
    """Box b0 in [0.01, 0.5], tau in [0.5, 15].  Every point solves f(+-i w) = 0; every closed-form
    crossing of eight lines b0 = const is on a curve; the turning points in b0 are where the root
    of |i(w - 1) - mu + B| = b0 is double, b0 = -mu/(1 - cos beta); generalized-Hopf points where
    the closed-form l1 vanishes along the branch; double-Hopf points where two branches cross."""
    d = _cli(["curve", "hopf", "--model", PYRAGAS, "--free", "b0", "tau", "--range", "b0", "0.01", "0.5",
              "--range", "tau", "0.5", "15", "--quiet"])
    assert d["status"] == "completed" and d["curves"]
    for curve in d["curves"]:
        for pt in curve["points"]:
            r = min(abs(pyr_f(s * 1j * pt["omega"], pt["b0"], pt["tau"])) for s in (1, -1))
            assert r < 1e-9, pt
        for pt in curve["points"][::25]:
            s, j = _pyr_branch_of(pt["b0"], pt["tau"])
            w = 1 - pt["b0"] * np.sin(BETA) + s * np.sqrt(pt["b0"] ** 2 - (pt["b0"] * np.cos(BETA) - MU) ** 2)
            assert pt["l1"] == pytest.approx(pyr_l1(pt["b0"], pt["tau"], w), rel=1e-6)
    hits = 0
    for v in np.linspace(0.09, 0.49, 8):
        ref = pyr_hopf_tau(v, 0.5, 15)
        got = sorted(x for c in d["curves"] for x in polyline_crossings(c["points"], "b0", v, "tau"))
        assert len(got) == len(ref), (v, got, ref)
        assert np.allclose(got, ref, atol=5e-3)
        hits += len(ref)
    assert hits >= 16
    sps = {}
    for s in d["special_points"]:
        sps.setdefault(s["type"], []).append(s)
    bt = -MU / (1 - np.cos(BETA))
    turning = sorted(sps.pop("turning-point"), key=lambda s: s["tau"])
    ref_t = sorted(t for j in range(8) for t in [_pyr_branch_tau(bt, 1, j)] if 0.5 <= t <= 15)
    assert len(turning) == len(ref_t) == 3
    for s, t in zip(turning, ref_t):
        assert (s["b0"], s["tau"], s["omega"]) == pytest.approx((bt, t, 1 - bt * np.sin(BETA)), abs=1e-8)
    for s in sps.pop("generalized-hopf"):
        sg, j = _pyr_branch_of(s["b0"], s["tau"])
        w = lambda b: 1 - b * np.sin(BETA) + sg * np.sqrt(b * b - (b * np.cos(BETA) - MU) ** 2)
        l1 = lambda b: pyr_l1(b, _pyr_branch_tau(b, sg, j), w(b))
        b = brentq(l1, s["b0"] - 2e-3, s["b0"] + 2e-3, xtol=1e-15)
        assert s["b0"] == pytest.approx(b, abs=1e-10)
        assert s["tau"] == pytest.approx(_pyr_branch_tau(b, sg, j), abs=1e-8)
    for s in sps.pop("double-hopf"):
        (s1, j1), (s2, j2) = [_pyr_branch_of(s["b0"], s["tau"])] * 2
        cands = sorted(((sg, j) for sg in (1, -1) for j in range(8)),
                       key=lambda sj: abs(_pyr_branch_tau(s["b0"], *sj) - s["tau"]))[:2]
        (s1, j1), (s2, j2) = cands
        b = brentq(lambda b: _pyr_branch_tau(b, s1, j1) - _pyr_branch_tau(b, s2, j2),
                   s["b0"] - 1e-2, s["b0"] + 1e-2, xtol=1e-15)
        assert (s["b0"], s["tau"]) == pytest.approx((b, _pyr_branch_tau(b, s1, j1)), abs=1e-8)
    assert not sps                                     # no other kinds (no folds: det Delta(0) = mu^2 + 1)


def test_pyragas_no_fold_curves():
    """det Delta(0) = |f(0)|^2 = mu^2 + 1 > 0: no real root crosses 0 anywhere."""
    d = _cli(["curve", "fold", "--model", PYRAGAS, "--free", "b0", "tau", "--range", "b0", "0.01", "0.5",
              "--range", "tau", "0.5", "15", "--quiet"])
    assert d["status"] == "completed" and d["curves"] == [] and d["special_points"] == []
    assert abs(pyr_f(0.0, 0.3, 5.0)) ** 2 == pytest.approx(MU ** 2 + 1)


def _pyr_orbit_checks(pts, tau):
    """Every orbit point: period 2 pi/W and amplitude 2 r of the rotating wave; multipliers.
    (20 collocation intervals of degree 4: the largest errors seen are 5e-8 in the period,
    2e-7 in the amplitude and 1e-7 in a multiplier; 40 intervals give 1e-9, 1e-9, 1e-8.)"""
    for pt in pts:
        rho, W = rotating_wave(pt["b0"], tau, 2 * np.pi / pt["period"])
        assert pt["period"] == pytest.approx(2 * np.pi / W, rel=2e-7)
        assert pt["amplitude"]["x"] == pytest.approx(2 * np.sqrt(rho), rel=1e-6, abs=1e-9)
        assert pt["amplitude"]["y"] == pytest.approx(2 * np.sqrt(rho), rel=1e-6, abs=1e-9)
        assert pt["trivial_multiplier_error"] < 1e-8
    for pt in pts[:: max(1, len(pts) // 3)]:
        rho, W = rotating_wave(pt["b0"], tau, 2 * np.pi / pt["period"])
        ref = rotating_wave_multipliers(pt["b0"], tau, rho, W, n=10)
        got = [complex(*m) for m in pt["multipliers"]]
        assert len(got) == 6                           # a tie in modulus may cut a pair at the 6th
        assert np.allclose(np.abs(got), np.abs(ref[:6]), atol=1e-6)
        for z in got:
            assert min(abs(z - r) for r in ref) < 1e-6, (z, ref)
        assert pt["stable"] == (abs(ref[0]) < 1)


@functools.lru_cache(maxsize=1)
def _pyr_orbits_from_hopf():
    return _cli(["model", "orbits", PYRAGAS, "--free", "b0", "--range", "b0", "0.01", "0.5",
                 "--max-steps", "31", "--intervals", "20"])


BSTAR = -1 / (T0 * (np.cos(BETA) + GAM * np.sin(BETA)))   # Fiedler et al.'s transcritical point


def test_pyragas_orbits_from_the_hopf_point_to_the_transcritical_point():
    """The subcritical branch born at the first Hopf point in b0 (tau = T) is unstable until it
    meets the Pyragas orbit (radius sqrt(-mu), period T) at b0* = -1/(T (cos beta + gamma sin beta)),
    where the two exchange stability (Fiedler et al. 2007)."""
    d = _pyr_orbits_from_hopf()
    (b_h, w_h), *_ = pyr_hopf_b0(T0)
    assert d["hopf_points"][0]["value"] == pytest.approx(b_h, rel=1e-10)
    assert d["hopf_points"][0]["l1"] == pytest.approx(pyr_l1(b_h, T0, w_h), rel=1e-7)
    pts = d["points"]
    assert pts[0]["period"] == pytest.approx(2 * np.pi / w_h, rel=1e-3)
    _pyr_orbit_checks(pts, T0)
    assert pts[-1]["b0"] < BSTAR < pts[0]["b0"]
    assert [p["stable"] for p in pts] == [p["b0"] < BSTAR for p in pts]


def test_pyragas_transcritical_point_of_orbits_is_reported():
    """The real multiplier crossing +1 at b0* is a branch point located on the Pyragas orbit.
    (It was missed: the secant search ended on an iterate that had jumped onto the Pyragas
    branch outside the step, and a located |g| > 1e-6 was dropped.)"""
    d = _pyr_orbits_from_hopf()
    bp = [s for s in d["special_points"] if s["kind"] in ("branch_point", "fold")]
    assert len(bp) == 1 and bp[0]["kind"] == "branch_point"
    assert bp[0]["b0"] == pytest.approx(BSTAR, abs=1e-5)
    assert bp[0]["period"] == pytest.approx(T0, rel=1e-5)     # it is the Pyragas orbit
    assert bp[0]["multiplier"] == pytest.approx([1.0, 0.0], abs=1e-4)


def test_pyragas_orbit_start_from_a_decaying_simulation_is_refused():
    """mu = -0.1, gamma = -2 (the Pyragas delay is still 2 pi/0.8): z = 0 is stable at b0 = 0.3
    (Lambert W) and the default start history decays onto it.  (It was accepted: the slow decay
    has evenly spaced crossings, the corrector converged to the constant solution, and 'orbits'
    of amplitude 1e-69 were reported stable with status completed.)"""
    assert -0.01 < pyr_roots(0.3, T0, mu=-0.1)[0].real < 0      # a slow decay
    rc, out, err = _run(["model", "orbits", PYRAGAS, "--set", "mu=-0.1", "--set", "gamma=-2",
                         "--free", "b0", "--range", "b0", "0.29", "0.31", "--from-simulation", "0.3",
                         "--max-steps", "4"])
    d = json.loads(out)
    assert d["status"] == "failed" and d["points"] == [], [p["amplitude"] for p in d["points"]]
    assert "equilibrium" in d["message"] and "simulation" in d["message"]


def test_pyragas_orbit_start_from_a_diverging_simulation_says_so():
    """The default start x* + 0.1 (1, 2) (radius 0.22) lies outside the subcritical orbit
    (radius < sqrt(-mu) = 0.14) and the cubic term blows up.  (It was reported as 'relative
    spread of the periods inf' with numpy RuntimeWarnings on stderr.)"""
    rc, out, err = _run(["model", "orbits", PYRAGAS, "--free", "b0", "--range", "b0", "0.14", "0.16",
                         "--from-simulation", "0.15", "--max-steps", "4"])
    d = json.loads(out)
    assert d["status"] == "failed" and "diverge" in d["message"], d["message"]
    assert "RuntimeWarning" not in err, err


def test_pyragas_simulate_decay_rate_against_lambert_w():
    d = _cli(["simulate", "--model", PYRAGAS, "--set", "b0=0.05", "--t-end", "300"])
    z = pyr_roots(0.05, T0)[0]
    assert d["growth_rate"] == pytest.approx(z.real, abs=1e-7)
    assert d["frequency"] == pytest.approx(abs(z.imag), abs=1e-7)
    assert d["growth_rate_error"] < 1e-6


def test_points_digits_refused_before_the_curves_are_computed():
    """(It was refused only after every Hopf curve of the box had been continued, with a
    dozen progress lines on stderr before the error.)"""
    rc, out, err = _run(["points", "--model", PYRAGAS, "--free", "b0", "tau", "--range", "b0", "0.05",
                         "0.5", "--range", "tau", "0.5", "15", "--digits", "10"])
    assert rc == 2 and out == "" and err.count("\n") == 1 and "--digits" in err, err


BAD = [
    (["model", "stability", PYRAGAS, "--set", "b0=nan"], "finite"),
    (["model", "stability", PYRAGAS, "--set", "b0=inf"], "finite"),
    (["model", "stability", PYRAGAS, "--set", "tau=0"], "positive"),
    (["model", "stability", PYRAGAS, "--set", "lam=1"], "unknown parameter"),
    (["model", "stability", PYRAGAS, "--n-roots", "501"], "n-roots"),
    (["model", "equilibria", PYRAGAS, "--free", "b0", "--range", "b0", "0.5", "0.1"], "LO < HI"),
    (["model", "equilibria", PYRAGAS, "--free", "b0", "--range", "b0", "0", "nan"], "finite"),
    (["curve", "hopf", "--model", PYRAGAS, "--free", "b0", "nosuch", "--range", "b0", "0", "1"],
     "nosuch"),
    (["curve", "fold", "--model", PYRAGAS, "--free", "b0", "b0", "--range", "b0", "0", "1"], "differ"),
    (["model", "normal-form", PYRAGAS, "--free", "b0", "--omega", "nan"], "--omega"),
    (["model", "normal-form", PYRAGAS, "--free", "x", "--omega", "0.9"], "not a parameter"),
    (["model", "orbits", PYRAGAS, "--free", "b0", "--range", "b0", "0.01", "0.5", "--from-simulation",
      "2"], "outside"),
    (["model", "orbits", PYRAGAS, "--free", "b0", "--range", "b0", "0.01", "0.5", "--from-hopf", "5"],
     "Hopf point"),
    (["simulate", "--model", PYRAGAS, "--t-end", "nan"], "finite"),
    (["simulate", "--model", PYRAGAS, "--t-end", "10", "--initial", "z=1"], "not a variable"),
    (["simulate", "--model", PYRAGAS, "--t-end", "10", "--dt", "100"], "min delay"),
    (["stability", "--model", RING, "--set", "J=nan"], "finite"),
    (["model", "equilibria", RING, "--free", "J", "--range", "J", "-1", "1", "--guess", "x1=nan"],
     "finite"),
    (["model", "equilibria", RING, "--free", "J", "--range", "J", "-1", "1", "--guess", "q=1"],
     "not a variable"),
]


@pytest.mark.parametrize("i", range(len(BAD)), ids=[" ".join(a[:2] + a[3:5]) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line(i):
    args, word = BAD[i]
    for json_ in (True, False) if i < 6 else (True,):
        rc, out, err = _run(args, json_=json_)
        assert rc == 2 and out == "" and err.count("\n") == 1, (rc, out, err)
        assert word in err and "Traceback" not in err, err


# ============================================================================ ring of three neurons
RA, RB, RJ = 0.5, -1.5, 0.4
RHO = [np.exp(2j * np.pi * k / 3) for k in range(3)]


def ring_eq(a=RA, b=RB, J=RJ):
    """The symmetric equilibrium x* = (a + b) tanh x* + J (unique for a + b < 1)."""
    return brentq(lambda x: (a + b) * np.tanh(x) + J - x, -10, 10, xtol=1e-15)


def ring_factor(lam, k, tau_s, tau_c, s, a=RA, b=RB):
    return lam + 1 - a * s * np.exp(-lam * tau_s) - b * s * RHO[k] * np.exp(-lam * tau_c)


def ring_hand(tau_s, tau_c, a=RA, b=RB, J=RJ, x=None):
    x = ring_eq(a, b, J) if x is None else x
    X = sp.symbols("X0:3")
    S = sp.symbols("S0:3")                           # x_i(t - tau_s)
    C = sp.symbols("C0:3")                           # x_i(t - tau_c)
    f = [-X[i] + a * sp.tanh(S[i]) + b * sp.tanh(C[i - 1]) + J for i in range(3)]
    return HandModel(f, [list(X), list(S), list(C)], [tau_s, tau_c], [x] * 3)


def ring_crossings(fixed_name, v, lo, hi, s, a=RA, b=RB):
    """Hopf crossings (other delay, omega > 0) of the real system on the line ``fixed_name = v``:
    per factor k, f_k(i w) = P(w) - c e^{-i w tau}, with |P| = |c| and e^{-i w tau} = P/c.  Factor 0
    has real coefficients (w > 0 suffices); factor 2's roots are factor 1's conjugates."""
    out = []
    for k in (0, 1):
        if fixed_name == "tau_s":
            P = lambda w: 1j * w + 1 - a * s * np.exp(-1j * w * v)
            c = b * s * RHO[k]
        else:
            P = lambda w: 1j * w + 1 - b * s * RHO[k] * np.exp(-1j * w * v)
            c = a * s
        g = lambda w: abs(P(w)) - abs(c)
        ws = np.linspace(1e-6 if k == 0 else -6, 6, 60001)
        gv = g(ws)
        for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]:
            w = brentq(g, ws[i], ws[i + 1], xtol=1e-15)
            per = 2 * np.pi / abs(w)
            base = (-np.angle(P(w) / c) / w) % per
            out += [(base + j * per, abs(w)) for j in range(40) if lo <= base + j * per <= hi]
    return sorted(out)


def _on_a_factor(lam, tau_s, tau_c, s):
    return min(abs(ring_factor(z, k, tau_s, tau_c, s)) for k in range(3) for z in (lam, np.conj(lam)))


def test_ring_equilibrium_stability_and_circulant_factors():
    d = _cli(["model", "stability", RING, "--n-roots", "6"])
    x = ring_eq()
    assert all(v == pytest.approx(x, rel=1e-12) for v in d["equilibrium"].values())
    hm = ring_hand(0.5, 1.5)
    assert np.max(np.abs(hm.residual)) < 1e-14
    assert d["unstable"] == hm.count_unstable() == 2
    ref = hm.collocation_roots()
    assert_same_roots([complex(*z) for z in d["rightmost"]], ref[:6], 1e-9)
    s = 1 / np.cosh(x) ** 2
    for z in d["rightmost"]:
        assert _on_a_factor(complex(*z), 0.5, 1.5, s) < 1e-9


def test_ring_derive_jacobians_are_the_hand_ones():
    """``model derive --json``: the printed Jacobians at the equilibrium are the hand model's
    (the text parsed by sympy here, on ddecont's own output), and sympy was not asked for a closed
    form of a transcendental three-variable system."""
    d = _cli(["model", "derive", RING])
    assert d["delays"] == ["tau_s", "tau_c"] and d["closed_form_status"] == "skipped"
    x = ring_eq()
    names = {n: sp.Symbol(n) for n in ["a", "b", "x1_eq", "x2_eq", "x3_eq"]}
    vals = {names["a"]: RA, names["b"]: RB, **{names[f"x{i}_eq"]: x for i in (1, 2, 3)}}
    hm = ring_hand(0.5, 1.5)
    for key, A in zip(["0", "tau_s", "tau_c"], hm.A):
        got = np.array([[float(sp.parse_expr(e, local_dict=names).subs(vals)) for e in row]
                        for row in d["jacobians"][key]])
        assert np.allclose(got, A, rtol=1e-13, atol=1e-15), key
    rc, out, err = _run(["model", "derive", RING], json_=False)
    assert rc == 0 and "det Delta(lam)" in out and "tau_c" in out


@functools.lru_cache(maxsize=1)
def _ring_hopf_box():
    return _cli(["curve", "hopf", "--model", RING, "--free", "tau_s", "tau_c", "--range", "tau_s",
                 "0.05", "3", "--range", "tau_c", "0.05", "3", "--quiet"])


def test_ring_hopf_curves_in_the_delay_plane():
    """Every point lies on a circulant factor; every closed-form crossing of sixteen lines
    tau_s = const and tau_c = const is on a curve, and no other; l1 by the generic formula."""
    d = _ring_hopf_box()
    assert d["status"] == "completed"
    s = 1 / np.cosh(ring_eq()) ** 2
    for curve in d["curves"]:
        for pt in curve["points"]:
            assert _on_a_factor(1j * pt["omega"], pt["tau_s"], pt["tau_c"], s) < 1e-9
        for pt in curve["points"][::30]:
            hm = ring_hand(pt["tau_s"], pt["tau_c"])
            assert pt["l1"] == pytest.approx(hm.l1(pt["omega"]), rel=1e-6)
    hits = 0
    for key, other in (("tau_s", "tau_c"), ("tau_c", "tau_s")):
        for v in np.linspace(0.1, 2.9, 8):
            ref = ring_crossings(key, v, 0.05, 3, s)
            got = sorted(x for c in d["curves"] for x in polyline_crossings(c["points"], key, v, other))
            assert len(got) == len(ref), (key, v, got, ref)
            assert np.allclose(got, ref, atol=5e-3)
            hits += len(ref)
    assert hits >= 12


def ring_hopf_in_J(tau_s, tau_c, lo, hi, a=RA, b=RB):
    """Hopf points (J, x*, omega) at fixed delays: f_k(i w) = 0 makes
    s = (i w + 1)/(a e^{-i w tau_s} + b rho_k e^{-i w tau_c}) real in (0, 1]; then
    x* = +-arccosh(s^{-1/2}) and J = x* - (a + b) tanh x*."""
    out = []
    for k in (0, 1):
        S = lambda w: (1j * w + 1) / (a * np.exp(-1j * w * tau_s) + b * RHO[k] * np.exp(-1j * w * tau_c))
        ws = np.linspace(1e-6 if k == 0 else -6, 6, 60001)
        gv = S(ws).imag
        for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]:
            w = brentq(lambda w: S(w).imag, ws[i], ws[i + 1], xtol=1e-15)
            s = S(w).real
            if abs(S(w).imag) > 1e-9 or not 0 < s <= 1:
                continue
            for x in {np.arccosh(s ** -0.5), -np.arccosh(s ** -0.5)}:
                J = x - (a + b) * np.tanh(x)
                if lo <= J <= hi:
                    out.append((J, x, abs(w)))
    return sorted(out)


def test_ring_equilibria_in_the_bias_hopf_points_closed_form():
    d = _cli(["model", "equilibria", RING, "--free", "J", "--range", "J", "-3", "3", "--quiet"])
    assert d["status"] == "completed"
    for pt in d["points"]:
        x = ring_eq(J=pt["J"])
        assert [pt["x1"], pt["x2"], pt["x3"]] == pytest.approx([x, x, x], abs=1e-10)
    for pt in d["points"][::15]:
        assert pt["unstable"] == ring_hand(0.5, 1.5, J=pt["J"]).count_unstable()
    hopf = sorted((s["J"], s["x1"], s["omega"]) for s in d["special_points"] if s["type"] == "hopf")
    ref = ring_hopf_in_J(0.5, 1.5, -3, 3)
    assert len(hopf) == len(ref) >= 2
    assert np.allclose(hopf, ref, rtol=0, atol=1e-9)
    assert not [s for s in d["special_points"] if s["type"] == "fold"]   # a + b < 1: no folds


def test_ring_normal_form_and_phase_locked_orbits_against_rk4():
    """tau_s = 2: the first Hopf point in tau_c (closed-form crossing) is a Z3 wave (factor k = 1):
    the orbits' period and amplitude against RK4, and neighbours a third of a period apart."""
    s = 1 / np.cosh(ring_eq()) ** 2
    (tc, w), *_ = ring_crossings("tau_s", 2.0, 0.05, 1.5, s)
    assert min(abs(ring_factor(1j * sg * w, 1, 2.0, tc, s)) for sg in (1, -1)) < 1e-9
    nf = _cli(["model", "normal-form", RING, "--free", "tau_c", "--omega", "0.7", "--set", "tau_s=2",
               "--set", "tau_c=0.25"])
    assert nf["hopf"]["tau_c"] == pytest.approx(tc, rel=1e-10)
    assert nf["omega"] == pytest.approx(w, rel=1e-10)
    assert nf["l1"] == pytest.approx(ring_hand(2.0, tc).l1(w), rel=1e-8)
    assert nf["criticality"] == ("supercritical" if nf["l1"] < 0 else "subcritical")
    orb = _cli(["model", "orbits", RING, "--free", "tau_c", "--range", "tau_c", "0.05", "1.5",
                "--set", "tau_s=2", "--max-steps", "15", "--intervals", "20"])
    assert orb["hopf_points"][0]["value"] == pytest.approx(tc, rel=1e-9)
    assert orb["points"][0]["period"] == pytest.approx(2 * np.pi / w, rel=1e-3)
    last = orb["points"][-1]
    assert last["stable"]
    x = ring_eq()

    def rhs(z, lag):                                  # lag[0] = z(t - tau_s), lag[1] = z(t - tau_c)
        return -z + RA * np.tanh(lag[0]) + RB * np.tanh(np.roll(lag[1], 1)) + RJ

    t, Z = rk4_interp(rhs, np.array([x + 0.3, x, x - 0.2]), [2.0, last["tau_c"]], 0.05, 500)
    m = t > 350
    for i in range(3):
        T, A = period_and_range(t[m], Z[m, i])
        assert last["period"] == pytest.approx(T, rel=1e-4)
        assert last["amplitude"][f"x{i + 1}"] == pytest.approx(A, rel=1e-3)
    T = last["period"]
    up = []                                           # an upward crossing of each x_i's mean
    for i in range(3):
        y, c = Z[m, i], Z[m].mean()                  # one level for all three (their means
        #                                              over a window of non-whole periods differ)
        j = np.where((y[:-1] < c) & (y[1:] >= c))[0][-3]
        up.append(t[m][j] + (c - y[j]) / (y[j + 1] - y[j]) * (t[m][j + 1] - t[m][j]))
    lags = sorted(((u - up[0]) / T) % 1 for u in up[1:])
    assert np.allclose(lags, [1 / 3, 2 / 3], atol=1e-4)


def test_ring_simulate_growth_rate_against_collocation():
    """The perturbation grows (Re lam = 0.267) out of the linear window within about half a
    period (Im lam = 0.374): the fit is short, and its error estimates must cover the truth."""
    d = _cli(["simulate", "--model", RING, "--t-end", "60"])
    z = ring_hand(0.5, 1.5).collocation_roots()[0]
    assert abs(d["growth_rate"] - z.real) <= max(d["growth_rate_error"], 1e-6)
    assert abs(d["frequency"] - abs(z.imag)) <= max(d["frequency_error"], 1e-6)
    assert d["growth_rate_error"] < 1e-3 and d["frequency_error"] < 1e-2


def test_pyragas_codimension_two_points_to_30_digits():
    """``points --model``: turning points (b0 = -mu/(1 - cos beta), w = 1 - b0 sin beta),
    generalized-Hopf (f(i w) = 0 and Re((1 + i gamma)/f'(i w)) = 0) and double-Hopf points
    (f(i w1) = f(i w2) = 0), each solved here in mpmath at 40 digits."""
    d = _cli(["points", "--model", PYRAGAS, "--free", "b0", "tau", "--range", "b0", "0.01", "0.5",
              "--range", "tau", "0.5", "15", "--digits", "30", "--quiet"])
    mpmath.mp.dps = 40
    mu, beta, gam = mpmath.mpf("-0.02"), mpmath.mpf("0.7853981633974483"), mpmath.mpf(GAM)
    eb = mpmath.cos(beta) + 1j * mpmath.sin(beta)

    def f(b, tau, w):
        return 1j * w - mu - 1j + b * eb * (1 - mpmath.exp(-1j * w * tau))

    def fp(b, tau, w):
        return 1 + b * eb * tau * mpmath.exp(-1j * w * tau)

    kinds = sorted(p["type"] for p in d["points"])
    assert kinds == ["double-hopf"] + ["generalized-hopf"] * 2 + ["turning-point"] * 3
    for p in d["points"]:
        assert p["converged"]
        got = {k: mpmath.mpf(v) for k, v in p.items() if k in ("b0", "tau", "omega", "omega1", "omega2")}
        if p["type"] == "turning-point":
            b = -mu / (1 - mpmath.cos(beta))
            w = 1 - b * mpmath.sin(beta)
            E = (1j * w - mu - 1j + b * eb) / (b * eb)          # e^{-i w tau}, |E| = 1
            j = mpmath.nint((got["tau"] * w + mpmath.arg(E)) / (2 * mpmath.pi))
            ref = {"b0": b, "omega": w, "tau": (2 * mpmath.pi * j - mpmath.arg(E)) / w}
        elif p["type"] == "generalized-hopf":
            def F(b, tau, w):
                z = f(b, tau, w)
                return [mpmath.re(z), mpmath.im(z), mpmath.re((1 + 1j * gam) / fp(b, tau, w))]
            sol = mpmath.findroot(F, (got["b0"], got["tau"], got["omega"]))
            ref = dict(zip(("b0", "tau", "omega"), sol))
        else:
            def F(b, tau, w1, w2):
                z1, z2 = f(b, tau, w1), f(b, tau, w2)
                return [mpmath.re(z1), mpmath.im(z1), mpmath.re(z2), mpmath.im(z2)]
            sol = mpmath.findroot(F, (got["b0"], got["tau"], got["omega1"], got["omega2"]))
            ref = dict(zip(("b0", "tau", "omega1", "omega2"), sol))
        for k, v in ref.items():
            assert abs(got[k] - v) < 1e-27 * max(1, abs(v)), (p["type"], k, got[k], v)


def test_pyragas_text_output_says_the_same():
    """Without --json: the 30-digit Hopf point and l1 printed by ``model normal-form`` are the
    mpmath solution's; ``curve fold`` prints that there is no fold curve."""
    import re
    rc, out, err = _run(["model", "normal-form", PYRAGAS, "--free", "b0", "--omega", "0.93",
                         "--set", "b0=0.07"], json_=False)
    assert rc == 0, err
    m = re.search(r"Hopf point b0 = (\S+), omega = (\S+)\nl1 = (\S+) \((\w+)\)", out)
    assert m, out
    mpmath.mp.dps = 40
    mu, beta, tau = (mpmath.mpf(v) for v in ("-0.02", "0.7853981633974483", "7.853981633974483"))
    F = lambda b, w: [mu + b * (mpmath.cos(beta - w * tau) - mpmath.cos(beta)),
                      1 + b * (mpmath.sin(beta - w * tau) - mpmath.sin(beta)) - w]
    b, w = mpmath.findroot(F, (mpmath.mpf(m.group(1)), mpmath.mpf(m.group(2))))
    fp = 1 + b * mpmath.expjpi(beta / mpmath.pi) * tau * mpmath.exp(-1j * w * tau)
    l1 = mpmath.re(2 * (1 + 1j * mpmath.mpf(-10)) / fp) / w
    assert abs(mpmath.mpf(m.group(1)) - b) < 1e-27 and abs(mpmath.mpf(m.group(2)) - w) < 1e-27
    assert abs(mpmath.mpf(m.group(3)) - l1) < 1e-25 and m.group(4) == "subcritical"
    rc, out, err = _run(["curve", "fold", "--model", PYRAGAS, "--free", "b0", "tau", "--range", "b0",
                         "0.01", "0.5", "--range", "tau", "0.5", "15", "--quiet"], json_=False)
    assert rc == 0 and "0 points" in out and "special points: none" in out, out


# ============================================================================ phase oscillators
PHASE = os.path.join(MODELS, "delay_coupled_phase_oscillators.toml")


def phase_roots(K, tau, kmax=10):
    """Roots of (lam + K - K e^{-lam tau})(lam + K + K e^{-lam tau}) by Lambert W, the neutral
    lam = 0 of the in-phase factor (the family of equilibria) removed once."""
    z = [-K + complex(lambertw(sg * K * tau * np.exp(K * tau), k)) / tau
         for sg in (1, -1) for k in range(-kmax, kmax + 1)]
    i = int(np.argmin(np.abs(z)))
    assert abs(z[i]) < 1e-12
    z.pop(i)
    return sorted(z, key=lambda w: (-w.real, -w.imag))


@pytest.mark.parametrize("K,tau", [(1.0, 1.0), (-1.0, 2.0), (-1.0, 0.5), (2.5, 0.3)])
def test_phase_oscillators_neutral_root_divided_out(K, tau):
    """The family th1 = th2 = c: lam = 0 is proved a root for every parameter value and divided
    out; the certified count and the rightmost roots are those of the rest (Lambert W)."""
    d = _cli(["model", "stability", PHASE, "--set", f"K={K}", "--set", f"tau={tau}", "--n-roots", "5"])
    ref = phase_roots(K, tau)
    assert d["neutral_roots"] == [[[0.0, 0.0], 1]]              # [[re, im], multiplicity]
    assert d["unstable"] == sum(z.real > 0 for z in ref)
    assert_same_roots([complex(*z) for z in d["rightmost"]], ref[:5], 1e-9)


def test_phase_oscillators_have_no_hopf_curves():
    """|i w + K| = |K| only at w = 0: no root of either factor reaches the imaginary axis off 0."""
    d = _cli(["curve", "hopf", "--model", PHASE, "--free", "K", "tau", "--range", "K", "-2", "2",
              "--range", "tau", "0.1", "3", "--quiet"])
    assert d["status"] == "completed" and d["curves"] == []


def test_phase_oscillators_count_changes_across_K_tau_minus_1():
    """The in-phase factor's real root passes through the neutral lam = 0 at K tau = -1 (its
    derivative 1 + K tau vanishes there): one unstable root (the anti-phase mode) above the line
    tau = -1/K, two below; model stability agrees."""
    for tau, n in ((1.0, 1), (3.0, 2)):
        assert sum(z.real > 0 for z in phase_roots(-0.5, tau)) == n
        assert _cli(["model", "stability", PHASE, "--set", "K=-0.5", "--set", f"tau={tau}"])["unstable"] == n


def test_phase_oscillators_fold_through_the_neutral_root():
    """det Delta(0; p) = 0 for every p (the family); the fold is where the neutral root becomes
    double, g(0) = 0 for g = det Delta / lam: the in-phase factor's derivative 1 + K tau
    vanishes, tau = -1/K (closed form), which crosses the box from K = -2 (tau = 1/2) to
    K = -0.4 (tau = 5/2).  The counts on the two sides are those of the Lambert-W roots just
    below and above the line: 1 (the anti-phase mode) and 2."""
    d = _cli(["curve", "fold", "--model", PHASE, "--free", "K", "tau", "--range", "K", "-2", "-0.4",
              "--range", "tau", "0.1", "3", "--quiet"])
    assert d["status"] == "completed" and len(d["curves"]) == 1
    pts = d["curves"][0]["points"]
    for pt in pts:
        assert pt["tau"] == pytest.approx(-1 / pt["K"], rel=1e-8)
    assert min(pt["K"] for pt in pts) == pytest.approx(-2, abs=1e-6)
    assert max(pt["K"] for pt in pts) == pytest.approx(-0.4, abs=1e-6)
    for pt in pts[:: max(1, len(pts) // 5)]:
        K, tau = pt["K"], pt["tau"]
        below, above = (sum(z.real > 0 for z in phase_roots(K, t)) for t in (0.95 * tau, 1.05 * tau))
        assert (below, above) == (1, 2)
        assert sorted((pt["unstable_left"], pt["unstable_right"])) == [below, above]


@pytest.mark.xfail(strict=True, reason="model equilibria (eqsolve's file): on a family of equilibria "
                   "given in closed form (th1 = th2 = 0 for every K) no branch starts: 'singular "
                   "Jacobian: rank deficient' from every guess, although stability divides the "
                   "neutral root out at each point")
def test_phase_oscillators_equilibria_along_the_family():
    d = _cli(["model", "equilibria", PHASE, "--free", "K", "--range", "K", "-2", "-0.2", "--quiet"])
    assert d["status"] == "completed"
    for pt in d["points"]:
        assert pt["th1"] == 0 and pt["th2"] == 0
        assert pt["unstable"] == sum(z.real > 0 for z in phase_roots(pt["K"], 1.0))

"""Models from the DDE literature, as a user writes them (issue 10, "Done when").

Three model files in ``examples/models/``, each with two or three delays and a nonzero
equilibrium:

* ``logistic_two_delays.toml``: ``x' = r x (1 - a x(t - tau1) - b x(t - tau2))``, closed-form
  equilibrium ``1/(a + b)``; one variable, two delays;
* ``shayer_campbell.toml``: two neurons with three delays (Shayer & Campbell 2000) and
  constant inputs, numeric equilibrium;
* ``hes1.toml``: Hes1 gene regulation with a Hill function (Monk 2003), two delays, numeric
  equilibrium.

Every value ddecont gives is checked against a computation written here, from the
characteristic function derived by hand (the comments in each test), never from ddecont's
derivation: equilibria by scipy root solves, the rightmost roots by mpmath ``findroot`` and an
argument-principle count (written here), Hopf curves by closed forms on lines through the box
(the modulus equation ``|P(i w)| = |Q(i w)|`` of each line), codimension-two points by mpmath
on the hand-written system, folds by an explicit parametrisation, and the first Lyapunov
coefficient by the DDE normal-form formula (Janssens 2010), itself checked on Hutchinson's
equation against Wright's value.
"""

import json
import os
import subprocess
import sys
from contextlib import redirect_stdout
from io import StringIO

import mpmath
import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from ddecont.cli import main
from ddecont.models.analysis import stability, stability_locus
from ddecont.models.equilibria import equilibria
from ddecont.models.file import DDEModel
from ddecont.models.points import refine_points

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "examples", "models")


def _path(name):
    return os.path.join(MODELS, name)


def _cli(args, quiet=True):
    buf = StringIO()
    with redirect_stdout(buf):
        rc = main(args + ["--json"] + (["--quiet"] if quiet else []))
    assert rc == 0
    return json.loads(buf.getvalue())


# --------------------------------------------------------------------------- independent tools
def winding_count(f, re_lo, re_hi, im_hi, n0=4000):
    """Zeros of the vectorised analytic ``f`` in the rectangle
    ``re_lo < Re lam < re_hi``, ``|Im lam| < im_hi`` (argument principle, sampled finely
    enough that consecutive phase steps stay below 0.3 rad)."""
    corners = [complex(re_lo, -im_hi), complex(re_hi, -im_hi), complex(re_hi, im_hi),
               complex(re_lo, im_hi), complex(re_lo, -im_hi)]
    total = 0.0
    for z0, z1 in zip(corners[:-1], corners[1:]):
        n = n0
        while True:
            z = z0 + (z1 - z0) * np.linspace(0.0, 1.0, n)
            v = f(z)
            assert np.all(np.abs(v) > 1e-12), "a root on the contour"
            dphi = np.angle(v[1:] / v[:-1])
            if np.max(np.abs(dphi)) < 0.3:
                break
            n *= 4
            assert n < 5_000_000
        total += dphi.sum()
    k = total / (2 * np.pi)
    assert abs(k - round(k)) < 1e-6
    return int(round(k))


def polyline_crossings(curves, names, fixed, c):
    """Where the continued curves (JSON ``curves``) cross the line ``fixed = c``: the other
    parameter and omega, linearly interpolated between consecutive points."""
    other = names[1] if fixed == names[0] else names[0]
    out = []
    for cu in curves:
        P = np.array([[p[fixed], p[other], p["omega"]] for p in cu["points"]])
        s = P[:, 0] - c
        for i in np.nonzero(np.sign(s[:-1]) != np.sign(s[1:]))[0]:
            u = s[i] / (s[i] - s[i + 1])
            out.append(tuple(P[i, 1:] + u * (P[i + 1, 1:] - P[i, 1:])))
    return sorted(out)


def modulus_roots(g, w_max, n=40001):
    """Every sign change of ``g`` on ``(0, w_max]``, refined by brentq."""
    W = np.linspace(1e-7, w_max, n)
    G = g(W)
    return [brentq(g, W[i], W[i + 1], xtol=1e-15)
            for i in np.nonzero(np.sign(G[:-1]) != np.sign(G[1:]))[0]]


def delays_in(theta, w, lo, hi, shift=0.0):
    """Every ``(theta + 2 pi k)/w - shift`` in ``[lo, hi]``, ``k >= 0``."""
    out, k = [], 0
    while (theta + 2 * np.pi * k) / w - shift <= hi:
        t = (theta + 2 * np.pi * k) / w - shift
        if t >= lo:
            out.append(t)
        k += 1
    return out


def assert_same_crossings(expected, got, tol):
    """Two lists of ``(parameter, omega)``: same length, each within ``tol``."""
    assert len(got) == len(expected), (expected, got)
    for (t0, w0), (t1, w1) in zip(sorted(expected), got):
        assert abs(t0 - t1) < tol and abs(w0 - w1) < tol, (expected, got)


def lyapunov_l1(omega, A, B2, B3, taus):
    """First Lyapunov coefficient of a scalar DDE ``x' = F(x(t), x(t - tau_1), ...)`` at a Hopf
    point (Janssens 2010; DDE-BIFTOOL's normalisation ``q = 1``, ``p Delta'(i w) q = 1``).

    ``A``: the first derivatives ``dF/dx_j`` (``x_0 = x(t)``, ``x_j = x(t - tau_j)``);
    ``B2(u, v)``, ``B3(u, v, w)``: the second and third derivatives as multilinear forms on
    vectors of the delayed values.  ``Delta(lam) = lam - sum_j A_j exp(-lam tau_j)``;
    ``c1 = p/2 [B3(Q, Q, Qb) + B2(Qb, H20) + 2 B2(Q, H11)]``, ``l1 = Re c1 / w``.
    """
    taus = np.concatenate([[0.0], np.asarray(taus, float)])

    def delta(lam):
        return lam - np.sum(A * np.exp(-lam * taus))

    lam = 1j * omega
    d1 = 1 + np.sum(A * taus * np.exp(-lam * taus))
    p = 1 / d1
    Q = np.exp(-lam * taus)
    Qb = Q.conj()
    H20 = B2(Q, Q) / delta(2 * lam) * np.exp(-2 * lam * taus)
    H11 = B2(Q, Qb) / delta(0.0) * np.ones_like(taus)
    c1 = 0.5 * p * (B3(Q, Q, Qb) + B2(Qb, H20) + 2 * B2(Q, H11))
    return float(c1.real / omega)


def logistic_l1(r, a, b, t1, t2, omega):
    """l1 of x' = r x (1 - a x(t - t1) - b x(t - t2)) at x* = 1/(a + b)."""
    xs = 1 / (a + b)
    A = np.array([0.0, -r * a * xs, -r * b * xs])   # dF/dx0 = r (1 - (a + b) x*) = 0

    def B2(u, v):  # F_x0x1 = -r a, F_x0x2 = -r b
        return -r * a * (u[0] * v[1] + u[1] * v[0]) - r * b * (u[0] * v[2] + u[2] * v[0])

    return lyapunov_l1(omega, A, B2, lambda u, v, w: 0.0, [t1, t2])


def test_own_lyapunov_formula_gives_wrights_value_for_hutchinson():
    # x' = r x (1 - x(t - tau)/K) at r tau = pi/2, r = K = 1: l1 = -0.2141 (Wright 1955,
    # docs/models.rst); the formula above with b = 0.
    assert logistic_l1(1.0, 1.0, 0.0, np.pi / 2, 1.0, 1.0) == pytest.approx(-0.2141, abs=1e-4)


# ------------------------------------------------------------------- logistic with two delays
LOG = _path("logistic_two_delays.toml")
R_BOX = 2.0            # r in the (tau1, tau2) box: A = 1.2, B = 0.8
LOG_BOX = (0.05, 4.0)


def f_log(lam, r=1.0, a=0.6, b=0.4, tau1=1.0, tau2=0.5):
    """f = lam + A e^{-lam tau1} + B e^{-lam tau2}, A = r a/(a + b), B = r b/(a + b)."""
    A, B = r * a / (a + b), r * b / (a + b)
    return lam + A * np.exp(-lam * tau1) + B * np.exp(-lam * tau2)


@pytest.fixture(scope="module")
def log_runs():
    stab = _cli(["model", "stability", LOG, "--n-roots", "6"], quiet=False)
    eq = _cli(["model", "equilibria", LOG, "--free", "r", "--range", "r", "0.2", "3"])
    curves = _cli(["curve", "hopf", "--model", LOG, "--set", f"r={R_BOX}", "--free", "tau1",
                   "tau2", "--range", "tau2", *map(str, LOG_BOX), "--range", "tau1",
                   *map(str, LOG_BOX)])
    return stab, eq, curves


def test_logistic_stability_rightmost_roots(log_runs):
    stab = log_runs[0]
    assert stab["equilibrium"]["x"] == pytest.approx(1.0, abs=1e-14)   # 1/(a + b)
    roots = [complex(*z) for z in stab["rightmost"]]
    assert len(roots) == 6
    for z in roots:  # each is a root: mpmath findroot from it moves it by < 1e-10
        zz = mpmath.findroot(lambda l: l + 0.6 * mpmath.exp(-l) + 0.4 * mpmath.exp(-l / 2), z)
        assert abs(complex(zz) - z) < 1e-10
    # and they are the rightmost six: nothing else right of the sixth (argument principle)
    c = min(z.real for z in roots) - 1e-3
    assert winding_count(f_log, c, 5.0, 60.0) == 6
    assert stab["unstable"] == winding_count(f_log, 0.0, 5.0, 10.0) == 0


def test_logistic_equilibria_and_hopf_in_r(log_runs):
    eq = log_runs[1]
    xs = {round(p["x"], 12) for p in eq["points"]}
    assert xs == {0.0, 1.0}   # x = 0 and x = 1/(a + b), for every r
    # Hopf in r at tau1 = 1, tau2 = 1/2: i w + r (0.6 e^{-i w} + 0.4 e^{-i w/2}) = 0, so
    # r = -i w / (0.6 e^{-i w} + 0.4 e^{-i w/2}) must be real and positive
    def rr(w):
        return -1j * w / (0.6 * np.exp(-1j * w) + 0.4 * np.exp(-0.5j * w))
    w0 = modulus_roots(lambda w: rr(w).imag, 6.0)
    cand = sorted((rr(w).real, w) for w in w0 if 0.2 < rr(w).real < 3)
    (hopf,) = [s for s in eq["special_points"] if s["type"] == "hopf"]
    assert len(cand) == 1
    assert hopf["r"] == pytest.approx(cand[0][0], abs=1e-9)
    assert hopf["omega"] == pytest.approx(cand[0][1], abs=1e-9)
    assert hopf["x"] == pytest.approx(1.0, abs=1e-12)
    assert (hopf["unstable_before"], hopf["unstable_after"]) == (0, 2)
    # l1 by the normal-form formula written above
    assert hopf["l1"] == pytest.approx(logistic_l1(hopf["r"], 0.6, 0.4, 1.0, 0.5,
                                                   hopf["omega"]), rel=1e-6)
    assert hopf["criticality"] == "supercritical"


def _log_line(A, B, c, lo, hi):
    """Hopf crossings of the line (other delay) = c, for the delay with coefficient A:
    |i w + B e^{-i w c}| = A, i.e. w^2 + B^2 - 2 w B sin(w c) = A^2, then
    A e^{-i w t} = -i w - B e^{-i w c} gives t (Gu, Niculescu & Chen 2005)."""
    out = []
    for w in modulus_roots(lambda w: w * w + B * B - 2 * w * B * np.sin(w * c) - A * A,
                           A + B + 1):
        th = (-np.angle((-1j * w - B * np.exp(-1j * w * c)) / A)) % (2 * np.pi)
        out += [(t, w) for t in delays_in(th, w, lo, hi)]
    return out


def test_logistic_every_hopf_curve_in_the_delay_box(log_runs):
    d = log_runs[2]
    A, B = R_BOX * 0.6, R_BOX * 0.4
    assert d["status"] == "completed"
    # every point is on the Hopf set: f(i w) = 0 at its delays
    for cu in d["curves"]:
        for p in cu["points"]:
            assert abs(f_log(1j * p["omega"], R_BOX, 0.6, 0.4, p["tau1"], p["tau2"])) < 1e-8
    # every crossing of lines that no scan of ddecont's used, and none more
    names = ("tau1", "tau2")
    for c in (0.3, 0.7, 1.4, 2.3, 3.3, 3.9, 3.95):
        assert_same_crossings(_log_line(A, B, c, *LOG_BOX),
                              polyline_crossings(d["curves"], names, "tau2", c), 5e-3)
    for c in (0.3, 0.9, 1.7, 2.7, 3.5, 3.95):
        assert_same_crossings(_log_line(B, A, c, *LOG_BOX),
                              polyline_crossings(d["curves"], names, "tau1", c), 5e-3)


def test_logistic_side_counts_and_turning_points(log_runs):
    d = log_runs[2]
    for cu in d["curves"]:
        p, q = cu["points"][len(cu["points"]) // 2], cu["points"][len(cu["points"]) // 2 + 1]
        t = np.array([q["tau1"] - p["tau1"], q["tau2"] - p["tau2"]])
        n = np.array([-t[1], t[0]]) / np.linalg.norm(t) * 1e-3
        counts = {winding_count(lambda z: f_log(z, R_BOX, 0.6, 0.4, p["tau1"] + s * n[0],
                                                p["tau2"] + s * n[1]), 0.0, 4.0, 6.0)
                  for s in (-1, 1)}
        assert counts == {p["unstable_left"], p["unstable_right"]}
    # a turning point in tau1: the line tau1 = c crosses the Hopf set twice more just past it
    A, B = R_BOX * 0.6, R_BOX * 0.4
    tps = [s for s in d["special_points"] if s["type"] == "turning-point"
           and s["parameter"] == "tau1"]
    assert tps
    for s in tps:
        near = [len([t for t, w in _log_line(B, A, s["tau1"] + e, *LOG_BOX)
                     if abs(t - s["tau2"]) < 0.2]) for e in (-1e-4, 1e-4)]
        assert sorted(near) == [0, 2]


# ------------------------------------------------------------------- Shayer & Campbell
SC = _path("shayer_campbell.toml")
SC_P = dict(beta=-1.0, a12=1.5, a21=-1.5, I1=0.5, I2=0.2, tau_s=1.0, tau1=1.0, tau2=1.0)
SC_BOX = {"tau_s": (0.05, 3.0), "tau1": (0.05, 5.0)}


def sc_equilibrium(p, guess=(0.3, 0.0)):
    def G(u):
        return [-u[0] + p["beta"] * np.tanh(u[0]) + p["a12"] * np.tanh(u[1]) + p["I1"],
                -u[1] + p["beta"] * np.tanh(u[1]) + p["a21"] * np.tanh(u[0]) + p["I2"]]
    u, info, ier, _ = fsolve(G, guess, full_output=True, xtol=1e-14)
    assert ier == 1
    return u


def sc_char(p, u):
    """(lam + 1 - beta s1 e^{-lam tau_s})(lam + 1 - beta s2 e^{-lam tau_s})
    - a12 a21 s1 s2 e^{-lam (tau1 + tau2)},  s_i = sech^2 u_i."""
    s1, s2 = 1 / np.cosh(u[0]) ** 2, 1 / np.cosh(u[1]) ** 2

    def f(lam, tau_s=p["tau_s"], tau1=p["tau1"]):
        e = np.exp(-lam * tau_s)
        return ((lam + 1 - p["beta"] * s1 * e) * (lam + 1 - p["beta"] * s2 * e)
                - p["a12"] * p["a21"] * s1 * s2 * np.exp(-lam * (tau1 + p["tau2"])))
    return f, s1, s2


@pytest.fixture(scope="module")
def sc():
    model = DDEModel.from_toml(SC)
    curve = stability_locus(model, "hopf", "tau_s", "tau1", SC_BOX["tau_s"], SC_BOX["tau1"])
    return model, curve, curve.to_dict()


def test_shayer_campbell_equilibrium_and_rightmost_roots(sc):
    model = sc[0]
    st = stability(model, 6).to_dict()
    u = sc_equilibrium(SC_P)
    assert st["equilibrium"]["u1"] == pytest.approx(u[0], abs=1e-12)
    assert st["equilibrium"]["u2"] == pytest.approx(u[1], abs=1e-12)
    f, s1, s2 = sc_char(SC_P, u)
    roots = [complex(*z) for z in st["rightmost"]]
    def mf(lam):   # the same function in mpmath, at the defaults tau_s = 1, tau1 + tau2 = 2
        e = mpmath.exp(-lam)
        return ((lam + 1 - SC_P["beta"] * s1 * e) * (lam + 1 - SC_P["beta"] * s2 * e)
                - SC_P["a12"] * SC_P["a21"] * s1 * s2 * e * e)
    for z in roots:
        assert abs(complex(mpmath.findroot(mf, z)) - z) < 1e-10
    c = min(z.real for z in roots) - 1e-3
    assert winding_count(f, c, 5.0, 80.0) == 6
    # |lam| <= 1 + |beta| + sqrt(|a12 a21| s1 s2) on Re lam >= 0
    assert st["unstable"] == winding_count(f, 0.0, 6.0, 6.0) == 2


def _sc_vertical(P, C, lo, hi, tau2):
    """Hopf crossings of a line tau_s = c: ``P(i w)`` is the product of the two self-coupled
    factors there; ``|P(i w)| = |C|``, then ``e^{-i w (tau1 + tau2)} = P(i w)/C`` gives tau1."""
    out = []
    for w in modulus_roots(lambda w: np.abs(P(1j * w)) - abs(C), 10.0):
        th = (-np.angle(P(1j * w) / C)) % (2 * np.pi)
        out += [(t, w) for t in delays_in(th, w, lo, hi, shift=tau2)]
    return out


def _sc_product(s1, s2, c):
    def P(lam):
        e = np.exp(-lam * c)
        return (lam + 1 - SC_P["beta"] * s1 * e) * (lam + 1 - SC_P["beta"] * s2 * e)
    return P


def test_shayer_campbell_every_hopf_curve_in_the_box(sc):
    d = sc[2]
    u = sc_equilibrium(SC_P)
    f, s1, s2 = sc_char(SC_P, u)
    C = SC_P["a12"] * SC_P["a21"] * s1 * s2
    assert d["status"] == "completed" and len(d["curves"]) >= 1
    for cu in d["curves"]:
        for p in cu["points"]:
            assert abs(f(1j * p["omega"], p["tau_s"], p["tau1"])) < 1e-8
            assert p["u1_eq"] == pytest.approx(u[0], abs=1e-10)   # the delays move nothing
    names = ("tau_s", "tau1")
    for c in (0.3, 0.76, 0.9, 0.97, 1.1, 1.7, 2.5, 2.95):
        exp_ = _sc_vertical(_sc_product(s1, s2, c), C, *SC_BOX["tau1"], SC_P["tau2"])
        assert_same_crossings(exp_, polyline_crossings(d["curves"], names, "tau_s", c), 1e-2)


def test_shayer_campbell_horizontal_lines_by_brute_force_counts(sc):
    """On lines tau1 = c the count of roots in Re lam > 0 (argument principle, 60 points in
    tau_s) changes exactly where the continued curves cross, by 2 each time."""
    d = sc[2]
    u = sc_equilibrium(SC_P)
    f, s1, s2 = sc_char(SC_P, u)
    bound = 1 + abs(SC_P["beta"]) + np.sqrt(abs(SC_P["a12"] * SC_P["a21"]) * s1 * s2) + 0.5
    for c in (2.3, 4.4):
        grid = np.linspace(*SC_BOX["tau_s"], 61)
        counts = [winding_count(lambda z, ts=ts: f(z, ts, c), 0.0, bound, bound, n0=800)
                  for ts in grid]
        jumps = [(grid[i], grid[i + 1]) for i in range(60) if counts[i] != counts[i + 1]]
        assert all(abs(counts[i] - counts[i + 1]) in (0, 2) for i in range(60))
        got = polyline_crossings(d["curves"], ("tau_s", "tau1"), "tau1", c)
        assert len(got) == len(jumps) >= 1
        for (a, b), (ts, w) in zip(jumps, got):
            assert a <= ts <= b


def _sc_mp(p, digits=30):
    """The equilibrium (findroot at ``digits``) and the characteristic function in mpmath."""
    mpmath.mp.dps = digits + 10
    P = {k: mpmath.mpf(repr(v)) for k, v in p.items()}   # decimal values, as in the file
    u1, u2 = mpmath.findroot(
        [lambda u1, u2: -u1 + P["beta"] * mpmath.tanh(u1) + P["a12"] * mpmath.tanh(u2) + P["I1"],
         lambda u1, u2: -u2 + P["beta"] * mpmath.tanh(u2) + P["a21"] * mpmath.tanh(u1) + P["I2"]],
        sc_equilibrium(p).tolist())
    s1, s2 = mpmath.sech(u1) ** 2, mpmath.sech(u2) ** 2

    def D(lam, ts, t1):
        e = mpmath.exp(-lam * ts)
        return ((lam + 1 - P["beta"] * s1 * e) * (lam + 1 - P["beta"] * s2 * e)
                - P["a12"] * P["a21"] * s1 * s2 * mpmath.exp(-lam * (t1 + P["tau2"])))
    return (u1, u2), D


def test_shayer_campbell_double_hopf_point_to_25_digits(sc):
    model, curve, d = sc
    pts = refine_points(model, curve, 30)
    (dh,) = [p for p in pts if p["type"] == "double-hopf"]
    (u1, u2), D = _sc_mp(SC_P)
    try:
        def eqs(ts, t1, w1, w2):
            a, b = D(1j * w1, ts, t1), D(1j * w2, ts, t1)
            return [a.real, a.imag, b.real, b.imag]
        x0 = [float(dh[k]) for k in ("tau_s", "tau1", "omega1", "omega2")]
        sol = mpmath.findroot(eqs, x0)
        for k, v in zip(("tau_s", "tau1", "omega1", "omega2"), sol):
            assert abs(mpmath.mpf(dh[k]) - v) < mpmath.mpf(10) ** -25, k
        assert abs(mpmath.mpf(dh["u1_eq"]) - u1) < mpmath.mpf(10) ** -25
    finally:
        mpmath.mp.dps = 15
    # the two curves through it are the two continued ones (their points are on them)
    (spd,) = [s for s in d["special_points"] if s["type"] == "double-hopf"]
    assert sorted(spd["curves"]) == [0, 1]


# ------------------------------------------------------------------------------- Hes1
HES = _path("hes1.toml")
HES_P = dict(alpha=1.0, beta=1.0, mu=0.03, nu=0.03, p0=100.0, n=5.0, tau1=10.0, tau2=8.5)


def hes_closed(alpha, p=HES_P):
    """Equilibrium p* (brentq on nu p / beta = alpha / (mu (1 + (p/p0)^n))), K, and the first
    Hopf point: (mu^2 + w^2)(nu^2 + w^2) = K^2, e^{-i w T} = -(i w + mu)(i w + nu)/K,
    T = tau1 + tau2 (the smallest positive)."""
    mu, nu, beta, p0, n = p["mu"], p["nu"], p["beta"], p["p0"], p["n"]
    ps = brentq(lambda x: nu * x / beta - alpha / (mu * (1 + (x / p0) ** n)), 1e-9, 1e6,
                xtol=1e-14)
    x = ps / p0
    K = alpha * beta * n * x ** (n - 1) / (p0 * (1 + x ** n) ** 2)
    w2 = (-(mu ** 2 + nu ** 2) + np.sqrt((mu ** 2 - nu ** 2) ** 2 + 4 * K ** 2)) / 2
    w = np.sqrt(w2)
    T = (-np.angle(-(1j * w + mu) * (1j * w + nu) / K)) % (2 * np.pi) / w
    return ps, K, w, T


@pytest.fixture(scope="module")
def hes():
    model = DDEModel.from_toml(HES)
    curve = stability_locus(model, "hopf", "alpha", "tau1", (0.3, 5.0), (0.5, 40.0))
    eq = equilibria(model, "alpha", (0.5, 1.5)).to_dict()
    return model, curve.to_dict(), eq


def test_hes1_equilibrium_and_stability(hes):
    st = stability(hes[0], 4).to_dict()
    ps, K, w, T = hes_closed(1.0)
    assert st["equilibrium"]["p"] == pytest.approx(ps, rel=1e-12)
    assert st["equilibrium"]["m"] == pytest.approx(HES_P["nu"] * ps / HES_P["beta"], rel=1e-12)
    # tau1 + tau2 = 18.5 > T = 18.25: just past the first Hopf point, two roots unstable
    assert T < 18.5 < T + 2 * np.pi / w
    f = lambda z: (z + 0.03) ** 2 + K * np.exp(-z * 18.5)  # noqa: E731
    assert st["unstable"] == winding_count(f, 0.0, 1.0, 1.0) == 2
    for z in st["rightmost"]:
        assert abs(f(complex(*z))) < 1e-12


def test_hes1_hopf_curve_in_alpha_tau1_is_the_closed_form(hes):
    d = hes[1]
    assert d["status"] == "completed" and len(d["curves"]) == 1   # T_1 - tau2 > 40 here
    for p in d["curves"][0]["points"]:
        ps, K, w, T = hes_closed(p["alpha"])
        assert p["tau1"] == pytest.approx(T - HES_P["tau2"], abs=1e-7)
        assert p["omega"] == pytest.approx(w, abs=1e-10)
        assert p["p_eq"] == pytest.approx(ps, rel=1e-10)
        assert (p["unstable_left"], p["unstable_right"]) in {(0, 2), (2, 0)}
    alphas = [p["alpha"] for p in d["curves"][0]["points"]]
    assert min(alphas) == pytest.approx(0.3, abs=1e-9) and max(alphas) == pytest.approx(5, abs=1e-9)


def test_hes1_equilibrium_branch_hopf_point(hes):
    eq = hes[2]
    (h,) = [s for s in eq["special_points"] if s["type"] == "hopf"]
    a_h = brentq(lambda a: hes_closed(a)[3] - 18.5, 0.5, 1.5, xtol=1e-14)
    assert h["alpha"] == pytest.approx(a_h, abs=1e-8)
    assert h["omega"] == pytest.approx(hes_closed(a_h)[2], abs=1e-10)
    assert sorted((h["unstable_before"], h["unstable_after"])) == [0, 2]


def test_shayer_campbell_folds_of_the_equilibria_in_I1():
    """With self-excitation beta = 2 the equilibria fold (multistability, Shayer & Campbell
    Sec. 3).  Independent: the equilibrium set is the graph I1(u2) with
    u1 = atanh((u2 - beta tanh u2 - I2)/a21), I1 = u1 - beta tanh u1 - a12 tanh u2; its folds
    are the critical points of I1(u2)."""
    p = dict(SC_P, beta=2.0)
    # in a process of its own, as a user runs it: without a closed-form equilibrium sympy's
    # solve runs for its whole timeout in a thread that cannot be stopped (see the report)
    out = subprocess.run([sys.executable, "-m", "ddecont", "model", "equilibria", SC, "--free",
                          "I1", "--range", "I1", "-2", "2", "--set", "beta=2", "--json",
                          "--quiet"], capture_output=True, text=True, timeout=300,
                         env=dict(os.environ, PYTHONPATH=ROOT), check=True)
    res = json.loads(out.stdout)
    b, a12, a21, I2 = p["beta"], p["a12"], p["a21"], p["I2"]

    def parts(u2):
        q = (u2 - b * np.tanh(u2) - I2) / a21
        u1 = np.arctanh(q)
        du1 = (1 - b / np.cosh(u2) ** 2) / a21 / (1 - q * q)
        return u1, u1 - b * np.tanh(u1) - a12 * np.tanh(u2), \
            du1 * (1 - b / np.cosh(u1) ** 2) - a12 / np.cosh(u2) ** 2
    U = np.linspace(-6, 6, 200001)
    q = (U - b * np.tanh(U) - I2) / a21
    U = U[np.abs(q) < 1 - 1e-12]
    folds = []
    dI = parts(U)[2]
    for i in np.nonzero((np.sign(dI[:-1]) != np.sign(dI[1:])) & (np.diff(U) < 1e-3))[0]:
        z = brentq(lambda v: parts(v)[2], U[i], U[i + 1], xtol=1e-15)
        u1, I1, _ = parts(z)
        if -2 < I1 < 2:
            folds.append((I1, u1, z))
    got = sorted((s["I1"], s["u1"], s["u2"]) for s in res["special_points"] if s["type"] == "fold")
    assert len(got) == len(folds) == 4
    for e, g in zip(sorted(folds), got):
        assert np.allclose(e, g, atol=1e-8), (e, g)
    for pt in res["points"][::7]:   # every branch point solves the equilibrium equations
        u1, I1, _ = parts(pt["u2"])
        assert pt["I1"] == pytest.approx(I1, abs=1e-8) and pt["u1"] == pytest.approx(u1, abs=1e-8)


def _simulate_logistic(r, t_end=240.0, n=80, a=0.6, b=0.4):
    """x' = r x (1 - a x(t - 1) - b x(t - 1/2)), RK4 with step 1/n (both delays on the grid;
    the half-step delayed values by the 4-point midpoint rule), history x = 1.1."""
    h, N1, N2 = 1.0 / n, n, n // 2
    steps = int(round(t_end / h))
    x = np.full(steps + N1 + 3, 1.1)
    o = N1 + 2                                # x[o + j] = x(j h)

    def F(v, d1, d2):
        return r * v * (1 - a * d1 - b * d2)

    def mid(k):                               # x((k + 1/2) h)
        return (-x[k - 1] + 9 * x[k] + 9 * x[k + 1] - x[k + 2]) / 16
    for j in range(steps):
        i = o + j
        k1 = F(x[i], x[i - N1], x[i - N2])
        m1, m2 = mid(i - N1), mid(i - N2)
        k2 = F(x[i] + 0.5 * h * k1, m1, m2)
        k3 = F(x[i] + 0.5 * h * k2, m1, m2)
        k4 = F(x[i] + h * k3, x[i + 1 - N1], x[i + 1 - N2])
        x[i + 1] = x[i] + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.arange(steps + 1) * h, x[o:]


def test_logistic_normal_form_and_orbits_against_simulation():
    nf = _cli(["model", "normal-form", LOG, "--free", "r", "--omega", "2", "--dmu", "0.01"],
              quiet=False)
    r_h, w = nf["hopf"]["r"], nf["omega"]
    assert nf["l1"] == pytest.approx(logistic_l1(r_h, 0.6, 0.4, 1.0, 0.5, w), rel=1e-8)
    # d lam / d r = -f_r / f_lam at lam = i w, by hand: f_r = -i w / r,
    # f_lam = 1 - r (a tau1 e^{-i w tau1} + b tau2 e^{-i w tau2})/(a + b)
    flam = 1 - r_h * (0.6 * np.exp(-1j * w) + 0.4 * 0.5 * np.exp(-0.5j * w))
    dl = (1j * w / r_h) / flam
    assert complex(*nf["orbit_estimate"]["lam_prime"]) == pytest.approx(dl, abs=1e-10)
    orb = _cli(["model", "orbits", LOG, "--free", "r", "--range", "r", "2", "2.6",
                "--max-steps", "10"], quiet=False)
    pts = orb["points"]
    assert orb["start"]["period"] == pytest.approx(2 * np.pi / w, rel=1e-12)
    # near onset: max - min = 4 |z|, |z|^2 = -(r - r_h) Re lam'(r_h) / (l1 w)
    for p in pts[:3]:
        pred = 4 * np.sqrt((p["r"] - r_h) * dl.real / (-nf["l1"] * w))
        assert p["amplitude"]["x"] == pytest.approx(pred, rel=0.02)
        assert p["stable"]            # supercritical: the small orbits are stable
    # far from onset: the orbit a simulation converges to (written here)
    p = pts[-1]
    assert p["amplitude"]["x"] > 1.0
    t, x = _simulate_logistic(p["r"])
    tail = t > 150
    up = np.nonzero((x[:-1] < 1) & (x[1:] >= 1) & tail[:-1])[0]
    tc = t[up] + (1 - x[up]) / (x[up + 1] - x[up]) * (t[1] - t[0])
    assert np.mean(np.diff(tc)) == pytest.approx(p["period"], rel=1e-4)
    assert np.ptp(x[tail]) == pytest.approx(p["amplitude"]["x"], rel=1e-3)


def _sc_det_parts(u1, u2, b, a12, a21):
    """det J of the equilibrium equations (J = [[-1 + b s1, a12 s2], [a21 s1, -1 + b s2]],
    s_i = sech^2 u_i) and its gradient in (u1, u2)."""
    s1, s2 = 1 / np.cosh(u1) ** 2, 1 / np.cosh(u2) ** 2
    ds1, ds2 = -2 * s1 * np.tanh(u1), -2 * s2 * np.tanh(u2)
    det = (1 - b * s1) * (1 - b * s2) - a12 * a21 * s1 * s2
    grad = np.array([-b * ds1 * (1 - b * s2) - a12 * a21 * ds1 * s2,
                     -b * ds2 * (1 - b * s1) - a12 * a21 * s1 * ds2])
    return det, grad, s1, s2


def _sc_line_folds(c, fixed, b, a12, a21, lo=-2.0, hi=2.0):
    """Folds on the line I2 = c (``fixed="I2"``) or I1 = c: along the line the equilibria are
    the graph u2 -> (u1 = atanh((u2 - b tanh u2 - c)/a21), I1 = u1 - b tanh u1 - a12 tanh u2)
    (and symmetrically), and the folds are its critical points."""
    ka, kb = (a21, a12) if fixed == "I2" else (a12, a21)

    def parts(v):
        q = (v - b * np.tanh(v) - c) / ka
        w = np.arctanh(q)
        dw = (1 - b / np.cosh(v) ** 2) / ka / (1 - q * q)
        return w - b * np.tanh(w) - kb * np.tanh(v), dw * (1 - b / np.cosh(w) ** 2) \
            - kb / np.cosh(v) ** 2
    V = np.linspace(-8, 8, 160001)
    V = V[np.abs((V - b * np.tanh(V) - c) / ka) < 1 - 1e-12]
    dI = parts(V)[1]
    out = []
    for i in np.nonzero((np.sign(dI[:-1]) != np.sign(dI[1:])) & (np.diff(V) < 1e-3))[0]:
        z = brentq(lambda v: parts(v)[1], V[i], V[i + 1], xtol=1e-15)
        if lo < parts(z)[0] < hi:
            out.append(parts(z)[0])
    return sorted(out)


def test_shayer_campbell_fold_curves_cusps_and_bogdanov_takens(sc):
    model = sc[0]
    b, a12, a21 = 2.0, SC_P["a12"], SC_P["a21"]
    d = stability_locus(model, "fold", "I1", "I2", (-2.0, 2.0), (-2.0, 2.0),
                        fixed={"beta": b}).to_dict()
    assert d["status"] == "completed"
    for cu in d["curves"]:
        for p in cu["points"]:
            u1, u2 = p["u1_eq"], p["u2_eq"]
            assert abs(_sc_det_parts(u1, u2, b, a12, a21)[0]) < 1e-9
            assert p["I1"] == pytest.approx(u1 - b * np.tanh(u1) - a12 * np.tanh(u2), abs=1e-9)
            assert p["I2"] == pytest.approx(u2 - b * np.tanh(u2) - a21 * np.tanh(u1), abs=1e-9)
    names = ("I1", "I2")
    for fixed in names:
        for c in (-1.7, -1.1, -0.95, -0.5, 0.3, 0.9, 1.5):
            got = [g[0] for g in polyline_crossings(
                [{"points": [dict(q, omega=0.0) for q in cu["points"]]} for cu in d["curves"]],
                names, fixed, c)]
            exp_ = _sc_line_folds(c, fixed, b, a12, a21)
            assert len(got) == len(exp_) and np.allclose(sorted(got), exp_, atol=5e-3), \
                (fixed, c, exp_, got)
    taus = SC_P["tau_s"], SC_P["tau1"] + SC_P["tau2"]
    kinds = {s["type"] for s in d["special_points"]}
    assert {"cusp", "bogdanov-takens"} <= kinds
    for s in d["special_points"]:
        det, grad, s1, s2 = _sc_det_parts(s["u1_eq"], s["u2_eq"], b, a12, a21)
        assert abs(det) < 1e-10
        if s["type"] == "cusp":       # the kernel of J is tangent to det J = 0
            v = np.array([a12 * s2, 1 - b * s1])   # J v = 0 (first row)
            assert abs(grad @ v) / np.linalg.norm(grad) / np.linalg.norm(v) < 1e-7
        if s["type"] == "bogdanov-takens":   # D(0) = 0 and D'(0) = 0, D as in sc_char
            d1 = ((1 + b * s1 * taus[0]) * (1 - b * s2) + (1 - b * s1) * (1 + b * s2 * taus[0])
                  + a12 * a21 * s1 * s2 * taus[1])
            assert abs(d1) < 1e-9


def test_logistic_turning_points_to_25_digits():
    """``ddecont points``: a turning point of a Hopf curve in tau_j is where the line
    tau_j = c touches the curve, a double root in omega of that line's modulus equation
    g(w) = w^2 + A_j^2 - 2 w A_j sin(w c) - A_k^2 (mpmath, 30 digits)."""
    d = _cli(["points", "--model", LOG, "--set", f"r={R_BOX}", "--free", "tau1", "tau2",
              "--range", "tau1", *map(str, LOG_BOX), "--range", "tau2", *map(str, LOG_BOX)])
    pts = d["points"]
    assert len(pts) == 3 and all(p["type"] == "turning-point" for p in pts)
    mpmath.mp.dps = 40
    try:
        A, B = mpmath.mpf(R_BOX) * mpmath.mpf("0.6"), mpmath.mpf(R_BOX) * mpmath.mpf("0.4")
        tol = mpmath.mpf(10) ** -25
        for p in pts:
            w, t1, t2 = (mpmath.mpf(p[k]) for k in ("omega", "tau1", "tau2"))
            f = 1j * w + A * mpmath.exp(-1j * w * t1) + B * mpmath.exp(-1j * w * t2)
            assert abs(f) < tol
            # dg/dw on the line through the point, for each delay held fixed
            dg = [2 * w - 2 * Aj * mpmath.sin(w * c) - 2 * w * Aj * c * mpmath.cos(w * c)
                  for Aj, c in ((B, t2), (A, t1))]
            assert min(abs(x) for x in dg) < tol
    finally:
        mpmath.mp.dps = 15


def test_delay_terms_with_a_parameter_denominator():
    """sympy's expand turns c e^{-lam d}/(a + b) into c/(a e^{lam d} + b e^{lam d}); the
    decomposition still reads the delay d and the coefficient c/(a + b) (it raised
    PolynomialError in the modulus bound: ``model stability`` and ``curve hopf`` of
    logistic_two_delays.toml failed with an internal error)."""
    import sympy as sp

    from ddecont.characteristic import exp_decomposition
    lam, r, a, b, t1, t2 = sp.symbols("lam r a b tau1 tau2")
    f = lam + r * a * sp.exp(-lam * t1) / (a + b) + r * b * sp.exp(-lam * t2) / (a + b)
    terms = exp_decomposition(f, lam)
    assert set(terms) == {0, t1, t2}
    assert sp.simplify(terms[0] - lam) == 0
    assert sp.simplify(terms[t1] - r * a / (a + b)) == 0
    assert sp.simplify(terms[t2] - r * b / (a + b)) == 0
    with pytest.raises(ValueError, match="denominator"):
        exp_decomposition(lam + 1 / (lam + sp.exp(-lam * t1)), lam)

"""A user's own models, run through the whole CLI workflow, every number checked by another method.

Three model files in ``examples/models/`` that the other examples do not cover:

* ``nicholson.toml``: Nicholson's blowflies ``x' = -d x + p x(t - tau) exp(-x(t - tau)/x0)``;
  the file gives no equilibrium (only a guess), one delay, Hopf curves in ``(p, tau)``;
* ``inertial_neuron.toml``: an inertial neuron ``x'' + c x' + x = a tanh(x(t - tau1)) +
  b tanh(x(t - tau2)) + J``, two delays, an equilibrium with no closed form, folds with a cusp
  and Bogdanov-Takens points, Hopf curves in the plane of the two delays;
* ``ivlev_predator_prey.toml``: predator-prey with Ivlev's response and three delays, a
  two-dimensional transcendental equilibrium.

The independent values are computed here, never from ddecont: equilibria by closed forms and
``scipy.optimize.brentq``; characteristic roots by Lambert W (one delay) or by a dense
Chebyshev collocation of the infinitesimal generator written here, polished by
``mpmath.findroot`` on ``det Delta`` (``Delta`` built from sympy derivatives of the right-hand
sides typed in again here); unstable counts by the argument principle; Hopf points by the
closed-form crossing conditions (one delay: ``|P(i w)| = |Q(i w)|``; a delay that enters one
entry of ``Delta`` only makes ``det Delta`` affine in its exponential, so the same modulus
condition holds on every line); folds, the cusp and Bogdanov-Takens points by an explicit
parametrisation; the first Lyapunov coefficient by the DDE normal-form formula (Janssens 2010)
written here and checked on Wright's equation against Chow & Mallet-Paret's amplitude
``40 (alpha - pi/2)/(3 pi - 2)``; periodic orbits against a fixed-step RK4 simulation.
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

from _dde_rk4 import integrate
from ddecont.cli import main

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "examples", "models")
NICHOLSON = os.path.join(MODELS, "nicholson.toml")
NEURON = os.path.join(MODELS, "inertial_neuron.toml")
IVLEV = os.path.join(MODELS, "ivlev_predator_prey.toml")


def _run(args):
    out, err = StringIO(), StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(args + ["--json"])
    return rc, out.getvalue(), err.getvalue()


def _cli(args):
    rc, out, err = _run(args)
    assert rc == 0, err
    return json.loads(out)


# ============================================================================ independent tools
class HandModel:
    """``x' = f(x(t), x(t - tau_1), ...)`` typed in again with sympy, at one parameter point.

    ``exprs`` are sympy expressions in ``slots[k][i]`` (variable ``i`` at delay ``tau_k``,
    ``tau_0 = 0``) with the parameters already substituted; ``zstar`` the equilibrium.
    """

    def __init__(self, exprs, slots, taus, zstar):
        self.n, self.taus = len(exprs), np.array([0.0] + list(taus))
        flat = [s for slot in slots for s in slot]
        at = dict(zip(flat, [float(v) for _ in slots for v in zstar]))
        N = len(flat)
        self.residual = np.array([float(e.subs(at)) for e in exprs])
        jac = np.array([[float(sp.diff(e, s).subs(at)) for s in flat] for e in exprs])
        self.A = [jac[:, k * self.n:(k + 1) * self.n] for k in range(len(slots))]
        self.H = np.zeros((self.n, N, N))
        self.T = np.zeros((self.n, N, N, N))
        for i, e in enumerate(exprs):
            for a in range(N):
                ea = sp.diff(e, flat[a])
                for b in range(N):
                    eab = sp.diff(ea, flat[b])
                    if eab == 0:
                        continue
                    self.H[i, a, b] = float(eab.subs(at))
                    for c in range(N):
                        self.T[i, a, b, c] = float(sp.diff(eab, flat[c]).subs(at))

    def delta(self, lam):
        return lam * np.eye(self.n) - sum(A * np.exp(-lam * t) for A, t in zip(self.A, self.taus))

    def ddelta(self, lam):
        return np.eye(self.n) + sum(t * A * np.exp(-lam * t) for A, t in zip(self.A, self.taus))

    def det(self, lam):
        """det Delta(lam), vectorised over an array of ``lam``."""
        lam = np.asarray(lam, complex)
        D = lam[..., None, None] * np.eye(self.n) - sum(
            A * np.exp(-lam * t)[..., None, None] for A, t in zip(self.A, self.taus))
        return np.linalg.det(D)

    def with_taus(self, taus):
        """The same linearisation with other delays (the equilibrium does not depend on them)."""
        other = object.__new__(HandModel)
        other.__dict__.update(self.__dict__)
        other.taus = np.array([0.0] + list(taus))
        return other

    def det_mp(self, lam):
        M = mpmath.matrix(self.n, self.n)
        for i in range(self.n):
            for j in range(self.n):
                M[i, j] = (lam if i == j else 0) - sum(
                    A[i, j] * mpmath.exp(-lam * t) for A, t in zip(self.A, self.taus))
        return mpmath.det(M)

    # --- roots
    def collocation_roots(self, N=60):
        """Eigenvalues of a Chebyshev collocation of the infinitesimal generator on
        ``[-tau_max, 0]`` (Breda, Maset & Vermiglio), each polished by Newton on det Delta."""
        n, tmax = self.n, self.taus.max()
        j = np.arange(N + 1)
        x = np.cos(np.pi * j / N)
        theta = tmax * (x - 1) / 2
        cw = np.where((j == 0) | (j == N), 2.0, 1.0) * (-1.0) ** j
        D = np.outer(cw, 1 / cw) / (x[:, None] - x[None, :] + np.eye(N + 1))
        D -= np.diag(D.sum(axis=1))
        D *= 2 / tmax
        bw = (-1.0) ** j * np.where((j == 0) | (j == N), 0.5, 1.0)

        def lagrange(th):
            d = th - theta
            if np.any(np.abs(d) < 1e-14):
                return (np.abs(d) < 1e-14).astype(float)
            v = bw / d
            return v / v.sum()

        M = np.zeros((n * (N + 1), n * (N + 1)))
        for A, t in zip(self.A, self.taus):
            M[:n] += np.kron(lagrange(-t)[None, :], A)
        M[n:] = np.kron(D[1:], np.eye(n))
        ev = np.linalg.eigvals(M)
        ev = ev[np.abs(ev) < 0.3 * N / tmax]
        out = []
        for z in ev[np.argsort(-ev.real)][:12]:
            r = complex(mpmath.findroot(self.det_mp, mpmath.mpc(z)))
            if not any(abs(r - o) < 1e-8 for o in out):
                out.append(r)
        return sorted(out, key=lambda z: (-z.real, -z.imag))

    def count_unstable(self):
        """Roots with Re lam > 0 (argument principle on [0, R] x [-R, R], R bounds them)."""
        R = sum(np.linalg.norm(A, 2) for A in self.A) + 1.0
        return winding_count(self.det, 0.0, R, R)

    # --- first Lyapunov coefficient
    def _B(self, U, V):
        return np.einsum("iab,a,b->i", self.H, U, V)

    def _C(self, U, V, W):
        return np.einsum("iabc,a,b,c->i", self.T, U, V, W)

    def _samples(self, vec, lam):
        return np.concatenate([vec * np.exp(-lam * t) for t in self.taus])

    def l1(self, omega):
        """Janssens' formula in DDE-BIFTOOL's normalisation (|q| = 1, p Delta' q = 1):
        c1 = p [C(phi, phi, phibar) + B(phibar, h20) + 2 B(phi, h11)] / 2, l1 = Re c1/omega,
        h20 = e^{2 i w theta} Delta(2 i w)^-1 B(phi, phi), h11 = Delta(0)^-1 B(phi, phibar)."""
        iw = 1j * omega
        Dm = self.delta(iw)
        u, s, vh = np.linalg.svd(Dm)
        assert s[-1] < 1e-8 * max(1.0, s[0]), s
        q = vh[-1].conj()
        p = u[:, -1].conj()
        p = p / (p @ self.ddelta(iw) @ q)
        phi = self._samples(q, iw)
        phib = phi.conj()
        h20 = self._samples(np.linalg.solve(self.delta(2 * iw), self._B(phi, phi)), 2 * iw)
        h11 = self._samples(np.linalg.solve(self.delta(0.0), self._B(phi, phib)), 0.0)
        c1 = 0.5 * p @ (self._C(phi, phi, phib) + self._B(phib, h20) + 2 * self._B(phi, h11))
        return float(c1.real / omega)


def winding_count(f, re_lo, re_hi, im_hi, n0=4000):
    """Zeros of the vectorised ``f`` in ``re_lo < Re < re_hi``, ``|Im| < im_hi`` by the argument principle
    (each edge sampled until consecutive phase steps stay below 0.3 rad)."""
    corners = [complex(re_lo, -im_hi), complex(re_hi, -im_hi), complex(re_hi, im_hi),
               complex(re_lo, im_hi), complex(re_lo, -im_hi)]
    total = 0.0
    for z0, z1 in zip(corners[:-1], corners[1:]):
        n = n0
        while True:
            v = f(z0 + (z1 - z0) * np.linspace(0.0, 1.0, n))
            assert np.all(np.abs(v) > 1e-12)
            dphi = np.angle(v[1:] / v[:-1])
            if np.max(np.abs(dphi)) < 0.3:
                break
            n *= 4
        total += dphi.sum()
    k = total / (2 * np.pi)
    assert abs(k - round(k)) < 1e-6
    return int(round(k))


def rk4_multi(f, x0, taus, h, t_end):
    """Fixed-step RK4 for ``x' = f(x, [x(t - tau_k)])`` with every ``tau_k`` a multiple of
    ``h`` and the constant history ``x0``; midpoint delayed values by the 4-point formula."""
    lags = [int(round(t / h)) for t in taus]
    assert all(abs(L * h - t) < 1e-12 for L, t in zip(lags, taus)) and min(lags) >= 2
    off, steps = max(lags) + 2, int(round(t_end / h))
    buf = np.empty((off + steps + 1, len(x0)))
    buf[: off + 1] = x0
    for j in range(steps):
        i = off + j
        d0 = [buf[i - L] for L in lags]
        d1 = [buf[i - L + 1] for L in lags]
        dm = [(-buf[i - L - 1] + 9 * buf[i - L] + 9 * buf[i - L + 1] - buf[i - L + 2]) / 16
              for L in lags]
        x = buf[i]
        k1 = f(x, d0)
        k2 = f(x + 0.5 * h * k1, dm)
        k3 = f(x + 0.5 * h * k2, dm)
        k4 = f(x + h * k3, d1)
        buf[i + 1] = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return h * np.arange(steps + 1), buf[off:]


def assert_same_roots(got, ref, tol):
    """Every root in ``got`` is within ``tol`` of a distinct one of ``ref`` (same length)."""
    ref = list(ref)
    assert len(got) == len(ref)
    for z in got:
        i = int(np.argmin([abs(z - r) for r in ref]))
        assert abs(z - ref[i]) < tol, (z, ref[i])
        ref.pop(i)


def period_and_range(t, x):
    """Mean period (upward crossings of the mean, linear interpolation) and max - min."""
    c = x.mean()
    s = np.where((x[:-1] < c) & (x[1:] >= c))[0]
    tc = t[s] + (c - x[s]) / (x[s + 1] - x[s]) * (t[s + 1] - t[s])
    return float(np.diff(tc).mean()), float(x.max() - x.min())


def test_l1_formula_on_wright_equation():
    """The helper's l1 on y' = -alpha y(t-1)(1 + y(t)) at alpha = pi/2 equals the value implied by
    Chow & Mallet-Paret's amplitude^2 = 40 (alpha - pi/2)/(3 pi - 2): with |q| = 1 the
    peak-to-peak amplitude is 4 sqrt(-Re lam' mu / Re c1), Re lam' = (pi/2)/(1 + pi^2/4),
    so l1 = -(3 pi - 2)/(10 (1 + pi^2/4))."""
    y0, y1 = sp.symbols("y0 y1")
    hm = HandModel([-sp.pi / 2 * y1 * (1 + y0)], [[y0], [y1]], [1.0], [0.0])
    ref = -(3 * np.pi - 2) / (10 * (1 + np.pi ** 2 / 4))
    assert hm.l1(np.pi / 2) == pytest.approx(ref, rel=1e-12)


# ============================================================================ Nicholson
ND, NX0 = 0.175, 1.0


def nich_c(p, d=ND):
    return d * (1 - np.log(p / d))


def nich_roots(p, tau, d=ND, kmax=8):
    """Every root of lam + d = c e^{-lam tau} with |branch| <= kmax (Lambert W)."""
    c = nich_c(p, d)
    z = [complex(lambertw(c * tau * np.exp(d * tau), k)) / tau - d for k in range(-kmax, kmax + 1)]
    return sorted(z, key=lambda w: (-w.real, -w.imag))


def nich_hopf_tau(p, k, d=ND):
    """The k-th Hopf delay of the positive equilibrium (c < -d) and its frequency."""
    c = nich_c(p, d)
    w = np.sqrt(c * c - d * d)
    return (np.arccos(d / c) + 2 * np.pi * k) / w, w


def nich_hand(p, tau, x):
    X0, X1 = sp.symbols("X0 X1")
    f = -ND * X0 + p * X1 * sp.exp(-X1 / NX0)
    return HandModel([f], [[X0], [X1]], [tau], [x])


@pytest.mark.parametrize("tau", [15.0, 3.0])
def test_nicholson_stability_against_lambert_w(tau):
    d = _cli(["model", "stability", NICHOLSON, "--set", f"tau={tau}", "--n-roots", "4"])
    xs = NX0 * np.log(8.0 / ND)                        # the positive equilibrium, closed form
    assert d["equilibrium"]["x"] == pytest.approx(xs, rel=1e-12)
    ref = nich_roots(8.0, tau)
    assert d["unstable"] == sum(z.real > 0 for z in ref)
    assert_same_roots([complex(*z) for z in d["rightmost"]], ref[:4], 1e-9)


def test_nicholson_equilibria_in_p_hopf_points_closed_form():
    """Both branches (x = 0 and x0 ln(p/d)) over p at tau = 5; every Hopf point on them."""
    tau = 5.0
    d = _cli(["model", "equilibria", NICHOLSON, "--free", "p", "--range", "p", "0.5", "20",
              "--set", f"tau={tau}", "--quiet"])
    for pt in d["points"]:
        assert pt["x"] == pytest.approx(0.0, abs=1e-9) or pt["x"] == pytest.approx(
            NX0 * np.log(pt["p"] / ND), rel=1e-9)
    hopf = [s for s in d["special_points"] if s["type"] == "hopf"]
    # x = 0: i w + d = p e^{-i w tau}: w = sqrt(p^2 - d^2), w tau = 2 pi k - atan2(w, d)
    def g0(p, k):
        w = np.sqrt(p * p - ND * ND)
        return w * tau + np.arctan2(w, ND) - 2 * np.pi * k
    ref0 = [brentq(g0, ND + 1e-12, 1e3, args=(k,)) for k in range(1, 40)]
    ref0 = [p for p in ref0 if 0.5 < p < 20]
    # x* = x0 ln(p/d): tau_k(p) = tau
    ps = np.linspace(ND * np.e ** 2 * (1 + 1e-9), 20, 4000)
    ref1 = []
    for k in range(4):
        g = np.array([nich_hopf_tau(p, k)[0] - tau for p in ps])
        ref1 += [brentq(lambda p: nich_hopf_tau(p, k)[0] - tau, ps[i], ps[i + 1])
                 for i in np.where(np.sign(g[:-1]) != np.sign(g[1:]))[0]]
    got0 = sorted(s["p"] for s in hopf if abs(s["x"]) < 1e-9)
    got1 = sorted(s["p"] for s in hopf if abs(s["x"]) > 1e-9)
    assert np.allclose(got0, ref0, rtol=1e-8) and np.allclose(got1, sorted(ref1), rtol=1e-8)
    for s in hopf:
        w = np.sqrt(s["p"] ** 2 - ND ** 2) if abs(s["x"]) < 1e-9 else nich_hopf_tau(s["p"], 0)[1]
        assert s["omega"] == pytest.approx(w, rel=1e-8)
        assert s["l1"] == pytest.approx(nich_hand(s["p"], tau, s["x"]).l1(w), rel=1e-6)


def test_nicholson_hopf_curves_in_p_tau_box():
    """Every point of every Hopf curve lies on tau_k(p) with the closed-form omega; the box
    [2, 20] x [0.5, 20] holds k = 0 (whole p range) and k = 1 (leaves through tau = 20)."""
    d = _cli(["curve", "hopf", "--model", NICHOLSON, "--free", "p", "tau", "--range", "p", "2", "20",
              "--range", "tau", "0.5", "20", "--quiet"])
    assert d["status"] == "completed"
    ks = []
    for c in d["curves"]:
        kk = set()
        for pt in c["points"]:
            w = nich_hopf_tau(pt["p"], 0)[1]
            k = int(round((pt["tau"] - nich_hopf_tau(pt["p"], 0)[0]) * w / (2 * np.pi)))
            assert pt["tau"] == pytest.approx(nich_hopf_tau(pt["p"], k)[0], rel=1e-8)
            assert pt["omega"] == pytest.approx(w, rel=1e-8)
            kk.add(k)
        assert len(kk) == 1
        ks.append(kk.pop())
        ps = [pt["p"] for pt in c["points"]]
        lo = 2.0 if ks[-1] == 0 else brentq(lambda p: nich_hopf_tau(p, 1)[0] - 20, 2, 20)
        assert min(ps) == pytest.approx(lo, abs=1e-6) and max(ps) == pytest.approx(20, abs=1e-6)
        for pt in c["points"][:: max(1, len(c["points"]) // 3)]:
            hm = nich_hand(pt["p"], pt["tau"], NX0 * np.log(pt["p"] / ND))
            assert pt["l1"] == pytest.approx(hm.l1(pt["omega"]), rel=1e-6)
    assert sorted(ks) == [0, 1]


def test_nicholson_normal_form_and_orbits_against_rk4():
    tauH, w = nich_hopf_tau(8.0, 0)
    xs = NX0 * np.log(8.0 / ND)
    nf = _cli(["model", "normal-form", NICHOLSON, "--free", "tau", "--omega", "0.4",
               "--set", "p=8", "--set", "tau=4"])
    assert nf["omega"] == pytest.approx(w, rel=1e-10)
    assert nf["l1"] == pytest.approx(nich_hand(8.0, tauH, xs).l1(w), rel=1e-8)
    assert nf["criticality"] == "supercritical"
    orb = _cli(["model", "orbits", NICHOLSON, "--free", "tau", "--range", "tau", "3", "6",
                "--set", "p=8", "--max-steps", "15"])
    assert orb["hopf_points"][0]["value"] == pytest.approx(tauH, rel=1e-9)
    first, last = orb["points"][0], orb["points"][-1]
    assert first["period"] == pytest.approx(2 * np.pi / w, rel=1e-3)
    # the last orbit (amplitude ~ 1.5) against RK4 from a nearby constant history
    t, X = integrate(lambda x, z: -ND * x + 8.0 * z * np.exp(-z / NX0),
                     lambda th: np.array([[xs + 0.3]]), last["tau"], 2500, n_per_delay=60)
    m = t > 1500
    T, A = period_and_range(t[m], X[m, 0, 0])
    assert last["period"] == pytest.approx(T, rel=1e-5)
    assert last["amplitude"]["x"] == pytest.approx(A, rel=1e-4)
    assert last["stable"]
    # the leading non-trivial multiplier: successive maxima approach the orbit's by that factor
    x = X[:, 0, 0]
    i = np.where((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    M = x[i] - (x[i - 1] - x[i + 1]) ** 2 / (8 * (x[i - 1] - 2 * x[i] + x[i + 1]))
    ratio = np.median(((M[1:] - M[-1]) / (M[:-1] - M[-1]))[30:45])
    mu = last["multipliers"][0]
    assert mu[1] == 0 and mu[0] == pytest.approx(ratio, abs=3e-3)


def test_nicholson_simulate_decay_rate():
    d = _cli(["simulate", "--model", NICHOLSON, "--set", "tau=3", "--t-end", "100"])
    z = nich_roots(8.0, 3.0)[0]
    assert d["growth_rate"] == pytest.approx(z.real, abs=1e-5)
    assert d["frequency"] == pytest.approx(abs(z.imag), abs=1e-5)


def test_nicholson_stability_where_the_delayed_coefficient_nearly_vanishes():
    rc, out, err = _run(["model", "stability", NICHOLSON, "--set", "p=0.47569932", "--set", "tau=5",
                         "--n-roots", "3"])
    if rc == 0:
        assert_same_roots([complex(*z) for z in json.loads(out)["rightmost"]],
                          nich_roots(0.47569932, 5.0)[:3], 1e-8)
    else:
        assert rc == 1 or "--n-roots" in err, err


def test_nicholson_transcritical_point_on_both_branches():
    d = _cli(["model", "equilibria", NICHOLSON, "--free", "p", "--range", "p", "0.05", "1",
              "--set", "tau=5", "--quiet"])
    zero = [s for s in d["special_points"] if s["type"] == "fold"]
    assert len(zero) == 2
    for s in zero:                                     # lam = 0: c = d, i.e. p = d, x = 0
        assert s["p"] == pytest.approx(ND, rel=1e-10) and abs(s["x"]) < 1e-10


def test_nicholson_normal_form_rough_guess():
    rc, out, err = _run(["model", "normal-form", NICHOLSON, "--free", "tau", "--omega", "0.45",
                         "--set", "p=8"])
    if rc == 0:
        tau = json.loads(out)["hopf"]["tau"]
        assert any(abs(tau - nich_hopf_tau(8.0, k)[0]) < 1e-8 for k in range(3))
    else:
        assert rc == 2 and "got -" not in err and ("--set" in err or "converge" in err), err


# ============================================================================ inertial neuron
NEURON_DEFAULTS = dict(c=0.5, a=0.4, b=-1.2, J=0.3, tau1=0.5, tau2=3.0)


def neuron_eq(a, b, J):
    """x* = (a + b) tanh(x*) + J, unique for a + b < 1."""
    return brentq(lambda x: (a + b) * np.tanh(x) + J - x, -10, 10)


def neuron_hand(c, a, b, J, tau1, tau2, x=None):
    x = neuron_eq(a, b, J) if x is None else x
    X0, V0, X1, V1, X2, V2 = sp.symbols("X0 V0 X1 V1 X2 V2")
    f = [V0, -c * V0 - X0 + a * sp.tanh(X1) + b * sp.tanh(X2) + J]
    return HandModel(f, [[X0, V0], [X1, V1], [X2, V2]], [tau1, tau2], [x, 0.0])


def neuron_crossings(fixed, other_coef, free_coef, s, c, lo=0.05, hi=4.0):
    """Hopf crossings on a line where the delay with coefficient ``other_coef`` is ``fixed``:
    f(i w) = P(w) - free_coef s e^{-i w tau} with P = 1 - w^2 + i c w - other_coef s e^{-i w fixed},
    so |P| = |free_coef s| and tau = -arg(P / (free_coef s)) / w (mod 2 pi / w)."""
    P = lambda w: 1 - w * w + 1j * c * w - other_coef * s * np.exp(-1j * w * fixed)
    g = lambda w: abs(P(w)) - abs(free_coef * s)
    ws = np.linspace(1e-6, 6, 30001)
    gv = g(ws)
    out = []
    for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]:
        w = brentq(g, ws[i], ws[i + 1], xtol=1e-15)
        base = (-np.angle(P(w) / (free_coef * s))) % (2 * np.pi) / w
        out += [(base + 2 * np.pi * k / w, w) for k in range(20) if lo <= base + 2 * np.pi * k / w <= hi]
    return sorted(out)


def polyline_crossings(points, key, value, other):
    """Where the polyline of curve points crosses ``key = value`` (linear interpolation)."""
    out = []
    for p, q in zip(points[:-1], points[1:]):
        if (p[key] - value) * (q[key] - value) < 0:
            t = (value - p[key]) / (q[key] - p[key])
            out.append((p[other] + t * (q[other] - p[other]), p["omega"] + t * (q["omega"] - p["omega"])))
    return out


def test_neuron_stability_against_collocation():
    d = _cli(["model", "stability", NEURON, "--n-roots", "4"])
    x = neuron_eq(0.4, -1.2, 0.3)
    assert d["equilibrium"]["x"] == pytest.approx(x, rel=1e-10) and d["equilibrium"]["v"] == 0
    hm = neuron_hand(**NEURON_DEFAULTS)
    assert d["unstable"] == hm.count_unstable() == 2
    assert_same_roots([complex(*z) for z in d["rightmost"]], hm.collocation_roots()[:4], 1e-9)


def test_neuron_hopf_curves_in_the_delay_plane():
    """Every point is a crossing (modulus and phase conditions); every closed-form crossing of
    sixteen lines tau1 = const and tau2 = const through the box is on a curve, and no other."""
    d = _cli(["curve", "hopf", "--model", NEURON, "--free", "tau1", "tau2", "--range", "tau1", "0.05", "4",
              "--range", "tau2", "0.05", "4", "--quiet"])
    assert d["status"] == "completed"
    c, a, b = 0.5, 0.4, -1.2
    s = 1 / np.cosh(neuron_eq(a, b, 0.3)) ** 2
    for curve in d["curves"]:
        for pt in curve["points"]:
            w, t1, t2 = pt["omega"], pt["tau1"], pt["tau2"]
            P = 1 - w * w + 1j * c * w - b * s * np.exp(-1j * w * t2)
            assert abs(P - a * s * np.exp(-1j * w * t1)) < 1e-9
    n_lines = 0
    for key, other, oc, fc in (("tau2", "tau1", b, a), ("tau1", "tau2", a, b)):
        for v in np.linspace(0.1, 3.9, 8):
            ref = neuron_crossings(v, oc, fc, s, c)
            got = sorted(x for curve in d["curves"]
                         for x in polyline_crossings(curve["points"], key, v, other))
            assert len(got) == len(ref), (key, v, got, ref)
            for (g, gw), (r, rw) in zip(got, ref):
                assert g == pytest.approx(r, abs=5e-3) and gw == pytest.approx(rw, abs=5e-3)
            n_lines += bool(ref)
    assert n_lines >= 6                                 # the lines do meet the curves
    hm_pts = d["curves"][0]["points"][::40]
    for pt in hm_pts:
        hm = neuron_hand(c, a, b, 0.3, pt["tau1"], pt["tau2"])
        assert pt["l1"] == pytest.approx(hm.l1(pt["omega"]), rel=1e-6)


def _neuron_bt(c=0.5, b=-1.0, tau1=0.5, tau2=3.0, dps=30):
    """Bogdanov-Takens: s (a + b) = 1 and c + s (a tau1 + b tau2) = 0, so
    a = -b (c + tau2)/(c + tau1), cosh^2 u = a + b, J = u - sinh u cosh u (two signs of u)."""
    mpmath.mp.dps = dps
    a = -mpmath.mpf(b) * (c + mpmath.mpf(tau2)) / (c + mpmath.mpf(tau1))
    u = mpmath.acosh(mpmath.sqrt(a + b))
    J = u - mpmath.sinh(u) * mpmath.cosh(u)
    return a, [(J, u), (-J, -u)]


def test_neuron_fold_curve_cusp_and_bogdanov_takens():
    args = ["--model", NEURON, "--set", "b=-1", "--free", "J", "a", "--range", "J", "-1.5", "1.5",
            "--range", "a", "0", "5"]
    d = _cli(["curve", "fold"] + args + ["--quiet"])
    assert d["status"] == "completed" and len(d["curves"]) == 1
    pts = d["curves"][0]["points"]
    for pt in pts:                                      # a = cosh^2 u - b, J = u - sinh u cosh u
        u = pt["x_eq"]
        assert pt["a"] == pytest.approx(np.cosh(u) ** 2 + 1, rel=1e-9)
        assert pt["J"] == pytest.approx(u - np.sinh(u) * np.cosh(u), abs=1e-9)
    ue = brentq(lambda u: u - np.sinh(u) * np.cosh(u) + 1.5, 0, 3)  # leaves through J = -1.5
    ends = sorted([(pts[0]["J"], pts[0]["a"]), (pts[-1]["J"], pts[-1]["a"])])
    assert np.allclose(ends, [(-1.5, np.cosh(ue) ** 2 + 1), (1.5, np.cosh(ue) ** 2 + 1)], atol=1e-8)
    a_bt, bts = _neuron_bt()
    sps = {s["type"]: [] for s in d["special_points"]}
    for s in d["special_points"]:
        sps[s["type"]].append(s)
    assert sorted(sps) == ["bogdanov-takens", "cusp"]
    assert np.allclose(sorted((s["J"], s["a"]) for s in sps["bogdanov-takens"]),
                       sorted((float(J), float(a_bt)) for J, _ in bts), atol=1e-9, rtol=0)
    assert np.allclose([(s["J"], s["a"]) for s in sps["cusp"]], [(0.0, 2.0)], atol=1e-9, rtol=0)
    r = _cli(["points", "--kind", "fold", "--digits", "25"] + args + ["--quiet"])
    got = sorted((p for p in r["points"] if p["type"] == "bogdanov-takens"), key=lambda p: mpmath.mpf(p["J"]))
    mpmath.mp.dps = 30
    for p, (J, u) in zip(got, sorted(bts, key=lambda x: x[0])):
        assert p["converged"]
        assert abs(mpmath.mpf(p["J"]) - J) < 1e-22 and abs(mpmath.mpf(p["a"]) - a_bt) < 1e-22
        assert abs(mpmath.mpf(p["x_eq"]) - u) < 1e-22


def _neuron_hopf_at(u, w0, c=0.5, b=-1.0, tau1=0.5, tau2=3.0):
    """The Hopf point with equilibrium u (s = sech^2 u) near frequency w0: a s e^{-i w tau1} =
    R(w) = 1 - w^2 + i c w - b s e^{-i w tau2}, so Im(R e^{i w tau1}) = 0, a = Re(R e^{i w tau1})/s."""
    s = 1 / np.cosh(u) ** 2
    g = lambda w: ((1 - w * w + 1j * c * w - b * s * np.exp(-1j * w * tau2)) * np.exp(1j * w * tau1)).imag
    ws = np.linspace(max(1e-6, w0 - 0.3), w0 + 0.3, 601)
    gv = g(ws)
    i = [i for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]]
    i = min(i, key=lambda i: abs(ws[i] - w0))
    w = brentq(g, ws[i], ws[i + 1], xtol=1e-15)
    a = ((1 - w * w + 1j * c * w - b * s * np.exp(-1j * w * tau2)) * np.exp(1j * w * tau1)).real / s
    return a, u - (a + b) * np.tanh(u), w


def test_neuron_hopf_curves_from_bogdanov_takens_with_generalized_hopf():
    d = _cli(["curve", "hopf", "--model", NEURON, "--set", "b=-1", "--free", "J", "a",
              "--range", "J", "-1.5", "1.5", "--range", "a", "0", "5", "--quiet"])
    a_bt, bts = _neuron_bt()
    bt_set = sorted((float(J), float(a_bt)) for J, _ in bts)
    got_bt = sorted((s["J"], s["a"]) for s in d["special_points"] if s["type"] == "bogdanov-takens")
    assert np.allclose(got_bt, bt_set, atol=1e-8, rtol=0)
    gh = [s for s in d["special_points"] if s["type"] == "generalized-hopf"]
    assert len(gh) == 2
    for curve in d["curves"]:
        for pt in curve["points"][5:-5:30]:
            a, J, w = _neuron_hopf_at(pt["x_eq"], pt["omega"])
            assert (pt["a"], pt["J"], pt["omega"]) == pytest.approx((a, J, w), abs=1e-8)
            hm = neuron_hand(0.5, pt["a"], -1.0, pt["J"], 0.5, 3.0, x=pt["x_eq"])
            assert pt["l1"] == pytest.approx(hm.l1(pt["omega"]), rel=1e-6, abs=1e-9)
    for s in gh:                                        # l1 = 0 located independently
        pts = d["curves"][s["curve"]]["points"]
        i, j = s["between"]
        ends = sorted([(pts[i]["x_eq"], pts[i]["omega"]), (pts[j]["x_eq"], pts[j]["omega"])])
        w_of = lambda u: np.interp(u, [e[0] for e in ends], [e[1] for e in ends])

        def l1_of(u):
            a, J, w = _neuron_hopf_at(u, w_of(u))
            return neuron_hand(0.5, a, -1.0, J, 0.5, 3.0, x=u).l1(w)

        u = brentq(l1_of, pts[i]["x_eq"], pts[j]["x_eq"], xtol=1e-13)
        a, J, w = _neuron_hopf_at(u, w_of(u))
        assert (s["J"], s["a"], s["omega"]) == pytest.approx((J, a, w), abs=1e-7)


def test_neuron_s_shaped_branch_folds_and_subcritical_hopf():
    """a = 3, b = -1: folds where cosh^2 x* = a + b = 2 (J = +-(sinh u cosh u - u)); the Hopf
    points solve a(u) = 3 on the Hopf parametrisation; unstable counts by the argument principle."""
    d = _cli(["model", "equilibria", NEURON, "--free", "J", "--range", "J", "-1.5", "1.5",
              "--set", "b=-1", "--set", "a=3", "--quiet"])
    for pt in d["points"]:
        assert pt["J"] == pytest.approx(pt["x"] - 2 * np.tanh(pt["x"]), abs=1e-9) and abs(pt["v"]) < 1e-12
    for pt in d["points"][::12]:
        assert pt["unstable"] == neuron_hand(0.5, 3.0, -1.0, pt["J"], 0.5, 3.0, x=pt["x"]).count_unstable()
    u = np.arccosh(np.sqrt(2.0))
    folds = sorted((s["J"], s["x"]) for s in d["special_points"] if s["type"] == "fold")
    assert np.allclose(folds, [(-(np.sinh(u) * np.cosh(u) - u), u), (np.sinh(u) * np.cosh(u) - u, -u)],
                       atol=1e-9, rtol=0)
    hopf = [s for s in d["special_points"] if s["type"] == "hopf"]
    assert len(hopf) == 2
    for s in hopf:
        ux = brentq(lambda x: _neuron_hopf_at(x, s["omega"])[0] - 3.0, s["x"] - 0.01, s["x"] + 0.01,
                    xtol=1e-14)
        a, J, w = _neuron_hopf_at(ux, s["omega"])
        assert (s["J"], s["x"], s["omega"]) == pytest.approx((J, ux, w), abs=1e-9)
        l1 = neuron_hand(0.5, 3.0, -1.0, J, 0.5, 3.0, x=ux).l1(w)
        assert l1 > 0 and s["l1"] == pytest.approx(l1, rel=1e-6) and s["criticality"] == "subcritical"


def test_neuron_simulate_growth_rate():
    d = _cli(["simulate", "--model", NEURON, "--t-end", "100"])
    z = neuron_hand(**NEURON_DEFAULTS).collocation_roots()[0]
    assert d["growth_rate"] == pytest.approx(z.real, abs=2e-5)
    assert d["frequency"] == pytest.approx(abs(z.imag), abs=2e-5)


# ============================================================================ Ivlev predator-prey
IV = dict(r=1.0, K=3.0, a=1.0, g=1.0, k=0.8, d=0.3, m=0.3, tau1=0.5, tau2=2.0, tau3=0.5)


def ivlev_eq(r=1.0, K=3.0, a=1.0, g=1.0, k=0.8, d=0.3, m=0.3, **_):
    """Coexistence: y = (k a F(x) - d)/m and r x (1 - x/K) = a F(x) y, F = 1 - e^{-g x}."""
    F = lambda x: 1 - np.exp(-g * x)
    y = lambda x: (k * a * F(x) - d) / m
    x0 = -np.log(1 - d / (k * a)) / g                  # y = 0 there
    x = brentq(lambda x: r * x * (1 - x / K) - a * F(x) * y(x), x0, K)
    return x, y(x)


def ivlev_hand(z=None, **kw):
    p = dict(IV, **kw)
    if z is None and set(kw) <= {"tau1", "tau2", "tau3"}:
        return _ivlev_base().with_taus([p["tau1"], p["tau2"], p["tau3"]])
    return _ivlev_hand(z, p)


@functools.lru_cache(maxsize=1)
def _ivlev_base():
    return _ivlev_hand(None, IV)


def _ivlev_hand(z, p):
    z = ivlev_eq(**p) if z is None else z
    X0, Y0, X1, Y1, X2, Y2, X3, Y3 = sp.symbols("X0 Y0 X1 Y1 X2 Y2 X3 Y3")
    r, K, a, g, k, d, m = (p[n] for n in "r K a g k d m".split())
    f = [r * X0 * (1 - X1 / K) - a * Y0 * (1 - sp.exp(-g * X0)),
         k * a * Y2 * (1 - sp.exp(-g * X2)) - d * Y0 - m * Y0 * Y3]
    return HandModel(f, [[X0, Y0], [X1, Y1], [X2, Y2], [X3, Y3]], [p["tau1"], p["tau2"], p["tau3"]], z)


def tau1_crossings(hm, lo, hi):
    """tau1 enters Delta only through its (1, 1) entry, so det Delta = alpha + beta e^{-lam tau1}:
    a Hopf point has |alpha(i w)| = |beta(i w)| and tau1 = -arg(-alpha/beta)/w (mod 2 pi/w)."""
    A1 = hm.A[1]
    assert np.count_nonzero(A1) == 1 and A1[0, 0] != 0

    def ab(w):
        lam = 1j * np.asarray(w, float)[..., None, None]
        D = lam * np.eye(2) - hm.A[0] - sum(A * np.exp(-lam * t) for A, t in zip(hm.A[2:], hm.taus[2:]))
        al = np.linalg.det(D)
        return al, np.linalg.det(D - A1) - al

    g = lambda w: abs(ab(w)[0]) - abs(ab(w)[1])
    ws = np.linspace(1e-6, 5, 20001)
    gv = g(ws)
    out = []
    for i in np.where(np.sign(gv[:-1]) != np.sign(gv[1:]))[0]:
        w = brentq(g, ws[i], ws[i + 1], xtol=1e-15)
        al, be = ab(w)
        base = (-np.angle(-al / be)) % (2 * np.pi) / w
        out += [(base + 2 * np.pi * j / w, w) for j in range(40) if lo <= base + 2 * np.pi * j / w <= hi]
    return sorted(out)


def rk4_interp(f, x0, taus, h, t_end):
    """Fixed-step RK4 for ``x' = f(x, [x(t - tau_k)])``, constant history ``x0``; delayed values
    off the grid by 4-point Lagrange interpolation (4th order; every tau_k >= 2 h)."""
    taus = np.asarray(taus, float)
    assert taus.min() >= 2 * h
    off, steps = int(np.ceil(taus.max() / h)) + 3, int(round(t_end / h))
    buf = np.empty((off + steps + 1, len(x0)))
    buf[: off + 1] = x0

    stencil = {}
    for c in (0.0, 0.5, 1.0):                          # x(t_i + c h - tau_k) = sum W buf[i + J]
        q = c - taus / h
        j = np.floor(q).astype(int)
        s = (q - j)[:, None]
        W = np.hstack([-s * (s - 1) * (s - 2) / 6, (s + 1) * (s - 1) * (s - 2) / 2,
                       -(s + 1) * s * (s - 2) / 2, (s + 1) * s * (s - 1) / 6])
        stencil[c] = (j[:, None] + np.arange(-1, 3)[None, :], W)

    def delayed(i, c):
        J, W = stencil[c]
        return np.einsum("kl,kln->kn", W, buf[i + J])

    for j in range(steps):
        i = off + j
        x = buf[i]
        dm = delayed(i, 0.5)
        k1 = f(x, delayed(i, 0.0))
        k2 = f(x + 0.5 * h * k1, dm)
        k3 = f(x + 0.5 * h * k2, dm)
        k4 = f(x + h * k3, delayed(i, 1.0))
        buf[i + 1] = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return h * np.arange(steps + 1), buf[off:]


def ivlev_rhs(p):
    r, K, a, g, k, d, m = (p[n] for n in "r K a g k d m".split())

    def f(z, lag):                                     # lag[k] = z(t - tau_{k+1})
        x, y = z
        return np.array([r * x * (1 - lag[0][0] / K) - a * y * (1 - np.exp(-g * x)),
                         k * a * lag[1][1] * (1 - np.exp(-g * lag[1][0])) - d * y - m * y * lag[2][1]])
    return f


def test_ivlev_equilibrium_and_stability():
    d = _cli(["model", "stability", IVLEV, "--n-roots", "4"])
    x, y = ivlev_eq()
    assert (d["equilibrium"]["x"], d["equilibrium"]["y"]) == pytest.approx((x, y), rel=1e-10)
    hm = ivlev_hand()
    assert np.max(np.abs(hm.residual)) < 1e-12
    assert d["unstable"] == hm.count_unstable() == 0
    assert_same_roots([complex(*z) for z in d["rightmost"]], hm.collocation_roots()[:4], 1e-9)


def test_ivlev_equilibria_in_tau1_every_hopf_point():
    """Four equilibria (coexistence, (0, 0), (K, 0), (0, -d/m)); Hopf points in tau1 only where
    tau1 enters Delta: coexistence (closed-form crossing) and (K, 0), where y' decouples and
    x' is Hutchinson's equation (r tau1 = pi/2 + 2 pi j, omega = r)."""
    d = _cli(["model", "equilibria", IVLEV, "--free", "tau1", "--range", "tau1", "0.1", "10", "--quiet"])
    x, y = ivlev_eq()
    eqs = sorted({(round(pt["x"], 8) + 0.0, round(pt["y"], 8) + 0.0) for pt in d["points"]})
    assert np.allclose(eqs, sorted([(x, y), (0, 0), (3, 0), (0, -1)]), atol=1e-7)
    hopf = [s for s in d["special_points"] if s["type"] == "hopf"]
    coex = sorted((s["tau1"], s["omega"]) for s in hopf if s["x"] == pytest.approx(x))
    ref = tau1_crossings(ivlev_hand(), 0.1, 10)
    assert len(coex) == len(ref) >= 1 and np.allclose(coex, ref, rtol=1e-8)
    kk = sorted((s["tau1"], s["omega"]) for s in hopf if s["x"] == pytest.approx(3.0))
    assert np.allclose(kk, [(np.pi / 2, 1.0), (5 * np.pi / 2, 1.0)], rtol=1e-9)
    assert len(hopf) == len(coex) + len(kk)
    for s in hopf:
        hm = ivlev_hand(z=(s["x"], s["y"]), tau1=s["tau1"])
        assert s["l1"] == pytest.approx(hm.l1(s["omega"]), rel=1e-6)


def test_ivlev_hopf_curves_in_tau1_tau2():
    d = _cli(["curve", "hopf", "--model", IVLEV, "--free", "tau1", "tau2", "--range", "tau1", "0.1", "5",
              "--range", "tau2", "0.1", "5", "--quiet"])
    assert d["status"] == "completed"
    for curve in d["curves"]:
        for pt in curve["points"][::10]:
            hm = ivlev_hand(tau1=pt["tau1"], tau2=pt["tau2"])
            D = hm.delta(1j * pt["omega"])
            assert abs(np.linalg.det(D)) < 1e-10 * np.linalg.norm(D) ** 2
    hits = 0
    for v in np.linspace(0.2, 4.8, 8):
        ref = tau1_crossings(ivlev_hand(tau2=v), 0.1, 5)
        got = sorted(x for c in d["curves"] for x in polyline_crossings(c["points"], "tau2", v, "tau1"))
        assert len(got) == len(ref), (v, got, ref)
        assert np.allclose(got, ref, atol=5e-3)
        hits += len(ref)
    assert hits >= 8


def test_ivlev_orbits_against_rk4():
    orb = _cli(["model", "orbits", IVLEV, "--free", "tau1", "--range", "tau1", "1", "3", "--max-steps", "12"])
    ref = tau1_crossings(ivlev_hand(), 1, 3)
    assert orb["hopf_points"][0]["value"] == pytest.approx(ref[0][0], rel=1e-8)
    last = orb["points"][-1]
    p = dict(IV, tau1=last["tau1"])
    x, y = ivlev_eq()
    t, Z = rk4_interp(ivlev_rhs(p), np.array([x + 0.3, y]), [p["tau1"], p["tau2"], p["tau3"]], 0.05, 900)
    m = t > 650
    for i, v in enumerate("xy"):
        T, A = period_and_range(t[m], Z[m, i])
        assert last["period"] == pytest.approx(T, rel=1e-4)
        assert last["amplitude"][v] == pytest.approx(A, rel=1e-3)


def test_ivlev_equilibrium_to_rounding():
    mpmath.mp.dps = 30
    F = lambda x: 1 - mpmath.exp(-x)
    y = lambda x: (0.8 * F(x) - mpmath.mpf("0.3")) / mpmath.mpf("0.3")
    x = mpmath.findroot(lambda x: x * (1 - x / 3) - F(x) * y(x), 1.38)
    d = _cli(["model", "stability", IVLEV])
    assert d["equilibrium"]["x"] == pytest.approx(float(x), rel=1e-14)
    assert d["equilibrium"]["y"] == pytest.approx(float(y(x)), rel=1e-14)


def test_ivlev_simulate_decay_rate():
    d = _cli(["simulate", "--model", IVLEV, "--set", "tau1=1", "--t-end", "100"])
    z = ivlev_hand(tau1=1.0).collocation_roots()[0]
    assert d["growth_rate"] == pytest.approx(z.real, abs=1e-5)
    assert d["frequency"] == pytest.approx(abs(z.imag), abs=1e-5)

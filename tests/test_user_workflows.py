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
        return np.linalg.det(self.delta(lam))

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
    """Zeros of ``f`` in ``re_lo < Re < re_hi``, ``|Im| < im_hi`` by the argument principle
    (each edge sampled until consecutive phase steps stay below 0.3 rad)."""
    corners = [complex(re_lo, -im_hi), complex(re_hi, -im_hi), complex(re_hi, im_hi),
               complex(re_lo, im_hi), complex(re_lo, -im_hi)]
    total = 0.0
    for z0, z1 in zip(corners[:-1], corners[1:]):
        n = n0
        while True:
            v = np.array([f(z) for z in z0 + (z1 - z0) * np.linspace(0.0, 1.0, n)])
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
    g0 = lambda p, k: np.sqrt(p * p - ND * ND) * tau + np.arctan2(np.sqrt(p * p - ND * ND), ND) - 2 * np.pi * k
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


def test_nicholson_simulate_decay_rate():
    d = _cli(["simulate", "--model", NICHOLSON, "--set", "tau=3", "--t-end", "100"])
    z = nich_roots(8.0, 3.0)[0]
    assert d["growth_rate"] == pytest.approx(z.real, abs=1e-5)
    assert d["frequency"] == pytest.approx(abs(z.imag), abs=1e-5)


@pytest.mark.xfail(strict=True, reason="bug: model normal-form from a rough start (tau=15, "
                   "--omega 0.45, true Hopf at tau=17.79 or 4.18 with omega=0.4619) stops with "
                   "'delay tau must be positive, got -11.99' (an internal Newton iterate), "
                   "a message the user cannot act on")
def test_nicholson_normal_form_rough_guess():
    rc, out, err = _run(["model", "normal-form", NICHOLSON, "--free", "tau", "--omega", "0.45",
                         "--set", "p=8"])
    if rc == 0:
        tau = json.loads(out)["parameters"]["tau"] if "parameters" in json.loads(out) else None
        assert any(abs(tau - nich_hopf_tau(8.0, k)[0]) < 1e-8 for k in range(3))
    else:
        assert rc == 2 and "got -" not in err and ("--set" in err or "converge" in err), err

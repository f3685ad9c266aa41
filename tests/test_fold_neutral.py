"""The fold condition where ``lam = 0`` is a neutral root (a family of equilibria).

``f(0; p) = 0`` for every ``p`` there, and the fold (a real root through 0) is where the
neutral root becomes ``k + 1``-fold: ``g(0; p) = 0`` for ``g = f / lam^k``
(:func:`ddecont.bifurcation.blocks.fold_block`).  Each check is against a closed form.
"""

import json
import os
from contextlib import redirect_stderr, redirect_stdout
from io import StringIO

import numpy as np
import pytest
import sympy as sp

from ddecont.bifurcation import fold_block, fold_system
from ddecont.bifurcation.blocks import deflated_zero_coefficient, zero_root_multiplicity
from ddecont.characteristic import CharacteristicFunction, NeutralRoot
from ddecont.cli import main

# g(lam) = lam + a - b e^{-lam tau}: g(0) = a - b, g'(0) = 1 + b tau, g''(0)/2 = -b tau^2 / 2
G = "(lam + a - b*exp(-lam*tau))"
PARAMS = ("a", "b", "tau")


def _cf(k):
    text = G if k == 0 else f"lam**{k}*{G}"
    nr = [NeutralRoot(sp.Integer(0), k, "test family")] if k else []
    return CharacteristicFunction.from_string(text, PARAMS, neutral_roots=nr)


@pytest.mark.parametrize("k", [0, 1, 2, 3])
def test_deflated_coefficients_are_those_of_g(k):
    cf = _cf(k)
    v = {"a": 0.7, "b": -1.3, "tau": 0.9}
    assert zero_root_multiplicity(cf, v) == k
    a, b, tau = v["a"], v["b"], v["tau"]
    for order, ref in ((0, a - b), (1, 1 + b * tau), (2, -b * tau ** 2 / 2)):
        if k + order <= 4:
            assert deflated_zero_coefficient(cf, v, order) == pytest.approx(ref, rel=1e-9)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_fold_block_residual_and_gradient_are_g0s(k):
    """Residual g(0) = a - b and gradient (1, -1, 0), whatever k (analytic for k <= 1,
    central differences for k = 2)."""
    blk = fold_block(_cf(k))
    v = {"a": 0.4, "b": 1.1, "tau": 2.0}
    assert blk.residual(v)[0] == pytest.approx(0.4 - 1.1, rel=1e-12)
    g = blk.gradient(v)
    for p, ref in (("a", 1.0), ("b", -1.0), ("tau", 0.0)):
        assert g[p][0] == pytest.approx(ref, abs=1e-8)


def test_fold_curve_of_a_family_is_a_equals_b():
    """f = lam (lam + a - b e^{-lam tau}): f(0) = 0 everywhere; the fold curve is a = b."""
    system = fold_system(_cf(1), "a", "b", {"tau": 1.5})
    start = system.solve({"a": 1.0, "b": 1.2})
    assert start[0] == pytest.approx(start[1], abs=1e-12)
    br = system.continue_curve(start, both_ways=True,
                               bounds={"a": (0.5, 2.0), "b": (0.0, 3.0)})
    pts = np.asarray(br.points)
    assert len(pts) > 10
    assert np.max(np.abs(pts[:, 0] - pts[:, 1])) < 1e-10
    assert pts[:, 0].min() == pytest.approx(0.5, abs=1e-6)
    assert pts[:, 0].max() == pytest.approx(2.0, abs=1e-6)


TWO_PAIRS = """
name = "two independent pairs of phase oscillators"
variables = ["a1", "a2", "b1", "b2"]
parameters = { K = 1.0, tau = 1.0 }
equations = [
  "K*sin(a2(t - tau) - a1(t))",
  "K*sin(a1(t - tau) - a2(t))",
  "sin(b2(t - tau) - b1(t))",
  "sin(b1(t - tau) - b2(t))",
]
equilibrium = { a1 = 0, a2 = 0, b1 = 0, b2 = 0 }
neutral_roots = [{ value = "0", multiplicity = 1, reason = "declared once, double in fact" }]
"""


def test_fold_on_a_root_of_too_low_a_declared_multiplicity_is_reported(tmp_path):
    """Two independent phases: det Delta = (lam + K - K e)(lam + K + K e)(lam + 1 - e)(lam + 1 + e)
    (e = e^{-lam tau}) has lam = 0 double for every (K, tau) (checked here in
    sympy), so with the neutral root declared simple ``g(0) = f'(0)`` vanishes identically:
    the box is reported (status failed, why), not 'no fold curve found'."""
    lam, K, tau = sp.symbols("lam K tau")
    e = sp.exp(-lam * tau)
    det = (lam + K - K * e) * (lam + K + K * e) * (lam + 1 - e) * (lam + 1 + e)
    assert sp.simplify(sp.diff(det, lam).subs(lam, 0)) == 0
    assert sp.simplify(sp.diff(det, lam, 2).subs(lam, 0)) != 0
    path = tmp_path / "two_pairs.toml"
    path.write_text(TWO_PAIRS)
    out, err = StringIO(), StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(["curve", "fold", "--model", os.fspath(path), "--free", "K", "tau", "--range",
                   "K", "-2", "-0.4", "--range", "tau", "0.1", "3", "--quiet", "--json"])
    assert rc == 0, err.getvalue()
    d = json.loads(out.getvalue())
    assert d["status"] == "failed" and d["curves"] == []
    assert "degenerate" in d["message"] and "multiplicity above 1" in d["message"]


TURNING = """
name = "phase oscillators with coupling K^2 - 4"
variables = ["th1", "th2"]
parameters = { K = 0.5, tau = 1.0 }
equations = [
  "(K*K - 4)*sin(th2(t - tau) - th1(t))",
  "(K*K - 4)*sin(th1(t - tau) - th2(t))",
]
equilibrium = { th1 = 0, th2 = 0 }
"""


def _json(args):
    out, err = StringIO(), StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(args + ["--quiet", "--json"])
    assert rc == 0, err.getvalue()
    return json.loads(out.getvalue())


def test_turning_point_of_a_fold_curve_through_the_neutral_root(tmp_path):
    """c = K^2 - 4: the in-phase factor lam + c - c e^{-lam tau} has the neutral root 0 (found
    by the derivation) and g(0) ~ 1 + c tau: the fold curve is tau = 1/(4 - K^2), whose
    turning point (dtau/dK = 0) is K = 0, tau = 1/4 exactly.  curve fold follows the
    closed form; points --model refines the turning point on g(0) = 0 (k0 = 1) to 30 digits."""
    path = tmp_path / "turning.toml"
    path.write_text(TURNING)
    box = ["--free", "K", "tau", "--range", "K", "-1", "1", "--range", "tau", "0.1", "1"]
    d = _json(["curve", "fold", "--model", os.fspath(path)] + box)
    assert len(d["curves"]) == 1
    for pt in d["curves"][0]["points"]:
        assert pt["tau"] == pytest.approx(1 / (4 - pt["K"] ** 2), rel=1e-8)
    pts = _json(["points", "--model", os.fspath(path), "--kind", "fold"] + box)["points"]
    assert [p["type"] for p in pts] == ["turning-point"] and pts[0]["converged"]
    assert abs(float(pts[0]["K"])) < 1e-25
    assert abs(float(pts[0]["tau"]) - 0.25) < 1e-25
    assert pts[0]["tau"].startswith("0.25000000000000000000000000")


class _Plane:
    """The two things :func:`degenerate_fold` reads of a ModelSystems: ``cf``, ``point``."""

    def __init__(self, cf):
        self.cf = cf

    def point(self, a, b):
        return {"a": a, "b": b, "tau": 1.5}


def test_degenerate_fold_without_a_known_neutral_root():
    """f = lam (lam + a - b e^{-lam tau}) with no neutral root declared: f(0) = 0 at every
    point, which the check says (and what to declare); with the root declared, the fold
    condition a - b is not degenerate (None)."""
    from ddecont.models.analysis import degenerate_fold
    bare = CharacteristicFunction.from_string(f"lam*{G}", PARAMS)
    why = degenerate_fold(_Plane(bare), ((0.5, 2.0), (0.0, 3.0)))
    assert why is not None and "no neutral root lam = 0 is known" in why
    assert 'neutral_roots = ["0"]' in why
    assert degenerate_fold(_Plane(_cf(1)), ((0.5, 2.0), (0.0, 3.0))) is None
    assert degenerate_fold(_Plane(_cf(0)), ((0.5, 2.0), (0.0, 3.0))) is None

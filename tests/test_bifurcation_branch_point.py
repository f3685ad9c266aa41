"""Branch points of equilibrium branches told apart from folds and located on a regular
system (bifurcation/branch_point.py, zero_eigenvalue.py), checked against closed forms:
where the branches cross, the crossing branch's tangent, and where a genuine fold is."""

import json

import numpy as np
import pytest
from scipy.optimize import brentq

from ddecont.bifurcation.branch_point import (crossing_branches, locate_branch_point,
                                              zero_eigenvalue_kind)
from ddecont.cli import main
from ddecont.models.equilibria import equilibria
from ddecont.models.file import DDEModel

# x' = -x + (1 + p) x(t - tau) - x x(t - tau): equilibria p x - x^2 = 0, x = 0 and x = p
# crossing at p = 0.  f(lam) = lam + 1 + x - (1 + p - x) e^{-lam tau}, f(0) = 2x - p.
TRANS = """
variables = ["x"]
parameters = { p = 0.0, tau = 1.0 }
equations = ["-x(t) + (1 + p)*x(t - tau) - x(t)*x(t - tau)"]
"""
# x' = -x + (1 + p) x(t - tau) - x^3: x = 0 and x^2 = p, a pitchfork at p = 0.
PITCH = """
variables = ["x"]
parameters = { p = 0.0, tau = 1.0 }
equations = ["-x(t) + (1 + p)*x(t - tau) - x(t)**3"]
"""
# x' = -x + x(t - tau) + p - x^2: p = x^2, a genuine fold at (0, 0); f(0) = 2x.
FOLD = """
variables = ["x"]
parameters = { p = 0.0, tau = 1.0 }
equations = ["-x(t) + x(t - tau) + p - x(t)**2"]
"""
# x' = -(x(t - tau) - sin p)(x - p^2): the branches x = sin p and x = p^2 cross where
# sin p = p^2 (p* = 0.8767...), away from the origin and from the axes.
CURVED = """
variables = ["x"]
parameters = { p = 0.5, tau = 1.0 }
equations = ["-(x(t - tau) - sin(p))*(x(t) - p**2)"]
"""


def _zero_points(res):
    return [s for s in res.to_dict()["special_points"] if s["type"] == "fold"]


def _unit(v):
    v = np.asarray(v, dtype=float)
    v = v / np.linalg.norm(v)
    return v if v[-1] >= 0 else -v


def test_transcritical_on_both_branches_exactly():
    res = equilibria(DDEModel.from_string(TRANS), "p", (-1.0, 1.0))
    pts = _zero_points(res)
    assert len(pts) == 2 and len(res.branches) == 2
    other = {}
    for s in pts:
        assert abs(s["p"]) < 1e-13 and abs(s["x"]) < 1e-13
        assert s["bifurcation"] == "transcritical" and s["branch_point"] is True
        assert s["status"] == "located" and s["accuracy"] < 1e-12 and abs(s["mu"]) < 1e-13
        assert not s["turning_point"]
        other[s["branch"]] = _unit([s["other_tangent"]["x"], s["other_tangent"]["p"]])
    for b in res.branches:                      # the other branch: x = p on x = 0, and back
        x_is_zero = np.all(np.abs(b.branch.points[:, 0]) < 1e-12)
        want = _unit([1.0, 1.0]) if x_is_zero else _unit([0.0, 1.0])
        assert np.allclose(other[b.name], want, atol=1e-8)
    for p in res.to_dict()["points"]:           # counts from f(0) = 2x - p (a real root > 0)
        if abs(2 * p["x"] - p["p"]) > 1e-3:
            assert p["unstable"] == (1 if 2 * p["x"] - p["p"] < 0 else 0)


def test_curved_transcritical_located_to_rounding():
    p_star = brentq(lambda p: np.sin(p) - p * p, 0.5, 1.2, xtol=1e-16)
    res = equilibria(DDEModel.from_string(CURVED), "p", (0.3, 1.5))
    pts = _zero_points(res)
    assert len(pts) == 2
    tangents = {"sin": _unit([np.cos(p_star), 1.0]), "square": _unit([2 * p_star, 1.0])}
    got = []
    for s in pts:
        assert s["p"] == pytest.approx(p_star, abs=1e-13)
        assert s["x"] == pytest.approx(p_star ** 2, abs=1e-13)
        assert s["bifurcation"] == "transcritical" and s["accuracy"] < 1e-12
        assert max(abs(s["p"] - p_star), abs(s["x"] - p_star ** 2)) <= 10 * s["accuracy"]
        got.append(_unit([s["other_tangent"]["x"], s["other_tangent"]["p"]]))
    # each branch reports the other one's tangent: together they are both closed forms
    for t in tangents.values():
        assert min(np.max(np.abs(g - t)) for g in got) < 1e-8


def test_pitchfork_on_the_trivial_branch():
    res = equilibria(DDEModel.from_string(PITCH), "p", (-1.0, 1.0))
    pts = _zero_points(res)
    assert len(pts) == 1
    (s,) = pts
    assert abs(s["p"]) < 1e-13 and abs(s["x"]) < 1e-13 and s["status"] == "located"
    assert s["bifurcation"] == "pitchfork" and s["branch_point"] is True
    assert np.allclose(_unit([s["other_tangent"]["x"], s["other_tangent"]["p"]]), [1, 0],
                       atol=1e-8) or np.allclose([s["other_tangent"]["x"], s["other_tangent"]["p"]],
                                                 [-1, 0], atol=1e-8)
    assert (s["unstable_before"], s["unstable_after"]) == (0, 1)   # f(0) = -p on x = 0
    for p in res.to_dict()["points"]:           # every point is x = 0 or x^2 = p
        assert min(abs(p["x"]), abs(p["x"] ** 2 - p["p"])) < 1e-9


def test_genuine_fold_stays_a_fold():
    res = equilibria(DDEModel.from_string(FOLD), "p", (-1.0, 1.0))
    (s,) = _zero_points(res)
    assert abs(s["p"]) < 1e-12 and abs(s["x"]) < 1e-7
    assert max(abs(s["p"]), abs(s["x"])) <= 10 * s["accuracy"]   # the estimate is honest
    assert s["bifurcation"] == "fold" and s["branch_point"] is False and s["turning_point"]
    assert s["status"] == "located" and s["accuracy"] < 1e-8 and "other_tangent" not in s
    assert {s["unstable_before"], s["unstable_after"]} == {0, 1}


def test_cli_json_keys_of_a_branch_point(tmp_path, capsys):
    f = tmp_path / "t.toml"
    f.write_text(TRANS)
    rc = main(["model", "equilibria", str(f), "--free", "p", "--range", "p", "-1", "1",
               "--json", "--quiet"])
    out = capsys.readouterr()
    assert rc == 0 and out.err == ""
    for s in json.loads(out.out)["special_points"]:
        assert {"type", "p", "x", "unstable_before", "unstable_after", "residual", "status",
                "bifurcation", "branch_point", "accuracy"} <= set(s)


# ------------------------------------------------------------------ engine, model-free
def _two_variable_system():
    """F(x1, x2, P) = [x1 (P - 1 - x1) + x2^2, x2 - x1]: on x2 = x1 the first reads
    x1 (P - 1) = 0, so the lines x1 = x2 = 0 and P = 1 cross at (0, 0, 1), where
    J = [[0, 0, 0], [-1, 1, 0]] has the left null vector (1, 0)."""
    def F(y):
        x1, x2, P = y
        return np.array([x1 * (P - 1 - x1) + x2 ** 2, x2 - x1])

    def J(y):
        x1, x2, P = y
        return np.array([[P - 1 - 2 * x1, 2 * x2, x1], [-1.0, 1.0, 0.0]])
    return F, J


def test_engine_locates_a_branch_point_from_a_rough_start():
    F, J = _two_variable_system()
    fit = locate_branch_point(F, J, [1e-4, 1e-4, 1.0 + 3e-5])
    assert fit.converged and np.max(np.abs(fit.point - [0, 0, 1])) < 1e-14
    assert abs(fit.mu) < 1e-14 and fit.accuracy < 1e-13
    assert np.allclose(np.abs(fit.psi), [1, 0], atol=1e-12)   # left null vector of J


def test_engine_sign_pattern_tells_fold_from_branch_point():
    # fold: F = P - x^2 along x = s, P = s^2 (tangent (1, 2s)); branch point: F = x (P - x)
    # along x = 0 (tangent (0, 1))
    s = np.array([-0.1, 0.0, 0.1])
    fold_pts = np.column_stack([s, s * s])
    fold_t = np.array([_unit([1, 2 * v]) * (1 if v >= 0 else -1) for v in s])
    fold_t = np.array([t if t[0] > 0 else -t for t in fold_t])      # oriented along s
    assert zero_eigenvalue_kind(lambda y: np.array([[-2 * y[0], 1.0]]), fold_pts, fold_t,
                                1) == "fold"
    bp_pts = np.column_stack([np.zeros(3), s])
    bp_t = np.tile([0.0, 1.0], (3, 1))
    assert zero_eigenvalue_kind(lambda y: np.array([[y[1] - 2 * y[0], y[0]]]), bp_pts, bp_t,
                                1) == "branch-point"
    assert zero_eigenvalue_kind(lambda y: np.array([[1.0, 0.0]]), bp_pts, bp_t, 0) is None


def test_engine_crossing_of_a_vertical_line_is_not_a_pitchfork():
    """F = (P - 1) x: the line x = 0 crosses the vertical line P = 1, which does not turn:
    neither transcritical nor pitchfork."""
    F = lambda y: np.array([(y[1] - 1) * y[0]])
    J = lambda y: np.array([[y[1] - 1, y[0]]])
    fit = locate_branch_point(F, J, [1e-5, 1.0 - 2e-5])
    assert fit.converged and np.max(np.abs(fit.point - [0, 1])) < 1e-14
    kind, other = crossing_branches(F, J, fit, [0.0, 1.0])
    assert kind == "branch-point" and np.allclose(np.abs(other), [1, 0], atol=1e-10)


def test_ivlev_predator_invasion_point_and_the_coexistence_tangent():
    """Ivlev predator-prey over d: the predator-free state (K, 0) meets the coexistence
    branch where k a F(K) = d, F(x) = 1 - exp(-g x).  Dividing y' by y, the coexistence
    branch solves r x (1 - x/K) = a y F(x), k a F(x) = d + m y; its tangent at (K, 0, d*)
    is (1, -r / (a F), k a F' + m r / (a F)) (implicit differentiation)."""
    r, K, a, g, k, m = 1.0, 3.0, 1.0, 1.0, 0.8, 0.3
    F, dF = 1 - np.exp(-g * K), g * np.exp(-g * K)
    d_star = k * a * F
    res = equilibria(DDEModel.from_toml("examples/models/ivlev_predator_prey.toml"), "d",
                     (0.65, 0.85))
    pts = _zero_points(res)
    assert len(pts) == 2
    want = _unit([1.0, -r / (a * F), k * a * dF + m * r / (a * F)])
    got = []
    for s in pts:
        assert s["d"] == pytest.approx(d_star, abs=1e-13)
        assert s["x"] == pytest.approx(K, abs=1e-12) and abs(s["y"]) < 1e-12
        assert s["bifurcation"] == "transcritical" and s["status"] == "located"
        got.append(_unit([s["other_tangent"][v] for v in ("x", "y", "d")]))
    # one record sees the coexistence branch cross, the other the constant (K, 0)
    assert min(np.max(np.abs(t - want)) for t in got) < 1e-8
    assert min(np.max(np.abs(t - [0, 0, 1])) for t in got) < 1e-8


def test_a_branch_point_the_regular_system_misses_is_not_reported_as_located(monkeypatch):
    """Where Moore's system does not settle, the record keeps the fold system's point
    with status not_converged, accuracy null and a message (never 'located')."""
    import ddecont.bifurcation.zero_eigenvalue as ze
    from ddecont.bifurcation.branch_point import BranchPointFit

    def fails(residual, jacobian, y0, **kw):
        return BranchPointFit(y0, [1.0], 0.0, 1.0, np.inf, False, 30, np.eye(len(y0)),
                              "Newton on the extended system did not settle")

    monkeypatch.setattr(ze, "locate_branch_point", fails)
    res = equilibria(DDEModel.from_string(TRANS), "p", (-1.0, 1.0))
    pts = _zero_points(res)
    assert len(pts) == 2
    for s in pts:
        assert s["status"] == "not_converged" and s["accuracy"] is None
        assert s["bifurcation"] == "branch-point" and "sqrt(eps)" in s["message"]
        assert abs(s["p"]) < 0.1   # inside the branch step around p = 0 (h_max = 0.03 scaled)
    json.dumps(res.to_dict(), allow_nan=False)

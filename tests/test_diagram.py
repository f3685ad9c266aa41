"""Orchestration of the stability diagram against synthetic curves with closed forms.

The curves of ``_diagram_synthetic`` have known formulas, so the bistable band, envelopes of
folded curves, transition points and the resume logic are checked against hand computations.
"""

import json
import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from _diagram_synthetic import BOUND, RING, synthetic_curve  # noqa: E402

from ddecont.errors import ContinuationError  # noqa: E402
from ddecont.models.swarm import diagram as dg  # noqa: E402


def _diagram(tmp_path=None, **kw):
    return dg.stability_diagram(curve_function=synthetic_curve, progress=False,
                                out=tmp_path, **kw)


def test_bistable_band_is_between_the_closed_forms():
    d = _diagram(a_min=0.5, a_max=5.0, tau_max=4.5)
    a = np.array(d.bistable["a"])
    assert a.size > 300 and a.min() == pytest.approx(0.5) and a.max() == pytest.approx(5.0)
    # linear interpolation of 1/a on a 41-point grid: error below h^2 max|f''|/8
    np.testing.assert_allclose(d.bistable["tau_low"], BOUND(a), atol=2e-2)
    np.testing.assert_allclose(d.bistable["tau_high"], RING(a), atol=4e-2)


def test_envelope_of_a_folded_curve_takes_the_right_side():
    tau = np.linspace(0.0, 2.0, 201)
    curve = {"points": [{"a": (t - 1) ** 2 + 1, "tau": t} for t in tau]}  # turns at a = 1
    a = np.linspace(1.05, 1.95, 19)
    np.testing.assert_allclose(dg.curve_envelope(curve, a, "min"), 1 - np.sqrt(a - 1), atol=1e-3)
    np.testing.assert_allclose(dg.curve_envelope(curve, a, "max"), 1 + np.sqrt(a - 1), atol=1e-3)
    assert np.isnan(dg.curve_envelope(curve, [0.5, 2.5])).all()


def test_segments_split_on_branch_labels_and_gaps_and_take_omega1():
    c = {"points": [{"a": 1, "tau": 1, "branch": 0, "omega": 0.5},
                    {"a": 2, "tau": 1, "branch": 0, "omega": 0.6},
                    {"a": 3, "tau": 2, "branch": 1, "omegas": [2.0, -0.7]},
                    {"a": 3.5, "tau": 2, "branch": 1, "omegas": [None, 0.7]},
                    {"a": 4, "tau": float("nan"), "branch": 1},
                    {"a": 5, "tau": 2, "branch": 1, "omega": 1.0}]}
    segs = dg.curve_segments(c)
    assert [s["a"].tolist() for s in segs] == [[1, 2], [3, 3.5], [5]]
    assert segs[1]["omega"][0] == 0.7  # the smaller |omega| of a double-Hopf point
    assert np.isnan(segs[1]["omega"][1])  # one pair off the axis: no omega_1
    nested = {"branches": [[{"a": 1, "tau": 1}], [{"a": 2, "tau": 3}, {"a": 3, "tau": 4}]]}
    assert [s["tau"].tolist() for s in dg.curve_segments(nested)] == [[1], [3, 4]]


def test_zoom_window_contains_every_codim2_point():
    d = _diagram()
    z = d.zoom
    cod = [s for s in d.special_points() if s["type"] in dg.CODIM2]
    assert len(cod) >= 2
    for s in cod:
        assert z["a"][0] < s["a"] < z["a"][1] and z["tau"][0] < s["tau"] < z["tau"][1]
    assert dg.zoom_window({"ring-hopf": {"special_points": [
        {"type": "double-hopf", "a": 1, "tau": 1}]}}) is None  # only rotating curves count


def test_transition_points_bracket_the_change():
    runs = [{"state": "ring", "a": 2.0, "tau": t, "final_state": "ring" if t < 1.95 else "other"}
            for t in (1.5, 1.9, 2.0, 2.5)]
    runs += [{"state": "ring-split", "a": 2.0, "tau": 1.0, "final_state": "ring"}]
    runs += [{"state": "rotating", "a": 3.0, "tau": t,
              "final_state": "rotating" if t > 0.9 else "ring"} for t in (0.95, 0.7, 1.2, 0.85)]
    pts = dg.transition_points(runs)
    taus = [p.pop("tau") for p in pts]
    assert taus == pytest.approx([1.95, 0.9], abs=1e-15)
    assert pts == [
        {"state": "ring", "a": 2.0, "tau_below": 1.9, "tau_above": 2.0, "stable_below": True},
        {"state": "rotating", "a": 3.0, "tau_below": 0.85, "tau_above": 0.95,
         "stable_below": False}]


def test_read_points_accepts_sweep_records_and_skips_errors(tmp_path):
    f = tmp_path / "runs.jsonl"
    recs = [{"key": "k1", "point": {"state": "ring", "a": 1.0, "tau": 2.0}, "status": "ok",
             "final_state": "ring", "parameters": {"state": "ring", "a": 1.0, "tau": 2.0}},
            {"key": "k2", "point": {"state": "rotating", "a": 1.0, "tau": 0.1}, "status": "error",
             "error": "StateDoesNotExist: ..."},
            {"state": "ring-split", "a": "1.5", "tau": 3, "final_state": "other"}]
    f.write_text("".join(json.dumps(r) + "\n" for r in recs) + '{"state": "ri')  # torn tail
    assert dg.read_points(f) == [
        {"state": "ring", "a": 1.0, "tau": 2.0, "final_state": "ring"},
        {"state": "ring-split", "a": 1.5, "tau": 3.0, "final_state": "other"}]
    with pytest.raises(ValueError, match="no such points file"):
        dg.read_points(tmp_path / "missing.jsonl")


def test_each_curve_is_saved_and_resume_reuses_it(tmp_path):
    calls = []

    def counting(kind, *a, **k):
        calls.append(kind)
        return synthetic_curve(kind, *a, **k)

    d1 = dg.stability_diagram(curve_function=counting, out=tmp_path, progress=False)
    assert calls == list(dg.KINDS)
    for kind in dg.KINDS:
        rec = json.loads((tmp_path / "curves" / f"{kind}.json").read_text())
        assert rec["curve"]["points"] == json.loads(json.dumps(synthetic_curve(
            kind, 0.5, 5.0)["points"]))
    assert not list((tmp_path / "curves").glob("*.tmp"))
    calls.clear()
    os.remove(tmp_path / "curves" / "rotating-hopf.json")  # as if interrupted before it
    d2 = dg.stability_diagram(curve_function=counting, out=tmp_path, resume=True, progress=False)
    assert calls == ["rotating-hopf"]
    assert d2.curves == d1.curves and d2.timings["ring-hopf"] == 0.0
    calls.clear()
    dg.stability_diagram(curve_function=counting, out=tmp_path, resume=True, m=2, progress=False)
    assert calls == list(dg.KINDS)  # other parameters: nothing reused
    saved = dg.StabilityDiagram.load(tmp_path / "diagram.json")
    assert saved.params["m"] == 2.0


def test_a_failing_curve_is_reported_and_the_rest_kept():
    def flaky(kind, *a, **k):
        if kind == "rotating-hopf":
            raise ContinuationError("no starting point")
        return synthetic_curve(kind, *a, **k)

    d = dg.stability_diagram(curve_function=flaky, progress=False)
    assert set(d.curves) == set(dg.KINDS) - {"rotating-hopf"}
    assert "no starting point" in d.errors["rotating-hopf"]
    assert "errors=['rotating-hopf']" in repr(d)


def test_json_round_trip_is_exact_and_repr_is_readable():
    d = _diagram()
    d.points = dg.transition_points([{"state": "ring", "a": 1.0, "tau": t,
                                      "final_state": "ring" if t < 2 else "other"}
                                     for t in (1.0, 3.0)])
    e = dg.StabilityDiagram.from_json(d.to_json())
    assert e.to_json() == d.to_json() and e.points[0]["tau"] == 2.0
    r = repr(d)
    assert r.startswith("StabilityDiagram(m=1, alpha=1, beta=1, a in [0.5, 5], tau <= 4.5;")
    assert "ring-hopf: 41 pts/0 sp" in r and "1 simulation points" in r


@pytest.mark.parametrize("kw, msg", [
    ({"a_min": 3, "a_max": 2}, "a_min must be below a_max"),
    ({"tau_max": -1}, "'tau_max' must be positive"),
    ({"m": "x"}, "'m' must be a number"),
    ({"kinds": ["ring-fold"]}, "unknown curve kind 'ring-fold'"),
])
def test_bad_input_raises_value_error(kw, msg):
    with pytest.raises(ValueError, match=msg):
        _diagram(**kw)


def test_plot_panels_and_unknown_panel():
    import matplotlib.pyplot as plt

    d = _diagram()
    for which in ("diagram", "zoom", "ring-frequency", "double-hopf-frequency"):
        ax = d.plot(which=which)
        assert ax.lines
    plt.close("all")
    with pytest.raises(ValueError, match="unknown panel"):
        d.plot(which="bode")
    assert math.isfinite(d.params["a_max"])

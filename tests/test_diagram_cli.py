"""``ddecont diagram``: files, JSON report, resume, points overlay, bad input (synthetic curves)."""

import json
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from _diagram_synthetic import RING, synthetic_curve  # noqa: E402

from ddecont.cli import build_parser, main  # noqa: E402


@pytest.fixture(autouse=True)
def fake_curves(monkeypatch):
    calls = []

    def fake(kind, *a, **k):
        calls.append(kind)
        return synthetic_curve(kind, *a, **k)

    monkeypatch.setattr("ddecont.models.swarm.curves.swarm_curve", fake)
    return calls


def _run(capsys, *argv):
    rc = main(["diagram", *argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_writes_the_figures_and_the_json(tmp_path, capsys, fake_curves):
    rc, out, err = _run(capsys, "--out", str(tmp_path), "--json", "--format", "png,svg")
    assert rc == 0
    rep = json.loads(out)
    names = sorted(os.path.basename(p) for p in rep["files"])
    assert names == sorted(["appendix_zoom.png", "appendix_zoom.svg", "diagram.json",
                            "frequencies.png", "frequencies.svg", "stability_diagram.png",
                            "stability_diagram.svg"])
    assert all(os.path.getsize(p) > 1000 for p in rep["files"])
    assert rep["counts"]["ring-hopf"] == {"points": 41, "special_points": 0}
    assert set(rep["timings"]) >= {"curves", "curves_total_s", "figures_s", "total_s"}
    d = json.loads((tmp_path / "diagram.json").read_text())
    assert d["params"] == {"m": 1.0, "alpha": 1.0, "beta": 1.0, "a_min": 0.5, "a_max": 5.0,
                           "tau_max": 4.5}
    assert sorted(d["curves"]) == sorted(["ring-hopf", "rotating-saddle-node", "rotating-hopf",
                                          "rotating-double-hopf", "rotating-boundary"])
    for c in d["curves"].values():
        assert {"points", "special_points"} <= set(c)
    assert d["points"] == []
    assert "diagram: [5/5] rotating-boundary" in err and "wrote" in err
    assert fake_curves == ["ring-hopf", "rotating-saddle-node", "rotating-hopf",
                           "rotating-double-hopf", "rotating-boundary"]


def test_resume_reuses_finished_curves(tmp_path, capsys, fake_curves):
    assert _run(capsys, "--out", str(tmp_path))[0] == 0
    fake_curves.clear()
    rc, out, err = _run(capsys, "--out", str(tmp_path), "--resume")
    assert rc == 0 and fake_curves == [] and err.count("reused") == 5
    assert out.startswith("StabilityDiagram(m=1, alpha=1, beta=1")


def test_points_file_is_reduced_to_transitions(tmp_path, capsys):
    f = tmp_path / "sweep.jsonl"
    recs = [{"key": str(t), "status": "ok", "point": {"state": "ring", "a": 2.0, "tau": t},
             "final_state": "ring" if t < RING(2.0) else "other"} for t in (1.8, 1.9, 2.1, 2.2)]
    f.write_text("".join(json.dumps(r) + "\n" for r in recs))
    rc, out, _ = _run(capsys, "--out", str(tmp_path / "o"), "--points", str(f), "--json")
    assert rc == 0 and json.loads(out)["simulation_points"] == 1
    d = json.loads((tmp_path / "o" / "diagram.json").read_text())
    (p,) = d["points"]
    assert (p["state"], p["a"], p["tau_below"], p["tau_above"]) == ("ring", 2.0, 1.9, 2.1)


@pytest.mark.parametrize("argv, msg", [
    (["--a-min", "3", "--a-max", "2"], "a_min must be below a_max"),
    (["--tau-max", "0"], "'tau_max' must be positive"),
    (["--m", "-1"], "'m' must be positive"),
    (["--alpha", "abc"], "'alpha' must be a number"),
    (["--format", "gif"], "unknown figure format 'gif'"),
    (["--points", "/nonexistent/runs.jsonl"], "no such points file"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, msg, fake_curves):
    rc, out, err = _run(capsys, "--out", str(tmp_path), "--no-progress", *argv)
    assert rc == 2 and out == ""
    assert err.startswith("ddecont diagram: error: ") and msg in err and err.count("\n") == 1
    assert fake_curves == []  # rejected before any computation


def test_a_failed_curve_gives_exit_1_and_a_warning(tmp_path, capsys, monkeypatch):
    from ddecont.errors import ContinuationError

    def flaky(kind, *a, **k):
        if kind == "rotating-hopf":
            raise ContinuationError("no start")
        return synthetic_curve(kind, *a, **k)

    monkeypatch.setattr("ddecont.models.swarm.curves.swarm_curve", flaky)
    rc, _, err = _run(capsys, "--out", str(tmp_path), "--no-progress")
    assert rc == 1 and "warning: rotating-hopf not computed" in err
    assert (tmp_path / "stability_diagram.png").exists()


def test_parser_lists_diagram():
    sub = build_parser()._subparsers._group_actions[0]
    assert "diagram" in sub.choices

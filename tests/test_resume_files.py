"""Damaged resume files (issue "Hardening"): recomputed, the user told on stderr, never trusted.

The recomputed values are checked against the closed-form synthetic curves of
``_diagram_synthetic`` (diagram) and against a run from an empty file (transitions cache).
"""

import json
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))

from _diagram_synthetic import synthetic_curve  # noqa: E402

from ddecont.models.swarm import diagram as dg  # noqa: E402

KIND = "ring-hopf"


def _counting(calls):
    def f(kind, *a, **k):
        calls.append(kind)
        return synthetic_curve(kind, *a, **k)
    return f


@pytest.fixture
def first_run(tmp_path):
    calls = []
    d = dg.stability_diagram(curve_function=_counting(calls), out=tmp_path, progress=False,
                             kinds=[KIND])
    return tmp_path, d


DAMAGED = {
    "list": lambda rec: "[1, 2, 3]",
    "curve-null": lambda rec: json.dumps(dict(rec, curve=None)),
    "no-request": lambda rec: json.dumps({"curve": None}),
    "numbers-lines": lambda rec: "1\n2\n3\n",
    "truncated": lambda rec: json.dumps(rec)[:50],
    "points-not-objects": lambda rec: json.dumps(dict(rec, curve={"points": [1, 2]})),
    "points-not-list": lambda rec: json.dumps(dict(rec, curve={"points": 5})),
}


@pytest.mark.parametrize("case", sorted(DAMAGED))
def test_damaged_diagram_resume_file_is_recomputed_and_reported(case, first_run, capsys):
    out, d1 = first_run
    path = out / "curves" / f"{KIND}.json"
    rec = json.loads(path.read_text())
    path.write_text(DAMAGED[case](rec))
    calls = []
    d2 = dg.stability_diagram(curve_function=_counting(calls), out=out, resume=True,
                              progress=False, kinds=[KIND])
    err = capsys.readouterr().err
    assert calls == [KIND]                       # recomputed ...
    assert "damaged resume file" in err and str(path) in err  # ... and the user told
    assert d2.curves[KIND] == d1.curves[KIND]    # the same closed-form curve as the first run
    assert json.loads(path.read_text())["curve"] == json.loads(json.dumps(d1.curves[KIND]))


def test_resume_file_of_other_parameters_is_recomputed_silently(first_run, capsys):
    out, _ = first_run
    calls = []
    dg.stability_diagram(curve_function=_counting(calls), out=out, resume=True, m=2.0,
                         progress=False, kinds=[KIND])
    assert calls == [KIND] and "warning" not in capsys.readouterr().err


def test_resume_file_that_is_a_folder_is_refused(first_run):
    out, _ = first_run
    path = out / "curves" / f"{KIND}.json"
    path.unlink()
    path.mkdir()
    with pytest.raises(OSError, match="folder"):
        dg.stability_diagram(curve_function=synthetic_curve, out=out, resume=True,
                             progress=False, kinds=[KIND])


# ------------------------------------------------------------------ transitions / sweeps
def _runner(out):
    from ddecont.simulate.transitions import TransitionRuns

    p = {"a": 3.0, "N": 6, "seed": 0, "m": 1.0, "alpha": 1.0, "beta": 1.0, "t_end": 5.0,
         "growth_t_end": 5.0}
    return TransitionRuns("ring", "classify", p, False, out, None)


def _good_record(tau=1.5):
    from ddecont.simulate.sweep import point_key

    point = {"state": "ring", "a": 3.0, "N": 6, "mean_field": False, "seed": 0, "m": 1.0,
             "alpha": 1.0, "beta": 1.0, "t_end": 5.0, "tau": tau}
    return {"key": point_key(dict(point, method="classify")), "status": "ok",
            "method": "classify", "point": point,
            "result": {"final_state": "ring", "growth_rate": -0.5, "growth_rate_stderr": 0.1,
                       "simulated_time": 5.0, "returned": True}}


def test_transitions_resume_drops_bad_records_and_tells(tmp_path, capsys):
    out = tmp_path / "t.jsonl"
    good = _good_record()
    no_result = dict(_good_record(1.6))
    no_result.pop("result")
    null_result = dict(_good_record(1.7), result=None)
    bad_types = dict(_good_record(1.8), result={"final_state": 3, "returned": "yes"})
    lines = ["1", "2", "[1, 2, 3]", json.dumps(no_result), json.dumps(null_result),
             json.dumps(bad_types), "{not json", json.dumps(good)]
    out.write_text("\n".join(lines) + "\n")
    r = _runner(out)
    err = capsys.readouterr().err
    assert list(r.cache) == [good["key"]]        # only the well-formed run is reused
    assert "damaged" in err and str(out) in err
    assert "{not json" not in out.read_text()    # the unparsable line was cut (atomically)


def test_transitions_resume_of_a_device_is_refused():
    from ddecont._io import OutputError

    with pytest.raises(OutputError, match="device"):
        _runner("/dev/zero")


def test_sweep_results_skip_non_records(tmp_path, capsys):
    from ddecont.simulate.sweep import read_results

    path = tmp_path / "r.jsonl"
    good = {"key": "k", "status": "ok"}
    path.write_text("\n".join(["1", '{"key": 3}', "garbage", json.dumps(good)]) + '\n{"ke')
    assert read_results(path) == [good]
    err = capsys.readouterr().err
    assert "3 damaged result record(s)" in err   # the torn last line is not "damage"


def test_branch_file_validated(tmp_path):
    from ddecont.continuation.branch import Branch

    for text in ("[1, 2, 3]", '{"format": null}', "", "{"):
        (tmp_path / "b.json").write_text(text)
        with pytest.raises(ValueError, match="not a valid branch file"):
            Branch.load(tmp_path / "b.json")


def test_diagram_file_validated(tmp_path):
    for text in ("[1, 2, 3]", '{"curves": null}', "{"):
        (tmp_path / "d.json").write_text(text)
        with pytest.raises(ValueError, match="not a valid diagram file"):
            dg.StabilityDiagram.load(tmp_path / "d.json")

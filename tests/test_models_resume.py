"""Resume files of ``curve hopf|fold --model`` and ``model equilibria`` (issue 10, item 4:
"long runs save as they go and --resume").

Every result is checked twice: equal to a run without a resume file, and against the
closed forms (Hayes' fold line ``b = -a`` and Hopf curve ``a = w cot w``,
``b = -w / sin w``; the implicit equilibrium equation ``mu + 2 x - x^3 = 0``).
"""

import hashlib
import json

import numpy as np
import pytest

from ddecont.cli import main
from ddecont.models.curves import model_curves
from ddecont.models.equilibria import equilibria
from ddecont.models.file import DDEModel

HAYES = "examples/models/hayes.toml"
BOX = ((-1.0, 2.0), (-3.0, 1.0))
S_MODEL = """
variables = ["x"]
parameters = { mu = 0.0, tau = 1.0 }
equations = ["-x(t) + mu + 3*x(t - tau) - x(t)**3"]
"""


def _hayes(kind, resume=None, messages=None):
    m = DDEModel.from_toml(HAYES)
    return model_curves(m, kind, "a", "b", *BOX, resume=resume,
                        progress=None if messages is None else messages.append)


@pytest.fixture(scope="module")
def fresh_hopf():
    return _hayes("hopf").to_dict()


def _check_hayes_hopf(d):
    assert d["curves"]
    for c in d["curves"]:
        for r in c["points"]:
            w = r["omega"]
            if w > 1e-6:
                assert abs(r["a"] - w / np.tan(w)) < 1e-9 and abs(r["b"] + w / np.sin(w)) < 1e-9


def test_curves_resume_reuses_every_finished_curve(tmp_path, fresh_hopf):
    path = tmp_path / "hopf.jsonl"
    first = []
    d1 = _hayes("hopf", path, first).to_dict()
    assert d1 == fresh_hopf
    _check_hayes_hopf(d1)
    lines = [json.loads(x) for x in path.read_text().splitlines()]
    assert lines[0]["format"] == "ddecont.resume/1"
    assert lines[0]["request"]["kind"] == "hopf" and lines[0]["request"]["free"] == ["a", "b"]
    assert [x["record"] for x in lines[1:]] == (["starts"] + ["curve"] * len(d1["curves"])
                                                 + ["isola_starts"])
    again = []
    d2 = _hayes("hopf", path, again).to_dict()
    assert d2 == fresh_hopf
    assert any("resuming from" in m for m in again)
    assert not any("hopf curve" in m or "point(s) on the line" in m for m in again)
    assert any("hopf curve 0" in m for m in first)
    assert len(path.read_text().splitlines()) == len(lines)  # nothing appended


def test_interrupted_run_recomputes_only_what_is_missing(tmp_path, capsys):
    path = tmp_path / "fold.jsonl"
    fresh = _hayes("fold", path).to_dict()
    for c in fresh["curves"]:
        assert all(abs(r["b"] + r["a"]) < 1e-10 for r in c["points"])
    lines = path.read_text().splitlines()
    # killed while writing the first curve: header, starts, and a torn line
    path.write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][:40])
    capsys.readouterr()
    msgs = []
    assert _hayes("fold", path, msgs).to_dict() == fresh
    assert "warning" not in capsys.readouterr().err      # a torn last line is no damage
    assert any("fold curve 0" in m for m in msgs)        # the curve was recomputed ...
    assert not any("point(s) on the line" in m for m in msgs)  # ... the starts were not
    assert path.read_text().splitlines() == lines


@pytest.mark.parametrize("damage", ["not json {", '{"record": "curve", "curve": {"index": 0}}',
                                    '[1, 2]', '{"record": "other"}'])
def test_damaged_record_is_recomputed_with_one_warning(tmp_path, capsys, damage):
    path = tmp_path / "fold.jsonl"
    fresh = _hayes("fold", path).to_dict()
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:2] + [damage] + lines[2:]) + "\n")
    capsys.readouterr()
    assert _hayes("fold", path).to_dict() == fresh
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "damaged record" in err[0] and str(path) in err[0]
    assert path.read_text().splitlines() == lines        # rewritten without it


def test_resume_file_of_another_request_or_no_resume_file_is_refused(tmp_path):
    path = tmp_path / "fold.jsonl"
    _hayes("fold", path)
    before = path.read_text()
    m = DDEModel.from_toml(HAYES)
    with pytest.raises(ValueError, match="another request .*box"):
        model_curves(m, "fold", "a", "b", (-1.0, 2.5), BOX[1], resume=path)
    with pytest.raises(ValueError, match="another request .*kind"):
        _hayes("hopf", path)
    other = DDEModel.from_string(open(HAYES).read().replace("b = 0.5", "b = 0.25"))
    with pytest.raises(ValueError, match="another request .*model"):
        model_curves(other, "fold", "a", "b", *BOX, resume=path)
    assert path.read_text() == before                    # never overwritten
    stranger = tmp_path / "other.jsonl"
    stranger.write_text('{"key": 1}\n')
    with pytest.raises(ValueError, match="not a ddecont resume file"):
        _hayes("fold", stranger)
    folder = tmp_path / "dir"
    folder.mkdir()
    with pytest.raises(OSError, match="folder"):
        _hayes("fold", folder)


def test_cli_resume_same_json_and_errors(tmp_path, capsys):
    path = tmp_path / "c.jsonl"
    argv = ["curve", "fold", "--model", HAYES, "--free", "a", "b", "--range", "a", "-1", "2",
            "--range", "b", "-3", "1", "--json", "--quiet"]
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(argv + ["--resume", str(path)]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    header = json.loads(path.read_text().splitlines()[0])
    assert header["request"]["model_sha256"] == hashlib.sha256(open(HAYES, "rb").read()).hexdigest()
    assert main(argv + ["--resume", str(path)]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    bad = argv.copy()
    bad[bad.index("2")] = "3"                            # another box
    assert main(bad + ["--resume", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "another request" in err[0]
    assert main(["curve", "ring-hopf", "--a-min", "1", "--a-max", "2",
                 "--resume", str(path)]) == 2
    assert "--resume applies only with --model" in capsys.readouterr().err


def test_equilibria_resume(tmp_path, capsys):
    m = DDEModel.from_string(S_MODEL)
    fresh = equilibria(m, "mu", (-2.0, 2.0)).to_dict()
    path = tmp_path / "eq.jsonl"
    msgs = []
    assert equilibria(m, "mu", (-2.0, 2.0), resume=path, progress=msgs.append).to_dict() == fresh
    assert any("branch b0 from" in x for x in msgs)
    for p in fresh["points"]:                            # the implicit equation
        assert abs(p["mu"] + 2 * p["x"] - p["x"] ** 3) < 1e-9
    msgs = []
    assert equilibria(m, "mu", (-2.0, 2.0), resume=path, progress=msgs.append).to_dict() == fresh
    assert not any("branch b0 from" in x for x in msgs) and any("resuming" in x for x in msgs)
    lines = path.read_text().splitlines()
    assert [json.loads(x)["record"] for x in lines[1:]] == ["branch"] * len(fresh["branches"])
    path.write_text(lines[0] + "\n" + lines[1].replace('"unstable": [', '"unstable": [-1, ')
                    + "\n")
    capsys.readouterr()
    assert equilibria(m, "mu", (-2.0, 2.0), resume=path).to_dict() == fresh
    assert "1 damaged record" in capsys.readouterr().err
    with pytest.raises(ValueError, match="another request .*range"):
        equilibria(m, "mu", (-2.0, 1.0), resume=path)
    with pytest.raises(ValueError, match="another request .*guesses"):
        equilibria(m, "mu", (-2.0, 2.0), resume=path, guesses=[{"x": 1.0}])


def test_cli_equilibria_resume(tmp_path, capsys):
    path = tmp_path / "e.jsonl"
    argv = ["model", "equilibria", "examples/models/hutchinson.toml", "--free", "tau",
            "--range", "tau", "0.5", "3", "--json"]
    assert main(argv + ["--quiet"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(argv + ["--resume", str(path)]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    assert main(argv + ["--resume", str(path)]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out) == plain and "resuming from" in out.err
    hopf = [s for s in plain["special_points"] if s["type"] == "hopf"]
    assert hopf and all(abs(s["tau"] - np.pi / 2) < 1e-8 for s in hopf)  # r tau = pi/2, r = 1

"""``ddecont points``: the JSON contract, the text summary and the exit codes."""

import json
import subprocess
import sys

import mpmath
import pytest

from ddecont.cli import SUBCOMMANDS, main


@pytest.fixture(scope="module")
def out_json():
    import contextlib
    import io
    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        rc = main(["points", "--json", "--digits", "32"])
    return rc, buf.getvalue(), err.getvalue()


def test_registered():
    assert "points" in SUBCOMMANDS


def test_json_contract(out_json):
    rc, out, err = out_json
    assert rc == 0
    d = json.loads(out)  # exactly one JSON object on stdout
    assert set(d) >= {"points", "params", "digits"} and d["digits"] == 32
    assert d["params"] == {"m": 1.0, "alpha": 1.0, "beta": 1.0, "a_min": 0.5, "a_max": 5.0,
                           "tau_max": 4.5, "branch": 0}
    assert "refining" in err  # progress goes to stderr
    types = sorted(p["type"] for p in d["points"])
    assert types == ["double-hopf", "turning-point", "zero-hopf"]
    for p in d["points"]:
        assert {"type", "a", "tau", "curve", "curves", "residual", "verified", "reasons",
                "axis_roots", "unstable_sides", "conditions"} <= set(p)
        assert p["verified"] is True and p["residual"] < 1e-27
        for key in ("a", "tau") + (("Omega",) if p["state"] == "rotating" else ()):
            assert isinstance(p[key], str)
            digits = p[key].split("e")[0].replace("-", "").replace(".", "").lstrip("0")
            assert len(digits) == 32, (key, p[key])
        for w in p.get("omegas", []):
            assert isinstance(w, str) and len(w.replace("-", "").replace(".", "").lstrip("0")) == 32
        for r in p["axis_roots"]:
            assert isinstance(r["re"], str) and isinstance(r["im"], str)
            assert r["multiplicity"] >= 1
        for s in p["unstable_sides"]:
            assert isinstance(s["unstable"], int) and set(s) >= {"side", "da", "dtau"}
    zh = next(p for p in d["points"] if p["type"] == "zero-hopf")
    with mpmath.workdps(40):
        assert abs(mpmath.mpf(zh["a"]) - (2 + mpmath.sqrt(2)) / 4) < mpmath.mpf(10) ** -32 / 2
        assert abs(mpmath.mpf(zh["Omega"]) - (1 + mpmath.sqrt(2)) / 2) < mpmath.mpf(10) ** -31 / 2


def test_text_summary(capsys):
    rc = main(["points", "--quiet", "--a-min", "0.8", "--a-max", "0.9", "--digits", "20"])
    out = capsys.readouterr()
    assert rc == 0 and out.err == ""
    assert "zero-hopf on rotating-saddle-node, rotating-double-hopf (verified)" in out.out
    assert "turning-point on rotating-saddle-node (verified)" in out.out
    assert "a = 0.85355339059327376220" in out.out


@pytest.mark.parametrize("argv, word", [
    (["--digits", "5"], "digits"), (["--digits", "abc"], "digits"),
    (["--a-min", "3", "--a-max", "2"], "a_min"), (["--m", "-1"], "'m'"),
    (["--tau-max", "0"], "tau_max"), (["--branch", "x"], "branch")])
def test_bad_input_exits_2_with_one_line(capsys, argv, word):
    assert main(["points", "--quiet"] + argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ddecont points: error:") and word in err and "\n" not in err


def test_console_exit_code():
    r = subprocess.run([sys.executable, "-m", "ddecont", "points", "--digits", "7"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0 and "digits" in r.stderr


def test_points_with_a_model_file_finds_the_hayes_bogdanov_takens_point(capsys):
    """`ddecont points --model FILE`: BT point of lam - a - b e^{-lam tau} at (1/tau, -1/tau), tau = 1."""
    import json
    import os

    import mpmath

    from ddecont.cli import main

    model = os.path.join(os.path.dirname(__file__), os.pardir, "examples", "models", "hayes.toml")
    rc = main(["points", "--model", model, "--free", "a", "b", "--range", "a", "-2", "1.5",
               "--p2-min", "-5", "--p2-max", "0", "--n", "7", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    bt = [p for p in out["points"] if p["type"] == "bogdanov-takens"]
    assert bt
    # decimal strings carry all D = 30 significant digits, as for the swarm's points
    for key in ("a", "b"):
        assert len(bt[0][key].lstrip("-").replace(".", "").lstrip("0")) == 30, bt[0][key]
    with mpmath.workdps(40):
        assert abs(mpmath.mpf(bt[0]["a"]) - 1) < mpmath.mpf("1e-25")
        assert abs(mpmath.mpf(bt[0]["b"]) + 1) < mpmath.mpf("1e-25")

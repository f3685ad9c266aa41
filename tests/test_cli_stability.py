"""``ddecont stability``: JSON contract, text, exit codes, maps and --out."""

import json
import math

import numpy as np
import pytest

from ddecont.cli import main


def run(capsys, *argv):
    rc = main(["stability", *argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_point_json_keys_and_values(capsys):
    rc, out, _ = run(capsys, "--state", "ring", "--a", "3.243", "--tau", "1.6", "--json")
    assert rc == 0
    d = json.loads(out)
    for k in ("stable", "unstable", "rightmost", "families", "reason", "a", "tau", "m", "alpha",
              "beta", "marginal"):
        assert k in d
    assert d["stable"] is False and d["unstable"] == 1 and d["rightmost"][0] > 0
    assert set(d["families"]) == {"first-harmonic", "other-harmonics"}
    assert d["families"]["other-harmonics"]["status"] == "proved"
    rc, out, _ = run(capsys, "--state", "rotating", "--a", "3.5", "--tau", "2", "--json")
    d = json.loads(out)
    # Omega solves Eq. (8), R is Eq. (9)
    W, tau = d["Omega"], 2.0
    assert abs(W**2 - 3.5 * (1 - math.cos(W * tau))) < 1e-12
    assert abs(d["R"] ** 2 - (1 - 3.5 * math.sin(W * tau) / W) / W**2) < 1e-12
    assert d["stable"] is True and set(d["families"]) == {"nonhomogeneous", "homogeneous"}


def test_point_text(capsys):
    rc, out, _ = run(capsys, "--state", "ring", "--a", "3.243", "--tau", "1.5")
    assert rc == 0 and out.startswith("STABLE") and "Eq. (6)" in out


@pytest.mark.parametrize("argv,needle", [
    (["--state", "rotating", "--a", "1", "--tau", "1"], "a*tau^2/m > 2"),
    (["--state", "ring", "--a", "-2", "--tau", "1"], "'a'"),
    (["--state", "ring", "--a", "2", "--tau", "abc"], "'tau'"),
    (["--state", "ring", "--a", "2", "--tau", "1", "--m", "0"], "'m'"),
    (["--state", "swirl", "--a", "2", "--tau", "1"], "'state'"),
    (["--state", "ring", "--tau", "1"], "'a'"),
    (["--state", "rotating", "--a", "2", "--tau", "3", "--branch", "x"], "'branch'"),
    (["--state", "ring", "--grid", "1", "2", "0", "1", "2", "3"], "'NA'"),
    (["--state", "ring", "--grid", "1", "2", "3", "1", "-2", "3"], "'tau stop'"),
    (["--state", "ring", "--a", "1", "--grid", "1", "2", "3", "1", "2", "3"], "'a'"),
])
def test_bad_input_exit_2_one_line(capsys, argv, needle):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


def test_grid_json_matches_point_calls(capsys, tmp_path):
    rc, out, _ = run(capsys, "--state", "rotating", "--grid", "1", "5", "3", "0.8", "2", "3",
                     "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["a"] == [1.0, 3.0, 5.0] and np.allclose(d["tau"], [0.8, 1.4, 2.0])
    assert len(d["unstable"]) == 3 and all(len(r) == 3 for r in d["unstable"])
    for i, a in enumerate(d["a"]):
        for j, tau in enumerate(d["tau"]):
            rc, o, e = run(capsys, "--state", "rotating", "--a", str(a), "--tau", repr(tau),
                           "--json")
            if rc == 2:  # absent state: null in the map
                assert "rotating state" in e and d["unstable"][i][j] is None
            else:
                assert json.loads(o)["unstable"] == d["unstable"][i][j]
    assert any(v is None for row in d["unstable"] for v in row)


def test_grid_out_json_and_png(capsys, tmp_path):
    f = tmp_path / "ring.json"
    rc, out, _ = run(capsys, "--state", "ring", "--grid", "2", "4", "2", "1", "2", "2",
                     "--out", str(f))
    assert rc == 0 and "2 x 2 grid" in out
    d = json.loads(f.read_text())
    assert d["state"] == "ring" and len(d["unstable"]) == 2
    png = tmp_path / "ring.png"
    rc, _, _ = run(capsys, "--state", "ring", "--grid", "2", "4", "2", "1", "2", "2",
                   "--out", str(png))
    assert rc == 0 and png.read_bytes()[:4] == b"\x89PNG"
    assert json.loads(png.with_suffix(".json").read_text())["unstable"] == d["unstable"]

"""``ddecont simulate`` and ``ddecont plot-sim``."""

import json

import numpy as np
import pytest

import ddecont.cli as cli


@pytest.fixture(autouse=True)
def only_our_subcommands(monkeypatch):
    # other subcommands are written elsewhere; exercise main() with ours alone
    monkeypatch.setattr(cli, "SUBCOMMANDS", ["simulate", "plot_sim"])


BASE = ["simulate", "--state", "ring", "--a", "3.243", "--tau", "1.65", "--N", "20",
        "--t-end", "30", "--mean-field"]


def test_json_is_one_object_with_the_keys(capsys):
    assert cli.main(BASE + ["--json", "--seed", "3"]) == 0
    out = capsys.readouterr().out
    d = json.loads(out)
    for key in ("growth_rate", "peak_frequency", "final_state", "agent_steps_per_second",
                "a", "tau", "N", "t_end", "dt", "seed", "noise", "mean_field", "m", "alpha",
                "beta"):
        assert key in d
    assert d["a"] == 3.243 and d["N"] == 20 and d["seed"] == 3 and d["mean_field"] is True


@pytest.mark.parametrize("extra, word", [
    (["--N", "1"], "N"), (["--dt", "0"], "dt"), (["--t-end", "-1"], "t_end"),
    (["--dt", "abc"], "dt"), (["--noise", "-1"], "noise"),
])
def test_bad_input_exit_code_2(capsys, extra, word):
    assert cli.main(BASE + extra) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_state_that_does_not_exist(capsys):
    argv = ["simulate", "--state", "rotating", "--a", "1", "--tau", "0.5", "--N", "10",
            "--t-end", "1"]
    assert cli.main(argv) == 2
    assert "rotating state" in capsys.readouterr().err


def test_out_and_plot_sim(tmp_path, capsys):
    npz = tmp_path / "run.npz"
    png = tmp_path / "run.png"
    assert cli.main(BASE + ["--out", str(npz), "--snapshots", "3"]) == 0
    with np.load(npz) as z:
        assert z["snap_state"].shape == (3, 4, 20)
        assert "obs_polarization" in z.files
    assert cli.main(["plot-sim", str(npz), "--out", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cli.main(["plot-sim", str(tmp_path / "missing.npz")]) == 2

"""`model normal-form` and `model stability` / `stability --model` under hostile input, and
the one flag set of the `model` actions (``--quiet`` everywhere).

Every bad number, digit count, root count, parameter or delay exits 2 with one stderr line
naming the problem, no traceback and nothing on stdout.  Where a command runs, its numbers
are checked against closed forms: Hutchinson's linearisation ``lam = -r exp(-lam tau)``
has ``lam = W_0(-r tau) / tau`` rightmost (Lambert W), and its Hopf point ``r tau = pi/2``.
"""

import json
import math

import pytest
from scipy.special import lambertw

from ddecont.cli import build_parser, main
from ddecont.models.file import DDEModel
from ddecont.models.normal_form import first_lyapunov, orbit_estimate, refine_hopf
from ddecont.models.parse import ModelError

HUTCH = "examples/models/hutchinson.toml"
NF = ["model", "normal-form", HUTCH, "--free", "r", "--omega", "1.5", "--set", "r=1.4"]
MST = ["model", "stability", HUTCH]
ST = ["stability", "--model", HUTCH]

BAD = {
    # --omega: non-finite, not positive, out of range
    "omega-nan": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "nan"], "--omega"),
    "omega-inf": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "inf"], "--omega"),
    "omega-minus-inf": (["model", "normal-form", HUTCH, "--free", "r", "--omega=-inf"],
                        "--omega"),
    "omega-0": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "0"], "positive"),
    "omega-1e308": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "1e308"],
                    "--omega"),
    "omega-1e-300": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "1e-300"],
                     "--omega"),
    # --digits: 0, negative, below the double precision, huge
    "digits-0": (NF + ["--digits", "0"], "--digits"),
    "digits-negative": (NF + ["--digits", "-5"], "--digits"),
    "digits-14": (NF + ["--digits", "14"], "--digits"),
    "digits-1001": (NF + ["--digits", "1001"], "--digits"),
    "digits-10000": (NF + ["--digits", "10000"], "--digits"),
    # --dmu: non-finite, huge, or a delay pushed below zero
    "dmu-nan": (NF + ["--dmu", "nan"], "--dmu"),
    "dmu-inf": (NF + ["--dmu", "inf"], "--dmu"),
    "dmu-1e300": (NF + ["--dmu", "1e300"], "--dmu"),
    "dmu-negative-delay": (["model", "normal-form", HUTCH, "--free", "tau", "--omega", "1.5",
                            "--dmu", "-5"], "tau = -3.4292 is not a valid value"),
    # --set: unknown, delay 0 or negative, NaN/inf, a division by zero at the equilibrium
    "nf-set-unknown": (NF + ["--set", "q=1"], "unknown parameter 'q'"),
    "nf-set-delay-0": (NF + ["--set", "tau=0"], "delay tau must be positive"),
    "nf-set-delay-negative": (NF + ["--set", "tau=-1"], "delay tau must be positive"),
    "nf-set-nan": (NF + ["--set", "tau=nan"], "'tau' must be finite"),
    "nf-set-inf": (NF + ["--set", "K=inf"], "'K' must be finite"),
    "nf-set-not-a-number": (NF + ["--set", "K=abc"], "--set K"),
    "nf-set-K-0": (NF + ["--set", "K=0"], "not defined at the equilibrium"),
    "nf-free-unknown": (["model", "normal-form", HUTCH, "--free", "q", "--omega", "1.5"],
                        "not a parameter"),
    # a free parameter the linearisation does not depend on: no Hopf point to find
    "nf-no-hopf-point": (["model", "normal-form", HUTCH, "--free", "K", "--omega", "1"],
                         "no Hopf point found near omega = 1, K = 1"),
    # model stability and stability --model: --n-roots and --set
    "mst-n-roots-0": (MST + ["--n-roots", "0"], "n-roots"),
    "mst-n-roots-negative": (MST + ["--n-roots", "-3"], "n-roots"),
    "mst-n-roots-1e6": (MST + ["--n-roots", "1000000"], "n-roots"),
    "mst-set-unknown": (MST + ["--set", "q=1"], "unknown parameter 'q'"),
    "mst-set-delay-0": (MST + ["--set", "tau=0"], "delay tau must be positive"),
    "mst-set-delay-negative": (MST + ["--set", "tau=-1"], "delay tau must be positive"),
    "mst-set-nan": (MST + ["--set", "tau=nan"], "'tau' must be finite"),
    "mst-set-inf": (MST + ["--set", "r=inf"], "'r' must be finite"),
    "mst-set-K-0": (MST + ["--set", "K=0"], "not defined at the equilibrium"),
    "st-n-roots-0": (ST + ["--n-roots", "0"], "n-roots"),
    "st-n-roots-1e6": (ST + ["--n-roots", "1000000"], "n-roots"),
    "st-set-unknown": (ST + ["--set", "q=1"], "unknown parameter 'q'"),
    "st-set-delay-0": (ST + ["--set", "tau=0"], "delay tau must be positive"),
    "st-set-inf": (ST + ["--set", "tau=inf"], "'tau' must be finite"),
    "st-set-nan": (ST + ["--set", "r=nan"], "'r' must be finite"),
    # not numbers at all: one line naming the flag, not argparse's usage block
    "omega-text": (["model", "normal-form", HUTCH, "--free", "r", "--omega", "abc"],
                   "--omega expects a number"),
    "digits-fraction": (NF + ["--digits", "1.5"], "--digits expects an integer"),
    "dmu-text": (NF + ["--dmu", "x"], "--dmu expects a number"),
    "mst-n-roots-fraction": (MST + ["--n-roots", "1.5"], "--n-roots expects an integer"),
    "st-n-roots-text": (ST + ["--n-roots", "abc"], "--n-roots expects an integer"),
    "curve-n-fraction": (["model", "curve", "hopf", HUTCH, "--free", "r", "tau", "--range", "r",
                          "0.5", "2", "--n", "2.5", "--quiet"], "--n expects an integer"),
    "curve-p2-max-text": (["curve", "hopf", "--model", HUTCH, "--free", "r", "tau", "--range",
                           "r", "0.5", "2", "--p2-max", "x", "--quiet"], "--p2-max expects"),
    "curve-isola-grid-text": (["model", "curve", "hopf", HUTCH, "--free", "r", "tau", "--range",
                               "r", "0.5", "2", "--isola-grid", "q", "--quiet"],
                              "--isola-grid expects an integer"),
    "points-digits-fraction": (["model", "points", "hopf", HUTCH, "--free", "r", "tau",
                                "--range", "r", "0.5", "2", "--digits", "3.0", "--quiet"],
                               "--digits expects an integer"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exits_2_with_one_line(case, capsys):
    argv, word = BAD[case]
    assert main(argv) == 2
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert cap.out == "" and "Traceback" not in err and len(err.splitlines()) == 1, err
    assert "error:" in err and word in err, err


def test_api_refuses_what_the_cli_refuses():
    m = DDEModel.from_toml(HUTCH)
    with pytest.raises(ValueError, match="omega"):
        refine_hopf(m, {"r": 1.4}, float("inf"), "r")
    with pytest.raises(ValueError, match="dps"):
        refine_hopf(m, {"r": 1.4}, 1.5, "r", dps=5)
    nf = first_lyapunov(m, {"tau": math.pi / 2}, 1.0, parameter="tau")   # r = 1: r tau = pi/2
    for bad in (float("nan"), float("inf"), 1e300):
        with pytest.raises(ValueError, match="dmu"):
            orbit_estimate(m, nf, bad)
    with pytest.raises(ModelError, match="delay tau must be positive"):
        orbit_estimate(m, nf, -2.0)
    # a valid dmu: Wright's eps^2 = 40 dmu_alpha / (3 pi - 2), alpha = r tau (r = 1: the
    # time scale cancels in Re lam'(tau) / Re c1), x = K (1 + y)
    est = orbit_estimate(m, nf, 0.01)
    assert est.exists and est.amplitude[0] / 2 == pytest.approx(
        math.sqrt(40 * 0.01 / (3 * math.pi - 2)), rel=1e-10)


def _commands(parser):
    """``{name: subparser}`` of an argparse parser (its one subparsers action)."""
    return parser._subparsers._group_actions[0].choices


def _model_actions():
    return _commands(_commands(build_parser())["model"])


def test_every_model_action_and_stability_take_quiet():
    """One flag set: --quiet and --json on every `model` action and on `stability`."""
    actions = _model_actions()
    assert {"stability", "equilibria", "curve", "points", "derive", "normal-form",
            "orbits"} <= set(actions)
    for name, p in actions.items():
        flags = set(p._option_string_actions)
        assert {"--quiet", "--json"} <= flags, name
    stab = _commands(build_parser())["stability"]
    assert "--quiet" in stab._option_string_actions


@pytest.mark.parametrize("argv", [MST, ST])
def test_stability_model_quiet_same_numbers(argv, capsys):
    """--quiet changes no number: the rightmost pair is W_0(-r tau)/tau (and conjugate)."""
    outs = []
    for extra in ([], ["--quiet"]):
        assert main(argv + ["--set", "r=1.2", "--set", "tau=0.9", "--json"] + extra) == 0
        cap = capsys.readouterr()
        outs.append(cap.out)
    assert outs[0] == outs[1]
    out = json.loads(outs[1])
    want = lambertw(-1.2 * 0.9, 0) / 0.9
    got = sorted((complex(*z) for z in out["rightmost"]), key=lambda z: z.imag)
    assert got[1] == pytest.approx(complex(want.real, abs(want.imag)), abs=1e-10)
    assert got[0] == pytest.approx(complex(want.real, -abs(want.imag)), abs=1e-10)
    assert out["stable"] is (1.2 * 0.9 < math.pi / 2) and out["unstable"] == 0


def test_stability_model_out_quiet_silences_the_wrote_line(tmp_path, capsys):
    for quiet in (False, True):
        f = tmp_path / f"s{int(quiet)}.json"
        assert main(ST + ["--set", "r=2", "--out", str(f)] + (["--quiet"] if quiet else [])) == 0
        err = capsys.readouterr().err
        assert ("wrote" in err) is not quiet
        res = json.loads(f.read_text())
        # r tau = 2 > pi/2: one unstable pair, Re W_0(-2) > 0
        assert res["unstable"] == 2 and not res["stable"]
        assert max(z[0] for z in res["rightmost"]) == pytest.approx(lambertw(-2.0, 0).real,
                                                                    abs=1e-10)


def test_stability_map_quiet_has_no_progress_bar(capsys):
    """A 20 x 20 ring map (400 points) shows its progress bar unless --quiet; same counts."""
    argv = ["stability", "--state", "ring", "--grid", "0.5", "1", "20", "1", "2", "20", "--json"]
    assert main(argv) == 0
    loud = capsys.readouterr()
    assert main(argv + ["--quiet"]) == 0
    quiet = capsys.readouterr()
    assert loud.err.strip() and quiet.err == ""
    assert loud.out == quiet.out


@pytest.mark.parametrize("argv", [
    ["model", "derive", HUTCH, "--json", "--quiet"],
    NF + ["--json", "--quiet"],
])
def test_quiet_accepted_where_there_is_nothing_to_silence(argv, capsys):
    assert main(argv) == 0
    cap = capsys.readouterr()
    assert cap.err == ""
    out = json.loads(cap.out)
    if "normal-form" in argv:     # Hutchinson at K = 1 is Wright's: r = omega = pi/2
        l1 = -2 * (3 * math.pi - 2) / (5 * (4 + math.pi ** 2))
        assert out["l1"] == pytest.approx(l1, rel=1e-12)
        assert float(out["hopf"]["mp"]["r"]) == pytest.approx(math.pi / 2, rel=1e-15)
    else:    # y' = -r y(t - tau) about x = K (the file's comment, by hand)
        import sympy as sp
        lam, r, tau = sp.symbols("lam r tau")
        det = sp.sympify(out["determinant"], locals={"lam": lam, "r": r, "tau": tau})
        assert sp.simplify(det - (lam + r * sp.exp(-lam * tau))) == 0
        assert out["equilibrium"] == {"x": "K"}

"""``ddecont simulate --model FILE``: any model file, integrated by the engine's RK4
(:mod:`ddecont.periodic.integrate`), checked against independent values.

* the linear DDE ``x' = -k x(t - tau)`` from the constant history 1: the method of steps gives
  ``x = 1 - k t + k^2 (t - tau)^2 / 2 - k^3 (t - 2 tau)^3 / 6 + ...`` (a polynomial of degree
  ``j`` on ``[(j-1) tau, j tau]``), so the scheme (Simpson-exact RK4, cubic Hermite history) is
  exact to round-off on ``[0, 3 tau]`` and of fourth order after;
* the growth rate and frequency of a small perturbation of the equilibrium against the rightmost
  characteristic root of ``ddecont stability --model`` (Chebyshev collocation and Newton on
  ``det Delta``: another method): Hutchinson's equation about ``x* = K != 0`` (nonlinear, a
  complex pair), Hayes' equation (a real root) and a two-delay model.
"""

import json
import math

import numpy as np
import pytest

from ddecont.cli import main
from ddecont.models.analysis import stability
from ddecont.models.file import DDEModel
from ddecont.simulate.model_run import simulate_model

LINEAR = """
name = "linear"
variables = ["x"]
parameters = { k = 0.7, tau = 1.0 }
equations = ["-k*x(t - tau)"]
equilibrium = { x = 0 }
"""
K, TAU = 0.7, 1.0


def steps_solution(t, order):
    """Method of steps from ``x = 1`` on ``t <= 0``: ``sum_j (-k)^j (t - (j-1) tau)_+^j / j!``."""
    return sum((-K) ** j * np.clip(t - (j - 1) * TAU, 0, None) ** j / math.factorial(j)
               for j in range(order + 1))


@pytest.fixture(scope="module")
def linear():
    return DDEModel.from_string(LINEAR)


def test_method_of_steps_is_reproduced_to_round_off(linear):
    r = simulate_model(linear, t_end=3 * TAU, dt=0.05, perturbation=0, initial={"x": 1.0})
    assert r.history == {"x": 1.0} and r.equilibrium == {"x": 0.0}
    sel = r.t >= 0
    assert np.max(np.abs(r.x[sel, 0] - steps_solution(r.t[sel], 3))) < 1e-13
    assert r.final["x"] == pytest.approx(1 - 3 * K + 2 * K**2 - K**3 / 6, abs=1e-13)


def test_fourth_order_beyond_the_polynomial_pieces(linear):
    errs = []
    for dt in (0.1, 0.05):
        r = simulate_model(linear, t_end=6 * TAU, dt=dt, perturbation=0, initial={"x": 1.0})
        errs.append(abs(r.final["x"] - steps_solution(np.array(6 * TAU), 6)))
    assert errs[1] < 1e-6 and 10 < errs[0] / errs[1] < 22       # 2^4 = 16


@pytest.mark.parametrize("name, params, t_end, tol", [
    ("hutchinson", {"r": 1.2}, 60.0, 1e-6),      # x* = K = 1, complex pair
    ("hayes", {}, 40.0, 1e-6),                   # a real rightmost root
    ("two_delays", {}, 100.0, 1e-6),             # two delays, slowly growing pair
])
def test_growth_of_a_small_perturbation_is_the_rightmost_root(name, params, t_end, tol):
    model = DDEModel.from_toml(f"examples/models/{name}.toml")
    r = simulate_model(model, params, t_end=t_end, seed=1)
    lam = stability(model, 1, params=params).rightmost[0]
    assert not r.diverged and r.message == ""
    assert r.growth_rate == pytest.approx(lam.real, abs=tol)
    assert r.frequency == pytest.approx(abs(lam.imag), abs=tol)
    assert r.growth_window[1] - r.growth_window[0] > 10


def test_cli_json_matches_the_api_and_stability(capsys):
    argv = ["simulate", "--model", "examples/models/hutchinson.toml", "--set", "r=1.2",
            "--t-end", "60", "--seed", "1", "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("model", "variables", "parameters", "equilibrium", "history", "final",
                "growth_rate", "frequency", "growth_window", "fit_residual", "diverged", "t_reached",
                "message", "t_end", "dt", "steps", "seed", "perturbation"):
        assert key in d
    assert d["parameters"]["r"] == 1.2 and d["equilibrium"] == {"x": 1.0}
    assert abs(d["history"]["x"] - 1.0) <= 1e-6                 # x* + perturbation
    assert main(["stability", "--model", "examples/models/hutchinson.toml", "--set", "r=1.2",
                 "--json"]) == 0
    lam = json.loads(capsys.readouterr().out)["rightmost"][0]
    assert d["growth_rate"] == pytest.approx(lam[0], abs=1e-6)


def test_cli_out_writes_the_solution(tmp_path, capsys):
    path = tmp_path / "run.npz"
    assert main(["simulate", "--model", "examples/models/hutchinson.toml", "--t-end", "5",
                 "--out", str(path)]) == 0
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["meta"]))
        assert z["x"].shape == (len(z["t"]), 1) and list(z["variables"]) == ["x"]
        assert z["x"][-1, 0] == pytest.approx(meta["final"]["x"], abs=0)


@pytest.mark.parametrize("extra, word", [
    (["--state", "ring"], "--state"), (["--N", "5"], "--N"), (["--a", "1"], "--a"),
    (["--mean-field"], "--mean-field"), (["--noise", "0.1"], "--noise"),
    (["--set", "nope=1"], "nope"), (["--set", "r"], "--set"), (["--initial", "y=1"], "'y'"),
    (["--dt", "2"], "dt"), (["--t-end", "1e9"], "t_end"), (["--perturbation", "-1"],
                                                          "perturbation"),
])
def test_cli_bad_input_is_one_line_exit_2(extra, word, capsys):
    argv = ["simulate", "--model", "examples/models/hutchinson.toml", "--t-end", "1", *extra]
    if "--t-end" in extra:
        argv = argv[:3] + extra
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_model_flags_without_model_are_refused(capsys):
    assert main(["simulate", "--state", "ring", "--a", "1", "--tau", "1", "--N", "4",
                 "--t-end", "1", "--initial", "x=1"]) == 2
    assert "--initial applies only with --model" in capsys.readouterr().err
    assert main(["simulate", "--a", "1", "--tau", "1", "--N", "4", "--t-end", "1"]) == 2
    assert "'state' is required" in capsys.readouterr().err


@pytest.mark.parametrize("mean_field", [True, False])
def test_the_swarm_kernel_is_a_fast_special_case(mean_field):
    """N identical agents move as one: their common motion is the mean-field model file
    ``examples/models/swarm_meanfield.toml`` (both coupling forms reduce to
    ``a [r(t - tau) - r]``).  The numba kernel and the generic integrator use the same RK4 and
    the same cubic Hermite history, so they agree to round-off."""
    from ddecont.simulate import InitialCondition, simulate

    s0 = np.array([0.3, -0.2, 0.4, 0.1])
    N, a, tau, K = 3, 1.3, 2.0, 40
    st = np.repeat(s0[:, None], N, axis=1)
    ic = InitialCondition(st, lambda t: np.broadcast_to(st, (len(t), 4, N)).copy(), "random",
                          1.0, {})
    # t_end = 20: the state moves away from the (unstable) rest state at rate ~0.23, so the
    # round-off of the two codes (the kernel reassociates sums) grows like e^{0.23 t}
    r = simulate(ic, a=a, tau=tau, N=N, t_end=20, K=K, mean_field=mean_field, snapshots=0)
    model = DDEModel.from_toml("examples/models/swarm_meanfield.toml")
    q = simulate_model(model, {"a": a, "tau": tau}, t_end=20, dt=tau / K, perturbation=0,
                       initial=dict(zip(("z1", "z2", "w1", "w2"), s0)))
    assert q.run["t_end"] == r.parameters["t_end"]
    assert np.max(np.abs(r.final_configuration - q.x[-1][:, None])) < 1e-11


def test_a_blow_up_is_cut_and_said(capsys):
    """``x' = x^2 - x(t - 1)`` from the history ``x = 3``: on ``[0, 1]`` it is ``x' = x^2 - 3``,
    which blows up at ``t = ln((3 + sqrt 3)/(3 - sqrt 3)) / (2 sqrt 3) = 0.380``; the run stops
    (before ``t = 1``) with ``diverged`` and a message, and keeps the finite part."""
    model = DDEModel.from_string(LINEAR.replace("-k*x(t - tau)", "x(t)**2 - k*x(t - tau)")
                                 .replace("k = 0.7", "k = 1.0"))
    r = simulate_model(model, t_end=5.0, perturbation=0, initial={"x": 3.0})
    assert r.diverged and 0 < r.t[-1] < 1.0 and np.all(np.isfinite(r.x))
    assert math.isnan(r.growth_rate) and r.message


def test_text_output_gives_the_fit_with_its_error_estimate(capsys, tmp_path):
    """The text form prints the growth rate with its estimated error, and the Lambert-W
    rightmost root of Hutchinson's linearisation lies within a few estimates of it; with no
    linear phase (a perturbation beyond the fit's bound) it says so instead of printing nan."""
    from scipy.special import lambertw

    path = "examples/models/hutchinson.toml"
    assert main(["simulate", "--model", path, "--set", "r=1.2", "--t-end", "60"]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("growth"))
    words = line.split()
    rate, err = float(words[2]), float(words[4])
    lam = complex(lambertw(-1.2, 0))  # u' = -r u(t - 1) at x* = K, tau = 1: lam = W0(-r)
    assert 0 < err < 1e-4 and abs(rate - lam.real) <= 5 * err + 1e-9
    f = tmp_path / "linear.toml"
    f.write_text(LINEAR.replace("k = 0.7", "k = 3.0"))
    assert main(["simulate", "--model", str(f), "--t-end", "20", "--perturbation", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "not fitted" in out and "nan" not in out

"""Simulation-determined transitions (``find_transition``, ``ddecont transitions``) against
independently computed characteristic roots.

Independent references (not the package's curves or root counters):

* ring, m = alpha = beta = 1: the first-harmonic function (Eq. 6)
      f(lam) = (lam^2 + 2 lam - a/2 E)(lam^2 - a/2 E) + (2w(lam+1) - a/(2i) E)(2 w lam - a/(2i) E),
      E = exp(-tau (lam + i w)), w = sqrt(a),
  written out here; the Hopf point is f(i omega) = 0 solved for (omega, tau) by fsolve, and
  d Re(lam)/d tau by Newton on f at neighbouring delays;
* rotating state (mean field, modes with sum_j A_j = sum_j B_j = 0): each agent is a single
  particle pulled towards R e^{i Omega (t - tau)}; the leading eigenvalue of its 4 x 4
  co-rotating linearisation (finite differences) crosses zero at the boundary (brentq in tau).

Tolerances.  The growth method's final bracket has |growth| <~ slope * tol; the simulator's growth
rate is the real part of the rightmost root to within a few percent (tests/test_simulate_growth.py)
and to ~1e-5 absolute in the mean-field form, so the secant zero is within
~(0.03 * slope * tol + 1e-5) / slope ~ 5e-5 of the true zero: we allow 1e-4 (ring, slope ~ 0.9)
and 3e-4 (rotating, where two pairs beat in the fit window).  The classify protocol is biased to
the unstable side by at most ln(A_saturated / A_0) / (t_end * slope) with A_saturated / A_0 < 1e6.
"""

import json
import math
import os
import sys

import pytest
from scipy.optimize import brentq, fsolve

from ddecont.cli import main
from ddecont.simulate.transitions import find_transition, RETURNS_TO

sys.path.insert(0, os.path.dirname(__file__))
from _swarm_references import ring_f, ring_root, rotating_single_particle_roots  # noqa: E402

A_RING = 3.243


def ring_hopf(a):
    def eqs(x):
        v = ring_f(1j * x[0], a, x[1])
        return [v.real, v.imag]
    (om, tau), info, ier, _ = fsolve(eqs, [0.46, 1.56], full_output=True, xtol=1e-13)
    assert ier == 1
    return om, tau


def rotating_leading(a, tau):
    return max(rotating_single_particle_roots(a, tau).real)


def test_reference_ring_hopf_is_the_papers_value():
    om, tau = ring_hopf(A_RING)
    assert 1.559 < tau < 1.560 and abs(om) > 0.1       # "1.559..." (Fig. 2a example at 1.565)


def test_growth_method_ring_matches_hopf_root():
    om, tau_c = ring_hopf(A_RING)
    res = find_transition("ring", A_RING, N=30, method="growth", mean_field=True)
    assert abs(res.tau_transition - tau_c) < 1e-4
    assert res.tau_predicted is not None and abs(res.tau_predicted - tau_c) < 1e-6
    assert res.difference == pytest.approx(res.tau_transition - res.tau_predicted)
    assert res.prediction_basis == "mean-field (N >> 1)"
    # secant slope = d Re(lam)/d tau of the leading root (Newton on f, independent)
    lam_m = ring_root(A_RING, tau_c - 0.005, 1j * om)
    lam_p = ring_root(A_RING, tau_c + 0.005, 1j * om)
    slope = (lam_p.real - lam_m.real) / 0.01
    assert res.slope == pytest.approx(slope, rel=0.05)
    # below the transition the ring decays, above it grows
    lo, hi = res.bracket
    assert lo <= res.tau_transition <= hi and hi - lo < 1e-3
    for run in res.runs:
        g = run["result"]["growth_rate"]
        assert (g > 0) == (run["tau"] > tau_c)
    assert res.converged and res.simulated_time < 3000


def test_growth_method_rotating_matches_single_particle_boundary():
    a = 3.5
    tau_c = brentq(lambda t: rotating_leading(a, t), 1.04, 1.09, xtol=1e-12)
    res = find_transition("rotating", a, N=30, method="growth", mean_field=True)
    assert abs(res.tau_transition - tau_c) < 3e-4
    assert res.slope < 0                                     # unstable below, stable above


def test_classify_short_run_brackets_prediction_with_protocol_bias():
    om, tau_c = ring_hopf(A_RING)
    t_end, tol = 4000.0, 0.02
    res = find_transition("ring", A_RING, N=30, t_end=t_end, method="classify", mean_field=True,
                          tau_lo=1.45, tau_hi=1.70, tol=tol)
    lo, hi = res.bracket
    assert hi - lo <= tol and res.tau_transition == hi
    bias = math.log(1e6) / (t_end * 0.9)                     # slope d Re lam / d tau ~ 0.9
    assert hi >= tau_c and lo <= tau_c + bias
    for run in res.runs:                                     # convention: returns below only
        assert run["result"]["returned"] == (run["tau"] <= lo)
    assert res.simulated_time == pytest.approx(t_end * len(res.runs), rel=1e-4)
    # the growth method reaches a better accuracy for a fraction of the simulated time
    g = find_transition("ring", A_RING, N=30, method="growth", mean_field=True,
                        tau_lo=1.45, tau_hi=1.70)
    assert abs(g.tau_transition - tau_c) < abs(res.tau_transition - tau_c)
    assert g.simulated_time < 0.25 * res.simulated_time


def test_resume_file_replays_runs_and_feeds_the_diagram(tmp_path):
    from ddecont.models.swarm.diagram import read_points, transition_points

    out = tmp_path / "runs.jsonl"
    kw = dict(N=20, t_end=1500, method="classify", mean_field=True, tau_lo=1.45, tau_hi=1.70,
              tol=0.03, out=out)
    first = find_transition("ring", A_RING, **kw)
    lines = out.read_text().splitlines()
    assert len(lines) == len(first.runs) >= 4
    assert not any(r["cached"] for r in first.runs)
    again = find_transition("ring", A_RING, **kw)
    assert all(r["cached"] for r in again.runs) and again.simulated_time_new == 0
    assert again.tau_transition == first.tau_transition
    assert again.simulated_time == first.simulated_time
    # interrupted: two finished runs and a torn third line
    out.write_text("\n".join(lines[:2]) + "\n" + lines[2][:40])
    resumed = find_transition("ring", A_RING, **kw)
    assert [r["cached"] for r in resumed.runs[:2]] == [True, True]
    assert not any(r["cached"] for r in resumed.runs[2:])
    assert resumed.tau_transition == first.tau_transition
    assert len(out.read_text().splitlines()) == len(first.runs)
    # the file is a points file of `ddecont diagram --points`
    pts = read_points(out)
    assert len(pts) == len(first.runs)
    assert all(p["final_state"] == "ring" for p in pts if p["tau"] <= first.bracket[0])
    tp = transition_points(pts)
    assert len(tp) == 1 and tp[0]["stable_below"]
    assert tp[0]["tau"] == pytest.approx(0.5 * sum(first.bracket))


def test_returns_to_matches_diagram_convention():
    from ddecont.models.swarm.diagram import RETURNS_TO as DIAGRAM
    assert RETURNS_TO == DIAGRAM


@pytest.mark.parametrize("argv, name", [
    (["--state", "ring", "--a", "-1"], "'a'"),
    (["--state", "ring", "--a", "3", "--tol", "0"], "'tol'"),
    (["--state", "ring", "--a", "3", "--N", "1"], "'N'"),
    (["--state", "ring", "--a", "3", "--t-end", "nan"], "'t_end'"),
    (["--state", "ring", "--a", "3", "--tau-lo", "2", "--tau-hi", "1"], "'tau_lo'"),
    (["--state", "ring", "--a", "3", "--tau-lo", "1"], "'tau_lo'"),
    (["--state", "ring", "--a", "3", "--seed", "-3"], "'seed'"),
    (["--state", "ring", "--a", "3", "--growth-t-end", "0"], "'growth_t_end'"),
    (["--state", "ring", "--a", "3", "--m", "0"], "'m'"),
    (["--state", "ring", "--a", "3", "--out", "/no/such/dir/x.jsonl"], "'out'"),
])
def test_bad_input_exits_2_naming_the_parameter(argv, name, capsys):
    assert main(["transitions", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and name in err[0] and "Traceback" not in err[0]


def test_bad_state_and_method_exit_2():
    for argv in (["--state", "random", "--a", "3"], ["--state", "ring", "--a", "3",
                                                     "--method", "fit"]):
        with pytest.raises(SystemExit) as e:
            main(["transitions", *argv])
        assert e.value.code == 2


def test_no_switch_in_bracket_is_an_error(capsys):
    # the ring returns everywhere far below its Hopf point: moving the bracket up 6 times from
    # [0.2, 0.205] (the width doubles each time: hi = 0.215, 0.235, ..., 0.835) stays below
    # 1.56, so no switch is found
    rc = main(["transitions", "--state", "ring", "--a", str(A_RING), "--N", "20", "--mean-field",
               "--method", "growth", "--tau-lo", "0.2", "--tau-hi", "0.205", "--quiet"])
    assert rc == 2
    assert "no transition found" in capsys.readouterr().err


def test_cli_json_keys(capsys):
    rc = main(["transitions", "--state", "ring", "--a", str(A_RING), "--N", "20", "--mean-field",
               "--method", "growth", "--json", "--quiet"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("tau_transition", "tau_predicted", "difference", "simulated_time", "runs",
              "parameters", "prediction_basis", "bracket", "convention"):
        assert k in d
    assert d["prediction_basis"] == "mean-field (N >> 1)"
    assert d["parameters"]["N"] == 20 and d["parameters"]["method"] == "growth"
    assert d["simulated_time"] == pytest.approx(sum(r["result"]["simulated_time"]
                                                    for r in d["runs"]))
    assert all({"tau", "result"} <= set(r) for r in d["runs"])
    assert abs(d["tau_transition"] - ring_hopf(A_RING)[1]) < 1e-4


def test_example_fast_writes_diagram_points(tmp_path, capsys):
    import os
    import sys
    sys.path.insert(0, os.path.dirname(__file__))
    from _examples_helper import run_example
    from ddecont.models.swarm.diagram import read_points, transition_points

    pts, summ = tmp_path / "t.jsonl", tmp_path / "t.json"
    run_example("transitions_paper", "--fast", "--points", str(pts), "--summary", str(summ))
    rows = json.loads(summ.read_text())["transitions"]
    tp = {p["state"]: p for p in transition_points(read_points(pts))}
    for row in rows:     # the diagram's point is the midpoint of the classify bracket
        assert tp[row["state"]]["tau"] == pytest.approx(0.5 * sum(row["classify"]["bracket"]))
        assert row["growth"]["simulated_time"] < row["classify"]["simulated_time"]
    assert abs(next(r for r in rows if r["state"] == "ring")["growth"]["tau_transition"]
               - ring_hopf(A_RING)[1]) < 1e-4


# ------------------------------------------------------------------- finite N (exact Eq. 1)
# Independent references for the exact form: the simulation's measured growth-rate zero, and a
# bisection on the certified unstable-root count of the finite-N functions (not the Newton
# continuation that finite_n_transition uses).  The mean-field values come from ring_hopf /
# rotating_leading above.

def _bisect_count(count_at, lo, hi, unstable_below, tol=1e-7):
    """Switch of ``count_at(tau) > 0`` in ``[lo, hi]`` by bisection."""
    assert (count_at(lo) > 0) == unstable_below and (count_at(hi) > 0) != unstable_below
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if (count_at(mid) > 0) == unstable_below:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _ring_count_n(a, N):
    from ddecont.models.swarm.finite_n import ring_first_harmonic_finite_n, ring_state_finite_n
    from ddecont.roots import count_unstable

    cf = ring_first_harmonic_finite_n()

    def count(tau):
        W = ring_state_finite_n(a=a, tau=tau, N=N)["W"]
        return count_unstable(cf, a=a, tau=tau, N=N, W=W).count
    return count


def test_exact_form_ring_n20_growth_zero_is_the_finite_n_prediction():
    N = 20
    tau_bis = _bisect_count(_ring_count_n(A_RING, N), 1.57, 1.66, unstable_below=False)
    _, tau_mf = ring_hopf(A_RING)
    res = find_transition("ring", A_RING, N=N, method="growth", mean_field=False)
    assert res.prediction_basis == "finite N (exact Eq. 1, N = 20)"
    assert abs(res.tau_predicted - tau_bis) < 1e-6          # the finite-N theory, at this N ...
    assert abs(res.tau_predicted_mean_field - tau_mf) < 1e-6  # ... next to the N >> 1 one
    # the exact N = 20 simulation crosses zero growth at the finite-N point, 0.05 off the N >> 1 one
    assert abs(res.tau_transition - tau_bis) < 1e-3
    assert abs(res.tau_transition - tau_mf) > 0.03
    assert res.difference == pytest.approx(res.tau_transition - res.tau_predicted)
    assert res.difference_mean_field == pytest.approx(res.tau_transition - tau_mf)
    assert res.converged
    d = res.to_dict()
    assert d["tau_predicted_mean_field"] == pytest.approx(tau_mf, abs=1e-6)
    assert d["prediction"]["finite_n"]["counts"]["below"] == 0


def test_finite_n_ring_prediction_tends_to_mean_field_like_one_over_n():
    from ddecont.models.swarm.finite_n_curves import finite_n_transition

    om_mf, tau_mf = ring_hopf(A_RING)
    shifts = []
    for N in (100, 1000, 10000):
        r = finite_n_transition("ring", A_RING, N)
        assert r.tau_mean_field == pytest.approx(tau_mf, abs=1e-7)
        assert r.counts["below"] == 0 and r.counts["above"] > 0
        assert type(r).from_json(r.to_json()).to_dict() == r.to_dict()   # the result protocol
        shifts.append(r.tau - tau_mf)
    assert shifts[0] > 0 and abs(shifts[2]) < 2e-4
    assert 8 < shifts[0] / shifts[1] < 12 and 8 < shifts[1] / shifts[2] < 12   # O(1/N)
    # bisection on the finite-N count at N = 100 agrees with the Newton point
    tau_bis = _bisect_count(_ring_count_n(A_RING, 100), 1.5600, 1.5750, unstable_below=False)
    assert abs(tau_mf + shifts[0] - tau_bis) < 1e-6


def test_finite_n_split_ring_uses_the_ring_theory_and_small_n_falls_back():
    from ddecont.simulate.transitions import predicted_transition_finite_n

    t_ring, _ = predicted_transition_finite_n("ring", A_RING, 50)
    t_split, info = predicted_transition_finite_n("ring-split", A_RING, 50)
    assert t_split == t_ring and "ring's finite-N theory" in info["note"]
    t2, info2 = predicted_transition_finite_n("ring", A_RING, 2)     # the exact ring needs N >= 3
    assert t2 is None and "'N'" in info2["message"]


def test_exact_form_rotating_n30_growth_zero_is_the_finite_n_prediction():
    from ddecont.models.swarm.finite_n import rotating_nonhomogeneous_finite_n
    from ddecont.models.swarm.states import rotating_state
    from ddecont.roots import count_unstable

    a, N = 3.5, 30
    cf = rotating_nonhomogeneous_finite_n()

    def count(tau):
        return count_unstable(cf, a=a, tau=tau, N=N, Omega=rotating_state(a=a, tau=tau).Omega).count

    tau_bis = _bisect_count(count, 1.064, 1.08, unstable_below=True)
    tau_mf = brentq(lambda t: rotating_leading(a, t), 1.04, 1.09, xtol=1e-12)
    res = find_transition("rotating", a, N=N, method="growth", mean_field=False)
    assert res.prediction_basis == "finite N (exact Eq. 1, N = 30)"
    assert abs(res.tau_predicted - tau_bis) < 1e-6
    assert abs(res.tau_predicted_mean_field - tau_mf) < 1e-5
    # the two N >> 1 double-Hopf pairs cross separately at N = 30, within 1e-3 of each other
    fin = res.prediction_info["finite_n"]
    assert len(fin["crossings"]) == 2
    assert abs(fin["crossings"][0]["tau"] - fin["crossings"][1]["tau"]) < 1e-3
    assert abs(res.tau_transition - tau_bis) < 1e-3
    assert abs(res.tau_transition - tau_mf) > 5e-3
    assert res.slope < 0


def test_mean_field_form_keeps_the_n_large_prediction():
    res = find_transition("ring", A_RING, N=20, method="growth", mean_field=True,
                          tau_lo=1.55, tau_hi=1.57, tol=5e-3)
    assert res.prediction_basis == "mean-field (N >> 1)"
    assert res.tau_predicted == res.tau_predicted_mean_field
    assert abs(res.tau_predicted - ring_hopf(A_RING)[1]) < 1e-6

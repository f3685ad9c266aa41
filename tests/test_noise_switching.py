"""Noise-induced ring <-> rotating switching: the detector on signals with known switches, and the
example (``examples/noise_switching.py --fast``) checked against its own recorded time series,
noise-free controls, a bit-for-bit rerun and the linear stability of both states."""

import json
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from _examples_helper import run_example  # noqa: E402

from ddecont.models.swarm.stability import stability  # noqa: E402
from ddecont.simulate import SimulationResult, simulate  # noqa: E402
from ddecont.simulate.switching import detect_switches, running_mean  # noqa: E402


# ---------------------------------------------------------------- the detector

def test_hysteresis_on_a_piecewise_signal():
    # low, gap, below-gap, high, gap, low: only the far-threshold crossings are switches
    x = np.repeat([0.1, 0.7, 0.3, 0.9, 0.5, 0.2], 10)
    t = np.arange(x.size, dtype=float)
    sw = detect_switches(t, x, low=0.4, high=0.8, labels=("ring", "rotating"))
    assert list(sw.times) == [30.0, 50.0]
    assert sw.to_state == ["rotating", "ring"]
    assert list(sw.state[:30]) == ["ring"] * 30 and list(sw.state[30:50]) == ["rotating"] * 20
    # stays: ring 0-30 (censored), rotating 30-50 (complete), ring 50-59 (censored)
    assert sw.segments() == [("ring", 0.0, 30.0), ("rotating", 30.0, 50.0), ("ring", 50.0, 59.0)]
    assert list(sw.dwell_times()["rotating"]) == [20.0] and sw.dwell_times()["ring"].size == 0
    r = sw.rates()
    assert r["ring"]["exits"] == 1 and r["ring"]["time"] == 39.0
    assert r["ring"]["rate"] == pytest.approx(1 / 39)
    assert r["rotating"]["rate"] == pytest.approx(1 / 20)
    # starting in the gap: undetermined until the signal leaves it
    sw2 = detect_switches(t, np.concatenate([[0.6] * 5, x[5:]]), low=0.4, high=0.8)
    assert sw2.state[0] is None and sw2.state[5] == "low" and list(sw2.times) == [30.0, 50.0]


def test_running_mean_matches_a_direct_window_mean():
    rng = np.random.default_rng(0)
    t = np.arange(0, 50, 0.1)
    x = rng.normal(size=t.size)
    s = running_mean(t, x, 2.0)       # h = 10 records each side
    h = 10
    direct = np.array([x[max(0, i - h):i + h + 1].mean() for i in range(t.size)])
    assert np.allclose(s, direct, rtol=0, atol=1e-12)
    assert np.array_equal(running_mean(t, x, 0.0), x)


def test_telegraph_signal_with_noise_and_spikes():
    # a two-state signal with known switch times, Gaussian noise that crosses both thresholds
    # many times per stay, and 1-unit spikes into the other state: the smoothed detector finds
    # exactly the true switches, the raw one (window 0) many spurious ones
    rng = np.random.default_rng(3)
    t = np.arange(0, 3000, 0.1)
    true = [400.0, 1100.0, 1500.0, 2600.0]
    high = np.zeros(t.size, dtype=bool)
    for a, b in zip(true[0::2], true[1::2]):
        high |= (t >= a) & (t < b)
    x = np.where(high, 0.9, 0.25) + rng.normal(0, 0.2, t.size)
    for ts in (200.0, 700.0, 2000.0):   # one-unit spikes into the other state
        x[(t >= ts) & (t < ts + 1)] = 1.0 if not high[int(ts * 10)] else 0.0
    sw = detect_switches(t, x, low=0.45, high=0.8, window=10.0, labels=("ring", "rotating"))
    assert sw.to_state == ["rotating", "ring", "rotating", "ring"]
    assert np.all(np.abs(sw.times - true) < 5.0), sw.times
    raw = detect_switches(t, x, low=0.45, high=0.8, window=0.0)
    assert raw.count > 50


def test_bad_thresholds_and_nonfinite_input():
    t = np.arange(5.0)
    with pytest.raises(ValueError, match="low < high"):
        detect_switches(t, t, low=0.8, high=0.4)
    with pytest.raises(ValueError, match="finite"):
        detect_switches(t, np.array([0, 1, np.nan, 0, 1.0]), low=0.2, high=0.8)
    with pytest.raises(ValueError, match="initial"):
        detect_switches(t, t, low=0.2, high=0.8, initial="flock")


# ---------------------------------------------------------------- the example

A, TAU, N, D, SEED, T_END = 2.0, 1.72, 10, 0.07, 1, 20000.0


@pytest.fixture(scope="module")
def fast_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("noise_switching")
    run_example("noise_switching", "--fast", "--out", str(out))
    summary = json.loads((out / "noise_switching.json").read_text())
    res = SimulationResult.load(out / "noise_switching.npz")
    return out, summary, res


def test_point_is_bistable():
    # independent of the example: both states linearly stable at (a, tau)
    assert stability("ring", a=A, tau=TAU).stable
    assert stability("rotating", a=A, tau=TAU).stable


def test_example_writes_its_outputs(fast_run, capsys):
    out, summary, res = fast_run
    assert os.path.getsize(out / "noise_switching.png") > 30000
    p = summary["parameters"]
    assert (p["a"], p["tau"], p["N"], p["noise"], p["seed"], p["mean_field"]) == (A, TAU, N, D,
                                                                                    SEED, True)
    assert p["t_end"] == pytest.approx(T_END, abs=0.1)
    assert res.parameters["noise"] == D and res.parameters["state"] == "ring"


def _smoothed(t, P, window):
    h = int(round(window / (2 * (t[1] - t[0]))))
    return np.array([P[max(0, i - h):i + h + 1].mean() for i in range(P.size)])


def test_switches_are_where_the_recorded_polarization_crosses_the_thresholds(fast_run):
    _, summary, res = fast_run
    sw = summary["switches"]
    low, high, window = sw["low"], sw["high"], sw["window"]
    assert 0 < low < high < 1
    t, P = res.observables["t"], res.observables["polarization"]
    assert P[0] < 1e-3                        # started as a ring (|V| = 0 up to 1e-5)
    s = _smoothed(t, P, window)
    times, to = np.array(sw["times"]), sw["to_state"]
    # it switches, and back, several times
    assert to.count("rotating") >= 3 and to.count("ring") >= 3
    assert to[0] == "rotating" and all(a != b for a, b in zip(to, to[1:]))
    idx = np.searchsorted(t, times)
    assert np.allclose(t[idx], times, rtol=0, atol=1e-9)
    bounds = [0] + list(idx) + [t.size]
    for k, i in enumerate(idx):                # each switch: the far threshold just crossed
        if to[k] == "rotating":
            assert s[i] > high and s[i - 1] <= high
        else:
            assert s[i] < low and s[i - 1] >= low
    for k in range(len(bounds) - 1):           # within a stay the far threshold is not crossed
        seg = s[bounds[k]:bounds[k + 1]]
        state = "ring" if k == 0 else to[k - 1]
        if state == "ring":
            assert seg.max() <= high
        else:
            assert seg.min() >= low
    # the two states are distinct: their raw polarizations hardly overlap
    in_rot = np.zeros(t.size, dtype=bool)
    for k in range(len(bounds) - 1):
        if k > 0 and to[k - 1] == "rotating":
            in_rot[bounds[k]:bounds[k + 1]] = True
    assert np.median(P[in_rot]) > 0.85 and np.median(P[~in_rot]) < 0.4
    # rates: exits / residence time, recomputed from the switch times
    seg_t = np.concatenate([[t[0]], times, [t[-1]]])
    dur = np.diff(seg_t)
    T_ring, T_rot = dur[0::2].sum(), dur[1::2].sum()
    r = sw["rates"]
    assert r["ring"]["rate"] == pytest.approx(to.count("rotating") / T_ring, rel=1e-9)
    assert r["rotating"]["rate"] == pytest.approx(to.count("ring") / T_rot, rel=1e-9)


def test_noise_free_controls_stay_put(fast_run):
    # same seed (same initial perturbation), D = 0: the ring stays a ring, the rotating state
    # stays rotating, over the whole run (both states stable at this N)
    _, summary, _ = fast_run
    kw = dict(a=A, tau=TAU, N=N, t_end=T_END, seed=SEED, mean_field=True, noise=0.0,
              snapshots=0)
    ring = simulate("ring", **kw)
    assert ring.observables["polarization"].max() < 1e-3
    assert ring.final_state == "ring"
    rot = simulate("rotating", **kw)
    assert rot.observables["polarization"][rot.observables["t"] > 50].min() > 0.99
    assert rot.final_state == "rotating"
    assert summary["controls"] == {"ring": {"final_state": "ring", "switches": 0},
                                   "rotating": {"final_state": "rotating", "switches": 0}}


def test_seed_reproduces_the_run_bit_for_bit(fast_run):
    _, summary, res = fast_run
    kw = dict(a=A, tau=TAU, N=N, t_end=T_END, mean_field=True, noise=D, snapshots=0)
    again = simulate("ring", seed=SEED, **kw)
    for k, v in res.observables.items():
        assert np.array_equal(again.observables[k], v), k
    assert np.array_equal(again.final_configuration, res.final_configuration)
    other = simulate("ring", seed=SEED + 1, t_end=2000.0,
                     **{k: v for k, v in kw.items() if k != "t_end"})
    n = other.observables["t"].size
    assert not np.array_equal(other.observables["polarization"],
                              res.observables["polarization"][:n])

"""The engine's start search (ddecont.bifurcation.start) against closed forms.

Curves with known equations: circles ``x^2 + y^2 = r^2`` (their crossings with the scan lines
``x = v`` are ``y = +-sqrt(r^2 - v^2)``), zeros of ``sin`` (``k pi``) and a step count whose
jumps are at ``sqrt(k)``.
"""

import math

import numpy as np
import pytest

from ddecont.bifurcation import locus_system
from ddecont.bifurcation.start import (box_lines, continue_from_starts, covered,
                                       locate_count_changes, locate_sign_changes,
                                       scan_lines, scan_sign_changes, sign_change_brackets)
from ddecont.continuation import ContinuationParameters


def test_sign_change_brackets_zero_pairs_and_validity():
    v = [1.0, -1.0, 0.0, 2.0, np.nan, -3.0, 4.0, -5.0]
    assert sign_change_brackets(v) == [(0, 1), (2, 2), (5, 6), (6, 7)]
    # an invalid point brackets nothing: (5, 6) and (6, 7) go with point 6
    valid = [True, True, True, True, True, True, False, True]
    assert sign_change_brackets(v, valid) == [(0, 1), (2, 2)]


def test_scan_sign_changes_refuses_a_non_finite_indicator():
    assert scan_sign_changes(lambda x: x - 0.5, [0, 1]) == [(0.0, 1.0)]
    with pytest.raises(ValueError, match="not finite"):
        scan_sign_changes(lambda x: math.nan, [0, 1])


def test_zeros_of_sine_are_k_pi():
    grid = np.linspace(0.5, 10.0, 40)
    zeros = locate_sign_changes(math.sin, grid)
    np.testing.assert_allclose(zeros, [math.pi, 2 * math.pi, 3 * math.pi], rtol=0, atol=1e-11)
    # an exact zero on the grid is the grid value itself, once (not once per neighbour)
    grid = np.linspace(0.5, 6.0, 12)
    z = locate_sign_changes(lambda x: x - grid[5], grid, values=grid - grid[5])
    assert z == [grid[5]]


def test_count_jumps_are_bracketed_at_sqrt_k():
    def count(s):
        return sum(1 for k in range(1, 6) if k < s * s)

    out = locate_count_changes(count, np.linspace(0.0, 2.4, 13), xtol=1e-12)
    assert [(c0, c1) for _, _, c0, c1 in out] == [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5)]
    for (lo, hi, _, _), k in zip(out, range(1, 6)):
        assert lo <= math.sqrt(k) <= hi and hi - lo < 1e-11
    # an unknown count brackets nothing
    assert locate_count_changes(lambda s: None if s > 1 else 0, [0.0, 2.0]) == []


def test_box_lines_sit_just_inside():
    lines = box_lines(1.0, 3.0, 5)
    np.testing.assert_allclose(lines, [1.0, 1.5, 2.0, 2.5, 3.0], atol=1e-8)
    assert 1.0 < lines[0] and lines[-1] < 3.0


def test_scan_lines_finds_a_circles_crossings():
    r = 1.3
    lines = np.linspace(-2.0, 2.0, 9)
    y = np.linspace(-2.0, 2.0, 101)
    starts = scan_lines(lines, y, lambda v, s: v * v + s * s - r * r, xtol=1e-14)
    expect = [(v, sgn * math.sqrt(r * r - v * v)) for v in lines if abs(v) < r
              for sgn in (-1, 1)]
    assert len(starts) == len(expect)
    np.testing.assert_allclose(starts, expect, atol=1e-12)
    # only the upper half counts where valid; point() maps to a start vector
    upper = scan_lines(lines, y, lambda v, s: v * v + s * s - r * r,
                       valid=lambda v, s: s > 0, point=lambda v, s: np.array([v, s]))
    assert len(upper) == len(expect) // 2
    for v, s in upper:
        assert s == pytest.approx(math.sqrt(r * r - v * v), abs=1e-11)


def _circles():
    """Two unit circles, centred at x = 0 and x = 3: one equation in (x, y)."""
    def h(v):
        return (v["x"] ** 2 + v["y"] ** 2 - 1) * ((v["x"] - 3) ** 2 + v["y"] ** 2 - 1)

    def grad(v):
        c1 = v["x"] ** 2 + v["y"] ** 2 - 1
        c2 = (v["x"] - 3) ** 2 + v["y"] ** 2 - 1
        return {"x": 2 * v["x"] * c2 + 2 * (v["x"] - 3) * c1, "y": 2 * v["y"] * (c1 + c2)}

    return locus_system(("x", "y"), [(h, grad)], kind="circles")


def test_every_curve_is_continued_once():
    system = _circles()
    lines = np.linspace(-1.4, 4.4, 11)  # no line tangent to a circle

    def ind(v, s):
        return (v * v + s * s - 1) * ((v - 3) ** 2 + s * s - 1)

    starts = scan_lines(lines, np.linspace(-1.5, 1.5, 61), ind)
    assert len(starts) == 16  # 4 lines cross each circle twice
    # chords of length <= 0.05 stay within 0.05^2/8 of the circle: a start is covered within 2e-3
    params = ContinuationParameters(h_initial=0.02, h_max=0.05, max_steps=2000)
    msgs_seen = []
    branches, messages = continue_from_starts(
        system, starts, line=0, tol=(0.0, 2e-3), params=params,
        bounds={"x": (-1.5, 4.5), "y": (-1.5, 1.5)}, progress=msgs_seen.append)
    assert messages == []
    assert len(branches) == 2 and len(msgs_seen) == 2  # one continuation per circle
    for br, cx in zip(branches, (0.0, 3.0)):
        assert br.status == "closed_loop"
        r = np.hypot(br.points[:, 0] - cx, br.points[:, 1])
        np.testing.assert_allclose(r, 1.0, atol=1e-9)
    for s in starts:  # every start lies on a continued branch
        assert covered(s, branches, 0, (0.0, 2e-3))
    assert not covered((0.5, 0.2), branches, 0, (0.0, 2e-3))  # inside, not on, the circle


def test_find_starts_on_a_count_change_is_the_hopf_point():
    """Hayes' f = lam - a - b exp(-lam tau): at a = 0.2 the unstable count (two for b below the
    Hopf point) changes at b = -w / sin(w tau), w cot(w tau) = a (closed form)."""
    from ddecont.bifurcation import find_starts, hopf_system
    from ddecont.characteristic import CharacteristicFunction
    from ddecont.roots import count_unstable
    from scipy.optimize import brentq

    tau, a0 = 1.3, 0.2
    cf = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
    system = hopf_system(cf, "a", "b", {"tau": tau})
    w_cf = brentq(lambda w: w / np.tan(w * tau) - a0, 1e-6, np.pi / tau - 1e-9)
    b_cf = -w_cf / np.sin(w_cf * tau)

    def count(v):
        return count_unstable(cf, **v).count

    (s,) = find_starts(system, "b", (-4.0, -0.5), {"a": a0}, indicator=count,
                       guess=lambda v: {"omega": 1.0}, n=15, count=True)
    assert s.converged and abs(s.crossing - b_cf) < 1e-9
    np.testing.assert_allclose([s.values["omega"], s.values["a"], s.values["b"]],
                               [w_cf, a0, b_cf], atol=1e-10)


def test_find_starts_with_given_counts_and_bracket_guesses():
    """The model-file line search: counts computed by the caller (``values``), several
    guesses per bracket (``bracket_guess``), a solution outside the bracket or refused by
    ``accept`` skipped; against Hayes' closed-form Hopf point as above."""
    from ddecont.bifurcation import find_starts, hopf_system
    from ddecont.characteristic import CharacteristicFunction
    from ddecont.roots import count_unstable
    from scipy.optimize import brentq

    tau, a0 = 1.3, 0.2
    cf = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
    system = hopf_system(cf, "a", "b", {"tau": tau})
    w_cf = brentq(lambda w: w / np.tan(w * tau) - a0, 1e-6, np.pi / tau - 1e-9)
    b_cf = -w_cf / np.sin(w_cf * tau)
    grid = np.linspace(-4.0, -0.5, 15)
    counts = [count_unstable(cf, a=a0, b=b, tau=tau).count for b in grid]
    seen = []

    def guesses(lo, hi, i):
        seen.append((lo, hi, i))
        # the first guess converges on the next Hopf curve (w tau in (2 pi, 3 pi)), far
        # outside the bracket; the second is refused by accept; the third is kept
        return [{"omega": 6.5, "b": -7.0}, {"omega": -1.0, "b": 0.5 * (lo + hi)},
                {"omega": 1.0, "b": 0.5 * (lo + hi)}]

    (s,) = find_starts(system, "b", (-4.0, -0.5), {"a": a0}, None, None, n=15, refine=False,
                       count=True, values=counts, bracket_guess=guesses, within=1e-9,
                       accept=lambda v: v["omega"] > 0)
    ((lo, hi, i),) = seen
    assert grid[i] == lo and grid[i + 1] == hi and lo < b_cf < hi
    assert s.converged and s.crossing == 0.5 * (lo + hi)
    np.testing.assert_allclose([s.values["omega"], s.values["a"], s.values["b"]],
                               [w_cf, a0, b_cf], atol=1e-10)
    # nothing kept: one non-converged start with the last reason
    (bad,) = find_starts(system, "b", (-4.0, -0.5), {"a": a0}, None, None, n=15,
                         refine=False, count=True, values=counts,
                         bracket_guess=lambda lo, hi, i: [{"omega": 1.0, "b": lo}],
                         accept=lambda v: False)
    assert not bad.converged and "not accepted" in bad.message
    assert find_starts(system, "b", (-4.0, -0.5), {"a": a0}, None, None, n=15, refine=False,
                       count=True, values=counts, bracket_guess=lambda lo, hi, i: []) == []

"""Views of a set of curves (ddecont.bifurcation.envelope) against closed forms.

* two crossing lines ``y = x`` and ``y = 1 - x``: lower envelope ``min(x, 1 - x)``, upper
  ``max``, exactly (linear interpolation of lines is exact);
* an S-curve ``x = y^3 - y``: between its turning points ``x = +-2/(3 sqrt 3)`` three values
  of ``y``; the lower / upper envelope is the smallest / largest real root of
  ``y^3 - y - x = 0``;
* parabolas ``y = 1 + x^2`` and ``y = 2 - x^2`` as continued curves of defining systems:
  the deciding view (Newton-refined) is ``min`` of the two to 1e-12, and it switches at the
  crossings ``x = +-1/sqrt 2``.
"""

import math

import numpy as np
import pytest

from ddecont.bifurcation import locus_system
from ddecont.bifurcation.envelope import (deciding_crossing, deciding_view, line_crossings,
                                          monotone_runs, polyline_envelope, polyline_pieces,
                                          refined_crossings, view_switches)


def test_line_crossings_interpolate_and_snap_end_points():
    x = np.linspace(-1, 1, 5)
    P = np.column_stack([x, x ** 2])
    (q,) = line_crossings(P, 0, 0.25)
    np.testing.assert_allclose(q, [0.25, 0.125], atol=1e-15)  # on the chord (0, 0) - (0.5, 0.25)
    (q,) = line_crossings(P, 0, 0.5 + 1e-12)  # a vertex within tol: the vertex itself
    assert q.tolist() == [0.5, 0.25]
    assert line_crossings(P, 0, 2.0) == []
    assert len(line_crossings(P, 1, 0.25)) == 2  # the parabola meets y = 1/4 twice


def test_envelope_of_two_crossing_lines():
    x = np.linspace(0.0, 1.0, 3)
    pieces = [(x, x), (x, 1 - x)]
    grid = np.linspace(0.0, 1.0, 41)
    np.testing.assert_allclose(polyline_envelope(pieces, grid, "min"),
                               np.minimum(grid, 1 - grid), atol=1e-15)
    np.testing.assert_allclose(polyline_envelope(pieces, grid, "max"),
                               np.maximum(grid, 1 - grid), atol=1e-15)
    assert np.isnan(polyline_envelope(pieces, [-0.1, 1.1])).all()
    with pytest.raises(ValueError, match="how"):
        polyline_envelope(pieces, grid, "lowest")


def _cubic_roots(x):
    r = np.roots([1.0, 0.0, -1.0, -x])
    return np.sort(r[np.abs(r.imag) < 1e-9].real)


def test_envelope_of_an_s_curve_takes_the_outer_roots():
    y = np.linspace(-1.6, 1.6, 3201)
    x = y ** 3 - y
    assert len(monotone_runs(x)) == 3  # two turning points
    xt = 2 / (3 * math.sqrt(3))
    grid = np.linspace(-0.9, 0.9, 37)
    lo = polyline_envelope([(x, y)], grid, "min")
    hi = polyline_envelope([(x, y)], grid, "max")
    for g, a, b in zip(grid, lo, hi):
        r = _cubic_roots(g)
        assert len(r) == (3 if abs(g) < xt else 1)
        # linear interpolation between samples 1e-3 apart in y: error below 1e-5 away from
        # the turning points, where y(x) has a square-root singularity
        tol = 1e-5 if abs(abs(g) - xt) > 0.02 else 2e-2
        assert a == pytest.approx(r[0], abs=tol) and b == pytest.approx(r[-1], abs=tol)


def test_pieces_break_at_non_finite_points_and_labels():
    x = np.array([0, 1, np.nan, 3, 4, 5, 6.0])
    y = np.array([0, 1, 2, 3, np.inf, 5, 6.0])
    assert polyline_pieces(x, y) == [slice(0, 2), slice(3, 4), slice(5, 7)]
    labels = [0, 0, 0, 0, 0, 1, 2]
    assert polyline_pieces(x, y, labels) == [slice(0, 2), slice(3, 4), slice(5, 6), slice(6, 7)]
    with pytest.raises(ValueError, match="labels"):
        polyline_pieces(x, y, [0])


class _Curve:
    """A continued curve: its defining system and a coarse polyline of it."""

    def __init__(self, c0, c2):
        def h(v):
            return v["y"] - c0 - c2 * v["x"] ** 2

        def grad(v):
            return {"x": -2 * c2 * v["x"], "y": 1.0}

        self.system = locus_system(("x", "y"), [(h, grad)], kind="parabola")
        xs = np.linspace(-1.5, 1.5, 7)  # coarse: the refinement must do the work
        self.points = np.column_stack([xs, c0 + c2 * xs ** 2])
        self.exact = lambda x: c0 + c2 * x ** 2


def test_deciding_view_is_the_lower_parabola_and_switches_at_their_crossings():
    curves = [_Curve(1.0, 1.0), _Curve(2.0, -1.0)]

    def crossings(c, v):
        return refined_crossings(c.system, c.points, "x", v, ordinate="y", max_shift=0.5)

    grid = np.linspace(-1.4, 1.4, 29)
    view = deciding_view(curves, grid, crossings, 1, how="min")
    for v, k, x in view:
        expect = min(1 + v * v, 2 - v * v)
        assert x[0] == v and x[1] == pytest.approx(expect, abs=1e-12)
        assert k == (0 if 1 + v * v < 2 - v * v else 1)
    sw = view_switches([k for _, k, _ in view])
    assert len(sw) == 2
    for i, root in zip(sw, (-1 / math.sqrt(2), 1 / math.sqrt(2))):
        assert grid[i] < root < grid[i + 1]
    # the highest crossing below y = 1.8: the accepted test decides
    best = deciding_crossing(curves, lambda c: crossings(c, 0.2), 1, how="max",
                             accept=lambda k, x: x[1] < 1.8)
    assert best[0] == 0 and best[1][1] == pytest.approx(1.04, abs=1e-12)
    assert deciding_crossing(curves, lambda c: crossings(c, 3.0), 1) is None


def test_refined_crossings_drop_a_newton_that_jumps_and_duplicates():
    c = _Curve(1.0, 1.0)
    # a polyline far from the curve: Newton lands on the curve, more than max_shift away
    far = c.points + [0.0, 0.7]
    assert refined_crossings(c.system, far, "x", 0.3, ordinate="y", max_shift=0.5) == []
    (x,) = refined_crossings(c.system, far, "x", 0.3)
    assert x[1] == pytest.approx(1.09, abs=1e-12)
    # the curve traced twice (back a little above): two crossings, one point of the curve
    doubled = np.vstack([c.points, (c.points + [0.0, 0.01])[::-1]])
    assert len(line_crossings(doubled, 0, 0.3)) == 2
    assert len(refined_crossings(c.system, doubled, "x", 0.3, ordinate="y")) == 1

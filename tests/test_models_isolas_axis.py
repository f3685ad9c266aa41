"""The isola grid check and points on a curve (issue 10).

f = lam + a exp(-lam t1) + b exp(-lam t2) (two delays) has the fold line
f(0) = a + b = 0 in closed form.  A symmetric grid of the box puts grid points on
it (to rounding): their counts are no side's, and a count change next to them is
not a missed Hopf curve (before, 17 such segments were searched in vain in the
docs' box, half of the box's time).
"""

import numpy as np

import ddecont.models.curves as mc
from ddecont.bifurcation.curve_search import batch_counts
from ddecont.models.analysis import ModelSystems
from ddecont.models.file import DDEModel

TWO_DELAYS = """
variables = ["x"]
parameters = { a = 1.0, b = 0.5, t1 = 1.0, t2 = 2.0 }
equations = ["-a*x(t - t1) - b*x(t - t2)"]
"""


def test_a_point_on_the_fold_line_has_no_side_count():
    S = ModelSystems(DDEModel.from_string(TWO_DELAYS), "a", "b", {})
    on, off = S.point(-2.0, 2.0), S.point(-2.0, 1.9)
    with_axis = batch_counts(S.cf, [on, off, None])
    assert with_axis[1] is not None and with_axis[2] is None
    assert with_axis[0] is not None  # the zero root is stepped around, not counted
    assert batch_counts(S.cf, [on, off, None], on_axis=False) == [None, with_axis[1], None]


def test_no_grid_segment_searched_for_the_fold_line():
    m = DDEModel.from_string(TWO_DELAYS)
    seen = []
    orig = mc.unexplained_segments

    def spy(*a, **k):
        out = orig(*a, **k)
        seen.append(out)
        return out

    mc.unexplained_segments = spy
    try:
        g = mc.grid_lines(-4.0, 4.0, 17)
        assert np.min(np.abs(g[:, None] + g[None, :])) < 1e-15  # grid points on a + b = 0
        res = mc.model_curves(m, "hopf", "a", "b", (-4.0, 4.0), (-4.0, 4.0))
    finally:
        mc.unexplained_segments = orig
    assert seen == [[]]
    # the curves are the closed form a = -w cos(2w) / sin(w), b = w cos(w) / sin(w)
    assert res.curves
    for c in res.curves:
        for x in c.records:
            w = x["omega"]
            assert abs(x["a"] + w * np.cos(2 * w) / np.sin(w)) < 1e-8
            assert abs(x["b"] - w * np.cos(w) / np.sin(w)) < 1e-8

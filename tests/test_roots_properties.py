"""Property tests: counts are invariant under deformations that cross no zero."""

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ddecont.characteristic import CharacteristicFunction
from ddecont.roots.contours import Circle, Rectangle
from ddecont.roots.counting import count_zeros
from ddecont.roots.locate import find_roots

SCALAR = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
P = dict(a=0.3, b=-2.5, tau=1.7)
F = lambda z: SCALAR(z, **P)  # noqa: E731
DF = lambda z: SCALAR.dlam(z, **P)  # noqa: E731
BIG = Rectangle(-4.0, 4.0, -30.0, 30.0)
LOCATED = find_roots(F, DF, BIG).roots

coord = st.floats(-0.95, 0.95)


@settings(max_examples=40, deadline=None)
@given(coord, coord, coord, coord)
def test_rectangle_count_equals_located_roots_inside(u0, u1, v0, v1):
    assume(abs(u1 - u0) > 0.05 and abs(v1 - v0) > 0.05)
    x0, x1 = sorted((4 * u0, 4 * u1))
    y0, y1 = sorted((30 * v0, 30 * v1))
    box = Rectangle(x0, x1, y0, y1)
    assume(np.min(box.distance(LOCATED)) > 1e-3)
    assert count_zeros(F, box, DF).count == int(np.sum(box.contains(LOCATED)))


@settings(max_examples=30, deadline=None)
@given(st.floats(-3, 3), st.floats(-20, 20), st.floats(0.2, 8))
def test_circle_count_equals_located_roots_inside(x, y, r):
    c = Circle(complex(x, y), r)
    assume(np.all(np.abs(np.abs(LOCATED - c.center) - r) > 1e-3))
    # the circle must stay within the box where all roots are known
    assume(BIG.contains(np.array([c.center + r, c.center - r, c.center + 1j * r,
                                  c.center - 1j * r])).all())
    assert count_zeros(F, c).count == int(np.sum(np.abs(LOCATED - c.center) < r))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.complex_numbers(max_magnitude=2.0), min_size=1, max_size=8),
       st.floats(0.5, 2.5))
def test_polynomial_count_stable_under_radius_change(roots, r):
    roots = np.array(roots, dtype=complex)
    d = np.abs(np.abs(roots) - r)
    assume(np.all(d > 1e-3))
    f = lambda z: np.prod(np.asarray(z)[..., None] - roots, axis=-1)  # noqa: E731
    n = int(np.sum(np.abs(roots) < r))
    gap = min(float(np.min(d)), r)  # a smaller circle must keep a positive radius
    # two radii on the same side of every root give the same, correct count
    assert count_zeros(f, Circle(0, r)).count == n
    assert count_zeros(f, Circle(0, r + 0.5 * gap)).count == n
    assert count_zeros(f, Circle(0, r - 0.5 * gap)).count == n

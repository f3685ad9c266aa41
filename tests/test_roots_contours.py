"""Contours: closure, orientation, membership, subdivision, parametrisation."""

import numpy as np
import pytest

from ddecont.roots.contours import (Arc, Circle, Contour, Rectangle, RightHalfDisc,
                                    RightRectangle, Segment)


def _integral(contour, g, n=200):
    """Gauss-Legendre integral of g(z) dz over the contour, from point/tangent."""
    x, w = np.polynomial.legendre.leggauss(n)
    tot = 0j
    for k in range(contour.npieces):
        t = k + (x + 1) / 2
        tot += np.sum(g(contour.point(t)) * contour.tangent(t) * w / 2)
    return tot


@pytest.mark.parametrize("contour, inside, outside", [
    (Rectangle(-1, 2, -0.5, 3), [0.5 + 1j, 1.9 + 2.9j], [2.1, -0.6j]),
    (Circle(1 + 1j, 0.5), [1 + 1.4j], [1 + 1.6j, 0]),
    (RightHalfDisc(2.0), [1 + 0.5j, 0.1], [-0.1, 2.1, 1.5 + 1.5j]),
    (RightHalfDisc(2.0, [(0.5, 0.1)]), [0.2 + 0.5j, 0.05 + 0.7j], [0.05 + 0.5j, -0.1]),
    (RightRectangle(1.0, 3.0), [0.5 + 2.9j], [-0.1, 1.1, 3.1j]),
])
def test_orientation_and_membership(contour, inside, outside):
    # (1/2 pi i) \oint dz / (z - z0) is 1 inside (counter-clockwise), 0 outside
    for z0 in inside:
        w = _integral(contour, lambda z: 1 / (z - z0), 400) / (2j * np.pi)
        assert abs(w - 1) < 1e-8
        assert contour.contains(z0)
        assert contour.winding_number_of(z0) == 1
    for z0 in outside:
        w = _integral(contour, lambda z: 1 / (z - z0), 400) / (2j * np.pi)
        assert abs(w) < 1e-8
        assert not contour.contains(z0)
        assert contour.winding_number_of(z0) == 0


def test_lengths_match_closed_forms():
    assert Circle(0, 2).length == pytest.approx(4 * np.pi)
    assert Rectangle(0, 3, 0, 1).length == pytest.approx(8)
    assert RightHalfDisc(1).length == pytest.approx(np.pi + 2)
    # indentation replaces a segment of length 2r by a semicircle of length pi r
    assert RightHalfDisc(1, [(0.2, 0.1)]).length == pytest.approx(np.pi + 2 - 0.2 + 0.1 * np.pi)
    # area by Green's theorem, (1/2i) \oint conj(z) dz
    assert _integral(RightHalfDisc(1.5), np.conj).imag / 2 == pytest.approx(np.pi * 1.5**2 / 2)


def test_rectangle_subdivision_tiles_parent():
    rng = np.random.default_rng(1)
    for box in (Rectangle(0, 4, 0, 1), Rectangle(0, 1, -3, 3)):
        kids = box.subdivide(0.3)
        z = box.x0 + (box.x1 - box.x0) * rng.random(500) + 1j * (
            box.y0 + (box.y1 - box.y0) * rng.random(500))
        n_in = sum(k.contains(z).astype(int) for k in kids)
        assert np.all(n_in == 1)  # generic points fall in exactly one child


def test_circle_subdivision_tiles_disc():
    c = Circle(0.3, 2.0)
    kids = c.subdivide()
    rng = np.random.default_rng(2)
    z = 0.3 + 1.9 * np.sqrt(rng.random(300)) * np.exp(2j * np.pi * rng.random(300))
    n_in = sum(k.winding_number_of(z) for k in kids)
    assert np.all(n_in == 1)


def test_distance_rectangle_closed_form():
    r = Rectangle(0, 2, 0, 1)
    assert r.distance(1 + 0.25j) == pytest.approx(0.25)
    assert r.distance(3 + 2j) == pytest.approx(np.sqrt(2))


@pytest.mark.parametrize("make", [
    lambda: Rectangle(1, 0, 0, 1),
    lambda: Rectangle(0, 1, 0, np.nan),
    lambda: Circle(0, -1),
    lambda: Circle(np.inf, 1),
    lambda: RightHalfDisc(1, [(0.95, 0.1)]),
    lambda: RightHalfDisc(1, [(0.1, 0.1), (0.15, 0.1)]),
    lambda: Segment(1, 1),
    lambda: Contour([Segment(0, 1), Segment(1, 1j)]),
    lambda: Rectangle(0, 1, 0, 1).subdivide(1.5),
])
def test_bad_input_raises_value_error(make):
    with pytest.raises(ValueError):
        make()


def test_arc_tangent_is_derivative_of_point():
    a = Arc(0.5j, 2.0, 0.3, -1.2)
    s = np.linspace(0.1, 0.9, 5)
    h = 1e-6
    fd = (a.point(s + h) - a.point(s - h)) / (2 * h)
    assert np.allclose(fd, a.tangent(s), atol=1e-8)

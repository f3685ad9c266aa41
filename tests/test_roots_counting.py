"""Argument-principle counts against functions with known zeros."""

import numpy as np
import pytest

from ddecont.errors import RootCountError
from ddecont.roots.contours import Circle, Rectangle, RightHalfDisc
from ddecont.roots.counting import CountResult, count_zeros


def poly(roots):
    roots = np.asarray(roots, dtype=complex)

    def f(z):
        return np.prod(np.asarray(z)[..., None] - roots, axis=-1)

    def df(z):
        z = np.asarray(z)
        return f(z) * np.sum(1 / (z[..., None] - roots), axis=-1)
    return f, df


ROOTS = [0.5 + 0.5j, -0.3j, 0.2, 2 + 2j, 0.99, -0.7 - 0.6j]


@pytest.mark.parametrize("use_df", [False, True])
@pytest.mark.parametrize("contour", [Rectangle(-1, 1, -1, 1), Circle(0, 1.2), Circle(1, 0.45),
                                     Rectangle(-3, 3, -3, 3), RightHalfDisc(1.5, [(-0.3, 0.05)])])
def test_polynomial_counts_equal_roots_inside(contour, use_df):
    f, df = poly(ROOTS)
    expected = int(np.sum(contour.contains(np.array(ROOTS))))
    res = count_zeros(f, contour, df if use_df else None)
    assert res.count == expected
    assert res.status == "ok"
    # min |f| seen cannot be below the true minimum of |f| on the contour (dense sampling)
    _, z = contour.sample(20000)
    assert res.min_abs_f >= np.min(np.abs(f(z))) * (1 - 1e-6)


@pytest.mark.parametrize("use_df", [False, True])
@pytest.mark.parametrize("offset, inside", [(1e-4, True), (-1e-4, False), (1e-8, True),
                                            (-1e-8, False)])
def test_root_just_inside_or_outside(offset, inside, use_df):
    # root at 0.99; circle radius 0.99 + offset
    f, df = poly(ROOTS)
    res = count_zeros(f, Circle(0, 0.99 + offset), df if use_df else None)
    others = np.array([r for r in ROOTS if r != 0.99])
    base = int(np.sum(np.abs(others) < 0.99))  # all other roots are far from the circle
    assert res.count == base + (1 if inside else 0)
    assert res.min_distance < 10 * abs(offset)


@pytest.mark.parametrize("use_df", [False, True])
@pytest.mark.parametrize("contour", [Circle(0, 0.99), Rectangle(-1, 0.2, -1, 1),
                                     Rectangle(-1, 0.2 + 1e-13, -1, 1),
                                     RightHalfDisc(1.0)])
def test_root_on_contour_raises(contour, use_df):
    f, df = poly(ROOTS)
    with pytest.raises(RootCountError) as info:
        count_zeros(f, contour, df if use_df else None)
    res = info.value.result
    assert res.count is None and res.status == "root-near-contour"
    # the suspect point is next to one of the true roots
    assert min(abs(res.suspects[0] - np.array(ROOTS))) < 1e-3


def test_multiple_roots_counted_with_multiplicity():
    def f(z):
        return (z - 1) ** 3 * (z + 2) * (z - 0.5j) ** 2 * np.exp(z)

    def df(z):
        return f(z) * (3 / (z - 1) + 1 / (z + 2) + 2 / (z - 0.5j) + 1)
    assert count_zeros(f, Circle(0, 3), df).count == 6
    assert count_zeros(f, Circle(1, 1e-3)).count == 3
    assert count_zeros(f, Circle(0.5j, 0.2), df).count == 2
    assert count_zeros(f, Rectangle(-3, 0.9, -1, 1)).count == 3


def test_sine_zeros_in_a_long_box():
    # zeros of sin at k*pi: k = -6..6 inside |Re z| < 20
    res = count_zeros(np.sin, Rectangle(-20, 20, -2, 1), np.cos)
    assert res.count == 13


def test_zero_free_function():
    res = count_zeros(np.exp, Rectangle(-5, 5, -30, 30), np.exp)
    assert res.count == 0


def test_nonfinite_function_raises():
    with pytest.raises(RootCountError, match="not finite"), np.errstate(all="ignore"):
        count_zeros(lambda z: 1 / (z - 0.5), Circle(0, 0.5 + 1e-300))


def test_budget_exhaustion_raises():
    f, df = poly(ROOTS)
    with pytest.raises(RootCountError, match="budget"):
        count_zeros(f, Circle(0, 0.99 + 1e-8), max_evaluations=100)


def test_bad_arguments():
    f, df = poly(ROOTS)
    with pytest.raises(ValueError):
        count_zeros(f, "circle")
    with pytest.raises(ValueError):
        count_zeros(f, Circle(0, 1), min_distance=-1)


def test_result_json_roundtrip():
    f, df = poly(ROOTS)
    res = count_zeros(f, Circle(0, 1.2), df)
    back = CountResult.from_json(res.to_json())
    assert back.count == res.count and back.evaluations == res.evaluations
    assert back.min_abs_f == res.min_abs_f and back.status == "ok"
    assert "count=" in repr(back)

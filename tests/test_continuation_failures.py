"""Failures are reported, not raised mid-way; only a bad start or bad input raises."""

import warnings

import numpy as np
import pytest

from ddecont.continuation import ContinuationParameters, continue_curve
from ddecont.errors import ContinuationError


def test_singularity_on_path_gives_failed_status_with_points():
    # y = sqrt(1 - x) ends at x = 1 (F undefined beyond, dF/dx infinite there)
    F = lambda v: [v[1] - np.sqrt(1 - v[0])]  # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        b = continue_curve(F, [0.0, 1.0], direction=[1, 0])
    assert b.status == "failed"
    assert "minimum step" in b.message and "non-finite" in b.message
    assert len(b) > 10
    x, y = b.points.T
    assert np.all(x < 1) and x[-1] > 0.999  # got close to the end point
    np.testing.assert_allclose(y, np.sqrt(1 - x), atol=1e-10)


def test_curve_running_to_infinity_stopped_by_box():
    # y = tan(x) written as cos(x) y - sin(x) = 0: near x = pi/2 the curve becomes
    # vertical and runs to infinity; the box stops it exactly at y = 1e3
    F = lambda v: [np.cos(v[0]) * v[1] - np.sin(v[0])]  # noqa: E731
    b = continue_curve(F, [0.0, 0.0], direction=[1, 0], bounds={1: (-1e3, 1e3)},
                       params=ContinuationParameters(h_max=1.0))
    assert b.status == "bounds"
    np.testing.assert_allclose(b.points[-1][1], 1e3, rtol=1e-12)
    np.testing.assert_allclose(b.points[-1][0], np.arctan(1e3), atol=1e-10)


def test_bad_start_raises_continuation_error():
    F = lambda v: [v[0] ** 2 + v[1] ** 2 + 1]  # no real solution  # noqa: E731
    with pytest.raises(ContinuationError, match="start point"):
        continue_curve(F, [0.5, 0.5])


def test_singular_start_raises():
    # x^2 - y^2 = 0 at the origin: a branch point, no unique tangent
    F = lambda v: [v[0] ** 2 - v[1] ** 2]  # noqa: E731
    J = lambda v: [[2 * v[0], -2 * v[1]]]  # noqa: E731
    with pytest.raises(ContinuationError):
        continue_curve(F, [0.0, 0.0], jac=J)


@pytest.mark.parametrize("x0, match", [([np.nan, 0.0], "finite"), ([], "non-empty")])
def test_bad_x0(x0, match):
    with pytest.raises(ValueError, match=match):
        continue_curve(lambda v: [v[0]], x0)


def test_wrong_residual_size():
    with pytest.raises(ValueError, match="R\\^2 to R\\^1"):
        continue_curve(lambda v: [v[0], v[1]], [1.0, 0.0])


def test_bad_bounds_and_start_outside():
    F = lambda v: [v[0] ** 2 + v[1] ** 2 - 1]  # noqa: E731
    with pytest.raises(ValueError, match="lo < hi"):
        continue_curve(F, [1.0, 0.0], bounds={0: (1, -1)})
    with pytest.raises(ValueError, match="outside the bounds"):
        continue_curve(F, [1.0, 0.0], bounds={0: (-0.5, 0.5)})
    with pytest.raises(ValueError, match="unknown coordinate"):
        continue_curve(F, [1.0, 0.0], bounds={"z": (-0.5, 0.5)}, names=("x", "y"))


def test_bad_direction():
    F = lambda v: [v[0] ** 2 + v[1] ** 2 - 1]  # noqa: E731
    with pytest.raises(ValueError, match="orthogonal"):
        continue_curve(F, [1.0, 0.0], direction=[1.0, 0.0])
    with pytest.raises(ValueError, match="direction"):
        continue_curve(F, [1.0, 0.0], direction=2)


@pytest.mark.parametrize("kw", [{"h_min": -1}, {"h_max": np.inf}, {"h_initial": 1.0},
                                {"max_steps": 0}, {"predictor": "euler"}, {"shrink": 1.5},
                                {"grow": 0.5}])
def test_parameters_validated(kw):
    with pytest.raises(ValueError, match="ContinuationParameters"):
        ContinuationParameters(**kw)

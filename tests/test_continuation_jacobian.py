"""Finite-difference fallback Jacobian and tangents against analytic values."""

import numpy as np
from hypothesis import given, settings, strategies as st

from ddecont.continuation import (SingularJacobian, continue_curve, finite_difference_jacobian,
                                  tangent_vector)
import pytest


def F(v):
    x, y, z = v
    return np.array([np.sin(x) * y + z ** 3, np.exp(x * z) - y ** 2])


def J(v):
    x, y, z = v
    return np.array([[np.cos(x) * y, np.sin(x), 3 * z ** 2],
                     [z * np.exp(x * z), -2 * y, x * np.exp(x * z)]])


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_central_differences_match_analytic(v):
    v = np.array(v)
    Jfd = finite_difference_jacobian(F, v)
    scale = max(1.0, np.abs(J(v)).max())
    # central differences: error O(d^2 f''') + O(eps/d), about 1e-9 relative here
    assert np.max(np.abs(Jfd - J(v))) < 1e-8 * scale * 10


def test_tangent_is_unit_null_vector_with_positive_determinant():
    A = np.array([[1.0, 2.0, 3.0], [0.0, 1.0, -1.0]])
    t = tangent_vector(A)
    np.testing.assert_allclose(A @ t, 0, atol=1e-15)
    assert abs(np.linalg.norm(t) - 1) < 1e-15
    assert np.linalg.det(np.vstack([A, t])) > 0
    # the null vector by hand: cross product of the rows
    c = np.cross(A[0], A[1])
    np.testing.assert_allclose(t, c / np.linalg.norm(c), atol=1e-15)
    np.testing.assert_allclose(tangent_vector(A, reference=-c), -c / np.linalg.norm(c),
                               atol=1e-15)


def test_rank_deficient_raises():
    with pytest.raises(SingularJacobian):
        tangent_vector(np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]]))


def test_fd_and_analytic_continuations_agree():
    x0 = [0.3, 1.2, 0.0]
    b_an = continue_curve(F, x0, jac=J, bounds={0: (-1, 1)})
    b_fd = continue_curve(F, x0, bounds={0: (-1, 1)})
    assert b_an.status == b_fd.status == "bounds"
    np.testing.assert_allclose(b_fd.points[-1], b_an.points[-1], atol=1e-9)
    for pt in b_fd.points:
        assert np.max(np.abs(F(pt))) < 1e-10

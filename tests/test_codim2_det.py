"""The mpmath determinant of the codimension-two systems on exactly singular minors."""

import mpmath
import numpy as np

from ddecont.bifurcation.codim2 import _det


def test_det_of_an_exactly_singular_matrix_is_zero():
    """Elimination leaves an all-zero column (mpmath.det raises TypeError there):
    the determinant is 0 by cofactor expansion, 4 - 4 + 0."""
    assert _det([[1, 2, 3], [2, 4, 5], [0, 0, 1]]) == 0


def test_det_agrees_with_numpy_on_a_regular_matrix():
    rows = [[2.0, -1.0, 0.5, 3.0], [1.0, 4.0, -2.0, 0.0], [0.0, 1.5, 1.0, -1.0],
            [3.0, 0.0, 2.0, 1.0]]
    assert abs(float(_det([[mpmath.mpf(v) for v in r] for r in rows]))
               - np.linalg.det(np.array(rows))) < 1e-12

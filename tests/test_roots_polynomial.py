"""ddecont.roots.polynomial: certified polynomial counts, against polynomials built from known roots.

Independent references: the roots a polynomial is built from (``numpy.poly``
expands the product ``prod (lam - r_j)``, no root finding), the conjugate
polynomial's roots, exact rational cases, a cyclotomic polynomial whose Routh
array is degenerate (roots ``exp(2 pi i k / 5)``), and a multiple root near the
axis that rounding splits across it.
"""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from ddecont.errors import RootCountError
from ddecont.roots.polynomial import (AXIS_TOL, MARGIN_TOL, axis_margin, cluster_roots,
                                      count_polynomial_unstable, pick_rightmost,
                                      polynomial_unstable_counts, polyroots_mp,
                                      routh_sign_changes)

# real parts kept away from the axis (|Re| >= 0.05) and moduli <= 3: well conditioned
_re = st.floats(0.05, 3.0).flatmap(lambda x: st.sampled_from([x, -x]))
_im = st.floats(0.1, 3.0)


def _match(found, expected, tol):
    """Every expected root has a found root within ``tol`` (multiset matching; ``tol`` a
    number or a function of the expected root)."""
    found = list(found)
    for r in expected:
        j = int(np.argmin([abs(f - r) for f in found]))
        t = tol(r) if callable(tol) else tol
        assert abs(found[j] - r) < t, (found, expected, t)
        found.pop(j)


def _perturbation_tol(c, roots):
    """How far the roots of the rounded coefficients ``c`` may move in double precision.

    A root ``r`` of multiplicity ``m`` of ``p`` moves by ``delta`` with
    ``|p^(m)(r)| delta^m / m! ~ |delta p(r)|``; a backward-stable eigenvalue solver (the
    companion matrix) perturbs the coefficients by about ``n eps |c|``, so
    ``|delta p(r)| <= n eps sum |c_i| |r|^(n-i)``.  With 100 times that noise (a factor
    100 for simple roots, 4.6 for triple ones), and at least 1e-9.
    """
    c = np.asarray(c, dtype=complex)
    n = len(c) - 1
    eps = np.finfo(float).eps

    def tol(r):
        m = sum(abs(complex(q) - complex(r)) == 0 for q in roots)
        dp = np.polyder(c, m) if m else c
        dpm = abs(np.polyval(dp, r))
        noise = n * eps * float(np.sum(np.abs(c) * abs(r) ** np.arange(n, -1, -1)))
        if dpm == 0:
            return 1e-3
        return max((100 * math.factorial(m) * noise / dpm) ** (1.0 / m), 1e-9)
    return tol


@settings(max_examples=60, deadline=None)
@given(st.lists(_re, min_size=0, max_size=3), st.lists(st.tuples(_re, _im), min_size=0,
                                                       max_size=3))
@example(reals=[2.0], pairs=[(2.0, 0.125)] * 3)   # a triple pair next to a real root
@example(reals=[1.0], pairs=[(1.0, 1.0)] * 2)     # a double pair level with the rightmost
@example(reals=[0.1], pairs=[(-0.05, 1.0)])       # the lam^2 coefficient is exactly 0
def test_real_coefficients_from_known_roots(reals, pairs):
    roots = list(reals) + [complex(x, y) for x, y in pairs] + [complex(x, -y) for x, y in pairs]
    if not roots:
        roots = [-1.0]
    c = np.poly(roots).real  # conjugate-closed set: real coefficients
    expected = sum(complex(r).real > 0 for r in roots)
    res = count_polynomial_unstable(c)
    assert res.count == expected and res.status == "ok" and res.on_axis == []
    tol = _perturbation_tol(c, roots)  # a k-fold root is good to about eps**(1/k) (scaled)
    _match(res.roots, roots, tol)
    changes = routh_sign_changes(c[None, :])[0]  # Routh's theorem on its own
    if np.isnan(changes):  # a zero pivot (e.g. an exactly zero coefficient): the array of
        changes = routh_sign_changes(np.convolve(c, [1.0, 0.75])[None, :])[0]  # p (lam + 3/4)
    assert changes == expected
    top = max(complex(r).real for r in roots)  # any root with (nearly) this real part may be
    assert abs(res.rightmost.real - top) < max(map(tol, roots))  # reported as the rightmost
    assert res.rightmost.imag >= -1e-9


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_re, st.floats(-3.0, 3.0)), min_size=1, max_size=6),
       st.complex_numbers(min_magnitude=0.5, max_magnitude=2.0))
def test_complex_coefficients_from_known_roots(roots, lead):
    roots = [complex(x, y) for x, y in roots]
    c = lead * np.poly(roots)  # complex coefficients: no conjugate symmetry
    expected = sum(r.real > 0 for r in roots)
    res = count_polynomial_unstable(c)
    assert res.count == expected and res.status == "ok"
    _match(res.roots, roots, 1e-3)  # a k-fold root is good to about eps**(1/k)
    # the real polynomial p * conj(p) has the roots of p and their conjugates: twice the count
    # (times lam + s, one more stable root, where the array is degenerate)
    prod = np.convolve(c, c.conj()).real
    counts = [routh_sign_changes(np.convolve(prod, [1.0, s])[None, :])[0] for s in (0.7, 1.3)]
    assert [n for n in counts if not np.isnan(n)][0] == 2 * expected
    # conj(p) has the conjugate roots and the same count
    assert count_polynomial_unstable(c.conj()).count == expected


def test_vectorised_rows_agree_with_single_calls():
    rng = np.random.default_rng(7)
    rows, expected = [], []
    for _ in range(20):
        r = rng.uniform(-2, 2, 2) + 1j * rng.uniform(0.2, 2, 2)
        roots = list(r) + list(r.conj())
        rows.append(np.poly(roots).real)
        expected.append(sum(z.real > 0 for z in roots))
    count, roots, axis, cert = polynomial_unstable_counts(np.array(rows))
    assert list(count) == expected and cert.all() and not axis.any()
    assert roots.shape == (20, 4)


def test_roots_on_the_axis_are_reported_not_counted():
    # (lam^2 + 4)(lam + 1)(lam - 3): +-2i on the axis, one unstable root
    c = np.polymul(np.polymul([1, 0, 4], [1, 1]), [1, -3])
    res = count_polynomial_unstable(c)
    assert res.count == 1 and res.status == "on-axis"
    _match(res.on_axis, [2j, -2j], 1e-12)
    with pytest.raises(RootCountError, match="on the imaginary axis"):
        count_polynomial_unstable(c, allow_on_axis=False)
    # complex coefficients: (lam - 2i)(lam + 1 - i): one root on the axis, none unstable
    c = np.poly([2j, -1 + 1j])
    res = count_polynomial_unstable(c)
    assert res.count == 0 and res.status == "on-axis"
    _match(res.on_axis, [2j], 1e-12)


def test_axis_band_edges():
    scale = 1 + abs(complex(1e-6, 1.0))
    inside = 0.5 * AXIS_TOL * scale  # counts as on the axis
    c = np.poly([complex(inside, 1), complex(inside, -1), -2.0]).real
    res = count_polynomial_unstable(c)
    assert res.count == 0 and len(res.on_axis) == 2
    # 1e-6 to the right: outside the band, counted, and the Routh array agrees
    c = np.poly([complex(1e-6, 1), complex(1e-6, -1), -2.0]).real
    res = count_polynomial_unstable(c)
    assert res.count == 2 and res.status == "ok"


def test_roots_symmetric_about_the_origin_zero_routh_row():
    # lam^2 - 1 and (lam^2 - 4)(lam^2 - 2 lam + 5)(lam + 3): a whole Routh row vanishes; the
    # auxiliary polynomial's derivative continues the array
    for roots in ([1.0, -1.0], [2.0, -2.0, 1 + 2j, 1 - 2j, -3.0], [0.5, -0.5, 0.5j + 0.5,
                                                                    -0.5j + 0.5, -0.5 + 0.5j,
                                                                    -0.5 - 0.5j]):
        c = np.poly(roots).real
        expected = sum(complex(r).real > 0 for r in roots)
        assert routh_sign_changes(c[None, :])[0] == expected
        assert count_polynomial_unstable(c).count == expected


def test_degenerate_routh_array_is_retried_on_a_multiple():
    # 1 + lam + lam^2 + lam^3 + lam^4 = (lam^5 - 1)/(lam - 1): roots exp(2 pi i k / 5), k = 1..4,
    # two with Re > 0 (cos 72 deg > 0); the Routh array hits a zero pivot in a non-zero row, and
    # the count is certified on p(lam) (lam + s) (one more root, stable) instead
    c = np.ones(5)
    assert np.isnan(routh_sign_changes(c[None, :])[0])
    res = count_polynomial_unstable(c)
    assert res.count == 2 and res.status == "ok"
    _match(res.roots, [np.exp(2j * np.pi * k / 5) for k in range(1, 5)], 1e-12)


def test_roots_too_near_the_axis_raise():
    # a 4-fold pair at 1e-5 +- i (and -1): rounding the coefficients splits each 4-fold root by
    # about eps**(1/4) ~ 1e-4, across the axis -- the companion matrix finds 4 roots right of
    # the axis instead of 8, and the Routh array agrees with it: only the margin catches it
    roots = [complex(1e-5, 1)] * 4 + [complex(1e-5, -1)] * 4 + [-1.0]
    c = np.poly(roots).real
    count, r, axis, cert = polynomial_unstable_counts(c)
    assert not cert[0] and axis_margin(c[None, :], r, axis)[0] <= MARGIN_TOL
    with pytest.raises(RootCountError, match="too near the imaginary axis"):
        count_polynomial_unstable(c)
    # the same pair simple and well away (1e-2): certified and right
    c = np.poly([complex(1e-2, 1), complex(1e-2, -1), -1.0]).real
    assert count_polynomial_unstable(c).count == 2
    # complex coefficients: a double root at 1e-7 + 2i
    c = np.poly([complex(1e-7, 2)] * 2 + [-1 + 1j])
    with pytest.raises(RootCountError, match="too near"):
        count_polynomial_unstable(c)


def test_bad_input():
    for bad in ([[0.0, 1.0, 2.0]], [[1.0]], [[1.0, np.nan]], [[np.inf, 1.0]]):
        with pytest.raises(ValueError):
            polynomial_unstable_counts(bad)
    with pytest.raises(ValueError):
        count_polynomial_unstable([[1.0, 2.0], [1.0, 3.0]])


def test_pick_rightmost():
    assert pick_rightmost([]) is None
    assert pick_rightmost([-1, 1 - 2j, 1 + 2j, 0.5]) == 1 + 2j
    assert pick_rightmost([3.0, 1 + 5j]) == 3.0


def test_polyroots_mp_and_clusters_of_a_double_root():
    # (lam - 1/3)^2 (lam + 2) (lam^2 + 1) at 40 digits: the double root splits, its cluster mean
    # is 1/3 to the working accuracy
    with mpmath.workdps(40):
        third = mpmath.mpf(1) / 3
        c = [mpmath.mpf(1)]
        for r in (third, third, -2, 1j, -1j):
            c = [x - r * y for x, y in zip(c + [0], [0] + c)]
        roots = polyroots_mp(c, 40)
        groups = cluster_roots(roots, mpmath.mpf(10) ** -10)
        assert sorted(k for _, k in groups) == [1, 1, 1, 2]
        double = [z for z, k in groups if k == 2][0]
        assert abs(double - third) < mpmath.mpf(10) ** -30
        assert min(abs(z - (-2)) for z, _ in groups) < mpmath.mpf(10) ** -35

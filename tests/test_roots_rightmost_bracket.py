"""The rightmost root by shifted counts (:func:`ddecont.roots.rightmost_bracket.rightmost_root`),
against Lambert W, and the number of certified box counts it needs.

For ``f(lam) = lam + c exp(-lam tau)`` the roots are ``W_j(-c tau) / tau`` over all branches
``j`` of Lambert W; the rightmost is the maximum over branches (branch 0 for real ``c > 0``,
and for complex ``c`` some branch near 0, so branches -4..4 are compared).
"""

from __future__ import annotations

import cmath

import numpy as np
import pytest
from scipy.special import lambertw

import ddecont.roots.rightmost_bracket as rb
from ddecont.characteristic import CharacteristicFunction
from ddecont.roots.rightmost_bracket import rightmost_root

REAL = CharacteristicFunction.from_string("lam + k*exp(-lam*tau)", ["k", "tau"])
COMPLEX = CharacteristicFunction.from_string("lam + k*exp(I*phi)*exp(-lam*tau)",
                                             ["k", "phi", "tau"])


def _lambert_rightmost(c, tau):
    roots = [complex(lambertw(-c * tau, j)) / tau for j in range(-4, 5)]
    top = max(z.real for z in roots)
    return max((z for z in roots if abs(z.real - top) < 1e-12), key=lambda z: z.imag)


@pytest.mark.parametrize("k, tau", [(0.2, 1.0), (1.0, 1.0), (1.4, 1.3), (2.0, 0.7),
                                    (0.5, 4.0), (3.0, 2.0)])
def test_real_coefficients_match_lambert_w(k, tau):
    z = rightmost_root(REAL, params={"k": k, "tau": tau})
    ref = _lambert_rightmost(k, tau)
    assert abs(z - ref) < 1e-10 * (1 + abs(ref))


@pytest.mark.parametrize("k, phi, tau", [(1.0, 0.3, 1.0), (0.7, -1.1, 2.0), (2.0, 2.5, 0.5),
                                         (1.3, 1.57, 1.6)])
def test_complex_coefficients_match_lambert_w(k, phi, tau):
    z = rightmost_root(COMPLEX, params={"k": k, "phi": phi, "tau": tau})
    ref = _lambert_rightmost(k * cmath.exp(1j * phi), tau)
    assert abs(z - ref) < 1e-10 * (1 + abs(ref))


def test_isolation_counts_one_half_per_split(monkeypatch):
    """Each split counts one half (the other is the certified rest), and Newton is tried on
    every one-root box, so a conjugate pair is isolated with a handful of box counts."""
    calls = []
    real = rb.count_zeros

    def counting(*a, **kw):
        calls.append(1)
        return real(*a, **kw)

    monkeypatch.setattr(rb, "count_zeros", counting)
    z = rightmost_root(REAL, params={"k": 1.4, "tau": 1.3})
    assert abs(z - _lambert_rightmost(1.4, 1.3)) < 1e-10
    assert len(calls) <= 4

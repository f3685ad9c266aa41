"""The rotating state's quartic counts (``rotating_unstable_count``, the engine's certified
polynomial count) against the argument principle on the same quartic
(:func:`ddecont.roots.count_unstable` on ``rotating_nonhomogeneous``, Eq. 11)."""

import numpy as np
import pytest

from ddecont.models.swarm import rotating_curves as rot
from ddecont.models.swarm.characteristic import rotating_nonhomogeneous
from ddecont.roots import count_unstable


@pytest.mark.parametrize("a, tau", [(3.5, 1.0), (4.0, 1.0), (2.0, 2.0), (5.0, 1.0),
                                    (1.0, 3.0)])
def test_quartic_count_matches_the_argument_principle(a, tau):
    om = rot.omega_for(a, tau, 1.0, 0)
    assert om is not None
    n = rot.rotating_unstable_count(a, tau)
    assert n is not None
    cf = rotating_nonhomogeneous()
    ref = count_unstable(cf, a=a, tau=tau, m=1.0, alpha=1.0, beta=1.0, Omega=om).count
    assert n == ref
    r = rot.quartic_roots(a, tau, om)
    coeffs = rot.quartic_coefficients(a, tau, om)
    assert np.max(np.abs(np.polyval(coeffs, r))) < 1e-9 * np.sum(np.abs(coeffs)) * \
        max(1.0, float(np.max(np.abs(r)))) ** 4


def test_side_count_is_none_without_a_state():
    assert rot.omega_for(1.0, 1.0, 1.0, 0) is None
    assert rot.side_count(1.0, 1.0) is None

"""Growth rate and frequency of perturbed states against independently computed roots.

Ring (first harmonic, Eq. 6 with m = alpha = beta = 1):
    f(lam) = (lam^2 + 2 lam - a/2 E)(lam^2 - a/2 E) + (2w(lam+1) - a/(2i) E)(2 w lam - a/(2i) E),
    E = exp(-tau (lam + i w)), w = sqrt(a),
solved by Newton here; the centre of mass oscillates at Im(lam) + sqrt(a/m) in the lab frame
and grows at Re(lam).  lam = -i w is the neutral translation root (avoided).

Rotating state (modes with sum_j A_j = sum_j B_j = 0, mean field): the centre of mass is unperturbed,
so each agent is a single particle pulled towards R e^{i Omega (t - tau)}; its linearisation in
the co-rotating frame (a 4 x 4 real matrix, built by finite differences here, independent of the
paper's Eq. 13) has eigenvalues lam; the spread grows at Re(lam), |r_j| oscillates at |Im(lam)|.
"""

import math
import os
import sys

import numpy as np

from ddecont.simulate import simulate

sys.path.insert(0, os.path.dirname(__file__))
from _swarm_references import ring_f, rotating_single_particle_roots  # noqa: E402
from _swarm_references import ring_root as _ring_root  # noqa: E402


def ring_root(a, tau, guess):
    lam = _ring_root(a, tau, guess)
    assert abs(ring_f(lam, a, tau)) < 1e-10
    assert abs(lam + 1j * math.sqrt(a)) > 1e-3   # not the neutral translation root
    return lam


def leading_ring_root(a, tau):
    """Rightmost root (neutral translation root excluded) from Newton on a grid of guesses."""
    roots = []
    for re in np.linspace(-1.0, 0.5, 7):
        for im in np.linspace(-6.0, 6.0, 25):
            try:
                roots.append(ring_root(a, tau, complex(re, im)))
            except AssertionError:
                continue
    return max(roots, key=lambda z: z.real)


def test_perturbed_ring_growth_and_frequency_match_characteristic_root():
    a, tau = 3.243, 1.65
    lam = ring_root(a, tau, 0.05 + 0.4j)
    assert abs(lam - leading_ring_root(a, tau)) < 1e-8
    assert lam.real > 0
    res = simulate("ring", a=a, tau=tau, N=40, t_end=200, mean_field=True, seed=4)
    assert abs(res.growth_rate - lam.real) < 0.03 * lam.real
    assert res.growth_rate_stderr < 0.01 * lam.real
    assert abs(res.peak_frequency - (lam.imag + math.sqrt(a))) < 0.01 * abs(lam.imag + math.sqrt(a))


def test_stable_ring_decays_at_the_leading_root():
    a, tau = 3.243, 1.4                      # below the Hopf point (tau ~ 1.565)
    lam = leading_ring_root(a, tau)
    assert lam.real < 0
    res = simulate("ring", a=a, tau=tau, N=40, t_end=300, mean_field=True, seed=5,
                   perturbation=1e-3)
    assert abs(res.growth_rate - lam.real) < 0.05 * abs(lam.real)
    assert abs(res.peak_frequency - (lam.imag + math.sqrt(a))) < 0.02 * abs(lam.imag + math.sqrt(a))
    assert res.final_state == "ring"


rotating_roots = rotating_single_particle_roots


def test_perturbed_rotating_state_matches_orthogonal_modes():
    a, tau = 3.5, 1.059                      # paper's Fig. 2b example, just below double Hopf
    lam = rotating_roots(a, tau)
    lead = max(lam, key=lambda z: z.real)
    assert lead.real > 0
    res = simulate("rotating", a=a, tau=tau, N=30, t_end=350, mean_field=True, seed=2)
    assert abs(res.growth_rate - lead.real) < 0.03 * lead.real
    low = min(abs(z.imag) for z in lam if z.real > 0)     # omega_1, the smaller frequency
    assert abs(res.peak_frequency - low) < 0.02 * low

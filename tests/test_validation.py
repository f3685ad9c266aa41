"""Parameter validation: ValueError naming the parameter."""

import math

import pytest

from ddecont._validation import check_params, check_positive
from ddecont.models.swarm.states import ring_state, rotating_omegas, rotating_state
from ddecont.errors import StateDoesNotExist


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "abc", None, True])
def test_check_positive_names_parameter(bad):
    with pytest.raises(ValueError, match="'tau'"):
        check_positive("tau", bad)


def test_strings_that_are_numbers_are_accepted():
    assert check_params(a="2.5") == {"a": 2.5}


def test_ring_state_matches_eq7():
    s = ring_state(a=4.0, m=2.0, alpha=3.0, beta=1.5)
    assert math.isclose(s.radius, math.sqrt(2 * 3 / (1.5 * 4)))
    assert math.isclose(s.angular_velocity, math.sqrt(2.0))


def test_rotating_state_solves_eq8_and_eq9():
    s = rotating_state(a=2.0, tau=1.7, m=1.3, alpha=1.1, beta=0.8)
    assert abs(s.m * s.Omega**2 - s.a * (1 - math.cos(s.Omega * s.tau))) < 1e-12
    assert 0 < s.Omega * s.tau < 2 * math.pi
    assert math.isclose(s.R**2, (s.alpha - s.a * math.sin(s.Omega * s.tau) / s.Omega) / (s.beta * s.Omega**2))


def test_rotating_state_existence_messages():
    with pytest.raises(StateDoesNotExist, match="a\\*tau\\^2/m > 2"):
        rotating_state(a=1.0, tau=1.0)
    with pytest.raises(StateDoesNotExist, match="R\\^2"):
        rotating_state(a=1.0, tau=1.5)
    with pytest.raises(ValueError, match="'a'"):
        rotating_state(a=-1.0, tau=1.5)


def test_higher_branches_solve_eq8():
    for x in rotating_omegas(a=1.0, tau=12.0, branch=1):
        assert 2 * math.pi < x * 12.0 < 4 * math.pi
        assert abs(x**2 - (1 - math.cos(x * 12.0))) < 1e-12

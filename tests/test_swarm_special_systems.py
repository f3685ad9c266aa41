"""The swarm's special points through the engine's systems: a 1:1 resonance (type change on
the rotating double-Hopf locus) found without reading the point's text.

Independent check: at the refined point the rotating state's characteristic function
(Eq. 11, its own sympy derivation) has a double pair ``+-i w``: ``f(i w) = f'(i w) = 0``
and ``f''(i w) != 0``, evaluated here in mpmath.
"""

import mpmath
import pytest

from ddecont.models.swarm.characteristic import rotating_nonhomogeneous
from ddecont.models.swarm.curves import swarm_curve
from ddecont.models.swarm.special_points import _rotating_spec, special_points

P = {"m": 1.0, "alpha": 3.0, "beta": 1.0, "a_min": 1.25, "a_max": 1.3, "tau_max": 10.0,
     "branch": 0}


@pytest.fixture(scope="module")
def pts():
    return special_points(m=1.0, alpha=3.0, a_min=1.25, a_max=1.3, tau_max=10.0, digits=20)


def test_one_to_one_resonance_has_a_double_pair(pts):
    (tc,) = [p for p in pts.of_type("type-change") if "c2^2 - 4 m^2 c0 = 0" in p["conditions"]]
    assert tc["verified"], tc["reasons"]
    pair = [e for e in tc["axis_roots"] if not e["neutral"]]
    assert sorted(e["multiplicity"] for e in pair) == [2, 2]
    cf = rotating_nonhomogeneous()
    with mpmath.workdps(40):
        kw = {"a": mpmath.mpf(tc["a"]), "tau": mpmath.mpf(tc["tau"]),
              "Omega": mpmath.mpf(tc["Omega"]), "m": 1, "alpha": 3, "beta": 1}
        w = max(mpmath.mpf(e["im"]) for e in pair)
        f = lambda z: cf.mp(z, **kw)  # noqa: E731
        lam = mpmath.mpc(0, w)
        scale = abs(mpmath.diff(f, lam, 2))
        assert scale > 1e-3
        assert abs(f(lam)) < 1e-17 * scale and abs(mpmath.diff(f, lam, 1)) < 1e-9 * scale


def test_type_change_condition_is_evaluated_not_parsed(pts):  # pts: curves computed
    c = swarm_curve("rotating-double-hopf", 1.25, 1.3, m=1.0, alpha=3.0, tau_max=10.0)
    tcs = [s for s in c.special_points if s["type"] == "type-change" and "with" not in s]
    assert tcs
    for s in tcs:
        bare = {k: v for k, v in s.items() if k != "condition"}  # no text to read
        assert _rotating_spec("rotating-double-hopf", bare, P) == _rotating_spec(
            "rotating-double-hopf", s, P) == (("crossing", "c3", "disc"), "type-change")

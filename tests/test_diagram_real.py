"""The real diagram (continuation via ``swarm_curve``) checked by independent computations.

A narrow window (a in [0.8, 2.5]) keeps it fast.  Checks: points of the ring Hopf curve are
roots of Eq. (6) at lam = i omega (mpmath); saddle-node points satisfy the paper's Eq. (12)
with Omega, R re-solved from Eqs. (8)-(9); double-Hopf points make the quartic (Eq. 11) vanish
at both frequencies; inside the bistable band both states have no unstable root (argument
principle), just above it the ring has one, just below it the rotating state has one.
"""

import math

import mpmath
import numpy as np
import pytest

from ddecont.models.swarm.characteristic import ring_first_harmonic, rotating_nonhomogeneous
from ddecont.models.swarm.diagram import curve_pieces, curve_segments, stability_diagram
from ddecont.models.swarm.states import rotating_state
from ddecont.roots.unstable import count_unstable

WINDOW = {"a_min": 0.8, "a_max": 2.5, "tau_max": 3.5}


@pytest.fixture(scope="module")
def diagram(tmp_path_factory):
    out = tmp_path_factory.mktemp("diagram")
    return stability_diagram(out=out, progress=False, **WINDOW)


def _pts(d, kind):
    return [p for s in curve_segments(d.curves[kind]) for p in zip(s["a"], s["tau"], s["omega"])]


def test_every_curve_computed(diagram):
    assert not diagram.errors
    for kind in ("ring-hopf", "rotating-saddle-node", "rotating-double-hopf", "rotating-boundary"):
        assert len(diagram.curves[kind]["points"]) > 10, kind


def test_ring_hopf_points_are_roots_of_eq6(diagram):
    cf = ring_first_harmonic()
    pts = _pts(diagram, "ring-hopf")
    for a, tau, w in pts[:: max(1, len(pts) // 8)]:
        with mpmath.workdps(30):
            f = min(abs(cf.mp(mpmath.mpc(0, s * w), a=a, tau=tau)) for s in (1, -1))
            scale = abs(cf.mp(mpmath.mpc(0, abs(w) + 1), a=a, tau=tau))
        assert f < 1e-7 * scale, (a, tau, w)


def test_saddle_node_points_satisfy_eq12(diagram):
    pts = _pts(diagram, "rotating-saddle-node")
    for a, tau, _ in pts[:: max(1, len(pts) // 8)]:
        st = rotating_state(a=a, tau=tau)
        Om, R = st.Omega, st.R
        lhs = math.tan(Om * tau)
        rhs = (Om**2 - a) / (Om * (1.0 - 3.0 * R**2 * Om**2))  # Eq. (12), m = alpha = beta = 1
        assert lhs == pytest.approx(rhs, rel=1e-6, abs=1e-8), (a, tau)


def test_double_hopf_points_have_two_imaginary_pairs(diagram):
    cf = rotating_nonhomogeneous()
    c = diagram.curves["rotating-double-hopf"]
    pieces = [p for p in curve_pieces(c) if p["type"] in (None, "double-hopf")]
    pts = [q for b in c["branches"] for q in b if all(w is not None for w in q.get("omegas", [None]))]
    assert pieces and pts
    for q in pts[:: max(1, len(pts) // 6)]:
        Om = rotating_state(a=q["a"], tau=q["tau"]).Omega
        for w in q["omegas"]:
            f = abs(complex(cf(1j * w, a=q["a"], tau=q["tau"], Omega=Om)))
            scale = abs(complex(cf(1j * (w + 1), a=q["a"], tau=q["tau"], Omega=Om)))
            assert f < 1e-7 * scale, (q, w)


def test_bistable_band_is_where_both_states_are_stable(diagram):
    b = diagram.bistable
    a = np.array(b["a"])
    assert a.size > 100
    ring, rot = ring_first_harmonic(), rotating_nonhomogeneous()
    for k in np.linspace(0, a.size - 1, 4).astype(int):
        x, lo, hi = a[k], b["tau_low"][k], b["tau_high"][k]
        mid = 0.5 * (lo + hi)
        assert count_unstable(ring, a=x, tau=mid).count == 0
        assert count_unstable(rot, a=x, tau=mid, Omega=rotating_state(a=x, tau=mid).Omega).count == 0
        above = hi + 0.03 * (hi - lo)
        assert count_unstable(ring, a=x, tau=above).count > 0
        below = lo - 0.03 * (hi - lo)
        if x * below**2 > 2.2:  # the rotating state exists there (Eq. 8)
            st = rotating_state(a=x, tau=below)
            assert count_unstable(rot, a=x, tau=below, Omega=st.Omega).count > 0


def test_files_written(diagram, tmp_path):
    paths = diagram.save_figures(tmp_path, ["png"])
    assert len(paths) == 3 and all(p.endswith(".png") for p in paths)

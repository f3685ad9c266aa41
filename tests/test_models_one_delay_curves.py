"""Exact Hopf starts on the delay lines of a one-delay model file (issue 10).

Hayes' equation x' = a x + b x(t - tau) with a fixed: f = lam - a - b exp(-lam tau).
Independent values: its Hopf curves in (b, tau) in closed form,
omega = sqrt(b^2 - a^2) and, for b < 0 (sin(omega tau) = -omega / b > 0),
omega tau_k = arccos(-a / b) + 2 pi k, k = 0, 1, ...
"""

import numpy as np
import pytest

import ddecont.models.curves as mc
from ddecont.models.analysis import ModelSystems
from ddecont.models.file import DDEModel

HAYES = """
variables = ["x"]
parameters = { a = -1.0, b = -3.0, tau = 1.0 }
equations = ["a*x(t) + b*x(t - tau)"]
equilibrium = { x = 0 }
"""
A = -1.0


def tau_k(b, k):
    w = np.sqrt(b * b - A * A)
    return (np.arccos(-A / b) + 2 * np.pi * k) / w


def test_every_hopf_point_on_a_delay_line_is_exact():
    """On the line b = -8 (tau in [0.05, 6]) the eight Hopf points of the closed form."""
    S = ModelSystems(DDEModel.from_string(HAYES), "b", "tau", {})
    b = -8.0
    want = [tau_k(b, k) for k in range(20) if 0.05 < tau_k(b, k) < 6.0]
    assert len(want) == 8
    got = mc._line_closed(S, "hopf", "tau", "b", b, 0.05, 6.0)
    assert np.allclose(sorted(x["tau"] for x in got), want, rtol=0, atol=1e-12)
    assert np.allclose([abs(x["omega"]) for x in got], np.sqrt(b * b - A * A), atol=1e-12)
    assert all(x["b"] == b for x in got)
    # a line at fixed tau is not a delay line: scanned, the same points where it crosses
    scan = mc._line_closed(S, "hopf", "b", "tau", float(want[1]), -8.5, -7.5)
    assert len(scan) == 1 and abs(scan[0]["b"] - b) < 1e-9


@pytest.fixture(scope="module")
def box():
    return mc.model_curves(DDEModel.from_string(HAYES), "hopf", "b", "tau", (-6.0, -1.5),
                           (0.1, 4.0))


def test_all_curves_of_the_box_on_the_closed_form(box):
    # tau_k(b) meets the box for k = 0..3 (tau_3(-6) = 3.48 < 4 < tau_4(-6) = 4.54)
    ks = []
    for c in box.curves:
        b = np.array([x["b"] for x in c.records])
        t = np.array([x["tau"] for x in c.records])
        k = int(round((t[0] * np.sqrt(b[0] ** 2 - A * A) - np.arccos(-A / b[0])) / (2 * np.pi)))
        assert np.allclose(t, tau_k(b, k), rtol=0, atol=1e-9)
        assert np.allclose([x["omega"] for x in c.records], np.sqrt(b * b - A * A), atol=1e-9)
        ks.append(k)
        # below the first curve stable; each crossing upwards in tau adds a pair
        for x in c.records:
            assert {x["unstable_left"], x["unstable_right"]} == {2 * k, 2 * k + 2}
    assert sorted(ks) == [0, 1, 2, 3]

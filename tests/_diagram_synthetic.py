"""Synthetic curves with closed forms, in the layout of ``SwarmCurve.to_dict()`` (tests only).

ring-hopf:           tau = 1 + 2/a            omega = 0.5 + 0.1 a
rotating-boundary:   tau = 0.5 + 1/a          omega = 0 (a < 2), double-Hopf part above
rotating-saddle-node: tau = 0.5 + 1/a, a in [a_min, 2]
rotating-hopf:       tau = 1.0 + 0.5/a - 0.1 (a - 2)^2 ... any smooth line through (2, 1.0)
rotating-double-hopf: tau = 0.5 + 1/a, a in [2, a_max], omegas = [0.3 a, 0.3 a + 1]
"""

import numpy as np

RING = lambda a: 1.0 + 2.0 / a  # noqa: E731
BOUND = lambda a: 0.5 + 1.0 / a  # noqa: E731


def synthetic_curve(kind, a_min, a_max, *, m=1.0, alpha=1.0, beta=1.0, tau_max=None, n=41):
    a = np.linspace(a_min, a_max, n)
    params = {"m": m, "alpha": alpha, "beta": beta}
    if kind == "ring-hopf":
        pts = [{"a": x, "tau": RING(x), "omega": 0.5 + 0.1 * x} for x in a]
        sp = []
    elif kind == "rotating-saddle-node":
        pts = [{"a": x, "tau": BOUND(x), "omega": 0.0} for x in a if x <= 2.0]
        sp = [{"type": "zero-hopf", "a": 2.0, "tau": BOUND(2.0), "omega": 0.6}]
    elif kind == "rotating-hopf":
        pts = [{"a": x, "tau": BOUND(2.0) + 0.2 * (x - 2.0), "omega": 0.6} for x in a]
        sp = [{"type": "zero-hopf", "a": 2.0, "tau": BOUND(2.0), "omega": 0.6},
              {"type": "double-hopf", "a": 2.5, "tau": BOUND(2.0) + 0.1, "omegas": [0.75, 1.75]}]
    elif kind == "rotating-double-hopf":
        pts = [{"a": x, "tau": BOUND(x), "omegas": [0.3 * x, 0.3 * x + 1.0]} for x in a if x >= 2.0]
        sp = [{"type": "double-hopf", "a": 2.5, "tau": BOUND(2.0) + 0.1, "omegas": [0.75, 1.75]}]
    elif kind == "rotating-boundary":
        pts = [{"a": x, "tau": BOUND(x), "omega": 0.0} for x in a]
        sp = [{"type": "type-change", "a": 2.0, "tau": BOUND(2.0)}]
    else:
        raise ValueError(kind)
    return {"kind": kind, "params": params, "points": pts, "special_points": sp}


def synthetic_diagram():
    """The diagram of :func:`synthetic_curve` with six simulated transition points, two on
    each side of the ring's and the rotating state's boundaries (the figures' tests)."""
    from ddecont.models.swarm.diagram import stability_diagram, transition_points

    d = stability_diagram(curve_function=synthetic_curve, progress=False)
    d.points = transition_points(
        [{"state": s, "a": 2.0, "tau": t, "final_state": "ring" if t < RING(2.0) else "other"}
         for s in ("ring", "ring-split") for t in (1.9, 2.1)]
        + [{"state": "rotating", "a": 3.0, "tau": t,
            "final_state": "rotating" if t > BOUND(3.0) else "ring"} for t in (0.8, 0.9)])
    return d

"""Continuation in scaled unknowns (``continue_curve(..., scale=s)``), and messages that
name the parameters.

Independent values: closed forms of an ellipse (points, turning points, tangents) and of
the Hopf curves of ``x' = -c a x(t - tau)`` (``omega = c a``, ``c a tau = pi/2 + 2 pi k``).
"""

import numpy as np
import pytest

from ddecont.continuation import ContinuationParameters, continue_both_ways, continue_curve
from ddecont.continuation.events import turning_point_event
from ddecont.models.curves import model_curves
from ddecont.models.file import DDEModel

A_AXIS, B_AXIS = 1.0, 100.0  # the ellipse (x/A)^2 + (y/B)^2 = 1


def ellipse(x):
    return np.array([(x[0] / A_AXIS) ** 2 + (x[1] / B_AXIS) ** 2 - 1.0])


def ellipse_jac(x):
    return np.array([[2 * x[0] / A_AXIS**2, 2 * x[1] / B_AXIS**2]])


P = ContinuationParameters(h_initial=0.01, h_max=0.05, max_steps=2000)


def test_scaled_ellipse_is_the_unit_circle_in_steps_and_closes():
    """With scale (A, B) the ellipse is continued as the unit circle: as many points as the
    unit circle without scaling; every point on the ellipse; the loop closes; the
    turning points in x sit at (+-A, 0) and in y at (0, +-B); tangents are Euclidean unit
    vectors orthogonal to the gradient."""
    ev = [turning_point_event(0, "x"), turning_point_event(1, "y")]
    start = [A_AXIS * np.cos(0.3), B_AXIS * np.sin(0.3)]
    br = continue_curve(ellipse, start, jac=ellipse_jac, params=P, events=ev,
                        names=("x", "y"), scale=(A_AXIS, B_AXIS))
    circle = continue_curve(lambda x: np.array([x[0] ** 2 + x[1] ** 2 - 1]), [1.0, 0.0],
                            params=P, events=ev, names=("x", "y"))
    assert br.status == "closed_loop" and circle.status == "closed_loop"
    assert abs(len(br) - len(circle)) <= 2
    assert np.max(np.abs([ellipse(x)[0] for x in br.points])) < 1e-10
    assert br.meta["scale"] == [A_AXIS, B_AXIS]
    tx = sorted((e.point for e in br.special("turning-point", "x")), key=lambda p: p[0])
    ty = sorted((e.point for e in br.special("turning-point", "y")), key=lambda p: p[1])
    assert len(tx) == 2 and len(ty) == 2
    np.testing.assert_allclose(tx, [[-A_AXIS, 0], [A_AXIS, 0]], atol=1e-8)
    np.testing.assert_allclose(ty, [[0, -B_AXIS], [0, B_AXIS]], atol=1e-8)
    for x, t in zip(br.points, br.tangents):
        assert abs(np.linalg.norm(t) - 1) < 1e-12
        g = ellipse_jac(x)[0]
        assert abs(np.dot(g, t)) < 1e-8 * np.linalg.norm(g)


def test_unscaled_ellipse_needs_many_more_steps():
    """Without scaling the same steps walk the ellipse's Euclidean length (about 400):
    the scale is what brings the count down (a limit the scaled run must beat)."""
    br = continue_curve(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, params=P.replace(
        max_steps=500), names=("x", "y"))
    scaled = continue_curve(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, params=P,
                            names=("x", "y"), scale=(A_AXIS, B_AXIS))
    assert br.status == "max_steps"
    assert len(scaled) < len(br) / 3


def test_scale_one_changes_nothing_and_direction_is_kept():
    """``scale = (1, 1)`` gives the branch of no scaling; a direction vector keeps its
    meaning (``t . r > 0`` in the original unknowns) under any scale."""
    kw = dict(jac=ellipse_jac, params=P.replace(max_steps=30), names=("x", "y"))
    a = continue_curve(ellipse, [A_AXIS, 0.0], **kw)
    b = continue_curve(ellipse, [A_AXIS, 0.0], scale=(1.0, 1.0), **kw)
    np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-12)
    for r in ([0.0, 1.0], [0.0, -1.0], [-1.0, 3.0]):
        br = continue_curve(ellipse, [A_AXIS, 0.0], direction=np.array(r), scale=(1.0, 50.0),
                            **kw)
        assert np.dot(br.tangents[0], r) > 0 and np.sign(br.points[5, 1]) == np.sign(r[1])


@pytest.mark.parametrize("names, label", [(("x", "y"), "y = 50"), (None, "x[1] = 50")])
def test_bounds_message_names_the_parameter(names, label):
    """Leaving the box says which coordinate left, by name when names are known, at the
    located crossing (y = 50 on the ellipse: x = sqrt(1 - 1/4))."""
    for scale in (None, (A_AXIS, B_AXIS)):
        br = continue_curve(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, params=P, names=names,
                            bounds={1: (-200.0, 50.0)}, direction=np.array([0.0, 1.0]),
                            scale=scale)
        assert br.status == "bounds"
        assert f"left the parameter box at {label}" in br.message, br.message
        np.testing.assert_allclose(br.points[-1], [np.sqrt(0.75), 50.0], atol=1e-9)


def test_start_outside_box_message_names_the_parameter():
    with pytest.raises(ValueError, match="start point has y = 0 outside"):
        continue_curve(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, params=P, names=("x", "y"),
                       bounds={"y": (1.0, 2.0)})


def test_bad_scale_is_refused():
    for bad in ([1.0], [1.0, 0.0], [1.0, np.nan], [1.0, -2.0]):
        with pytest.raises(ValueError, match="scale"):
            continue_curve(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, scale=bad)


def test_both_ways_with_scale_keeps_one_orientation():
    br = continue_both_ways(ellipse, [A_AXIS, 0.0], jac=ellipse_jac, params=P,
                            names=("x", "y"), bounds={"y": (-50.0, 50.0)},
                            scale=(A_AXIS, B_AXIS))
    assert br.status == "bounds"
    y = br.column("y")
    assert np.all(np.diff(y) > 0)  # one way round the right half, from y = -50 to 50
    np.testing.assert_allclose([y[0], y[-1]], [-50.0, 50.0], atol=1e-9)


def _delay_model(c):
    return DDEModel.from_string(f"""
variables = ["x"]
parameters = {{ a = 1.0, tau = 1.0 }}
equations = ["-{c}*a*x(t - tau)"]
""")


def _hopf_points(c, box_a):
    res = model_curves(_delay_model(c), "hopf", "a", "tau", box_a, (0.5, 3.0),
                       isolas=False)
    return res, [np.array([(r["a"], r["tau"], r["omega"]) for r in cv.records])
                 for cv in res.curves]


def test_box_widths_differing_by_100_give_comparable_points_on_the_closed_form():
    """x' = -c a x(t - tau): Hopf curves omega = c a, c a tau = pi/2 + 2 pi k.  With
    c = 0.01 and a in [50, 300] the box is 100 times wider in a than in tau, and the
    curves are those of c = 1, a in [0.5, 3] stretched by 100 in a: the continuation
    (scaled by the box) takes a comparable number of points, all on the closed form."""
    ref, ref_pts = _hopf_points(1.0, (0.5, 3.0))
    res, pts = _hopf_points(0.01, (50.0, 300.0))
    n_ref, n = sum(map(len, ref_pts)), sum(map(len, pts))
    assert len(pts) == len(ref_pts) == 2
    assert 0.7 * n_ref <= n <= 1.4 * n_ref + 4, (n, n_ref)
    for c, curves in ((1.0, ref_pts), (0.01, pts)):
        for P_ in curves:
            a, tau, w = P_.T
            assert np.max(np.abs(np.abs(w) - c * a)) < 1e-9
            k = np.round((c * a * tau - np.pi / 2) / (2 * np.pi))
            assert np.max(np.abs(c * a * tau - np.pi / 2 - 2 * np.pi * k)) < 1e-8
    # the k = 0 curve spans tau from pi / (2 a_max) to 3 (it leaves the box at tau = 3)
    spans = sorted((P_[:, 1].min(), P_[:, 1].max()) for P_ in pts)
    np.testing.assert_allclose(spans[0], [np.pi / 2 / 3.0, 3.0], atol=1e-8)

"""Branch result: JSON round trip, save/load, checkpointing, callback, repr, plot."""

import json

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from ddecont.continuation import (Branch, ContinuationParameters, Event, SpecialPoint,  # noqa: E402
                                  continue_curve, turning_point_event)

F = lambda x: [x[0] ** 2 + x[1] ** 2 - 1]  # noqa: E731
J = lambda x: [[2 * x[0], 2 * x[1]]]  # noqa: E731


@pytest.fixture(scope="module")
def branch():
    return continue_curve(F, [0.6, 0.8], jac=J, names=("x", "y"), meta={"model": "circle"},
                          events=[turning_point_event(0)])


def test_json_round_trip_is_exact(branch):
    text = branch.to_json()
    back = Branch.from_json(text)
    assert back == branch
    np.testing.assert_array_equal(back.points, branch.points)  # bit-exact floats
    np.testing.assert_array_equal(back.tangents, branch.tangents)
    np.testing.assert_array_equal(back.steps, branch.steps)
    np.testing.assert_array_equal(back.iterations, branch.iterations)
    assert back.status == branch.status and back.message == branch.message
    assert back.names == ("x", "y") and back.meta["model"] == "circle"
    assert [e.kind for e in back.events] == [e.kind for e in branch.events]
    np.testing.assert_array_equal(back.events[0].point, branch.events[0].point)
    json.loads(text)  # plain JSON


def test_save_load(tmp_path, branch):
    p = tmp_path / "b.json"
    branch.save(p)
    assert Branch.load(p) == branch


def test_from_json_rejects_other_formats():
    with pytest.raises(ValueError, match="not a ddecont Branch"):
        Branch.from_json('{"format": "other"}')


def test_repr_and_column(branch):
    r = repr(branch)
    assert "closed_loop" in r and "turning-point[0] x2" in r and "names=['x', 'y']" in r
    np.testing.assert_array_equal(branch.column("y"), branch.points[:, 1])
    with pytest.raises(ValueError, match="unknown coordinate"):
        branch.column("z")
    assert "SpecialPoint('turning-point[0]'" in repr(branch.events[0])


def test_plot_draws_the_points(branch):
    ax = branch.plot(x="x", y="y")
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), branch.points[:, 0])
    assert ax.get_xlabel() == "x"


def test_arclength_of_circle_is_two_pi(branch):
    # the polyline's chord length underestimates 2 pi by O(h^2)
    s = branch.arclength()[-1]
    h = branch.steps.max()
    assert 2 * np.pi * (1 - h ** 2 / 24) - 1e-9 <= s <= 2 * np.pi


def test_checkpoint_survives_interruption(tmp_path):
    path = tmp_path / "ckpt.json"
    calls = []

    def cb(b, step):
        calls.append(len(b))
        if step == 25:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        continue_curve(F, [0.6, 0.8], jac=J, callback=cb, checkpoint=path,
                       params=ContinuationParameters(checkpoint_every=10, h_max=0.05))
    saved = Branch.load(path)
    assert saved.status == "running"
    assert len(saved) == calls[-1] == 26  # every accepted point up to the interruption
    assert np.max(np.abs(np.hypot(*saved.points.T) - 1)) < 1e-10
    # resuming from the last point carries on along the same orientation
    rest = continue_curve(F, saved.points[-1], jac=J, direction=saved.tangents[-1],
                          params=ContinuationParameters(max_steps=3))
    assert rest.tangents[0] @ saved.tangents[-1] > 0.99


def test_callback_stop_and_final_checkpoint(tmp_path):
    path = tmp_path / "c.json"
    b = continue_curve(F, [0.6, 0.8], jac=J, callback=lambda br, k: k >= 5, checkpoint=path)
    assert b.status == "completed" and "callback" in b.message and len(b) == 6
    assert Branch.load(path) == b


def test_terminal_event_stops_there():
    # stop where x = -0.5 going counter-clockwise from (0.6, 0.8): (-0.5, sqrt(3)/2)
    ev = Event("x=-0.5", lambda x: x[0] + 0.5, terminal=True)
    b = continue_curve(F, [0.6, 0.8], jac=J, events=[ev])
    assert b.status == "completed"
    np.testing.assert_allclose(b.points[-1], [-0.5, np.sqrt(3) / 2], atol=1e-10)
    assert b.events[-1].index == len(b) - 1


def test_special_point_dict_round_trip():
    sp = SpecialPoint("bt", 3, [1.0, 2.0], 1e-14, [0.0, 1.0], 0.5, {"omega": 0.0})
    assert SpecialPoint.from_dict(sp.to_dict()) == sp


def test_one_spelling_of_kinds_and_the_parameter_in_data():
    """Turning points and boundary hits are kinds ``turning-point``/``bounds`` with the
    coordinate in ``data``; the old spellings still select the same points."""
    from ddecont.continuation.special import SpecialKind

    from ddecont.continuation import continue_both_ways

    b = continue_both_ways(F, [0.6, 0.8], jac=J, names=("x", "y"),
                           events=[turning_point_event(0, "x"), turning_point_event(1, "y")],
                           bounds={"y": (-0.5, None)})
    assert b.status == "bounds"
    tx = b.special("turning-point", parameter="x")
    # the circle x^2 + y^2 = 1 turns in x at (+-1, 0) and in y at (0, 1) above y = -0.5
    assert sorted(round(e.point[0], 8) for e in tx) == [-1.0, 1.0]
    assert [round(e.point[1], 8) for e in b.special("turning-point", parameter="y")] == [1.0]
    for e in b.events:
        assert e.kind in (SpecialKind.TURNING_POINT, SpecialKind.BOUNDS)
        assert e.parameter in ("x", "y") and e.data["coordinate"] == ("x", "y").index(e.parameter)
    hit = b.special("bounds", parameter="y")
    assert len(hit) == 2 and all(abs(e.point[1] + 0.5) < 1e-10 for e in hit)
    assert sorted(round(e.point[0] ** 2, 10) for e in hit) == [0.75, 0.75]
    assert all(e.data["side"] == "lo" for e in hit)
    # the same points by index and by the older spellings
    assert b.special("turning-point", parameter=0) == tx
    assert b.special("turning_point[x]") == tx == b.special("turning-point[x]")
    assert b.special("bounds[1]") == hit
    assert len(b.special("turning_point")) == 3
    # JSON: the kind is spelt once, the parameter is data
    ev = json.loads(b.to_json())["events"]
    assert {e["kind"] for e in ev} == {"turning-point", "bounds"}


def test_branch_files_with_the_old_spelling_still_load(branch):
    """A branch saved before the one spelling ("turning_point[0]") reads as turning-point
    with parameter "0": the same points by either query."""
    d = branch.to_dict()
    for e in d["events"]:
        e["kind"] = f"turning_point[{e['data'].pop('parameter')}]"
        e["data"].pop("coordinate")
    old = Branch.from_dict(json.loads(json.dumps(d)))
    got = old.special("turning-point", parameter=0)
    assert [e.point.tolist() for e in got] == [e.point.tolist() for e in branch.events]
    assert all(str(e.kind) == "turning-point" for e in old.events)

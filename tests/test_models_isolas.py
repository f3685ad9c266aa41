"""Isolas: closed Hopf curves lying wholly between two scan lines (issue 10, item 4:
"around closed loops"; the grid check of :mod:`ddecont.bifurcation.isolas`).

The model ``x' = -K(p, q) x(t - 1)`` with ``K = (p - 0.45)^2 + (q - 0.6)^2 + pi/2 - r^2``
has ``f = lam + K exp(-lam)``: Hopf where ``K = pi/2 + 2 pi j`` at ``omega = pi/2 + 2 pi j``,
so its first Hopf curve is the circle of radius ``r`` about ``(0.45, 0.6)``: stable inside,
two unstable roots outside.  The scan lines of the box ``[-2, 2]^2`` (``n_lines = 3``) are
``p, q in {-2, -1, 0, 1, 2}``; a circle of radius 0.3 about ``(0.45, 0.6)`` meets none.
"""

import json

import numpy as np
import pytest

from ddecont.bifurcation.isolas import unexplained_segments
from ddecont.models.curves import model_curves
from ddecont.models.file import DDEModel

C1, C2 = 0.45, 0.6


def _model(r):
    return DDEModel.from_string(f"""
variables = ["x"]
parameters = {{ p = 0.5, q = 0.5, tau = 1.0 }}
equations = ["-((p - {C1})**2 + (q - {C2})**2 + {np.pi / 2 - r * r!r})*x(t - tau)"]
""")


def _loops(res, r):
    return [c for c in res.curves
            if np.allclose([(x["p"] - C1) ** 2 + (x["q"] - C2) ** 2 for x in c.records], r * r,
                           atol=1e-9)]


def test_closed_hopf_loop_between_scan_lines_is_found_on_its_closed_form():
    r = 0.3
    m = _model(r)
    without = model_curves(m, "hopf", "p", "q", (-2, 2), (-2, 2), isolas=False)
    assert not _loops(without, r)                     # the scan lines miss it ...
    res = model_curves(m, "hopf", "p", "q", (-2, 2), (-2, 2))
    (loop,) = _loops(res, r)                          # ... the grid check finds it
    assert loop.status.value == "closed_loop"
    pts = np.array([(x["p"], x["q"], x["omega"]) for x in loop.records])
    np.testing.assert_allclose(np.hypot(pts[:, 0] - C1, pts[:, 1] - C2), r, atol=1e-9)
    np.testing.assert_allclose(pts[:, 2], np.pi / 2, atol=1e-9)
    # all the way round: the polar angle about the centre covers 2 pi
    ang = np.unwrap(np.arctan2(pts[:, 1] - C2, pts[:, 0] - C1))
    assert abs(abs(ang[-1] - ang[0]) - 2 * np.pi) < 1e-6
    for x in loop.records:                            # stable inside, a pair outside
        assert {x["unstable_left"], x["unstable_right"]} == {0, 2}
    # the curves the scan lines found are unchanged
    assert len(res.curves) == len(without.curves) + 1
    for a, b in zip(without.curves, res.curves):
        assert a.records == b.records
    # turning points of the loop in p and q: (C1 +- r, C2) and (C1, C2 +- r)
    tps = [s for s in res.special_points if str(s.kind) == "turning-point"
           and s.data["curve"] == loop.index]
    got = sorted((round(s.params["p"], 8), round(s.params["q"], 8)) for s in tps)
    want = sorted((round(C1 + dx, 8), round(C2 + dy, 8))
                  for dx, dy in ((r, 0), (-r, 0), (0, r), (0, -r)))
    assert got == want


def test_isola_resume_reuses_the_grid_check(tmp_path):
    m = _model(0.3)
    path = tmp_path / "iso.jsonl"
    first, again = [], []
    d1 = model_curves(m, "hopf", "p", "q", (-2, 2), (-2, 2), resume=path,
                      progress=first.append).to_dict()
    d2 = model_curves(m, "hopf", "p", "q", (-2, 2), (-2, 2), resume=path,
                      progress=again.append).to_dict()
    assert d1 == d2 and len(d1["curves"]) == 4
    assert any("grid segment" in x for x in first)
    assert not any("grid segment" in x or "hopf curve" in x for x in again)
    loop = [c for c in d2["curves"] if c["status"] == "closed_loop"]
    assert len(loop) == 1
    np.testing.assert_allclose([np.hypot(x["p"] - C1, x["q"] - C2) for x in loop[0]["points"]],
                               0.3, atol=1e-9)


def test_a_loop_inside_one_grid_cell_is_missed_until_the_grid_is_refined():
    """The stated resolution limit: radius 0.07 about (0.45, 0.6) holds no point of the
    default 17 x 17 grid (spacing 0.25; nearest (0.5, 0.5), 0.11 away), but the point
    (0.5, 0.625) of the 33 x 33 grid (spacing 0.125) lies inside."""
    r = 0.07
    m = _model(r)
    box = ((-2, 2), (-2, 2))
    assert not _loops(model_curves(m, "hopf", "p", "q", *box), r)
    (loop,) = _loops(model_curves(m, "hopf", "p", "q", *box, n_grid=33), r)
    assert loop.status.value == "closed_loop"


def test_closed_fold_loop_between_scan_lines_is_found_on_its_closed_form():
    """``x' = -(K + 1) x + x(t - 1)``, ``K = (p - 0.45)^2 + (q - 0.6)^2 - 0.09``:
    ``f(0) = K``, so a real root crosses 0 on the circle of radius 0.3 (one unstable real
    root inside, where ``f(0) < 0 < f(+inf)``; none outside)."""
    m = DDEModel.from_string(f"""
variables = ["x"]
parameters = {{ p = 0.5, q = 0.5, tau = 1.0 }}
equations = ["-((p - {C1})**2 + (q - {C2})**2 - 0.09 + 1)*x(t) + x(t - tau)"]
equilibrium = {{ x = 0 }}
""")
    assert not model_curves(m, "fold", "p", "q", (-2, 2), (-2, 2), isolas=False).curves
    res = model_curves(m, "fold", "p", "q", (-2, 2), (-2, 2))
    (loop,) = res.curves
    assert loop.status.value == "closed_loop"
    pts = np.array([(x["p"], x["q"]) for x in loop.records])
    np.testing.assert_allclose(np.hypot(pts[:, 0] - C1, pts[:, 1] - C2), 0.3, atol=1e-9)
    inside = {(x["unstable_left"], x["unstable_right"]) for x in loop.records}
    assert inside in ({(1, 0)}, {(0, 1)})


def test_unexplained_segments_rules():
    g = np.array([0.0, 1.0, 2.0])
    counts = np.array([[0, 0, 0], [0, 2, 0], [0, 0, 0]], dtype=object)  # a pocket at (1, 1)
    segs = unexplained_segments("hopf", [], g, g, counts)
    assert sorted(segs) == sorted([(0, 1.0, 0.0, 1.0), (0, 1.0, 1.0, 2.0),
                                   (1, 1.0, 0.0, 1.0), (1, 1.0, 1.0, 2.0)])
    # a continued curve round the pocket explains every segment
    t = np.linspace(0, 2 * np.pi, 50)
    ring = np.c_[1 + 0.5 * np.cos(t), 1 + 0.5 * np.sin(t)]
    assert unexplained_segments("hopf", [ring], g, g, counts) == []
    # a change by one root where g(0) changes sign is a fold: not a Hopf curve, a fold one
    c1 = np.array([[0, 1, 1]] * 3, dtype=object)
    s1 = np.array([[1.0, -1.0, -1.0]] * 3)
    assert unexplained_segments("hopf", [], g, g, c1, s1) == []
    assert len(unexplained_segments("fold", [], g, g, None, s1)) == 3
    # uncertified counts explain nothing and ask for nothing
    c2 = np.array([[0, None, 2]] * 3, dtype=object)
    assert unexplained_segments("hopf", [], g, g, c2) == []
    with pytest.raises(ValueError):
        unexplained_segments("hopf", [], g, g, np.zeros(4))


def test_cli_isola_grid_flag(capsys):
    from ddecont.cli import main

    argv = ["curve", "fold", "--model", "examples/models/hayes.toml", "--free", "a", "b",
            "--range", "a", "-1", "2", "--range", "b", "-3", "1", "--json", "--quiet"]
    assert main(argv + ["--isola-grid", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "isola-grid" in err[0]
    assert main(argv + ["--isola-grid", "0"]) == 0
    off = json.loads(capsys.readouterr().out)
    assert main(argv + ["--isola-grid", "9"]) == 0
    on = json.loads(capsys.readouterr().out)
    assert off == on                                   # Hayes' fold line is no isola
    for c in on["curves"]:
        assert all(abs(r["a"] + r["b"]) < 1e-10 for r in c["points"])  # b = -a
    assert main(["curve", "ring-hopf", "--a-min", "1", "--a-max", "2",
                 "--isola-grid", "5"]) == 2

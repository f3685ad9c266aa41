"""``swarm_curve`` contract, scaling laws, beta independence, serialisation, and ``ddecont curve``.

Scaling: (m, alpha, a, tau) -> (m, c alpha, c^2 a, tau/c) maps the swarm's characteristic
functions onto themselves with lam -> c lam (Eqs. 6, 8, 11 are homogeneous under it), so every
curve maps with omega -> c omega, Omega -> c Omega; beta only scales lengths (R^2 ~ 1/beta) and
must drop out.  These are laws of the equations, checked here on the computed curves.
"""

import json

import numpy as np
import pytest

from ddecont.cli import main
from ddecont.models.swarm.curves import KINDS, SwarmCurve, swarm_curve

C = 2.0


@pytest.fixture(scope="module")
def base():
    return {k: swarm_curve(k, 0.6, 2.0, tau_max=3.0)
            for k in ("ring-hopf", "rotating-saddle-node", "rotating-double-hopf")}


def _omegas(v):
    from ddecont.models.swarm.locus_result import double_hopf_omegas
    return double_hopf_omegas(v)[0]


@pytest.mark.parametrize("kind", ["ring-hopf", "rotating-saddle-node", "rotating-double-hopf"])
def test_scaling_law(base, kind):
    c0 = base[kind]
    c1 = swarm_curve(kind, 0.6 * C**2, 2.0 * C**2, alpha=C, tau_max=3.0 / C)
    # special points map one to one
    sp0 = sorted((s["type"], s["a"], s["tau"]) for s in c0.special_points)
    sp1 = sorted((s["type"], s["a"], s["tau"]) for s in c1.special_points)
    assert [s[0] for s in sp0] == [s[0] for s in sp1]
    for (_, a0, t0), (_, a1, t1) in zip(sp0, sp1):
        assert a1 == pytest.approx(C**2 * a0, rel=1e-8) and t1 == pytest.approx(t0 / C, rel=1e-8)
    # every point of the scaled curve, mapped back, solves the original (alpha = 1) equations
    from ddecont.models.swarm.characteristic import ring_first_harmonic
    from ddecont.models.swarm.rotating_curves import _LOCUS_H, condition_value
    for p in c1.points[::5]:
        a, t = p["a"] / C**2, p["tau"] * C
        if kind == "ring-hopf":
            cf = ring_first_harmonic()
            w = p["omega"] / C
            val = abs(complex(cf(1j * w, a=a, tau=t)))
            assert val < 1e-9 * abs(complex(cf(1j * (w + 1), a=a, tau=t)))
        else:
            v = {"a": a, "tau": t, "Omega": p["Omega"] / C, "m": 1.0, "alpha": 1.0}
            assert abs(condition_value("eq8", v)) < 1e-12 and abs(condition_value(_LOCUS_H[kind], v)) < 1e-11
            if kind == "rotating-double-hopf":
                assert [w is None for w in p["omegas"]] == [w is None for w in
                                                            _omegas(v)]
                for w1, w0 in zip(p["omegas"], _omegas(v)):
                    if w0 is not None:
                        assert w1 == pytest.approx(C * w0, rel=1e-8)
    # lines a = const of the ring envelope map exactly (linspace of scaled ends)
    if kind == "ring-hopf":
        for p, q in zip(c1.points, c0.points):
            assert p["a"] == pytest.approx(C**2 * q["a"], rel=1e-12)
            assert p["tau"] == pytest.approx(q["tau"] / C, rel=1e-9)
            assert p["omega"] == pytest.approx(C * q["omega"], rel=1e-8)


@pytest.mark.parametrize("kind", ["ring-hopf", "rotating-saddle-node", "rotating-double-hopf"])
def test_curves_do_not_depend_on_beta(base, kind):
    c = swarm_curve(kind, 0.6, 2.0, tau_max=3.0, beta=3.7)
    pa = np.array([[p["a"], p["tau"]] for p in c.points])
    pb = np.array([[p["a"], p["tau"]] for p in base[kind].points])
    assert pa.shape == pb.shape and np.allclose(pa, pb, rtol=0, atol=1e-12)


def test_to_dict_layout_and_json_round_trip(base):
    for kind, c in base.items():
        d = c.to_dict()
        assert {"kind", "params", "points", "special_points"} <= set(d)
        assert d["kind"] == kind and d["params"]["m"] == 1.0
        for p in d["points"]:
            assert {"a", "tau", "branch"} <= set(p)
            assert ("omegas" in p) == (kind == "rotating-double-hopf")
            assert ("omega" in p) == (kind != "rotating-double-hopf")
        for s in d["special_points"]:
            assert s["type"] in ("turning-point", "zero-hopf", "double-hopf", "bogdanov-takens",
                                 "type-change") and {"a", "tau"} <= set(s)
        for s in d["segments"]:
            assert {"unstable_below", "unstable_above"} <= set(s)
        c2 = SwarmCurve.from_json(c.to_json())
        assert c2.to_dict() == json.loads(json.dumps(d))
        assert kind in repr(c) and "points" in repr(c)


def test_plot(base):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    assert base["rotating-saddle-node"].plot(ax) is ax
    assert len(ax.lines) >= 2
    plt.close(fig)


@pytest.mark.parametrize("kw, name", [
    (dict(kind="ring", a_min=1, a_max=2), "kind"),
    (dict(kind="ring-hopf", a_min=2, a_max=1), "a_min"),
    (dict(kind="ring-hopf", a_min=-1, a_max=1), "a_min"),
    (dict(kind="ring-hopf", a_min=1, a_max=2, m=0), "m"),
    (dict(kind="ring-hopf", a_min=1, a_max=2, alpha=-1), "alpha"),
    (dict(kind="ring-hopf", a_min=1, a_max=2, tau_max=0), "tau_max"),
    (dict(kind="rotating-hopf", a_min=1, a_max=2, branch=-1), "branch"),
])
def test_bad_input_names_the_parameter(kw, name):
    kind = kw.pop("kind")
    with pytest.raises(ValueError, match=name):
        swarm_curve(kind, kw.pop("a_min"), kw.pop("a_max"), **kw)


def test_kinds():
    assert KINDS == ("ring-hopf", "rotating-saddle-node", "rotating-double-hopf", "rotating-hopf",
                     "rotating-boundary")


def test_cli_json_and_out(tmp_path, capsys):
    out = tmp_path / "dh.json"
    rc = main(["curve", "rotating-double-hopf", "--a-min", "1", "--a-max", "2", "--json",
               "--out", str(out)])
    cap = capsys.readouterr()
    assert rc == 0
    d = json.loads(cap.out)
    assert d["kind"] == "rotating-double-hopf" and d["points"]
    assert json.loads(out.read_text()) == d
    assert not list(tmp_path.glob("*.tmp"))
    assert "continuing" in cap.err  # progress on stderr
    rc = main(["curve", "rotating-double-hopf", "--a-min", "1", "--a-max", "2", "--quiet"])
    cap = capsys.readouterr()
    assert rc == 0 and "segment" in cap.out and cap.err == ""


@pytest.mark.parametrize("argv, msg", [
    (["curve", "nope", "--a-min", "1", "--a-max", "2"], "kind"),
    (["curve", "ring-hopf", "--a-min", "2", "--a-max", "1"], "a_min"),
    (["curve", "ring-hopf", "--a-min", "1", "--a-max", "2", "--m", "-1"], "'m'"),
    (["curve", "ring-hopf", "--a-min", "1", "--a-max", "x"], "a_max"),
    (["curve", "ring-hopf", "--a-min", "1", "--a-max", "2", "--beta", "0"], "beta"),
])
def test_cli_bad_input_exit_2(argv, msg, capsys):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and msg in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err

"""One result protocol (issue "One engine"): ``to_dict()`` is a dict, ``to_json()`` a str."""

import ast
import json
import math
import os

import pytest

from ddecont._result import JsonResult
from ddecont.simulate.observables import GrowthFit
from test_layering import _modules

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_to_json_is_strict_json_of_to_dict():
    g = GrowthFit(0.25, float("nan"), (1.0, 2.0), 7)
    d = g.to_dict()
    assert isinstance(d, dict) and d["rate"] == 0.25
    text = g.to_json()
    assert isinstance(text, str)
    back = json.loads(text)                  # strict: nan became null, no NaN literal
    assert back == {"rate": 0.25, "stderr": None, "window": [1.0, 2.0], "npoints": 7}
    assert "NaN" not in text


def test_from_json_needs_from_dict():
    class Point(JsonResult):
        def __init__(self, x):
            self.x = x

        def to_dict(self):
            return {"x": self.x}

        @classmethod
        def from_dict(cls, d):
            return cls(d["x"])

    assert Point.from_json(Point(math.pi).to_json()).x == math.pi

    class NoBack(JsonResult):
        def to_dict(self):
            return {}

    with pytest.raises(TypeError, match="from_dict"):
        NoBack.from_json("{}")


def _classes():
    """``(module name, module path, ClassDef)`` of every class defined in ddecont."""
    for mod, _, path in _modules():
        tree = ast.parse(open(path, encoding="utf-8").read())
        for cls in (n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)):
            yield mod, path, cls


def _to_json_annotations():
    """``(module path, class, annotation)`` of every ``to_json`` defined in ddecont."""
    return [(os.path.relpath(path, ROOT), cls.name,
             ast.unparse(fn.returns) if fn.returns is not None else None)
            for _, path, cls in _classes() for fn in cls.body
            if isinstance(fn, ast.FunctionDef) and fn.name == "to_json"]


def test_no_to_json_returns_a_dict():
    bad = [x for x in _to_json_annotations() if x[2] not in ("str", "'str'")]
    assert bad == []


# --------------------------------------------------------------------------- every result class
#: Classes with ``to_dict``/``to_json`` that are not results, or not on the base yet, and why.
NOT_RESULTS = {
    "ddecont.characteristic.CharacteristicFunction": "an input (the function), not a result",
    "ddecont.characteristic_cache.CompiledCharacteristicFunction": "an input (the function)",
    "ddecont.characteristic_symbols.NeutralRoot": "a part of a result (neutral_root_details)",
    "ddecont.continuation.parameters.ContinuationParameters": "settings, not a result",
    "ddecont.continuation.special.SpecialPoint": "a part of a result (special_points)",
    "ddecont.continuation.branch.Branch": "its own file format ('format' key, NaN kept as "
                                         "NaN for exact round trips of resume files)",
    "ddecont.periodic.hopf.HopfPoint": "a part of a result (an orbit branch's start)",
    "ddecont.periodic.branch.OrbitPoint": "a part of a result (OrbitBranch.points)",
    "ddecont.models.file.DDEModel": "an input (the model file), not a result",
    "ddecont.models.swarm.states.RingState": "a state's description, not a result",
    "ddecont.models.swarm.states.RotatingState": "a state's description, not a result",
    "ddecont.bifurcation.curve_result.BifurcationCurve": "a part of a result (CurveSet.curves)",
}

#: Classes on the base that still write their own ``to_json``/``from_json`` (none).
OWN_FROM_JSON: set = set()


def _serialising_classes():
    """``module.Class`` of every class in ddecont that defines ``to_dict`` or ``to_json``."""
    return [f"{mod}.{cls.name}" for mod, _, cls in _classes()
            if {fn.name for fn in cls.body if isinstance(fn, ast.FunctionDef)}
            & {"to_dict", "to_json"} and f"{mod}.{cls.name}" != "ddecont._result.JsonResult"]


def test_every_result_class_is_a_json_result():
    import importlib

    found = _serialising_classes()
    assert len(found) > 30                    # the walk sees the package
    off = []
    for name in found:
        mod, cls = name.rsplit(".", 1)
        obj = getattr(importlib.import_module(mod), cls)
        if issubclass(obj, JsonResult):
            assert name not in NOT_RESULTS, f"{name} is on the base: drop it from NOT_RESULTS"
            own = {"to_json", "from_json"} & set(vars(obj))
            assert not own or name in OWN_FROM_JSON, f"{name} writes its own {sorted(own)}"
        else:
            off.append(name)
    assert sorted(off) == sorted(NOT_RESULTS), "a class with to_dict/to_json is off the base"


# --------------------------------------------------------------------------- round trips
def _strict(text):
    def bad(c):
        raise AssertionError(f"non-strict JSON constant {c}")
    return json.loads(text, parse_constant=bad)


def _round_trip(obj):
    """``to_json -> from_json`` gives the same ``to_dict`` (nan compared as JSON's null)."""
    from ddecont._json import to_jsonable

    text = obj.to_json()
    assert isinstance(text, str) and isinstance(obj.to_dict(), dict)
    assert _strict(text) == to_jsonable(obj.to_dict())
    back = type(obj).from_json(text)
    assert type(back) is type(obj)
    assert to_jsonable(back.to_dict()) == to_jsonable(obj.to_dict())
    assert back.to_json() == text
    assert repr(back).startswith(type(obj).__name__ + "(")
    return back


SCALAR = "lam - a - b*exp(-lam*tau)"


def _scalar():
    from ddecont.characteristic import CharacteristicFunction

    return CharacteristicFunction.from_string(SCALAR, ["a", "b", "tau"])


def test_count_result_round_trip():
    from ddecont.roots.contours import Circle
    from ddecont.roots.counting import count_zeros

    res = count_zeros(lambda z: z**3 - 1, Circle(0, 2), lambda z: 3 * z**2)
    assert res.count == 3                       # the three cube roots of 1 lie in |z| < 2
    _round_trip(res)


def test_count_result_reads_null_back_as_nan():
    from ddecont.roots.counting import CountResult

    res = CountResult(None, 10, math.inf, math.nan, status="budget", suspects=[1 + 2j])
    text = res.to_json()
    assert _strict(text)["min_abs_f"] is None and _strict(text)["winding"] is None
    back = CountResult.from_json(text)
    assert math.isnan(back.min_abs_f) and math.isnan(back.winding) and back.suspects == [1 + 2j]


def test_root_result_round_trip_against_lambert_w():
    import numpy as np
    from scipy.special import lambertw

    from ddecont.roots.locate import rightmost

    a, b, tau = 0.5, -2.0, 1.0
    res = rightmost(_scalar(), n=3, a=a, b=b, tau=tau)
    # lam = a + W_k(b tau exp(-a tau)) / tau, every branch k
    exact = np.array([a + lambertw(b * tau * np.exp(-a * tau), k) / tau for k in range(-4, 5)])
    for z in res.roots:
        assert np.min(np.abs(exact - z)) < 1e-10
    back = _round_trip(res)
    assert np.array_equal(back.roots, res.roots) and back.region.x0 == res.region.x0


def test_unstable_count_and_grid_round_trip():
    import numpy as np

    from ddecont.roots.unstable import count_unstable, count_unstable_grid

    # lam = -exp(-lam tau): roots +-i at tau = pi/2, stable below, one unstable pair above
    res = count_unstable(_scalar(), a=0.0, b=-1.0, tau=np.pi / 2)
    assert res.count == 0 and sorted(round(z.imag, 9) for z, _ in res.on_axis) == [-1.0, 1.0]
    _round_trip(res)
    g = count_unstable_grid(_scalar(), {"tau": np.array([1.0, np.pi / 2, 2.0])}, a=0.0, b=-1.0)
    assert g.count.tolist() == [0, 0, 2]
    back = _round_trip(g)
    assert back.on_axis == g.on_axis and back.status.tolist() == g.status.tolist()


def test_swarm_stability_results_round_trip():
    import numpy as np

    from ddecont.models.swarm.stability import stability, stability_map
    from ddecont.models.swarm.stability_result import FamilyStability

    r = stability("rotating", a=3.5, tau=1.059)
    # Eq. (8), m = alpha = 1: m Omega^2 = a (1 - cos(Omega tau))
    assert r.Omega**2 == pytest.approx(3.5 * (1 - math.cos(r.Omega * 1.059)), rel=1e-12)
    back = _round_trip(r)
    assert back.families["homogeneous"].rightmost == r.families["homogeneous"].rightmost
    assert r.to_json() == json.dumps(r.to_dict(), indent=2)     # the --out file's layout
    ring = stability("ring", a=3.243, tau=1.6)
    _round_trip(ring)
    fam = ring.families["first-harmonic"]
    assert FamilyStability.from_json(fam.to_json()).to_dict() == fam.to_dict()
    m = stability_map("rotating", np.array([1.0, 3.5]), np.array([0.8, 1.059]))
    assert (m.status == "absent").any()          # a null Omega to read back as nan
    back = _round_trip(m)
    assert np.array_equal(np.isnan(back.Omega), np.isnan(m.Omega))


def test_derived_family_round_trip_rederives():
    from ddecont.models.swarm.report import DerivedFamily, derive

    d = derive("rotating")
    back = _round_trip(d)
    assert back.characteristic == d.characteristic
    assert d.to_json() == json.dumps(d.to_dict(), indent=2)     # indented as before
    tampered = dict(d.to_dict(), characteristic="__import__('os')")
    with pytest.raises(ValueError, match="does not derive"):
        DerivedFamily.from_dict(tampered)


def test_stability_diagram_round_trip(tmp_path):
    from ddecont.models.swarm.diagram import StabilityDiagram, stability_diagram

    d = stability_diagram(a_min=2.5, a_max=3.5, tau_max=2.0, kinds=("ring-hopf",),
                          progress=False, out=tmp_path)
    assert len(d.curves["ring-hopf"]["points"]) > 10
    _round_trip(d)
    text = (tmp_path / "diagram.json").read_text()
    assert text == d.to_json(indent=1)                             # diagram.json as before
    assert StabilityDiagram.load(tmp_path / "diagram.json").to_dict() == d.to_dict()


def test_special_points_round_trip_at_the_zero_hopf_point():
    from ddecont.models.swarm.special_points import special_points

    pts = special_points(a_min=0.8, a_max=0.9, tau_max=2.2, digits=16)
    zh = [p for p in pts.points if p["type"] == "zero-hopf"]
    assert len(zh) == 1
    # closed form (tests/test_swarm_points.py): a = (2 + sqrt 2)/4, tau = 3 pi (sqrt 2 - 1)/2
    assert float(zh[0]["a"]) == pytest.approx((2 + math.sqrt(2)) / 4, rel=1e-14)
    assert float(zh[0]["tau"]) == pytest.approx(3 * math.pi * (math.sqrt(2) - 1) / 2, rel=1e-14)
    _round_trip(pts)

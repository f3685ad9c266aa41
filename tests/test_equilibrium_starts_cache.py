"""The starting points of ``model equilibria`` from their own cache entry
(``model/equilibrium-starts``, :mod:`ddecont.models.equilibria`): a tampered, stale or
truncated entry is detected (one warning), re-derived, and gives the same equilibria.

Independent values: Nicholson's blowflies ``x' = -d x + p x(t - tau) e^{-x(t - tau)/x0}``
has the equilibria ``0`` and ``x0 log(p/d)``.
"""

import math
import re
import sys
from pathlib import Path

import pytest

from ddecont import _cache
from ddecont.models.equilibria import equilibria_at
from ddecont.models.file import DDEModel

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _cache_helpers import tamper  # noqa: E402

NICHOLSON = Path(__file__).resolve().parents[1] / "examples" / "models" / "nicholson.toml"
ENTRY = "model/equilibrium-starts"
PAYLOAD = "__import__('os').system('touch {marker}')"
AT = {"d": 0.175, "p": 8.0, "x0": 1.3, "tau": 15.0}


def _equilibria():
    return sorted(e["x"] for e in equilibria_at(DDEModel.from_toml(NICHOLSON), AT))


def _plant(code, text):
    return re.sub(r"^(def [^\n]*:\n)", lambda m: m.group(1) + "    x_ = " + text + "\n",
                  code, count=1, flags=re.M)


CASES = {
    "planted __import__": (lambda m: lambda p: p.__setitem__(
        "code", _plant(p["code"], PAYLOAD.format(marker=m))), True),
    "attribute": (lambda m: lambda p: p.__setitem__(
        "code", _plant(p["code"], "().__class__")), True),
    "missing function": (lambda m: lambda p: p.__setitem__("code", re.sub(
        r"^def \w+\(", "def other(", p["code"], count=1, flags=re.M)), True),
    "meta not a count": (lambda m: lambda p: p["meta"].__setitem__("starts", "2"), True),
    "meta huge": (lambda m: lambda p: p["meta"].__setitem__("starts", 10 ** 9), True),
    "meta extra key": (lambda m: lambda p: p["meta"].__setitem__("code", "x"), True),
    "wrong hash": (lambda m: lambda p: p.__setitem__("code", p["code"] + "\n"), False),
    "truncated": None,
}


def test_the_equilibria_against_the_closed_forms(cache):
    want = [0.0, AT["x0"] * math.log(AT["p"] / AT["d"])]
    for _ in range(2):  # cold, then warm from the entry
        got = _equilibria()
        assert len(got) == 2
        assert got[0] == pytest.approx(want[0], abs=1e-14)
        assert got[1] == pytest.approx(want[1], rel=1e-14)
    assert [p for p in cache.iterdir() if p.name.startswith(_cache._slug(ENTRY))]


@pytest.mark.parametrize("case", list(CASES))
def test_hostile_starts_entry_is_detected_and_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _equilibria()
    (path,) = [p for p in cache.iterdir() if p.name.startswith(_cache._slug(ENTRY))]
    tamper(path, CASES[case], marker)
    capsys.readouterr()
    again = _equilibria()
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    assert _equilibria() == cold  # rewritten: the next load is clean and silent
    assert capsys.readouterr().err == ""

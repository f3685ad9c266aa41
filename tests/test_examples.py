"""Each example runs in fast mode; its outputs are checked against independent computations.

(``diagram_other_parameters.py`` is checked in ``test_diagram_examples.py``.)
"""

import json
import math
import os
import sys

import mpmath
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from _examples_helper import EXAMPLES, run_example  # noqa: E402

from ddecont.models.swarm.characteristic import ring_first_harmonic, rotating_nonhomogeneous  # noqa: E402
from ddecont.models.swarm.states import rotating_state  # noqa: E402
from ddecont.roots.unstable import count_unstable  # noqa: E402


def test_every_example_has_a_docstring_and_a_fast_flag():
    for f in sorted(os.listdir(EXAMPLES)):
        if f.endswith(".py") and not f.startswith("simulate_"):
            src = open(os.path.join(EXAMPLES, f)).read()
            assert src.startswith('"""') and "--fast" in src and "Run: python examples/" in src, f


def test_curves_by_continuation(tmp_path, capsys):
    run_example("curves_by_continuation", "--fast", "--out", str(tmp_path))
    assert "wrote" in capsys.readouterr().out
    assert os.path.getsize(tmp_path / "curves.png") > 5000
    ring = json.loads((tmp_path / "ring-hopf.json").read_text())
    cf = ring_first_harmonic()
    for p in ring["points"][::20]:  # Eq. (6) at lam = +-i omega_c, 30 digits
        with mpmath.workdps(30):
            f = min(abs(cf.mp(mpmath.mpc(0, s * p["omega"]), a=p["a"], tau=p["tau"]))
                    for s in (1, -1))
        assert f < 1e-8, p
    sn = json.loads((tmp_path / "rotating-saddle-node.json").read_text())
    for p in sn["points"][::10]:  # Eq. (12) with Omega, R from Eqs. (8)-(9)
        st = rotating_state(a=p["a"], tau=p["tau"])
        rhs = (st.Omega**2 - p["a"]) / (st.Omega * (1 - 3 * st.R**2 * st.Omega**2))
        assert math.tan(st.Omega * p["tau"]) == pytest.approx(rhs, rel=1e-6, abs=1e-8)


def test_stability_map(tmp_path):
    from ddecont.models.swarm.stability_result import StabilityMap

    run_example("stability_map", "--fast", "--out", str(tmp_path))
    assert os.path.getsize(tmp_path / "stability_map.png") > 5000
    ring = StabilityMap.from_json((tmp_path / "ring_map.json").read_text())
    rot = StabilityMap.from_json((tmp_path / "rotating_map.json").read_text())
    assert ring.unstable.shape == (12, 12)
    rng = np.random.default_rng(1)
    for i, j in rng.integers(0, 12, size=(4, 2)):
        a, tau = ring.a[i], ring.tau[j]
        assert ring.unstable[i, j] == count_unstable(ring_first_harmonic(), a=a, tau=tau).count
    checked = 0
    for i in range(12):
        for j in range(12):
            a, tau = rot.a[i], rot.tau[j]
            if a * tau**2 <= 2:  # no rotating state (Eq. 8 needs a tau^2/m > 2)
                assert rot.status[i, j] == "absent"
            elif checked < 4 and (i + j) % 5 == 0 and rot.status[i, j] in ("stable", "unstable"):
                Om = rotating_state(a=a, tau=tau).Omega
                quartic = count_unstable(rotating_nonhomogeneous(), a=a, tau=tau, Omega=Om).count
                assert rot.unstable[i, j] >= quartic  # the map adds the homogeneous family
                assert rot.status[i, j] != "stable" or quartic == 0
                checked += 1
    assert checked >= 2


def test_verify_special_point(tmp_path):
    run_example("verify_special_point", "--fast", "--out", str(tmp_path))
    rec = json.loads((tmp_path / "special_point.json").read_text())
    with mpmath.workdps(30):
        a, tau, Om = (mpmath.mpf(rec[k]) for k in ("a", "tau", "Omega"))
        # closed form, independently: Omega tau = 3 pi/4 and Eq. (8) m Omega^2 = a (1 - cos)
        assert abs(Om * tau - 3 * mpmath.pi / 4) < mpmath.mpf(10) ** -25
        assert abs(Om**2 - a * (1 + 1 / mpmath.sqrt(2))) < mpmath.mpf(10) ** -25
        assert abs(a - (2 + mpmath.sqrt(2)) / 4) < mpmath.mpf(10) ** -25
    assert max(rec["continuation_error"].values()) < 1e-6


def test_model_file_analysis(tmp_path):
    """Hayes equation at tau = 1: Hopf points obey a = w cot(w tau), b = -w/sin(w tau); BT at (1/tau, -1/tau)."""
    import json
    import math

    run_example("model_file_analysis", "--fast", "--out", str(tmp_path))
    out = json.loads((tmp_path / "model_analysis.json").read_text())
    tau = 1.0
    assert out["points"]
    for p in out["points"]:
        w = p["omega"]
        if abs(w) > 1e-6:
            assert math.isclose(p["a"], w / math.tan(w * tau), rel_tol=1e-8, abs_tol=1e-8)
            assert math.isclose(p["b"], -w / math.sin(w * tau), rel_tol=1e-8, abs_tol=1e-8)
    bt = [s for s in out["special_points"] if s["type"] == "bogdanov-takens"]
    import mpmath

    with mpmath.workdps(40):
        assert bt and abs(mpmath.mpf(bt[0]["a"]) - 1 / mpmath.mpf(tau)) < mpmath.mpf("1e-25")
        assert abs(mpmath.mpf(bt[0]["b"]) + 1 / mpmath.mpf(tau)) < mpmath.mpf("1e-25")

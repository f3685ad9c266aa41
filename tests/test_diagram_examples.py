"""``examples/diagram_other_parameters.py`` in fast mode, checked by the model's scaling law."""

import json
import os
import sys

import mpmath

sys.path.insert(0, os.path.dirname(__file__))
from _examples_helper import run_example  # noqa: E402

from ddecont.models.swarm.characteristic import ring_first_harmonic  # noqa: E402


def test_diagram_for_alpha_2(tmp_path):
    run_example("diagram_other_parameters", "--fast", "--out", str(tmp_path))
    for name in ("stability_diagram.png", "appendix_zoom.png", "frequencies.png", "diagram.json"):
        assert os.path.getsize(tmp_path / name) > 1000
    s = json.loads((tmp_path / "summary.json").read_text())
    # (alpha, a, tau) -> (2 alpha, 4 a, tau/2) maps the ring Hopf curve onto itself
    assert abs(s["ring_hopf_tau_at_a8"] - s["scaled_from_alpha1"]) < 1e-4
    d = json.loads((tmp_path / "diagram.json").read_text())
    assert d["params"]["alpha"] == 2.0
    cf = ring_first_harmonic()
    for p in d["curves"]["ring-hopf"]["points"][::25]:  # Eq. (6) at alpha = 2
        with mpmath.workdps(30):
            f = min(abs(cf.mp(mpmath.mpc(0, k * p["omega"]), a=p["a"], tau=p["tau"], alpha=2))
                    for k in (1, -1))
        assert f < 1e-6, p

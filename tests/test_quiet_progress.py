"""``--quiet`` also silences the progress lines a large model's symbolic derivation prints on
its own (``ddecont._progress``), and the answer is the one Lambert W gives.

The model is a five-variable delayed cycle ``x1' = -x1 + a x2(t - tau)``,
``x_i' = -x_i + a x_{i+1}`` (indices mod 5), whose determinant is
``(lam + 1)^5 - a^5 exp(-lam tau)``: with ``mu = lam + 1``, ``mu = a exp(tau/5) exp(-mu tau/5)
w`` for the fifth roots of unity ``w``, so ``mu = (5/tau) W_j(a (tau/5) exp(tau/5) w)``.
"""

from __future__ import annotations

import cmath
import json

from scipy.special import lambertw

from ddecont._progress import note, quiet
from ddecont.cli import main

FIVE = ('variables = ["x1", "x2", "x3", "x4", "x5"]\n'
        'parameters = {a = 0.5, tau = 1.0}\n'
        'equations = ["-x1(t) + a*x2(t - tau)", "-x2(t) + a*x3(t)", "-x3(t) + a*x4(t)", '
        '"-x4(t) + a*x5(t)", "-x5(t) + a*x1(t)"]\n'
        'equilibrium = {x1 = "0", x2 = "0", x3 = "0", x4 = "0", x5 = "0"}\n')


def _lambert_rightmost(a, tau):
    roots = []
    for k in range(5):
        arg = a * (tau / 5) * cmath.exp(tau / 5) * cmath.exp(2j * cmath.pi * k / 5)
        roots += [5 / tau * complex(lambertw(arg, j)) - 1 for j in range(-3, 4)]
    return max(z.real for z in roots)


def test_quiet_silences_the_derivation_progress(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("DDECONT_NO_CACHE", "1")  # derive every time, so the lines are due
    f = tmp_path / "five.toml"
    f.write_text(FIVE)
    assert main(["model", "stability", str(f), "--json"]) == 0
    out = capsys.readouterr()
    assert "deriving the characteristic determinant of 5 variables" in out.err
    loud = json.loads(out.out)
    assert main(["model", "stability", str(f), "--json", "--quiet"]) == 0
    out = capsys.readouterr()
    assert out.err == ""
    assert json.loads(out.out)["rightmost"] == loud["rightmost"]
    assert abs(loud["rightmost"][0][0] - _lambert_rightmost(0.5, 1.0)) < 1e-10
    assert main(["model", "stability", str(f), "--json"]) == 0  # quiet was for that command only
    assert "deriving" in capsys.readouterr().err


def test_quiet_context_in_python(capsys):
    with quiet():
        note("hidden")
    note("shown")
    assert capsys.readouterr().err == "shown\n"

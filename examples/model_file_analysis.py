"""Analyse a DDE model file: stability, the stability-deciding Hopf locus, its BT point.

Run: python examples/model_file_analysis.py [examples/models/hayes.toml]
"""

import sys

from ddecont.models.analysis import stability, stability_locus
from ddecont.models.file import DDEModel
from ddecont.models.points import refine_points

path = sys.argv[1] if len(sys.argv) > 1 else "examples/models/hayes.toml"
model = DDEModel.from_toml(path)
d = model.derive()
print(d)
print("det Delta(lam) =", d.factored)
print(stability(model))
curve = stability_locus(model, "hopf", "a", "b", (-2.0, 1.5), (-5.0, 0.0), n=15)
for p in curve.points:
    print("  a = {a:+.6f}  b = {b:+.6f}  omega = {omega:.6f}".format(**p))
for p in refine_points(model, curve, digits=30):
    print(p)

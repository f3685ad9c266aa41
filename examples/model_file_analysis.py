"""Analyse a DDE model file: stability, the stability-deciding Hopf locus, its special points.

Shows the general front-end on the Hayes equation x' = a x + b x(t - tau) (any TOML model works): the
characteristic determinant derived with sympy, the stability of the equilibrium, the Hopf locus b(a) at
fixed tau by continuation, and its Bogdanov-Takens point refined with mpmath to 30 digits.

Run: python examples/model_file_analysis.py [MODEL.toml] [--fast] [--out DIR]
(--fast uses a coarse grid in a; --out writes model_analysis.json there.)
"""

import argparse
import json
import os

from ddecont.models.analysis import stability, stability_locus
from ddecont.models.file import DDEModel
from ddecont.models.points import refine_points

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model", nargs="?", default=os.path.join(HERE, "models", "hayes.toml"))
    ap.add_argument("--fast", action="store_true", help="coarse grid (a few seconds)")
    ap.add_argument("--out", default=None, help="folder for model_analysis.json")
    args = ap.parse_args(argv)

    model = DDEModel.from_toml(args.model)
    d = model.derive()
    print(d)
    print("det Delta(lam) =", d.factored)
    st = stability(model)
    print(st)
    curve = stability_locus(model, "hopf", "a", "b", (-2.0, 1.5), (-5.0, 0.0), n=7 if args.fast else 25)
    for p in curve.points:
        print("  a = {a:+.6f}  b = {b:+.6f}  omega = {omega:.6f}".format(**p))
    refined = refine_points(model, curve, digits=30)
    for p in refined:
        print(p)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "model_analysis.json"), "w") as fh:
            json.dump({"points": curve.points, "special_points": refined,
                       "stable": bool(st.stable)}, fh, default=float)
    return curve, refined


if __name__ == "__main__":
    main()

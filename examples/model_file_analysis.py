"""Analyse a DDE model file: stability, the stability-deciding Hopf locus, its special points.

Shows the general front-end on the Hayes equation x' = a x + b x(t - tau) (any TOML model works): the
characteristic determinant derived with sympy, the stability of the equilibrium, the Hopf locus b(a) at
fixed tau by continuation, and its Bogdanov-Takens point refined with mpmath to 30 digits.

Run: python examples/model_file_analysis.py [MODEL.toml] [--free P1 P2] [--box LO1 HI1 LO2 HI2]
[--set P=V ...] [--fast] [--out DIR]
(--free/--box default to Hayes' a, b in [-2, 1.5] x [-5, 0]; --fast uses a coarse grid in P1;
--out writes model_analysis.json there.)  For instance, the logistic equation with two delays
in the plane of its delays:
python examples/model_file_analysis.py examples/models/logistic_two_delays.toml --free tau1 tau2
--box 0.05 4 0.05 4 --set r=2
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
    ap.add_argument("--free", nargs=2, default=["a", "b"], metavar=("P1", "P2"))
    ap.add_argument("--box", nargs=4, type=float, default=[-2.0, 1.5, -5.0, 0.0],
                    metavar=("LO1", "HI1", "LO2", "HI2"))
    ap.add_argument("--set", action="append", default=[], metavar="P=V",
                    help="fix a model parameter (repeatable)")
    args = ap.parse_args(argv)

    model = DDEModel.from_toml(args.model)
    d = model.derive()
    print(d)
    print("det Delta(lam) =", d.factored)
    fixed = {k: float(v) for k, v in (item.split("=", 1) for item in args.set)}
    st = stability(model, params=fixed)
    print(st)
    (p1, p2), (lo1, hi1, lo2, hi2) = args.free, args.box
    curve = stability_locus(model, "hopf", p1, p2, (lo1, hi1), (lo2, hi2), fixed=fixed,
                            n=7 if args.fast else 25)
    print(repr(curve.curves))          # every Hopf curve in the box, continued whole
    for c in curve.curves.curves:
        print(f"  {c!r}")
    for p in curve.points:  # the stability-deciding view: the lowest P2 per P1
        print(f"  {p1} = {p[p1]:+.6f}  {p2} = {p[p2]:+.6f}  omega = {p['omega']:.6f}")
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

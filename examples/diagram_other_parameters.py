"""The stability diagram for other parameters: heavier agents with stronger self-propulsion.

Computes :func:`ddecont.stability_diagram` for ``m = 1, alpha = 2, beta = 1`` and writes the
three figures and ``diagram.json`` into ``--out``.  The window follows the model's scaling:
``(alpha, a, tau) -> (c alpha, c^2 a, tau / c)`` maps every curve onto itself (frequencies
times ``c``), so with ``c = 2`` the paper's window a in [0.5, 5], tau in [0, 4.5] becomes
a in [2, 20], tau in [0, 2.25].  It prints the ring Hopf delay at ``a = 8`` and the same
number predicted by scaling the ``alpha = 1`` curve (``a = 2``, ``tau / 2``).

Run: python examples/diagram_other_parameters.py [--out DIR] [--fast]
(``--fast``: a in [4, 8] only.)
"""

import argparse
import json
import os

import numpy as np

from ddecont import stability_diagram
from ddecont.models.swarm.diagram import curve_envelope


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="diagram_alpha2")
    ap.add_argument("--fast", action="store_true", help="narrow window (for tests)")
    args = ap.parse_args(argv)
    c = 2.0
    a_min, a_max = (4.0, 8.0) if args.fast else (0.5 * c**2, 5.0 * c**2)
    d = stability_diagram(m=1.0, alpha=c, beta=1.0, a_min=a_min, a_max=a_max,
                          tau_max=4.5 / c, out=args.out)
    print(d)
    paths = d.save_figures(args.out, ["png"])
    tau8 = float(curve_envelope(d.curves["ring-hopf"], [8.0])[0])
    ref = stability_diagram(a_min=1.9, a_max=2.1, tau_max=4.5, progress=False,
                            kinds=["ring-hopf"])
    tau2 = float(curve_envelope(ref.curves["ring-hopf"], [2.0])[0])
    summary = {"alpha": c, "ring_hopf_tau_at_a8": tau8, "scaled_from_alpha1": tau2 / c,
               "files": paths}
    with open(os.path.join(args.out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    print(f"ring Hopf at a = 8 (alpha = 2): tau = {tau8:.6f}; "
          f"scaled from alpha = 1, a = 2: {tau2 / c:.6f} (difference {abs(tau8 - tau2 / c):.1e})")
    assert np.isfinite(tau8)


if __name__ == "__main__":
    main()

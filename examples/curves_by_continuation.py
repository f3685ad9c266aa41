"""Each bifurcation curve of the swarm by pseudo-arclength continuation, with its special points.

Computes the five curves of the (a, tau) plane for m = alpha = beta = 1 -- the ring's Hopf curve
(Eq. 6 with lam = i omega_c), the rotating state's saddle-node (Eq. 12), Hopf and double-Hopf
loci of Eq. (11), and the composite rotating boundary -- writes each as JSON (``KIND.json``)
and draws them together with their special points (``curves.png``).

Run: python examples/curves_by_continuation.py [--out DIR] [--fast]
(``--fast``: a in [0.8, 1.6] only, a few seconds.)
"""

import argparse
import json
import os
import time

from ddecont.models.swarm.curves import KINDS, swarm_curve


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="curves_out")
    ap.add_argument("--fast", action="store_true", help="narrow window (for tests)")
    args = ap.parse_args(argv)
    a_min, a_max, tau_max = (0.8, 1.6, 3.5) if args.fast else (0.5, 5.0, 4.5)
    os.makedirs(args.out, exist_ok=True)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(3.4, 2.7), layout="constrained")
    for kind in KINDS:
        t0 = time.perf_counter()
        c = swarm_curve(kind, a_min, a_max, tau_max=tau_max)
        with open(os.path.join(args.out, f"{kind}.json"), "w") as fh:
            json.dump(c.to_dict(), fh)
        print(f"{kind:22s} {sum(map(len, c.branches)):4d} points  "
              f"{len(c.special_points)} special  {time.perf_counter() - t0:5.1f} s")
        for s in c.special_points:
            print(f"    {s['type']:16s} a = {s['a']:.10f}  tau = {s['tau']:.10f}")
        if c.branches:
            c.plot(ax=ax)
    ax.set_xlim(a_min, a_max)
    ax.set_ylim(0, tau_max)
    ax.set_xlabel(r"$a$")
    ax.set_ylabel(r"$\tau$")
    ax.legend(fontsize=6, frameon=False)
    fig.savefig(os.path.join(args.out, "curves.png"), dpi=200)
    print(f"wrote {args.out}/curves.png and one JSON file per curve")


if __name__ == "__main__":
    main()

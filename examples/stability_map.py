"""A map of linear stability in the (a, tau) plane: unstable-root counts on a grid.

:func:`ddecont.stability_map` counts, at every grid point, the roots with ``Re lam > 0`` of the
ring state (Eq. 6 by the argument principle, other harmonics by a Routh-Hurwitz proof) and of
the rotating state (the quartic Eq. 11 plus the centre-of-mass family).  Writes
``stability_map.png`` (both maps side by side, stable cells light) and ``ring_map.json`` /
``rotating_map.json``.

Run: python examples/stability_map.py [--out DIR] [--fast]
(``--fast``: a 12 x 12 grid instead of 60 x 60.)
"""

import argparse
import os

import numpy as np

from ddecont import stability_map


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="stability_map_out")
    ap.add_argument("--fast", action="store_true", help="coarse grid (for tests)")
    args = ap.parse_args(argv)
    n = 12 if args.fast else 60
    a = np.linspace(0.5, 5.0, n)
    tau = np.linspace(0.1, 4.5, n)
    os.makedirs(args.out, exist_ok=True)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(6.8, 2.8), layout="constrained", sharey=True)
    for ax, state in zip(axes, ("ring", "rotating")):
        smap = stability_map(state, a, tau, on_failure="mark")
        with open(os.path.join(args.out, f"{state}_map.json"), "w") as fh:
            fh.write(smap.to_json())
        smap.plot(ax=ax)
        ax.set_title(f"{state} state: unstable roots", fontsize=8)
        print(repr(smap))
    fig.savefig(os.path.join(args.out, "stability_map.png"), dpi=200)
    print(f"wrote {args.out}/stability_map.png, ring_map.json, rotating_map.json")


if __name__ == "__main__":
    main()

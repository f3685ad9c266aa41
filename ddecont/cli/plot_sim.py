"""``ddecont plot-sim FILE``: pictures of a run saved by ``ddecont simulate --out``.

Top row: snapshots in the x-y plane as in the paper's Fig. 1b (agents as red circles,
velocities as blue arrows); bottom: time series of the order parameters and of the perturbation
amplitude.
"""

from __future__ import annotations

import os
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("plot-sim", help="plot snapshots and order parameters of a saved run",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("file", help="NPZ file written by 'ddecont simulate --out'")
    p.add_argument("--out", default=None, help="PNG file (default: FILE with .png)")
    p.set_defaults(func=run)


def run(args) -> int:
    if not os.path.exists(args.file):
        raise ValueError(f"no such file: {args.file!r}")
    from ..simulate import SimulationResult

    res = SimulationResult.load(args.file)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ns = len(res.snapshots["t"])
    ncol = max(ns, 1)
    fig = plt.figure(figsize=(max(3.0 * ncol, 7.0), 6.5))
    gs = fig.add_gridspec(2, ncol, height_ratios=[1.1, 1.0])
    for k in range(ns):
        res.plot_snapshot(k, ax=fig.add_subplot(gs[0, k]))
    res.plot(ax=fig.add_subplot(gs[1, :]))
    fig.tight_layout()
    out = args.out or os.path.splitext(args.file)[0] + ".png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"ddecont plot-sim: wrote {out}", file=sys.stderr)
    return 0

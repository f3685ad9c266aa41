"""Simulation points of Fig. 1a: does a perturbed ring / split ring / rotating state come back?

For each coupling ``a`` and delay ``tau`` of a grid, a swarm of ``N`` agents starts in the ring
state (all agents turning the same way; blue circles in Fig. 1a), the split ring (half the
agents counter-rotating; blue squares) or the rotating state (red circles), with a small random
perturbation, and is integrated to ``t_end``.  The runs are appended to a JSON-lines results
file as they finish (``--out``, resumable); ``ddecont diagram --points FILE`` then marks the
delays where the outcome changes.  The paper uses N = 600 and t = 20000 (hours of CPU); the
defaults here are N = 100, t = 2000.

Run: python examples/fig1_simulation_points.py [--out sim_points.jsonl] [--N 100] [--t-end 2000] [--fast]
(``--fast``: one a, two delays per state, N = 20, t = 300, one worker.)
"""

import argparse

import numpy as np

from ddecont.simulate import run_sweep, sweep_points


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="sim_points.jsonl")
    ap.add_argument("--N", type=int, default=100)
    ap.add_argument("--t-end", type=float, default=2000.0)
    ap.add_argument("--fast", action="store_true", help="tiny sweep (for tests)")
    args = ap.parse_args(argv)
    if args.fast:
        a_vals, N, t_end, workers = [2.0], 20, 300.0, 1
        grids = {"ring": [1.6, 2.6], "ring-split": [1.6, 2.6], "rotating": [1.3, 1.6]}
    else:
        a_vals, N, t_end, workers = [1.0, 2.0, 3.0, 4.0], args.N, args.t_end, None
        grids = {"ring": np.round(np.arange(1.0, 3.01, 0.1), 3),
                 "ring-split": np.round(np.arange(1.0, 3.01, 0.1), 3),
                 "rotating": np.round(np.arange(0.8, 2.51, 0.1), 3)}
    points = []
    for state, taus in grids.items():
        points += sweep_points(a=a_vals, tau=taus, seeds=[0], state=state, N=N, t_end=t_end,
                               snapshots=0)
    recs = run_sweep(points, args.out, max_workers=workers, progress=not args.fast)
    for r in recs:
        p = r["point"]
        print(f"{p['state']:10s} a={p['a']:<5g} tau={p['tau']:<5g} -> "
              f"{r.get('final_state', r.get('error'))}  growth {r.get('growth_rate')}")
    print(f"{len(recs)} runs in {args.out}")


if __name__ == "__main__":
    main()

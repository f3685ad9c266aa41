"""A resumable (a, tau, seed) sweep of ring stability, as in the paper's Fig. 1a blue circles.

Results go to ``ring_sweep.jsonl`` as runs finish; interrupt and rerun to resume.  Pass
``--dask`` to run on a local Dask cluster instead of a process pool.

Run: python examples/simulate_sweep.py [--N 600] [--t-end 20000] [--dask]
"""

import argparse

import numpy as np

from ddecont.simulate import run_sweep, sweep_points


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--N", type=int, default=600)
    ap.add_argument("--t-end", type=float, default=20000.0)
    ap.add_argument("--dask", action="store_true")
    ap.add_argument("--out", default="ring_sweep.jsonl")
    args = ap.parse_args()
    pts = sweep_points(a=[1.0, 2.0, 3.243], tau=np.round(np.arange(1.2, 2.81, 0.1), 3),
                       seeds=[0], state="ring", N=args.N, t_end=args.t_end, snapshots=0)
    if args.dask:
        from dask.distributed import Client, LocalCluster

        with LocalCluster(processes=True) as cluster, Client(cluster) as client:
            recs = run_sweep(pts, args.out, executor=client.get_executor())
    else:
        recs = run_sweep(pts, args.out)
    for r in recs:
        p = r["point"]
        print(f"a={p['a']:<6} tau={p['tau']:<5} {r.get('final_state', r.get('error'))}")


if __name__ == "__main__":
    main()

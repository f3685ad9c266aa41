"""Benchmark: stability maps of the swarm (``stability_map``), counts per second.

Prints, for an N x N (a, tau) grid (default 100 x 100, m = alpha = beta = 1):
* ring state: first-harmonic counts (``count_unstable_grid``) -- counts/s;
* rotating state: Omega per point (Eq. 8), the quartic of Eq. (11) for all
  points at once, the homogeneous family (``count_unstable_grid``) -- counts/s
  over the points where the state exists, and the status histogram;
* a spot check: 20 random grid points recomputed with the point API
  ``stability()`` must give the same counts.

Run: ``python benchmarks/bench_stability_map.py [--n 100]``.
"""

import argparse
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100, help="grid points per axis")
    args = ap.parse_args()
    from ddecont.models.swarm.stability import stability, stability_map

    a = np.linspace(0.5, 5.0, args.n)
    tau = np.linspace(0.2, 4.0, args.n)
    rng = np.random.default_rng(0)
    for state in ("ring", "rotating"):
        stability_map(state, a[:2], tau[-2:])  # warm-up: lambdify, symbolic proof
        t0 = time.perf_counter()
        M = stability_map(state, a, tau, on_failure="mark")
        dt = time.perf_counter() - t0
        n_valid = int(M.valid.sum())
        print(f"{state}: {args.n}x{args.n} map in {dt:.2f} s: {a.size * tau.size / dt:.0f} "
              f"grid points/s, {n_valid / dt:.0f} counts/s ({n_valid} points with the state); "
              f"status {M.summary()}")
        bad = 0
        for _ in range(20):
            i, j = rng.integers(args.n), rng.integers(args.n)
            if M.status[i, j] in ("absent", "failed"):
                continue
            bad += stability(state, a=a[i], tau=tau[j]).unstable != M.unstable[i, j]
        print(f"  spot check vs stability(): {bad} mismatches")


if __name__ == "__main__":
    main()

"""The swarm's curves: continuation (``swarm_curve``) vs brute-force stability maps + contouring.

For each kind (m = alpha = beta = 1, a in [0.5, 5]) the continuation is timed (seconds per
curve, points per second; the first call includes the one-off symbolic set-up, so a warm-up
call runs first) and its accuracy is the defining-system tolerance (points solve the system to
~1e-12; tau to 1e-10, checked in the tests).

Brute force, side by side: a grid N x N in (a, tau) of unstable counts -- the ring's
first-harmonic function by the argument principle (``count_unstable_grid``), the rotating
quartic by ``numpy.roots`` with Omega from Eq. (8) -- contoured at level 1/2 of the indicator
(stable = 0 / unstable = 1; contourpy).  Its error (max |tau_contour - tau_curve| on the
lines a = const of the continuation) shrinks like the grid step, so equal accuracy (1e-10)
is out of reach: the table shows N, time, error, and the time extrapolated to 1e-6.

Run: ``python benchmarks/bench_swarm_curves.py [--quick]``.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from contourpy import contour_generator

from ddecont.models.swarm.characteristic import ring_first_harmonic
from ddecont.models.swarm.curves import swarm_curve
from ddecont.models.swarm.rotating_curves import quartic_roots
from ddecont.roots import count_unstable_grid

A_MIN, A_MAX, TAU_MAX = 0.5, 5.0, 6.0


def timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def ring_map(N):
    a = np.linspace(A_MIN, A_MAX, N)
    t = np.linspace(0.05, 4.5, N)
    A, T = np.meshgrid(a, t)
    g = count_unstable_grid(ring_first_harmonic(), {"a": A, "tau": T}, on_failure="mark")
    return a, t, (np.asarray(g.count) > 0).astype(float)


def rotating_map(N):
    a = np.linspace(A_MIN, A_MAX, N)
    t = np.linspace(0.3, 3.2, N)
    Z = np.full((N, N), np.nan)
    for j, x in enumerate(a):
        for i, tau in enumerate(t):
            s = np.sqrt(2.0 / (x * tau**2))
            if s >= 1:
                continue
            from ddecont.models.swarm.states import rotating_omega
            Om = rotating_omega(a=x, tau=tau)
            if 1 - x * np.sin(Om * tau) / Om <= 0:
                continue
            Z[i, j] = float(np.sum(quartic_roots(x, tau, Om).real > 0) > 0)
    return a, t, Z


def contour_error(a, t, Z, curve_pts, pick):
    lines = contour_generator(a, t, np.nan_to_num(Z, nan=1.0)).lines(0.5)
    V = np.vstack([l for l in lines if len(l)]) if lines else np.zeros((0, 2))
    err = 0.0
    for p in curve_pts:
        near = V[np.abs(V[:, 0] - p["a"]) < (a[1] - a[0]) * 0.51]
        if not len(near):
            continue
        err = max(err, float(np.min(np.abs(near[:, 1] - p["tau"]))) if pick else 0.0)
    return err


def _ring_unstable(a, tau):
    from ddecont.roots import count_unstable
    return count_unstable(ring_first_harmonic(), a=a, tau=tau).count > 0


def _rot_unstable(a, tau):
    from ddecont.models.swarm.rotating_curves import rotating_unstable_count
    n = rotating_unstable_count(a, tau)
    return bool(n)


def scan_bisect(lines, taus, unstable, lowest, tol=1e-10):
    """Brute force at equal accuracy: per line a, scan tau, then bisect on the indicator to tol."""
    out = []
    for a in lines:
        flags = [unstable(a, t) for t in taus]
        idx = [i for i in range(len(taus) - 1) if flags[i] != flags[i + 1]]
        if not idx:
            out.append(np.nan)
            continue
        i = idx[0] if lowest else idx[-1]
        lo, hi, flo = taus[i], taus[i + 1], flags[i]
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if unstable(a, mid) == flo:
                lo = mid
            else:
                hi = mid
        out.append(0.5 * (lo + hi))
    return np.array(out)


def main(quick=False):
    kinds = ["ring-hopf", "rotating-saddle-node", "rotating-double-hopf", "rotating-hopf",
             "rotating-boundary"]
    swarm_curve("rotating-double-hopf", 1.0, 2.0)  # warm-up: symbolic set-up, lambdify
    swarm_curve("ring-hopf", 1.0, 2.0)
    print(f"{'kind':24s} {'s/curve':>8s} {'points':>7s} {'pts/s':>8s} {'status':>7s}")
    curves = {}
    for k in kinds:
        c, dt = timed(swarm_curve, k, A_MIN, A_MAX, tau_max=TAU_MAX)
        n = len(c.points)
        curves[k] = c
        print(f"{k:24s} {dt:8.2f} {n:7d} {n / dt if dt else 0:8.1f} {c.status:>7s}")
    print("\nbrute force: indicator map N x N + contour at 1/2 (error vs continuation)")
    print(f"{'map':10s} {'N':>5s} {'s':>8s} {'max err tau':>12s} {'s for 1e-6 (extrap.)':>22s}")
    sizes = [40, 80] if quick else [50, 100, 200]
    for name, fn, ck in (("ring", ring_map, "ring-hopf"),
                         ("rotating", rotating_map, "rotating-boundary")):
        pts = [p for p in curves[ck].points if abs(p["a"] - 0.877) > 0.05]  # skip the jump
        for N in sizes:
            (a, t, Z), dt = timed(fn, N)
            err = contour_error(a, t, Z, pts, True)
            extrap = dt * (err / 1e-6) ** 2 if err > 0 else float("nan")  # N^2 cost, 1/N error
            print(f"{name:10s} {N:5d} {dt:8.2f} {err:12.2e} {extrap:22.3g}")
    print("\nbrute force at equal accuracy: per line a, scan 60 taus + bisection on the count to 1e-10")
    print(f"{'map':10s} {'lines':>5s} {'s':>8s} {'max |dtau| vs continuation':>28s}")
    for name, ck, fn, taus, lowest in (
            ("ring", "ring-hopf", _ring_unstable, np.linspace(0.05, 4.5, 60), True),
            ("rotating", "rotating-boundary", _rot_unstable, np.linspace(0.3, 3.2, 60), False)):
        pts = [p for p in curves[ck].points if abs(p["a"] - 0.877) > 0.01]
        pts = pts[:: 10 if quick else 1]
        (tb), dt = timed(scan_bisect, [p["a"] for p in pts], taus, fn, lowest)
        err = np.nanmax(np.abs(tb - np.array([p["tau"] for p in pts])))
        print(f"{name:10s} {len(pts):5d} {dt:8.2f} {err:28.2e}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)

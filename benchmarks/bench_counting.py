"""Benchmark: unstable-root counts of the swarm ring-state first harmonic.

Prints
1. counts per second for a 100 x 100 (a, tau) grid with ``count_unstable_grid``
   (m = alpha = 1), and the agreement with the scalar ``count_unstable``;
2. a side-by-side comparison with cxroots' ``count_roots`` on identical contours
   (the right rectangle ``[0, R] x [-R, R]``, ``R = 1.05 rho``) and identical
   functions (the deflated ring function and its derivative): same answers
   required, speed ratio printed.

Uses ``ddecont.models.swarm.characteristic.ring_first_harmonic()`` when it
exists, else the stand-in below.  Run: ``python benchmarks/bench_counting.py
[--n 100] [--ncx 200]``.
"""

import argparse
import time
import warnings

import numpy as np


def ring_function():
    try:
        from ddecont.models.swarm.characteristic import ring_first_harmonic
        return ring_first_harmonic(), "ring_first_harmonic()"
    except ImportError:
        import sympy as sp

        from ddecont.characteristic import CharacteristicFunction, NeutralRoot
        s = ("(m*lam**2+2*alpha*lam - a/2*E)*(m*lam**2 - a/2*E) + "
             "(2*w*(m*lam+alpha) - a/(2*I)*E)*(2*m*w*lam - a/(2*I)*E)")
        s = s.replace("E", "exp(-tau*(lam + I*w))").replace("w", "sqrt(a/m)")
        cf = CharacteristicFunction.from_string(
            s, ["a", "tau", "m", "alpha", "beta"],
            neutral_roots=[NeutralRoot(sp.sympify("-I*sqrt(a/m)"), 1, "translation")])
        return cf, "stand-in (Eq. 6 times denominators)"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100, help="grid points per axis")
    ap.add_argument("--ncx", type=int, default=200, help="points compared with cxroots")
    args = ap.parse_args()

    from ddecont.errors import RootCountError
    from ddecont.roots.contours import RightRectangle
    from ddecont.roots.counting import count_zeros
    from ddecont.roots.unstable import DeflatedFunction, count_unstable, count_unstable_grid

    cf, label = ring_function()
    fixed = dict(m=1.0, alpha=1.0, beta=1.0)
    print(f"function: {label}")
    A, T = np.meshgrid(np.linspace(0.5, 5.0, args.n), np.linspace(0.2, 4.0, args.n))
    count_unstable_grid(cf, {"a": A[:2, :2], "tau": T[:2, :2]}, **fixed)  # warm-up (lambdify)
    t0 = time.perf_counter()
    g = count_unstable_grid(cf, {"a": A, "tau": T}, on_failure="mark", **fixed)
    dt = time.perf_counter() - t0
    print(f"grid {args.n}x{args.n}: {dt:.2f} s, {A.size / dt:.0f} counts/s, "
          f"{g.evaluations / A.size:.0f} evaluations of (f, f') per point, "
          f"failed {g.n_failed}, on-axis points {len(g.on_axis)}")
    vals, cnt = np.unique(g.count, return_counts=True)
    print("  count histogram:", dict(zip(vals.tolist(), cnt.tolist())))

    rng = np.random.default_rng(0)
    idx = rng.choice(A.size, size=min(args.ncx, A.size), replace=False)
    mism = sum(count_unstable(cf, a=A.flat[i], tau=T.flat[i], **fixed).count != g.count.flat[i]
               for i in idx)
    print(f"grid vs scalar count_unstable on {idx.size} points: {mism} mismatches")

    try:
        import cxroots
    except ImportError as err:
        print(f"cxroots not available: {err}")
        return
    print(f"cxroots {cxroots.__version__}: right rectangle [0, R] x [-R, R], deflated function")
    t_ours = t_cx = 0.0
    same = differ = cx_fail = ours_fail = 0
    for i in idx:
        p = dict(a=A.flat[i], tau=T.flat[i], **fixed)
        R = 1.05 * cf.modulus_bound(**p)
        ev = DeflatedFunction(cf, p, [(np.asarray(ln), k) for ln, k in cf.neutral(**p)])
        f, df = ev.scalar_pair()
        t0 = time.perf_counter()
        try:
            ours = count_zeros(f, RightRectangle(R, R), df).count
        except RootCountError:
            ours = None
            ours_fail += 1
        t_ours += time.perf_counter() - t0
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                cx = cxroots.Rectangle([0, R], [-R, R]).count_roots(f, df)
        except Exception:  # cxroots raises RootError (and others) when it cannot count
            cx = None
            cx_fail += 1
        t_cx += time.perf_counter() - t0
        if ours is not None and cx is not None:
            same += ours == cx
            differ += ours != cx
    n = idx.size
    print(f"  ours:    {t_ours / n * 1e3:.2f} ms/count, uncertified {ours_fail}/{n}")
    print(f"  cxroots: {t_cx / n * 1e3:.2f} ms/count, failed {cx_fail}/{n}")
    print(f"  identical counts {same}, different {differ}; speed ratio (cxroots / ours, "
          f"scalar path) {t_cx / t_ours:.1f}x; vs grid path {t_cx / n / (dt / A.size):.1f}x")


if __name__ == "__main__":
    main()

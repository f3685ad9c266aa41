"""Benchmark of the swarm simulator: agent-steps per second, and a comparison with jitcdde.

Run:  python benchmarks/bench_simulator.py [--repeats 3]

Prints ddecont's agent-steps/s for N = 100, 600, 6000 in the mean-field and exact forms (best of
``--repeats``, compilation excluded), then integrates the same mean-field model (N = 100, ring at
random start, a = 3.243, tau = 1.65, t = 50; the ballistic
initial history is exactly representable by both) with jitcdde at a tolerance giving the same accuracy as ddecont's
default step (both compared with a fine-step ddecont reference), and prints the speed ratio.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ddecont.simulate import simulate
from ddecont.simulate.initial import random_initial

A, TAU = 3.243, 1.65


def bench_ddecont(repeats):
    print("ddecont simulator (RK4, dt = tau/K with default K, best of %d)" % repeats)
    print(f"{'N':>6} {'form':>11} {'steps':>8} {'agent-steps/s':>14}")
    for N in (100, 600, 6000):
        for mf in (True, False):
            t_end = max(5.0, 3e7 / N * 0.05)
            simulate("ring", a=A, tau=TAU, N=N, t_end=1.0, mean_field=mf, snapshots=0)
            best = 0.0
            for _ in range(repeats):
                r = simulate("ring", a=A, tau=TAU, N=N, t_end=t_end, mean_field=mf, snapshots=0)
                best = max(best, r.agent_steps_per_second)
            print(f"{N:>6} {'mean-field' if mf else 'exact':>11} {r.parameters['steps']:>8} "
                  f"{best:>14.3g}")


def bench_jitcdde(repeats):
    try:
        import jitcdde
        from symengine import sqrt as ssqrt  # noqa: F401
    except ImportError as exc:
        print(f"\njitcdde is not importable ({exc}); only ddecont's figures are shown.")
        return
    N, T = 100, 50.0
    ic = random_initial(a=A, tau=TAU, N=N, rng=np.random.default_rng(1))
    ours = None
    best_ours = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        ours = simulate(ic, a=A, tau=TAU, N=N, t_end=T, mean_field=True, snapshots=0,
                        record_every=10 ** 9)
        best_ours = min(best_ours, time.perf_counter() - t0)
    T_used = ours.parameters["t_end"]
    ref = simulate(ic, a=A, tau=TAU, N=N, t_end=T_used, K=ours.parameters["K"] * 8,
                   mean_field=True, snapshots=0)
    err_ours = np.abs(ours.final_configuration - ref.final_configuration).max()

    from jitcdde import jitcdde as JD, t as jt, y
    from symengine import Symbol

    X, Y = Symbol("X"), Symbol("Y")    # delayed centre of mass, computed once per evaluation
    helpers = [(X, sum(y(4 * j, jt - TAU) for j in range(N)) / N),
               (Y, sum(y(4 * j + 1, jt - TAU) for j in range(N)) / N)]

    def f():
        for i in range(N):
            x, yy, u, v = (y(4 * i + k) for k in range(4))
            s = 1 - (u * u + v * v)
            yield u
            yield v
            yield s * u + A * (X - x)
            yield s * v + A * (Y - yy)

    t_c = time.perf_counter()
    dde = JD(f, n=4 * N, helpers=helpers, verbose=False)
    dde.compile_C(simplify=False, do_cse=False, verbose=False)
    compile_time = time.perf_counter() - t_c
    H = ic.history
    grid = np.linspace(-TAU, 0, 41)
    print("\njitcdde (mean-field form, N = 100, t = %g, compile %.1f s)" % (T_used, compile_time))
    print(f"ddecont default step: max error {err_ours:.2e}, {best_ours:.3f} s")
    for tol in (1e-6, 1e-8):
        times, err = [], None
        for _ in range(repeats):
            dde.purge_past()
            for tt in grid:
                s = H(np.array([tt]))[0]
                dde.add_past_point(tt, s.T.ravel(), _ballistic_derivative(s))
            dde.set_integration_parameters(atol=tol, rtol=tol, first_step=1e-3, max_step=0.1)
            dde.initial_discontinuities_handled = True
            t1 = time.perf_counter()
            out = dde.integrate(T_used)
            times.append(time.perf_counter() - t1)
            err = np.abs(out.reshape(N, 4).T - ref.final_configuration).max()
        print(f"  rtol=atol={tol:.0e}: max error {err:.2e}, {min(times):.3f} s, "
              f"ddecont is {min(times) / best_ours:.1f}x faster")


def _ballistic_derivative(s):
    """Time derivative of the ballistic history (x, y, u, v) -> (u, v, 0, 0), agent-major."""
    x, yy, u, v = s
    return np.stack([u, v, 0 * u, 0 * v]).T.ravel()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    bench_ddecont(args.repeats)
    bench_jitcdde(args.repeats)

"""Benchmark of ``ddecont simulate --model``: RK4 steps per second of the generic model-file
integrator (:func:`ddecont.periodic.integrate.integrate`, numpy), next to the swarm's numba kernel
on the same equation (identical agents follow ``examples/models/swarm_meanfield.toml``), and the
error of the measured growth rate against the rightmost root.

Run:  python benchmarks/bench_model_simulation.py [--repeats 3] [--quick]

Prints, for each model, the step, the integrator's steps/s alone (best of ``--repeats``; the
call is the same in every version since the integrator was written, so the figure compares
versions: run this file with ``PYTHONPATH`` at another checkout), the whole ``simulate_model``
call's wall time (it repeats the run up to the end of the fit window at ``dt / 2`` for the error
estimate), the measured growth rate, the rightmost root's real part (``ddecont stability
--model``), their difference and the reported ``growth_rate_error``; then the swarm kernel's
steps/s (N = 2 identical agents, mean field) on the swarm's mean-field model and the largest
difference of the two solutions at t = 30.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ddecont.models.analysis import stability
from ddecont.models.file import DDEModel
from ddecont.models.vector_field import vector_field
from ddecont.periodic.integrate import integrate
from ddecont.simulate import InitialCondition, simulate, simulate_model

CASES = [("hutchinson", {"r": 1.2}, 60.0), ("hayes", {}, 40.0), ("two_delays", {}, 100.0),
         ("two_neuron", {}, 60.0), ("mackey_glass", {"tau": 0.4}, 20.0),
         ("inertial_neuron", {}, 100.0), ("nicholson", {}, 2000.0),
         ("ivlev_predator_prey", {}, 100.0)]


def integrator_rate(model, params, t_end, dt, repeats) -> float:
    """Best steps/s of :func:`integrate` alone from the equilibrium plus 1e-6."""
    vf = vector_field(model)
    p = vf.parameter_vector(dict(params))
    x0 = vf.equilibrium(p) + 1e-6
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        integrate(vf, p, x0, t_end, dt)
        best = max(best, np.ceil(t_end / dt) / (time.perf_counter() - t0))
    return best


def bench_models(repeats, quick):
    print("integrate (numpy RK4, Hermite history): steps/s best of %d; simulate_model wall "
          "time" % repeats)
    print(f"{'model':>20} {'n':>2} {'m':>2} {'dt':>8} {'steps':>6} {'steps/s':>9} {'run s':>6} "
          f"{'growth':>12} {'Re lam':>12} {'difference':>11} {'error est':>9}")
    for name, params, t_end in CASES[:2] if quick else CASES:
        m = DDEModel.from_toml(f"examples/models/{name}.toml")
        t0 = time.perf_counter()
        r = simulate_model(m, params, t_end=t_end, seed=1)
        wall = time.perf_counter() - t0
        rate = integrator_rate(m, params, t_end, r.run["dt"], repeats)
        lam = stability(m, 1, params=params).rightmost[0]
        est = getattr(r, "growth_rate_error", float("nan"))
        print(f"{name:>20} {len(r.variables):>2} {len(m.delays):>2} {r.run['dt']:>8.4g} "
              f"{r.run['steps']:>6} {rate:>9.3g} {wall:>6.2f} {r.growth_rate:>12.8f} "
              f"{lam.real:>12.8f} {r.growth_rate - lam.real:>11.2e} {est:>9.1e}")


def bench_swarm_kernel(repeats):
    s0 = np.array([0.3, -0.2, 0.4, 0.1])
    N, a, tau, K, T = 2, 1.3, 2.0, 40, 200.0
    st = np.repeat(s0[:, None], N, axis=1)
    ic = InitialCondition(st, lambda t: np.broadcast_to(st, (len(t), 4, N)).copy(), "random",
                          1.0, {})
    simulate(ic, a=a, tau=tau, N=N, t_end=1.0, K=K, mean_field=True, snapshots=0)  # compile
    best_k = best_m = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = simulate(ic, a=a, tau=tau, N=N, t_end=T, K=K, mean_field=True, snapshots=0)
        best_k = max(best_k, r.parameters["steps"] / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        q = simulate_model(DDEModel.from_toml("examples/models/swarm_meanfield.toml"),
                           {"a": a, "tau": tau}, t_end=T, dt=tau / K, perturbation=0,
                           initial=dict(zip(("z1", "z2", "w1", "w2"), s0)))
        best_m = max(best_m, q.run["steps"] / (time.perf_counter() - t0))
    # the difference at t = 30 (later, round-off grows like e^{0.23 t} along this solution)
    r = simulate(ic, a=a, tau=tau, N=N, t_end=30.0, K=K, mean_field=True, snapshots=0)
    q = simulate_model(DDEModel.from_toml("examples/models/swarm_meanfield.toml"),
                       {"a": a, "tau": tau}, t_end=30.0, dt=tau / K, perturbation=0,
                       initial=dict(zip(("z1", "z2", "w1", "w2"), s0)))
    diff = np.max(np.abs(r.final_configuration - q.x[-1][:, None]))
    print("\nswarm mean-field model, t = 0..200, dt = tau/40 (wall time, setup included)")
    print(f"  numba swarm kernel (N = 2 identical agents): {best_k:9.3g} steps/s")
    print(f"  simulate_model on swarm_meanfield.toml:      {best_m:9.3g} steps/s")
    print(f"  kernel / model-file speed: {best_k / best_m:.0f}x; largest difference of the two "
          f"solutions at t = 30: {diff:.2e}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="two models, one repeat")
    args = ap.parse_args()
    reps = 1 if args.quick else args.repeats
    bench_models(reps, args.quick)
    bench_swarm_kernel(reps)

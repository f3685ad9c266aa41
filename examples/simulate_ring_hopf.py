"""Full-size run of the paper's protocol (Sec. II A): N = 600 agents, t = 20000.

A ring (Eq. 7) with uniform phase/radius perturbations in [-1e-5, 1e-5] is integrated in the exact
form just below and just above the ring's Hopf point at a = 3.243 (tau_H ~ 1.565), and the final
state, growth rate and centre-of-mass peak frequency are printed next to the first-harmonic root.
Each run is written to ``ring_<tau>.npz`` as it finishes (view with ``ddecont plot-sim``).

Run: python examples/simulate_ring_hopf.py [--t-end 20000] [--N 600]
"""

import argparse
import math
import sys

from ddecont.simulate import simulate


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--N", type=int, default=600)
    ap.add_argument("--t-end", type=float, default=20000.0)
    ap.add_argument("--a", type=float, default=3.243)
    ap.add_argument("--taus", type=float, nargs="+", default=[1.50, 1.65])
    args = ap.parse_args()
    for tau in args.taus:
        res = simulate("ring", a=args.a, tau=tau, N=args.N, t_end=args.t_end, seed=0,
                       progress=lambda d, n: print(f"\r tau={tau}: {d}/{n} steps", end="",
                                                   file=sys.stderr))
        print(file=sys.stderr)
        res.save(f"ring_{tau:g}.npz")
        print(f"a={args.a} tau={tau}: final state {res.final_state}, growth rate "
              f"{res.growth_rate:.5g} +/- {res.growth_rate_stderr:.1g}, omega* = "
              f"{res.peak_frequency:.5g} (omega_c = omega* - sqrt(a) = "
              f"{res.peak_frequency - math.sqrt(args.a):.5g}), "
              f"{res.agent_steps_per_second:.3g} agent-steps/s")


if __name__ == "__main__":
    main()

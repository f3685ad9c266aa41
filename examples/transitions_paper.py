"""Transition points of Fig. 1a by the paper's protocol, next to the growth-rate method.

For each coupling ``a`` and each state (ring: blue circles, split ring: blue squares, rotating:
red circles) the delay where the perturbed state stops (ring) or starts (rotating) returning
after ``t = 20000`` is found by bisection with N = 600 agents (:func:`find_transition`,
``method="classify"``), and again from the zero of the measured growth rate (short runs,
``method="growth"``).  Every run is appended to a JSON-lines points file as it finishes
(``--points``, resumable: run again to continue); its classify records are the format of
``ddecont diagram --points FILE``, which marks the transitions on Fig. 1a.  A summary (both
methods, the N >> 1 prediction and the simulated time each method spent) goes to ``--summary``.

Run: python examples/transitions_paper.py [--points transitions.jsonl] [--summary transitions.json] [--a 1 2 3 4] [--fast]
(``--fast``: a = 3.243, ring and rotating, N = 20 in the mean-field form, t = 1500, tol 0.02.)
Then: ddecont diagram --points transitions.jsonl --out diagram
"""

import argparse
import json

from ddecont.simulate.transitions import find_transition


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", default="transitions.jsonl")
    ap.add_argument("--summary", default="transitions.json")
    ap.add_argument("--a", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0])
    ap.add_argument("--states", nargs="+", default=["ring", "ring-split", "rotating"])
    ap.add_argument("--N", type=int, default=600)
    ap.add_argument("--t-end", type=float, default=20000.0)
    ap.add_argument("--tol", type=float, default=2e-3)
    ap.add_argument("--fast", action="store_true", help="tiny run (for tests)")
    args = ap.parse_args(argv)
    if args.fast:
        a_vals, states, N, t_end, tol, mf = [3.243], ["ring", "rotating"], 20, 1500.0, 0.02, True
    else:
        a_vals, states, N, t_end, tol, mf = args.a, args.states, args.N, args.t_end, args.tol, False
    rows = []
    for a in a_vals:
        for state in states:
            row = {"state": state, "a": a}
            for method in ("classify", "growth"):
                r = find_transition(state, a, N=N, t_end=t_end, method=method, mean_field=mf,
                                    tol=tol, out=args.points)
                row[method] = {"tau_transition": r.tau_transition, "bracket": list(r.bracket),
                               "simulated_time": r.simulated_time, "runs": len(r.runs),
                               "converged": r.converged}
                row["tau_predicted"] = r.tau_predicted
                row["prediction_basis"] = r.prediction_basis
            pred = row["tau_predicted"]
            for method in ("classify", "growth"):
                row[method]["difference"] = (None if pred is None
                                             else row[method]["tau_transition"] - pred)
            rows.append(row)
            c, g = row["classify"], row["growth"]
            print(f"{state:10s} a={a:<6g} classify {c['tau_transition']:.5f} "
                  f"(t_sim {c['simulated_time']:.3g})  growth {g['tau_transition']:.5f} "
                  f"(t_sim {g['simulated_time']:.3g})  predicted "
                  f"{'none' if pred is None else f'{pred:.5f}'}")
    with open(args.summary, "w", encoding="utf-8") as fh:
        json.dump({"N": N, "t_end": t_end, "tol": tol, "form": "mean-field" if mf else "exact",
                   "transitions": rows}, fh, indent=2)
    print(f"wrote {args.points} (ddecont diagram --points {args.points}) and {args.summary}")


if __name__ == "__main__":
    main()

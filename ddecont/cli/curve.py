"""``ddecont curve KIND``: one of the swarm's bifurcation curves in the ``(a, tau)`` plane.

Text summary by default, exactly one JSON object with ``--json``; ``--out FILE``
writes the JSON atomically (temporary file, then rename).  Progress on stderr.
"""

from __future__ import annotations

import json
import sys

from ._common import (MODEL_FLAGS, SWARM_FLAGS, add_swarm_params, check_out, refuse_flags,
                      swarm_params, to_jsonable)

KINDS = ("ring-hopf", "rotating-saddle-node", "rotating-double-hopf", "rotating-hopf",
         "rotating-boundary")


def register(sub) -> None:
    p = sub.add_parser("curve", help="a bifurcation curve of the swarm in the (a, tau) plane",
                       description="Continue a bifurcation curve of the swarm (ring Hopf, rotating "
                                   "saddle-node / double-Hopf / Hopf, or the rotating state's "
                                   "composite stability line) over a range of a.")
    p.add_argument("kind", help=f"one of {', '.join(KINDS)}; with --model FILE: hopf or fold")
    p.add_argument("--a-min", help="smallest coupling a (required for the swarm)")
    p.add_argument("--a-max", help="largest coupling a (required for the swarm)")
    p.add_argument("--tau-max", default=None, help="largest delay (default 6 m/alpha)")
    p.add_argument("--branch", type=int, default=None, help="rotating-state branch n (default 0)")
    add_swarm_params(p, a_tau=False)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", help="write the JSON to this file (atomically)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    from .model_commands import add_model_options

    add_model_options(p, ("--model", "--set", "--free", "--range", "--p2-max", "--p2-min", "--n",
                          "--envelope", "--plot", "--resume", "--isola-grid"))
    p.set_defaults(func=run)


def _write_atomic(path: str, text: str) -> None:
    from .._io import atomic_write_text

    atomic_write_text(path, text)


def _summary(c) -> str:
    lines = [repr(c), f"params: {c.params}", f"status: {c.status}" + (f" ({c.message})" if c.message else "")]
    for k, b in enumerate(c.branches):
        if b:
            lines.append(f"branch {k}: {len(b)} points, a in [{min(p['a'] for p in b):.6g}, "
                         f"{max(p['a'] for p in b):.6g}], tau in [{min(p['tau'] for p in b):.6g}, "
                         f"{max(p['tau'] for p in b):.6g}]")
    for s in c.special_points:
        extra = {k: v for k, v in s.items() if k not in ("type", "a", "tau")}
        lines.append(f"  {s['type']:15s} a = {s['a']:.10g}  tau = {s['tau']:.10g}  {to_jsonable(extra)}")
    for s in c.segments:
        lines.append(f"  segment branch {s['branch']} points {s['start']}..{s['stop']}: unstable "
                     f"below {s['unstable_below']}, above {s['unstable_above']}"
                     + (f", {s['type']}" if "type" in s else "")
                     + (", stability boundary" if s.get("stability_boundary") else ""))
    if c.info.get("explanation"):
        lines.append(c.info["explanation"])
    return "\n".join(lines)


def run(args) -> int:
    if getattr(args, "model", None):
        from .model_commands import run_curve_model

        refuse_flags(args, SWARM_FLAGS, model=True)
        return run_curve_model(args)
    refuse_flags(args, MODEL_FLAGS + ("resume", "isola_grid"), model=False)
    check_out(args)
    from ..models.swarm.curves import swarm_curve

    for name in ("a_min", "a_max"):
        if getattr(args, name) is None:
            raise ValueError(f"parameter '{name}' is required (--{name.replace('_', '-')})")
    if args.kind not in KINDS:
        raise ValueError(f"parameter 'kind' must be one of {', '.join(KINDS)}, got {args.kind!r}")
    prog = None if args.quiet else (lambda msg: print(f"ddecont curve: {msg}", file=sys.stderr))
    c = swarm_curve(args.kind, args.a_min, args.a_max, tau_max=args.tau_max,
                    branch=0 if args.branch is None else args.branch,
                    progress=prog, **swarm_params(args, a_tau=False))
    if args.out:
        _write_atomic(args.out, json.dumps(c.to_dict()))
        if prog:
            prog(f"wrote {args.out}")
    if args.json:
        json.dump(c.to_dict(), sys.stdout)
        sys.stdout.write("\n")
    else:
        print(_summary(c))
    return 0

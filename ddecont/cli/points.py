"""``ddecont points``: codimension-two and turning points of the swarm's curves, verified in mpmath.

Text summary by default; ``--json`` prints exactly one JSON object
``{"points": [...], "params": {...}, "digits": D, "info": {...}}``.  Exit code 0
also when a point could not be verified (it carries ``verified: false`` and
its reasons); bad input exits 2.
"""

from __future__ import annotations

import sys

from ._common import MODEL_FLAGS, SWARM_FLAGS, add_swarm_params, emit_json, refuse_flags, swarm_params


def register(sub) -> None:
    from ..models.swarm.defaults import DEFAULT_RANGE

    p = sub.add_parser("points", help="codimension-two and turning points, refined in mpmath",
                       description="Every codimension-two point (zero-Hopf, double-Hopf, type "
                                   "changes) and every curve turning point of the swarm's "
                                   "diagram in the region, refined with mpmath to D significant "
                                   "digits and verified (residual, roots on the imaginary axis "
                                   "with multiplicities, unstable counts on each side).")
    add_swarm_params(p, a_tau=False)
    p.add_argument("--a-min", default=None,
                   help=f"smallest coupling a (default {DEFAULT_RANGE['a_min']:g})")
    p.add_argument("--a-max", default=None,
                   help=f"largest coupling a (default {DEFAULT_RANGE['a_max']:g})")
    p.add_argument("--tau-max", default=None,
                   help=f"largest delay (default {DEFAULT_RANGE['tau_max']:g})")
    p.add_argument("--branch", default=None, help="rotating-state branch n (default 0)")
    p.add_argument("--digits", default="30", help="significant digits D (15..500; with --model 15..1000; default 30)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--kind", choices=["hopf", "fold"], default=None,
                   help="with --model: the locus whose special points are refined (default hopf)")
    from .model_commands import add_model_options

    add_model_options(p, ("--model", "--set", "--free", "--range", "--p2-max", "--p2-min", "--n"))
    p.set_defaults(func=run)


def _int(name, text):
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"parameter {name!r} must be an integer, got {text!r}") from None


def _summary(res) -> str:
    lines = [repr(res), f"params: {res.params}"]
    for p in res.points:
        extra = ""
        if "Omega" in p:
            extra = f"  Omega = {p['Omega']}"
        if "omegas" in p:
            extra = f"  omegas = {', '.join(p['omegas'])}"
        elif "omega" in p:
            extra = f"  omega = {p['omega']}"
        where = "" if p.get("on_envelope", True) else " (a crossing above the ring's boundary)"
        lines.append(f"{p['type']} on {', '.join(p['curves'])}{where} "
                     f"({'verified' if p['verified'] else 'NOT verified: ' + '; '.join(p['reasons'])})")
        lines += [f"  a = {p['a']}", f"  tau = {p['tau']}"] + ([extra] if extra else [])
        lines.append(f"  residual = {p['residual']:.2e}")
        roots = ", ".join(f"{float(r['re']):.2g}{float(r['im']):+.15g}i"
                          f" (x{r['multiplicity']}{', neutral' if r['neutral'] else ''})"
                          for r in p["axis_roots"])
        lines.append(f"  on the axis: {roots}")
        lines.append("  unstable: " + "; ".join(
            f"{','.join(f'{k}{v}' for k, v in s['side'].items())}: {s['unstable']}"
            for s in p["unstable_sides"]))
    return "\n".join(lines)


def run(args) -> int:
    if getattr(args, "model", None):
        from .model_commands import run_points_model

        refuse_flags(args, SWARM_FLAGS, model=True)
        args.digits = _int("digits", args.digits)
        args.kind = args.kind or "hopf"
        return run_points_model(args)
    refuse_flags(args, MODEL_FLAGS + ("kind",), model=False)
    from ..models.swarm.defaults import DEFAULT_RANGE

    for k in ("a_min", "a_max", "tau_max"):
        if getattr(args, k) is None:
            setattr(args, k, str(DEFAULT_RANGE[k]))
    from ..models.swarm.special_points import special_points

    prog = None if args.quiet else (lambda msg: print(f"ddecont points: {msg}", file=sys.stderr))
    res = special_points(a_min=args.a_min, a_max=args.a_max, tau_max=args.tau_max,
                         digits=_int("digits", args.digits), branch=_int("branch", args.branch or "0"),
                         progress=prog, **swarm_params(args, a_tau=False))
    if args.json:
        emit_json(res.to_dict())
    else:
        print(_summary(res))
    return 0

"""``ddecont model orbits FILE --free P --range P LO HI``: periodic orbits from a Hopf point."""

from __future__ import annotations

from ._common import emit_json

__all__ = ["add_orbits_parser", "run_orbits_model"]


def add_orbits_parser(msub, add_model_options) -> None:
    """Add the ``orbits`` action to the ``model`` subcommand."""
    o = msub.add_parser("orbits", help="periodic orbits from a Hopf point, with Floquet "
                        "multipliers and their bifurcations")
    o.add_argument("model", metavar="FILE")
    o.add_argument("--free", required=True, metavar="P", help="free parameter")
    o.add_argument("--range", required=True, nargs=3, metavar=("P", "LO", "HI"),
                   help="range of P")
    o.add_argument("--from-hopf", type=int, default=1, metavar="K",
                   help="start at the K-th Hopf point in the range (default 1)")
    o.add_argument("--from-simulation", type=float, default=None, metavar="V",
                   help="start instead from a simulation at P = V (continued both ways)")
    o.add_argument("--switch-pd", action="store_true",
                   help="also continue the doubled-period branch at each period doubling "
                   "(JSON key 'doubled')")
    o.add_argument("--intervals", type=int, default=40, metavar="L",
                   help="collocation intervals (default 40)")
    o.add_argument("--degree", type=int, default=4, metavar="D",
                   help="collocation degree (default 4)")
    o.add_argument("--max-steps", type=int, default=200, help="step budget (default 200)")
    o.add_argument("--plot", metavar="FILE", help="write the bifurcation diagram (png/svg/pdf)")
    add_model_options(o, ("--set", "--json"))
    o.set_defaults(func=run_orbits_model)


def run_orbits_model(args) -> int:
    """Continue the orbit branch; JSON with ``points``, ``special_points``, ``status``."""
    from ..models.file import DDEModel
    from ..models.orbits import model_orbits
    from .model_commands import model_params
    name, lo, hi = args.range
    if name != args.free:
        raise ValueError(f"--range names {name!r} but the free parameter is {args.free!r}")
    try:
        lo, hi = float(lo), float(hi)
    except ValueError:
        raise ValueError(f"--range: LO and HI must be numbers, got {lo!r} {hi!r}") from None
    if args.intervals < 2 or args.degree < 1:
        raise ValueError("--intervals must be >= 2 and --degree >= 1")
    if args.plot:
        from .._io import check_figure_path
        check_figure_path(args.plot)              # before the run, not after it
    model = DDEModel.from_toml(args.model)
    br = model_orbits(model, args.free, lo, hi, from_hopf=args.from_hopf, fixed=model_params(args),
                      L=args.intervals, d=args.degree, max_steps=args.max_steps,
                      from_simulation=args.from_simulation, switch_period_doubling=args.switch_pd)
    out = br.to_dict()
    out["hopf_points"] = br.hopf_points
    out["equilibrium"] = br.equilibrium
    if args.switch_pd:
        out["doubled"] = [b.to_dict() for b in getattr(br, "doubled", [])]
    if args.plot:
        from ..plotting.models import save_plot
        from ..plotting.orbits import plot_orbit_branch
        from ..plotting.style import figure
        fig, ax = figure()
        plot_orbit_branch(br, ax=ax)
        save_plot(fig, args.plot)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        print(f"{br!r}: {br.message}")
        for p in out["points"]:
            amp = " ".join(f"{k}={v:.6g}" for k, v in p["amplitude"].items())
            print(f"  {args.free}={p[args.free]:.10g} period={p['period']:.10g} "
                  f"stable={p['stable']} amplitude: {amp}")
        for s in out["special_points"]:
            print(f"  {s['kind']} at {args.free}={s[args.free]:.10g}")
    return 0

"""``ddecont stability``: linear stability of the swarm's ring or rotating state, or a stability map.

Point: ``ddecont stability --state ring|rotating --a A --tau T [--m M] [--alpha AL]
[--beta B] [--branch K] [--json] [--out FILE]``.

Map: ``ddecont stability --state ... --grid A0 A1 NA T0 T1 NT [--json] [--out FILE]``
counts on the ``NA x NT`` grid ``linspace(A0, A1, NA) x linspace(T0, T1, NT)``
(progress bar on stderr for grids of 400 points or more).  ``--out FILE``
writes the JSON to ``FILE``; if ``FILE`` ends in ``.png`` it writes the map
plot there and the JSON next to it (``FILE`` with suffix ``.json``).
Uncertified map points are reported (status ``failed``, count ``null``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from ._common import (MODEL_FLAGS, SWARM_FLAGS, add_swarm_params, check_out, emit_json,
                      refuse_flags, swarm_params)

#: Grids with at least this many points show a progress bar.
PROGRESS_MIN_POINTS = 400


#: Largest map (NA * NT points): each point is a certified root count (milliseconds to a second),
#: so 10**6 points is already hours to days of work; refused before any array is allocated.
MAX_MAP_POINTS = 10**6


def _check_grid_size(na, nt) -> None:
    try:
        size = int(float(na)) * int(float(nt))
    except (ValueError, OverflowError):
        return  # grid_axis names the bad value
    if size > MAX_MAP_POINTS:
        raise ValueError(f"--grid: NA x NT = {size:.3g} points is over the limit of "
                         f"{MAX_MAP_POINTS:.0e} (each point is a certified count)")


def register(sub) -> None:
    p = sub.add_parser("stability", help="linear stability of the ring / rotating state, or a map",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("--state", help="ring or rotating (the swarm); or give --model FILE")
    add_swarm_params(p)
    p.add_argument("--branch", default=None,
                   help="rotating state: Omega*tau in (2 pi K, 2 pi (K+1)); default 0 (primary)")
    p.add_argument("--grid", nargs=6, metavar=("A0", "A1", "NA", "T0", "T1", "NT"),
                   help="stability map over a in [A0, A1] (NA values) x tau in [T0, T1] (NT values)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="FILE", help="write the JSON (or, for *.png, the map plot + JSON)")
    from .model_commands import add_model_options

    add_model_options(p, ("--model", "--set", "--json", "--n-roots"))
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar on stderr (maps of 400 points or more), no "
                        "progress lines of a large model's symbolic derivation and, with "
                        "--model --out, no 'wrote FILE' line; warnings still print")
    p.set_defaults(func=run)


def _write(out: str, result) -> None:
    """Write the JSON (and for ``*.png`` the plot) through the one atomic writer."""
    from .._io import atomic_write_text, check_output_path, save_figure

    path = Path(out)
    if path.suffix.lower() == ".png":
        check_output_path(path)
        check_output_path(path.with_suffix(".json"))  # both checked before either is written
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.5))
        try:
            result.plot(ax=ax)
            save_figure(fig, path, dpi=120, bbox_inches="tight")
        finally:
            plt.close(fig)
        path = path.with_suffix(".json")
    atomic_write_text(path, result.to_json() + "\n")


def run(args) -> int:
    if getattr(args, "model", None):
        from .model_commands import run_stability_model

        refuse_flags(args, SWARM_FLAGS, model=True)
        return run_stability_model(args)
    refuse_flags(args, MODEL_FLAGS, model=False)
    if args.state is None:
        raise ValueError("parameter 'state' is required (--state ring|rotating), or give --model FILE")
    from ..models.swarm.stability import grid_axis, stability, stability_map

    check_out(args)
    branch = "0" if args.branch is None else args.branch
    if args.grid is None:
        p = swarm_params(args)
        res = stability(args.state, branch=branch, **p)
        if args.out:
            _write(args.out, res)
        if args.json:
            emit_json(res.to_dict())
        else:
            print(("STABLE: " if res.stable else "NOT STABLE: ") + res.reason)
        return 0
    if args.a is not None or args.tau is not None:
        raise ValueError("parameters 'a'/'tau' are set by --grid; do not also give --a/--tau")
    a0, a1, na, t0, t1, nt = args.grid
    swarm_params(args, a_tau=False)  # magnitude bounds of the grid before grid_axis
    _check_grid_size(na, nt)
    a_vals, t_vals = grid_axis("a", a0, a1, na, "NA"), grid_axis("tau", t0, t1, nt, "NT")
    p = swarm_params(args, a_tau=False)
    check_out(args)
    res = stability_map(args.state, a_vals, t_vals, branch=branch, on_failure="mark",
                        progress=(a_vals.size * t_vals.size >= PROGRESS_MIN_POINTS
                                  and not args.quiet), **p)
    failed = int((res.status == "failed").sum())
    if failed:
        print(f"ddecont stability: warning: {failed} point(s) not certified (status 'failed')",
              file=sys.stderr)
    if args.out:
        _write(args.out, res)
    if args.json:
        emit_json(res.to_dict())
    else:
        summ = ", ".join(f"{k} {v}" for k, v in sorted(res.summary().items()))
        print(f"{res.state} state, {a_vals.size} x {t_vals.size} grid, a in [{a_vals[0]:g}, "
              f"{a_vals[-1]:g}], tau in [{t_vals[0]:g}, {t_vals[-1]:g}]: {summ}")
    return 0

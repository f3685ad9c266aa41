"""``ddecont model stability|equilibria|curve|points|derive FILE``: analysis of a TOML model.

The handlers are also what ``ddecont stability --model FILE`` and
``ddecont curve hopf|fold --model FILE`` dispatch to: they read ``args.model``
(the file), ``args.set`` (``p=v`` strings), ``args.json`` and, for curves,
``args.kind``, ``args.free``, ``args.range``, ``args.p2_max``, ``args.p2_min``,
``args.n``.  :func:`add_model_options` adds the options a parser lacks.
"""

from __future__ import annotations

import math
import sys

from ._common import emit_json

__all__ = ["register", "add_model_options", "number_flag", "run_stability_model",
           "run_curve_model", "run_points_model", "run_derive_model", "run_equilibria_model"]

#: Largest ``--n``: every grid point runs a scan in P2 with certified root counts (about 0.1 s
#: or more each), so 10**4 points is already hours of work.
MAX_GRID = 10_000

# numbers are kept as typed by argparse and converted by number_flag, so that a bad one is
# refused with one line naming the flag (argparse's own error prints the usage too)
_OPTIONS = {
    "--model": dict(metavar="FILE", help="TOML model file (see ddecont.models.file)"),
    "--set": dict(action="append", default=[], metavar="P=V",
                  help="set a model parameter (repeatable)"),
    "--json": dict(action="store_true", help="print one JSON object"),
    "--free": dict(nargs=2, metavar=("P1", "P2"), help="free parameters: the locus is P2(P1)"),
    "--range": dict(nargs=3, action="append", metavar=("P", "LO", "HI"),
                    help="range of a free parameter (give P1's; P2's too, in either order)"),
    "--p2-max": dict(default=None, help="upper end of the P2 scan (default 10)"),
    "--p2-min": dict(default=None, help="lower end of the P2 scan (default 0)"),
    "--n": dict(default=None, help="grid points in P1 (default 25)"),
    "--digits": dict(default=30, help="digits of the refined points (default 30)"),
    "--n-roots": dict(default=None, metavar="K",
                      help="model stability: report the K rightmost roots (default 2, at most 500)"),
    "--envelope": dict(action="store_true",
                       help="print only the stability-deciding view (lowest P2 per P1)"),
    "--plot": dict(metavar="FILE", help="draw the result (png, svg or pdf)"),
    "--isola-grid": dict(default=None, metavar="N",
                         help="grid points per parameter of the check for closed curves that "
                              "no scan line meets (default 17; 0: no check; a loop holding no "
                              "grid point can be missed)"),
    # the actions with progress (curve, points, equilibria) add their own --quiet
    "--quiet": dict(action="store_true",
                    help="no progress on stderr: this action prints none of its own, but "
                         "the symbolic derivation of a model of 5 or more variables does "
                         "(warnings still go to stderr)"),
    "--resume": dict(metavar="FILE", default=None,
                     help="JSON-lines file: each finished curve is appended as it is done; "
                          "rerunning the same request with the same FILE reuses them"),
}
#: Largest ``--isola-grid``: N**2 certified counts (about 1 ms each), so 10**6 at most.
MAX_ISOLA_GRID = 1000
#: Most roots ``--n-roots`` may ask for (each is a Newton polish; the discretisation grows with K).
MAX_N_ROOTS = 500


def add_model_options(parser, names=("--model", "--set", "--json")) -> None:
    """Add the model-file options in ``names`` that ``parser`` does not have yet."""
    have = set(getattr(parser, "_option_string_actions", {}))
    for n in names:
        if n not in have:
            parser.add_argument(n, **_OPTIONS[n])


def number_flag(flag: str, value, kind=float):
    """``value`` of ``flag`` (text as typed, a number, or ``None``: kept) as ``kind``
    (``int`` or ``float``), with a one-line message naming the flag."""
    if value is None or (isinstance(value, kind) and not isinstance(value, bool)):
        return value
    try:
        return kind(value)
    except (TypeError, ValueError):
        what = "an integer" if kind is int else "a number"
        raise ValueError(f"{flag} expects {what}, got {value!r}") from None


def load_model(args):
    from ..models.file import DDEModel
    return DDEModel.from_toml(args.model)


def parse_assignment(part: str, flag: str, usage: str, item: str) -> tuple[str, float]:
    """``NAME=NUMBER`` of a ``--set`` or ``--guess`` item, with messages naming the flag."""
    if "=" not in part:
        raise ValueError(f"{flag} expects {usage}, got {item!r}")
    k, v = part.split("=", 1)
    try:
        return k.strip(), float(v)
    except ValueError:
        raise ValueError(f"{flag} {k.strip()}: {v!r} is not a number") from None


def model_params(args) -> dict:
    """``--set`` values; a non-finite one is refused here, before the model is derived."""
    out = dict(parse_assignment(item, "--set", "P=V", item) for item in args.set or [])
    for k, v in out.items():
        if not math.isfinite(v):
            raise ValueError(f"parameter {k!r} must be finite, got {v!r}")
    return out


def _write_out(args, obj) -> None:
    """``--out FILE`` (where offered): the JSON object, through the one atomic writer."""
    out = getattr(args, "out", None)
    if out:
        from .._io import atomic_write_json

        atomic_write_json(out, obj)
        if not getattr(args, "quiet", False):
            print(f"ddecont: wrote {out}", file=sys.stderr)


def _check_out(args) -> None:
    out = getattr(args, "out", None)
    if out:
        from .._io import check_output_path

        if out.lower().endswith(".png"):
            raise ValueError("with --model, --out writes the JSON result; give a .json file name")
        check_output_path(out)


def run_stability_model(args) -> int:
    """Stability of the model's equilibrium at the parameters (``stable``, ``unstable``,
    ``rightmost``)."""
    from ..models.stability import stability
    _check_out(args)
    k = number_flag("--n-roots", getattr(args, "n_roots", None), int)
    k = 2 if k is None else k
    if not 1 <= k <= MAX_N_ROOTS:
        raise ValueError(f"parameter 'n-roots' must be an integer in 1..{MAX_N_ROOTS}, got {k}")
    res = stability(load_model(args), k, params=model_params(args))
    _write_out(args, res.to_dict())
    if args.json:
        emit_json(res.to_dict())
    else:
        print(f"{'stable' if res.stable else 'unstable'}: {res.unstable} unstable root(s); "
              f"rightmost {', '.join(f'{z:.8g}' for z in res.rightmost)}")
        if res.note and res.status != "partial":
            print(res.note)
    if res.status == "partial":  # a partial result: exit 1, as diagram (docs/limits.rst)
        print(f"ddecont model stability: warning: {res.note}", file=sys.stderr)
        return 1
    return 0


def _ranges(args, p1, p2):
    """``{p1: (lo, hi), p2: (lo, hi)}`` from one or two ``--range`` (either order) and
    ``--p2-min``/``--p2-max`` (default 0 and 10 for P2)."""
    items = args.range or []
    if items and isinstance(items[0], str):  # a single --range from an older parser
        items = [items]
    out = {}
    for name, lo, hi in items:
        if name not in (p1, p2):
            raise ValueError(f"--range names {name!r}, which is not a free parameter "
                             f"({p1!r}, {p2!r})")
        if name in out:
            raise ValueError(f"--range {name} is given twice")
        try:
            out[name] = (float(lo), float(hi))
        except ValueError:
            raise ValueError(f"--range: LO and HI must be numbers, got {lo!r} {hi!r}") from None
    if p1 not in out:
        raise ValueError(f"--range {p1} LO HI is required (the first free parameter)")
    p2_min, p2_max = number_flag("--p2-min", args.p2_min), number_flag("--p2-max", args.p2_max)
    if p2 in out and (p2_min is not None or p2_max is not None):
        raise ValueError(f"give the range of {p2!r} by --range or by --p2-min/--p2-max, "
                         "not both")
    if p2 not in out:
        out[p2] = (0.0 if p2_min is None else p2_min, 10.0 if p2_max is None else p2_max)
    return out


def _curve(args):
    n = number_flag("--n", args.n, int)
    if n is not None and not 2 <= n <= MAX_GRID:
        raise ValueError(f"parameter 'n' (--n, grid points in P1) must be from 2 to {MAX_GRID}, "
                         f"got {n}")
    if not args.free:  # arguments first: a usage error costs no model loading
        raise ValueError("--free P1 P2 is required")
    p1, p2 = args.free
    if p1 == p2:
        raise ValueError("--free: the two free parameters must differ")
    r = _ranges(args, p1, p2)
    from ..models.analysis import stability_locus
    model = load_model(args)
    curve = stability_locus(model, args.kind, p1, p2, r[p1], r[p2],
                            n=25 if n is None else n, fixed=model_params(args),
                            progress=_progress(args, "curve"), **_resume(args),
                            **_isolas(args))
    return model, curve


def _isolas(args) -> dict:
    """``isolas``/``n_grid`` keywords from ``--isola-grid N`` (0: no isola check)."""
    n = number_flag("--isola-grid", getattr(args, "isola_grid", None), int)
    if n is None:
        return {}
    if n == 0:
        return {"isolas": False}
    if not 2 <= n <= MAX_ISOLA_GRID:
        raise ValueError(f"parameter 'isola-grid' must be 0 or from 2 to {MAX_ISOLA_GRID}, "
                         f"got {n}")
    return {"n_grid": n}


def _resume(args) -> dict:
    """``resume``/``model_hash`` keywords from ``--resume FILE`` (the model file's SHA-256)."""
    path = getattr(args, "resume", None)
    if not path:
        return {}
    from ..resume import file_sha256
    return {"resume": path, "model_hash": file_sha256(args.model)}


def _progress(args, name):
    import sys
    if getattr(args, "quiet", False):
        return None
    return lambda msg: print(f"ddecont {name}: {msg}", file=sys.stderr)


def run_curve_model(args) -> int:
    """Every Hopf or fold curve in the box (``curves``, ``special_points``) and the
    stability-deciding view (``points``: the lowest P2 per P1; alone with ``--envelope``)."""
    _check_out(args)
    if getattr(args, "plot", None):
        from .._io import check_figure_path
        check_figure_path(args.plot)              # before the run, not after it
    _, curve = _curve(args)
    out = curve.to_dict()
    if getattr(args, "envelope", False):
        out = {k: out[k] for k in ("kind", "free", "fixed", "points", "special_points",
                                   "p1_without_crossing")}
    if getattr(args, "plot", None):
        from ..plotting.models import curves_figure, save_plot
        save_plot(curves_figure(curve.curves), args.plot)
    _write_out(args, out)
    if args.json:
        emit_json(out)
    else:
        print(repr(curve))
        for p in curve.points:
            print("  " + "  ".join(f"{k}={v:.10g}" for k, v in p.items()))
    return 0


def run_points_model(args) -> int:
    """Codimension-two points on the locus, refined in mpmath to ``--digits``."""
    digits = number_flag("--digits", args.digits, int)
    if not 15 <= digits <= 1000:                  # refused before the curves are computed
        raise ValueError(f"--digits must be an integer in [15, 1000], got {digits}")
    model, curve = _curve(args)
    from ..models.points import refine_points
    exact = dict(item.split("=", 1) for item in args.set or [])  # --set as typed: full precision
    pts = refine_points(model, curve, digits, {k.strip(): v for k, v in exact.items()})
    if args.json:
        emit_json({"kind": curve.kind, "free": [curve.p1, curve.p2], "fixed": curve.fixed,
                   "digits": digits, "points": pts})
    else:
        for p in pts:
            print("  ".join(f"{k}={v}" for k, v in p.items()))
    return 0


def _guesses(args) -> list:
    return [dict(parse_assignment(part, "--guess", "X=V[,Y=W...]", item) for part in item.split(","))
            for item in args.guess or []]


def _free_range(args):
    name, lo, hi = args.range
    if name != args.free:
        raise ValueError(f"--range names {name!r} but the free parameter is {args.free!r}")
    try:
        return float(lo), float(hi)
    except ValueError:
        raise ValueError(f"--range: LO and HI must be numbers, got {lo!r} {hi!r}") from None


def run_equilibria_model(args) -> int:
    """Branches of equilibria in one parameter, with stability and fold/Hopf points."""
    import sys

    from ..models.equilibria import equilibria
    if args.plot:
        from .._io import check_figure_path
        check_figure_path(args.plot)              # before the run, not after it
    model = load_model(args)
    prog = None if args.quiet else (
        lambda msg: print(f"ddecont model equilibria: {msg}", file=sys.stderr))
    res = equilibria(model, args.free, _free_range(args), guesses=_guesses(args),
                     params=model_params(args), progress=prog, **_resume(args))
    if args.plot:
        from ..plotting.models import equilibria_figure, save_plot
        save_plot(equilibria_figure(res), args.plot)
        if prog:
            prog(f"wrote {args.plot}")
    if args.json:
        emit_json(res.to_dict())
    else:
        print(repr(res))
        print(f"status: {res.status.value} ({res.message})")
        for s in res.special_points:
            r = s.to_record()
            print("  " + "  ".join(f"{k}={v:.10g}" if isinstance(v, float) else f"{k}={v}"
                                   for k, v in r.items()))
    return 0


def run_derive_model(args) -> int:
    """Characteristic matrix and determinant of the model's equilibrium."""
    d = load_model(args).derive()
    if args.json:
        emit_json(d.to_dict())
    else:
        out = d.to_dict()
        print(f"equilibrium ({out['equilibrium_kind']}, {out['equilibrium_source']}): "
              f"{out['equilibrium']}")
        print(f"Delta(lam) = {out['characteristic_matrix']}")
        print(f"det Delta(lam) = {out['determinant_factored']}")
    return 0


def register(sub) -> None:
    """``ddecont model stability|curve|points|derive FILE``."""
    p = sub.add_parser("model", help="analyse a DDE model from a TOML file",
                       description=__doc__.splitlines()[0])
    msub = p.add_subparsers(dest="model_command", metavar="ACTION")
    s = msub.add_parser("stability", help="stability of the equilibrium")
    s.add_argument("model", metavar="FILE")
    add_model_options(s, ("--set", "--json", "--n-roots"))
    s.set_defaults(func=run_stability_model)
    for action, fn in (("curve", run_curve_model), ("points", run_points_model)):
        c = msub.add_parser(action, help="every Hopf/fold curve in the box" if action == "curve"
                            else "codimension-two points refined with mpmath")
        c.add_argument("kind", choices=["hopf", "fold"])
        c.add_argument("model", metavar="FILE")
        add_model_options(c, ("--free", "--range", "--p2-max", "--p2-min", "--n", "--set",
                              "--json") + (("--digits",) if action == "points" else
                                           ("--envelope", "--plot", "--resume",
                                            "--isola-grid")))
        c.add_argument("--quiet", action="store_true", help="no progress on stderr")
        c.set_defaults(func=fn)
    e = msub.add_parser("equilibria", help="branches of equilibria in one parameter",
                        description="Continue every branch of equilibria in P over [LO, HI] "
                                    "by pseudo-arclength (through folds), from every "
                                    "equilibrium found at LO; certified unstable counts along "
                                    "the branches; fold and Hopf points located by Newton.")
    e.add_argument("model", metavar="FILE")
    e.add_argument("--free", required=True, metavar="P", help="the continued parameter")
    e.add_argument("--range", required=True, nargs=3, metavar=("P", "LO", "HI"),
                   help="range of P")
    e.add_argument("--guess", action="append", default=[], metavar="X=V[,Y=W]",
                   help="an extra starting guess at LO (repeatable)")
    e.add_argument("--plot", metavar="FILE", help="draw the branches (png, svg or pdf)")
    e.add_argument("--quiet", action="store_true", help="no progress on stderr")
    e.add_argument("--resume", metavar="FILE", default=None,
                   help="JSON-lines file: each finished branch is appended as it is done; "
                        "rerunning the same request with the same FILE reuses them")
    add_model_options(e, ("--set", "--json"))
    e.set_defaults(func=run_equilibria_model)
    from .model_orbits import add_orbits_parser
    add_orbits_parser(msub, add_model_options)
    dv = msub.add_parser("derive", help="characteristic matrix and determinant")
    dv.add_argument("model", metavar="FILE")
    add_model_options(dv, ("--json",))
    dv.set_defaults(func=run_derive_model)
    from .normal_form import register_normal_form
    register_normal_form(msub)
    for action in msub.choices.values():   # one flag set: every action takes --quiet
        add_model_options(action, ("--quiet",))
    # no default func: `ddecont model` alone prints usage and one error line (cli.main)

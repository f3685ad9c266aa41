"""``ddecont model normal-form FILE --free P --omega W``: criticality of a Hopf point.

From a guess (``P`` from ``--set`` or the file's default, frequency ``--omega``) the
Hopf point ``det Delta(i omega) = 0`` is solved for ``(omega, P)`` in mpmath, then the
first Lyapunov coefficient is computed (:func:`ddecont.models.normal_form.first_lyapunov`;
conventions ``|q| = 1``, ``p Delta'(i omega) q = 1``, ``l1 = Re(c1) / omega``).
"""

from __future__ import annotations

import math

from ._common import emit_json

__all__ = ["register_normal_form", "run_normal_form_model", "MAX_DIGITS"]

#: Largest ``--digits`` (as ``model points``): 1000 digits take about 2 s on Hutchinson.
MAX_DIGITS = 1000


def _check_flags(args) -> None:
    """``--omega``, ``--digits`` and ``--dmu`` converted (as typed) and checked before the
    model is read."""
    from .._validation import PARAMETER_MAGNITUDE
    from .model_commands import number_flag
    args.omega = number_flag("--omega", args.omega)
    args.digits = number_flag("--digits", args.digits, int)
    args.dmu = number_flag("--dmu", args.dmu)
    w, top = args.omega, PARAMETER_MAGNITUDE
    if not (math.isfinite(w) and w > 0):
        raise ValueError(f"--omega must be a finite positive number, got {w}")
    if not 1 / top <= w <= top:
        raise ValueError(f"--omega {w:g} is outside the supported range [{1 / top:g}, {top:g}]")
    if not 15 <= args.digits <= MAX_DIGITS:
        raise ValueError(f"--digits must be an integer in [15, {MAX_DIGITS}], got {args.digits}")
    d = args.dmu
    if d is not None and not (math.isfinite(d) and (d == 0 or 1 / top <= abs(d) <= top)):
        raise ValueError(f"--dmu must be 0 or a finite number of magnitude in [{1 / top:g}, "
                         f"{top:g}], got {d}")


def run_normal_form_model(args) -> int:
    """Hopf point refined in ``(omega, P)``, ``l1``, ``criticality``, ``c1``, ``lam'(P)``."""
    import mpmath

    from ..bifurcation.normal_form import NormalFormError
    from ..models.normal_form import first_lyapunov, orbit_estimate, refine_hopf
    from .model_commands import load_model, model_params
    _check_flags(args)
    model = load_model(args)
    if args.free not in model.parameters:
        raise ValueError(f"--free: {args.free!r} is not a parameter of the model "
                         f"{list(model.parameters)}")
    digits = args.digits
    model_params(args)                            # validated: names of numbers, finite values
    # the numbers enter the mpmath work as the decimals they spell, as in ``points --model``
    # (mp_refine.decimal_values): the file's as repr(float), --set's as typed
    start = {k: repr(float(v)) for k, v in model.defaults.items()}
    start.update((k.strip(), v.strip()) for k, v in (i.split("=", 1) for i in args.set or []))
    try:
        params, omega = refine_hopf(model, start, args.omega, args.free, dps=digits)
    except NormalFormError as exc:
        raise NormalFormError(f"{exc} (--omega W, --set {args.free}=V)") from None
    nf = first_lyapunov(model, params, omega, dps=digits, parameter=args.free)
    nf_float = first_lyapunov(model, {k: float(v) for k, v in params.items()}, float(omega),
                              parameter=args.free)
    out = nf_float.to_dict()
    with mpmath.workdps(digits + 5):
        out["hopf"] = {args.free: float(params[args.free]), "omega": float(omega),
                       "mp": {args.free: mpmath.nstr(params[args.free], digits),
                              "omega": mpmath.nstr(omega, digits)}}
        out["l1_mp"] = mpmath.nstr(nf.mp["l1"], digits)
    out["digits"] = digits
    out["free"] = args.free
    if args.dmu is not None:
        out["orbit_estimate"] = orbit_estimate(model, nf_float, args.dmu).to_dict()
    if args.json:
        emit_json(out)
    else:
        print(f"Hopf point {args.free} = {out['hopf']['mp'][args.free]}, "
              f"omega = {out['hopf']['mp']['omega']}")
        print(f"l1 = {out['l1_mp']} ({nf_float.criticality}); "
              f"lam'({args.free}) = {nf_float.transversality[args.free]:.10g}")
    return 0


def register_normal_form(msub) -> None:
    """Add ``normal-form`` to the ``model`` subcommands."""
    from .model_commands import add_model_options
    n = msub.add_parser("normal-form", help="first Lyapunov coefficient of a Hopf point",
                        description=__doc__.splitlines()[0])
    n.add_argument("model", metavar="FILE")
    n.add_argument("--free", required=True, metavar="P",
                   help="parameter solved for with omega to locate the Hopf point")
    n.add_argument("--omega", required=True, metavar="W",
                   help="guess of the Hopf frequency (lam = i W, W > 0)")
    n.add_argument("--dmu", default=None, metavar="D",
                   help="also give the normal-form orbit estimate at P = P0 + D")
    add_model_options(n, ("--set", "--json", "--digits"))
    n.set_defaults(func=run_normal_form_model)

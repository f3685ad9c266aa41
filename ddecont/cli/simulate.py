"""``ddecont simulate``: one run of the swarm, Eq. (1), from a named state; or, with
``--model FILE``, one run of any model file from its equilibrium plus a small perturbation.

Prints a short summary (or, with ``--json``, exactly one JSON object) on stdout; progress goes to
stderr.  ``--out FILE`` writes observables and snapshots (NPZ) for ``ddecont plot-sim`` (with
``--model``: the grid ``t`` and solution ``x``, NPZ).  The swarm's flags are refused with
``--model`` and the model-file flags (``--set``, ``--initial``) without it.
"""

from __future__ import annotations

import sys

from ._common import MODEL_FLAGS, SWARM_FLAGS, add_swarm_params, emit_json, refuse_flags, \
    swarm_params

STATE_CHOICES = ("ring", "ring-split", "rotating", "random")
#: Flags of the swarm's run only (refused with --model), besides ``SWARM_FLAGS``.
SWARM_RUN_FLAGS = ("N", "K", "noise", "mean_field", "record_every", "snapshots")
#: Flags of the model-file run only (refused without --model), besides ``MODEL_FLAGS``.
MODEL_RUN_FLAGS = ("initial",)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="simulate the delay-coupled swarm (Eq. 1) from a ring/rotating/random state",
        description="Integrate Eq. (1) (RK4, dt = tau/K, Hermite history) from a perturbed ring "
                    "(Eq. 7), split ring, rotating state (Eqs. 8-9) or random swarm, and report "
                    "the growth rate and spectral peak of the perturbation and the final state.")
    p.add_argument("--state", default=None, choices=STATE_CHOICES,
                   help="initial state of the swarm (required without --model)")
    add_swarm_params(p)
    p.add_argument("--N", default=None, help="number of agents (>= 2; required without --model)")
    p.add_argument("--t-end", required=True, dest="t_end", help="final time (> 0)")
    p.add_argument("--dt", default=None, help="time step (rounded down to tau/K, K integer; with "
                                              "--model: at most the smallest delay)")
    p.add_argument("--K", default=None, help="steps per delay (dt = tau/K); alternative to --dt")
    p.add_argument("--seed", default="0", help="random seed (default 0)")
    p.add_argument("--noise", default=None,
                   help="noise intensity D (<xi xi> = 2 D delta), default 0")
    p.add_argument("--mean-field", action="store_true",
                   help="N >> 1 form a [Rcm(t-tau) - r_i] instead of the exact j != i sum")
    p.add_argument("--record-every", default=None, dest="record_every",
                   help="steps between observable records (default: about 0.1 time units)")
    p.add_argument("--snapshots", default=None,
                   help="number of snapshots saved with --out (default 5)")
    p.add_argument("--perturbation", default=None,
                   help="half-width of the uniform perturbation of the initial state (swarm: "
                        "phases and radii, default 1e-5; --model: the constant history, "
                        "default 1e-6)")
    from .model_commands import add_model_options

    add_model_options(p, ("--model", "--set"))
    p.add_argument("--initial", action="append", default=[], metavar="VAR=V",
                   help="--model: constant history VAR=V instead of the equilibrium value "
                        "(repeatable)")
    p.add_argument("--out", default=None, help="write observables and snapshots to this NPZ file")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def _int_or_none(name, text):
    if text is None:
        return None
    try:
        f = float(text)
    except ValueError:
        raise ValueError(f"parameter {name!r} must be an integer, got {text!r}") from None
    if not f.is_integer():
        raise ValueError(f"parameter {name!r} must be an integer, got {text!r}")
    return int(f)


def run(args) -> int:
    if getattr(args, "model", None):
        refuse_flags(args, SWARM_FLAGS + SWARM_RUN_FLAGS, model=True)
        return run_model(args)
    refuse_flags(args, MODEL_FLAGS + MODEL_RUN_FLAGS, model=False)
    if args.state is None:
        raise ValueError("parameter 'state' is required (--state ring|ring-split|rotating|"
                         "random), or give --model FILE")
    if args.N is None:
        raise ValueError("parameter 'N' is required (--N)")
    from ..simulate import simulate

    params = swarm_params(args)
    n_agents = _int_or_none("N", args.N)
    if args.out:
        from .._io import check_output_path

        check_output_path(args.out)  # before the run, not after it
    bar = None
    progress = None
    if not args.no_progress:
        from ..simulate.limits import PROGRESS_MIN_AGENT_STEPS

        def progress(done, total):
            # A bar on a terminal; elsewhere only for long runs (>= PROGRESS_MIN_AGENT_STEPS).
            nonlocal bar
            if bar is None:
                if not (sys.stderr.isatty() or (n_agents or 0) * total >= PROGRESS_MIN_AGENT_STEPS):
                    return
                from tqdm import tqdm

                bar = tqdm(total=total, desc="simulate", unit="step", file=sys.stderr,
                           mininterval=0.5 if sys.stderr.isatty() else 10.0)
            bar.total = total
            bar.update(done - bar.n)  # respects mininterval
    try:
        res = simulate(args.state, a=params["a"], tau=params["tau"],
                       N=n_agents, t_end=args.t_end,
                       dt=args.dt, K=_int_or_none("K", args.K), seed=_int_or_none("seed", args.seed),
                       noise="0" if args.noise is None else args.noise,
                       mean_field=args.mean_field, m=params["m"],
                       alpha=params["alpha"], beta=params["beta"],
                       record_every=_int_or_none("record_every", args.record_every),
                       snapshots=_int_or_none("snapshots",
                                              "5" if args.snapshots is None else args.snapshots),
                       progress=progress, **_perturbation(args))
    finally:
        if bar is not None:
            bar.close()
    if args.out:
        res.save(args.out)
        print(f"ddecont simulate: wrote {args.out}", file=sys.stderr)
    if res.diverged:
        print("ddecont simulate: warning: the state stopped being finite; run cut short "
              "(try a smaller --dt)", file=sys.stderr)
    if args.json:
        out = res.to_dict()
        out.update(out.pop("parameters"))
        emit_json(out)
    else:
        p = res.parameters
        print(f"state {p['state']}  a={p['a']:g} tau={p['tau']:g} N={p['N']} t_end={p['t_end']:g} "
              f"dt={p['dt']:.6g} ({p['form']})")
        print(f"growth rate     {res.growth_rate:.6g} +/- {res.growth_rate_stderr:.2g} "
              f"(fit over t in [{res.growth.window[0]:.6g}, {res.growth.window[1]:.6g}])")
        print(f"peak frequency  {res.peak_frequency:.6g} rad/time (lab frame)")
        print(f"final state     {res.final_state}")
        print(f"speed           {res.agent_steps_per_second:.3g} agent-steps/s")
    return 0


def _perturbation(args) -> dict:
    """``{"perturbation": value}`` where ``--perturbation`` is given (the API's default else)."""
    if args.perturbation is None:
        return {}
    from .._validation import check_finite

    eps = check_finite("perturbation", args.perturbation)
    if eps < 0:
        raise ValueError(f"parameter 'perturbation' must be >= 0, got {eps!r}")
    return {"perturbation": eps}


def run_model(args) -> int:
    """``ddecont simulate --model FILE``: :func:`ddecont.simulate.model_run.simulate_model`."""
    from ..models.file import DDEModel
    from ..simulate.model_run import simulate_model
    from .model_commands import parse_assignment, model_params

    if args.out:
        from .._io import check_output_path

        check_output_path(args.out)
    initial = dict(parse_assignment(item, "--initial", "VAR=V", item) for item in args.initial)
    res = simulate_model(DDEModel.from_toml(args.model), model_params(args), t_end=args.t_end,
                         dt=args.dt, seed=_int_or_none("seed", args.seed), initial=initial,
                         **_perturbation(args))
    if args.out:
        res.save(args.out)
        print(f"ddecont simulate: wrote {args.out}", file=sys.stderr)
    if res.diverged:
        print("ddecont simulate: warning: the solution stopped being finite; run cut short",
              file=sys.stderr)
    if args.json:
        emit_json(res.to_dict())
        return 0
    print(f"model {res.model}  t_end={res.run['t_end']:g} dt={res.run['dt']:.6g}  "
          f"{', '.join(f'{k}={v:g}' for k, v in res.parameters.items())}")
    if res.growth_rate != res.growth_rate:  # nan: no linear phase to fit
        print(f"growth rate     not fitted: {res.message}")
    else:
        _print_growth(res)
    print(f"final state     {', '.join(f'{k}={v:.8g}' for k, v in res.final.items())}")
    return 0


def _print_growth(res) -> None:
    print(f"growth rate     {res.growth_rate:.8g} +/- {res.growth_rate_error:.2g}  frequency "
          f"{res.frequency:.8g} +/- {res.frequency_error:.2g}  (fit over t in "
          f"[{res.growth_window[0]:.6g}, {res.growth_window[1]:.6g}]; error estimates)"
          f"{'  ' + res.message if res.message else ''}")

"""Equilibrium branches of a model file: the glue between a DDEModel and the engine.

The equilibrium equations are the right-hand sides with every delay
collapsed, ``F(x; p) = F(x, x, ..., x; p) = 0``; the characteristic function
is linearised about a *generic* state ``x`` (the state names are parameters
of it), so that each branch keeps its own equilibrium.  The continuation
itself is :func:`ddecont.bifurcation.equilibria.continue_equilibria`.

Starts at ``P = lo`` (and at ``P = hi``, continued backwards when not on a
branch already: a pair born at a fold inside the range): every real
closed-form equilibrium sympy finds (and the file's ``equilibrium`` when it is
one), plus Newton from a spread of guesses
(the file's ``equilibrium_guess``, the user's ``--guess`` values, 0, and a
deterministic spread over ``[-10, 10]`` per coordinate), deduplicated.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..bifurcation.blocks import EquationBlock
from ..bifurcation.equilibria import continue_equilibria, find_equilibria
from ..characteristic import CharacteristicFunction, merge_params
from .linearization import parameter_values
from .parse import ModelError

__all__ = ["state_characteristic", "equilibrium_block", "equilibria", "equilibria_at"]

#: Values per coordinate of the multistart spread.
SPREAD = (-10.0, -3.0, -1.0, -0.3, 0.3, 1.0, 3.0, 10.0)
#: Most multistart guesses for systems of several variables.
MAX_GUESSES = 64


def _simplify(e):
    import sympy as sp

    return sp.simplify(e) if sp.count_ops(e) < 400 else e


def _collapsed(model):
    cur, delayed, rhs = model.state_symbols()
    to_cur = {s: c for syms in delayed.values() for s, c in zip(syms, cur)}
    return cur, delayed, rhs, [r.xreplace(to_cur) for r in rhs]


def state_characteristic(model) -> CharacteristicFunction:
    """``f(lam; x, p) = det Delta(lam)`` linearised about the generic state ``x``.

    Its parameters are the model's parameters followed by the variable names
    (cached on the model).
    """
    return model.memo("state_characteristic", lambda: _cached_state_characteristic(model))


def _cached_state_characteristic(model) -> CharacteristicFunction:
    """Through the derivation cache for a model file (entry ``model/state-characteristic``,
    keyed by the file and this module: nothing is simplified warm)."""
    from ..characteristic_cache import cached_characteristic
    from .function_cache import entry_key

    key = entry_key(model, __file__)
    if key is None:
        return _state_characteristic(model)
    return cached_characteristic("model/state-characteristic", key,
                                 lambda: _state_characteristic(model))


def _state_characteristic(model) -> CharacteristicFunction:
    import sympy as sp

    from ..characteristic import LAM
    from ..symbolic.charmatrix import characteristic_determinant, delay_jacobians

    cur, delayed, rhs, _ = _collapsed(model)
    xs = [sp.Symbol(v) for v in model.variables]
    jac = delay_jacobians(rhs, cur, delayed, dict(zip(cur, xs)))
    jac = {k: A.applyfunc(_simplify) for k, A in jac.items()}
    det, _ = characteristic_determinant(jac, LAM, _simplify, clear_denominators=True)
    try:
        cf = CharacteristicFunction(det, tuple(model.parameters) + tuple(model.variables),
                                    name=f"{model.name} (generic state)",
                                    defaults=dict(model.defaults), real_coefficients=True)
    except ValueError as exc:
        raise ModelError(f"characteristic function: {exc}") from None
    return cf


def equilibrium_block(model) -> EquationBlock:
    """``F(x; p) = 0`` (delays collapsed) with analytic gradients, in the variable names."""
    return model.memo("equilibrium_block", lambda: _equilibrium_block(model))


def _equilibrium_block(model) -> EquationBlock:
    from .function_cache import cached_functions

    names = tuple(model.variables) + tuple(model.parameters)
    n = len(model.variables)
    _, fn = cached_functions(model, "model/equilibrium-block", __file__,
                             lambda: _block_table(model), lambda meta: _block_expected(meta, model))
    F = [fn[f"F_{i}"] for i in range(n)]
    grads = {q: [fn[f"dF_{k}_{i}"] for i in range(n)] for k, q in enumerate(names)}

    def a(v):  # numpy scalars: a negative base to a real power is nan, not complex
        return [np.float64(v[q]) for q in names]

    def residual(v):
        x = a(v)
        return np.asarray([f(*x) for f in F], dtype=float).ravel()

    flat = [g for gs in grads.values() for g in gs]

    def gradient(v):  # one array for every entry (each Newton step of an equilibrium asks)
        x = a(v)
        G = np.asarray([g(*x) for g in flat], dtype=float)
        if G.shape == (len(flat),):
            return dict(zip(grads, G.reshape(len(grads), n)))
        return {q: np.asarray([g(*x) for g in gs], dtype=float).ravel() * np.ones(n)
                for q, gs in grads.items()}

    block = EquationBlock("equilibrium", n, residual, gradient, names)
    return block


def _block_table(model):
    """Cold path: ``({}, table)`` of ``F(x; p)`` (delays collapsed) and its gradients."""
    import sympy as sp

    cur, _, _, eqs = _collapsed(model)
    xs = [sp.Symbol(v) for v in model.variables]
    ps = [sp.Symbol(p) for p in model.parameters]
    Fv = sp.Matrix([e.xreplace(dict(zip(cur, xs))) for e in eqs])
    args = xs + ps
    table = {f"F_{i}": (args, Fv[i]) for i in range(len(xs))}
    for k, s in enumerate(args):
        dF = sp.diff(Fv, s)
        table.update({f"dF_{k}_{i}": (args, dF[i]) for i in range(len(xs))})
    return {}, table


def _block_expected(meta, model) -> dict:
    from .function_cache import need

    need(meta == {}, "meta")
    n, na = len(model.variables), len(model.variables) + len(model.parameters)
    return {**{f"F_{i}": na for i in range(n)},
            **{f"dF_{k}_{i}": na for k in range(na) for i in range(n)}}


def _start_functions(model):
    """``(meta, functions)`` of the starting points in the parameters: ``start_j_i`` the
    ``i``-th coordinate of every closed-form equilibrium sympy finds (``meta["starts"]``
    of them; the file's ``equilibrium`` last, when given) and ``guess_i`` the file's guess.
    Cached with a model file (entry ``model/equilibrium-starts``): warm, no sympy."""
    from .function_cache import cached_functions

    return model.memo("equilibrium_starts", lambda: cached_functions(
        model, "model/equilibrium-starts", __file__, lambda: _starts_table(model),
        lambda meta: _starts_expected(meta, model)))


def _starts_table(model):
    """Cold path: ``({"starts": m}, table)`` (see :func:`_start_functions`)."""
    import sympy as sp

    ps = [sp.Symbol(p) for p in model.parameters]
    # memoised on the model and cached with a model file: solved at most once
    sols = list(model.closed_form_equilibria() or [])
    if model.equilibrium_given is not None:
        sols.append(model.equilibrium_given)
    def expr(e):  # the parsed model's expressions (a plain number as a sympy number)
        return e if isinstance(e, sp.Basic) else sp.Integer(e) if isinstance(e, int) \
            else sp.Float(e)

    sols = [s for s in sols if all(expr(s[v]).free_symbols <= set(ps) for v in model.variables)]
    table = {f"start_{j}_{i}": (ps, expr(s[v])) for j, s in enumerate(sols)
             for i, v in enumerate(model.variables)}
    table.update({f"guess_{i}": (ps, expr(model.equilibrium_guess[v]))
                  for i, v in enumerate(model.variables)})
    return {"starts": len(sols)}, table


def _starts_expected(meta, model) -> dict:
    from .function_cache import need

    m = meta.get("starts") if isinstance(meta, dict) and set(meta) == {"starts"} else None
    need(type(m) is int and 0 <= m <= 1000, "starts")
    n, k = len(model.variables), len(model.parameters)
    return {**{f"start_{j}_{i}": k for j in range(m) for i in range(n)},
            **{f"guess_{i}": k for i in range(n)}}


def _closed_forms(model, vals):
    """The real closed-form equilibria at ``vals``, evaluated in complex arithmetic (a
    coordinate whose imaginary part is not rounding is refused)."""
    meta, fn = _start_functions(model)
    zs = [np.complex128(vals[p]) for p in model.parameters]
    out = []
    for j in range(meta["starts"]):
        try:
            with np.errstate(all="ignore"):
                x = np.array([complex(fn[f"start_{j}_{i}"](*zs))
                              for i in range(len(model.variables))])
        except (TypeError, ValueError, ZeroDivisionError, OverflowError):
            continue
        if np.all(np.isfinite(x)) and np.all(np.abs(x.imag) <= 1e-12 * (1 + np.abs(x.real))):
            out.append(x.real)
    return out


def _guesses(model, vals, user):
    n = len(model.variables)
    _, fn = _start_functions(model)
    pv = [np.float64(vals[p]) for p in model.parameters]
    with np.errstate(all="ignore"):  # a guess not defined here is nan: solve_zero says so
        g = [np.array([float(np.real(fn[f"guess_{i}"](*pv))) for i in range(n)])]
    base = np.zeros(n)
    for item in user:
        b = base.copy()
        for k, val in item.items():
            b[model.variables.index(k)] = val
        g.append(b)
    g.append(np.zeros(n))
    if n == 1:
        g += [np.array([s]) for s in SPREAD]
    else:
        g += [np.full(n, s) for s in SPREAD]
        combos = list(itertools.product(SPREAD, repeat=n)) if n <= 3 else []
        rng = np.random.default_rng(0)
        if len(combos) > MAX_GUESSES:
            combos = [combos[i] for i in rng.choice(len(combos), MAX_GUESSES, replace=False)]
        elif not combos:
            combos = [tuple(rng.choice(SPREAD, n)) for _ in range(MAX_GUESSES)]
        g += [np.array(c) for c in combos]
    return g


def _check_guesses(model, guesses):
    out = []
    for item in guesses or ():
        for k, v in item.items():
            if k not in model.variables:
                raise ModelError(f"--guess: {k!r} is not a variable of the model "
                                 f"{list(model.variables)}")
            if not np.isfinite(v):
                raise ModelError(f"--guess {k}: {v!r} is not finite")
        out.append(dict(item))
    return out


def equilibria_at(model, params=None, *, guesses=()) -> list:
    """Every equilibrium found at these parameters: closed forms and multistart Newton.

    Returns a list of ``{variable: value}``.
    """
    vals = parameter_values(model, dict(params or {}))
    block = equilibrium_block(model)
    user = _check_guesses(model, guesses)
    starts = _closed_forms(model, vals) + _guesses(model, vals, user)
    sols = find_equilibria(block, model.variables, vals, starts)
    return [dict(zip(model.variables, (float(c) for c in x))) for x in sols]


def equilibria(model, free: str, p_range, *, guesses=(), params=None, progress=None,
               criticality: bool = True, resume=None, model_hash=None, **kw):
    """Branches of equilibria of ``model`` in ``free`` over ``p_range`` (see module doc).

    Parameters
    ----------
    model : DDEModel
    free : str
        A parameter of the model.
    p_range : (lo, hi)
    guesses : sequence of mappings ``{variable: value}``
        Extra starting guesses at ``lo``.
    params : mapping, optional
        Values of the other parameters (default: the model's).
    progress : callable, optional
        ``progress(message)`` (the CLI prints to stderr).
    criticality : bool
        Attach the first Lyapunov coefficient ``l1`` and ``criticality`` to every Hopf
        point (:func:`ddecont.models.criticality.attach_equilibria_criticality`).
    resume : path, optional
        JSON-lines resume file: each finished branch is appended as it is done
        (:mod:`ddecont.models.resume_log`), and a rerun of the same request (model,
        ``free``, range, fixed values, guesses) reuses them and gives the same result.
    model_hash : str, optional
        Joins the request (the CLI passes the SHA-256 of the model file).

    Returns
    -------
    EquilibriumResult
    """
    if free not in model.parameters:
        raise ModelError(f"--free: {free!r} is not a parameter of the model "
                         f"{list(model.parameters)}")
    lo, hi = (float(v) for v in p_range)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ModelError(f"--range {free}: need finite LO < HI, got {lo!r} {hi!r}")
    vals = parameter_values(model, {**merge_params(params, kw), free: lo})
    fixed = {k: v for k, v in vals.items() if k != free}
    cf = state_characteristic(model)
    block = equilibrium_block(model)
    user = _check_guesses(model, guesses)
    log = _branch_log(resume, model, model_hash, free, (lo, hi), fixed, user, progress)
    starts = _closed_forms(model, vals) + _guesses(model, vals, user)
    found = find_equilibria(block, model.variables, vals, starts)
    vals_hi = {**vals, free: hi}
    found_hi = find_equilibria(block, model.variables, vals_hi, _closed_forms(model, vals_hi)
                               + _guesses(model, vals_hi, user))
    if progress:
        progress(f"{len(found)} equilibri{'um' if len(found) == 1 else 'a'} at {free} = {lo:g}, "
                 f"{len(found_hi)} at {free} = {hi:g}")
    done = _resumed_branches(log)
    on_branch = None if log is None else (lambda b: log.append("branch", branch=b.to_resume()))
    res = continue_equilibria(cf, block, model.variables, free, (lo, hi), found, fixed=fixed,
                              starts_hi=found_hi, progress=progress, done=done,
                              on_branch=on_branch)
    if criticality:
        from .criticality import attach_equilibria_criticality
        attach_equilibria_criticality(model, res)
    return res


def _branch_log(resume, model, model_hash, free, p_range, fixed, guesses, progress):
    """The resume log of an ``equilibria`` request (None without ``resume``)."""
    if resume is None:
        return None
    from ..bifurcation.equilibrium_result import EquilibriumBranch
    from .resume_log import open_log, request

    def validate(rec):
        if rec["record"] != "branch":
            raise ValueError(f"unknown record {rec['record']!r}")
        EquilibriumBranch.from_resume(rec["branch"])

    req = request("model equilibria", model, model_hash, free=free, range=list(p_range),
                  fixed=fixed, guesses=[dict(g) for g in guesses])
    return open_log(resume, req, validate, progress)


def _resumed_branches(log) -> list:
    """Finished branches ``b0, b1, ...`` of the log without a gap (the first record of each;
    those after a dropped one are recomputed)."""
    from ..bifurcation.equilibrium_result import EquilibriumBranch
    from .resume_log import leading_pieces

    return leading_pieces(log, "branch", EquilibriumBranch.from_resume, lambda b: b.name,
                          lambda i: f"b{i}")

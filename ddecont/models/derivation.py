"""From a :class:`~ddecont.models.file.DDEModel` to its characteristic function, symbolically.

1. The equilibrium ``x*``: given (and proved: every right-hand side simplifies
   to 0 there), or solved in closed form by sympy, or -- when neither works --
   left as unknowns ``<x>_eq`` solved per parameter point by
   ``scipy.optimize.root`` (``equilibrium_kind`` says which: ``"symbolic"`` or
   ``"numeric"``).
2. The Jacobians ``A_0 = dF/dx(t)``, ``A_k = dF/dx(t - tau_k)`` at ``x*`` and
   the characteristic matrix ``Delta(lam) = lam I - A_0 - sum_k A_k
   exp(-lam tau_k)`` (:mod:`ddecont.symbolic.charmatrix`).
3. ``f(lam) = det Delta(lam)`` as a
   :class:`~ddecont.characteristic.CharacteristicFunction` whose parameters
   are the model's, followed (numeric case) by the equilibrium coordinates.

This is the cold path: :func:`linearise` does steps 1-2 and
:func:`characteristic` step 3; the numeric functions of the result are
generated from them and (for a model file) cached by
:mod:`ddecont.models.derivation_cache`, which :func:`derive` and
:meth:`DDEModel.derive <ddecont.models.file.DDEModel.derive>` go through.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import sympy as sp

from .._progress import note
from ..characteristic import LAM, CharacteristicFunction, NeutralRoot
from ..symbolic.charmatrix import (characteristic_determinant, characteristic_matrix,
                                   delay_jacobians, repeated_factor)
from ..symbolic.neutral import neutral_root, prove_root
from .linearization import ModelDerivation, delay_matrices, parameter_values
from .parse import ModelError

__all__ = ["ModelDerivation", "Linearisation", "linearise", "characteristic", "derive",
           "delay_matrices", "parameter_values"]

#: From this many variables on, the (slow) symbolic derivation reports progress on stderr.
PROGRESS_VARIABLES = 5


def _simplify(e):
    e = sp.sympify(e)
    return sp.simplify(e) if sp.count_ops(e) < 400 else e


class Linearisation:
    """The symbolic side of a derivation (attributes as in :class:`ModelDerivation`), and the
    expressions its numeric functions are generated from.

    ``cur`` (symbols of ``x(t)``), ``psyms`` (parameters), ``checks`` (the right-hand
    sides as written at ``x(t - tau) = x(t)`` and all their Jacobian entries),
    ``numeric`` (``(xs, F(xs; p), guess)`` when the equilibrium is solved numerically),
    ``factor`` (``(h, k)`` of ``det = c h**k``, or ``(None, 1)``), ``t0`` (start time).
    """

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _numeric_unknowns(model, eqs, cur):
    """Names ``<x>_eq`` (made unique), their symbols and ``F(x_eq; p)``."""
    taken = set(model.parameters) | set(model.variables)
    names = []
    for v in model.variables:
        n = f"{v}_eq"
        while n in taken:
            n += "_"
        names.append(n)
    xs = [sp.Symbol(n) for n in names]
    return names, xs, sp.Matrix([e.xreplace(dict(zip(cur, xs))) for e in eqs])


def linearise(model) -> Linearisation:
    """Equilibrium, Jacobians, ``Delta(lam)`` and its (factored) determinant of ``model``.

    Raises
    ------
    ModelError
        If a given equilibrium is not one.
    """
    n_vars = len(model.variables)
    t0 = time.perf_counter()
    if n_vars >= PROGRESS_VARIABLES:
        note(f"ddecont: {model.source}: deriving the characteristic determinant of {n_vars} "
             f"variables symbolically (this can take minutes)...")
    cur, delayed, rhs = model.state_symbols()
    to_cur = {s: c for syms in delayed.values() for s, c in zip(syms, cur)}
    eqs = [r.xreplace(to_cur) for r in rhs]
    psyms = [sp.Symbol(p) for p in model.parameters]
    eq, source, guess, status, message = _equilibrium(model, cur, eqs)
    numeric, eq_names = None, ()
    if eq is None:
        eq_names, xs, Fv = _numeric_unknowns(model, eqs, cur)
        eq = dict(zip(model.variables, xs))
        numeric = (xs, Fv, guess)
    sub = {c: eq[v] for c, v in zip(cur, model.variables)}
    jac = delay_jacobians(rhs, cur, delayed, sub)
    if numeric is None and source == "given" and all(v > 0 for v in model.defaults.values()):
        pos = {sp.Symbol(p): sp.Symbol(p, positive=True) for p in model.parameters}
        back = {v: k for k, v in pos.items()}
        jac = {k: A.applyfunc(lambda e: _simplify(sp.powdenest(e.xreplace(pos), force=True)
                                                  ).xreplace(back)) for k, A in jac.items()}
    jac = {k: A.applyfunc(_simplify) for k, A in jac.items()}
    det, factored = characteristic_determinant(jac, LAM, _simplify)
    F = sp.Matrix(rhs)
    allx = list(cur) + [s for syms in delayed.values() for s in syms]
    checks = (F.xreplace(to_cur), F.jacobian(allx).xreplace(to_cur))
    if n_vars >= PROGRESS_VARIABLES:  # the line that closes the one above (printed either way)
        note(f"ddecont: {model.source}: derived in {time.perf_counter() - t0:.1f} s")
    return Linearisation(equilibrium=eq, kind="numeric" if numeric else "symbolic",
                         source=source, closed_form_status=status,
                         equilibrium_message=message, eq_names=tuple(eq_names),
                         jacobians=jac,
                         matrix=characteristic_matrix(jac, LAM), determinant=det,
                         factored=factored, factor=repeated_factor(factored), cur=cur,
                         psyms=psyms, checks=checks, numeric=numeric, t0=t0)


def characteristic(model, lin: Linearisation, defaults: dict):
    """``(cf, cf_curves)``: ``det Delta`` as a :class:`CharacteristicFunction` with its
    neutral roots proved (``defaults``: parameters and numeric equilibrium, the witness
    point), and its repeated factor ``h`` (loci use ``h``; ``cf`` when there is none).

    Raises
    ------
    ModelError
        If a neutral root is not a root.
    """
    params = tuple(model.parameters) + tuple(lin.eq_names)
    det = lin.determinant
    neutral = _neutral_roots(model, det, {sp.Symbol(k): v for k, v in defaults.items()})
    try:
        cf = CharacteristicFunction(det, params, neutral, name=model.name, defaults=defaults)
    except ValueError as exc:
        raise ModelError(f"characteristic function: {exc}") from None
    h, _ = lin.factor
    if h is None:
        return cf, cf
    h = sp.expand(h)
    nr = [neutral_root(h, r.value, r.reason) for r in neutral if prove_root(h, r.value)]
    return cf, CharacteristicFunction(h, params, nr, name=f"{model.name} (factor)",
                                      defaults=defaults)


def derive(model) -> ModelDerivation:
    """Linearise ``model`` at its equilibrium and build its characteristic function
    (uncached; :meth:`DDEModel.derive` caches model files).

    Raises
    ------
    ModelError
        If a given equilibrium is not one, or a neutral root is not a root.
    """
    from .derivation_cache import model_derivation

    return model_derivation(model, None)


def _vanishes(model, exprs) -> bool:
    """Every expression simplifies to 0; when all default parameter values are positive,
    the proof may assume positive parameters (``(c**(1/n))**n = c``).

    An expression clearly non-zero at the default parameters (:func:`_clearly_nonzero`, 30
    digits) is not 0 identically, whatever simplify would make of it: then no proof is
    tried (a numeric starting guess, the usual case, costs no simplify)."""
    point = {sp.Symbol(p): v for p, v in model.defaults.items()}
    if any(_clearly_nonzero(sp.sympify(e), point) for e in exprs):
        return False
    res = [_simplify(e) for e in exprs]
    if all(r == 0 for r in res):
        return True
    if all(v > 0 for v in model.defaults.values()):
        pos = {sp.Symbol(p): sp.Symbol(p, positive=True) for p in model.parameters}
        return all(_simplify(sp.powdenest(r.xreplace(pos), force=True)) == 0 for r in res)
    return False


def _equilibrium(model, cur, eqs):
    """``(mapping var -> expr or None, source, guess exprs, closed-form status, message)``."""
    psub = {sp.Symbol(p): v for p, v in model.defaults.items()}
    if model.equilibrium_given is not None:
        given = model.equilibrium_given
        sub = {c: given[v] for c, v in zip(cur, model.variables)}
        if _vanishes(model, [e.xreplace(sub) for e in eqs]):
            return given, "given", None, "not-needed", "the given equilibrium (F = 0 proved)"
        return (None, "given", [given[v] for v in model.variables], "not-needed",
                "solved numerically at every parameter point from the given equilibrium "
                "(a starting guess: F does not vanish there identically)")
    found = model.closed_form()
    guess = [model.equilibrium_guess[v] for v in model.variables]
    best = None
    if found.solutions:
        g = np.array([float(sp.N(e.subs(psub))) for e in guess])
        dist = np.inf
        for s in found.solutions:
            try:
                x = np.array([complex(sp.N(s[v].subs(psub))) for v in model.variables])
            except (TypeError, ValueError):
                continue
            if not np.all(np.isfinite(x)) or np.any(np.abs(x.imag) > 1e-12):
                continue
            d = np.linalg.norm(x.real - g)
            if d < dist:
                best, dist = s, d
    if best is not None:
        return best, "solved", None, found.status, (
            f"closed form: {found.message}; the one nearest equilibrium_guess at the defaults")
    message = (f"solved numerically at every parameter point from equilibrium_guess: "
               f"{found.message}" + ("" if found.solutions is None else
                                     " (none finite and real at the defaults)"))
    if found.status in ("timeout", "failed"):
        print(f"ddecont: {model.source}: equilibrium {message}", file=sys.stderr, flush=True)
    return None, "solved", guess, found.status, message


def _clearly_nonzero(expr, point) -> bool:
    """``|expr| > 1e-6 sum |terms|`` at ``point`` (which may hold a numeric equilibrium
    accurate only to rounding, so the test is relative to the size of the terms)."""
    if expr.free_symbols - set(point):
        return False
    try:
        terms = [complex(sp.N(t.subs(point), 30)) for t in sp.Add.make_args(expr)]
    except (TypeError, ValueError, ZeroDivisionError, OverflowError):
        return False
    total, scale = abs(sum(terms)), sum(abs(t) for t in terms)
    return bool(np.isfinite(scale) and total > 1e-6 * scale)


def _neutral_roots(model, det, point=None):
    """Declared neutral roots, proved, plus ``lam = 0`` when it is a root identically.

    ``point`` (parameters and, numeric case, the equilibrium at the defaults) is a
    witness: where ``f(0)`` is clearly non-zero there, 0 is not an identical root and
    its (costly, for large systems) symbolic proof is skipped."""
    roots, seen = [], set()
    for i, item in enumerate(model.neutral_input):
        where = f"neutral_roots[{i}]"
        if isinstance(item, dict):
            value, reason = item.get("value"), str(item.get("reason", "declared symmetry"))
            mult = item.get("multiplicity")
        else:
            value, reason, mult = item, "declared symmetry", None
        from .parse import parse_expression
        expr = parse_expression(value, where, {}, {p: sp.Symbol(p) for p in model.parameters},
                                allow_states=False)
        witness = {sp.Symbol(p): v for p, v in model.defaults.items()}
        try:
            nr = neutral_root(det, expr, reason, witness=witness)
        except ValueError:
            raise ModelError(f"{where}: {value!r} is not a root of the characteristic function "
                             f"for all parameter values") from None
        if mult is not None:
            if not isinstance(mult, int) or isinstance(mult, bool) or not 1 <= mult <= nr.multiplicity:
                raise ModelError(f"{where}: multiplicity must be an integer in "
                                 f"[1, {nr.multiplicity}], got {mult!r}")
            nr = NeutralRoot(nr.value, mult, reason)
        roots.append(nr)
        seen.add(sp.simplify(expr))
    if point is not None and _clearly_nonzero(sp.expand(det.subs(LAM, 0)), point):
        return roots
    if sp.Integer(0) not in seen and prove_root(det, sp.Integer(0)):
        witness = {sp.Symbol(p): v for p, v in model.defaults.items()}
        roots.append(neutral_root(det, sp.Integer(0),
                                  "lam = 0 for all parameters (a family of equilibria)",
                                  witness=witness))
    return roots

"""A model's linearisation at its equilibrium, evaluated from generated numpy code.

:class:`ModelDerivation` is what :meth:`DDEModel.derive
<ddecont.models.file.DDEModel.derive>` returns.  Its numerics -- the delays,
the equilibrium (closed form, or solved by :func:`~ddecont.roots.zero_solve.solve_zero`), the
check that the right-hand side is defined there, the delay matrices
``A_0, A_k`` and the characteristic function -- are functions generated from
the symbolic derivation (:mod:`ddecont.models.derivation`) and, for a model
read from a file, cached on disk keyed by the file's content
(:mod:`ddecont.models.derivation_cache`).  A warm derivation imports neither
sympy nor scipy until a symbolic attribute (``equilibrium``, ``jacobians``,
``matrix``, ``determinant``, ``factored``) is read (built on first access), and a
numeric equilibrium imports ``scipy.optimize`` only where certified Newton does not
settle it.

The functions of a record (``{name: callable}``, see
:func:`ddecont.models.derivation_cache.expected_functions`):

``delay_k(p...)``
    the delay ``tau_k`` in the model's parameters;
``eq_i(p...)``
    closed-form equilibrium coordinate ``x_i*`` (symbolic case);
``guess_i(p...), F_i(x..., p...), J_i_j(x..., p...), Fp_k_i(x..., p...)``
    numeric case: the start of the solver, ``F(x; p)``, ``dF_i/dx_j`` and
    ``dF_i/dp_k``;
``chkF_i(x..., p...), chkJ_i_j(x..., p...)``
    the right-hand sides as written and all their Jacobian entries at
    ``x(t - tau_k) = x(t)`` (:meth:`ModelDerivation.check_defined`);
``A_j_r_c(q...), tau_j(q...)``
    the ``j``-th Jacobian ``dF/dx(t - tau)`` at ``x*`` (``tau_j`` absent for
    ``A_0``), in the characteristic function's parameters ``q``.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from .._result import JsonResult
from .._validation import check_finite
from ..characteristic import merge_params
from ..roots.zero_solve import ZeroSolution, solve_zero
from .parse import ModelError

__all__ = ["ModelDerivation", "delay_matrices", "parameter_values", "symbolic_text",
           "EQ_TOL"]

#: Largest equilibrium residual ``max|F(x*)|`` accepted from the numeric solver.
EQ_TOL = 1e-9


def _fmt(vals: dict) -> str:
    return ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                     for k, v in vals.items())


def check_parameters(model, params, delays) -> dict:
    """The model's parameters (defaults filled, ``params`` a mapping), checked: known names,
    finite values, every delay positive (``delays``: pairs ``(label, function of the
    parameters)``)."""
    extra = sorted(set(params) - set(model.parameters))
    if extra:
        raise ModelError(f"unknown parameter {extra[0]!r}; the model has "
                         f"{list(model.parameters)}")
    vals = dict(model.defaults)
    for k, v in params.items():
        vals[k] = check_finite(k, v)
    pv = [vals[p] for p in model.parameters]
    for d, fn in delays:
        try:
            with np.errstate(all="ignore"):
                dv = fn(*pv)
        except (ValueError, ZeroDivisionError, OverflowError):
            dv = float("nan")
        if isinstance(dv, np.floating):
            dv = float(dv)
        if not (isinstance(dv, (int, float)) and dv > 0):
            raise ModelError(f"delay {d} must be positive, got {dv}")
    return vals


def parameter_values(model, params) -> dict:
    """:func:`check_parameters` for ``model``; needs no derivation (the delays are
    lambdified once per model when it has none yet)."""
    d = model.__dict__.get("_derivation")
    if d is None and model.__dict__.get("_cache", (None, None))[1] is not None:
        d = model.derive()  # read from the cache: its delay functions, no sympy
    if d is not None:
        return d.parameter_values(params)

    def lambdified():
        import sympy as sp

        syms = [sp.Symbol(p) for p in model.parameters]
        return [(d, sp.lambdify(syms, d, "math")) for d in model.delays]

    return check_parameters(model, params, model.memo("delay_functions", lambdified))


class ModelDerivation(JsonResult):
    """Characteristic matrix, determinant and function of a model's equilibrium.

    Attributes
    ----------
    model : DDEModel
    cf : CharacteristicFunction
        ``det Delta(lam)``; ``cf_curves`` its repeated factor ``h`` when
        ``det = c h**k`` (``repeated = k``), else ``cf``.
    equilibrium_kind : {"symbolic", "numeric"}
    equilibrium_source : {"given", "solved"}
    closed_form_status : {"not-needed", "found", "none", "skipped", "timeout", "failed"}
        What sympy's closed-form solve did (:mod:`~ddecont.models.closed_form`;
        "not-needed" when the equilibrium is given).
    equilibrium_message : str
        One sentence on where the equilibrium comes from (e.g. solved numerically
        from the guess because sympy found no closed form within the timeout).
    equilibrium_names : tuple of str
        Names of the numeric equilibrium unknowns (empty when symbolic).
    equilibrium : dict
        ``{variable: expression}`` (symbols ``<x>_eq`` in the numeric case).
    jacobians : dict
        ``{0: A_0, tau_k: A_k}`` (sympy).
    matrix : sympy.Matrix
        ``Delta(lam)``.
    determinant, factored : sympy.Expr
    """

    def __init__(self, model, record: dict, functions: dict, symbolic):
        self.model = model
        self._rec, self._fn, self._linearise = record, functions, symbolic
        self.equilibrium_kind = record["equilibrium_kind"]
        self.equilibrium_source = record["equilibrium_source"]
        self.closed_form_status = record["closed_form_status"]
        self.equilibrium_message = record["equilibrium_message"]
        self.equilibrium_names = tuple(record["equilibrium_names"])
        self.repeated = record["repeated"]
        self.cf = self.cf_curves = None
        labels = record["model"]["delays"]
        self._delay_fns = [(t, functions[f"delay_{k}"]) for k, t in enumerate(labels)]

    # ------------------------------------------------------------ symbolic (lazy)
    @cached_property
    def _symbolic(self):
        return self._linearise()

    equilibrium = property(lambda self: self._symbolic.equilibrium)
    jacobians = property(lambda self: self._symbolic.jacobians)
    matrix = property(lambda self: self._symbolic.matrix)
    determinant = property(lambda self: self._symbolic.determinant)
    factored = property(lambda self: self._symbolic.factored)

    # ------------------------------------------------------------ values
    def _vector(self, prefix: str, n: int, args) -> np.ndarray:
        return np.array([self._fn[f"{prefix}_{i}"](*args) for i in range(n)], dtype=float)

    def _matrix(self, prefix: str, rows: int, cols: int, args, dtype=float) -> np.ndarray:
        return np.array([[self._fn[f"{prefix}_{i}_{j}"](*args) for j in range(cols)]
                         for i in range(rows)], dtype=dtype)

    def parameter_values(self, params=None, /, **kw) -> dict:
        """Model parameters (defaults filled), checked: finite, delays positive.

        ``params`` is a mapping ``{name: value}`` (any names the model declares);
        keywords are accepted too and override it (fixed-name callers only).
        """
        return check_parameters(self.model, merge_params(params, kw), self._delay_fns)

    def solve_equilibrium(self, params=None, /, **kw) -> dict:
        """``{variable: value}`` of the equilibrium at these parameters (floats).

        A numeric equilibrium is solved from the file's guess by
        :func:`~ddecont.roots.zero_solve.solve_zero` (certified Newton, else ``hybr``;
        :meth:`equilibrium_solution` gives its full outcome); a failure raises
        :class:`ModelError` saying what each method did."""
        vals = self.parameter_values(merge_params(params, kw))
        variables = self.model.variables
        if self.equilibrium_kind == "symbolic":
            pv = [vals[p] for p in self.model.parameters]
            return {v: self._real_value(i, v, pv, vals) for i, v in enumerate(variables)}
        sol, x0 = self._solve_numeric(vals)
        if not sol.converged:
            raise ModelError(f"equilibrium: cannot be found numerically at {vals} from the "
                             f"guess {dict(zip(variables, x0.tolist()))} "
                             f"(residual {sol.residual:.2g}: {sol.message}); give "
                             f"'equilibrium' or 'equilibrium_guess'")
        return dict(zip(variables, (float(v) for v in sol.x)))

    def equilibrium_solution(self, params=None, /, **kw) -> ZeroSolution | None:
        """The solver's outcome for a numeric equilibrium at these parameters
        (:class:`~ddecont.roots.zero_solve.ZeroSolution`: ``x``, ``status``, ``method``
        -- ``newton`` or ``hybr`` --, ``residual``, ``message``); nothing is raised for a
        failure.  ``None`` for a symbolic (closed-form) equilibrium."""
        if self.equilibrium_kind == "symbolic":
            return None
        return self._solve_numeric(self.parameter_values(merge_params(params, kw)))[0]

    def _solve_numeric(self, vals):
        """``(ZeroSolution, guess)`` of ``F(x; p) = 0`` from the file's guess."""
        pv = [vals[p] for p in self.model.parameters]
        n = len(self.model.variables)
        x0 = np.array([float(self._fn[f"guess_{i}"](*pv)) for i in range(n)])
        F = lambda x: self._vector("F", n, [*x, *pv])  # noqa: E731
        J = lambda x: self._matrix("J", n, n, [*x, *pv])  # noqa: E731
        return solve_zero(F, J, x0, tol=EQ_TOL), x0

    def _real_value(self, i: int, v: str, pv, vals) -> float:
        """Closed-form coordinate ``v = eq_i(p)``: finite and real.  Evaluated in double
        precision; where that is not finite (``sqrt`` or a power of a negative number),
        again in complex arithmetic, and accepted if the imaginary part is rounding."""
        fn = self._fn[f"eq_{i}"]
        with np.errstate(all="ignore"):
            try:
                x = fn(*[np.float64(p) for p in pv])
                if np.isfinite(x) and np.isreal(x):
                    return float(np.real(x))
                z = complex(fn(*[np.complex128(p) for p in pv]))
            except (TypeError, ValueError, OverflowError, ZeroDivisionError):
                z = complex("nan")
        if not (np.isfinite(z.real) and np.isfinite(z.imag)) or abs(z.imag) > 1e-12 * max(
                1.0, abs(z.real)):
            e = self._rec["equilibrium"][v]
            raise ModelError(f"{self.model.source}: equilibrium: {v} = {e} is not a finite "
                             f"real number at {_fmt(vals)} (= {z:.6g})")
        return z.real

    def check_defined(self, vals: dict, eq: dict) -> None:
        """Refuse an equilibrium where the right-hand side or its Jacobians are not finite,
        or which is not an equilibrium (``max|F(x*)| > 1e-8 (1 + |x*|)(1 + |J|)``).

        Evaluated on the right-hand sides as written (not simplified), so that
        ``r x (1 - x(t - tau)/K)`` at ``K = 0`` is refused even though its simplified
        Jacobian is finite.
        """
        n, m = len(self.model.variables), len(self._delay_fns)
        args = [np.float64(eq[v]) for v in self.model.variables] + [
            np.float64(vals[p]) for p in self.model.parameters]
        with np.errstate(all="ignore"):
            try:
                f = np.array([self._fn[f"chkF_{i}"](*args) for i in range(n)], complex)
                jv = self._matrix("chkJ", n, n * (m + 1), args, complex).ravel()
            except (ZeroDivisionError, ValueError, OverflowError, TypeError):
                f = np.array([complex("nan")] * n)
                jv = np.array([])
        eqs = ", ".join(f"{v} = {eq[v]:.6g}" for v in self.model.variables)
        bad = [i for i, z in enumerate(f) if not np.isfinite(z)]
        if bad:
            raise ModelError(f"{self.model.source}: equations[{bad[0]}]: the right-hand side "
                             f"is not defined at the equilibrium {eqs} for {_fmt(vals)} "
                             f"(= {f[bad[0]]})")
        if not np.all(np.isfinite(jv)):
            raise ModelError(f"{self.model.source}: the right-hand side is not differentiable "
                             f"at the equilibrium {eqs} for {_fmt(vals)} (a Jacobian entry is "
                             f"not finite)")
        scale = (1 + max(abs(a) for a in args[:n])) * (1 + (np.max(np.abs(jv)) if jv.size
                                                            else 0.0))
        res = float(np.max(np.abs(f)))
        if not res <= 1e-8 * scale:
            raise ModelError(f"{self.model.source}: equilibrium: {eqs} is not an equilibrium "
                             f"at {_fmt(vals)} (max |F| = {res:.3g})")

    def point(self, params=None, /, **kw) -> dict:
        """Values for ``cf`` (a mapping): the parameters, and the numeric equilibrium if any.

        The equilibrium is checked first (:meth:`check_defined`)."""
        vals = self.parameter_values(merge_params(params, kw))
        eq = self.solve_equilibrium(vals)
        self.check_defined(vals, eq)
        if self.equilibrium_kind == "numeric":
            vals.update({n: eq[v] for n, v in zip(self.equilibrium_names, self.model.variables)})
        return vals

    def equilibrium_block(self):
        """The equilibrium equations ``F(x_eq; p) = 0`` as a residual block (numeric case),
        for extending Hopf/fold defining systems; ``None`` when the equilibrium is symbolic."""
        if self.equilibrium_kind != "numeric":
            return None
        from ..bifurcation.blocks import EquationBlock

        names, params = self.equilibrium_names, self.model.parameters
        n = len(names)

        def args(v):
            return [float(v[x]) for x in names] + [float(v[p]) for p in params]

        def residual(v):
            return self._vector("F", n, args(v))

        def gradient(v):
            a = args(v)
            Jx = self._matrix("J", n, n, a)
            out = {x: Jx[:, j] for j, x in enumerate(names)}
            for k, p in enumerate(params):
                out[p] = self._vector(f"Fp_{k}", n, a)
            return out

        return EquationBlock("equilibrium", n, residual, gradient, tuple(names) + tuple(params))

    # ------------------------------------------------------------ output
    def __repr__(self):
        return (f"ModelDerivation({self.model.name!r}, equilibrium={self.equilibrium_kind} "
                f"({self.equilibrium_source}), det = {self.determinant})")

    def to_dict(self) -> dict:
        """The derivation as text; from the cache record's checked strings when it holds
        them (:func:`~ddecont.models.derivation_cache.record_text`: no sympy then), else
        printed from the symbolic derivation (the same strings)."""
        from .derivation_cache import record_text

        text = record_text(self._rec, getattr(self, "cache_key", None))
        if text is None:
            text = symbolic_text(self._symbolic)
        return {"model": self.model.name, "variables": list(self.model.variables),
                "parameters": dict(self.model.defaults),
                "delays": list(self._rec["model"]["delays"]),
                "equilibrium": dict(self._rec["equilibrium"]),
                "equilibrium_kind": self.equilibrium_kind,
                "equilibrium_source": self.equilibrium_source,
                "closed_form_status": self.closed_form_status,
                "equilibrium_message": self.equilibrium_message,
                "jacobians": dict(text["jacobians"]),
                "characteristic_matrix": text["characteristic_matrix"],
                "determinant": text["determinant"],
                "determinant_factored": text["determinant_factored"],
                "neutral_roots": _neutral_records(self.cf)}


def _neutral_records(cf) -> list:
    from ..characteristic_cache import CompiledCharacteristicFunction

    if isinstance(cf, CompiledCharacteristicFunction):  # the record's strings: no sympy
        return cf.to_dict()["neutral_roots"]
    return [r.to_dict() for r in cf.neutral_roots]


def symbolic_text(lin) -> dict:
    """The printed symbolic side of a linearisation (``ModelDerivation.to_dict``'s strings):
    ``jacobians`` as ``[[delay, rows], ...]`` in order, ``characteristic_matrix``,
    ``determinant``, ``determinant_factored``."""
    n = lin.matrix.shape[0]
    return {"jacobians": [[str(k), [[str(A[i, j]) for j in range(n)] for i in range(n)]]
                          for k, A in lin.jacobians.items()],
            "characteristic_matrix": [[str(lin.matrix[i, j]) for j in range(n)]
                                      for i in range(n)],
            "determinant": str(lin.determinant), "determinant_factored": str(lin.factored)}


def delay_matrices(d: ModelDerivation, vals: dict):
    """Numeric linearisation ``(A_0, [tau_k], [A_k])`` at ``vals`` (as from :meth:`ModelDerivation.point`).

    ``x'(t) = A_0 x(t) + sum_k A_k x(t - tau_k)``: the Jacobians ``d.jacobians``
    and their delays, evaluated by the derivation's generated functions.
    """
    args = [float(vals[p]) for p in d.cf.parameters]
    n = len(d.model.variables)
    A0, delays, mats = None, [], []
    for j, delayed in enumerate(d._rec["jacobians"]):
        A = d._matrix(f"A_{j}", n, n, args, complex)
        if not delayed:
            A0 = A
        else:
            delays.append(float(d._fn[f"tau_{j}"](*args)))
            mats.append(A)
    if A0 is None:
        A0 = np.zeros_like(mats[0])
    return A0, delays, mats

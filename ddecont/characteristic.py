"""Characteristic functions of linear retarded DDEs with constant delays.

A :class:`CharacteristicFunction` wraps one sympy expression ``f(lam; p)`` --
an entire function of ``lam`` that is a polynomial in ``lam`` and in
exponentials ``exp(-lam*tau_k)`` -- together with the *neutral roots* that a
symmetry of the model forces (returned by the symbolic layer with a proof),
and generates from it, never by hand:

* vectorised numpy callables for ``f``, ``df/dlam``, ``d2f/dlam2`` and
  ``df/dp`` for every parameter ``p`` (broadcasting over complex arrays of
  ``lam`` and over arrays of parameter values);
* an mpmath-evaluable form for high precision;
* the *deflated* function ``f(lam) / prod_n (lam - lam_n)**k_n`` with the
  neutral roots divided out;
* a computable radius ``rho`` such that every root with ``Re lam >= 0`` has
  ``|lam| <= rho`` (:meth:`CharacteristicFunction.modulus_bound`).

Parts, importable from here: ``characteristic_symbols`` (``lam``, :class:`NeutralRoot`,
:func:`exp_decomposition`), ``characteristic_coefficients`` (modulus bound, polynomial
coefficients), ``characteristic_derived`` (:func:`derived_function`, :func:`shifted_function`).

Conventions: ``lam`` is the stability exponent of perturbations
``~ exp(lam * t)``; a Hopf point has ``lam = i*omega`` with ``omega`` real and
of either sign (functions with complex coefficients, such as the swarm's
ring-state first harmonic, are not symmetric under ``omega -> -omega``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Callable, Mapping, Sequence

import numpy as np

from ._validation import check_finite
from .characteristic_coefficients import CoefficientMethods
from .characteristic_derived import SHIFT_PARAMETER, derived_function, shifted_function
from .characteristic_symbols import NeutralRoot, exp_decomposition, lam_symbol, lambdify_function

if TYPE_CHECKING:  # sympy and mpmath are imported where used: a warm cached path needs neither
    import sympy as sp

__all__ = ["CharacteristicFunction", "NeutralRoot", "LAM", "exp_decomposition", "merge_params",
           "derived_function", "shifted_function", "SHIFT_PARAMETER"]


def __getattr__(name):
    #: ``LAM``: the symbol every characteristic function uses for the stability exponent
    #: (created on first access, so that importing this module does not import sympy).
    if name == "LAM":
        return lam_symbol()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _is_mpf(v) -> bool:
    mp = sys.modules.get("mpmath")
    return mp is not None and isinstance(v, mp.mpf)


def merge_params(params, kw) -> dict:
    """One parameter mapping from the mapping form ``params`` and the keyword form ``kw``.

    Model parameters are a namespace of their own: engine entry points take
    them as one mapping (``params``), so that any identifier a model declares
    (``n``, ``sigma``, ``self``, ``cf``, ...) can be a parameter.  The keyword
    form is kept for callers whose parameter names are fixed (the swarm);
    keywords override mapping entries.
    """
    if params is None:
        return kw  # a fresh dict already (from the ** call)
    if not isinstance(params, Mapping):
        raise ValueError(f"parameters must be a mapping name -> value, got "
                         f"{type(params).__name__}")
    if not kw:
        return params  # read only: callers that change the result copy it first
    out = dict(params)
    out.update(kw)
    return out


@dataclass
class CharacteristicFunction(CoefficientMethods):
    """A characteristic function ``f(lam; p)`` with generated numerics.

    Parameters
    ----------
    expr : sympy.Expr
        The function, in the symbol :data:`LAM` (``lam``) and parameter symbols.
    parameters : sequence of str
        Names of the parameters, in the order used by positional calls.
    neutral_roots : sequence of NeutralRoot
        Roots forced by symmetries; divided out by :meth:`deflated`.
    name : str
        Human-readable label (e.g. ``"ring first harmonic (Eq. 6)"``).
    defaults : mapping
        Default parameter values (used when a keyword is omitted).
    real_coefficients : bool or None
        Whether ``f(conj(lam)) = conj(f(lam))`` (roots in conjugate pairs).
        Determined symbolically when ``None``.

    Notes
    -----
    Numeric callables are generated from ``expr`` by :func:`sympy.lambdify`
    with common-subexpression elimination; derivatives are sympy derivatives
    of ``expr``, so nothing is copied by hand.
    """

    expr: sp.Expr
    parameters: Sequence[str]
    neutral_roots: Sequence[NeutralRoot] = ()
    name: str = ""
    defaults: Mapping[str, float] = field(default_factory=dict)
    real_coefficients: bool | None = None

    def __post_init__(self):
        import sympy as sp

        LAM = lam_symbol()
        self.parameters = tuple(self.parameters)
        self.neutral_roots = tuple(self.neutral_roots)
        by_name = {s.name: s for s in self.expr.free_symbols}
        if LAM.name in by_name and by_name[LAM.name] != LAM:
            self.expr = self.expr.subs(by_name[LAM.name], LAM)
        self._syms = tuple(by_name.get(p, sp.Symbol(p)) for p in self.parameters)
        free = set(by_name) - {LAM.name}
        unknown = free - set(self.parameters)
        if unknown:
            raise ValueError(f"expression has symbols not among the parameters: {sorted(unknown)}")
        if self.real_coefficients is None:
            lam_r = sp.Symbol("lam_r", real=True)
            reals = {s: sp.Dummy(s.name, positive=True) for s in self._syms}
            e = self.expr.subs(reals).subs(LAM, lam_r)
            self.real_coefficients = bool(sp.simplify(sp.im(sp.expand_complex(e))) == 0)

    # ------------------------------------------------------------------ symbolic
    @property
    def lam(self) -> sp.Symbol:
        return lam_symbol()

    def symbol(self, name: str) -> sp.Symbol:
        import sympy as sp

        return sp.Symbol(name)

    @cached_property
    def dlam_expr(self) -> sp.Expr:
        import sympy as sp

        return sp.diff(self.expr, lam_symbol())

    @cached_property
    def d2lam_expr(self) -> sp.Expr:
        import sympy as sp

        return sp.diff(self.expr, lam_symbol(), 2)

    @property
    def neutral_root_labels(self) -> list[str]:
        """The neutral roots as strings (``str`` of the sympy values)."""
        return [str(n.value) for n in self.neutral_roots]

    @cached_property
    def delay_terms(self) -> dict:
        """``{delay: polynomial coefficient}`` (see :func:`exp_decomposition`)."""
        return exp_decomposition(self.expr)

    @cached_property
    def delays(self) -> tuple:
        """The distinct non-zero delays (sympy expressions in the parameters)."""
        return tuple(d for d in self.delay_terms if d != 0)

    # ------------------------------------------------------------------ numerics
    @property
    def parameter_symbols(self) -> tuple:
        """The sympy symbols of :attr:`parameters`, in order (the generated functions'
        arguments after ``lam``)."""
        return tuple(self._syms)

    @cached_property
    def _args(self):
        return (lam_symbol(),) + self._syms

    @cached_property
    def _f(self) -> Callable:
        return lambdify_function(self._args, self.expr, "numpy")

    @cached_property
    def _df(self) -> Callable:
        return lambdify_function(self._args, self.dlam_expr, "numpy")

    @cached_property
    def _d2f(self) -> Callable:
        return lambdify_function(self._args, self.d2lam_expr, "numpy")

    @cached_property
    def _dp(self) -> dict:
        return {p: lambdify_function(self._args, self.expr.diff(s), "numpy")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _dlam_dp(self) -> dict:
        return {p: lambdify_function(self._args, self.dlam_expr.diff(s), "numpy")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _mp(self) -> Callable:
        return lambdify_function(self._args, self.expr, "mpmath")

    @cached_property
    def _mp_df(self) -> Callable:
        return lambdify_function(self._args, self.dlam_expr, "mpmath")

    @cached_property
    def _mp_dp(self) -> dict:
        return {p: lambdify_function(self._args, self.expr.diff(s), "mpmath")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _neutral_num(self):
        return [(lambdify_function(self._syms, nr.value, "numpy"), nr.multiplicity)
                for nr in self.neutral_roots]

    @cached_property
    def _neutral_mp(self):
        return [(lambdify_function(self._syms, nr.value, "mpmath"), nr.multiplicity)
                for nr in self.neutral_roots]

    def param_values(self, params: Mapping, *, check: bool = True) -> tuple:
        """Order keyword parameters (filling defaults); finite reals or arrays."""
        vals = []
        for p in self.parameters:
            if p in params:
                v = params[p]
            elif p in self.defaults:
                v = self.defaults[p]
            else:
                raise ValueError(f"parameter {p!r} is required by {self.name or 'f'}")
            if check and np.ndim(v) == 0 and not _is_mpf(v):
                v = check_finite(p, v)
            vals.append(v)
        extra = set(params) - set(self.parameters)
        if extra:
            raise ValueError(f"unknown parameter(s) {sorted(extra)} for {self.name or 'f'}; "
                             f"expected {list(self.parameters)}")
        return tuple(vals)

    def _pv(self, params, kw, check: bool = True) -> tuple:
        return self.param_values(merge_params(params, kw), check=check)

    @staticmethod
    def _c(lam):
        return np.asarray(lam, dtype=complex)

    def __call__(self, lam, params=None, /, **kw):
        """``f(lam; p)``, vectorised over ``lam`` and parameter arrays.

        Parameters come as one mapping ``params`` (any names; what model code
        uses) and/or as keywords (fixed-name callers such as the swarm).  The
        other evaluation methods take them the same way.
        """
        return np.asarray(self._f(self._c(lam), *self._pv(params, kw)), dtype=complex)

    def dlam(self, lam, params=None, /, **kw):
        """``df/dlam``."""
        return np.asarray(self._df(self._c(lam), *self._pv(params, kw)), dtype=complex)

    def d2lam(self, lam, params=None, /, **kw):
        """``d^2 f / dlam^2``."""
        return np.asarray(self._d2f(self._c(lam), *self._pv(params, kw)), dtype=complex)

    def dparam(self, name: str, lam, params=None, /, **kw):
        """Partial derivative ``df/dp`` for the parameter ``name``."""
        if name not in self._dp:
            raise ValueError(f"unknown parameter {name!r}")
        return np.asarray(self._dp[name](self._c(lam), *self._pv(params, kw)), dtype=complex)

    def dlam_dparam(self, name: str, lam, params=None, /, **kw):
        """Mixed derivative ``d^2 f / (dlam dp)``."""
        return np.asarray(self._dlam_dp[name](self._c(lam), *self._pv(params, kw)),
                          dtype=complex)

    def mp(self, lam, params=None, /, **kw):
        """``f`` evaluated in mpmath at the current ``mpmath.mp.dps``.

        Parameters may be strings or mpmath numbers to keep full precision.
        """
        import mpmath

        vals = [mpmath.mpmathify(v) for v in self._pv(params, kw, check=False)]
        return self._mp(mpmath.mpmathify(lam), *vals)

    def mp_dlam(self, lam, params=None, /, **kw):
        import mpmath

        vals = [mpmath.mpmathify(v) for v in self._pv(params, kw, check=False)]
        return self._mp_df(mpmath.mpmathify(lam), *vals)

    def mp_dparam(self, name: str, lam, params=None, /, **kw):
        import mpmath

        vals = [mpmath.mpmathify(v) for v in self._pv(params, kw, check=False)]
        return self._mp_dp[name](mpmath.mpmathify(lam), *vals)

    # ------------------------------------------------- unchecked positional fast path
    def values(self, params=None, /, **kw) -> tuple:
        """Checked positional parameter tuple for the ``fast_*`` methods."""
        return self._pv(params, kw)

    def fast(self, lam, values: tuple):
        """``f`` without argument checking: ``values`` from :meth:`values` (hot loops only)."""
        return self._f(lam, *values)

    def fast_dlam(self, lam, values: tuple):
        """``df/dlam`` without argument checking."""
        return self._df(lam, *values)

    def fast_dparam(self, name: str, lam, values: tuple):
        """``df/dp`` without argument checking."""
        return self._dp[name](lam, *values)

    def fast_dlam_dparam(self, name: str, lam, values: tuple):
        """``d^2 f/(dlam dp)`` without argument checking."""
        return self._dlam_dp[name](lam, *values)

    # ------------------------------------------------------------ neutral roots
    def neutral_arrays(self, params=None, /, **kw) -> list[tuple[np.ndarray, int]]:
        """Neutral roots for array-valued parameters: ``[(complex ndarray, multiplicity), ...]``."""
        vals = [np.asarray(v, dtype=float) for v in self._pv(params, kw, check=False)]
        return [(np.asarray(fn(*vals), dtype=complex) + np.zeros(np.broadcast(*vals).shape), k)
                for fn, k in self._neutral_num]

    def neutral(self, params=None, /, **kw) -> list[tuple[complex, int]]:
        """Numeric neutral roots ``[(lam_n, multiplicity), ...]`` at these parameters."""
        vals = self._pv(params, kw)
        return [(complex(fn(*vals)), k) for fn, k in self._neutral_num]

    def mp_neutral(self, params=None, /, **kw) -> list:
        import mpmath

        vals = [mpmath.mpmathify(v) for v in self._pv(params, kw, check=False)]
        return [(mpmath.mpc(fn(*vals)), k) for fn, k in self._neutral_mp]

    def deflated(self, lam, params=None, /, **kw):
        """``f(lam) / prod (lam - lam_n)**k_n`` with neutral roots divided out."""
        lam = self._c(lam)
        params = merge_params(params, kw)
        out = self(lam, params)
        for ln, k in self.neutral(params):
            out = out / (lam - ln) ** k
        return out

    def deflated_logderivative(self, lam, params=None, /, **kw):
        """``g'/g`` of the deflated function ``g``: ``f'/f - sum k_n/(lam - lam_n)``."""
        lam = self._c(lam)
        params = merge_params(params, kw)
        out = self.dlam(lam, params) / self(lam, params)
        for ln, k in self.neutral(params):
            out = out - k / (lam - ln)
        return out

    # ---------------------------------------------------------------- repr/json
    def __repr__(self) -> str:
        nr = ", ".join(str(r.value) for r in self.neutral_roots) or "none"
        return (f"CharacteristicFunction({self.name!r}, parameters={list(self.parameters)}, "
                f"delays={[str(d) for d in self.delays]}, neutral_roots=[{nr}])")

    def to_dict(self) -> dict:
        return {"name": self.name, "characteristic": str(self.expr),
                "parameters": list(self.parameters),
                "neutral_roots": [r.to_dict() for r in self.neutral_roots],
                "delays": [str(d) for d in self.delays]}

    def shifted(self, name: str) -> "CharacteristicFunction":
        """``g(mu; p, x) = f(mu + x; p)`` (the extra parameter ``x`` called ``name``, the
        neutral roots ``lam_n - x``) from this function's own numerics (see
        :mod:`ddecont.characteristic_shift`; its sympy form is built on demand)."""
        from .characteristic_shift import NumericShift

        return NumericShift(self, name)

    @classmethod
    def from_string(cls, text: str, parameters: Sequence[str], **kw) -> "CharacteristicFunction":
        """Build from a string in ``lam`` and the parameters.

        The text is untrusted: it is read by
        :func:`ddecont.symbolic.grammar.parse_expression_safe` (numbers, the
        parameters, ``lam``, ``pi``, ``E``, ``I``, whitelisted functions,
        arithmetic and powers; nothing is executed).  Raises
        :class:`~ddecont.symbolic.grammar.ExpressionError` (a ``ValueError``).
        """
        import sympy as sp

        from .symbolic.grammar import parse_expression_safe

        syms = {p: sp.Symbol(p) for p in parameters} | {"lam": lam_symbol()}
        expr = parse_expression_safe(text, syms, where="characteristic function")
        return cls(expr, parameters, **kw)

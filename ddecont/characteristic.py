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

Conventions: ``lam`` is the stability exponent of perturbations
``~ exp(lam * t)``; a Hopf point has ``lam = i*omega`` with ``omega`` real and
of either sign (functions with complex coefficients, such as the swarm's
ring-state first harmonic, are not symmetric under ``omega -> -omega``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Callable, Mapping, Sequence

import numpy as np

from ._validation import check_finite

if TYPE_CHECKING:  # sympy and mpmath are imported where used: a warm cached path needs neither
    import sympy as sp

__all__ = ["CharacteristicFunction", "NeutralRoot", "LAM", "exp_decomposition", "merge_params",
           "derived_function", "shifted_function", "SHIFT_PARAMETER"]


@lru_cache(maxsize=None)
def _lam_symbol():
    import sympy as sp

    return sp.Symbol("lam")


def __getattr__(name):
    #: ``LAM``: the symbol every characteristic function uses for the stability exponent
    #: (created on first access, so that importing this module does not import sympy).
    if name == "LAM":
        return _lam_symbol()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _is_mpf(v) -> bool:
    mp = sys.modules.get("mpmath")
    return mp is not None and isinstance(v, mp.mpf)


@dataclass(frozen=True)
class NeutralRoot:
    """A root forced by a symmetry, valid for all parameter values.

    Attributes
    ----------
    value : sympy.Expr
        The root as an expression in the parameters (e.g. ``-I*sqrt(a/m)``).
    multiplicity : int
        How many times it is divided out.
    reason : str
        The symmetry responsible (translation, rotation, ...).
    """

    value: sp.Expr
    multiplicity: int = 1
    reason: str = ""

    def to_dict(self) -> dict:
        return {"value": str(self.value), "multiplicity": self.multiplicity,
                "reason": self.reason}


def exp_decomposition(expr: sp.Expr, lam: sp.Symbol | None = None):
    """Split ``expr`` into ``sum_k c_k(lam) * exp(-lam * d_k)``.

    Every ``exp`` atom must have an argument affine in ``lam``:
    ``exp(-d*lam + c) = exp(c) * exp(-d*lam)``.  Products of exponentials
    combine their delays.  Returns a dict ``{d_k: c_k}`` with ``d_k`` sympy
    expressions in the parameters (``0`` for the undelayed part) and ``c_k``
    polynomials in ``lam`` whose coefficients may be complex expressions in
    the parameters (including the constant factors ``exp(c)``).

    Raises
    ------
    ValueError
        If an exponential is not of that form (the function is then not the
        characteristic function of a DDE with constant delays).
    """
    import sympy as sp

    lam = _lam_symbol() if lam is None else lam
    expr = sp.expand(expr, power_exp=True, mul=True, multinomial=True)
    terms = sp.Add.make_args(expr)
    out: dict = {}
    for term in terms:
        delay = sp.Integer(0)
        coeff = sp.Integer(1)
        for factor in sp.Mul.make_args(term):
            base, ex = factor.as_base_exp()
            if isinstance(factor, sp.exp) or base == sp.E:
                arg = factor.args[0] if isinstance(factor, sp.exp) else ex
                arg = sp.expand(arg)
                d = -arg.coeff(lam, 1)
                rest = sp.simplify(arg + d * lam)
                if rest.has(lam):
                    raise ValueError(f"exponential {factor} is not affine in {lam}")
                delay += d
                coeff *= sp.exp(rest)
            elif isinstance(base, sp.exp) and ex.is_Integer:
                arg = sp.expand(base.args[0] * ex)
                d = -arg.coeff(lam, 1)
                delay += d
                coeff *= sp.exp(sp.simplify(arg + d * lam))
            else:
                coeff *= factor
        delay = sp.simplify(delay)
        out[delay] = out.get(delay, 0) + coeff
    return {d: sp.expand(c) for d, c in out.items()}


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


def derived_function(cf, key: str, build: Callable[[], object]):
    """``build()``, computed once per characteristic function ``cf`` and ``key``.

    The one cache of functions derived from a characteristic function (shifted
    functions for counts right of a line, and the like): stored on ``cf`` itself,
    so it lives exactly as long as ``cf`` (no global table keyed by ``id``).
    """
    memo = cf.__dict__.setdefault("_derived_memo", {})
    if key not in memo:
        memo[key] = build()
    return memo[key]


#: Name of the shift parameter ``x`` of :func:`shifted_function`.
SHIFT_PARAMETER = "_re_shift"


def shifted_function(cf) -> "CharacteristicFunction":
    """``g(mu; p, x) = f(mu + x; p)``, ``x`` the parameter :data:`SHIFT_PARAMETER`.

    Built once per ``cf`` (:func:`derived_function`) by :meth:`CharacteristicFunction.shifted`:
    the neutral roots become ``lam_n - x``.  Counts of ``g`` are counts of ``f`` right of
    ``Re lam = x``; the modulus bound of ``g`` at ``x = -sigma`` bounds the roots of ``f``
    with ``Re lam >= -sigma`` about ``-sigma``.
    """
    return derived_function(cf, "shifted:" + SHIFT_PARAMETER,
                            lambda: cf.shifted(SHIFT_PARAMETER))


def _lambdify(args, expr, module):
    import sympy as sp

    return sp.lambdify(args, expr, modules=module, cse=True)


@dataclass
class CharacteristicFunction:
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

        LAM = _lam_symbol()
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
        return _lam_symbol()

    def symbol(self, name: str) -> sp.Symbol:
        import sympy as sp

        return sp.Symbol(name)

    @cached_property
    def dlam_expr(self) -> sp.Expr:
        import sympy as sp

        return sp.diff(self.expr, _lam_symbol())

    @cached_property
    def d2lam_expr(self) -> sp.Expr:
        import sympy as sp

        return sp.diff(self.expr, _lam_symbol(), 2)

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
    @cached_property
    def _args(self):
        return (_lam_symbol(),) + self._syms

    @cached_property
    def _f(self) -> Callable:
        return _lambdify(self._args, self.expr, "numpy")

    @cached_property
    def _df(self) -> Callable:
        return _lambdify(self._args, self.dlam_expr, "numpy")

    @cached_property
    def _d2f(self) -> Callable:
        return _lambdify(self._args, self.d2lam_expr, "numpy")

    @cached_property
    def _dp(self) -> dict:
        return {p: _lambdify(self._args, self.expr.diff(s), "numpy")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _dlam_dp(self) -> dict:
        return {p: _lambdify(self._args, self.dlam_expr.diff(s), "numpy")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _mp(self) -> Callable:
        return _lambdify(self._args, self.expr, "mpmath")

    @cached_property
    def _mp_df(self) -> Callable:
        return _lambdify(self._args, self.dlam_expr, "mpmath")

    @cached_property
    def _mp_dp(self) -> dict:
        return {p: _lambdify(self._args, self.expr.diff(s), "mpmath")
                for p, s in zip(self.parameters, self._syms)}

    @cached_property
    def _neutral_num(self):
        return [(_lambdify(self._syms, nr.value, "numpy"), nr.multiplicity)
                for nr in self.neutral_roots]

    @cached_property
    def _neutral_mp(self):
        return [(_lambdify(self._syms, nr.value, "mpmath"), nr.multiplicity)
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

    # ------------------------------------------------------- root-modulus bound
    @cached_property
    def bound_expressions(self):
        """Coefficient expressions behind :meth:`modulus_bound`: ``(lead, delayed, delays)``.

        ``lead``: coefficients of the undelayed polynomial c_0(lam), highest
        first; ``delayed``: one such list per non-zero delay; ``delays``: the
        delays, in the same order.

        Raises
        ------
        ValueError
            If the function has no undelayed part or is not retarded.
        """
        import sympy as sp

        terms = self.delay_terms
        if 0 not in terms:
            raise ValueError(f"{self.name or 'f'} has no undelayed part; not a retarded DDE")

        def coeffs(c):
            return sp.Poly(c, _lam_symbol()).all_coeffs()

        lead = coeffs(terms[0])
        delayed = [coeffs(c) for d, c in terms.items() if d != 0]
        degs = [len(c) - 1 for c in delayed]
        if degs and max(degs) >= len(lead) - 1:
            raise ValueError(
                f"{self.name or 'f'} is not retarded: a delayed term has degree {max(degs)} "
                f">= {len(lead) - 1}, the degree of the undelayed part")
        return lead, delayed, [d for d in terms if d != 0]

    @cached_property
    def _bound_parts(self):
        """Numeric coefficient callables for :meth:`modulus_bound` (see :attr:`bound_expressions`)."""
        lead, delayed, delays = self.bound_expressions
        num = lambda e: _lambdify(self._syms, e, "numpy")  # noqa: E731
        return [num(c) for c in lead], [[num(c) for c in cs] for cs in delayed], \
            [num(d) for d in delays]

    @cached_property
    def polynomial_coefficient_expressions(self) -> list:
        """Coefficients (highest degree first) of ``f`` as a polynomial in ``lam``.

        Raises
        ------
        ValueError
            If ``f`` is not a polynomial in ``lam`` (a delayed term).
        """
        import sympy as sp

        e = sp.expand(self.expr)
        if e.has(sp.exp):
            raise ValueError(f"{self.name or 'f'} has delayed terms; not a polynomial")
        return sp.Poly(e, _lam_symbol()).all_coeffs()

    @cached_property
    def _poly_coeffs(self) -> list:
        import sympy as sp  # no CSE: the coefficients are short

        return [sp.lambdify(self._syms, c, "numpy") for c in self.polynomial_coefficient_expressions]

    def polynomial_coefficient_functions(self) -> list:
        """Numpy callables ``c_j(*params)`` of ``f = sum_j c_j lam^(n-j)`` (highest first).

        Raises
        ------
        ValueError
            If ``f`` is not a polynomial in ``lam``.
        """
        return list(self._poly_coeffs)

    def modulus_bound(self, params=None, /, **kw) -> float:
        """Radius ``rho``: every root with ``Re lam >= 0`` has ``|lam| <= rho``.

        Writing ``f = c_0(lam) + sum_k c_k(lam) exp(-lam d_k)`` with
        ``deg c_k < deg c_0 = n`` (retarded) and ``d_k >= 0``, on
        ``Re lam >= 0`` one has ``|exp(-lam d_k)| <= 1`` and so::

            |f| >= |a_n| |lam|^n - sum_{j<n} b_j |lam|^j,
            b_j = |a_j| + sum_k |c_{k,j}|,

        which is positive for ``|lam| > rho``, the unique positive root of the
        right-hand side (Cauchy).  The neutral roots, being roots, also obey it.

        Raises
        ------
        ValueError
            If a delay is negative at these parameters.
        """
        lead, delayed, delay_fns = self._bound_parts
        vals = self._pv(params, kw)
        for dfn in delay_fns:
            d = complex(dfn(*vals))
            if abs(d.imag) > 1e-12 * max(1.0, abs(d.real)) or d.real < 0:
                raise ValueError(f"delay {d} of {self.name or 'f'} is not a non-negative real")
        n = len(lead) - 1
        a = [abs(complex(fn(*vals))) for fn in lead]
        b = np.array(a[1:], dtype=float)  # degrees n-1 .. 0
        for c in delayed:
            cabs = [abs(complex(fn(*vals))) for fn in c]
            # align by degree: c has degree len(c)-1 < n
            b[n - len(cabs):] += cabs
        an = a[0]
        if an == 0:
            raise ValueError(f"leading coefficient of {self.name or 'f'} vanishes")
        # positive root of an x^n - sum b_j x^j: unique (Descartes); bracket and bisect.
        poly = np.concatenate(([an], -b))
        roots = np.roots(poly)
        real = [r.real for r in roots if abs(r.imag) <= 1e-9 * max(1, abs(r)) and r.real > 0]
        rho = max(real) if real else 0.0
        # guard against roundoff: inflate slightly and check the inequality holds
        rho = rho * (1 + 1e-9) + 1e-12
        x = rho
        while an * x**n - sum(bj * x ** (n - 1 - j) for j, bj in enumerate(b)) <= 0:
            x *= 1.01
        return float(x)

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
        """``g(mu; p, x) = f(mu + x; p)`` with the extra parameter ``x`` called ``name``.

        The neutral roots become ``lam_n - x``.  (A cached function returns the
        cached shifted function; see :mod:`ddecont.characteristic_cache`.)
        """
        import sympy as sp

        x = sp.Symbol(name)
        return CharacteristicFunction(
            self.expr.subs(self.lam, self.lam + x), tuple(self.parameters) + (name,),
            [NeutralRoot(n.value - x, n.multiplicity, n.reason) for n in self.neutral_roots],
            name=f"{self.name} shifted", defaults=dict(self.defaults),
            real_coefficients=self.real_coefficients)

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

        syms = {p: sp.Symbol(p) for p in parameters} | {"lam": _lam_symbol()}
        expr = parse_expression_safe(text, syms, where="characteristic function")
        return cls(expr, parameters, **kw)

"""User DDE models with constant delays, from sympy or from a TOML file.

A model is ``x_i'(t) = F_i(x(t), x(t - tau_1), ..., x(t - tau_m); p)``, written
in ``x(t)`` / ``x(t - tau)`` notation.  The minimal TOML file::

    variables = ["x", "v"]
    parameters = { zeta = 0.1, k = 0.5, tau = 1.0 }
    equations = ["v(t)", "-2*zeta*v(t) - x(t) - k*x(t - tau)"]   # dx/dt, dv/dt
    equilibrium = { x = 0.0, v = 0.0 }                             # optional

Optional keys (extensions):

* ``equilibrium`` values may be numbers or expressions in the parameters
  (``{ x = "K" }``).  Values that make every right-hand side vanish
  identically are used symbolically; otherwise they are a starting guess for
  a numeric solution at every parameter point.
* ``equilibrium_guess = { x = 1.0 }``: when ``equilibrium`` is absent, the
  closed-form equilibrium nearest this guess (default: the origin) at the
  default parameters is used; if sympy finds none (or is not tried, or takes
  longer than :data:`SOLVE_TIMEOUT` seconds: :mod:`.closed_form` states the
  rule), the equilibrium equations are solved numerically
  (``scipy.optimize.root``) from the guess at each parameter point, and the
  derivation's ``closed_form_status`` and ``equilibrium_message`` say so.
* ``neutral_roots = ["0", { value = "-I*w", multiplicity = 1, reason = "..." }]``:
  roots forced by a symmetry, proved symbolically and divided out of every
  count.  ``lam = 0`` is added automatically when it is a root for all
  parameter values (a continuous family of equilibria, e.g. translation).
* ``name = "..."``, ``description = "..."``.

Delays are read from the ``x(t - d)`` terms (several allowed); each ``d``
must be an expression in the parameters, positive at their values.

Model files are data, never code.  Every expression is read by
:func:`ddecont.symbolic.grammar.parse_expression_safe`: numbers, the declared
names, ``t``, ``pi``, ``E``, ``I``, the functions ``exp log sqrt sin cos tan
sinh cosh tanh asin acos atan atan2 Abs abs sign Heaviside Min Max re im
conjugate``, ``+ - * / ** ^`` and calls ``x(t - expr)`` of the variables;
anything else (attributes, strings, lambdas, other names...) is refused, as
are texts over 20000 characters and exponents over 1000 in magnitude.
Variables and parameters may not be named like those functions and constants,
nor ``t``, ``lam``, ``omega``, ``oo``.  At every parameter point the
equilibrium must be finite and real, and the right-hand side and its Jacobians
finite there.  At most :data:`MAX_VARIABLES` variables.  A model without
delays is an ODE; its characteristic function is a polynomial.
"""

from __future__ import annotations

from .._validation import check_finite
from .closed_form import SOLVE_MAX_NONPOLYNOMIAL, SOLVE_TIMEOUT  # noqa: F401 -- re-exported
from .linearization import ModelDerivation
from .parse import ModelError, check_name, parse_expression, split_states

__all__ = ["DDEModel", "ModelError", "ModelDerivation"]

_KEYS = ("variables", "parameters", "equations", "equilibrium", "equilibrium_guess",
         "neutral_roots", "name", "description")
#: Largest number of variables: the symbolic characteristic determinant (Berkowitz,
#: then a simplification of every coefficient) grows combinatorially -- about a minute at
#: 6-8 variables on one core -- so larger systems are refused rather than left to hang.
MAX_VARIABLES = 8


def _load_toml(text: str, source: str) -> dict:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{source}: invalid TOML: {exc}") from None


def _constructor_args(data, source: str):
    """``(args, kwargs)`` of :class:`DDEModel` from a parsed TOML table (keys checked)."""
    if not isinstance(data, dict):
        raise ModelError(f"{source}: expected a table")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise ModelError(f"{source}: unknown key {unknown[0]!r} (expected one of "
                         f"{', '.join(_KEYS)})")
    for key in ("variables", "parameters", "equations"):
        if key not in data:
            raise ModelError(f"{source}: missing key {key!r}")
    return ((data["variables"], data["equations"], data["parameters"], data.get("equilibrium")),
            dict(neutral_roots=data.get("neutral_roots", ()),
                 equilibrium_guess=data.get("equilibrium_guess"), name=data.get("name", ""),
                 description=data.get("description", "")))


class DDEModel:
    """A system of DDEs with constant delays and one equilibrium.

    Parameters
    ----------
    variables : sequence of str
        Names of the state variables ``x_1, ..., x_n``.
    equations : sequence of str or sympy.Expr
        Right-hand sides ``dx_i/dt``, in ``x(t)`` and ``x(t - tau)`` notation
        (``sympy.Function("x")(t - tau)`` with ``t = sympy.Symbol("t")``).
    parameters : mapping
        ``{name: value}``: every parameter with its default value.
    equilibrium : mapping, optional
        ``{variable: number or expression in the parameters}``.
    neutral_roots : sequence, optional
        Strings or mappings ``{value, multiplicity, reason}`` (see module doc).
    equilibrium_guess : mapping, optional
    name, description : str
    source : str
        Where the model came from (prefix of error messages).

    Raises
    ------
    ModelError
        Naming the problem and its place (``equations[1]: unknown symbol 'q'``).
    """

    def __init__(self, variables, equations, parameters, equilibrium=None, *,
                 neutral_roots=(), equilibrium_guess=None, name: str = "",
                 description: str = "", source: str = "model"):
        self.source = str(source)
        try:
            self._build(variables, equations, parameters, equilibrium, neutral_roots,
                        equilibrium_guess, name, description)
        except ModelError as exc:
            raise ModelError(f"{self.source}: {exc}") from None

    # ------------------------------------------------------------ construction
    @classmethod
    def from_string(cls, text: str, source: str = "<string>") -> "DDEModel":
        """Build from the text of a TOML model file."""
        return cls._from_text(text, source, None)

    @classmethod
    def from_toml(cls, path) -> "DDEModel":
        """Build from a TOML model file (the derivation is cached, keyed by its content)."""
        try:
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
        except OSError as exc:
            raise ModelError(f"{path}: cannot read the model file ({exc.strerror})") from None
        import os
        return cls._from_text(text, str(path), os.path.splitext(os.path.basename(str(path)))[0])

    @classmethod
    def _from_text(cls, text: str, source: str, default_name: str | None) -> "DDEModel":
        """The model of a file's ``text``; named ``default_name`` when it gives no name.

        With a derivation cached for this text (:mod:`.derivation_cache`) the model is
        built from the record and its equations are parsed only when first needed."""
        from .derivation_cache import lookup, source_key

        key = source_key(text, default_name)
        rec = lookup(key)
        if rec is not None:
            model, m = cls.__new__(cls), rec["model"]
            model.source, model._pending = str(source), (text, default_name)
            model.variables, model.parameters = tuple(m["variables"]), tuple(m["parameters"])
            model.defaults = {p: m["defaults"][p] for p in model.parameters}
            model.name, model.description = m["name"], m["description"]
        else:
            model = cls.from_dict(_load_toml(text, source), source)
            if model.name == "model" and default_name:
                model.name = default_name
        model._cache = (key, rec)
        return model

    _LAZY = frozenset({"equations", "delays", "equilibrium_given", "equilibrium_guess",
                       "_funcs", "_psyms", "neutral_input"})

    def __getattr__(self, attr):
        # a model read from the cache parses its file (sympy) on first need
        if attr not in DDEModel._LAZY or self.__dict__.get("_pending") is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {attr!r}")
        self.parse()
        return getattr(self, attr)

    def parse(self) -> None:
        """Parse the file of a model read from the cache (done on first need; a no-op
        for a model built otherwise)."""
        pending = self.__dict__.pop("_pending", None)
        if pending is None:
            return
        text, default_name = pending
        args, kw = _constructor_args(_load_toml(text, self.source), self.source)
        try:
            self._build(*args, *kw.values())
        except ModelError as exc:
            raise ModelError(f"{self.source}: {exc}") from None
        if self.name == "model" and default_name:
            self.name = default_name

    @classmethod
    def from_dict(cls, data: dict, source: str = "model") -> "DDEModel":
        """Build from a parsed TOML table."""
        args, kw = _constructor_args(data, source)
        return cls(*args, **kw, source=source)

    def _build(self, variables, equations, parameters, equilibrium, neutral_roots, guess,
               name, description):
        import sympy as sp

        if isinstance(variables, str) or not isinstance(variables, (list, tuple)) or not variables:
            raise ModelError("variables: expected a non-empty list of names")
        self.variables = tuple(check_name(v if isinstance(v, str) else getattr(v, "__name__", v),
                                          f"variables[{i}]") for i, v in enumerate(variables))
        if len(self.variables) > MAX_VARIABLES:
            raise ModelError(f"variables: {len(self.variables)} variables; at most "
                             f"{MAX_VARIABLES} are supported (the symbolic characteristic "
                             f"determinant grows combinatorially with their number)")
        if len(set(self.variables)) != len(self.variables):
            raise ModelError(f"variables: names repeat in {list(self.variables)}")
        if not isinstance(parameters, dict):
            raise ModelError("parameters: expected a table {name = value, ...}")
        self.defaults = {}
        for p, v in parameters.items():
            check_name(p, f"parameters.{p}")
            if p in self.variables:
                raise ModelError(f"parameters.{p}: {p!r} is also a variable")
            try:
                self.defaults[p] = check_finite(p, v)
            except ValueError as exc:
                raise ModelError(f"parameters.{p}: {exc}") from None
        self.parameters = tuple(self.defaults)
        self.name = str(name or "model")
        self.description = str(description)
        self._funcs = {v: sp.Function(v) for v in self.variables}
        self._psyms = {p: sp.Symbol(p) for p in self.parameters}
        if isinstance(equations, str) or not isinstance(equations, (list, tuple)):
            raise ModelError("equations: expected a list of right-hand sides")
        if len(equations) != len(self.variables):
            raise ModelError(f"equations: {len(equations)} equation(s) for "
                             f"{len(self.variables)} variable(s) {list(self.variables)}")
        syms = {**self._psyms}
        self.equations, delays = [], set()
        for i, e in enumerate(equations):
            where = f"equations[{i}]"
            expr = parse_expression(e, where, self._funcs, syms)
            expr = self._normalise(expr)
            delays |= split_states(expr, where, self._funcs, self._psyms_defaults())
            self.equations.append(expr)
        self.delays = tuple(sorted(delays, key=lambda d: (float(sp.N(d.subs(
            self._psyms_defaults()))), str(d))))
        self._equilibrium_input(equilibrium, guess)
        self.neutral_input = list(neutral_roots) if isinstance(neutral_roots, (list, tuple)) \
            else None
        if self.neutral_input is None:
            raise ModelError("neutral_roots: expected a list")

    @property
    def delay_labels(self) -> tuple:
        """The delays as text (``str`` of each of :attr:`delays`, in order); a model read
        from the cache answers from its record, without parsing the file."""
        rec = self.__dict__.get("_cache", (None, None))[1]
        if rec is not None and self.__dict__.get("_pending") is not None:
            return tuple(rec["model"]["delays"])
        return tuple(str(d) for d in self.delays)

    def _psyms_defaults(self) -> dict:
        return {self._psyms[p]: v for p, v in self.defaults.items()}

    def _normalise(self, expr):
        """Map symbols and functions of a user sympy expression onto the model's, by name."""
        from .parse import T

        rep = {s: (T if s.name == "t" else self._psyms.get(s.name, s)) for s in expr.free_symbols}
        expr = expr.xreplace(rep)
        from sympy.core.function import AppliedUndef
        return expr.replace(lambda e: isinstance(e, AppliedUndef) and e.func.__name__ in self._funcs,
                            lambda e: self._funcs[e.func.__name__](*e.args))

    def _equilibrium_input(self, equilibrium, guess):
        import sympy as sp

        self.equilibrium_given = None
        if equilibrium is not None:
            self.equilibrium_given = self._state_table(equilibrium, "equilibrium", full=True)
        self.equilibrium_guess = {v: sp.Integer(0) for v in self.variables}
        if guess is not None:
            self.equilibrium_guess.update(self._state_table(guess, "equilibrium_guess",
                                                            full=False))

    def _state_table(self, table, key, full):
        if not isinstance(table, dict):
            raise ModelError(f"{key}: expected a table {{variable = value, ...}}")
        out = {}
        for v, val in table.items():
            if v not in self.variables:
                raise ModelError(f"{key}.{v}: {v!r} is not a variable {list(self.variables)}")
            out[v] = self._normalise(parse_expression(val, f"{key}.{v}", self._funcs,
                                                      self._psyms, allow_states=False))
        missing = [v for v in self.variables if v not in out]
        if full and missing:
            raise ModelError(f"{key}: no value for variable(s) {missing}")
        return out

    # ------------------------------------------------------------ state symbols
    def state_symbols(self):
        """``(current, delayed, rhs)``: symbols for ``x(t)``, ``{d: symbols of x(t - d)}``
        and the right-hand sides written in them."""
        import sympy as sp

        from .parse import T

        cur = [sp.Symbol(f"{v}__now") for v in self.variables]
        delayed = {d: [sp.Symbol(f"{v}__lag{k}") for v in self.variables]
                   for k, d in enumerate(self.delays)}
        rep = {}
        for j, v in enumerate(self.variables):
            rep[self._funcs[v](T)] = cur[j]
            for d, syms in delayed.items():
                rep[self._funcs[v](T - d)] = syms[j]
        rhs = []
        for e in self.equations:
            e2 = e.xreplace(rep)
            for f in e2.atoms(sp.Function):
                if f.func.__name__ in self._funcs:  # t - d written differently
                    d = sp.expand(T - f.args[0])
                    k = [kk for kk, dd in enumerate(self.delays) if sp.simplify(dd - d) == 0][0]
                    e2 = e2.xreplace({f: delayed[self.delays[k]][self.variables.index(
                        f.func.__name__)]})
            rhs.append(e2)
        return cur, delayed, rhs

    def closed_form(self, timeout: float = SOLVE_TIMEOUT):
        """The :class:`~ddecont.models.closed_form.ClosedForm` of ``F(x*, ..., x*) = 0``:
        sympy's real closed-form solutions and a status saying what happened.

        Computed once per model (the first call's ``timeout`` applies) and, for a model
        file, cached on disk: see :mod:`ddecont.models.closed_form` for the rule (systems
        of several variables that are not polynomial in the states are skipped; sympy
        otherwise runs in a child process killed after ``timeout`` seconds).
        """
        from .closed_form import closed_form

        return self.memo("closed_form", lambda: closed_form(self, timeout))

    def closed_form_equilibria(self, timeout: float = SOLVE_TIMEOUT):
        """Real closed-form solutions of ``F(x*, ..., x*) = 0`` by sympy, ``[{variable:
        expression}]``, or ``None`` (none found, skipped, or not within ``timeout``
        seconds: :meth:`closed_form` says which)."""
        return self.closed_form(timeout).solutions

    def memo(self, key: str, build):
        """``build()``, computed once per model and ``key`` and kept on the model.

        The one place where functions derived from a model (its derivation, vector
        field, Taylor coefficients, lambdified delays, ...) are cached, so that
        other modules never set private attributes on it.
        """
        store = self.__dict__.setdefault("_memo", {})
        if key not in store:
            store[key] = build()
        return store[key]

    def derive(self) -> ModelDerivation:
        """Linearise, form ``Delta(lam)`` and its determinant: see :func:`derivation.derive`."""
        if getattr(self, "_derivation", None) is None:
            from .derivation_cache import model_derivation

            key, rec = getattr(self, "_cache", (None, None))
            try:
                self._derivation = model_derivation(self, key, rec)
            except ModelError as exc:
                raise ModelError(f"{self.source}: {exc}") from None
        return self._derivation

    @property
    def characteristic(self):
        """The :class:`~ddecont.characteristic.CharacteristicFunction` of the equilibrium."""
        return self.derive().cf

    def point(self, params=None, /, **kw) -> dict:
        """All values the characteristic function needs at these parameters (see derivation);
        ``params`` a mapping ``{name: value}``."""
        return self.derive().point(params, **kw)

    def __repr__(self):
        return (f"DDEModel({self.name!r}, variables={list(self.variables)}, "
                f"parameters={self.defaults}, delays={[str(d) for d in self.delays]})")

    def to_dict(self) -> dict:
        return {"name": self.name, "variables": list(self.variables),
                "parameters": dict(self.defaults),
                "equations": [str(e) for e in self.equations],
                "delays": [str(d) for d in self.delays],
                "equilibrium": None if self.equilibrium_given is None else
                {k: str(v) for k, v in self.equilibrium_given.items()}}

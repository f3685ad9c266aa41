"""A :class:`~ddecont.models.file.DDEModel` as plain numeric callables (for periodic orbits).

The model ``x'(t) = F(x(t), x(t - tau_1), ..., x(t - tau_m); p)`` becomes

* ``f(x, y_1, ..., y_m, p)`` -- the right-hand side, vectorised: ``x`` and every
  ``y_k`` have shape ``(n, M)`` (``M`` evaluation points), the result ``(n, M)``;
* ``jacobians(x, ys, p)`` -- ``[dF/dx, dF/dy_1, ..., dF/dy_m]``, each ``(M, n, n)``;
* ``dfdp(x, ys, p, j)`` -- ``dF/dp_j`` at fixed states, ``(n, M)`` (explicit
  parameter dependence only; the dependence through the delays is separate);
* ``delays(p)`` and ``delay_gradients(p)`` -- ``tau_k(p)`` and ``dtau_k/dp_j``.

Parameters travel as one float vector in the model's parameter order, never as
keyword arguments (a parameter may be named like a keyword of the engine).  All
callables are generated from the model's sympy equations (``state_symbols``) as
``sympy.lambdify`` prints them; nothing is written by hand.  For a model file they are
cached with it (:mod:`ddecont.models.function_cache`, entry ``model/vector-field``):
a warm vector field parses, differentiates and simplifies nothing.
"""

from __future__ import annotations

import numpy as np

__all__ = ["VectorField", "vector_field"]


def _broadcast(vals, shape):
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), shape) for v in vals])


class VectorField:
    """Numeric right-hand side of a DDE model and its derivatives (see module doc).

    Attributes
    ----------
    n : int
        Number of state variables.
    m : int
        Number of distinct delays.
    variables, parameters : tuple of str
    translations : tuple of int
        Indices ``j`` of the state variables along which the model is translation
        invariant: ``F(x + c e_j, y_k + c e_j) = F(x, y_k)`` for every ``c``
        (checked symbolically: ``dF/dx[:, j] + sum_k dF/dy_k[:, j] == 0``).  Each one
        is a continuous symmetry that a periodic-orbit solver must pin.
    """

    def __init__(self, model):
        from .function_cache import cached_functions

        self.model = model
        self.variables, self.parameters = tuple(model.variables), tuple(model.parameters)
        self.n, self.m = len(self.variables), len(model.delay_labels)
        meta, fn = cached_functions(model, "model/vector-field", __file__,
                                    lambda: _build(model), lambda meta: _expected(meta, self))
        n, m, p = self.n, self.m, len(self.parameters)
        self.translations = tuple(meta["translations"])
        self._linear = meta["linear"]
        self._f = _listed([fn[f"f_{i}"] for i in range(n)])
        self._jac = [_listed([fn[f"J_{b}_{k}"] for k in range(n * n)]) for b in range(m + 1)]
        self._dp = [_listed([fn[f"dp_{j}_{i}"] for i in range(n)]) for j in range(p)]
        self._tau = _listed([fn[f"tau_{k}"] for k in range(m)])
        self._dtau = _listed([fn[f"dtau_{k}_{j}"] for k in range(m) for j in range(p)])

    # ------------------------------------------------------------------ values
    def _args(self, x, ys, p):
        return [*x, *(r for y in ys for r in y), *np.asarray(p, dtype=float)]

    def f(self, x, ys, p) -> np.ndarray:
        """``F(x, y_1..y_m; p)`` with ``x``, ``y_k`` of shape ``(n, M)``: ``(n, M)``."""
        x = np.asarray(x, dtype=float)
        return _broadcast(self._f(*self._args(x, ys, p)), x.shape[1:])

    def point_function(self, p):
        """``F`` at one point for the fixed parameter vector ``p``: a function of the flat
        floats ``x_1..x_n, y_11..y_1n, ..., y_m1..y_mn`` (the delays in model order) returning
        a length-``n`` float array; the same lambdified expressions as :meth:`f` without its
        broadcasting, for step-by-step integrators."""
        f, pv = self._f, [float(v) for v in np.asarray(p, dtype=float)]
        return lambda *z: np.array(f(*z, *pv), dtype=float)

    def jacobians(self, x, ys, p) -> list:
        """``[dF/dx, dF/dy_1, ..., dF/dy_m]``, each of shape ``(M, n, n)``."""
        x = np.asarray(x, dtype=float)
        a = self._args(x, ys, p)
        n, M = self.n, x.shape[1]
        return [np.moveaxis(_broadcast(J(*a), (M,)).reshape(n, n, M), 2, 0) for J in self._jac]

    def dfdp(self, x, ys, p, j: int) -> np.ndarray:
        """Explicit ``dF/dp_j``, shape ``(n, M)``."""
        x = np.asarray(x, dtype=float)
        return _broadcast(self._dp[j](*self._args(x, ys, p)), x.shape[1:])

    def delays(self, p) -> np.ndarray:
        """``[tau_1(p), ..., tau_m(p)]``."""
        return np.array(self._tau(*np.asarray(p, dtype=float)), dtype=float).reshape(self.m)

    def delay_gradients(self, p) -> np.ndarray:
        """``dtau_k/dp_j``, shape ``(m, len(parameters))``."""
        g = self._dtau(*np.asarray(p, dtype=float))
        return np.array(g, dtype=float).reshape(self.m, len(self.parameters))

    # ------------------------------------------------------------- conveniences
    def parameter_vector(self, values: dict) -> np.ndarray:
        """The parameter vector from ``{name: value}``: defaults filled, names, finiteness and
        positive delays checked (:func:`ddecont.models.derivation.parameter_values`)."""
        from .linearization import parameter_values
        out = parameter_values(self.model, values)
        return np.array([out[q] for q in self.parameters], dtype=float)

    def index(self, parameter: str) -> int:
        """Position of ``parameter`` in the parameter vector."""
        from .parse import ModelError
        if parameter not in self.parameters:
            raise ModelError(f"unknown parameter {parameter!r}; the model has "
                             f"{list(self.parameters)}")
        return self.parameters.index(parameter)

    def equilibrium(self, p) -> np.ndarray:
        """The model's equilibrium at the parameter vector ``p`` (via its derivation)."""
        d = self.model.derive()
        eq = d.solve_equilibrium(**dict(zip(self.parameters, map(float, p))))
        return np.array([eq[v] for v in self.variables], dtype=float)

    def linearisation(self, xeq, p) -> list:
        """``[A_0, A_1, ..., A_m]`` at the equilibrium ``xeq`` (each ``(n, n)``)."""
        x = np.asarray(xeq, dtype=float).reshape(self.n, 1)
        return [J[0] for J in self.jacobians(x, [x] * self.m, p)]

    def is_linear(self) -> bool:
        """Whether every right-hand side is linear (affine) in the states."""
        return self._linear


def _listed(fns):
    """One callable returning ``[g(*args) for g in fns]`` (what lambdify of a list returns)."""
    return lambda *args: [g(*args) for g in fns]


def _build(model):
    """Cold path: ``(meta, table)`` of the vector field's functions (sympy)."""
    import sympy as sp

    cur, delayed, rhs = model.state_symbols()
    n = len(cur)
    lags = [delayed[d] for d in model.delays]
    psyms = [sp.Symbol(p) for p in model.parameters]
    args = list(cur) + [s for L in lags for s in L] + psyms
    F = sp.Matrix(rhs)
    blocks = [F.jacobian(cur)] + [F.jacobian(L) for L in lags]
    table = {f"f_{i}": (args, e) for i, e in enumerate(rhs)}
    for b, B in enumerate(blocks):
        table.update({f"J_{b}_{k}": (args, e) for k, e in enumerate(B)})
    for j, s in enumerate(psyms):
        table.update({f"dp_{j}_{i}": (args, e) for i, e in enumerate(sp.diff(F, s))})
    for k, d in enumerate(model.delays):
        table[f"tau_{k}"] = (psyms, d)
        table.update({f"dtau_{k}_{j}": (psyms, sp.diff(d, s)) for j, s in enumerate(psyms)})
    total = blocks[0]
    for B in blocks[1:]:
        total = total + B
    translations = [j for j in range(n) if all(sp.simplify(e) == 0 for e in total[:, j])]
    states = list(cur) + [s for L in lags for s in L]
    linear = all(sp.Poly(e, *states).total_degree() <= 1 if e.is_polynomial(*states) else False
                 for e in rhs)
    return {"translations": translations, "linear": bool(linear)}, table


def _expected(meta: dict, vf: VectorField) -> dict:
    """``{function: number of arguments}`` of a vector-field entry; ``meta`` checked."""
    from .function_cache import check_int_list, need

    need(set(meta) == {"translations", "linear"} and isinstance(meta["linear"], bool), "meta")
    n, m, p = vf.n, vf.m, len(vf.parameters)
    check_int_list(meta["translations"], n, "translations")
    na = n * (m + 1) + p
    exp = {f"f_{i}": na for i in range(n)}
    exp.update({f"J_{b}_{k}": na for b in range(m + 1) for k in range(n * n)})
    exp.update({f"dp_{j}_{i}": na for j in range(p) for i in range(n)})
    exp.update({f"tau_{k}": p for k in range(m)})
    exp.update({f"dtau_{k}_{j}": p for k in range(m) for j in range(p)})
    return exp


def vector_field(model) -> VectorField:
    """The model's :class:`VectorField` (cached on the model object)."""
    return model.memo("vector_field", lambda: VectorField(model))

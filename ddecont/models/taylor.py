"""Derivatives of a :class:`~ddecont.models.file.DDEModel` right-hand side, for normal forms.

In the stacked argument ``y = (x(t), x(t - tau_1), ..., x(t - tau_m))``
(``N = n (m + 1)`` symbols of :meth:`DDEModel.state_symbols`) sympy forms,
once per model (cached on it):

* ``F`` and ``J = dF/dy`` (the blocks ``A_0, ..., A_m``);
* the second and third derivatives ``d^2 F_i / dy_a dy_b`` and
  ``d^3 F_i / dy_a dy_b dy_c`` (``a <= b <= c``, nonzero entries only);
* ``dF/dp``, ``dJ/dp`` and ``d tau_k / dp`` for every parameter ``p``;

lambdified for numpy and for mpmath.  For a model file the numpy functions are cached with
it (:mod:`ddecont.models.function_cache`, entry ``model/taylor``, printed as lambdify prints
them, with CSE): warm, nothing is differentiated until an mpmath evaluation asks for the
symbolic derivatives.  :meth:`ModelTaylor.at` evaluates them at
an equilibrium and returns the plain matrices and multilinear forms the
model-free :func:`ddecont.bifurcation.normal_form.hopf_normal_form` needs.
"""

from __future__ import annotations

import itertools

import mpmath
import numpy as np

from ..verify import mp_newton
from .parse import ModelError

__all__ = ["ModelTaylor", "taylor", "TaylorPoint"]


class TaylorPoint:
    """Linear part and multilinear forms at one equilibrium (float or mpmath).

    Attributes: ``A`` (``[A_0, ..., A_m]``), ``taus``, ``B(U, V)``, ``C(U, V, W)``,
    ``dA`` (``{p: [dA_0/dp, ...]}`` total derivatives: moving equilibrium included),
    ``dtaus`` (``{p: [dtau_k/dp]}``), ``equilibrium`` (``{variable: value}``),
    ``params``, ``notes``.
    """

    def __init__(self, A, taus, T2, T3, dA, dtaus, equilibrium, params, notes):
        self.A, self.taus, self.dA, self.dtaus = A, taus, dA, dtaus
        self._T2, self._T3 = T2, T3
        self.equilibrium, self.params, self.notes = equilibrium, params, notes

    def B(self, U, V):
        return np.tensordot(np.tensordot(self._T2, V, axes=([2], [0])), U, axes=([1], [0]))

    def C(self, U, V, W):
        t = np.tensordot(self._T3, W, axes=([3], [0]))
        return np.tensordot(np.tensordot(t, V, axes=([2], [0])), U, axes=([1], [0]))


class ModelTaylor:
    """Symbolic derivatives of a model's right-hand side, lambdified (see module doc)."""

    def __init__(self, model):
        from .function_cache import cached_functions

        self.model = model
        self.parameters = tuple(model.parameters)
        self._sym = None        # the symbolic derivatives, built when first needed
        meta, fns = cached_functions(model, "model/taylor", __file__, self._table,
                                     lambda meta: _expected(meta, model), cse=True, lists=True)
        self.n, self.m, self.N = meta["n"], meta["m"], meta["N"]
        self.idx2 = [tuple(i) for i in meta["idx2"]]
        self.idx3 = [tuple(i) for i in meta["idx3"]]
        self._np, self._F_np = fns["all"], fns["F"]
        self._mp_fns = None     # mpmath versions, built on first use
        # the delays in floats: the generated code where it prints as lambdify(..., "math")
        # would (no function call), else lambdified with "math" when first needed
        self._taus = fns["taus"] if meta["plain_delays"] else None

    def _symbolic(self):
        """``(args, exprs, idx2, idx3, taus, ps)``: the derivatives in sympy (the cold path;
        a warm model builds them only for mpmath evaluation)."""
        if self._sym is None:
            self._sym = _derivatives(self.model)
        return self._sym

    def _table(self):
        args, exprs, idx2, idx3, taus, ps = self._symbolic()
        import sympy as sp

        plain = all(not d.atoms(sp.Function) and not any(
            isinstance(q, sp.Pow) and not q.exp.is_Integer for q in sp.preorder_traversal(d))
            for d in taus)
        meta = {"n": len(self.model.variables), "m": len(taus), "N": len(args) - len(ps),
                "idx2": [list(i) for i in idx2], "idx3": [list(i) for i in idx3],
                "plain_delays": bool(plain)}
        return meta, {"all": (args, exprs), "F": (args, exprs[0]), "taus": (ps, list(taus))}

    # ------------------------------------------------------------ evaluation
    def delay_values(self, params) -> list:
        """Float values of the delays (``nan`` where undefined)."""
        if self._taus is None:
            import sympy as sp

            _, _, _, _, taus, ps = self._symbolic()
            self._taus = sp.lambdify(ps, taus, "math")
        try:
            return [float(v) for v in self._taus(*[params[p] for p in self.parameters])]
        except (ValueError, ZeroDivisionError, OverflowError, TypeError):
            return [float("nan")] * self.m

    def _mp(self):
        """The mpmath versions of the two numpy functions (cached as mpmath source, entry
        ``model/taylor-mp``; nothing symbolic runs warm)."""
        if self._mp_fns is None:
            from .function_cache import cached_functions, need

            def table():
                args, exprs = self._symbolic()[:2]
                return {}, {"all": (args, exprs), "F": (args, exprs[0])}

            def expected(meta):
                need(meta == {}, "meta")
                return {"all": self.N + len(self.parameters), "F": self.N + len(self.parameters)}

            _, fns = cached_functions(self.model, "model/taylor-mp", __file__, table, expected,
                                      cse=True, lists=True, modules="mpmath")
            self._mp_fns = (fns["all"], fns["F"])
        return self._mp_fns

    def _values(self, x, params, mp):
        y = list(x) * (self.m + 1)
        pv = [params[p] for p in self.parameters]
        return (self._mp()[0] if mp else self._np)(*y, *pv)

    def residual(self, x, params, mp):
        """``F(x, ..., x)``: the right-hand side at the constant state ``x`` (mpmath if ``mp``)."""
        y = list(x) * (self.m + 1)
        fn = self._mp()[1] if mp else self._F_np
        return fn(*y, *[params[p] for p in self.parameters])

    def refine_equilibrium(self, x0, params):
        """Newton in mpmath (current precision) on ``F(x, ..., x) = 0`` from ``x0``."""
        def Fm(x):
            return [mpmath.mpmathify(v) for v in self.residual(x, params, True)]

        def Jm(x):
            J = self._values(x, params, True)[1]
            n = self.n
            return [[sum(J[i][k * n + j] for k in range(self.m + 1)) for j in range(n)]
                    for i in range(n)]
        res = mp_newton(Fm, Jm, x0, mpmath.mp.dps - 10)
        if not res.converged:
            raise ModelError(f"equilibrium: the mpmath Newton from {list(map(float, x0))} "
                             f"failed ({res.message})")
        return list(res.x)

    def at(self, params: dict, equilibrium: dict, mp: bool = False) -> TaylorPoint:
        """Evaluate at ``params`` (all parameters) and ``equilibrium`` (all variables)."""
        n, m, N = self.n, self.m, self.N
        x = [equilibrium[v] for v in self.model.variables]
        F, J, v2, v3, Fp, Jp, taus, dtaus = self._values(x, params, mp)
        dt = object if mp else float
        conv = (mpmath.mpmathify if mp else float)
        J = np.array([[conv(e) for e in row] for row in J], dtype=dt)
        A = [J[:, k * n:(k + 1) * n] for k in range(m + 1)]
        zero = mpmath.mpf(0) if mp else 0.0
        T2 = np.full((n, N, N), zero, dtype=dt)
        for (i, a, b), val in zip(self.idx2, v2):
            T2[i, a, b] = T2[i, b, a] = conv(val)
        T3 = np.full((n, N, N, N), zero, dtype=dt)
        for (i, a, b, c), val in zip(self.idx3, v3):
            for perm in set(itertools.permutations((a, b, c))):
                T3[(i,) + perm] = conv(val)
        notes = []
        dA, dtau = self._parameter_derivatives(J, T2, Fp, Jp, dtaus, conv, dt, mp, notes)
        return TaylorPoint(A, [conv(t) for t in taus], T2, T3, dA, dtau,
                           dict(zip(self.model.variables, x)), dict(params), notes)

    def _parameter_derivatives(self, J, T2, Fp, Jp, dtaus, conv, dt, mp, notes):
        n, m = self.n, self.m
        S = sum(J[:, k * n:(k + 1) * n] for k in range(m + 1))   # d/dx F(x, ..., x)
        Fp = np.array([[conv(e) for e in row] for row in Fp], dtype=dt)
        Sf = np.array(S.tolist(), dtype=float) if mp else S
        singular = np.linalg.svd(Sf, compute_uv=False)
        sing = singular[-1] <= 1e-10 * max(singular[0], 1e-300)
        if sing:
            notes.append("dF/dx at the equilibrium is singular (family of equilibria): the "
                         "equilibrium's parameter derivative is the minimum-norm one (float)")
        dA, dtau = {}, {}
        for j, p in enumerate(self.parameters):
            rhs = -Fp[:, j]
            if sing:
                xi = np.linalg.lstsq(Sf, np.array(rhs.tolist(), dtype=float), rcond=None)[0]
                xi = np.array([conv(v) for v in xi], dtype=dt)
            elif mp:
                sol = mpmath.lu_solve(mpmath.matrix(S.tolist()), mpmath.matrix(list(rhs)))
                xi = np.array([sol[i] for i in range(n)], dtype=object)
            else:
                xi = np.linalg.solve(S, rhs)
            Xi = np.concatenate([xi] * (m + 1))
            Jpj = np.array([[conv(Jp[i][a][j]) for a in range(self.N)] for i in range(n)],
                           dtype=dt)
            total = Jpj + np.tensordot(T2, Xi, axes=([2], [0]))
            dA[p] = [total[:, k * n:(k + 1) * n] for k in range(m + 1)]
            dtau[p] = [conv(dtaus[k][j]) for k in range(m)]
        return dA, dtau


def _derivatives(model):
    """``(args, exprs, idx2, idx3, taus, ps)`` of the module doc, in sympy: ``args`` the
    stacked states then the parameters, ``exprs = [F, J, T2 values, T3 values, dF/dp,
    dJ/dp, taus, dtaus/dp]``, ``idx2``/``idx3`` the index tuples of the nonzero second and
    third derivatives (``a <= b <= c``)."""
    import sympy as sp

    cur, delayed, rhs = model.state_symbols()
    ys = list(cur) + [s for d in model.delays for s in delayed[d]]
    N, n = len(ys), len(cur)
    ps = [sp.Symbol(p) for p in model.parameters]
    F = [sp.sympify(e) for e in rhs]
    J = [[sp.diff(f, y) for y in ys] for f in F]
    idx2, val2, idx3, val3 = [], [], [], []
    for i, f in enumerate(F):
        for a in range(N):
            fa = J[i][a]
            if fa.is_number:
                continue
            for b in range(a, N):
                fab = sp.diff(fa, ys[b])
                if fab == 0:
                    continue
                idx2.append((i, a, b))
                val2.append(fab)
                for c in range(b, N):
                    fabc = sp.diff(fab, ys[c])
                    if fabc != 0:
                        idx3.append((i, a, b, c))
                        val3.append(fabc)
    Fp = [[sp.diff(f, p) for p in ps] for f in F]
    Jp = [[[sp.diff(J[i][a], p) for p in ps] for a in range(N)] for i in range(n)]
    taus = list(model.delays)
    dtaus = [[sp.diff(t, p) for p in ps] for t in taus]
    return ys + ps, [F, J, val2, val3, Fp, Jp, taus, dtaus], idx2, idx3, taus, ps


def _expected(meta: dict, model) -> dict:
    """``{function: number of arguments}`` of a Taylor entry; ``meta`` checked (read from
    disk): sizes of this model, index tuples in range and ordered ``a <= b (<= c)``."""
    from .function_cache import need

    need(isinstance(meta, dict) and set(meta) == {"n", "m", "N", "idx2", "idx3",
                                                  "plain_delays"}, "meta")
    n, m, N = meta["n"], meta["m"], meta["N"]
    need(type(n) is int and type(m) is int and type(N) is int and n == len(model.variables)
         and 0 <= m <= 1000 and N == n * (m + 1) and isinstance(meta["plain_delays"], bool),
         "sizes")
    for key, k in (("idx2", 3), ("idx3", 4)):
        idx = meta[key]
        need(isinstance(idx, list) and len(idx) <= n * N ** (k - 1) and all(
            isinstance(t, list) and len(t) == k and all(type(v) is int for v in t)
            and 0 <= t[0] < n and all(0 <= v < N for v in t[1:])
            and list(t[1:]) == sorted(t[1:]) for t in idx), key)
    p = len(model.parameters)
    return {"all": N + p, "F": N + p, "taus": p}


def taylor(model) -> ModelTaylor:
    """The model's :class:`ModelTaylor`, built once and cached on the model."""
    return model.memo("taylor", lambda: ModelTaylor(model))

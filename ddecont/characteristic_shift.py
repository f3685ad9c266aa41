"""The shifted characteristic function ``g(mu; p, x) = f(mu + x; p)`` from ``f``'s numerics.

:class:`NumericShift` is what :meth:`CharacteristicFunction.shifted` returns (and so what
:func:`~ddecont.characteristic.shifted_function` gives the root counters right of a line
``Re lam = x``): it evaluates ``f``'s generated (or cached) callables at ``lam = mu + x``
instead of differentiating and compiling ``f(lam + x)`` again, so building it costs nothing
and it needs no sympy.  The sympy form (:func:`shifted_symbolic`) is built on demand only.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from .characteristic import CharacteristicFunction
from .characteristic_derived import shifted_symbolic

__all__ = ["NumericShift"]


def _taylor_shift(coeffs, x):
    """Coefficients (highest first) of ``c(mu + x)`` from those of ``c(lam)`` (Horner's
    repeated synthetic division; exact arithmetic on the values given)."""
    a = list(coeffs)
    n = len(a)
    for i in range(n - 1):
        for j in range(1, n - i):
            a[j] = a[j] + x * a[j - 1]
    return a


class NumericShift(CharacteristicFunction):
    """``g(mu; p, x) = f(mu + x; p)`` evaluated from ``f``'s own numerics, no sympy.

    Every numeric callable of ``g`` calls ``f``'s at ``lam = mu + x``:
    ``dg/dmu = dg/dx = f'(mu + x)``, ``dg/dp = (df/dp)(mu + x)``; the neutral roots are
    ``lam_n - x``.  The modulus bound of ``g`` uses the coefficients of
    ``f = c_0(lam) + sum_k c_k(lam) exp(-lam d_k)`` at the parameters: ``g``'s are the
    Taylor shifts of ``c_k`` to ``x``, times ``exp(-x d_k)``.  The sympy form
    (:func:`shifted_symbolic`) is built only where ``expr`` is asked for.
    """

    def __init__(self, base: CharacteristicFunction, name: str):
        # the dataclass __init__ is bypassed on purpose: no sympy work here
        self._base = base
        self.parameters = tuple(base.parameters) + (name,)
        self.name = f"{base.name} shifted"
        self.defaults = dict(base.defaults)
        self.real_coefficients = base.real_coefficients
        self._shift_name = name
        b, d = base, self.__dict__
        d["_f"] = lambda mu, *a: b._f(mu + a[-1], *a[:-1])
        d["_df"] = lambda mu, *a: b._df(mu + a[-1], *a[:-1])
        d["_d2f"] = lambda mu, *a: b._d2f(mu + a[-1], *a[:-1])

    @staticmethod
    def _at(fn):
        return lambda mu, *a: fn(mu + a[-1], *a[:-1])

    @cached_property
    def _dp(self) -> dict:
        b = self._base
        return {**{p: self._at(fn) for p, fn in b._dp.items()}, self._shift_name: self._df}

    @cached_property
    def _dlam_dp(self) -> dict:
        b = self._base
        return {**{p: self._at(fn) for p, fn in b._dlam_dp.items()},
                self._shift_name: self._d2f}

    @cached_property
    def _mp(self):
        return self._at(self._base._mp)

    @cached_property
    def _mp_df(self):
        return self._at(self._base._mp_df)

    @cached_property
    def _mp_dp(self) -> dict:
        b = self._base
        return {**{p: self._at(fn) for p, fn in b._mp_dp.items()}, self._shift_name: self._mp_df}

    @cached_property
    def _neutral_num(self):
        return [((lambda *a, fn=fn: fn(*a[:-1]) - a[-1]), k) for fn, k in self._base._neutral_num]

    @cached_property
    def _neutral_mp(self):
        return [((lambda *a, fn=fn: fn(*a[:-1]) - a[-1]), k) for fn, k in self._base._neutral_mp]

    @cached_property
    def _bound_parts(self):
        lead, delayed, delays = self._base._bound_parts

        def coefficients(fns, delay, j):
            def c(*a):
                vals = [complex(fn(*a[:-1])) for fn in fns]
                s = _taylor_shift(vals, a[-1])[j]
                return s if delay is None else s * np.exp(-a[-1] * complex(delay(*a[:-1])))
            return c

        return ([coefficients(lead, None, j) for j in range(len(lead))],
                [[coefficients(cs, dl, j) for j in range(len(cs))]
                 for cs, dl in zip(delayed, delays)],
                [self._at_params(dl) for dl in delays])

    @staticmethod
    def _at_params(fn):
        return lambda *a: fn(*a[:-1])

    @cached_property
    def _poly_coeffs(self) -> list:
        fns = self._base._poly_coeffs
        return [(lambda *a, j=j: _taylor_shift([fn(*a[:-1]) for fn in fns], a[-1])[j])
                for j in range(len(fns))]

    # ----------------------------------------------------------- lazy symbolic side
    @cached_property
    def _symbolic(self) -> CharacteristicFunction:
        return shifted_symbolic(self._base, self._shift_name)

    @property
    def expr(self):
        return self._symbolic.expr

    @property
    def neutral_roots(self):
        return self._symbolic.neutral_roots

    @property
    def _syms(self):
        return self._symbolic._syms

    @property
    def delay_labels(self) -> tuple:
        return tuple(getattr(self._base, "delay_labels", None) or
                     (str(d) for d in self._base.delays))

    @property
    def neutral_root_labels(self) -> list[str]:
        return self._symbolic.neutral_root_labels

"""Coefficients of a characteristic function in ``lam``: the root-modulus bound and polynomials.

Written as ``f(lam) = c_0(lam) + sum_k c_k(lam) exp(-lam d_k)`` (:func:`exp_decomposition`),

* :meth:`CoefficientMethods.modulus_bound` -- the Cauchy radius ``rho`` with every root with
  ``Re lam >= 0`` inside ``|lam| <= rho`` (a retarded function: ``deg c_k < deg c_0``);
* :meth:`CoefficientMethods.polynomial_coefficient_functions` -- the coefficients of a
  delay-free ``f`` (an ODE) as numeric callables of the parameters.

A mixin of :class:`~ddecont.characteristic.CharacteristicFunction` (it reads ``delay_terms``,
``expr``, ``name``, ``_syms`` and ``_pv`` there).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from .characteristic_symbols import lam_symbol, lambdify_function

__all__: list = []


class CoefficientMethods:
    """Coefficient-based methods of :class:`~ddecont.characteristic.CharacteristicFunction`."""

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
            return sp.Poly(c, lam_symbol()).all_coeffs()

        lead = coeffs(terms[0])
        delayed = [coeffs(c) for d, c in terms.items() if d != 0]
        degs = [len(c) - 1 for c in delayed]
        if degs and max(degs) >= len(lead) - 1:
            raise ValueError(
                f"{self.name or 'f'} is not retarded: a delayed term has degree {max(degs)} "
                f">= {len(lead) - 1}, the degree of the undelayed part")
        return lead, delayed, [d for d in terms if d != 0]

    @property
    def lam_degree(self) -> int:
        """Degree in ``lam`` of the undelayed part (the retarded leading term); raises
        ``ValueError`` where the modulus bound cannot be formed."""
        return len(self._bound_parts[0]) - 1

    @cached_property
    def _bound_parts(self):
        """Numeric coefficient callables for :meth:`modulus_bound` (see :attr:`bound_expressions`)."""
        lead, delayed, delays = self.bound_expressions
        num = lambda e: lambdify_function(self._syms, e, "numpy")  # noqa: E731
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
        return sp.Poly(e, lam_symbol()).all_coeffs()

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

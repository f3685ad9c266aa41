"""The deflated characteristic function: neutral roots divided out, evaluated in batches.

For a characteristic function ``f`` with neutral roots ``lam_n`` (multiplicities ``k_n``)

    g(lam) = f(lam) / prod_n (lam - lam_n)^{k_n},
    g'(lam) / g(lam) = f'(lam) / f(lam) - sum_n k_n / (lam - lam_n).        (1)

Within ``TAYLOR_RADIUS (1 + |lam_n|)`` of a neutral root of multiplicity one or two the
quotient is replaced by its Taylor form (``f'(lam_n) + f''(lam_n) h / 2`` resp.
``f''(lam_n) / 2``, ``h = lam - lam_n``), so that the division never loses accuracy.
Parameters may be arrays (one member per grid point): the counts of
:mod:`~ddecont.roots.unstable` and :mod:`~ddecont.roots.unstable_grid` and the root
location of :mod:`~ddecont.roots.locate` and :mod:`~ddecont.roots.rightmost_bracket`
evaluate ``g`` through this class.
"""

from __future__ import annotations

import numpy as np

__all__ = ["TAYLOR_RADIUS", "DeflatedFunction"]

#: Relative radius (times ``1 + |lam_n|``) inside which ``g`` uses its Taylor form.
TAYLOR_RADIUS = 1e-4


class DeflatedFunction:
    """Vectorised deflated function (1) and its logarithmic derivative.

    Parameters are arrays of shape ``(nb,)`` (or scalars); ``evaluate(z, b)``
    evaluates member ``b``.
    """

    def __init__(self, cf, params: dict, neutral: list[tuple[np.ndarray, int]]):
        self.cf = cf
        self.params = {k: np.asarray(v) for k, v in params.items()}
        self.neutral = neutral
        self.taylor = []
        for ln, k in neutral:
            if k == 1:
                d1 = cf.dlam(ln, self.params)
                d2 = cf.d2lam(ln, self.params)
                self.taylor.append((d1, d2))
            elif k == 2:
                self.taylor.append((cf.d2lam(ln, self.params) / 2, None))
            else:
                self.taylor.append(None)

    def _p(self, b):
        return {k: (v if v.ndim == 0 else v[b]) for k, v in self.params.items()}

    def scalar_pair(self):
        """``(g, g')`` as plain callables of ``z`` for a single parameter point (member 0)."""
        def g(z):
            z = np.asarray(z, dtype=complex)
            return self(z, np.zeros(z.shape, dtype=int))[0]

        def dg(z):
            z = np.asarray(z, dtype=complex)
            v, logd = self(z, np.zeros(z.shape, dtype=int))
            with np.errstate(invalid="ignore"):
                return v * logd

        return g, dg

    @staticmethod
    def _take(x, b, shape):
        return np.broadcast_to(x if np.ndim(x) == 0 else x[b], shape)

    def __call__(self, z, b):
        """``(g(z), g'(z)/g(z))`` for member indices ``b``."""
        p = self._p(b)
        f = self.cf(z, p)
        df = self.cf.dlam(z, p)
        lns = [(self._take(ln, b, z.shape), k) for ln, k in self.neutral]
        with np.errstate(divide="ignore", invalid="ignore"):
            val, g = f, df / f
            for lnb, k in lns:
                h = z - lnb
                val = val / h ** k
                g = g - k / h
            for j, ((lnb, k), tay) in enumerate(zip(lns, self.taylor)):
                if tay is None:
                    continue
                h = z - lnb
                near = np.abs(h) < TAYLOR_RADIUS * (1 + np.abs(lnb))
                if not np.any(near):
                    continue
                hn = h[near]
                if k == 1:
                    d1 = self._take(tay[0], b, z.shape)[near]
                    d2 = self._take(tay[1], b, z.shape)[near]
                    t, dt = d1 + 0.5 * d2 * hn, 0.5 * d2
                else:
                    t, dt = self._take(tay[0], b, z.shape)[near], 0.0
                v, lg = t, dt / t
                for i, (lnb2, k2) in enumerate(lns):
                    if i != j:
                        h2 = z[near] - lnb2[near]
                        v = v / h2 ** k2
                        lg = lg - k2 / h2
                val[near] = v
                g[near] = lg
        return val, g

"""Starting frequencies for Newton on a Hopf system, from the modulus of ``f(i omega)``."""

from __future__ import annotations

import numpy as np

__all__ = ["hopf_frequency_guesses"]


def hopf_frequency_guesses(cf, values, k: int = 3, n: int = 800) -> list:
    """Starting frequencies for a Hopf point near ``values``: the ``k`` deepest local
    minima of ``|g(i omega)| / (1 + omega)^d`` on ``omega in (0, 1.05 rho]`` (``g`` the
    deflated function, ``rho`` the modulus bound, ``d`` the degree in ``lam``)."""
    try:
        rho = cf.modulus_bound(values)
        w = np.linspace(rho / n, 1.05 * rho, n)
        deg = cf.lam_degree
        f = np.abs(cf.deflated(1j * w, values)) / (1 + w) ** deg
    except (ValueError, ArithmeticError):
        return []
    f = np.where(np.isfinite(f), f, np.inf)
    inner = np.flatnonzero((f[1:-1] <= f[:-2]) & (f[1:-1] <= f[2:])) + 1
    cand = sorted(inner.tolist() + ([0] if f[0] < f[1] else []), key=lambda i: f[i])
    return [float(w[i]) for i in cand[:k]]

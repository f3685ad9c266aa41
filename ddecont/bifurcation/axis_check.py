"""Roots on the imaginary axis at a codimension-two point: what the defining conditions imply
against what was found, and a double-precision second opinion.

A found root is a dict ``{"re", "im"}`` (decimal strings), ``"multiplicity"``
(int) and ``"neutral"`` (bool: a root every parameter value has, not part of
the bifurcation); an expected root is ``(lam, multiplicity)`` in mpmath.
"""

from __future__ import annotations

import mpmath

from ..errors import DdecontError

__all__ = ["compare_axis_roots", "count_second_opinion"]


def _lam(e):
    return mpmath.mpc(mpmath.mpf(e["re"]), mpmath.mpf(e["im"]))


def compare_axis_roots(found: list, expected: list, tol) -> list:
    """Reasons why the found axis roots differ from the expected ones (empty when they agree):
    an expected root missing (within ``tol``), a multiplicity that differs, or a
    non-neutral root that was not expected."""
    reasons, used = [], set()
    for lam, k in expected:
        hit = [i for i, e in enumerate(found) if abs(_lam(e) - lam) < tol]
        if not hit:
            reasons.append(f"expected root {mpmath.nstr(lam, 8)} (x{k}) not found on the axis")
            continue
        used.update(hit)
        if found[hit[0]]["multiplicity"] != k:
            reasons.append(f"root {mpmath.nstr(lam, 8)}: multiplicity "
                           f"{found[hit[0]]['multiplicity']}, expected {k}")
    extra = [e for i, e in enumerate(found) if i not in used and not e["neutral"]]
    for e in extra:
        reasons.append(f"unexpected root on the axis: {e['re'][:10]} + {e['im'][:12]} i")
    return reasons


def count_second_opinion(cf, kw: dict, found: list) -> dict:
    """:func:`~ddecont.roots.count_unstable` (double precision) at the point: do its
    on-axis roots (with multiplicity) agree with ``found`` (neutral ones left out) to
    ``1e-6`` relative?  ``agrees`` is None when it could not count (``message`` says why)."""
    from ..roots import count_unstable
    try:
        r = count_unstable(cf, **kw)
    except (DdecontError, ValueError) as exc:
        return {"family": cf.name, "method": "count_unstable", "agrees": None,
                "message": str(exc).splitlines()[0]}

    def key(z):
        return (z.imag, z.real)
    mine = sorted((complex(float(e["re"]), float(e["im"])) for e in found if not e["neutral"]
                   for _ in range(e["multiplicity"])), key=key)
    theirs = sorted((z for z, k in r.on_axis for _ in range(k)), key=key)
    agrees = len(mine) == len(theirs) and all(abs(u - v) < 1e-6 * max(1, abs(u))
                                              for u, v in zip(mine, theirs))
    return {"family": cf.name, "method": "count_unstable", "unstable": r.count,
            "on_axis": [[z.real, z.imag, k] for z, k in r.on_axis], "agrees": bool(agrees)}

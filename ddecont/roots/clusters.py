"""Telling a multiple zero from a cluster of close zeros.

The moments of a box of scale ``r`` (:mod:`~ddecont.roots.moments`) see ``k`` zeros
spread over ``rho`` as one point when the Hankel matrix's relative singular values,
about ``(rho / r)^2``, fall below ``RANK_TOL``: two simple zeros ``2.2e-5`` apart in a
box of size 12 look like one double zero.  So a multiplicity ``k >= 2`` found there is
only a *candidate*, checked by :func:`resolve_cluster`:

1. a square of half-width ``h`` about the candidate (a small multiple of the radius the
   rank decision allows) must hold exactly ``k`` zeros (certified count);
2. its moments, rescaled to the square, where the cluster's relative spread
   ``rho / h`` is ``r / h`` times larger, decide the rank again with the threshold
   ``max(RANK_TOL, NOISE_FACTOR eta)``, ``eta`` the moments' error estimate (the rounding
   of ``f`` near a cluster grows as ``h`` shrinks);
3. distinct zeros found there are polished by Newton with their multiplicity, each
   certified alone in its own square (count equal to its multiplicity), multiple ones
   checked again the same way (at most ``MAX_LEVELS`` nested squares);
4. one point again: the square shrinks by ``SHRINK`` and step 2 repeats, until the
   moments are noise-limited (threshold above ``RANK_TOL``), the square is below
   ``FLOOR (1 + |z|)``, or the next square is too noisy (moments not accurate, or no
   count certified there).  Then the ``k`` zeros are reported as one ``k``-fold zero:
   they lie within about ``sqrt(threshold) h`` of it, which at double precision cannot
   be told from a multiple zero (a pair closer than about ``sqrt(eps)`` relative,
   evaluated with cancellation, is indistinguishable from a double zero).  Where noise
   stopped the descent a note says so, with that radius;
5. anything else (count not ``k``, no clear rank, Newton not converging) is a problem
   reported with the cluster's radius, never a multiple zero.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import RootCountError
from .contours import Rectangle
from .moments import NOISE_FACTOR, NOISE_TOL, RANK_TOL, box_moments, hankel_roots, polish

__all__ = ["resolve_cluster", "CLUSTER_BOX", "SHRINK", "FLOOR", "MAX_LEVELS"]

#: Half-width of the first square, relative to the scale of the box the candidate came from.
CLUSTER_BOX = 1e-2
#: Each nested square's half-width relative to the previous one's (a clear rank 1 there
#: bounds the spread by about ``1e-4`` of it, ``0.1`` of the next square).
SHRINK = 1e-3
#: Smallest half-width (times ``1 + |z|``) of a square.
FLOOR = 1e-8
MAX_LEVELS = 8


class _Noisy(Exception):
    """A square where ``f`` is at its rounding level: no count certified, or moments too
    noisy to decide a rank."""


class _Problem(Exception):
    """A cluster that could not be resolved (the message says why, with its radius)."""


def _square(z, h):
    return Rectangle(z.real - h, z.real + h, z.imag - h, z.imag + h)


def _certified_square(z, k, h, counter, sizes=(1.0, 1.37, 0.61, 3.0)):
    """A square about ``z`` of half-width near ``h`` holding exactly ``k`` zeros, and the
    counts seen (None where not certified)."""
    seen = []
    for q in sizes:
        box = _square(z, q * h)
        try:
            c = counter.count(box)
        except RootCountError:
            seen.append(None)
            continue
        if c == k:
            return box, seen
        seen.append(c)
    return None, seen


def resolve_cluster(f, df, z, k, h, counter):
    """The zeros of a candidate ``k``-fold zero near ``z`` (module docstring).

    Parameters
    ----------
    f, df : callable
        Vectorised ``f`` and ``f'``.
    z : complex
        The candidate (a moment estimate).
    k : int
        Its multiplicity, ``>= 2``.
    h : float
        Half-width of the first square about ``z``.
    counter
        Has ``count(box)`` (certified, may raise :class:`RootCountError`) and an
        ``evaluations`` tally.

    Returns
    -------
    roots : list of (complex, int)
        Zeros with multiplicities adding up to ``k``; empty on a problem.
    problem : str
        Empty when resolved.
    notes : list of (complex, int, float)
        For each multiple zero kept because ``f`` is at its rounding level on smaller
        squares: the zero, its multiplicity and the radius its zeros lie within.
    """
    notes = []
    try:
        return _resolve(f, df, complex(z), int(k), float(h), counter, 0, notes), "", notes
    except (_Noisy, _Problem) as err:
        return [], str(err), []


def _resolve(f, df, z, k, h, counter, level, notes, best=None):
    box, seen = _certified_square(z, k, h, counter)
    if box is None:
        kind = _Noisy if all(c is None for c in seen) else _Problem
        raise kind(f"{k} zeros near {z:.12g}: no square of half-width {0.61 * h:.3g} to "
                   f"{3 * h:.3g} about it holds exactly {k} (counts {seen})")
    h = max(box.half_widths)
    s, c, r, eta = box_moments(f, df, box, 2 * k, counter, tol=NOISE_TOL,
                               orders=(16, 32, 64, 128, 256))
    if s is None or abs(s[0] - k) > 1e-3:
        raise _Noisy(f"{k} zeros within {h:.3g} of {z:.12g}: their moments are not accurate "
                     f"enough to resolve them at double precision (error {eta:.2g})")
    tol = max(RANK_TOL, NOISE_FACTOR * eta)
    got = hankel_roots(s, k, tol)
    if got is None:
        raise _Problem(f"{k} zeros within {h:.3g} of {z:.12g} are not resolved at double "
                       f"precision (the rank of their moments is not clear)")
    u, mi = got
    if u.size == 1:
        zc = c + r * complex(u[0])
        if best is None or eta * h < best[1]:  # the centroid known best (error ~ eta h)
            best = (zc, eta * h)
        return _one_point(f, df, zc, k, box, tol, counter, level, notes, best)
    est = c + r * u
    out = []
    for i, (w, m) in enumerate(zip(est, mi)):
        d = np.min(np.abs(np.delete(est, i) - w))
        q = min(d / 3, h)
        if m > 1:
            out.extend(_resolve(f, df, complex(w), int(m), q, counter, level + 1, notes))
            continue
        zp = polish(f, df, complex(w), 1)
        counter.evaluations += 2
        if zp is None or abs(zp - w) > q:
            raise _Problem(f"{k} zeros within {h:.3g} of {z:.12g}: Newton from {w:.12g} "
                           f"did not stay near it")
        sq, seen = _certified_square(zp, 1, q, counter, sizes=(1.0, 0.61))
        if sq is None:
            raise _Problem(f"{k} zeros within {h:.3g} of {z:.12g}: the zero {zp:.12g} is "
                           f"not certified alone in a square of half-width {q:.3g} "
                           f"(counts {seen})")
        out.append((zp, 1))
    if not all(box.contains(w) for w, _ in out):
        raise _Problem(f"{k} zeros within {h:.3g} of {z:.12g}: a polished zero left the square")
    return out


def _one_point(f, df, zc, k, box, tol, counter, level, notes, best):
    """The moments of ``box`` (about ``zc``) see one ``k``-fold point: look closer, or
    report it as ``k``-fold (module docstring, step 4) at ``best[0]``, the centroid of the
    squares so far with the least error ``best[1]``, or Newton's iterate from it."""
    h = max(box.half_widths)
    noisy = tol > RANK_TOL
    if not (noisy or level + 1 >= MAX_LEVELS or SHRINK * h < FLOOR * (1.0 + abs(zc))):
        n_notes = len(notes)
        try:
            return _resolve(f, df, zc, k, SHRINK * h, counter, level + 1, notes, best)
        except _Noisy:
            noisy = True  # the next square is noise-limited: this one's verdict stands
            del notes[n_notes:]
    zc = best[0]
    zp = polish(f, df, zc, k)
    counter.evaluations += 3
    # the moments' centroid averages the rounding of f over the square; Newton with
    # multiplicity k from it can wander along k zeros that are one point at that level, so
    # its iterate replaces the centroid only where |f| (~ dist^k) is far smaller there
    z = zc
    if zp is not None and box.contains(zp) and abs(zp - zc) <= 0.1 * h:
        res = np.abs(f(np.array([zc, zp], dtype=complex)))
        if np.isfinite(res[1]) and not res[0] <= 1e4 * res[1]:
            z = complex(zp)
    if not np.isfinite(abs(f(np.array([z], dtype=complex))[0])):
        raise _Problem(f"{k} zeros within {math.sqrt(tol) * h:.3g} of {z:.12g}: f is not "
                       f"finite there")
    if noisy:
        notes.append((z, k, math.sqrt(tol) * h))
    return [(z, k)]

"""Certified winding numbers of many functions at once: :func:`winding_numbers`.

The batch engine behind :func:`~ddecont.roots.counting.count_zeros` (see
:mod:`ddecont.roots.counting` for the argument principle and the rules that make
an interval *resolved*).  Member ``b`` of a batch is counted on one contour shape
scaled and shifted, ``z = center[b] + scale[b] w``; the phase of ``f`` is summed
interval by interval, and the intervals that are not resolved are halved, all
members together (one vectorised evaluation per round), until every interval is
resolved or the member fails (a zero on or near the contour, ``f`` not finite,
the budget exhausted, a phase that is not a multiple of ``2 pi``).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from .contours import Contour

__all__ = ["WindingBatch", "winding_numbers", "THETA", "CTOL", "MIN_DISTANCE", "N_INITIAL",
           "MAX_EVALUATIONS"]

#: Largest change of ``log f`` accepted across one interval.
THETA = 0.6
#: Largest disagreement (trapezoid prediction or second difference) accepted.
CTOL = 0.05
#: Default ``min_distance``, relative to the contour's diameter.
MIN_DISTANCE = 1e-10
#: Initial samples per contour (spread over pieces by length, at least 16 each).
N_INITIAL = 128
#: Default evaluation budget per contour.
MAX_EVALUATIONS = 200_000


class WindingBatch:
    """Per-member arrays returned by :func:`winding_numbers`.

    ``count`` (int, ``-1`` where not certified), ``winding``, ``evaluations``,
    ``min_abs_f``, ``min_distance``, ``status`` (object array of str),
    ``suspect`` (complex, the point that caused a failure, else nan).
    """

    def __init__(self, n):
        self.count = np.full(n, -1, dtype=int)
        self.winding = np.zeros(n)
        self.evaluations = np.zeros(n, dtype=np.int64)
        self.min_abs_f = np.full(n, np.inf)
        self.min_distance = np.full(n, np.inf)
        self.min_distance_at = np.full(n, np.nan + 0j)
        self.status = np.full(n, "ok", dtype=object)
        self.suspect = np.full(n, np.nan + 0j)

    def fail(self, members, status, where):
        members = np.asarray(members)
        fresh = self.status[members] == "ok"
        self.status[members[fresh]] = status
        self.suspect[members[fresh]] = np.asarray(where)[fresh]


def _initial_t(contour: Contour, n_initial: int) -> np.ndarray:
    lengths = np.array([p.length for p in contour.pieces])
    npp = np.maximum(16, np.ceil(n_initial * lengths / lengths.sum())).astype(int)
    return np.concatenate([k + np.arange(n) / n for k, n in enumerate(npp)])


def _group_min(values, groups, where, cur_val, cur_where):
    """Update per-group minima ``cur_val`` (and their locations) in place."""
    if values.size == 0:
        return
    order = np.lexsort((values, groups))
    g = groups[order]
    first = np.ones(g.size, dtype=bool)
    first[1:] = g[1:] != g[:-1]
    idx = order[first]
    gg = groups[idx]
    better = values[idx] < cur_val[gg]
    cur_val[gg[better]] = values[idx][better]
    cur_where[gg[better]] = where[idx][better]


def winding_numbers(evaluate: Callable, contour: Contour, nbatch: int = 1, *,
                    center=0.0, scale=1.0, with_dlog: bool = True,
                    n_initial: int = N_INITIAL, theta: float = THETA, ctol: float = CTOL,
                    min_distance=MIN_DISTANCE, max_evaluations: int = MAX_EVALUATIONS
                    ) -> WindingBatch:
    """Certified winding numbers of ``nbatch`` functions about scaled contours.

    Member ``b`` is counted on the contour ``z = center[b] + scale[b] * w``
    for ``w`` on ``contour``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(z, b) -> (f, g)`` for flat arrays ``z`` (complex) and
        ``b`` (member indices); ``g = f'/f`` or ``None`` when ``with_dlog`` is
        false.
    contour : Contour
        The (normalised) shape.
    center, scale : scalar or array of shape (nbatch,)
    min_distance : float or array
        Relative to ``scale * contour.diameter``: a zero closer than this (in
        the sense of ``|f/f'|``) makes the member's count uncertifiable.

    Returns
    -------
    WindingBatch
    """
    center = np.broadcast_to(np.asarray(center, dtype=complex), (nbatch,))
    scale = np.broadcast_to(np.asarray(scale, dtype=float), (nbatch,))
    dmin = (np.broadcast_to(np.asarray(min_distance, dtype=float), (nbatch,))
            * (scale * contour.diameter))
    out = WindingBatch(nbatch)
    smp = _Sampler(evaluate, contour, center, scale, out, nbatch)
    iv = _initial_intervals(smp, contour, nbatch, n_initial, with_dlog)
    step_floor = 1e-3 * dmin
    while iv.b.size:
        keep = smp.alive[iv.b]
        if not np.all(keep):
            iv = iv.take(keep)
            if not iv.b.size:
                break
        ok, dist, incr, mid, tm, dz = _test(iv, smp, with_dlog, theta, ctol)
        out.winding += np.bincount(iv.b[ok], weights=incr, minlength=nbatch)
        _group_min(dist[ok], iv.b[ok], iv.za[ok], out.min_distance, out.min_distance_at)
        rej = ~ok
        if not np.any(rej):
            break
        br = iv.b[rej]
        tiny = np.abs(dz[rej]) < step_floor[br]
        over = out.evaluations[br] > max_evaluations
        if np.any(tiny):
            out.fail(br[tiny], "root-near-contour", iv.za[rej][tiny])
            smp.alive[br[tiny]] = False
        if np.any(over):
            out.fail(br[over], "budget", iv.za[rej][over])
            smp.alive[br[over]] = False
        sel = rej & smp.alive[iv.b]
        if not np.any(sel):
            break
        iv = _bisect(iv, sel, tm, mid, smp, with_dlog)
    return _finish(out, dmin)


class _Sampler:
    """``evaluate`` on the scaled contour, with evaluation counts, ``min |f|`` and failures."""

    def __init__(self, evaluate, contour, center, scale, out, nbatch):
        self.evaluate, self.contour, self.center, self.scale = evaluate, contour, center, scale
        self.out, self.nbatch, self.alive = out, nbatch, np.ones(nbatch, dtype=bool)

    def __call__(self, t, b):
        out, alive = self.out, self.alive
        z = self.center[b] + self.scale[b] * self.contour.point(t)
        f, g = self.evaluate(z, b)
        f = np.asarray(f, dtype=complex)
        out.evaluations += np.bincount(b, minlength=self.nbatch)
        zero = f == 0
        if np.any(zero):
            out.fail(b[zero], "root-near-contour", z[zero])
            alive[b[zero]] = False
        bad = ~np.isfinite(f)
        if g is not None:
            g = np.asarray(g, dtype=complex)
            bad |= ~np.isfinite(g) & ~zero
        if np.any(bad):
            out.fail(b[bad], "not-finite", z[bad])
            alive[b[bad]] = False
        _group_min(np.abs(f), b, z, out.min_abs_f, np.full(self.nbatch, np.nan + 0j))
        return z, f, g


class _Intervals(NamedTuple):
    """Sampling intervals ``[ta, tb]`` of members ``b``, with ``z``, ``f`` (and ``g``) at both ends."""

    b: np.ndarray
    ta: np.ndarray
    tb: np.ndarray
    za: np.ndarray
    zb: np.ndarray
    fa: np.ndarray
    fb: np.ndarray
    ga: np.ndarray | None
    gb: np.ndarray | None

    def take(self, mask):
        return _Intervals(*(None if v is None else v[mask] for v in self))


def _initial_intervals(smp, contour, nbatch, n_initial, with_dlog):
    """The first samples of every member, as consecutive intervals closing each contour."""
    t0 = _initial_t(contour, n_initial)
    m = t0.size
    b0 = np.repeat(np.arange(nbatch), m)
    tt = np.tile(t0, nbatch)
    z0, f0, g0 = smp(tt, b0)
    nxt = np.arange(b0.size).reshape(nbatch, m)
    nxt = np.roll(nxt, -1, axis=1).ravel()
    tb = np.where(nxt % m == 0, contour.npieces, tt[nxt])
    ga, gb = (g0, g0[nxt]) if with_dlog else (None, None)
    return _Intervals(b0, tt, tb, z0, z0[nxt], f0, f0[nxt], ga, gb)


def _test(iv, smp, with_dlog, theta, ctol):
    """Which intervals are resolved (module docstring): ``(ok, dist, incr, mid, tm, dz)``.

    ``dist`` is the distance estimate ``|f/f'|``, ``incr`` the phase increments of the
    resolved intervals, ``mid`` the midpoint samples ``(zm, fm)`` (without ``g`` only).
    """
    dz = iv.zb - iv.za
    tm = 0.5 * (iv.ta + iv.tb)
    if with_dlog:
        ga, gb = iv.ga, iv.gb
        lr = np.log(iv.fb / iv.fa)
        pred = 0.5 * (ga + gb) * dz
        ok = ((np.abs(ga * dz) < theta) & (np.abs(gb * dz) < theta)
              & (np.abs(lr - pred) < ctol))
        dist = 1.0 / np.maximum(np.abs(ga), np.abs(gb))
        return ok, dist, lr.imag[ok], None, tm, dz
    zm, fm, _ = smp(tm, iv.b)
    l1, l2 = np.log(fm / iv.fa), np.log(iv.fb / fm)
    ok = ((np.abs(l1) < theta) & (np.abs(l2) < theta) & (np.abs(l2 - l1) < ctol)
          & smp.alive[iv.b])
    dist = np.minimum(np.abs(zm - iv.za) / np.maximum(np.abs(l1), 1e-300),
                      np.abs(iv.zb - zm) / np.maximum(np.abs(l2), 1e-300))
    return ok, dist, (l1 + l2).imag[ok], (zm, fm), tm, dz


def _bisect(iv, sel, tm, mid, smp, with_dlog):
    """The selected intervals halved at their midpoints ``tm``."""
    bs = iv.b[sel]
    if with_dlog:
        zm_s, fm_s, gm_s = smp(tm[sel], bs)
    else:
        zm_s, fm_s = mid[0][sel], mid[1][sel]
    cat = np.concatenate
    ga, gb = (cat([iv.ga[sel], gm_s]), cat([gm_s, iv.gb[sel]])) if with_dlog else (None, None)
    return _Intervals(cat([bs, bs]), cat([iv.ta[sel], tm[sel]]), cat([tm[sel], iv.tb[sel]]),
                      cat([iv.za[sel], zm_s]), cat([zm_s, iv.zb[sel]]),
                      cat([iv.fa[sel], fm_s]), cat([fm_s, iv.fb[sel]]), ga, gb)


def _finish(out, dmin):
    """Winding numbers from the phase; members too near a zero or not integral fail."""
    w = out.winding / (2 * np.pi)
    out.winding = w
    near = (out.min_distance < dmin) & (out.status == "ok")
    out.fail(np.flatnonzero(near), "root-near-contour", out.min_distance_at[near])
    good = out.status == "ok"
    nonint = good & (np.abs(w - np.rint(w)) > 1e-6)
    out.fail(np.flatnonzero(nonint), "not-integer", np.full(nonint.sum(), np.nan + 0j))
    good = out.status == "ok"
    out.count[good] = np.rint(w[good]).astype(int)
    return out

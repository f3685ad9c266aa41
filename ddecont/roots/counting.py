"""Counting zeros by the argument principle, with certified sampling.

For ``f`` analytic inside and on a closed contour ``C`` with no zero on ``C``,
the number of zeros inside (with multiplicity) is the winding number

    N = (1 / 2 pi) [arg f]_C = (1 / 2 pi i) \\oint_C f'(z) / f(z) dz.        (1)

The phase is accumulated sample to sample, ``Delta arg = Im log(f_{j+1}/f_j)``
(principal branch), which is exact as long as no interval hides a phase jump
of ``pi`` or more.  Sampling adapts interval by interval until each one is
*resolved*:

* with the logarithmic derivative ``g = f'/f`` available (``df`` given):
  ``|g(z_a) dz| < theta`` and ``|g(z_b) dz| < theta`` (``log f`` changes by
  less than ``theta`` at the linearised rate) and the trapezoid prediction
  ``(g_a + g_b) dz / 2`` agrees with ``log(f_b / f_a)`` to ``ctol``;
* without it: the midpoint is evaluated, both halves change ``log f`` by less
  than ``theta``, and the second difference ``|log(f_b/f_m) - log(f_m/f_a)|``
  is below ``ctol`` (``log f`` locally linear, so agreement under refinement).

A zero on or very near the contour is detected by the distance estimate
``|f / f'|`` (the Newton step, about the distance to the nearest simple zero):
if it drops below ``min_distance`` anywhere, or an interval cannot be resolved
above the step floor, or ``f`` vanishes or is not finite at a sample, the count
is *not* returned: :class:`~ddecont.errors.RootCountError` is raised, carrying
a :class:`CountResult` with ``status`` and the suspect points.

The batch engine :func:`winding_numbers` counts for many functions at once
(one contour shape, scaled and shifted per member), which is what grid scans
use; :func:`count_zeros` is the single-contour front end.
"""

from __future__ import annotations

import json
from typing import Callable

import numpy as np

from ..errors import RootCountError
from .contours import Contour

__all__ = ["CountResult", "count_zeros", "winding_numbers", "WindingBatch",
           "THETA", "CTOL", "MIN_DISTANCE", "N_INITIAL", "MAX_EVALUATIONS"]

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


class CountResult:
    """Outcome of an argument-principle count.

    Attributes
    ----------
    count : int or None
        Number of zeros inside, with multiplicity (``None`` when not certified).
    evaluations : int
        Function evaluations used (each of ``f`` and, if given, ``f'``).
    min_abs_f : float
        Smallest ``|f|`` seen on the contour.
    min_distance : float
        Smallest distance estimate ``|f/f'|`` seen on the contour.
    status : str
        ``"ok"``, ``"root-near-contour"``, ``"not-finite"`` or ``"budget"``.
    message : str
        Human-readable explanation.
    suspects : list of complex
        Points where a zero on or near the contour was detected.
    winding : float
        The accumulated phase divided by ``2 pi`` (before rounding).
    """

    def __init__(self, count, evaluations, min_abs_f, min_distance, status="ok",
                 message="", suspects=(), winding=float("nan"), contour=None):
        self.count = None if count is None else int(count)
        self.evaluations = int(evaluations)
        self.min_abs_f = float(min_abs_f)
        self.min_distance = float(min_distance)
        self.status = str(status)
        self.message = str(message)
        self.suspects = [complex(z) for z in suspects]
        self.winding = float(winding)
        self.contour = contour

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def __repr__(self):
        return (f"CountResult(count={self.count}, status={self.status!r}, "
                f"evaluations={self.evaluations}, min_abs_f={self.min_abs_f:.3g}, "
                f"min_distance={self.min_distance:.3g}"
                + (f", message={self.message!r}" if self.message else "") + ")")

    def to_json(self) -> str:
        return json.dumps({"count": self.count, "evaluations": self.evaluations,
                           "min_abs_f": self.min_abs_f, "min_distance": self.min_distance,
                           "status": self.status, "message": self.message,
                           "suspects": [[z.real, z.imag] for z in self.suspects],
                           "winding": self.winding,
                           "contour": None if self.contour is None else repr(self.contour)})

    @classmethod
    def from_json(cls, text: str) -> "CountResult":
        d = json.loads(text)
        d["suspects"] = [complex(x, y) for x, y in d["suspects"]]
        return cls(**d)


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
    size = scale * contour.diameter
    dmin = np.broadcast_to(np.asarray(min_distance, dtype=float), (nbatch,)) * size
    step_floor = 1e-3 * dmin
    out = WindingBatch(nbatch)
    alive = np.ones(nbatch, dtype=bool)

    def ev(t, b):
        z = center[b] + scale[b] * contour.point(t)
        f, g = evaluate(z, b)
        f = np.asarray(f, dtype=complex)
        out.evaluations += np.bincount(b, minlength=nbatch)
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
        absf = np.abs(f)
        _group_min(absf, b, z, out.min_abs_f, np.full(nbatch, np.nan + 0j))
        return z, f, g

    t0 = _initial_t(contour, n_initial)
    m = t0.size
    b0 = np.repeat(np.arange(nbatch), m)
    tt = np.tile(t0, nbatch)
    z0, f0, g0 = ev(tt, b0)
    nxt = np.arange(b0.size).reshape(nbatch, m)
    nxt = np.roll(nxt, -1, axis=1).ravel()
    b, ta = b0, tt
    tb = np.where(nxt % m == 0, contour.npieces, tt[nxt])
    za, zb, fa, fb = z0, z0[nxt], f0, f0[nxt]
    ga, gb = (g0, g0[nxt]) if with_dlog else (None, None)

    while b.size:
        keep = alive[b]
        if not np.all(keep):
            b, ta, tb, za, zb, fa, fb = (x[keep] for x in (b, ta, tb, za, zb, fa, fb))
            if with_dlog:
                ga, gb = ga[keep], gb[keep]
            if not b.size:
                break
        dz = zb - za
        tm = 0.5 * (ta + tb)
        if with_dlog:
            lr = np.log(fb / fa)
            pred = 0.5 * (ga + gb) * dz
            ok = ((np.abs(ga * dz) < theta) & (np.abs(gb * dz) < theta)
                  & (np.abs(lr - pred) < ctol))
            dist = 1.0 / np.maximum(np.abs(ga), np.abs(gb))
            incr = lr.imag[ok]
        else:
            zm, fm, _ = ev(tm, b)
            l1, l2 = np.log(fm / fa), np.log(fb / fm)
            ok = ((np.abs(l1) < theta) & (np.abs(l2) < theta) & (np.abs(l2 - l1) < ctol)
                  & alive[b])
            dist = np.minimum(np.abs(zm - za) / np.maximum(np.abs(l1), 1e-300),
                              np.abs(zb - zm) / np.maximum(np.abs(l2), 1e-300))
            incr = (l1 + l2).imag[ok]
        out.winding += np.bincount(b[ok], weights=incr, minlength=nbatch)
        _group_min(dist[ok], b[ok], za[ok], out.min_distance, out.min_distance_at)

        rej = ~ok
        if not np.any(rej):
            break
        br = b[rej]
        tiny = np.abs(dz[rej]) < step_floor[br]
        over = out.evaluations[br] > max_evaluations
        if np.any(tiny):
            out.fail(br[tiny], "root-near-contour", za[rej][tiny])
            alive[br[tiny]] = False
        if np.any(over):
            out.fail(br[over], "budget", za[rej][over])
            alive[br[over]] = False
        sel = rej & alive[b]
        if not np.any(sel):
            break
        bs = b[sel]
        if with_dlog:
            zm_s, fm_s, gm_s = ev(tm[sel], bs)
        else:
            zm_s, fm_s = zm[sel], fm[sel]
        b = np.concatenate([bs, bs])
        ta = np.concatenate([ta[sel], tm[sel]])
        tb = np.concatenate([tm[sel], tb[sel]])
        za, zb = np.concatenate([za[sel], zm_s]), np.concatenate([zm_s, zb[sel]])
        fa, fb = np.concatenate([fa[sel], fm_s]), np.concatenate([fm_s, fb[sel]])
        if with_dlog:
            ga, gb = np.concatenate([ga[sel], gm_s]), np.concatenate([gm_s, gb[sel]])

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


_MESSAGES = {
    "root-near-contour": "a zero lies on or within about {d:.3g} of the contour near {z:.6g}",
    "not-finite": "f or f'/f is not finite at the contour point {z:.6g}",
    "budget": "evaluation budget exhausted (max_evaluations={n}) near {z:.6g}",
    "not-integer": "the accumulated phase is not an integer multiple of 2 pi",
}


def count_zeros(f: Callable, contour: Contour, df: Callable | None = None, *,
                n_initial: int = N_INITIAL, theta: float = THETA, ctol: float = CTOL,
                min_distance: float = MIN_DISTANCE,
                max_evaluations: int = MAX_EVALUATIONS) -> CountResult:
    """Number of zeros of ``f`` inside ``contour`` (Eq. 1), certified.

    Parameters
    ----------
    f : callable
        Vectorised ``f(z) -> complex ndarray``, analytic inside and on the contour.
    contour : Contour
    df : callable, optional
        ``f'(z)``; enables the logarithmic-derivative test (fewer evaluations).
    n_initial, theta, ctol, max_evaluations
        Sampling controls (see the module docstring).
    min_distance : float
        Relative to the contour's diameter: zeros closer to the contour than
        this are treated as lying on it.

    Returns
    -------
    CountResult

    Raises
    ------
    RootCountError
        If the count cannot be certified (zero on/near the contour, ``f`` not
        finite, budget exhausted); ``err.result`` holds the partial
        :class:`CountResult`.
    """
    if not isinstance(contour, Contour):
        raise ValueError(f"contour must be a Contour, got {type(contour).__name__}")
    if not (min_distance > 0 and np.isfinite(min_distance)):
        raise ValueError(f"min_distance must be positive and finite, got {min_distance!r}")

    if df is None:
        def evaluate(z, b):
            return f(z), None
    else:
        def evaluate(z, b):
            fz = np.asarray(f(z), dtype=complex)
            with np.errstate(divide="ignore", invalid="ignore"):
                return fz, np.asarray(df(z), dtype=complex) / fz

    wb = winding_numbers(evaluate, contour, 1, with_dlog=df is not None,
                         n_initial=n_initial, theta=theta, ctol=ctol,
                         min_distance=min_distance, max_evaluations=max_evaluations)
    return _result_from_batch(wb, 0, contour, max_evaluations, min_distance)


def _result_from_batch(wb: WindingBatch, k: int, contour, max_evaluations, min_distance,
                       raise_error: bool = True) -> CountResult:
    status = wb.status[k]
    if status == "ok":
        return CountResult(wb.count[k], wb.evaluations[k], wb.min_abs_f[k],
                           wb.min_distance[k], "ok", "", (), wb.winding[k], contour)
    z = wb.suspect[k]
    msg = _MESSAGES[status].format(z=z, d=min_distance * contour.diameter, n=max_evaluations)
    res = CountResult(None, wb.evaluations[k], wb.min_abs_f[k], wb.min_distance[k], status,
                      msg, [] if np.isnan(z) else [z], wb.winding[k], contour)
    if raise_error:
        err = RootCountError(f"count not certified on {contour!r}: {msg}")
        err.result = res
        raise err
    return res

"""Polishing collocation proposals into roots of ``det Delta``: clusters, multiplicities, real roots.

For ``Delta(lam) = lam I - A_0 - sum_k A_k exp(-lam tau_k)`` (see
:mod:`ddecont.roots.spectral`), proposals ``z_j`` (eigenvalues of the collocated
generator, or a polynomial's companion matrix) become roots by Newton's method on
``det Delta`` with the step ``m / tr(Delta^-1 Delta')``
(:func:`~ddecont.roots.newton.newton_ratio`):

* **clusters.**  Proposals closer than :data:`CLUSTER_TOL` ``(1 + |z|)`` to each other
  (single linkage) are one cluster of size ``m``: a root of multiplicity ``m`` splits
  into ``m`` nearby eigenvalues (by rounding, or ``eps^(1/m)`` for a Jordan block).
  Newton with multiplicity ``m`` from the cluster's mean converges quadratically where
  plain Newton is linear (rate ``1 - 1/m``).  The multiplicity is *certified*: the
  argument-principle count (:func:`~ddecont.roots.counting.count_zeros`) of ``det Delta``
  in the disc ``|lam - w| < r`` about the iterate ``w`` must be ``m``, with ``r`` ten
  times the cluster's spread (at least ``1e-6 (1 + |w|)``, where a double root's
  ``det Delta`` is still well above rounding) and at most half the distance to the
  nearest other proposal.  Such a root is reported with multiplicity ``m`` meaning
  "``m`` roots, with multiplicity, within ``r`` of ``w``".  The disc is counted only for
  the roots whose multiplicity the caller uses (``first``, ``right_of`` of
  :func:`polished_set`); a cluster that fails (Newton leaves, the count differs) is
  polished member by member as below;
* **single proposals.**  Plain Newton; a proposal that does not converge or jumps farther
  than ``0.1 (1 + |z|)`` is dropped (its root's own proposal finds it); iterates within
  ``1e-7 (1 + |z|)`` of each other are one root whose multiplicity is their number,
  re-polished with that multiplicity;
* **real roots of real systems** (:func:`snap_real`).  Where ``A_0`` and every ``A_k``
  are real, ``det Delta(conj lam) = conj det Delta(lam)``: roots come in conjugate pairs.
  For a simple root ``z`` with ``|Im z| <= REAL_TOL (1 + |z|)``, let ``D`` be the disc
  about the *real* point ``Re z`` of radius ``r = max(2 |Im z|, 1e-9 (1 + |z|))``
  (it contains ``z``).  If ``det Delta`` has exactly one zero ``w`` in ``D`` (certified
  count), then ``conj w``, also a zero and also in ``D`` (``D`` is symmetric about the
  real axis), is ``w``: the root is real, and ``Re z`` is within ``r`` of it.  It is
  reported as ``Re z + 0j``.  Complex systems and multiple roots are left alone (a real
  double root and a close conjugate pair are not told apart by a count).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import RootCountError
from .contours import Circle
from .counting import count_zeros
from .newton import newton_ratio

__all__ = ["DelaySystem", "check_system", "polish_root", "polished_set", "disc_count",
           "snap_real", "CLUSTER_TOL", "REAL_TOL", "NEWTON_TOL", "NEWTON_MAXIT"]

#: Newton: relative step at which a root counts as converged, and iterations allowed.
NEWTON_TOL = 1e-13
NEWTON_MAXIT = 40
#: Proposals closer than this (relative) form one cluster.
CLUSTER_TOL = 1e-5
#: A simple root of a real system with ``|Im| <= REAL_TOL (1 + |z|)`` is tested for realness.
REAL_TOL = 1e-8
#: Plain Newton steps before a non-converging proposal is checked for linear convergence.
FIRST_STEPS = 6
#: Samples of a disc count before refinement.
DISC_SAMPLES = 48


class DelaySystem(NamedTuple):
    """``(A_0, delays, matrices)`` checked, complex, with the identity of their size."""

    A0: np.ndarray
    delays: list
    mats: list

    @property
    def real(self) -> bool:
        """Whether every matrix is real (roots then come in conjugate pairs)."""
        return not np.any(self.A0.imag) and not any(np.any(A.imag) for A in self.mats)


def check_system(A0, delays, matrices) -> DelaySystem:
    """Validated :class:`DelaySystem` (``ValueError`` naming the bad input)."""
    A0 = np.atleast_2d(np.asarray(A0, dtype=complex))
    n = A0.shape[0]
    if A0.shape != (n, n) or not np.all(np.isfinite(A0)):
        raise ValueError("A0 must be a finite square matrix")
    delays = [float(t) for t in delays]
    mats = [np.atleast_2d(np.asarray(A, dtype=complex)) for A in matrices]
    if len(mats) != len(delays):
        raise ValueError("one matrix per delay is needed")
    for t, A in zip(delays, mats):
        if not (math.isfinite(t) and t > 0):
            raise ValueError(f"delays must be finite and positive, got {t!r}")
        if A.shape != (n, n) or not np.all(np.isfinite(A)):
            raise ValueError("each delayed matrix must be finite and of A0's shape")
    return DelaySystem(A0, delays, mats)


def _det_ratio(z, s: DelaySystem):
    """``(1, tr(Delta(z)^-1 Delta'(z)))``: ``det Delta / (det Delta)'`` as a quotient."""
    n = s.A0.shape[0]
    eye = np.eye(n)
    e = [np.exp(-z * t) for t in s.delays]
    Dl = z * eye - s.A0 - sum((A * ei for A, ei in zip(s.mats, e)), np.zeros((n, n)))
    Dp = eye + sum((t * A * ei for t, A, ei in zip(s.delays, s.mats, e)), np.zeros((n, n)))
    if not (np.all(np.isfinite(Dl)) and np.all(np.isfinite(Dp))):
        return math.nan, math.nan
    try:
        return 1, np.trace(np.linalg.solve(Dl, Dp))
    except np.linalg.LinAlgError:
        return 0, 1  # Delta(z) singular: z is a root to working precision


def _newton(z, s: DelaySystem, multiplicity=1, maxit=NEWTON_MAXIT, tol=NEWTON_TOL):
    with np.errstate(all="ignore"):
        return newton_ratio(lambda w: _det_ratio(w, s), complex(z), multiplicity=multiplicity,
                            tol=tol, maxit=maxit)


def polish_root(z, A0, delays, matrices, *, tol: float = NEWTON_TOL, maxit: int = NEWTON_MAXIT,
                multiplicity: int = 1):
    """Newton on ``det Delta``: ``(root, converged)`` from the start ``z``.

    The step is ``multiplicity / tr(Delta^-1 Delta')`` (Newton for a root of that multiplicity,
    :func:`~ddecont.roots.newton.newton_ratio`); a singular ``Delta(z)`` makes ``z`` a root to
    working precision (converged), a non-finite ``Delta`` (a spurious far-left proposal
    overflowing) or a vanishing trace does not converge.
    """
    res = _newton(z, check_system(A0, delays, matrices), multiplicity, maxit, tol)
    return res.root, res.converged


def _det_and_derivative(z, s: DelaySystem):
    """``det Delta(z)`` and its derivative ``det Delta tr(Delta^-1 Delta')`` on an array ``z``."""
    z = np.asarray(z, dtype=complex)
    n = s.A0.shape[0]
    eye = np.eye(n)
    D = z[..., None, None] * eye - s.A0
    Dp = np.broadcast_to(eye, D.shape).astype(complex)
    for t, A in zip(s.delays, s.mats):
        e = np.exp(-z * t)[..., None, None]
        D = D - e * A
        Dp = Dp + t * e * A
    det = np.linalg.det(D)
    with np.errstate(all="ignore"):
        tr = np.trace(np.linalg.solve(D, Dp), axis1=-2, axis2=-1)
    return det, det * tr


def disc_count(center, radius, s: DelaySystem):
    """Certified number of zeros of ``det Delta`` in ``|lam - center| < radius``; None if the
    count cannot be certified (a zero on or near the circle)."""
    last: list = [None, None]

    def both(z):  # count_zeros asks for f(z), then f'(z) at the same points: compute once
        if last[0] is not z:
            last[:] = [z, _det_and_derivative(z, s)]
        return last[1]

    try:
        return count_zeros(lambda z: both(z)[0], Circle(center, radius), lambda z: both(z)[1],
                           n_initial=DISC_SAMPLES).count
    except (RootCountError, ValueError):
        return None


def _clusters(props):
    """Single-linkage groups of ``props`` closer than ``CLUSTER_TOL (1 + |z|)``: index lists."""
    n = len(props)
    label = list(range(n))
    for i in range(n):
        for j in range(i + 1, n):
            if abs(props[i] - props[j]) <= CLUSTER_TOL * (1 + abs(props[i])):
                old, new = label[j], label[i]
                label = [new if lb == old else lb for lb in label]
    groups: dict = {}
    for i, lb in enumerate(label):
        groups.setdefault(lb, []).append(i)
    return list(groups.values())


def _disc_radius(w, spread, props, exclude):
    """``max(10 spread, 1e-6 (1 + |w|))``, at most half the distance from ``w`` to the
    proposals not in ``exclude``."""
    others = np.delete(props, exclude)
    gap = np.min(np.abs(others - w)) if others.size else math.inf
    return min(max(10.0 * spread, 1e-6 * (1.0 + abs(w))), 0.5 * gap)


def _certified(w, m, c, spread, props, exclude, s: DelaySystem):
    """``(w, r)`` when the disc count of ``det Delta`` in ``|lam - w| < r`` is ``m``
    (``r`` from :func:`_disc_radius`); None otherwise (or when ``w`` left ``c`` by more than
    ``0.1 (1 + |c|)``)."""
    if not np.isfinite(w) or abs(w - c) > 0.1 * (1.0 + abs(c)):
        return None
    r = _disc_radius(w, spread, props, exclude)
    return (w, r) if r > 0 and disc_count(w, r, s) == m else None


def _cluster_newton(idx, props, s: DelaySystem):
    """Newton with multiplicity ``m = len(idx)`` from the cluster's mean: ``(root, radius)``
    with the disc radius still to certify (:func:`_disc_radius`); None where Newton fails."""
    m = len(idx)
    members = props[idx]
    c = complex(members.mean())
    res = _newton(c, s, multiplicity=m)
    w = res.root
    if not res.converged and not res.step <= 1e-6 * (1.0 + abs(w)):  # stalled: ok
        return None
    if not np.isfinite(w) or abs(w - c) > 0.1 * (1.0 + abs(c)):
        return None
    r = _disc_radius(w, float(np.max(np.abs(members - c))), props, idx)
    return (w, r) if r > 0 else None


def _single(i, props, s: DelaySystem):
    """Newton from one proposal: ``(root, multiplicity, radius or None)`` or None.

    Plain Newton first (:data:`FIRST_STEPS` steps); one that has not converged by then is
    watched for one more step: linear convergence with step ratio ``q`` is that of a root
    of multiplicity ``m = 1 / (1 - q)``, and Newton with that ``m`` follows, certified as a
    cluster.  Otherwise plain Newton goes on, to :data:`NEWTON_MAXIT` steps in all.
    """
    z0 = props[i]
    res = _newton(z0, s, maxit=FIRST_STEPS)
    if not res.converged and np.isfinite(res.root):
        nxt = _newton(res.root, s, maxit=1)
        q = nxt.step / res.step if res.step > 0 else math.nan
        m = round(1.0 / (1.0 - q)) if 0.3 < q < 0.95 else 1
        if m > 1 and abs(q - (1.0 - 1.0 / m)) < 0.05:
            mod = _newton(nxt.root, s, multiplicity=m)
            if mod.converged:
                got = _certified(mod.root, m, z0, abs(mod.root - z0), props, [i], s)
                if got is not None:
                    return got[0], m, got[1]
        res = nxt if nxt.converged else _newton(nxt.root, s, maxit=NEWTON_MAXIT - FIRST_STEPS - 1)
    z = res.root
    if not res.converged or not np.isfinite(z) or abs(z - z0) > 0.1 * (1.0 + abs(z0)):
        return None
    return z, 1, None


def _add(got, found, pending=None):
    """Merge ``got = (root, mult, radius or None)`` into ``found`` (entries ``[root, mult,
    radius, pending]``): a root inside a disc is that disc's (its count includes it);
    roots without a disc within ``1e-7 (1 + |z|)`` are one root, multiplicities added."""
    z, m, r = got
    for f in found:
        if abs(z - f[0]) <= max(f[2] or 0.0, r or 0.0, 1e-7 * (1.0 + abs(z))):
            if f[2] is None and r is None:
                f[1] += m
            elif f[2] is None:  # a disc's root replaces the one without a disc inside it
                f[:] = [z, m, r, pending]
            return
    found.append([z, m, r, pending])


def _add_singles(idx, props, s, found):
    for i in idx:
        one = _single(i, props, s)
        if one is not None:
            _add(one, found)


def _matters(found, neutral, first, right_of):
    """Indices of the entries whose multiplicity is used: the ``first`` non-neutral ones by
    decreasing real part, and all right of ``right_of``."""
    found.sort(key=lambda f: root_order(f[0]))
    out, seen = [], 0
    for j, f in enumerate(found):
        is_neutral = any(abs(f[0] - ln) <= 1e-6 * (1.0 + abs(ln)) for ln, _ in neutral)
        if first is None or seen < first or f[0].real > right_of:
            out.append(j)
        seen += 0 if is_neutral else 1
    return out


def polished_set(eigs, s: DelaySystem, neutral, keep: int, first: int | None = None,
                 right_of: float = -math.inf):
    """Polish the ``keep`` rightmost proposals: ``[(root, multiplicity)]`` minus neutral roots,
    by decreasing real part (module docstring).

    A cluster's multiplicity is certified (its disc counted) only where it is used: for the
    ``first`` rightmost non-neutral roots and those right of ``right_of`` (all when ``first``
    is None); further left a cluster's root is a converged Newton root whose multiplicity
    (the cluster's size) is not certified -- callers read only the roots they certified.
    A cluster whose certificate fails is polished member by member instead.
    """
    order = np.lexsort((-eigs.imag, -eigs.real))
    props = np.asarray(eigs[order][:keep], dtype=complex)
    found: list = []
    for idx in _clusters(props):
        got = _cluster_newton(idx, props, s) if len(idx) > 1 else None
        if got is not None:
            _add((got[0], len(idx), got[1]), found, pending=idx)
        else:
            _add_singles(idx, props, s, found)
    while True:
        todo = [j for j in _matters(found, neutral, first, right_of) if found[j][3] is not None]
        if not todo:
            break
        z, m, r, idx = found[todo[0]]
        if disc_count(z, r, s) == m:
            found[todo[0]][3] = None
        else:
            del found[todo[0]]
            _add_singles(idx, props, s, found)
    for f in found:
        if f[1] > 1 and f[2] is None:
            f[0] = _newton(f[0], s, multiplicity=f[1]).root
    return _remove_neutral([(z, m) for z, m, _, _ in found], neutral)


def _remove_neutral(found, neutral):
    left = {i: k for i, (_, k) in enumerate(neutral)}
    roots = []
    for z, m in found:
        hit = next((i for i, (ln, _) in enumerate(neutral)
                    if left[i] > 0 and abs(z - ln) <= 1e-6 * (1.0 + abs(ln))), None)
        if hit is not None:
            used = min(m, left[hit])
            left[hit] -= used
            m -= used
            if m == 0:
                continue
        roots.append((z, m))
    roots.sort(key=lambda r: root_order(r[0]))
    return roots


def root_order(z):
    """Decreasing real part (ties to 10 digits: conjugate pairs), then decreasing imaginary part."""
    return (-float(f"{z.real:.10e}"), -z.imag)


def snap_real(roots, mults, s: DelaySystem) -> list:
    """``roots`` with each simple root of a real system certified real given ``Im = 0``
    (module docstring); other roots unchanged."""
    if not s.real:
        return list(roots)
    out = []
    for z, m in zip(roots, mults):
        z = complex(z)
        if m == 1 and z.imag != 0 and abs(z.imag) <= REAL_TOL * (1.0 + abs(z)):
            r = max(2.0 * abs(z.imag), 1e-9 * (1.0 + abs(z)))
            if disc_count(z.real, r, s) == 1:
                z = complex(z.real, 0.0)
        out.append(z)
    return out

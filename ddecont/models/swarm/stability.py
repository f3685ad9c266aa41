"""Linear stability of the swarm's ring and rotating states, at a point and on (a, tau) maps.

A state is decided by the *families* of its characteristic equation
(:mod:`.characteristic`):

``ring``
    * ``first-harmonic`` -- Eq. (6) times its denominators, complex
      coefficients.  The harmonics ``k = +1`` and ``k = -1`` are complex
      conjugates of each other (one real perturbation), so Eq. (6) is counted
      once, as one complex equation.  Neutral root ``-i sqrt(a/m)``
      (translation) divided out.  Counted by the argument principle
      (:func:`~ddecont.roots.count_unstable`).
    * ``other-harmonics`` -- every ``k != +-1``: ``lam (m lam^3 + 2 alpha lam^2
      + 4 a lam + 4 a alpha/m)``; the cubic is Routh-Hurwitz stable for *all*
      positive parameters, proved symbolically
      (:func:`~ddecont.symbolic.routh.prove_hurwitz_stable`, run here); the
      neutral root ``0`` is excluded.  Contributes 0 to the count.

``rotating`` (``Omega``, ``R`` from Eqs. 8-9, branch ``Omega tau in (2 pi n, 2 pi (n+1))``)
    * ``nonhomogeneous`` -- the quartic of Eq. (11); each of its four roots is
      counted once (not times the ``N - 1`` modes sharing it).  Roots from the
      companion matrix, the count cross-checked against the Routh array
      (:func:`ddecont.roots.polynomial.count_polynomial_unstable`).
    * ``homogeneous`` -- centre-of-mass modes, keeps ``exp(-lam tau)``; neutral
      roots ``0, +-i Omega`` divided out; argument-principle count.

Convention for ``stable``: ``True`` iff no family has a non-neutral root with
``Re lam >= 0``, i.e. the state is linearly *asymptotically* stable modulo its
symmetries.  A non-neutral root on the imaginary axis (``|Re lam| <= AXIS_TOL
* scale``, the tolerance of :mod:`ddecont.roots.unstable`) with none to its
right is a marginal case (a bifurcation point): ``stable`` is ``False``,
``unstable`` is ``0`` and ``marginal`` is ``True``.  Mirror images
(``Omega -> -Omega``, counter-rotating rings) have the same stability.
"""

from __future__ import annotations

import sys
from functools import lru_cache

import numpy as np

from ..._validation import check_params, check_positive
from ...errors import RootCountError, StateDoesNotExist
from ...roots import count_unstable, count_unstable_grid
from ...roots.polynomial import AXIS_TOL, count_polynomial_unstable, polynomial_unstable_counts
from ...roots.rightmost_bracket import rightmost_root
from .characteristic import FAMILIES, characteristic_function, symbolic_family
from .states import rotating_state
from .stability_result import FamilyStability, StabilityMap, StabilityResult

__all__ = ["stability", "stability_map", "grid_axis", "polynomial_unstable_counts",
           "StabilityResult", "StabilityMap", "FamilyStability", "STATES"]

STATES = ("ring", "rotating")
_EQUATION = {"first-harmonic": "Eq. (6)", "other-harmonics": "ring harmonics k != +-1",
             "nonhomogeneous": "Eq. (11)", "homogeneous": "homogeneous modes A_j = A, B_j = B"}


def _check_state(state) -> str:
    if state not in STATES:
        raise ValueError(f"parameter 'state' must be one of {', '.join(STATES)}, got {state!r}")
    return state


def _check_branch(branch, state) -> int:
    try:
        k = int(str(branch).strip()) if isinstance(branch, str) else int(branch)
    except (TypeError, ValueError):
        k = None
    if k is None or isinstance(branch, bool) or (not isinstance(branch, str) and k != branch) or k < 0:
        raise ValueError(f"parameter 'branch' must be a non-negative integer, got {branch!r}")
    if state == "ring" and k != 0:
        raise ValueError("parameter 'branch' applies to the rotating state only (the ring has one)")
    return k


def grid_axis(name: str, start, stop, num, count_name: str | None = None) -> np.ndarray:
    """``numpy.linspace(start, stop, num)`` of positive values, checked.

    ``ValueError`` names ``'<name> start'``, ``'<name> stop'`` or ``count_name``
    (default ``'N<name>'``) -- the CLI passes ``NA`` / ``NT``.
    """
    count_name = count_name or f"N{name}"
    lo, hi = check_positive(f"{name} start", start), check_positive(f"{name} stop", stop)
    try:
        n = int(str(num)) if isinstance(num, str) else int(num)
    except ValueError:
        n = None
    if n is None or n < 1 or (not isinstance(num, str) and n != num):
        raise ValueError(f"parameter '{count_name}' (points along {name}) must be a positive "
                         f"integer, got {num!r}")
    if n > 1 and not hi > lo:
        raise ValueError(f"parameter '{name} stop' must exceed '{name} start', got {lo!r} .. {hi!r}")
    return np.linspace(lo, hi, n)


# ------------------------------------------------------------------ polynomial families
@lru_cache(maxsize=None)
def _poly_coefficients(state: str, family: str):
    """Numpy callables for the coefficients (highest first) of a polynomial family.

    ``other-harmonics`` is divided by its neutral factor ``lam`` (its constant
    coefficient is identically 0, checked symbolically in
    :func:`_other_harmonics_proof`).
    """
    cf = characteristic_function(state, family)
    coeffs = cf.polynomial_coefficient_functions()
    if family == "other-harmonics":
        coeffs = coeffs[:-1]
    return cf.parameters, coeffs


def _coefficient_arrays(state, family, params: dict) -> np.ndarray:
    names, fns = _poly_coefficients(state, family)
    vals = [np.asarray(params[p], dtype=float) for p in names]
    shape = np.broadcast(*vals).shape
    return np.stack([np.broadcast_to(np.asarray(fn(*vals), dtype=float), shape) for fn in fns],
                    axis=-1)


# ------------------------------------------------------------------ families at a point
@lru_cache(maxsize=None)
def _other_harmonics_proof() -> str:
    """The Routh-Hurwitz proof text, through the derivation cache (the proof runs on a miss)."""
    from .characteristic import load_cached, store_cached

    key = "ring/other-harmonics/proof"
    rec = load_cached(key)
    if rec is not None and isinstance(rec.get("text"), str):
        return rec["text"]
    text = _run_other_harmonics_proof()
    store_cached(key, {"text": text, "symbols": []})
    return text


def _run_other_harmonics_proof() -> str:
    import sympy as sp

    from ...characteristic import LAM
    from ...symbolic.routh import prove_hurwitz_stable

    sym = symbolic_family("ring", "other-harmonics")
    if sp.simplify(sp.Poly(sp.expand(sym["expr"]), LAM).all_coeffs()[-1]) != 0:
        raise AssertionError("ring other-harmonics polynomial lost its neutral root 0")
    pos = {s: sp.Symbol(s.name, positive=True) for s in sym["expr"].free_symbols if s != LAM}
    cubic = sp.cancel(sym["expr"].subs(pos) / LAM)
    proof = prove_hurwitz_stable(cubic, LAM)
    if not proof["proved"]:
        raise RootCountError("the symbolic Routh-Hurwitz proof for the ring's other harmonics "
                             f"failed: {proof}")
    return (f"Routh-Hurwitz proof for all positive parameters: minors "
            f"{[str(mi) for mi in proof['minors']]} > 0")


def _numeric_family(state, family, params) -> FamilyStability:
    cf = characteristic_function(state, family)
    cnt = count_unstable(cf, **params)
    z = rightmost_root(cf, count=cnt, **params)
    tol = AXIS_TOL * cnt.radius
    if (cnt.count > 0) != (z.real > tol) or (not cnt.on_axis and cnt.count == 0 and z.real >= -tol):
        raise RootCountError(f"{state} {family}: the count ({cnt.count}, on axis {cnt.on_axis}) "
                             f"disagrees with the rightmost root {z:.6g} at {params}")
    return FamilyStability(
        family, FAMILIES[(state, family)], _EQUATION[family], cnt.count,
        [z0 for z0, k in cnt.on_axis for _ in range(k)], z, cnt.status,
        "argument principle on the right half disc (count_unstable); rightmost root by "
        "bisection of shifted counts", cf.neutral_root_labels)


def _polynomial_family(state, family, params, proof=None) -> FamilyStability:
    cf = characteristic_function(state, family)
    c = _coefficient_arrays(state, family, params)
    try:
        res = count_polynomial_unstable(c)
    except RootCountError as exc:
        raise RootCountError(f"{state} {family} at {params}: {exc}") from None
    status, method = res.status, res.method
    if proof is not None:
        if res.count or res.on_axis:
            raise RootCountError(f"ring other harmonics: numeric roots "
                                 f"{[complex(z) for z in res.roots]} contradict the symbolic "
                                 "stability proof")
        status, method = "proved", proof
    return FamilyStability(family, FAMILIES[(state, family)], _EQUATION[family], res.count,
                           res.on_axis, res.rightmost, status, method, cf.neutral_root_labels)


def stability(state, *, a, tau, m=1.0, alpha=1.0, beta=1.0, branch=0) -> StabilityResult:
    """Linear stability of the ring (Eq. 7) or rotating (Eqs. 8-9) state.

    Parameters
    ----------
    state : {"ring", "rotating"}
    a, tau, m, alpha, beta : float
        Parameters of Eq. (1), all positive.
    branch : int
        Rotating state only: ``Omega tau in (2 pi branch, 2 pi (branch + 1))``
        (0 = primary; for ``branch >= 1`` the solution with the larger
        ``Omega``, as :func:`~ddecont.models.swarm.states.rotating_state`).

    Returns
    -------
    StabilityResult
        ``unstable`` sums the families' counts (see the module docstring for
        the families, the counting convention and the meaning of ``stable``).

    Raises
    ------
    StateDoesNotExist
        Rotating state without a solution of Eq. (8) on the branch, or ``R^2 <= 0``.
    RootCountError
        If a count cannot be certified or two methods disagree.
    ValueError
        For a bad parameter (named in the message).
    """
    state = _check_state(state)
    p = check_params(a=a, tau=tau, m=m, alpha=alpha, beta=beta)
    k = _check_branch(branch, state)
    Omega = R = None
    if state == "ring":
        fams = [_numeric_family("ring", "first-harmonic", p),
                _polynomial_family("ring", "other-harmonics", p, proof=_other_harmonics_proof())]
    else:
        st = rotating_state(**p, branch=k)
        Omega, R = st.Omega, st.R
        q = {**p, "Omega": Omega}
        fams = [_polynomial_family("rotating", "nonhomogeneous", q),
                _numeric_family("rotating", "homogeneous", q)]
    return StabilityResult.from_families(state, fams, p, k, Omega, R)


# ------------------------------------------------------------------ maps
def _chunks(n, size):
    return [slice(s, min(s + size, n)) for s in range(0, n, size)]


def _count_numeric(cf, grid, fixed, bar, on_failure, chunk=500):
    """count_unstable_grid in chunks (progress); returns (count, on_axis bool)."""
    npts = next(iter(grid.values())).size
    count = np.full(npts, -1, dtype=int)
    axis = np.zeros(npts, dtype=bool)
    for sl in _chunks(npts, chunk):
        g = count_unstable_grid(cf, {k: v[sl] for k, v in grid.items()}, on_failure=on_failure,
                                **fixed)
        count[sl] = g.count
        for i in g.on_axis:
            axis[sl.start + i] = True
        bar.update(sl.stop - sl.start)
    return count, axis


def stability_map(state, a_values, tau_values, *, m=1.0, alpha=1.0, beta=1.0, branch=0,
                  on_failure: str = "raise", progress: bool = False) -> StabilityMap:
    """Unstable-root counts of a state on the grid ``a_values x tau_values``.

    Vectorised: :func:`~ddecont.roots.count_unstable_grid` for the ring's
    first harmonic and the rotating homogeneous family; the rotating quartic
    (Eq. 11) by :func:`~ddecont.roots.polynomial.polynomial_unstable_counts` on all points
    at once.
    Counts equal those of :func:`stability` point by point.

    Parameters
    ----------
    state : {"ring", "rotating"}
    a_values, tau_values : 1-D array_like of positive floats (``NA``, ``NT`` values)
    m, alpha, beta, branch : as for :func:`stability`
    on_failure : {"raise", "mark"}
        An uncertified point raises :class:`~ddecont.errors.RootCountError`, or
        is marked ``status == "failed"`` (count ``None`` in JSON).
    progress : bool
        Show a tqdm progress bar on stderr.

    Returns
    -------
    StabilityMap
        ``unstable[i, j]`` at ``(a_values[i], tau_values[j])``; ``-1`` (JSON
        ``null``) where the rotating state does not exist or a count failed.
    """
    from tqdm import tqdm

    state = _check_state(state)
    p = check_params(m=m, alpha=alpha, beta=beta)
    k = _check_branch(branch, state)
    if on_failure not in ("raise", "mark"):
        raise ValueError(f"parameter 'on_failure' must be 'raise' or 'mark', got {on_failure!r}")
    axes = {name: _map_axis(name, vals) for name, vals in (("a", a_values), ("tau", tau_values))}
    A, T = np.meshgrid(axes["a"], axes["tau"], indexing="ij")
    shape, a_f, t_f = A.shape, A.ravel(), T.ravel()
    bar = tqdm(total=a_f.size, disable=not progress, file=sys.stderr, unit="pt",
               desc=f"{state} stability map")
    try:
        if state == "ring":
            fam_counts, exists, ok, total, axis = _ring_map(a_f, t_f, p, bar, on_failure)
            Omega = None
        else:
            fam_counts, exists, ok, total, axis, Omega = _rotating_map(a_f, t_f, p, k, bar,
                                                                       on_failure)
            Omega = Omega.reshape(shape)
    finally:
        bar.close()
    status = np.full(a_f.size, "absent", dtype=object)
    status[exists] = "failed"
    status[ok] = np.where(total[ok] > 0, "unstable", np.where(axis[ok], "marginal", "stable"))
    total = np.where(ok, total, -1)
    return StabilityMap(state, axes["a"], axes["tau"], total.reshape(shape),
                        status.reshape(shape), {n: c.reshape(shape) for n, c in fam_counts.items()},
                        p, k, Omega)


def _map_axis(name, vals) -> np.ndarray:
    arr = np.asarray(vals, dtype=float)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"parameter '{name}_values' must be a non-empty 1-D array")
    if not np.all(np.isfinite(arr) & (arr > 0)):
        raise ValueError(f"parameter '{name}_values' must hold finite positive numbers")
    return arr


def _ring_map(a_f, t_f, p, bar, on_failure):
    """Ring counts on the flattened grid: ``(family counts, exists, ok, total, on_axis)``."""
    cnt, axis = _count_numeric(characteristic_function("ring", "first-harmonic"),
                               {"a": a_f, "tau": t_f}, p, bar, on_failure)
    _other_harmonics_proof()
    fam_counts = {"first-harmonic": cnt,
                  "other-harmonics": np.zeros(a_f.size, dtype=int)}  # proved stable
    return fam_counts, np.ones(a_f.size, dtype=bool), cnt >= 0, cnt, axis


def _rotating_map(a_f, t_f, p, k, bar, on_failure):
    """Rotating counts on the flattened grid: ``(family counts, exists, ok, total, on_axis, Omega)``."""
    npts = a_f.size
    Omega = np.full(npts, np.nan)
    for i in range(npts):
        try:
            Omega[i] = rotating_state(a=a_f[i], tau=t_f[i], **p, branch=k).Omega
        except StateDoesNotExist:
            pass
    ex = np.flatnonzero(np.isfinite(Omega))
    bar.update(npts - ex.size)
    q = {"a": a_f[ex], "tau": t_f[ex], "Omega": Omega[ex], **p}
    qc, _, qaxis, cert = polynomial_unstable_counts(
        _coefficient_arrays("rotating", "nonhomogeneous", q).reshape(ex.size, -1)) \
        if ex.size else (np.zeros(0, int), None, np.zeros((0, 4), bool), np.zeros(0, bool))
    if on_failure == "raise" and not np.all(cert):
        j = ex[np.flatnonzero(~cert)[0]]
        raise RootCountError(f"rotating quartic count not certified at a={a_f[j]}, "
                             f"tau={t_f[j]}: eigenvalues and Routh array disagree")
    hc, haxis = _count_numeric(characteristic_function("rotating", "homogeneous"),
                               {"a": q["a"], "tau": q["tau"], "Omega": q["Omega"]},
                               p, bar, on_failure)
    fam_counts = {"nonhomogeneous": np.full(npts, -1, dtype=int),
                  "homogeneous": np.full(npts, -1, dtype=int)}
    fam_counts["nonhomogeneous"][ex] = np.where(cert, qc, -1)
    fam_counts["homogeneous"][ex] = hc
    exists = np.zeros(npts, dtype=bool)
    exists[ex] = True
    axis = np.zeros(npts, dtype=bool)
    axis[ex] = qaxis.any(axis=1) | haxis
    ok = np.zeros(npts, dtype=bool)
    ok[ex] = cert & (hc >= 0)
    total = np.full(npts, -1, dtype=int)
    total[ex] = np.where(ok[ex], fam_counts["nonhomogeneous"][ex] + hc, -1)
    return fam_counts, exists, ok, total, axis, Omega

"""Branches of equilibria in one parameter, with stability and their fold and Hopf points.

Model-free: the equilibrium equations come as an
:class:`~ddecont.bifurcation.blocks.EquationBlock` ``F(x; p) = 0`` in named
state unknowns ``x`` (``n`` equations), and stability from a
:class:`~ddecont.characteristic.CharacteristicFunction` ``f(lam; x, p)`` whose
parameters include the state names (the linearisation about a generic state).

* :func:`find_equilibria` -- every solution of ``F(x; p) = 0`` reached from a
  spread of guesses (:func:`~ddecont.roots.zero_solve.solve_zero`: certified Newton,
  else ``scipy.optimize.root``), deduplicated;
* :func:`continue_equilibria` -- pseudo-arclength continuation of each
  branch in the free parameter ``P`` over ``[lo, hi]`` from every start
  (through folds), the certified unstable count at every point
  (:func:`~ddecont.roots.count_unstable`), and the special points where it
  changes: ``fold`` (a real root through 0: ``det dF/dx`` changes sign,
  located by the continuation's event machinery; its ``bifurcation`` key tells a
  genuine fold from a branch point -- ``transcritical``, ``pitchfork`` -- located
  on a regular extended system, see :mod:`~ddecont.bifurcation.zero_eigenvalue`)
  and ``hopf`` (a pair
  crosses: the square system ``f(i omega; x, P) = 0``, ``F(x; P) = 0`` in
  ``(omega, x, P)`` solved by Newton).

Conventions: ``lam = i omega`` with ``omega > 0`` reported (real
coefficients).  A point where ``F`` or its Jacobian is not finite (a division
by zero, a real power of a negative number: a closed-form equilibrium that
turns complex) ends its branch with status ``singular``.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np

from ..continuation import ContinuationParameters, continue_curve
from ..continuation.branch import Branch, SpecialKind, SpecialPoint, Status
from ..continuation.events import Event
from ..errors import ContinuationError, RootCountError
from ..roots import count_unstable
from ..roots.zero_solve import ZeroSolution, solve_zero
from .blocks import EquationBlock, hopf_block
from .equilibrium_result import EquilibriumBranch, EquilibriumResult
from .frequency_guess import hopf_frequency_guesses
from .systems import DefiningSystem
from .zero_eigenvalue import fold_point

__all__ = ["find_equilibria", "continue_equilibria", "EquilibriumBranch",
           "EquilibriumResult", "SingularModel", "hopf_frequency_guesses"]

#: Branches stop when a state coordinate leaves [-STATE_MAX, STATE_MAX].
STATE_MAX = 1e6
#: Two equilibria closer than this (relative, max norm) are the same.
DEDUP_TOL = 1e-6


class SingularModel(ArithmeticError):
    """``F`` or its Jacobian is not finite at a point (the model is singular there)."""


def _finite(v, where):
    v = np.asarray(v, dtype=float)
    if not np.all(np.isfinite(v)):
        raise SingularModel(f"the model is singular at {where} (non-finite {v.tolist()})")
    return v


class _Problem:
    """``F(x, P) = 0`` as arrays, from a block in named variables."""

    def __init__(self, block: EquationBlock, state: Sequence[str], free: str, fixed: Mapping):
        self.block, self.state, self.free = block, tuple(state), free
        self.fixed = dict(fixed)
        self.names = self.state + (free,)
        self.system = DefiningSystem(self.names, [block], self.fixed, "equilibrium")

    def values(self, y) -> dict:
        v = dict(self.fixed)
        v.update(zip(self.names, (float(c) for c in y)))
        return v

    def residual(self, y):
        with np.errstate(all="ignore"):
            return _finite(self.block.residual(self.values(y)), self._where(y))

    def jacobian(self, y):
        with np.errstate(all="ignore"):
            return _finite(self.system.jacobian(y), self._where(y))

    def det_x(self, y) -> float:
        """``det dF/dx``: ``f(0) = det(-dF/dx)`` up to the sign ``(-1)^n``."""
        J = self.jacobian(y)[:, :len(self.state)]
        return float(np.linalg.det(J))

    def _where(self, y):
        return ", ".join(f"{n} = {c:.10g}" for n, c in zip(self.names, y))


def find_equilibria(block: EquationBlock, state: Sequence[str], at: Mapping[str, float],
                    guesses: Sequence[Sequence[float]], *, tol: float = 1e-10,
                    on_solution: Callable[[np.ndarray, ZeroSolution], None] | None = None
                    ) -> list:
    """Solutions of ``F(x; p) = 0`` at the parameters ``at`` from each guess, deduplicated.

    Each guess goes to :func:`~ddecont.roots.zero_solve.solve_zero` (certified Newton
    with the block's Jacobian, else ``scipy.optimize.root`` ``hybr`` and a polish); a
    solution is kept when it converged, ``max|F| <= tol * (1 + max|x|)``, every coordinate
    finite.  ``on_solution(guess, solution)`` (optional) is called with every guess's
    :class:`~ddecont.roots.zero_solve.ZeroSolution`, kept or not (which method gave it,
    or why none did).  Returns a list of arrays (order of first discovery).
    """
    state = tuple(state)
    sysx = DefiningSystem(state, [block], dict(at), "equilibrium")
    out = []
    for g in guesses:
        g = np.asarray(g, dtype=float)
        sol = solve_zero(lambda x: _finite(sysx.residual(x), "guess"),
                         lambda x: _finite(sysx.jacobian(x), "guess"), g, tol=tol)
        if on_solution is not None:
            on_solution(g, sol)
        if not sol.converged:
            continue
        x = sol.x
        if not any(np.max(np.abs(x - y)) <= DEDUP_TOL * (1 + np.max(np.abs(y))) for y in out):
            out.append(x)
    return out


def _count(cf, values):
    try:
        return count_unstable(cf, params=values).count
    except (RootCountError, ValueError, ZeroDivisionError, OverflowError):
        return None


def _on_branch(y, branches, scale):
    for b in branches:
        d = np.max(np.abs(b.branch.points - y) / scale, axis=1)
        if np.min(d) <= 1e-5:
            return True
    return False


def continue_equilibria(cf, block: EquationBlock, state: Sequence[str], free: str,
                        p_range, starts: Sequence[Sequence[float]], *,
                        fixed: Mapping[str, float] | None = None,
                        variables: Sequence[str] | None = None,
                        starts_hi: Sequence[Sequence[float]] = (),
                        params: ContinuationParameters | None = None,
                        progress: Callable[[str], None] | None = None,
                        done: Sequence[EquilibriumBranch] = (),
                        on_branch: Callable[[EquilibriumBranch], None] | None = None
                        ) -> EquilibriumResult:
    """Continue every branch of equilibria through ``starts`` (states at ``P = lo``).

    Parameters
    ----------
    cf : CharacteristicFunction
        ``f(lam; x, p)`` with the state names among its parameters.
    block : EquationBlock
        ``F(x; p)`` (``len(state)`` equations) with gradients in the state and ``free``.
    state : sequence of str
        Names of the state unknowns (parameters of ``cf`` and variables of ``block``).
    free : str
        The continued parameter ``P``.
    p_range : (lo, hi)
    starts : sequence of arrays
        Equilibria at ``P = lo`` (e.g. from :func:`find_equilibria`); a start
        that lies on an already continued branch is skipped.
    starts_hi : sequence of arrays
        Equilibria at ``P = hi``, continued towards ``lo`` when not on a branch
        already (branches born at a fold inside the range, which no start at
        ``lo`` reaches).
    fixed : mapping
        Values of the other parameters.
    variables : sequence of str, optional
        Names to report the state under (default ``state``).
    done : sequence of EquilibriumBranch
        Branches finished by an earlier run of the same request (a resume file):
        they come first, in their order, and the starts on them are skipped.
    on_branch : callable, optional
        ``on_branch(branch)`` once each new branch is finished (analysed).
    params : ContinuationParameters, optional
        Steps are in the unknowns scaled by ``1 + |x|`` at the start (states) and by
        ``hi - lo`` (``P``); default ``h_max = 0.03``.

    Returns
    -------
    EquilibriumResult
    """
    lo, hi = (float(v) for v in p_range)
    if not lo < hi:
        raise ValueError(f"range of {free!r} must be increasing, got [{lo}, {hi}]")
    prob = _Problem(block, state, free, dict(fixed or {}))
    p = params or ContinuationParameters(h_initial=0.004, h_min=1e-9, h_max=0.03,
                                         max_steps=3000)
    branches, skipped = list(done), []
    for x0, at, sign in [(x, lo, 1.0) for x in starts] + [(x, hi, -1.0) for x in starts_hi]:
        y0 = np.concatenate([np.asarray(x0, dtype=float), [at]])
        scale = np.concatenate([1 + np.abs(y0[:-1]), [1 + abs(at)]])
        if _on_branch(y0, branches, scale):
            continue
        name = f"b{len(branches)}"
        if progress:
            progress(f"branch {name} from {prob._where(y0)}")
        with np.errstate(all="ignore"):
            b = _continue_one(prob, y0, lo, hi, p, name, sign)
            if isinstance(b, str):
                skipped.append(f"from {prob._where(y0)}: {b}")
                if progress:
                    progress(f"not continued from {prob._where(y0)}: {b}")
                continue
            _analyse(cf, prob, b, progress)
        branches.append(b)
        if on_branch is not None:
            on_branch(b)
        if progress:
            progress(f"branch {name}: {len(b.branch)} points, {b.status.value} ({b.message})")
    status, msg = _overall(branches, skipped, free, lo, hi)
    return EquilibriumResult(free, variables or state, state, (lo, hi), prob.fixed, branches,
                             status, msg)


def _overall(branches, skipped, free, lo, hi):
    """``(status, message)`` of the whole result from its branches' statuses."""
    statuses = {b.status for b in branches}
    if not branches:
        return Status.FAILED, (f"no equilibrium branch could be started in {free} = "
                               f"[{lo:g}, {hi:g}]" + (f" ({'; '.join(skipped[:3])})" if skipped
                                                      else ": no equilibrium was found at "
                                                           "either end"))
    if Status.SINGULAR in statuses or Status.FAILED in statuses:
        status = Status.SINGULAR if Status.SINGULAR in statuses else Status.FAILED
        return status, "; ".join(f"{b.name}: {b.message}" for b in branches
                                 if b.status in (Status.SINGULAR, Status.FAILED))
    return Status.COMPLETED, f"{len(branches)} branch(es) continued over {free} in " \
                             f"[{lo:g}, {hi:g}]"


def _continue_one(prob, y0, lo, hi, p, name, sign=1.0):
    """Continue one branch into the range (``sign`` +1 from ``lo``, -1 from ``hi``) until
    it leaves the box; a string says why it could not be started."""
    n = len(prob.state)
    slack = 1e-7 * (hi - lo)  # the corrected start may sit a hair outside [lo, hi]
    bounds = {prob.free: (lo - slack, hi + slack),
              **{s: (-STATE_MAX, STATE_MAX) for s in prob.state}}
    fold = Event("fold", prob.det_x)
    last = {}

    def keep(branch, step):
        last["branch"] = branch
        return False

    direction = np.zeros(n + 1)
    direction[-1] = sign
    # continue in (state / (1 + |state at the start|), P / (hi - lo)): a step h moves each
    # state by at most h (1 + |x0|) and P by at most h (hi - lo)
    scale = np.concatenate([1 + np.abs(y0[:-1]), [hi - lo]])
    try:
        try:
            br = continue_curve(prob.residual, y0, jac=prob.jacobian, direction=direction,
                                params=p, events=[fold], bounds=bounds, names=prob.names,
                                callback=keep, scale=scale)
        except ValueError as exc:
            if "orthogonal" not in str(exc):
                raise
            br = continue_curve(prob.residual, y0, jac=prob.jacobian, params=p, events=[fold],
                                bounds=bounds, names=prob.names, callback=keep, scale=scale)
        status = Status.COMPLETED if br.status == "bounds" else Status(br.status)
        if status == Status.FAILED and "singular" in br.message:
            status = Status.SINGULAR
        return EquilibriumBranch(name, br, [], [], status, br.message)
    except SingularModel as exc:
        br = last.get("branch")
        if br is None:
            return f"the model is singular at the start: {exc}"
        return EquilibriumBranch(name, Branch(br.points, br.tangents, br.steps, br.residuals,
                                              br.iterations, br.events, "singular", str(exc),
                                              br.names, br.meta), [], [], Status.SINGULAR,
                                 f"branch ends: {exc}")
    except ContinuationError as exc:
        return str(exc)


def _analyse(cf, prob, b, progress):
    """Unstable counts along ``b`` and its fold and Hopf points."""
    pts = b.branch.points
    b.unstable = [_count(cf, prob.values(y)) for y in pts]
    folds = {e.index: e for e in b.branch.events if str(e.kind) == "fold"}
    special = []
    for i in range(len(pts) - 1):
        u0, u1 = b.unstable[i], b.unstable[i + 1]
        if i + 1 in folds:  # the count change next to a fold is the fold's
            special.append(fold_point(cf, prob, b, folds[i + 1]))
            continue
        if i in folds:
            continue
        if u0 is None or u1 is None or u0 == u1:
            continue
        hp = _hopf_point(cf, prob, pts[i], pts[i + 1], u0, u1)
        hp.data["branch"] = b.name
        special.append(hp)
    b.special_points = special


def _omega_guess(cf, values, count):
    return hopf_frequency_guesses(cf, values)


def _hopf_point(cf, prob, y0, y1, u0, u1):
    """The Hopf point between consecutive branch points (count ``u0 -> u1``)."""
    H = DefiningSystem(("omega",) + prob.names, [hopf_block(cf), prob.block], prob.fixed, "hopf")
    best = None
    for y, u in ((y1, u1), (y0, u0)) if u1 > u0 else ((y0, u0), (y1, u1)):
        vals = prob.values(y)
        for w in _omega_guess(cf, vals, u):
            for t in (0.5, 0.25, 0.75):
                ym = (1 - t) * y0 + t * y1
                try:
                    x = H.solve({"omega": w, **dict(zip(prob.names, ym))})
                except (ContinuationError, ValueError, SingularModel, ArithmeticError):
                    continue
                P = x[-1]
                if min(y0[-1], y1[-1]) - 1e-9 <= P <= max(y0[-1], y1[-1]) + 1e-9 \
                        and abs(x[0]) > 1e-8:
                    best = x
                    break
            if best is not None:
                break
        if best is not None:
            break
    if best is None:
        return SpecialPoint(SpecialKind.HOPF, -1, 0.5 * (y0 + y1), np.nan,
                            data={"message": "count changes but Newton on the Hopf system "
                                             "did not converge inside the step"},
                            params={prob.free: 0.5 * (y0[-1] + y1[-1])},
                            state=dict(zip(prob.state, 0.5 * (y0[:-1] + y1[:-1]))),
                            unstable_before=u0, unstable_after=u1,
                            status=Status.NOT_CONVERGED)
    y = best[1:]
    res = float(np.max(np.abs(H.residual(best))))
    return SpecialPoint(SpecialKind.HOPF, -1, y, 0.0, params={prob.free: y[-1]},
                        state=dict(zip(prob.state, y[:-1])), omegas=[abs(best[0])],
                        unstable_before=u0, unstable_after=u1, residual=res)

"""Solve a real system ``F(x) = 0`` from a guess: certified Newton first, MINPACK ``hybr`` else.

The engine's one solver for an equilibrium ``F(x; p) = 0`` of given parameters
(:meth:`ddecont.models.linearization.ModelDerivation.solve_equilibrium`,
:func:`ddecont.bifurcation.equilibria.find_equilibria`).  :func:`solve_zero` runs

1. **Newton** with the given Jacobian, ``x_{k+1} = x_k + d_k``,
   ``J(x_k) d_k = -F(x_k)``, and accepts its answer only when the iteration is
   *certified* by an a-posteriori test in the spirit of the Newton-Kantorovich and
   Newton-Mysovskikh theorems (Deuflhard, *Newton Methods for Nonlinear Problems*,
   Springer 2004, sec. 2.1): with the scaled step norms
   ``s_k = max_i |d_k,i| / w_i``, ``w_i = max(1, |x_0,i|)``, and the contractions
   ``theta_k = s_{k+1} / s_k``,

   * every ``theta_k <= 1/2``.  For ``k = 0`` this is ``h_0 = omega_0 s_0 = 2 theta_0
     <= 1`` with the affine-covariant Lipschitz estimate ``omega_0 = 2 s_1 / s_0^2``:
     Mysovskikh's theorem then puts the root in the ball of radius
     ``s_0 / (1 - h_0 / 2) <= 2 s_0`` about the guess, reached by steps that shrink
     quadratically, ``s_{k+1} <= omega s_k^2 / 2``;
   * the Jacobian changes little over every step: ``h_k = || J(x_k)^-1 J(x_{k+1}) - I ||
     <= 1`` (the scaled max norm).  This is the Kantorovich quantity ``h = omega s_k``
     (bounded by 1 as in Mysovskikh's ball of radius ``2 s_0``) with ``omega`` measured
     on the Jacobians along the step actually taken: the linear
     model each step rests on holds over it.  It refuses a long first step that lands,
     by luck, near some other root (Nicholson's blowflies from x = 10: the step goes to
     0.2, by the root 0, across the root 3.82; ``h_0 = 29``), which the contraction
     test alone accepts (``theta_0 = 0.02``);
   * every iterate stays in that ball, ``max_i |x_k,i - x_0,i| / w_i <= 2 s_0``
     (implied by the first test, ``sum s_k <= 2 s_0``, and checked);
   * the steps reach ``ROUNDING_STEP`` within ``NEWTON_STEPS`` steps (that last step is
     taken, its ratio, rounding noise, not tested: it leaves an error of order
     ``omega ROUNDING_STEP^2``: rounding for a root of size 1, a relative 1e-14 for one
     of size 1e-5; no polish follows, each Jacobian costs as much as a step).  Steps that only halved would
     need some 40 steps from ``s_0 ~ 1``: meeting the budget means the convergence is
     quadratic, and a linear approach (a guess near a fold, a nearly singular
     Jacobian) runs out of steps;
   * ``F`` and ``J`` are finite at every iterate and ``J`` is non-singular;
   * the residual at the answer ``max|F(x)| <= tol (1 + max|x|)``.

   The test reads the computed steps (their Lipschitz estimates are lower bounds of the
   true constant): it is a convergence monitor, not an interval proof.  The estimates
   ``omega_k = 2 s_{k+1} / s_k^2`` of consecutive steps are not compared with each
   other: in a max norm over components converging at different rates they vary by a
   factor 20 or more on well-behaved systems (the shipped Ivlev and Hes1 models).
2. Only when one of these fails: ``scipy.optimize.root(F, x_0, jac=J, method="hybr")``
   from the same guess (Powell's dogleg, MINPACK), then
   :func:`~ddecont.roots.newton.polish_zero`, and the same residual test.
   ``scipy.optimize`` is imported only then.

The result says which method gave the answer (``method``), why Newton was not
certified (``newton``), and whether the residual test was met (``status``);
nothing is raised for a hostile system: ``F`` or ``J`` not finite (or raising an
arithmetic error) at the guess gives ``status = "not-finite"`` and no solver run
(no method can start there), unless ``F`` is exactly 0 there (``method = "guess"``: the
guess is returned, as ``hybr`` returns it; whether the system is differentiable there is
the caller's question); a singular ``J`` sends the guess to ``hybr``, whose
outcome is reported as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .newton import polish_zero

__all__ = ["solve_zero", "ZeroSolution", "ZERO_STATUSES"]

#: The statuses a :class:`ZeroSolution` can carry (module docstring).
ZERO_STATUSES = ("converged", "not-converged", "not-finite", "failed")
#: Most Newton steps before the certification is abandoned.
NEWTON_STEPS = 12
#: A scaled step at or below this is rounding: taken, and the iteration stops.
ROUNDING_STEP = 1e-12
#: Largest contraction ``s_{k+1} / s_k`` accepted (``h_0 = 2 theta_0 <= 1``; a ball of
#: radius ``2 s_0``).
THETA_MAX = 0.5
#: Largest relative change of the Jacobian over one step (Mysovskikh ``h_k <= 1``).
H_MAX = 1.0
#: Errors an evaluation of ``F`` or ``J`` may raise that mean "not defined there".
EVAL_ERRORS = (ArithmeticError, ValueError, TypeError)


@dataclass(frozen=True)
class ZeroSolution:
    """Outcome of :func:`solve_zero`.

    Attributes
    ----------
    x : numpy.ndarray
        The answer (the guess when no method could start).
    status : str
        One of :data:`ZERO_STATUSES`: ``converged`` (the residual test was met),
        ``not-converged`` (``hybr`` ended above it or at a non-finite point),
        ``not-finite`` (``F`` or ``J`` not finite at the guess: nothing run),
        ``failed`` (``F`` or ``J`` raised during ``hybr``).
    method : str
        ``"newton"`` (certified), ``"hybr"`` (MINPACK, then polished), ``"guess"``
        (``F`` is exactly 0 at the guess, which is returned whatever ``J`` is there) or
        ``"none"``.
    residual : float
        ``max|F(x)|`` (``inf`` when not finite).
    iterations : int
        Newton steps taken (``newton``), or ``hybr``'s evaluations of ``F``.
    newton : str
        Why Newton's answer was not certified (empty when it was).
    message : str
    """

    x: np.ndarray
    status: str
    method: str
    residual: float
    iterations: int
    newton: str
    message: str

    @property
    def converged(self) -> bool:
        """True when the residual test was met."""
        return self.status == "converged"


def _eval(fn, x, shape):
    """``fn(x)`` as a float array of ``shape``, or a string saying why it is not one
    (called under ``np.errstate(all="ignore")``, set once by :func:`solve_zero`)."""
    try:
        v = np.asarray(fn(x), dtype=float)
    except EVAL_ERRORS as exc:
        return f"{type(exc).__name__}: {exc}"
    if v.shape != shape:
        return f"shape {v.shape}, expected {shape}"
    if not np.isfinite(v).all():
        return "not finite"
    return v


def _where(x) -> str:
    return "[" + ", ".join(f"{c:.10g}" for c in x) + "]"


def _newton(F, J, x0, f0, J0, tol):
    """Certified Newton from ``x0`` (``F(x0) = f0``, ``J(x0) = J0``, both finite):
    ``(x, residual, steps, "")`` when certified, else ``(None, nan, steps, why)``.

    One inverse per step gives both the step ``-J_k^-1 F_k`` and, once ``J_{k+1}`` is
    known, the change of the Jacobian over the step, ``J_k^-1 J_{k+1} - I``."""
    n = x0.size
    w = np.maximum(1.0, np.abs(x0))
    x, f, Jx, s = x0, f0, J0, []
    for k in range(NEWTON_STEPS):
        try:
            Jinv = np.linalg.inv(Jx)
        except np.linalg.LinAlgError:
            return None, np.nan, k, f"singular Jacobian at {_where(x)}"
        d = -Jinv @ f
        sk = float(np.max(np.abs(d) / w))
        if not np.isfinite(sk):
            return None, np.nan, k, f"Newton step not finite at {_where(x)}"
        s.append(sk)
        why = _uncertified(s)
        if why:
            return None, np.nan, k, why
        x = x + d
        if float(np.max(np.abs(x - x0) / w)) > 2 * s[0] and s[0] > ROUNDING_STEP:
            return None, np.nan, k + 1, f"iterate {k + 1} left the ball of radius 2 |d_0|"
        f = _eval(F, x, (n,))
        if isinstance(f, str):
            return None, np.nan, k + 1, f"F at iterate {k + 1}: {f}"
        if sk <= ROUNDING_STEP:
            r = float(np.max(np.abs(f)))
            if r <= tol * (1 + float(np.max(np.abs(x)))):
                return x, r, k + 1, ""
            return None, np.nan, k + 1, f"residual {r:.3g} above the tolerance at rounding"
        Jx = _eval(J, x, (n, n))
        if isinstance(Jx, str):
            return None, np.nan, k + 1, f"J at iterate {k + 1}: {Jx}"
        h = _scaled_norm(Jinv @ Jx - np.eye(n), w)
        if not h <= H_MAX:
            return None, np.nan, k + 1, (f"the Jacobian changed by {h:.3g} > {H_MAX:g} "
                                         f"(relative) over step {k}")
    return None, np.nan, NEWTON_STEPS, (f"the steps did not reach rounding in {NEWTON_STEPS} "
                                        f"steps (last {s[-1]:.3g})")


def _scaled_norm(M, w) -> float:
    """``|| D^-1 M D ||_inf``, ``D = diag(w)`` (``inf`` when not finite)."""
    M = M * w[None, :] / w[:, None]
    v = float(np.max(np.sum(np.abs(M), axis=1)))
    return v if np.isfinite(v) else np.inf


def _uncertified(s) -> str:
    """Why the scaled steps ``s_0, ..., s_k`` break the certificate (empty: they do not)."""
    k = len(s) - 1
    if k == 0 or s[k] <= ROUNDING_STEP:  # a step at rounding: its ratio is noise
        return ""
    theta = s[k] / s[k - 1]
    if theta > THETA_MAX:
        return f"contraction |d_{k}| / |d_{k - 1}| = {theta:.3g} > {THETA_MAX:g}"
    return ""


def _hybr(F, J, x0, tol):
    """``scipy.optimize.root`` (``hybr``) from ``x0``, polished; ``(x, residual, nfev,
    error)``."""
    from scipy.optimize import root

    try:
        with np.errstate(all="ignore"):
            sol = root(F, x0, jac=J, method="hybr")
            x = polish_zero(F, J, sol.x)
            r = float(np.max(np.abs(F(x)))) if np.all(np.isfinite(x)) else np.inf
    except EVAL_ERRORS as exc:
        return x0, np.inf, 0, f"{type(exc).__name__}: {exc}"
    return x, (r if np.isfinite(r) else np.inf), int(getattr(sol, "nfev", 0)), ""


def solve_zero(F, J, x0, *, tol: float = 1e-10) -> ZeroSolution:
    """Solve ``F(x) = 0`` from ``x0``: certified Newton, else ``hybr`` (module docstring).

    Parameters
    ----------
    F : callable
        ``F(x) -> (n,)`` for a float array ``x`` of length ``n``.
    J : callable
        ``J(x) -> (n, n)``, the Jacobian ``dF_i/dx_j``.
    x0 : array_like
        The guess (length ``n``, finite).
    tol : float
        The answer is accepted when ``max|F(x)| <= tol (1 + max|x|)``.

    Returns
    -------
    ZeroSolution

    Examples
    --------
    >>> import numpy as np
    >>> F = lambda v: np.array([v[0] - np.cos(v[1]), v[1] - np.sin(v[0])])
    >>> J = lambda v: np.array([[1.0, np.sin(v[1])], [-np.cos(v[0]), 1.0]])
    >>> s = solve_zero(F, J, [0.7, 0.6])
    >>> s.status, s.method
    ('converged', 'newton')
    """
    x0 = np.array(x0, dtype=float).ravel()
    if not (tol > 0 and np.isfinite(tol)):
        raise ValueError(f"tol must be positive and finite, got {tol!r}")
    n = x0.size
    if n == 0 or not np.all(np.isfinite(x0)):
        return ZeroSolution(x0, "not-finite", "none", np.inf, 0, "not run",
                            f"the guess {x0.tolist()} is not a finite vector")
    with np.errstate(all="ignore"):
        f0 = _eval(F, x0, (n,))
        if not isinstance(f0, str) and not np.any(f0):
            return ZeroSolution(x0, "converged", "guess", 0.0, 0, "not run",
                                "F vanishes at the guess: it is the answer")
        J0 = _eval(J, x0, (n, n))
        for name, v in (("F", f0), ("J", J0)):
            if isinstance(v, str):
                return ZeroSolution(x0, "not-finite", "none", np.inf, 0, "not run",
                                    f"{name} at the guess {_where(x0)}: {v}; nothing was run")
        x, r, k, why = _newton(F, J, x0, f0, J0, tol)
    if not why:
        return ZeroSolution(x, "converged", "newton", r, k, "",
                            f"certified Newton converged in {k} steps (max|F| = {r:.3g})")
    x, r, nfev, err = _hybr(F, J, x0, tol)
    if err:
        return ZeroSolution(x, "failed", "hybr", r, nfev, why,
                            f"Newton not certified ({why}); hybr failed: {err}")
    ok = np.isfinite(r) and r <= tol * (1 + float(np.max(np.abs(x))))
    return ZeroSolution(x, "converged" if ok else "not-converged", "hybr", r, nfev, why,
                        f"Newton not certified ({why}); hybr "
                        f"{'converged' if ok else 'did not converge'} (max|F| = {r:.3g})")

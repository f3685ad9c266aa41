"""Every default of the continuation engine, in one place.

:class:`ContinuationParameters` plays the role of BifurcationKit's
``ContinuationPar``: the predictor, the corrector, the step controller and the
event locator read their knobs from one frozen dataclass, so a caller changes a
default by ``ContinuationParameters(h_max=0.05)`` or
``params.replace(tol_residual=1e-12)`` and nowhere else.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

__all__ = ["ContinuationParameters", "DEFAULT_PARAMETERS"]

_PREDICTORS = ("tangent", "secant")


@dataclass(frozen=True)
class ContinuationParameters:
    """Knobs of pseudo-arclength continuation (all defaults live here).

    Step control (step ``h`` is a pseudo-arclength, measured in the Euclidean
    norm of the unknowns ``x`` in R^(n+1), or of ``x / scale`` when
    :func:`~ddecont.continuation.continue_curve` is given a ``scale``)

    Attributes
    ----------
    h_initial : float
        First step.
    h_min, h_max : float
        Bounds on the step.  A corrector failure at ``h_min`` ends the
        continuation with status ``"failed"``.
    grow : float
        Factor applied to ``h`` after an easy step (at most
        ``easy_iterations`` Newton iterations).
    shrink : float
        Factor applied to ``h`` after a rejected step.
    easy_iterations, hard_iterations : int
        Newton iteration counts defining an easy step (grow) and a hard step
        (shrink by ``sqrt(shrink)`` although accepted).
    max_steps : int
        Step budget (accepted steps); exceeding it ends with ``"max_steps"``.
    max_angle : float
        Largest angle (radians) between consecutive tangents; a step turning
        more is rejected and retried shorter (guards against branch jumping).
    max_correction : float
        Largest ratio ``|x_corrected - x_predicted| / h``; larger corrections
        are rejected and retried shorter.

    Corrector (Newton on the bordered system ``[F(x); t.(x - x_pred)] = 0``)

    Attributes
    ----------
    tol_residual : float
        Convergence requires ``max|F(x)| <= tol_residual`` ...
    tol_step : float
        ... and ``|dx| <= tol_step * (1 + |x|)`` for the last Newton update.
    max_iterations : int
        Newton iterations per corrector call.
    divergence_factor : float
        A Newton update longer than ``divergence_factor * max(h, h_min)`` is
        treated as divergence.

    Predictor, Jacobian, events, loops

    Attributes
    ----------
    predictor : {"tangent", "secant"}
        Euler predictor along the null vector of ``J`` or along the secant of
        the last two points (the first step always uses the tangent).
    fd_step : float
        Relative step of the central finite-difference Jacobian used when no
        analytic Jacobian is given: ``delta_j = fd_step * max(1, |x_j|)``.
    event_tol : float
        Events (and boundary crossings) are located in pseudo-arclength to
        this absolute tolerance.
    event_max_iterations : int
        Iteration budget of the bracketing root finder for one event.
    closed_loop_tol : float
        The branch is closed when the start point lies within
        ``closed_loop_tol * h`` of the last step's segment, after at least
        ``closed_loop_min_steps`` steps, and the tangents agree in direction.
    closed_loop_min_steps : int
        See ``closed_loop_tol``.
    closed_loop_slack : float
        Relative slack of the projection of the start point onto the last step's
        segment (its parameter may lie in ``[-slack, 1 + slack]``), so that a start
        point at a step's end is not missed by rounding.
    checkpoint_every : int
        With ``checkpoint=path`` the branch is written every this many steps.
    """

    h_initial: float = 0.01
    h_min: float = 1e-8
    h_max: float = 0.1
    grow: float = 1.5
    shrink: float = 0.5
    easy_iterations: int = 3
    hard_iterations: int = 7
    max_steps: int = 2000
    max_angle: float = 0.35
    max_correction: float = 0.5
    tol_residual: float = 1e-11
    tol_step: float = 1e-11
    max_iterations: int = 12
    divergence_factor: float = 10.0
    predictor: str = "tangent"
    fd_step: float = 6e-6
    event_tol: float = 1e-11
    event_max_iterations: int = 100
    closed_loop_tol: float = 0.25
    closed_loop_min_steps: int = 4
    closed_loop_slack: float = 1e-12
    checkpoint_every: int = 10

    def __post_init__(self):
        for name in ("h_initial", "h_min", "h_max", "tol_residual", "tol_step", "fd_step",
                     "event_tol", "max_angle", "max_correction", "divergence_factor",
                     "closed_loop_tol", "closed_loop_slack"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or v <= 0:
                raise ValueError(f"ContinuationParameters.{name} must be a finite positive "
                                 f"number, got {v!r}")
        for name in ("easy_iterations", "hard_iterations", "max_steps", "max_iterations",
                     "event_max_iterations", "closed_loop_min_steps", "checkpoint_every"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"ContinuationParameters.{name} must be a positive integer, "
                                 f"got {v!r}")
        if not self.h_min <= self.h_initial <= self.h_max:
            raise ValueError(f"ContinuationParameters needs h_min <= h_initial <= h_max, got "
                             f"{self.h_min!r}, {self.h_initial!r}, {self.h_max!r}")
        if not (isinstance(self.grow, (int, float)) and self.grow >= 1):
            raise ValueError(f"ContinuationParameters.grow must be >= 1, got {self.grow!r}")
        if not (isinstance(self.shrink, (int, float)) and 0 < self.shrink < 1):
            raise ValueError(f"ContinuationParameters.shrink must be in (0, 1), "
                             f"got {self.shrink!r}")
        if self.predictor not in _PREDICTORS:
            raise ValueError(f"ContinuationParameters.predictor must be one of {_PREDICTORS}, "
                             f"got {self.predictor!r}")
        if self.easy_iterations > self.hard_iterations:
            raise ValueError("ContinuationParameters needs easy_iterations <= hard_iterations")

    def replace(self, **changes) -> "ContinuationParameters":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "ContinuationParameters":
        return cls(**d)


#: The defaults, as an instance.
DEFAULT_PARAMETERS = ContinuationParameters()

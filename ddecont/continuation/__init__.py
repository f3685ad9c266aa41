"""Pseudo-arclength continuation of curves ``F(x) = 0``, ``F: R^(n+1) -> R^n`` (model-free).

The pieces, one module each (after diffrax's split of terms / solver /
controller / solution):

* :mod:`.parameters` -- :class:`ContinuationParameters`, every default;
* :mod:`.linalg` -- finite-difference Jacobian, oriented tangent (null vector);
* :mod:`.predictor` -- tangent and secant predictors;
* :mod:`.corrector` -- Newton on the bordered system, Gauss-Newton start;
* :mod:`.stepcontrol` -- adaptive step;
* :mod:`.events` -- test functions and their location on the curve;
* :mod:`.branch` -- the :class:`Branch` result and :class:`SpecialPoint` records;
* :mod:`.driver` -- :func:`continue_curve`, :func:`continue_both_ways`.
"""

from .branch import STATUSES, Branch, SpecialPoint, join
from .corrector import CorrectorResult, bordered_newton, gauss_newton
from .driver import continue_both_ways, continue_curve, normalise_bounds
from .events import Event, turning_point_event
from .linalg import SingularJacobian, finite_difference_jacobian, tangent_vector
from .parameters import DEFAULT_PARAMETERS, ContinuationParameters

__all__ = ["Branch", "SpecialPoint", "STATUSES", "join", "CorrectorResult", "bordered_newton",
           "gauss_newton", "continue_curve", "continue_both_ways", "normalise_bounds", "Event",
           "turning_point_event", "SingularJacobian", "finite_difference_jacobian",
           "tangent_vector", "ContinuationParameters", "DEFAULT_PARAMETERS"]

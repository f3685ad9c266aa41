"""Characteristic roots: contours, certified argument-principle counts, location.

Model-free: everything takes vectorised callables ``f(lam)`` (and ``f'``) or a
:class:`~ddecont.characteristic.CharacteristicFunction` with parameter keywords.
"""

from .contours import Arc, Circle, Contour, Rectangle, RightHalfDisc, RightRectangle, Segment
from .counting import CountResult, count_zeros, winding_numbers
from .locate import RootResult, find_roots, rightmost
from .newton import NewtonRoot, newton, newton_ratio, newton_real
from .unstable import UnstableCount, count_unstable
from .unstable_grid import UnstableGrid, count_unstable_grid

__all__ = ["Arc", "Circle", "Contour", "Rectangle", "RightHalfDisc", "RightRectangle",
           "Segment", "CountResult", "count_zeros", "winding_numbers", "RootResult",
           "find_roots", "rightmost", "UnstableCount", "UnstableGrid", "count_unstable",
           "count_unstable_grid", "NewtonRoot", "newton", "newton_ratio", "newton_real"]

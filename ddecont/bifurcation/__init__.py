"""Defining systems of bifurcation curves and their codimension-two points (model-free).

* :mod:`.blocks` -- residual blocks (Hopf, fold, user equations);
* :mod:`.systems` -- :class:`DefiningSystem` and the factories
  :func:`hopf_system`, :func:`fold_system`, :func:`locus_system`,
  :func:`double_hopf_system`;
* :mod:`.detection` -- test functions (turning point, Bogdanov-Takens,
  zero-Hopf, user type changes) as continuation events;
* :mod:`.double_hopf` -- crossings of Hopf branches solved by Newton;
* :mod:`.start` -- starting points from scans of an indicator on lines across a box, and the
  continuation of every curve they meet;
* :mod:`.envelope` -- views of a set of curves: crossings with lines, the lower/upper
  envelope, the stability-deciding view.

Convention: ``lam = i*omega`` with ``omega`` real of either sign.
"""

from .blocks import EquationBlock, fold_block, hopf_block
from .detection import bogdanov_takens, turning_point, type_change, zero_hopf
from .double_hopf import DoubleHopfPoint, intersect_polylines, locate_double_hopf
from .start import StartPoint, find_starts, scan_sign_changes
from .systems import (DefiningSystem, double_hopf_system, fold_system, hopf_system,
                      locus_system)

__all__ = ["EquationBlock", "fold_block", "hopf_block", "bogdanov_takens", "turning_point",
           "type_change", "zero_hopf", "DoubleHopfPoint", "intersect_polylines",
           "locate_double_hopf", "StartPoint", "find_starts", "scan_sign_changes",
           "DefiningSystem", "double_hopf_system", "fold_system", "hopf_system",
           "locus_system"]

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

The batch engine :func:`~ddecont.roots.winding.winding_numbers` counts for many
functions at once (one contour shape, scaled and shifted per member), which is
what grid scans use; :func:`count_zeros` is the single-contour front end.  The
engine's names are importable from here too.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .._result import JsonResult, float_or_nan
from ..errors import RootCountError
from .contours import Contour
from .winding import (CTOL, MAX_EVALUATIONS, MIN_DISTANCE, N_INITIAL, THETA, WindingBatch,
                      winding_numbers)

__all__ = ["CountResult", "count_zeros", "winding_numbers", "WindingBatch",
           "THETA", "CTOL", "MIN_DISTANCE", "N_INITIAL", "MAX_EVALUATIONS"]


class CountResult(JsonResult):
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

    def to_dict(self) -> dict:
        """Plain dict: complex ``suspects`` as ``[re, im]``, the contour as its ``repr``."""
        return {"count": self.count, "evaluations": self.evaluations,
                "min_abs_f": self.min_abs_f, "min_distance": self.min_distance,
                "status": self.status, "message": self.message,
                "suspects": [[z.real, z.imag] for z in self.suspects],
                "winding": self.winding,
                "contour": (self.contour if self.contour is None or isinstance(self.contour, str)
                            else repr(self.contour))}

    @classmethod
    def from_dict(cls, d: dict) -> "CountResult":
        """Inverse of :meth:`to_dict` (``contour`` stays its ``repr`` string; ``null`` floats
        are ``nan``)."""
        d = dict(d)
        d["suspects"] = [complex(x, y) for x, y in d["suspects"]]
        for k in ("min_abs_f", "min_distance", "winding"):
            d[k] = float_or_nan(d[k])
        return cls(**d)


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

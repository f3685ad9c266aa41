"""Test functions for special points along bifurcation curves (as continuation events).

Each returns a :class:`~ddecont.continuation.Event` for a
:class:`~ddecont.bifurcation.systems.DefiningSystem`; pass them as
``events=[...]`` to :meth:`DefiningSystem.continue_curve`.

* :func:`turning_point` -- ``g = t[p]``, the tangent component along the
  unknown ``p``: a turning point of the curve with respect to ``p`` (kind
  ``turning-point``, ``data["parameter"]`` = ``p``).
* :func:`bogdanov_takens` -- (kind ``bogdanov-takens``) on a Hopf curve,
  ``g = omega``: the Hopf pair ``+-i omega`` merges at 0 (``omega -> 0``).
  Meaningful with the regularised Hopf system of a real ``f`` (otherwise
  ``omega = 0`` is a branch point of the system).
* :func:`zero_hopf` -- (kind ``zero-hopf``) on a Hopf curve,
  ``g = Re f(0; p)``, the fold test function: a real root crosses 0 while
  ``+-i omega`` sit on the axis.  At a zero of both ``g`` and ``omega`` the
  point is Bogdanov-Takens instead; the record's ``data["omega"]`` tells the
  two apart.
* :func:`type_change` -- any user test function ``g(values)`` of the named
  variables (e.g. ``Re`` of a second root, a root-count difference smoothed
  by the caller).

Double-Hopf points (crossings of two Hopf branches) are not sign changes
along one branch; see :mod:`ddecont.bifurcation.double_hopf`.
"""

from __future__ import annotations

from typing import Callable

from ..continuation import Event
from ..continuation.events import turning_point_event
from ..continuation.special import SpecialKind
from .blocks import cf_values

__all__ = ["turning_point", "bogdanov_takens", "zero_hopf", "type_change"]


def turning_point(system, name: str) -> Event:
    """Turning point of the curve in the unknown ``name`` (tangent component sign change)."""
    return turning_point_event(system.index(name), name)


def _frequency(system, omega):
    if omega is None:
        freqs = system.hopf_frequencies()
        if len(freqs) != 1:
            raise ValueError(f"system has Hopf frequencies {freqs}; name the one to test")
        omega = freqs[0]
    return omega, system.index(omega)


def bogdanov_takens(system, omega: str | None = None, *, terminal: bool = False) -> Event:
    """Bogdanov-Takens point on a Hopf curve: ``g = omega`` changes sign (``terminal``: the
    continuation stops there, e.g. where the Hopf curve ends on a fold curve)."""
    omega, j = _frequency(system, omega)
    return Event(SpecialKind.BOGDANOV_TAKENS, lambda x: x[j], terminal=terminal)


def zero_hopf(system, cf, omega: str | None = None, *, test: Callable | None = None) -> Event:
    """Zero-Hopf (fold-Hopf) on a Hopf curve: ``g = Re f(0; p)`` changes sign.

    ``test(values) -> float`` replaces ``Re f(0; p)`` (``cf`` is then unused), e.g.
    ``g(0)`` of ``f`` with its neutral roots at 0 divided out, where ``f(0) = 0``
    identically.  ``data`` of the located point holds ``omega`` (``~0`` means the
    zero is a Bogdanov-Takens point, not a zero-Hopf point).
    """
    omega, j = _frequency(system, omega)

    def g(x):
        if test is not None:
            return test(system.values(x))
        return complex(cf(0.0, cf_values(cf, system.values(x)))).real

    return Event(SpecialKind.ZERO_HOPF, g, classify=lambda x, t: {"omega": float(x[j])})


def type_change(system, kind: str, function: Callable, *, terminal: bool = False) -> Event:
    """A user test function ``function(values) -> float`` of the named variables."""
    return Event(kind, lambda x: function(system.values(x)), terminal=terminal)

"""Planar vector equations in polar coordinates.

For a point ``x = r (cos phi, sin phi)`` the unit vectors ``e_r = (cos phi,
sin phi)`` and ``e_phi = (-sin phi, cos phi)`` turn a planar vector equation
``E = 0`` into its radial and tangential components ``E . e_r = 0`` and
``E . e_phi = 0``.  Nothing here is model specific.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["polar_position", "project_polar"]


def polar_position(r: sp.Expr, phi: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Cartesian components ``(r cos phi, r sin phi)``."""
    return r * sp.cos(phi), r * sp.sin(phi)


def project_polar(vec: tuple[sp.Expr, sp.Expr], phi: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Radial and tangential components of a planar vector at angle ``phi``.

    Returns ``(vec . e_r, vec . e_phi)`` with trigonometric simplification
    (products of sines and cosines of different angles become sines and
    cosines of angle differences).
    """
    vx, vy = vec
    radial = vx * sp.cos(phi) + vy * sp.sin(phi)
    tangential = -vx * sp.sin(phi) + vy * sp.cos(phi)
    return _trig(radial), _trig(tangential)


def _trig(expr: sp.Expr) -> sp.Expr:
    return sp.simplify(sp.trigsimp(sp.expand(expr)))

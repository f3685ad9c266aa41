"""Closed contours in the complex plane for argument-principle counting.

A :class:`Contour` is a positively oriented (counter-clockwise) closed curve
made of parametrised *pieces* (:class:`Segment`, :class:`Arc`), each mapping
``s in [0, 1]`` to the plane.  The whole contour is parametrised by
``t in [0, P)`` where ``P`` is the number of pieces: piece ``p`` covers
``[p, p + 1)``.  Counting and quadrature only ever use :meth:`Contour.point`
and :meth:`Contour.tangent`, so any shape built from pieces works.

Concrete shapes: :class:`Rectangle`, :class:`Circle`, and the two regions
used for unstable-root counts of retarded DDEs, :class:`RightHalfDisc`
(boundary of ``{Re lam >= 0, |lam| <= rho}``, optionally *indented* around
points of the imaginary axis) and :class:`RightRectangle`
(``[0, width] x [-height, height]``).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .._validation import check_finite, check_positive

__all__ = ["Piece", "Segment", "Arc", "Contour", "Rectangle", "Circle",
           "RightHalfDisc", "RightRectangle"]


def _complex(name: str, z) -> complex:
    z = complex(z)
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        raise ValueError(f"{name} must be finite, got {z!r}")
    return z


class Piece:
    """A smooth piece ``s -> z(s)``, ``s in [0, 1]``, of a contour."""

    def point(self, s):
        raise NotImplementedError

    def tangent(self, s):
        """``dz/ds``."""
        raise NotImplementedError

    @property
    def start(self) -> complex:
        return complex(self.point(np.array(0.0)))

    @property
    def end(self) -> complex:
        return complex(self.point(np.array(1.0)))

    @property
    def length(self) -> float:
        raise NotImplementedError


class Segment(Piece):
    """Straight segment ``z(s) = a + s (b - a)``."""

    def __init__(self, a, b):
        self.a = _complex("segment start", a)
        self.b = _complex("segment end", b)
        if self.a == self.b:
            raise ValueError("segment has zero length")

    def point(self, s):
        return self.a + np.asarray(s) * (self.b - self.a)

    def tangent(self, s):
        return np.full(np.shape(s), self.b - self.a, dtype=complex)

    @property
    def length(self) -> float:
        return abs(self.b - self.a)

    def __repr__(self):
        return f"Segment({self.a:.6g}, {self.b:.6g})"


class Arc(Piece):
    """Circular arc ``z(s) = c + r exp(i (theta0 + s (theta1 - theta0)))``.

    ``theta1 > theta0`` runs counter-clockwise, ``theta1 < theta0`` clockwise.
    """

    def __init__(self, center, radius, theta0, theta1):
        self.center = _complex("arc center", center)
        self.radius = check_positive("radius", radius)
        self.theta0 = check_finite("theta0", theta0)
        self.theta1 = check_finite("theta1", theta1)
        if self.theta0 == self.theta1:
            raise ValueError("arc has zero angle")

    def point(self, s):
        th = self.theta0 + np.asarray(s) * (self.theta1 - self.theta0)
        return self.center + self.radius * np.exp(1j * th)

    def tangent(self, s):
        dth = self.theta1 - self.theta0
        th = self.theta0 + np.asarray(s) * dth
        return 1j * dth * self.radius * np.exp(1j * th)

    @property
    def length(self) -> float:
        return abs(self.theta1 - self.theta0) * self.radius

    def __repr__(self):
        return (f"Arc(center={self.center:.6g}, radius={self.radius:.6g}, "
                f"theta0={self.theta0:.6g}, theta1={self.theta1:.6g})")


class Contour:
    """A closed, positively oriented contour made of pieces.

    Parameters
    ----------
    pieces : sequence of Piece
        Consecutive pieces; each must start where the previous one ends and
        the last must end where the first starts (checked to 1e-12 relative).
    """

    def __init__(self, pieces: Sequence[Piece]):
        self.pieces = tuple(pieces)
        if not self.pieces:
            raise ValueError("a contour needs at least one piece")
        scale = max(1.0, self.diameter)
        for p, q in zip(self.pieces, self.pieces[1:] + self.pieces[:1]):
            if abs(p.end - q.start) > 1e-12 * scale:
                raise ValueError(f"contour is not closed: {p!r} ends at {p.end} but "
                                 f"{q!r} starts at {q.start}")

    # ---------------------------------------------------------- parametrisation
    @property
    def npieces(self) -> int:
        return len(self.pieces)

    def _split(self, t):
        t = np.asarray(t, dtype=float)
        idx = np.clip(np.floor(t).astype(int), 0, self.npieces - 1)
        return idx, t - idx

    def _per_piece(self, t, method: str):
        """Evaluate ``piece.<method>`` of the piece each ``t`` falls on (vectorised)."""
        idx, s = self._split(t)
        out = np.empty(np.shape(t), dtype=complex)
        for k, piece in enumerate(self.pieces):
            sel = idx == k
            if np.any(sel):
                out[sel] = getattr(piece, method)(s[sel])
        return out

    def point(self, t):
        """Point ``z(t)`` for ``t in [0, npieces]`` (vectorised)."""
        return self._per_piece(t, "point")

    def tangent(self, t):
        """``dz/dt`` (vectorised)."""
        return self._per_piece(t, "tangent")

    def sample(self, n_per_piece: int = 64):
        """Uniform samples ``(t, z)``, ``n_per_piece`` per piece (closed loop, no repeat)."""
        t = (np.arange(self.npieces)[:, None]
             + np.arange(n_per_piece)[None, :] / n_per_piece).ravel()
        return t, self.point(t)

    @property
    def length(self) -> float:
        return float(sum(p.length for p in self.pieces))

    @property
    def diameter(self) -> float:
        """A size scale: the largest distance between sampled boundary points."""
        z = np.concatenate([p.point(np.linspace(0, 1, 17)) for p in self.pieces])
        return float(np.max(np.abs(z[:, None] - z[None, :])))

    @property
    def centroid(self) -> complex:
        z = np.concatenate([p.point(np.linspace(0, 1, 33)) for p in self.pieces])
        return complex(np.mean(z))

    # ---------------------------------------------------------- geometry
    def winding_number_of(self, z) -> np.ndarray:
        """Winding number of the contour about points ``z`` (polygonal, fine sampling)."""
        z = np.asarray(z, dtype=complex)
        _, w = self.sample(512)
        w = np.append(w, w[0])
        d = w[None, :] - z.reshape(-1, 1)
        ang = np.angle(d[:, 1:] / d[:, :-1]).sum(axis=1) / (2 * np.pi)
        return np.rint(ang).astype(int).reshape(z.shape)

    def contains(self, z) -> np.ndarray:
        """Whether ``z`` lies strictly inside (winding number 1)."""
        return self.winding_number_of(z) == 1

    def distance(self, z) -> np.ndarray:
        """Approximate distance from ``z`` to the contour (dense sampling)."""
        z = np.asarray(z, dtype=complex)
        _, w = self.sample(2048)
        return np.min(np.abs(w[None, :] - z.reshape(-1, 1)), axis=1).reshape(z.shape)

    def subdivide(self, fraction: float = 0.5) -> list["Contour"]:
        """Split into sub-contours whose interiors tile this one's interior."""
        raise NotImplementedError(f"{type(self).__name__} cannot be subdivided")

    def plot(self, ax=None, **kw):
        """Draw the contour (matplotlib, imported lazily)."""
        if ax is None:
            import matplotlib.pyplot as plt
            _, ax = plt.subplots()
        t = np.linspace(0, self.npieces, 400 * self.npieces)
        z = self.point(t)
        ax.plot(z.real, z.imag, **({"color": "k", "lw": 1} | kw))
        ax.set_xlabel("Re λ")
        ax.set_ylabel("Im λ")
        return ax

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(map(repr, self.pieces))})"


class Rectangle(Contour):
    """Boundary of ``[x0, x1] x [y0, y1]``, counter-clockwise from ``x0 + i y0``."""

    def __init__(self, x0, x1, y0, y1):
        self.x0, self.x1 = check_finite("x0", x0), check_finite("x1", x1)
        self.y0, self.y1 = check_finite("y0", y0), check_finite("y1", y1)
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise ValueError(f"rectangle needs x0 < x1 and y0 < y1, got "
                             f"[{self.x0}, {self.x1}] x [{self.y0}, {self.y1}]")
        c = [complex(self.x0, self.y0), complex(self.x1, self.y0),
             complex(self.x1, self.y1), complex(self.x0, self.y1)]
        super().__init__([Segment(c[k], c[(k + 1) % 4]) for k in range(4)])

    @property
    def center(self) -> complex:
        return complex((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    @property
    def half_widths(self) -> tuple[float, float]:
        return (self.x1 - self.x0) / 2, (self.y1 - self.y0) / 2

    def contains(self, z):
        z = np.asarray(z, dtype=complex)
        return ((z.real > self.x0) & (z.real < self.x1)
                & (z.imag > self.y0) & (z.imag < self.y1))

    def distance(self, z):
        z = np.asarray(z, dtype=complex)
        inside = self.contains(z)
        dx = np.maximum(np.maximum(self.x0 - z.real, z.real - self.x1), 0)
        dy = np.maximum(np.maximum(self.y0 - z.imag, z.imag - self.y1), 0)
        outside_d = np.hypot(dx, dy)
        inside_d = np.minimum.reduce([z.real - self.x0, self.x1 - z.real,
                                      z.imag - self.y0, self.y1 - z.imag])
        return np.where(inside, inside_d, outside_d)

    def subdivide(self, fraction: float = 0.5) -> list["Rectangle"]:
        """Two rectangles, cut across the longer side at ``fraction`` of it."""
        fraction = check_finite("fraction", fraction)
        if not 0 < fraction < 1:
            raise ValueError(f"fraction must lie in (0, 1), got {fraction}")
        if self.x1 - self.x0 >= self.y1 - self.y0:
            xm = self.x0 + fraction * (self.x1 - self.x0)
            return [Rectangle(self.x0, xm, self.y0, self.y1),
                    Rectangle(xm, self.x1, self.y0, self.y1)]
        ym = self.y0 + fraction * (self.y1 - self.y0)
        return [Rectangle(self.x0, self.x1, self.y0, ym),
                Rectangle(self.x0, self.x1, ym, self.y1)]

    def __repr__(self):
        return f"Rectangle(x0={self.x0:.6g}, x1={self.x1:.6g}, y0={self.y0:.6g}, y1={self.y1:.6g})"


class Circle(Contour):
    """Circle ``|z - center| = radius``, counter-clockwise."""

    def __init__(self, center, radius):
        self.center = _complex("center", center)
        self.radius = check_positive("radius", radius)
        super().__init__([Arc(self.center, self.radius, 0.0, 2 * np.pi)])

    def contains(self, z):
        return np.abs(np.asarray(z, dtype=complex) - self.center) < self.radius

    def distance(self, z):
        return np.abs(np.abs(np.asarray(z, dtype=complex) - self.center) - self.radius)

    def subdivide(self, fraction: float = 0.5) -> list[Contour]:
        """Two half discs (left and right of the vertical diameter); ``fraction`` ignored."""
        c, r = self.center, self.radius
        right = Contour([Arc(c, r, -np.pi / 2, np.pi / 2), Segment(c + 1j * r, c - 1j * r)])
        left = Contour([Arc(c, r, np.pi / 2, 3 * np.pi / 2), Segment(c - 1j * r, c + 1j * r)])
        return [right, left]

    def __repr__(self):
        return f"Circle(center={self.center:.6g}, radius={self.radius:.6g})"


class RightHalfDisc(Contour):
    """Boundary of ``{Re lam >= 0, |lam| <= rho}`` with optional indentations.

    Traversed counter-clockwise: the arc ``|lam| = rho`` from ``-i rho``
    through ``rho`` to ``+i rho``, then down the imaginary axis.  Each
    indentation ``(y, r)`` replaces the axis piece ``[i (y + r), i (y - r)]``
    by the clockwise semicircle through ``r + i y``, which *excludes* the disc
    ``|lam - i y| < r`` from the region (used to step around a root lying on
    the axis without counting it).

    Parameters
    ----------
    rho : float
        Radius.
    indentations : sequence of (y, r)
        Centres ``i y`` on the axis (``|y| + r < rho``) and radii; the discs
        must not overlap.
    """

    def __init__(self, rho, indentations: Sequence[tuple[float, float]] = ()):
        self.rho = check_positive("rho", rho)
        ind = sorted(((check_finite("indentation centre", y), check_positive("indentation radius", r))
                      for y, r in indentations), key=lambda yr: -yr[0])
        for (y1, r1), (y2, r2) in zip(ind, ind[1:]):
            if y1 - r1 <= y2 + r2:
                raise ValueError(f"indentations at {y1} and {y2} overlap")
        for y, r in ind:
            if abs(y) + r >= self.rho:
                raise ValueError(f"indentation ({y}, {r}) reaches the arc of radius {self.rho}")
        self.indentations = tuple(ind)
        pieces: list[Piece] = [Arc(0, self.rho, -np.pi / 2, np.pi / 2)]
        top = self.rho
        for y, r in ind:
            pieces.append(Segment(1j * top, 1j * (y + r)))
            pieces.append(Arc(1j * y, r, np.pi / 2, -np.pi / 2))
            top = y - r
        pieces.append(Segment(1j * top, -1j * self.rho))
        super().__init__(pieces)

    def contains(self, z):
        z = np.asarray(z, dtype=complex)
        inside = (z.real > 0) & (np.abs(z) < self.rho)
        for y, r in self.indentations:
            inside &= np.abs(z - 1j * y) > r
        return inside

    def __repr__(self):
        return f"RightHalfDisc(rho={self.rho:.6g}, indentations={list(self.indentations)})"


class RightRectangle(Rectangle):
    """Boundary of ``[0, width] x [-height, height]`` (its left side is the imaginary axis)."""

    def __init__(self, width, height):
        width = check_positive("width", width)
        height = check_positive("height", height)
        super().__init__(0.0, width, -height, height)

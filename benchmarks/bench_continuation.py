"""Hopf curve of the Hayes equation: pseudo-arclength continuation vs brute-force contouring.

f(lam) = lam - a - b exp(-lam tau) at fixed tau.  The principal Hopf curve
is a = w cot(w tau), b = -w / sin(w tau), 0 < w < pi/tau.  Box: a in
[-3, 1/tau], b in [-4, -1/tau] (b <= -1/tau holds on the whole curve).

* Continuation: ddecont's Hopf defining system, continued from one point to
  the box boundary.  Error = max over points of the distance to the closed
  form at the point's own omega.
* Brute force: a grid of Re lam_0(a, b), lam_0 = a + W_0(b tau e^{-a tau})/tau
  (principal Lambert W: the rightmost root), contoured at level 0 with
  matplotlib's contour generator (contourpy); both the sign field (level 0.5
  of sign > 0, what a stability chart shows) and the continuous field.
  Error = max distance of contour vertices to the closed-form curve (from a
  densely sampled closed-form polyline).

Prints seconds per curve, points per second and the achieved accuracy.
Run: ``python benchmarks/bench_continuation.py``.
"""

from __future__ import annotations

import time

import numpy as np
from contourpy import contour_generator
from scipy.spatial import cKDTree
from scipy.special import lambertw

from ddecont.bifurcation import hopf_system
from ddecont.characteristic import CharacteristicFunction
from ddecont.continuation import ContinuationParameters

TAU = 1.0
A_BOX = (-3.0, 1 / TAU)
B_BOX = (-4.0, -1 / TAU)


def closed_form_polyline(n=2_000_000):
    w = np.linspace(1e-6, np.pi / TAU - 1e-6, n)
    a, b = w / np.tan(w * TAU), -w / np.sin(w * TAU)
    keep = (a >= A_BOX[0] - 0.1) & (b >= B_BOX[0] - 0.1)
    return np.column_stack([a[keep], b[keep]])


def distance_to_curve(points, tree, ref):
    d, k = tree.query(points)
    # refine against the two neighbouring reference segments (the reference is dense)
    out = np.empty(len(points))
    for i, (p, j) in enumerate(zip(points, k)):
        best = d[i]
        for jj in (j - 1, j):
            if 0 <= jj < len(ref) - 1:
                s = ref[jj + 1] - ref[jj]
                u = np.clip(np.dot(p - ref[jj], s) / np.dot(s, s), 0, 1)
                best = min(best, np.linalg.norm(ref[jj] + u * s - p))
        out[i] = best
    return out


def chord_error(pts, tree, ref):
    """Largest distance of a chord midpoint from the curve (polyline accuracy)."""
    mid = 0.5 * (pts[1:] + pts[:-1])
    return float(distance_to_curve(mid, tree, ref).max())


def bench_continuation(h_max, tree, ref, repeat=5):
    cf = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
    system = hopf_system(cf, "a", "b", {"tau": TAU})
    w0 = 1.5
    x0 = [w0, w0 / np.tan(w0 * TAU), -w0 / np.sin(w0 * TAU)]
    params = ContinuationParameters(h_max=h_max, h_initial=min(0.01, h_max))
    # omega >= 0 stops the curve at the Bogdanov-Takens end (omega = 0, a = 1/tau)
    box = {"omega": (0.0, 4.0), "a": A_BOX, "b": B_BOX}
    system.continue_curve(x0, both_ways=True, bounds=box, params=params)
    t = time.perf_counter()
    for _ in range(repeat):
        br = system.continue_curve(x0, both_ways=True, bounds=box, params=params)
    dt = (time.perf_counter() - t) / repeat
    w, a, b = br.points.T
    ok = np.abs(w) > 1e-6
    err = max(np.max(np.abs(a[ok] - w[ok] / np.tan(w[ok] * TAU))),
              np.max(np.abs(b[ok] + w[ok] / np.sin(w[ok] * TAU))))
    return dt, len(br), err, chord_error(br.points[:, 1:], tree, ref), br.status


def rightmost_real_part(A, B):
    return (A + lambertw(B * TAU * np.exp(-A * TAU), 0) / TAU).real


def bench_grid(n, tree, ref, field):
    t = time.perf_counter()
    a = np.linspace(*A_BOX, n)
    b = np.linspace(*B_BOX, n)
    A, B = np.meshgrid(a, b)
    Z = rightmost_real_part(A, B)
    if field == "sign":
        Z, level = (Z > 0).astype(float), 0.5
    else:
        level = 0.0
    lines = contour_generator(a, b, Z).lines(level)
    dt = time.perf_counter() - t
    pts = np.vstack(lines) if lines else np.zeros((0, 2))
    # drop vertices on the box edges where the field is cut, keep the curve
    inner = ((pts[:, 0] > A_BOX[0]) & (pts[:, 0] < A_BOX[1] - 1e-9)
             & (pts[:, 1] > B_BOX[0]) & (pts[:, 1] < B_BOX[1] - 1e-9))
    err = float(distance_to_curve(pts[inner], tree, ref).max()) if inner.any() else np.nan
    chord = max((chord_error(seg, tree, ref) for seg in lines if len(seg) > 1), default=np.nan)
    return dt, len(pts), err, chord


def main():
    ref = closed_form_polyline()
    tree = cKDTree(ref)
    print(f"Hayes equation, tau = {TAU}: principal Hopf curve in a in {A_BOX}, b in {B_BOX}\n")
    print(f"{'method':42s} {'s/curve':>9s} {'points':>8s} {'points/s':>10s} "
          f"{'vertex err':>10s} {'chord err':>10s}")
    for h_max in (0.2, 0.05, 0.01):
        dt, n, err, chord, status = bench_continuation(h_max, tree, ref)
        print(f"{'continuation h_max=' + str(h_max) + ' (' + status + ')':42s} {dt:9.4f} {n:8d} "
              f"{n / dt:10.0f} {err:10.1e} {chord:10.1e}")
    for field in ("sign", "value"):
        for n in (100, 400, 1600):
            dt, npts, err, chord = bench_grid(n, tree, ref, field)
            print(f"{'grid ' + str(n) + 'x' + str(n) + ' contour of Re lam0 ' + field:42s} "
                  f"{dt:9.4f} {npts:8d} {npts / dt:10.0f} {err:10.1e} {chord:10.1e}")
    print("\nvertex err: continuation, distance of each point from the closed form at its own"
          " omega;\n  grid, largest distance of a contour vertex from the closed-form curve."
          "\nchord err: largest distance of a chord midpoint from the curve (accuracy of the"
          " polyline\n  as a picture of the curve; compare rows of equal chord err).")


if __name__ == "__main__":
    main()

"""Evaluations and seconds of :func:`ddecont.roots.find_roots` / :func:`ddecont.roots.rightmost`,
well-separated simple zeros (the common case) and close pairs / multiple zeros.

Cases:

* ``lambert`` ``lam - a - b e^{-lam tau}`` in ``[-3, 3] x [-25, 25]`` (tests/test_roots_locate.py);
* ``quasi k tau`` ``lam + k e^{-lam tau}`` in ``[-4, 1] x [-30, 30]``;
* ``rightmost`` the 6 rightmost roots of ``lam - a - b e^{-lam tau}``;
* ``poly7`` / ``circle12`` the polynomial tests of tests/test_roots_locate.py;
* ``pair d`` ``(z - a)(z - b)(z + 1 + e^{-z}/2)``, ``|a - b| = d``, in a box of size 12;
* ``double`` / ``triple`` ``(z - a)^k e^z (z + 2)``.

Run with the tree to measure on ``PYTHONPATH``:
``PYTHONPATH=$PWD python benchmarks/bench_locate_clusters.py`` (run it on an older tree
the same way to compare; the ``err`` column is the largest distance to the closed form).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.special import lambertw

from ddecont.characteristic import CharacteristicFunction
from ddecont.roots import find_roots, rightmost
from ddecont.roots.contours import Rectangle

SCALAR = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
BOX = Rectangle(-6.0, 6.3, -6.1, 6.2)


def _lambert(a, b, tau, kmax=80):
    return a + lambertw(b * tau * np.exp(-a * tau), np.arange(-kmax, kmax + 1)) / tau


def _err(roots, ref):
    if len(roots) == 0 or len(ref) == 0:
        return float("nan")
    return float(max(np.min(np.abs(roots - z)) for z in ref))


def cases():
    for a, b, tau in [(0.5, -2.0, 1.0), (-1.0, 0.5, 2.0)]:
        box = Rectangle(-3.0, 3.0, -25.0, 25.0)
        ref = _lambert(a, b, tau)
        yield (f"lambert a={a} b={b} tau={tau}",
               lambda a=a, b=b, tau=tau, box=box: find_roots(
                   lambda z: SCALAR(z, a=a, b=b, tau=tau),
                   lambda z: SCALAR.dlam(z, a=a, b=b, tau=tau), box), ref[box.contains(ref)])
    for k in (0.5, 1.0, 3.0):
        for tau in (1.0, 2.5, 5.0):
            box = Rectangle(-4.0, 1.0, -30.0, 30.0)
            ref = _lambert(0.0, -k, tau)
            yield (f"quasi k={k} tau={tau}",
                   lambda k=k, tau=tau, box=box: find_roots(
                       lambda z: z + k * np.exp(-z * tau),
                       lambda z: 1 - k * tau * np.exp(-z * tau), box), ref[box.contains(ref)])
    ref = _lambert(0.1, -3.0, 2.5)
    yield ("rightmost n=6", lambda: rightmost(SCALAR, n=6, a=0.1, b=-3.0, tau=2.5),
           ref[np.argsort(-ref.real)][:6])
    yield from _polynomials()
    yield from _clusters()


def _polynomials():
    def f7(z):
        return (z - 1) ** 3 * (z + 2) * (z - 0.5j) ** 2 * (z - 0.3 - 0.1j)

    def df7(z):
        return f7(z) * (3 / (z - 1) + 1 / (z + 2) + 2 / (z - 0.5j) + 1 / (z - 0.3 - 0.1j))
    yield ("poly7 (mult 3,1,2,1)", lambda: find_roots(f7, df7, Rectangle(-3.0, 3.1, -3.0, 3.2)),
           np.array([1, -2, 0.5j, 0.3 + 0.1j]))
    roots = np.exp(2j * np.pi * np.arange(12) / 12) * 0.8 + 0.05
    f = lambda z: np.prod(np.asarray(z)[..., None] - roots, axis=-1)  # noqa: E731
    df = lambda z: f(z) * np.sum(1 / (np.asarray(z)[..., None] - roots), axis=-1)  # noqa: E731
    yield ("circle12", lambda: find_roots(f, df, Rectangle(-1, 1, -1, 1), max_per_box=3), roots)


def _clusters():
    g = lambda z: z + 1 + 0.5 * np.exp(-z)  # noqa: E731
    dg = lambda z: 1 - 0.5 * np.exp(-z)  # noqa: E731
    gref = -1 + lambertw(-np.e / 2, np.arange(-3, 3))
    gref = gref[BOX.contains(gref)]
    for d in (1e-3, 2.2e-5, 1e-7):
        for direction in (1, 1j):
            a, b = -0.5 + direction * d / 2, -0.5 - direction * d / 2
            yield (f"pair d={d:g} {'horiz' if direction == 1 else 'vert'}",
                   lambda a=a, b=b: find_roots(
                       lambda z: (z - a) * (z - b) * g(z),
                       lambda z: (2 * z - a - b) * g(z) + (z - a) * (z - b) * dg(z), BOX),
                   np.concatenate([[a, b], gref]))
    for k, name in ((2, "double"), (3, "triple")):
        c = 0.3 + 0.2j

        def f(z, k=k):
            return (z - c) ** k * np.exp(z) * (z + 2)
        yield (name, lambda f=f, k=k: find_roots(
            f, lambda z: f(z) * (k / (z - c) + 1 + 1 / (z + 2)), BOX), np.array([c, -2]))


def main():
    print(f"{'case':34s} {'status':10s} {'distinct':>8s} {'mult':>14s} {'evals':>7s} "
          f"{'ms':>7s} {'err':>8s}")
    for name, run, ref in cases():
        t = time.perf_counter()
        res = run()
        ms = 1e3 * (time.perf_counter() - t)
        mult = "".join(str(m) for m in sorted(res.multiplicities.tolist(), reverse=True))[:14]
        print(f"{name:34s} {res.status:10s} {len(res):8d} {mult:>14s} {res.evaluations:7d} "
              f"{ms:7.1f} {_err(res.roots, ref):8.1e}")


if __name__ == "__main__":
    main()

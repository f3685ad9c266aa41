"""Benchmark: every Hopf curve of a model file in a box, by continuation.

Prints, for a scalar two-delay model (two boxes) and a two-variable three-delay model:

* the seconds for the whole box (start search along the box edges and interior
  lines, continuation of every curve, side counts at every point, special points);
* the seconds per continued curve point (the whole box divided by the points);
* the split: start search / continuation + events / side counts / the isola grid
  check (``4 (n_lines + 1) + 1 = 17`` values per parameter: 289 certified counts and
  signs of ``g(0)``, then a short line search on each unexplained grid segment).

No peer runs here (DDE-BIFTOOL needs MATLAB); the issue quotes over a minute
for a comparable box with it.  Run: ``python benchmarks/bench_model_curves.py``.
"""

import time

from ddecont.models.file import DDEModel

MODELS = {
    "two delays, scalar": ("""
variables = ["x"]
parameters = { a = 1.0, b = 1.0, t1 = 1.0, t2 = 2.0 }
equations = ["-a*x(t - t1) - b*x(t - t2)"]
""", "a", "b", (-4.0, 2.0), (-5.0, 5.0)),
    "two delays, scalar, the docs' box (grid points on the fold line a + b = 0)": ("""
variables = ["x"]
parameters = { a = 1.0, b = 1.0, t1 = 1.0, t2 = 2.0 }
equations = ["-a*x(t - t1) - b*x(t - t2)"]
""", "a", "b", (-4.0, 4.0), (-4.0, 4.0)),
    "three delays, two variables": ("""
variables = ["x", "y"]
parameters = { a = -1.0, b = 1.0, c = 0.5, t1 = 1.0, t2 = 1.5, t3 = 0.7 }
equations = ["-x(t) + a*tanh(y(t - t1)) - c*x(t - t3)", "-y(t) + b*tanh(x(t - t2))"]
equilibrium = { x = 0, y = 0 }
""", "a", "b", (-3.0, 0.0), (0.0, 3.0)),
}


def run(name, text, p1, p2, r1, r2):
    import ddecont.bifurcation.curve_search as cs
    import ddecont.models.curves as mc

    m = DDEModel.from_string(text)
    t0 = time.perf_counter()
    m.derive()
    t_derive = time.perf_counter() - t0
    timing = {"search": 0.0, "sides": 0.0, "isolas": 0.0, "isola_search": 0.0}
    orig_line, orig_batch, orig_isola = mc._line_closed, cs.batch_counts, mc._isola_starts
    inside = {"isola": False}

    def line(*a, **k):
        t = time.perf_counter()
        try:
            return orig_line(*a, **k)
        finally:
            timing["isola_search" if inside["isola"] else "search"] += time.perf_counter() - t

    def batch(*a, **k):
        t = time.perf_counter()
        try:
            return orig_batch(*a, **k)
        finally:
            timing["sides"] += time.perf_counter() - t

    def isola(*a, **k):
        t = time.perf_counter()
        inside["isola"] = True
        try:
            return orig_isola(*a, **k)
        finally:
            inside["isola"] = False
            timing["isolas"] += time.perf_counter() - t

    mc._line_closed, cs.batch_counts, mc._isola_starts = line, batch, isola
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        res = mc.model_curves(m, "hopf", p1, p2, r1, r2)
        total, cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        mc._line_closed, cs.batch_counts, mc._isola_starts = orig_line, orig_batch, orig_isola
    npts = sum(len(c.records) for c in res.curves)
    kinds = {}
    for s in res.special_points:
        kinds[str(s.kind)] = kinds.get(str(s.kind), 0) + 1
    print(f"{name}: box {p1} {list(r1)} x {p2} {list(r2)}")
    print(f"  derivation (sympy, once): {t_derive:.2f} s")
    print(f"  whole box: {total:.2f} s wall ({cpu:.2f} s CPU), {len(res.curves)} curve(s), "
          f"{npts} points, "
          f"special points {kinds or 'none'}")
    print(f"  per continued curve point: {1e3 * total / max(npts, 1):.2f} ms")
    cont = total - timing["search"] - timing["sides"] - timing["isolas"]
    print(f"  split: start search {timing['search']:.2f} s (includes its line counts), "
          f"continuation + events {cont:.2f} s, side counts {timing['sides']:.2f} s, "
          f"isola grid check {timing['isolas']:.2f} s (of which its line searches "
          f"{timing['isola_search']:.2f} s)")


def main():
    for name, args in MODELS.items():
        run(name, *args)


if __name__ == "__main__":
    main()

"""Rightmost roots at multiple roots: milliseconds per call and the work inside, per point.

The mean-field swarm (``examples/models/swarm_meanfield.toml``, 4 variables) has
``det Delta = g(lam)^2``: every root is double (two identical decoupled blocks), and at
``tau = 1`` the root ``lam = 0`` is 4-fold (``g(0) = g'(0) = 0``, two of it neutral).
For each parameter point and ``K`` the script prints the median wall and CPU milliseconds
of :func:`ddecont.models.stability.stability` (after derivation; CPU time is the steadier
figure on a shared machine), the evaluations of the
Newton correction ``tr(Delta^-1 Delta')``, and the disc counts certifying multiplicities
(:mod:`ddecont.roots.spectral_polish`) with their determinant evaluations.

Run: ``python benchmarks/bench_spectral_multiple.py [--repeat 7]``.  Run it with
``PYTHONPATH`` pointing at another checkout to compare (the counters read whichever
module holds ``_det_ratio``).
"""

from __future__ import annotations

import argparse
import importlib
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI runs

POINTS = [{}, {"tau": 3.4}, {"m": 1.3}, {"alpha": 0.5}, {"tau": 1.0}]


def _counters():
    """Wrap the Newton correction and the disc counts with counters (``dict`` of ints)."""
    try:
        mod = importlib.import_module("ddecont.roots.spectral_polish")
    except ImportError:  # an older checkout: the correction lived in spectral
        mod = importlib.import_module("ddecont.roots.spectral")
    n = {"newton": 0, "discs": 0, "disc_evals": 0}
    det_ratio = getattr(mod, "_det_ratio")

    def counted(*a):
        n["newton"] += 1
        return det_ratio(*a)

    setattr(mod, "_det_ratio", counted)
    if hasattr(mod, "count_zeros"):
        count_zeros = mod.count_zeros

        def counted_zeros(*a, **k):
            r = count_zeros(*a, **k)
            n["discs"] += 1
            n["disc_evals"] += r.evaluations
            return r

        mod.count_zeros = counted_zeros
    return n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args(argv)
    from ddecont.models.file import DDEModel
    from ddecont.models.stability import stability

    root = Path(__file__).resolve().parents[1]
    model = DDEModel.from_toml(root / "examples" / "models" / "swarm_meanfield.toml")
    model.derive()
    n = _counters()
    print(f"{'point':<16} {'K':>2} {'wall ms':>8} {'cpu ms':>7} {'newton':>7} {'discs':>6} "
          f"{'disc evals':>10}  result")
    for pt in POINTS:
        for k in (2, 8):
            times, cpu, status = [], [], "ok"
            for i in range(args.repeat):
                if i == 0:
                    n.update(newton=0, discs=0, disc_evals=0)
                t, c = time.perf_counter(), time.process_time()
                try:
                    stability(model, k, params=pt)
                except Exception as exc:  # noqa: BLE001 (a figure, not a test)
                    status = f"error: {type(exc).__name__}"
                times.append(time.perf_counter() - t)
                cpu.append(time.process_time() - c)
                if i == 0:
                    work = dict(n)
            print(f"{str(pt) or '{}':<16} {k:>2} {1e3 * statistics.median(times):>8.1f} "
                  f"{1e3 * statistics.median(cpu):>7.1f} "
                  f"{work['newton']:>7} {work['discs']:>6} {work['disc_evals']:>10}  {status}")


if __name__ == "__main__":
    main()

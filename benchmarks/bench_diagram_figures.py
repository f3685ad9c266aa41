"""Drawing the diagram's three figures serially and in parallel; the whole ``ddecont diagram``.

Run:  python benchmarks/bench_diagram_figures.py [--repeats 5] [--before /work/main]
                                                 [--only draw,resume,diagram]

``draw``: a fresh process loads a ``diagram.json`` (computed once by the first ``ddecont
diagram`` run here) and matplotlib, then times ``save_diagram_figures`` (the three PNGs)
with ``workers=1`` (serial) and with the default (one process per core, at most one per
figure); each row is the min and median over ``--repeats`` processes of the wall time and
of the CPU time (this process and its workers).  The PNGs of both ways are compared byte
for byte.

``resume`` and ``diagram``: the whole command as a fresh process, ``ddecont diagram --out
TMP --no-progress``, with the curves reused (``--resume``: start-up and figures only) and
computed (a new folder each run), for the tree this file lives in ("after") and for
``--before`` (another checkout, e.g. the main one at the base commit), alternately; with the
curves computed also "after+prefetch": the command with ``stability_diagram(...,
prefetch=warm_up)`` (matplotlib loads in a thread while the curve workers run).
Prints the cores and ``uptime``'s load averages before and after: the machine may be shared,
so compare figures taken at similar load only.
"""

from __future__ import annotations

import argparse
import filecmp
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

DRAW = r"""
import os, sys, time, json
import matplotlib
matplotlib.use("Agg")
import matplotlib.figure
from ddecont.models.swarm.diagram_result import StabilityDiagram
from ddecont.plotting.swarm import save_diagram_figures
d = StabilityDiagram.load(sys.argv[1])
w = None if sys.argv[3] == "default" else int(sys.argv[3])
t0, c0 = time.perf_counter(), os.times()
save_diagram_figures(d, sys.argv[2], workers=w)
t1, c1 = time.perf_counter(), os.times()
cpu = sum(c1[:4]) - sum(c0[:4])
print(json.dumps({"wall": t1 - t0, "cpu": cpu}))
"""


#: ``ddecont ARGV`` with the CLI passing ``prefetch=warm_up`` to ``stability_diagram`` (the
#: figure code loads in a thread while the curve workers run): the proposed CLI change.
PREFETCH = r"""
import functools, sys
import ddecont.models.swarm.diagram as D
from ddecont.plotting.swarm import warm_up
D.stability_diagram = functools.partial(D.stability_diagram, prefetch=warm_up)
from ddecont.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _env(tree):
    env = dict(os.environ, PYTHONPATH=tree, MPLBACKEND="Agg")
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # as installed: byte-code cached after warm-up
    return env


def _whole(tree, argv, prefetch=False):
    """Wall and CPU seconds of ``python -m ddecont ARGV`` run from ``tree``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    cmd = ["-c", PREFETCH] if prefetch else ["-m", "ddecont"]
    r = subprocess.run([sys.executable, *cmd, *argv], env=_env(tree), cwd=tree,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise SystemExit(f"{tree}: ddecont {' '.join(argv)} failed: {r.stderr.strip()[-400:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _draw(json_path, out, workers):
    import json

    r = subprocess.run([sys.executable, "-c", DRAW, json_path, out, workers], env=_env(ROOT),
                       cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"drawing failed: {r.stderr.strip()[-400:]}")
    rec = json.loads(r.stdout.strip().splitlines()[-1])
    return rec["wall"], rec["cpu"]


def _row(name, samples):
    walls, cpus = [s[0] for s in samples], [s[1] for s in samples]
    print(f"  {name:<22} wall min {min(walls):6.3f} s  median {statistics.median(walls):6.3f} s"
          f"   cpu min {min(cpus):6.3f} s  median {statistics.median(cpus):6.3f} s")


def _load():
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


def bench_draw(tmp, repeats):
    src = os.path.join(tmp, "after-resume", "diagram.json")
    res = {"serial (workers=1)": [], "parallel (default)": []}
    for k in range(repeats):
        for name, w in (("serial (workers=1)", "1"), ("parallel (default)", "default")):
            res[name].append(_draw(src, os.path.join(tmp, f"draw-{w}"), w))
    print("drawing the three figures (save_diagram_figures, PNG 300 dpi):")
    for name, s in res.items():
        _row(name, s)
    names = ("stability_diagram.png", "appendix_zoom.png", "frequencies.png")
    same = all(filecmp.cmp(os.path.join(tmp, "draw-1", n), os.path.join(tmp, "draw-default", n),
                           shallow=False) for n in names)
    print(f"  serial and parallel PNGs byte-identical: {same}")


def bench_whole(tmp, repeats, before, resume):
    trees = [("after", ROOT, False)] + ([] if resume else [("after+prefetch", ROOT, True)]) \
        + ([("before", before, False)] if before else [])
    res = {name: [] for name, _, _ in trees}
    for k in range(repeats):
        for name, tree, pre in trees:
            base = name.split("+")[0]
            out = os.path.join(tmp, f"{base}-resume" if resume else f"{name}-{k}")
            res[name].append(_whole(tree, ["diagram", "--out", out, "--no-progress"]
                                    + (["--resume"] if resume else []), prefetch=pre))
            if not resume:
                shutil.rmtree(out, ignore_errors=True)
    what = "curves reused (--resume)" if resume else "curves computed (new folder)"
    print(f"whole `ddecont diagram --out DIR`, {what}:")
    for name, tree, _ in trees:
        _row(f"{name} ({os.path.basename(tree)})", res[name])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--before", default="/work/main" if os.path.isdir("/work/main") else None,
                    help="checkout to compare with (default /work/main where it exists)")
    ap.add_argument("--only", default="draw,resume,diagram")
    args = ap.parse_args(argv)
    only = set(args.only.split(","))
    before = os.path.abspath(args.before) if args.before else None
    if before == ROOT:
        before = None
    from ddecont.plotting.workers import available_cores

    print(f"cores available: {available_cores()}; load before: {_load()}")
    tmp = tempfile.mkdtemp(prefix="bench-diagram-figures-")
    try:
        for name, tree in [("after", ROOT)] + ([("before", before)] if before else []):
            _whole(tree, ["diagram", "--out", os.path.join(tmp, f"{name}-resume"),
                          "--no-progress"])  # warm-up: caches, byte-code; the resume folder
        if "draw" in only:
            bench_draw(tmp, args.repeats)
        if "resume" in only:
            bench_whole(tmp, args.repeats, before, resume=True)
        if "diagram" in only:
            bench_whole(tmp, args.repeats, before, resume=False)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"load after: {_load()}")


if __name__ == "__main__":
    sys.path.insert(0, ROOT)
    main()

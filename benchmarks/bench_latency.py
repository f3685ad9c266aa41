"""Latency of whole ``ddecont`` commands (issue 13's table): each run as a fresh process.

Run:  python benchmarks/bench_latency.py [--repeats 5] [--only version,help,ring,rotating,...]
                                        [--entry module|script|both] [--keep-env-bytecode]

For each command prints the minimum and the median wall time over ``--repeats`` runs, and of
the child's CPU time (user + system; less sensitive to a loaded machine) (a first,
unmeasured run warms the derivation cache and the file-system cache).  ``module`` runs
``python -m ddecont``; ``script`` runs the ``ddecont`` console script next to this Python (both
count for the issue: the script also goes through ``ddecont.cli:main``).  The tree this file
lives in is put first on ``PYTHONPATH`` so that the checkout is measured, not an installed copy.
Also prints ``python -c pass`` (the interpreter's own start-up) for reference, and
``uptime``'s load averages before and after (the machine is shared: compare figures taken at
similar load only).

``model-*`` rows are ``ddecont stability --model FILE --json`` for the shipped model files
(one, two and four variables): warm, they run from the content-keyed derivation cache
(:mod:`ddecont.models.derivation_cache`); ``model-cold`` runs the two-delay model with
``DDECONT_NO_CACHE=1`` (the whole symbolic derivation, every time) for comparison.  There
is no "wanted" figure for them in issue 13 beyond "faster than the reference tool"; the
column shows the swarm's single-point aim.  The other model rows are the whole-command
analyses of issue 13's "answers in a fraction of a second" on model files, warm: ``derive``,
``equilibria`` (Hutchinson, tau in [0.5, 3]), Hopf curves and their special points
(``points``) on the two-delay box [-4, 4]^2, a Hopf normal form, and periodic orbits (20
steps); they have no "wanted" figure (shown as ``-``).  ``model-usage-error`` is ``curve hopf
--model FILE`` without ``--free``: it must fail (exit 2) before loading anything.
``model-ivlev`` and ``model-neuron`` are one point of a numerically solved equilibrium (Ivlev:
three delays; the inertial neuron: two), warm; ``model-equilibria-neuron`` the inertial
neuron's equilibria in J over [-0.5, 0.5] (numeric equilibria from a spread of guesses);
``model-cold-ivlev`` and ``model-cold-nicholson`` the first run of a user (no cache: the
whole derivation); ``model-hopf-delay-free`` Hopf curves with the one delay free (the
one-delay split, Hutchinson in (tau, r)); ``model-points-numeric`` special points of a
numerically solved equilibrium (Ivlev in (tau1, tau2)).

Byte-code: ``PYTHONDONTWRITEBYTECODE`` is removed from the commands' environment (so the
warm-up run writes ``__pycache__`` as an installed package has it) unless
``--keep-env-bytecode`` is given; with it set and no ``__pycache__``, every run compiles
ddecont's sources again (about 0.05-0.1 s more).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

COMMANDS = {
    "version": ["--version"],
    "help": ["--help"],
    "ring": ["stability", "--state", "ring", "--a", "3.243", "--tau", "1.6", "--json"],
    "rotating": ["stability", "--state", "rotating", "--a", "3.5", "--tau", "1.059", "--json"],
    "diagram": ["diagram", "--out", "{tmp}", "--no-progress"],
    "model-hutchinson": ["stability", "--model", "{models}/hutchinson.toml", "--json"],
    "model-two-delays": ["stability", "--model", "{models}/two_delays.toml", "--json"],
    "model-meanfield": ["stability", "--model", "{models}/swarm_meanfield.toml", "--json"],
    "model-cold": ["stability", "--model", "{models}/two_delays.toml", "--json"],
    "model-derive": ["model", "derive", "{models}/two_delays.toml", "--json"],
    "model-equilibria": ["model", "equilibria", "{models}/hutchinson.toml", "--free", "tau",
                         "--range", "tau", "0.5", "3", "--json"],
    "model-hopf-curves": ["curve", "hopf", "--model", "{models}/two_delays.toml", "--free", "a",
                          "b", "--range", "a", "-4", "4", "--range", "b", "-4", "4", "--json"],
    "model-points": ["points", "--model", "{models}/two_delays.toml", "--free", "a", "b",
                     "--range", "a", "-4", "4", "--range", "b", "-4", "4", "--json"],
    "model-normal-form": ["model", "normal-form", "{models}/hutchinson.toml", "--free", "tau",
                          "--omega", "1", "--json"],
    "model-orbits": ["model", "orbits", "{models}/hutchinson.toml", "--free", "tau", "--range",
                     "tau", "1.4", "2.2", "--max-steps", "20", "--json"],
    "model-usage-error": ["curve", "hopf", "--model", "{models}/two_delays.toml", "--json"],
    "model-ivlev": ["model", "stability", "{models}/ivlev_predator_prey.toml", "--json"],
    "model-neuron": ["model", "stability", "{models}/inertial_neuron.toml", "--json"],
    "model-equilibria-neuron": ["model", "equilibria", "{models}/inertial_neuron.toml", "--free",
                                "J", "--range", "J", "-0.5", "0.5", "--json"],
    "model-cold-ivlev": ["model", "stability", "{models}/ivlev_predator_prey.toml", "--json"],
    "model-cold-nicholson": ["model", "stability", "{models}/nicholson.toml", "--json"],
    "model-hopf-delay-free": ["curve", "hopf", "--model", "{models}/hutchinson.toml", "--free",
                              "tau", "r", "--range", "tau", "0.5", "3", "--range", "r", "0.5",
                              "2", "--json"],
    "model-points-numeric": ["points", "--model", "{models}/ivlev_predator_prey.toml", "--free",
                             "tau1", "tau2", "--range", "tau1", "0.1", "5", "--range", "tau2",
                             "0.1", "5", "--json"],
}
WANTED = {"version": 0.15, "help": 0.15, "ring": 0.3, "rotating": 0.3, "diagram": 5.0,
          "model-hutchinson": 0.3, "model-two-delays": 0.3, "model-meanfield": 0.3,
          "model-cold": 0.3}
#: Extra environment of a command.
ENV = {"model-cold": {"DDECONT_NO_CACHE": "1"}, "model-cold-ivlev": {"DDECONT_NO_CACHE": "1"},
       "model-cold-nicholson": {"DDECONT_NO_CACHE": "1"}}
#: Exit status a command is expected to end with (a usage error exits 2), if not 0.
EXIT = {"model-usage-error": 2}
MODELS = os.path.join(ROOT, "examples", "models")


def _entries(which):
    out = []
    if which in ("module", "both"):
        out.append(("python -m ddecont", [sys.executable, "-m", "ddecont"]))
    if which in ("script", "both"):
        script = os.path.join(os.path.dirname(sys.executable), "ddecont")
        script = script if os.path.exists(script) else shutil.which("ddecont")
        if script:
            out.append(("ddecont (script)", [script]))
        else:
            print("(no ddecont console script found; skipping it)")
    return out


def _time(cmd, env, expect=0):
    """``(wall seconds, CPU seconds)`` of one run (CPU: user + system of the child, which a
    loaded machine inflates much less than the wall time); ``expect``: its exit status."""
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       text=True)
    dt = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
    if r.returncode != expect:
        raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()[-300:]}")
    return dt, cpu


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--only", default=",".join(COMMANDS),
                    help="comma-separated subset of " + ", ".join(COMMANDS))
    ap.add_argument("--entry", choices=["module", "script", "both"], default="both")
    ap.add_argument("--keep-env-bytecode", action="store_true",
                    help="keep PYTHONDONTWRITEBYTECODE if set (see the module docstring)")
    args = ap.parse_args(argv)
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    if not args.keep_env_bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    print(f"load before: {_load()}")
    names = [n for n in args.only.split(",") if n]
    bad = [n for n in names if n not in COMMANDS]
    if bad:
        ap.error(f"unknown command {bad[0]!r}")
    base = [_time([sys.executable, "-c", "pass"], env) for _ in range(args.repeats)]
    print(f"{'command':<58} {'min s':>7} {'median s':>9} {'wanted':>7} {'cpu min':>8} "
          f"{'cpu med':>8}")
    print(f"{'python -c pass (interpreter start-up)':<58} {_row(base, '')}")
    with tempfile.TemporaryDirectory() as tmp:
        for label, entry in _entries(args.entry):
            for name in names:
                cmd = entry + [a.replace("{tmp}", os.path.join(tmp, "diagram")).replace(
                    "{models}", MODELS) for a in COMMANDS[name]]
                cenv = dict(env, **ENV.get(name, {}))
                rc = EXIT.get(name, 0)
                _time(cmd, cenv, rc)  # warm-up (derivation cache, page cache)
                runs = [_time(cmd, cenv, rc) for _ in range(args.repeats)]
                shown = f"{label} {' '.join(COMMANDS[name])}".replace("{tmp}", "TMP").replace(
                    "{models}/", "").replace("stability --model", "stability -m")
                shown += " (no cache)" if name in ENV else ""
                wanted = '< %g' % WANTED[name] if name in WANTED else '-'
                print(f"{shown[:58]:<58} {_row(runs, wanted)}", flush=True)
    print(f"load after: {_load()}")
    return 0


def _row(runs, wanted: str) -> str:
    wall, cpu = [r[0] for r in runs], [r[1] for r in runs]
    return (f"{min(wall):>7.3f} {statistics.median(wall):>9.3f} {wanted:>7} {min(cpu):>8.3f} "
            f"{statistics.median(cpu):>8.3f}")


def _load() -> str:
    """``os.getloadavg()`` (1, 5, 15 minutes) and the number of CPUs."""
    try:
        one, five, fifteen = os.getloadavg()
    except OSError:
        return "unknown"
    return f"{one:.2f} {five:.2f} {fifteen:.2f} (1/5/15 min) on {os.cpu_count()} CPUs"


if __name__ == "__main__":
    sys.exit(main())

"""Start-up stays light (issue 13.1): building the parser imports no numba, scipy, sympy,
matplotlib (nor numpy), and ``ddecont --version`` / ``--help`` work without them.

Structural checks, in a fresh interpreter; the timings are in benchmarks/bench_latency.py.
"""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEAVY = ("numba", "scipy", "sympy", "matplotlib", "numpy", "mpmath", "tqdm")


def _fresh(code):
    env = dict(os.environ, PYTHONPATH=ROOT)
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_building_the_parser_imports_nothing_heavy():
    out = _fresh("import json, sys\n"
                 "from ddecont.cli import build_parser\n"
                 "build_parser()\n"
                 "print(json.dumps(sorted(sys.modules)))")
    loaded = {m.split(".")[0] for m in json.loads(out)}
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


@pytest.mark.parametrize("flag", ["--version", "--help"])
def test_version_and_help_import_nothing_heavy(flag):
    out = _fresh("import json, sys\n"
                 "from ddecont.cli import main\n"
                 "try:\n"
                 f"    main([{flag!r}])\n"
                 "except SystemExit:\n"
                 "    pass\n"
                 "print(json.dumps(sorted(sys.modules)))")
    loaded = {m.split(".")[0] for m in json.loads(out.splitlines()[-1])}
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_import_ddecont_stays_lazy():
    out = _fresh("import json, sys, ddecont\nprint(json.dumps(sorted(sys.modules)))")
    assert not {m.split(".")[0] for m in json.loads(out)} & set(HEAVY)


def test_parser_mirrors_of_engine_constants_agree():
    """The CLI keeps copies of a few choices so that the parser need not import the engine."""
    from ddecont.cli import simulate as cli_sim, transitions as cli_tr
    from ddecont.models.swarm import diagram
    from ddecont.models.swarm.defaults import DEFAULT_RANGE
    from ddecont.simulate import STATES as SIM_STATES
    from ddecont.simulate import transitions

    assert cli_tr.STATES == transitions.STATES and cli_tr.METHODS == transitions.METHODS
    assert tuple(cli_sim.STATE_CHOICES) == tuple(SIM_STATES)
    assert diagram.DEFAULT_RANGE is DEFAULT_RANGE


def _blas_threads(code_before_main, extra_env):
    env = dict(os.environ, PYTHONPATH=ROOT)
    for var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env.pop(var, None)
    env.update(extra_env)
    code = (code_before_main + "import os\nfrom ddecont.cli import main\n"
            "try:\n    main(['--version'])\nexcept SystemExit:\n    pass\n"
            "print(os.environ.get('OPENBLAS_NUM_THREADS'), os.environ.get('MKL_NUM_THREADS'))")
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()[-2:]


def test_the_command_asks_for_one_blas_thread_unless_told_otherwise():
    """``main`` sets one BLAS thread before numpy loads, keeps a user's choice, and changes
    nothing once numpy is loaded (a Python caller's own process)."""
    assert _blas_threads("", {}) == ["1", "1"]
    assert _blas_threads("", {"OPENBLAS_NUM_THREADS": "3"}) == ["3", "1"]
    assert _blas_threads("import numpy\n", {}) == ["None", "None"]

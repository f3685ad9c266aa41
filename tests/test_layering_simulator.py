"""The simulator and the models depend one way (issue "One engine", item 3).

``simulate/`` may import ``models/`` (the swarm's states and curves for its initial conditions
and predictions; any model file through :mod:`ddecont.simulate.model_run`), never the reverse:
no module under ``ddecont/models/`` imports ``ddecont.simulate``, at module level or inside a
function.  The engine's generic integrator (``ddecont/periodic/integrate.py``) knows neither.
"""

import ast
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from test_layering import _imports, _modules  # noqa: E402


def _targets(path, package):
    with open(path, encoding="utf-8") as fh:
        return [t for t, _ in _imports(ast.parse(fh.read()), package)]


def test_models_never_import_the_simulator():
    bad = [(mod, t) for mod, package, path in _modules() if mod.startswith("ddecont.models")
           for t in _targets(path, package) if t.startswith("ddecont.simulate")]
    assert bad == []


def test_the_simulator_does_import_models():
    """The check above is not vacuous: the dependency exists, in this direction."""
    found = {mod for mod, package, path in _modules() if mod.startswith("ddecont.simulate")
             for t in _targets(path, package) if t.startswith("ddecont.models")}
    assert "ddecont.simulate.model_run" in found and "ddecont.simulate.initial" in found


def test_the_generic_integrator_knows_no_model_package():
    for mod, package, path in _modules():
        if mod.startswith("ddecont.periodic"):
            assert not [t for t in _targets(path, package)
                        if t.startswith(("ddecont.models", "ddecont.simulate"))], mod

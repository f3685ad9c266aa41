"""ddecont: stability and bifurcation analysis of delay-differential equations.

Layers (see ``docs/``): ``symbolic`` derives linearisations and characteristic
functions with sympy; ``characteristic`` turns them into vectorised numeric
functions; ``roots`` counts and locates characteristic roots by the argument
principle; ``continuation`` and ``bifurcation`` track loci; ``verify`` refines
special points with mpmath.  ``models.swarm`` is the delay-coupled swarm of
Hindes et al., "Unstable oscillations and bistability in delay-coupled swarms".
"""

__version__ = "0.1.0"

# Main entry points, imported on first use (``import ddecont`` stays fast: no numpy, sympy or
# matplotlib until a name is touched).  name -> module that defines it.
_LAZY = {
    "stability_diagram": "ddecont.models.swarm.diagram",
    "StabilityDiagram": "ddecont.models.swarm.diagram",
    "swarm_curve": "ddecont.models.swarm.curves",
    "SwarmCurve": "ddecont.models.swarm.curves",
    "stability": "ddecont.models.swarm.stability",
    "stability_map": "ddecont.models.swarm.stability",
    "ring_state": "ddecont.models.swarm.states",
    "rotating_state": "ddecont.models.swarm.states",
    "characteristic_function": "ddecont.models.swarm.characteristic",
    "count_unstable": "ddecont.roots.unstable",
    "run_sweep": "ddecont.simulate",
}
# (``simulate`` is not re-exported: the name is the subpackage ``ddecont.simulate``, whose
# ``simulate`` function is ``ddecont.simulate.simulate``.)

__all__ = ["__version__", *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # later look-ups skip this function
        return value
    raise AttributeError(f"module 'ddecont' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))

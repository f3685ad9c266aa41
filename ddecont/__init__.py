"""ddecont: stability and bifurcation analysis of delay-differential equations.

Layers (see ``docs/``): ``symbolic`` derives linearisations and characteristic
functions with sympy; ``characteristic`` turns them into vectorised numeric
functions; ``roots`` counts and locates characteristic roots by the argument
principle; ``continuation`` and ``bifurcation`` track loci; ``verify`` refines
special points with mpmath.  ``models.swarm`` is the delay-coupled swarm of
Hindes et al., "Unstable oscillations and bistability in delay-coupled swarms".
"""

__version__ = "0.1.0"

__all__ = ["__version__"]

"""Figures (the faces layer): drawing takes result objects or their dicts, never computes.

Submodules: :mod:`.style` (colours, sizes, saving), :mod:`.swarm` (Fig. 1a, Fig. 2 and the
appendix figure of Hindes et al.), :mod:`.simulation` (snapshots, order parameters, Fig. 1b),
:mod:`.models` (model-file branches and curves), :mod:`.workers` (independent figures drawn
in parallel processes).
Names are imported lazily so that ``import ddecont.plotting`` does not load matplotlib.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "plot_stability_diagram": "swarm", "plot_appendix_zoom": "swarm",
    "plot_ring_frequency": "swarm", "plot_double_hopf_frequency": "swarm",
    "stability_diagram_figure": "swarm", "appendix_zoom_figure": "swarm",
    "frequencies_figure": "swarm", "save_diagram_figures": "swarm", "warm_up": "swarm",
    "COLORS": "style", "COLUMN_WIDTH": "style", "FORMATS": "style", "figure": "style",
    "save": "style",
    "plot_snapshot": "simulation", "plot_order_parameters": "simulation",
    "simulation_figure": "simulation", "fig1b_figure": "simulation",
    "plot_spectra_points": "swarm", "plot_spectrum_inset": "swarm",
    "plot_equilibria": "models", "plot_curves": "models",
    "equilibria_figure": "models", "curves_figure": "models", "save_plot": "models",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))

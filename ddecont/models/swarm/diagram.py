"""The swarm's stability diagram in the (a, tau) plane: every curve, its special points, regions.

:func:`stability_diagram` computes, by continuation (:func:`~ddecont.models.swarm.curves.swarm_curve`),
the curves of the paper's Fig. 1a, its appendix figure and Fig. 2 for given ``(m, alpha, beta)``:

=========================  ==============================================================
``ring-hopf``              ring state, Eq. (6) with ``lam = i omega_c`` (blue in Fig. 1a)
``rotating-saddle-node``   rotating state, Eq. (12): a real root of Eq. (11) at zero
``rotating-hopf``          rotating state, one pair ``lam = +-i omega`` of Eq. (11)
``rotating-double-hopf``   rotating state, two pairs ``+-i omega_1, +-i omega_2`` at once
``rotating-boundary``      the composite stability line of the rotating state (red in Fig. 1a)
=========================  ==============================================================

and derives the bistable region (ring and rotating state both stable: above the rotating
boundary and below the lowest ring Hopf curve) and the window of the appendix zoom (the
codimension-2 points of the rotating curves).  Each finished curve is written to
``out/curves/KIND.json`` at once (atomically), so an interrupted run loses nothing and
``resume=True`` reuses it.

Simulation points (the circles and squares of Fig. 1a) come from a results file of
:func:`ddecont.simulate.run_sweep`: :func:`transition_points` reduces the runs of each
``(state, a)`` to the delays where the final state changes.

The pieces live in modules of their own, re-exported here: :mod:`.diagram_views` (pieces,
envelopes, the bistable band, the zoom window; geometry from
:mod:`ddecont.bifurcation.envelope`), :mod:`.diagram_result` (:class:`StabilityDiagram`),
:mod:`.diagram_points` (simulation points) and :mod:`.diagram_runner` (resume records, curves
in parallel processes).
"""

from __future__ import annotations

import os

from ..._validation import check_params, check_positive
from .defaults import DEFAULT_RANGE  # the paper's Fig. 1a window
from .diagram_points import FINAL_STATES, RETURNS_TO, read_points, transition_points
from .diagram_result import StabilityDiagram
from .diagram_runner import curves_folder, resumed, run_curves, save_curve, say
from .diagram_views import (CODIM2, N_GRID, bistable_region, curve_envelope, curve_pieces,
                            curve_segments, zoom_window)

__all__ = ["KINDS", "DEFAULT_RANGE", "StabilityDiagram", "stability_diagram", "curve_segments",
           "curve_pieces", "curve_envelope", "bistable_region", "zoom_window", "transition_points",
           "read_points", "CODIM2", "N_GRID", "RETURNS_TO", "FINAL_STATES"]

#: Curve kinds of the diagram, in the order they are computed.
KINDS = ("ring-hopf", "rotating-saddle-node", "rotating-hopf", "rotating-double-hopf",
         "rotating-boundary")


def _check(m, alpha, beta, a_min, a_max, tau_max, kinds) -> dict:
    """The diagram's parameters ``m, alpha, beta, a_min, a_max, tau_max`` (checked)."""
    p = check_params(m=m, alpha=alpha, beta=beta, a_min=a_min, a_max=a_max)
    p["tau_max"] = check_positive("tau_max", tau_max)
    if not p["a_min"] < p["a_max"]:
        raise ValueError(f"a_min must be below a_max, got a_min={p['a_min']!r}, "
                         f"a_max={p['a_max']!r}")
    bad = [k for k in kinds if k not in KINDS]
    if bad:
        raise ValueError(f"unknown curve kind {bad[0]!r}; choose from {', '.join(KINDS)}")
    return p


def stability_diagram(m=1.0, alpha=1.0, beta=1.0, a_min=DEFAULT_RANGE["a_min"],
                      a_max=DEFAULT_RANGE["a_max"], tau_max=DEFAULT_RANGE["tau_max"], *,
                      out=None, resume=False, progress=True, kinds=KINDS,
                      curve_function=None, workers=None, prefetch=None) -> StabilityDiagram:
    """Compute every curve and special point of the swarm's stability diagram.

    Parameters
    ----------
    m, alpha, beta : float
        Model parameters of Eq. (1) (all > 0).
    a_min, a_max : float
        Range of the coupling ``a`` (``0 < a_min < a_max``).
    tau_max : float
        Largest delay shown.
    out : path, optional
        Directory: each curve is written to ``out/curves/KIND.json`` when done and the whole
        diagram to ``out/diagram.json`` at the end.
    resume : bool
        Reuse curves in ``out/curves`` computed with the same parameters and range.
    progress : bool
        One line per curve on stderr.
    kinds : sequence of str
        Subset of :data:`KINDS` to compute.
    curve_function : callable, optional
        ``f(kind, a_min, a_max, m=, alpha=, beta=, tau_max=)`` returning an object with
        ``to_dict()`` or a dict; default :func:`~ddecont.models.swarm.curves.swarm_curve`.
    workers : int, optional
        Processes computing independent curves at once (default: ``min(cores, curves)``).
        Curves are computed in parallel only for a module-level ``curve_function``
        (the default); each curve is the same deterministic computation as in a
        serial run, so the result is identical, and each is written when it finishes.
    prefetch : callable, optional
        Run in a thread of this process while worker processes compute the curves, e.g.
        :func:`ddecont.plotting.swarm.warm_up` (loading the figure code meanwhile); not run
        when the curves are computed in this process (it would only compete with them).

    Returns
    -------
    StabilityDiagram
        A curve that fails (a :class:`~ddecont.errors.DdecontError`) is left out and its
        message kept in ``errors``.
    """

    p = _check(m, alpha, beta, a_min, a_max, tau_max, kinds)
    if curve_function is None:
        from .curves import swarm_curve as curve_function
    cdir = curves_folder(out)
    curves, timings, todo = resumed(kinds, p, cdir, resume, progress)
    errors = {}
    tag = lambda i: f"[{i + 1}/{len(kinds)}]"  # noqa: E731
    for i, kind, req, path, res in run_curves(curve_function, p, todo, workers, progress, tag,
                                                 prefetch):
        if res[0] == "error":
            errors[kind] = res[1]
            say(progress, f"{tag(i)} {kind}: FAILED ({res[2]})")
            continue
        c, timings[kind] = res[1], res[2]
        curves[kind] = c
        if path:
            save_curve(path, req, c, timings[kind])
        say(progress, f"{tag(i)} {kind}: {len(c.get('points', []))} points, "
                      f"{len(c.get('special_points', []))} special, {timings[kind]:.1f} s")
    curves = {k: curves[k] for k in kinds if k in curves}  # the order of `kinds`, as serially
    timings = {k: timings[k] for k in kinds if k in timings}
    d = StabilityDiagram(p, curves, (), timings, errors)
    if out is not None:
        d.save(os.path.join(os.fspath(out), "diagram.json"))
    return d



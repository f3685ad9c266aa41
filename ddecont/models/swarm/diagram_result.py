"""The swarm's stability diagram as a result: :class:`StabilityDiagram` (``diagram.json``)."""

from __future__ import annotations

import os

from ..._io import atomic_write
from ..._result import JsonResult
from .diagram_points import read_points, transition_points
from .diagram_views import bistable_region, zoom_window

__all__ = ["StabilityDiagram"]


class StabilityDiagram(JsonResult):
    """Curves, special points, regions and simulation points of the swarm's (a, tau) diagram.

    Attributes
    ----------
    params : dict
        ``m, alpha, beta, a_min, a_max, tau_max``.
    curves : dict
        ``KIND -> {"points": [{"a", "tau", "omega"}...], "special_points": [...], ...}``
        (the ``to_dict()`` of each :class:`~ddecont.models.swarm.curves.SwarmCurve`).
    points : list of dict
        Simulation transition points (:func:`transition_points`).
    bistable : dict
        :func:`bistable_region` of the curves.
    zoom : dict or None
        :func:`zoom_window` of the curves.
    timings : dict
        Seconds spent on each curve (0 for a curve reused from ``out``).
    errors : dict
        ``KIND -> message`` for curves that could not be computed.
    """

    def __init__(self, params, curves, points=(), timings=None, errors=None):
        self.params = dict(params)
        self.curves = {k: dict(v) for k, v in curves.items()}
        self.points = [dict(p) for p in points]
        self.timings = dict(timings or {})
        self.errors = dict(errors or {})
        self.bistable = bistable_region(self.curves, self.params["a_min"], self.params["a_max"])
        self.zoom = zoom_window(self.curves)

    def special_points(self, kind: str | None = None) -> list[dict]:
        """Special points of one curve, or of all (each with its curve's ``kind``)."""
        kinds = [kind] if kind else list(self.curves)
        return [dict(s, kind=k) for k in kinds for s in self.curves.get(k, {}).get("special_points", [])]

    def __repr__(self):
        p = self.params
        cs = ", ".join(f"{k}: {len(c.get('points', []))} pts/{len(c.get('special_points', []))} sp"
                       for k, c in self.curves.items())
        err = f", errors={sorted(self.errors)}" if self.errors else ""
        return (f"StabilityDiagram(m={p['m']:g}, alpha={p['alpha']:g}, beta={p['beta']:g}, "
                f"a in [{p['a_min']:g}, {p['a_max']:g}], tau <= {p['tau_max']:g}; {cs}; "
                f"{len(self.points)} simulation points{err})")

    def to_dict(self) -> dict:
        """Plain dict (the layout of ``diagram.json``)."""
        return {"params": self.params, "curves": self.curves, "points": self.points,
                "bistable": self.bistable, "zoom": self.zoom, "timings": self.timings,
                "errors": self.errors}

    @classmethod
    def from_dict(cls, d: dict) -> "StabilityDiagram":
        return cls(d["params"], d["curves"], d.get("points", ()), d.get("timings"), d.get("errors"))

    def save(self, path) -> None:
        """Write ``to_json()`` to ``path`` atomically."""
        atomic_write(os.fspath(path), self.to_json(indent=1))

    @classmethod
    def load(cls, path) -> "StabilityDiagram":
        """Read a ``diagram.json``; a malformed file raises ``ValueError`` naming it."""
        from ..._io import read_json_object

        def check(d):
            if not isinstance(d.get("curves"), dict):
                raise ValueError("not an object with 'params' and 'curves'")
        return read_json_object(path, cls.from_dict, what="diagram file", check=check)

    def with_points(self, path) -> "StabilityDiagram":
        """A copy carrying the transition points of a sweep results file (:func:`read_points`)."""
        return StabilityDiagram(self.params, self.curves, transition_points(read_points(path)),
                                self.timings, self.errors)

    def plot(self, ax=None, which: str = "diagram"):
        """Draw one figure panel: ``"diagram"`` (Fig. 1a), ``"zoom"`` (appendix), ``"ring-frequency"``
        or ``"double-hopf-frequency"`` (Fig. 2a, 2b).  Returns the axes."""
        from ... import plotting

        fn = {"diagram": plotting.plot_stability_diagram, "zoom": plotting.plot_appendix_zoom,
              "ring-frequency": plotting.plot_ring_frequency,
              "double-hopf-frequency": plotting.plot_double_hopf_frequency}.get(which)
        if fn is None:
            raise ValueError(f"unknown panel {which!r}; choose diagram, zoom, ring-frequency "
                             f"or double-hopf-frequency")
        return fn(self, ax=ax)

    def save_figures(self, out, formats=("png",), spectra=None, workers=None) -> list[str]:
        """Write ``stability_diagram``, ``appendix_zoom`` and ``frequencies`` in each format.

        ``spectra``: records of ``ddecont spectra`` (Fig. 2's red circles and insets);
        ``workers``: processes drawing the figures at once (default: one per core, at most
        three; 1: one after another), see :func:`ddecont.plotting.save_diagram_figures`."""
        from ... import plotting

        return plotting.save_diagram_figures(self, out, formats, spectra=spectra,
                                             workers=workers)



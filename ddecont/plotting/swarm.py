"""Figures of the swarm's stability diagram (Hindes et al., Fig. 1a, Fig. 2, appendix figure).

Every function takes a :class:`~ddecont.models.swarm.diagram.StabilityDiagram` or its
``to_dict()`` (the layout of ``diagram.json``) and draws; nothing here computes a curve.
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..models.swarm.diagram import CODIM2, curve_pieces, curve_segments
from .style import (COLORS, COLUMN_WIDTH, MARKERS, RC, SPECIAL_LABELS, axes_or_new,
                    emptiest_inset, figure, save)

__all__ = ["plot_stability_diagram", "plot_appendix_zoom", "plot_ring_frequency",
           "plot_double_hopf_frequency", "stability_diagram_figure", "appendix_zoom_figure",
           "frequencies_figure", "save_diagram_figures", "plot_spectra_points",
           "plot_spectrum_inset", "warm_up", "DIAGRAM_FIGURES"]

CURVE_LABELS = {
    "ring-hopf": "ring: Hopf",
    "rotating-boundary": "rotating: saddle-node / double-Hopf",
    "rotating-saddle-node": "saddle-node",
    "rotating-hopf": "Hopf",
    "rotating-double-hopf": "double-Hopf",
}
POINT_LABELS = {"ring": "ring (sim.)", "ring-split": "split ring (sim.)",
                "rotating": "rotating (sim.)"}


def _as_dict(d) -> dict:
    return d.to_dict() if hasattr(d, "to_dict") else d


def _draw_curve(ax, curve, color, label, **kw):
    first = True
    for seg in curve_segments(curve):
        ax.plot(seg["a"], seg["tau"], color=color, label=label if first else None, **kw)
        first = False


def _region_label(ax, text, a, tau, **kw):
    ax.text(a, tau, text, ha="center", va="center", fontsize=7, **kw)


def plot_stability_diagram(d, ax=None, *, points=True, legend=True, labels=True):
    """Fig. 1a: ring Hopf line (blue), composite rotating boundary (red), bistable region.

    Parameters
    ----------
    d : StabilityDiagram or dict
    ax : matplotlib axes, optional
    points : bool
        Overlay simulation transition points (``d["points"]``): blue circles (ring), blue
        squares (split ring), red circles (rotating), as in the paper.
    legend, labels : bool
        Draw the legend / name the state that is stable in each region.
    """
    d = _as_dict(d)
    ax = axes_or_new(ax)
    p, curves = d["params"], d["curves"]
    bi = d.get("bistable") or {}
    if bi.get("a"):
        ax.fill_between(bi["a"], bi["tau_low"], bi["tau_high"], color=COLORS["bistable"], lw=0,
                        label="bistable", zorder=0)
    for kind in ("ring-hopf", "rotating-boundary"):
        if kind in curves:
            _draw_curve(ax, curves[kind], COLORS[kind], CURVE_LABELS[kind], zorder=2)
    if points:
        seen = set()
        for q in d.get("points", []):
            st = q["state"]
            ax.plot(q["a"], q["tau"], MARKERS[st], mfc="none", mec=COLORS[st], mew=0.9,
                    ms=4, zorder=3, label=None if st in seen else POINT_LABELS[st])
            seen.add(st)
    ax.set_xlim(p["a_min"], p["a_max"])
    ax.set_ylim(0, p["tau_max"])
    ax.set_xlabel(r"$a$")
    ax.set_ylabel(r"$\tau$")
    if labels:
        _label_regions(ax, d)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", handlelength=1.5, borderaxespad=0.3, labelspacing=0.3)
    return ax


def _label_regions(ax, d):
    """Name the stable state(s) in each region (layout only: positions along the band)."""
    p, bi = d["params"], d.get("bistable") or {}
    span = p["a_max"] - p["a_min"]
    if not bi.get("a"):
        return
    a = np.asarray(bi["a"])
    lo, hi = np.asarray(bi["tau_low"]), np.asarray(bi["tau_high"])

    def at(frac):
        return int(np.argmin(np.abs(a - (p["a_min"] + frac * span))))

    k = at(0.5)
    _region_label(ax, "ring + rotating", a[k], 0.5 * (lo[k] + hi[k]), zorder=4)
    j = at(0.72)
    _region_label(ax, "ring", a[j], 0.5 * lo[j], zorder=4)
    i = at(0.22)
    if hi[i] < p["tau_max"]:
        _region_label(ax, "rotating", a[i], 0.5 * (hi[i] + p["tau_max"]), zorder=4)


def _window(d) -> dict:
    z = d.get("zoom")
    if z:
        return z
    p = d["params"]
    return {"a": [p["a_min"], p["a_max"]], "tau": [0.0, p["tau_max"]]}


# (kind, piece type) -> (colour, legend label, line style); the double-Hopf locus is a single
# Hopf line where one of its two pairs is real (c0 < 0) and no bifurcation where neither is
# on the axis (neutral saddle).
_PIECE_STYLE = {
    ("rotating-saddle-node", None): (COLORS["rotating-saddle-node"], "saddle-node", "-"),
    ("rotating-hopf", None): (COLORS["rotating-hopf"], "Hopf", "-"),
    ("rotating-double-hopf", None): (COLORS["rotating-double-hopf"], "double-Hopf", "-"),
    ("rotating-double-hopf", "double-hopf"): (COLORS["rotating-double-hopf"], "double-Hopf", "-"),
    ("rotating-double-hopf", "hopf"): (COLORS["rotating-hopf"], "Hopf", "-"),
    ("rotating-double-hopf", "neutral-saddle"): ("0.6", "neutral saddle", ":"),
}


def plot_appendix_zoom(d, ax=None, *, legend=True):
    """Appendix figure: saddle-node (red), Hopf (magenta), double-Hopf (blue) near their meeting.

    Thick lines are pieces that bound the rotating state's stable region, thin ones are not
    (when the curves carry ``segments``).  Codimension-2 points (double-Hopf, zero-Hopf,
    Bogdanov-Takens) are marked with black dots and labelled DH, ZH, BT; turning points in ``a``
    with open circles (TP).  The window is ``d["zoom"]`` (the whole diagram when absent).
    """
    d = _as_dict(d)
    ax = axes_or_new(ax)
    curves = d["curves"]
    labelled = set()
    for kind in ("rotating-saddle-node", "rotating-hopf", "rotating-double-hopf"):
        for piece in curve_pieces(curves.get(kind, {})):
            style = _PIECE_STYLE.get((kind, piece["type"]), _PIECE_STYLE[(kind, None)])
            color, label, ls = style
            lw = 1.8 if piece["boundary"] else (0.9 if piece["boundary"] is False else 1.3)
            ax.plot(piece["a"], piece["tau"], color=color, ls=ls, lw=lw, zorder=2,
                    label=None if label in labelled else label)
            labelled.add(label)
    w = _window(d)
    seen: dict = {}
    for kind, c in curves.items():
        if not kind.startswith("rotating") or kind == "rotating-boundary":
            continue
        for s in c.get("special_points", []):
            if s.get("type") not in CODIM2 + ("turning-point",):
                continue
            key = (s["type"], round(s["a"], 4), round(s["tau"], 4))
            if key in seen:
                continue
            seen[key] = s
    for s in seen.values():
        tp = s["type"] == "turning-point"
        ax.plot(s["a"], s["tau"], "o", mec=COLORS["special"], ms=3.5, zorder=4,
                mfc="white" if tp else COLORS["special"])
        ax.annotate(SPECIAL_LABELS.get(s["type"], s["type"]), (s["a"], s["tau"]),
                    xytext=(4, 3), textcoords="offset points", fontsize=7, zorder=5)
    ax.set_xlim(*w["a"])
    ax.set_ylim(*w["tau"])
    ax.set_xlabel(r"$a$")
    ax.set_ylabel(r"$\tau$")
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", handlelength=1.6)
    return ax


def plot_ring_frequency(d, ax=None):
    """Fig. 2a: the ring's unstable frequency ``omega_c`` along its Hopf curve, against ``tau``."""
    d = _as_dict(d)
    ax = axes_or_new(ax)
    c = d["curves"].get("ring-hopf")
    if c:
        for seg in curve_segments(c):
            ok = np.isfinite(seg["omega"]) & (seg["tau"] <= d["params"]["tau_max"])
            ax.plot(seg["tau"][ok], seg["omega"][ok], "k-")
    ax.set_xlabel(r"$\tau$")
    ax.set_ylabel(r"$\omega_c$")
    return ax


def plot_double_hopf_frequency(d, ax=None):
    """Fig. 2b: the smaller double-Hopf frequency ``omega_1`` of the rotating state, against ``a``.

    Only pieces of the double-Hopf locus where both pairs are on the imaginary axis are drawn.
    """
    d = _as_dict(d)
    ax = axes_or_new(ax)
    c = d["curves"].get("rotating-double-hopf")
    if c:
        for seg in curve_pieces(c):
            if seg["type"] not in (None, "double-hopf"):  # single-Hopf / neutral pieces: no omega_1
                continue
            ok = np.isfinite(seg["omega"])
            ax.plot(seg["a"][ok], seg["omega"][ok], "k-")
    ax.set_xlabel(r"$a$")
    ax.set_ylabel(r"$\omega_1$")
    return ax


def stability_diagram_figure(d, *, points=True):
    """Single-column figure of :func:`plot_stability_diagram`; returns the Figure."""
    import matplotlib as mpl

    fig, ax = figure(COLUMN_WIDTH, 2.7)
    with mpl.rc_context(RC):
        plot_stability_diagram(d, ax, points=points)
    return fig


def appendix_zoom_figure(d):
    """Single-column figure of :func:`plot_appendix_zoom`; returns the Figure."""
    import matplotlib as mpl

    fig, ax = figure(COLUMN_WIDTH, 2.5)
    with mpl.rc_context(RC):
        plot_appendix_zoom(d, ax)
    return fig


#: Fig. 2's simulation points: ``state -> (x key, y key)``.
SPECTRA_AXES = {"ring": ("tau", "omega_c"), "rotating": ("a", "peak_frequency")}


def _spectra_of(spectra, state):
    x, y = SPECTRA_AXES[state]
    return [p for p in spectra or () if p.get("state") == state
            and all(isinstance(p.get(k), (int, float)) and math.isfinite(p[k])
                    for k in (x, y, "resolution"))]


def plot_spectra_points(ax, spectra, state):
    """Fig. 2's red circles: spectral peaks of simulations (``ddecont spectra`` records).

    Ring: ``(tau, omega_c)``; rotating: ``(a, peak_frequency)``; vertical bars of half-length
    ``resolution``.  Returns the points drawn.
    """
    pts = _spectra_of(spectra, state)
    if not pts:
        return pts
    x, y = SPECTRA_AXES[state]
    xs, ys = [p[x] for p in pts], [p[y] for p in pts]
    ax.errorbar(xs, ys, yerr=[p["resolution"] for p in pts], fmt="none",
                ecolor=COLORS["rotating"], elinewidth=0.6, capsize=0, zorder=3)
    ax.plot(xs, ys, "o", ls="none", mfc="none", mec=COLORS["rotating"], mew=0.9, ms=4,
            zorder=4, label="simulation (spectral peak)")
    return pts


def plot_spectrum_inset(ax, spectra, state, bounds=None):
    """Inset ``P(omega)`` of the record nearest the paper's inset point (``PAPER_INSETS`` of
    :mod:`ddecont.simulate.spectra`).

    ``P`` is the saved ``|FFT|`` (normalised) of the centre of mass (ring, lab frame) or of
    ``r_j - R`` (rotating); the peak is marked.  Returns the inset axes or None.
    """
    from ..simulate.spectra import PAPER_INSETS

    a0, t0 = PAPER_INSETS[state]
    cand = [p for p in spectra or () if p.get("state") == state
            and isinstance(p.get("spectrum"), dict) and p["spectrum"].get("omega")]
    if not cand:
        return None
    rec = min(cand, key=lambda p: math.hypot((p["a"] - a0) / a0, (p["tau"] - t0) / t0))
    if bounds is None:  # where the line and the points are not
        xs = np.concatenate([np.asarray(ln.get_xdata(), float) for ln in ax.lines] or [[]])
        ys = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in ax.lines] or [[]])
        bounds = emptiest_inset(ax, xs, ys, size=0.4, height=0.4, centre=False)
    ins = ax.inset_axes(list(bounds))
    om, P = np.asarray(rec["spectrum"]["omega"], float), np.asarray(rec["spectrum"]["P"], float)
    ins.plot(om, P, "k-", lw=0.7)
    pk = rec.get("peak_frequency")
    if isinstance(pk, (int, float)) and math.isfinite(pk):
        ins.axvline(pk, color=COLORS["rotating"], lw=0.6, ls=":")
    ins.set_xlim(float(om.min()), float(om.max()))
    ins.set_ylim(0, 1.08)
    ins.set_yticks([])
    ins.tick_params(labelsize=5.5, length=1.5, pad=1)
    ins.set_xlabel(r"$\omega$", fontsize=6, labelpad=0)
    ins.set_ylabel("P", fontsize=6, labelpad=1)
    ins.set_title(f"a = {rec['a']:.4g}, " + r"$\tau$" + f" = {rec['tau']:.4g}", fontsize=5.5,
                  pad=1)
    return ins


def frequencies_figure(d, spectra=None):
    """Fig. 2 as two stacked panels (a) ``omega_c(tau)``, (b) ``omega_1(a)``; returns the Figure.

    With ``spectra`` (records of ``ddecont spectra``) the simulations' spectral peaks are
    overlaid as red circles, with the spectra at the paper's inset points as insets.
    """
    import matplotlib as mpl

    h = 4.6 if spectra else 3.6
    fig, (ax1, ax2) = figure(COLUMN_WIDTH, h, nrows=2)
    with mpl.rc_context(RC):
        plot_ring_frequency(d, ax1)
        plot_double_hopf_frequency(d, ax2)
        for ax, tag, state in ((ax1, "(a) ring, Hopf", "ring"),
                               (ax2, "(b) rotating, double-Hopf", "rotating")):
            ax.set_title(tag, loc="left", fontsize=7.5, pad=2)
            if spectra:
                plot_spectra_points(ax, spectra, state)
                ax.autoscale_view()
                plot_spectrum_inset(ax, spectra, state)
    return fig


#: The figures of :func:`save_diagram_figures`: ``(file name, relative drawing cost)``; the
#: costs (CPU seconds of a 300 dpi PNG, about 0.22, 0.23 and 0.31) balance the workers.
DIAGRAM_FIGURES = (("stability_diagram", 1.0), ("appendix_zoom", 1.0), ("frequencies", 1.4))


def warm_up(mathtext: bool = True) -> None:
    """Load the drawing machinery every figure here needs: matplotlib's figure, the Agg canvas,
    the PNG writer and (``mathtext``) the parser of the ``$a$``, ``$\\tau$`` labels.

    Drawing loads all of it anyway; loading it first, once, lets worker processes inherit it
    (:func:`save_diagram_figures`) or a thread load it while the curves are computed
    (``stability_diagram(prefetch=warm_up)``).

    Parameters
    ----------
    mathtext : bool
        Also build matplotlib's mathtext parser (about 0.05 s).
    """
    import importlib

    for mod in ("matplotlib.figure", "matplotlib.backends.backend_agg", "PIL.PngImagePlugin"):
        importlib.import_module(mod)
    if mathtext:
        import matplotlib as mpl
        from matplotlib.font_manager import FontProperties
        from matplotlib.mathtext import MathTextParser

        with mpl.rc_context(RC):
            MathTextParser("agg").parse(r"$\tau$", dpi=72, prop=FontProperties(size=9))


def _figure_job(name, d, spectra, base, formats):
    """Draw figure ``name`` of ``d`` and write it to ``base.FMT``; returns the paths."""
    make = {"stability_diagram": stability_diagram_figure, "appendix_zoom": appendix_zoom_figure,
            "frequencies": lambda x: frequencies_figure(x, spectra)}[name]
    return lambda: save(make(d), base, formats)


def save_diagram_figures(d, out, formats=("png",), spectra=None, workers=None) -> list[str]:
    """Write ``stability_diagram``, ``appendix_zoom`` and ``frequencies`` to ``out`` in each format.

    ``spectra``: records of ``ddecont spectra`` overlaid on ``frequencies``.  The three
    figures are independent and are drawn side by side in forked processes where cores allow
    (:func:`~ddecont.plotting.workers.draw_jobs`; ``workers=1``: one after another here); the
    files are the same either way, each written atomically.  Every target is checked before
    the first is drawn.  Returns the paths in the order figure by figure, format by format.
    """
    from .._io import check_output_path
    from .style import check_formats
    from .workers import draw_jobs

    fmts = check_formats(formats)
    d = _as_dict(d)
    os.makedirs(os.fspath(out), exist_ok=True)
    bases = [os.path.join(os.fspath(out), name) for name, _ in DIAGRAM_FIGURES]
    for base in bases:
        for fmt in fmts:
            check_output_path(f"{base}.{fmt}")
    weights = [w * (1.3 if name == "frequencies" and spectra else 1.0)  # + insets
               for name, w in DIAGRAM_FIGURES]
    warm_up()  # before workers fork: they inherit it (serially: loaded at the first draw anyway)
    jobs = [_figure_job(name, d, spectra, base, fmts)
            for (name, _), base in zip(DIAGRAM_FIGURES, bases)]
    done = draw_jobs(jobs, weights=weights, workers=workers,
                     labels=[f"{base}.{fmts[0]}" for base in bases])
    return [p for paths in done for p in paths]

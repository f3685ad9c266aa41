"""Figures of swarm simulations: snapshots at any scale, order parameters, the paper's Fig. 1b.

Every function takes a :class:`~ddecont.simulate.SimulationResult` and draws; nothing here
integrates or measures (the masked order parameters come from
:func:`ddecont.simulate.observables.order_parameter_series`).

Frames
------
``lab``
    Positions ``r_i`` as simulated, with the centre of mass's trajectory ``R(t)`` over the whole
    run (for a rotating state the circle of radius ``R`` that the cluster travels).  When the
    cluster is small on that scale (its extent below :data:`INSET_BELOW` of the panel), an inset
    shows it in co-moving coordinates.
``com``
    Co-moving coordinates ``r_i - R(t)`` and velocities ``v_i - V(t)`` on the scale of the
    cluster's own spread.

Axis ticks never carry an offset or a multiplier: a coordinate far below 1 is drawn in units of
a power of ten named in the axis label (``x - X  [1e-13]``).  Where the spread is at round-off
level (:data:`ddecont.simulate.observables.UNDEFINED_FACTOR` times ``eps`` of the position
scale) the panel says so: what it shows there is numerical noise.
"""

from __future__ import annotations

import math

import numpy as np

from .style import COLUMN_WIDTH, RC, emptiest_inset, figure

__all__ = ["plot_snapshot", "plot_order_parameters", "simulation_figure", "fig1b_figure",
           "FRAMES", "INSET_BELOW"]

FRAMES = ("lab", "com")
#: Draw a co-moving inset when the cluster's extent is below this fraction of the lab panel.
INSET_BELOW = 0.05
AGENT = dict(s=10, facecolors="none", edgecolors="red", linewidths=0.6, zorder=3)
ARROW = dict(angles="xy", scale_units="xy", scale=1.0, color="blue", width=0.004, zorder=2)


def _check_frame(frame) -> str:
    if frame not in FRAMES:
        raise ValueError(f"parameter 'frame' must be one of {', '.join(FRAMES)}, got {frame!r}")
    return frame


def _plain_ticks(ax) -> None:
    """Tick labels without offset or multiplier (the issue's '1e-13-1.2e-1' labels)."""
    from matplotlib.ticker import ScalarFormatter

    for axis in (ax.xaxis, ax.yaxis):
        fmt = ScalarFormatter(useOffset=False)
        fmt.set_scientific(False)
        axis.set_major_formatter(fmt)


def _unit(extent: float) -> float:
    """Power of ten in which a length ``extent`` is drawn (1 for ordinary sizes)."""
    if not (extent > 0 and math.isfinite(extent)) or 1e-2 <= extent < 1e4:
        return 1.0
    return 10.0 ** math.floor(math.log10(extent))


def _unit_label(name: str, unit: float) -> str:
    return name if unit == 1.0 else f"{name}  [{unit:.0e}]"


def _limits(ax, x, y, pad=0.08, min_span=None) -> None:
    """Limits that contain every point of ``(x, y)``, padded, never degenerate."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size == 0:
        x, y = np.zeros(1), np.zeros(1)
    cx, cy = 0.5 * (x.max() + x.min()), 0.5 * (y.max() + y.min())
    half = 0.5 * max(np.ptp(x), np.ptp(y)) * (1 + 2 * pad)
    floor = min_span if min_span is not None else 1e-9 * max(1.0, abs(cx), abs(cy))
    half = max(half, 0.5 * floor)
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal", adjustable="box")


def _arrows(ax, x, y, u, v, span, scale=None) -> None:
    """Velocity arrows; the fastest is 8 % of the panel unless ``scale`` (length per speed)."""
    speed = float(np.nanmax(np.hypot(u, v))) if np.size(u) else 0.0
    if speed > 0 and math.isfinite(speed):
        sc = 0.08 * span / speed if scale is None else float(scale)
        ax.quiver(x, y, u * sc, v * sc, **ARROW)


def _snapshot(res, index):
    s = np.asarray(res.snapshots["state"][index], dtype=float)
    return float(res.snapshots["t"][index]), s


def _roundoff_length(size: float) -> float:
    """Spread below which positions of magnitude ``size`` are at round-off level."""
    from ..simulate.observables import UNDEFINED_FACTOR

    return UNDEFINED_FACTOR * float(np.finfo(float).eps) * max(size, 1e-300)


def _roundoff(s) -> tuple[bool, float]:
    """Is the snapshot's spread at round-off (same rule as the order parameters)?"""
    x, y = s[0], s[1]
    X, Y = x.mean(), y.mean()
    spread = float(np.sqrt(np.mean((x - X) ** 2 + (y - Y) ** 2)))
    return not spread > _roundoff_length(math.hypot(X, Y) + spread), spread


def _com_axes(ax, s, *, note=True, labels=True) -> float:
    """Co-moving positions ``r_i - R`` and velocities ``v_i - V`` on the cluster's scale.

    Returns the unit (power of ten) of the coordinates drawn."""
    x, y, u, v = s
    dx, dy = x - x.mean(), y - y.mean()
    du, dv = u - u.mean(), v - v.mean()
    ext = float(np.nanmax(np.hypot(dx, dy))) if dx.size else 0.0
    low, spread = _roundoff(s)
    size = math.hypot(x.mean(), y.mean()) + spread
    # at round-off the cluster may be one point: show the round-off window instead
    ext = max(ext, _roundoff_length(size))
    unit = _unit(ext)
    _limits(ax, dx / unit, dy / unit, pad=0.15, min_span=2 * ext / unit)
    span = ax.get_xlim()[1] - ax.get_xlim()[0]
    _arrows(ax, dx / unit, dy / unit, du, dv, span)
    ax.scatter(dx / unit, dy / unit, **AGENT)
    _plain_ticks(ax)
    if labels:
        ax.set_xlabel(_unit_label(r"$x - X$", unit))
        ax.set_ylabel(_unit_label(r"$y - Y$", unit))
    if note and low:
        text = (f"spread {spread:.1e}: round-off level" if labels else
                f"round-off\n({spread:.0e})")
        ax.text(0.5, 0.97, text, transform=ax.transAxes, ha="center", va="top",
                fontsize=5.5 if labels else 4.5, color="0.3")
    return unit


def plot_snapshot(res, index=-1, ax=None, *, frame="lab", trajectory=True, inset=None,
                  arrow_scale=None):
    """One snapshot (paper's Fig. 1b style: agents as red circles, velocities as blue arrows).

    Parameters
    ----------
    res : SimulationResult
    index : int
        Snapshot index.
    frame : {'lab', 'com'}
        See the module docstring.
    trajectory : bool
        Lab frame: draw the centre of mass's trajectory over the run.
    inset : bool, optional
        Lab frame: co-moving inset; default when the cluster is below :data:`INSET_BELOW` of the
        panel.
    arrow_scale : float, optional
        Lab frame: arrow length per unit speed (default: the fastest agent's arrow is 8 % of the
        panel).
    """
    from .style import axes_or_new

    _check_frame(frame)
    ax = axes_or_new(ax, height=COLUMN_WIDTH)
    t, s = _snapshot(res, index)
    ax.set_title(f"t = {t:.6g}", fontsize=7.5, pad=2)
    if frame == "com":
        _com_axes(ax, s)
        return ax
    x, y, u, v = s
    o = res.observables
    tx, ty = (np.asarray(o["X"]), np.asarray(o["Y"])) if trajectory else (np.empty(0),) * 2
    if tx.size:
        ax.plot(tx, ty, color="0.6", lw=0.6, zorder=1, label="centre of mass")
    _limits(ax, np.concatenate([x, tx]), np.concatenate([y, ty]))
    span = ax.get_xlim()[1] - ax.get_xlim()[0]
    _arrows(ax, x, y, u, v, span, arrow_scale)
    ax.scatter(x, y, **AGENT)
    _plain_ticks(ax)
    ax.set_xlabel(r"$x$")
    ax.set_ylabel(r"$y$")
    ext = float(np.nanmax(np.hypot(x - x.mean(), y - y.mean())))
    if inset if inset is not None else ext < INSET_BELOW * span:
        from matplotlib.ticker import MaxNLocator

        ins = ax.inset_axes(emptiest_inset(ax, np.concatenate([x, tx]), np.concatenate([y, ty])))
        unit = _com_axes(ins, s, labels=False)
        ins.tick_params(labelsize=5, length=1.5, pad=1)
        for axis in (ins.xaxis, ins.yaxis):
            axis.set_major_locator(MaxNLocator(3))
        ins.set_title(_unit_label("co-moving", unit), fontsize=5.5, pad=1)
    return ax


def plot_order_parameters(res, ax=None):
    """Order parameters against time (NaN where undefined: gaps, shaded), amplitude on the right.

    Polarization ``|V|/<|v_i|>``, milling index, radius dispersion / mean radius, from
    :func:`~ddecont.simulate.observables.order_parameter_series` (speed scale
    ``sqrt(alpha/beta)``); the perturbation amplitude (log scale) with the growth-fit window
    shaded.
    """
    from ..simulate.observables import UNDEFINED_FACTOR, order_parameter_series
    from .style import axes_or_new

    ax = axes_or_new(ax)
    o, p = res.observables, res.parameters
    t = np.asarray(o["t"])
    ser = order_parameter_series(o, speed_scale=math.sqrt(p.get("alpha", 1.0)
                                                          / p.get("beta", 1.0)))
    ax.plot(t, ser["polarization"], label=r"polarization $|V|/\langle|v|\rangle$")
    ax.plot(t, ser["milling"], label="milling index")
    ax.plot(t, ser["relative_dispersion"], label="radius dispersion / mean radius")
    low = ser["spread_at_roundoff"]
    if low.any():
        ax.fill_between(t, 0, 1, where=low, color="0.92", lw=0, zorder=0,
                        transform=ax.get_xaxis_transform(),
                        label=f"undefined: spread < {UNDEFINED_FACTOR:g} eps |R|")
    ax.set_xlabel(r"$t$")
    ax.set_ylim(-0.05, 1.05)
    if t.size > 1 and t[-1] > t[0]:
        ax.set_xlim(t[0], t[-1])
    amp = res.amplitude()
    if amp is not None:
        ax2 = ax.twinx()
        ok = np.isfinite(amp) & (amp > 0)
        ax2.semilogy(t[ok], amp[ok], color="k", lw=0.7, alpha=0.6)
        ax2.set_ylabel("perturbation amplitude")
        w0, w1 = res.growth.window
        if math.isfinite(w0) and math.isfinite(w1):
            ax.axvspan(w0, w1, color="0.85", zorder=-1, lw=0)
    ax.legend(loc="center right", fontsize=6)
    ax.set_title(f"{p.get('state')}: final state {res.final_state}, growth rate "
                 f"{res.growth_rate:.4g}", fontsize=7.5, pad=2)
    return ax


def simulation_figure(res, *, frame="lab", snapshots=None):
    """``ddecont plot-sim``: a row of snapshots in ``frame`` above the order parameters.

    ``snapshots`` lists the indices of the snapshots drawn (default: all).
    """
    import matplotlib as mpl

    _check_frame(frame)
    shown = list(range(len(res.snapshots["t"]))) if snapshots is None else list(snapshots)
    ns = max(len(shown), 1)
    width = max(2.0 * ns, 2 * COLUMN_WIDTH)
    fig, _ = figure(width, 2.0 + 0.2 * width / ns + 2.2)
    fig.clf()
    with mpl.rc_context(RC):
        gs = fig.add_gridspec(2, ns, height_ratios=[1.0, 0.9])
        for col, k in enumerate(shown):
            plot_snapshot(res, k, ax=fig.add_subplot(gs[0, col]), frame=frame)
        plot_order_parameters(res, ax=fig.add_subplot(gs[1, :]))
    return fig


def fig1b_figure(ring, rotating):
    """The paper's Fig. 1b: the ring (left) and the rotating swarm (right), final snapshots.

    Lab frame; agents as red circles and velocities as blue arrows; the rotating panel has the
    centre of mass's circle and a co-moving inset of the cluster.
    """
    import matplotlib as mpl

    fig, (a1, a2) = figure(2 * COLUMN_WIDTH, 0.5 * 2 * COLUMN_WIDTH + 0.3, ncols=2)
    with mpl.rc_context(RC):
        for ax, res, name in ((a1, ring, "ring"), (a2, rotating, "rotating")):
            plot_snapshot(res, -1, ax=ax, frame="lab", trajectory=(name == "rotating"))
            p = res.parameters
            ax.set_title(f"{name}  (a = {p['a']:g}, " + r"$\tau$" + f" = {p['tau']:g}, "
                         f"N = {p['N']}, t = {res.snapshots['t'][-1]:g})", fontsize=7.5, pad=2)
    return fig

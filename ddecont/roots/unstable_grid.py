"""Unstable-root counts over a grid of parameter values: :func:`count_unstable_grid`.

The count of :func:`~ddecont.roots.unstable.count_unstable` (argument principle on the right
half disc of radius ``SAFETY * rho``, applied to the deflated function) for a whole grid at
once: all contour samples of all grid points are evaluated together (numpy broadcasting,
:func:`~ddecont.roots.counting.winding_numbers`), intervals are refined only where a point
needs it, and the rare point with a root on or near the axis is handed to the scalar path
(Newton onto the axis and an indented contour).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .._result import JsonResult
from ..characteristic import merge_params
from ..errors import RootCountError
from .contours import RightHalfDisc
from .counting import MIN_DISTANCE, N_INITIAL, winding_numbers
from .deflated import DeflatedFunction
from .unstable import AXIS_TOL, SAFETY, count_in_half_disc

__all__ = ["UnstableGrid", "count_unstable_grid"]


def _nan_array(values) -> np.ndarray:
    """A JSON array as an ndarray; one holding ``null`` (a non-finite float) as floats with nan."""
    a = np.asarray(values)
    return np.asarray(values, dtype=float) if a.dtype == object else a


class UnstableGrid(JsonResult):
    """Unstable-root counts on a parameter grid.

    Attributes
    ----------
    count : int ndarray
        Counts, shape of the broadcast grid; ``-1`` where not certified.
    status : object ndarray of str
        ``"ok"``, ``"on-axis"`` or the failure status.
    on_axis : dict
        ``{flat index: [(lam, k), ...]}`` for points with roots on the axis.
    rho : ndarray
    evaluations : int
        Total evaluations of ``f`` (each with ``f'``).
    grid : dict
        The broadcast grid arrays; ``fixed``: the fixed parameters.
    """

    def __init__(self, count, status, on_axis, rho, evaluations, grid, fixed, messages=None):
        self.count = np.asarray(count)
        self.status = np.asarray(status, dtype=object)
        self.on_axis = dict(on_axis)
        self.rho = np.asarray(rho)
        self.evaluations = int(evaluations)
        self.grid = {k: np.asarray(v) for k, v in grid.items()}
        self.fixed = dict(fixed)
        self.messages = dict(messages or {})

    @property
    def n_failed(self) -> int:
        return int(np.sum(self.count < 0))

    def __repr__(self):
        vals, cnt = np.unique(self.count, return_counts=True)
        hist = ", ".join(f"{v}: {c}" for v, c in zip(vals, cnt))
        return (f"UnstableGrid(shape={self.count.shape}, counts={{{hist}}}, "
                f"on_axis_points={len(self.on_axis)}, failed={self.n_failed}, "
                f"evaluations={self.evaluations})")

    def to_dict(self) -> dict:
        """Plain dict: arrays as nested lists, ``on_axis``/``messages`` keyed by the flat index
        as a string, each root as ``[[re, im], multiplicity]``."""
        c = lambda z: [z.real, z.imag]  # noqa: E731
        return {
            "count": self.count.tolist(), "status": self.status.tolist(),
            "on_axis": {str(i): [[c(z), k] for z, k in v] for i, v in self.on_axis.items()},
            "rho": self.rho.tolist(), "evaluations": self.evaluations,
            "grid": {k: v.tolist() for k, v in self.grid.items()}, "fixed": self.fixed,
            "messages": {str(k): v for k, v in self.messages.items()}}

    @classmethod
    def from_dict(cls, d: dict) -> "UnstableGrid":
        """Inverse of :meth:`to_dict` (``null`` in ``rho`` or a grid is ``nan``)."""
        d = dict(d)
        d["on_axis"] = {int(i): [(complex(*z), k) for z, k in v] for i, v in d["on_axis"].items()}
        d["messages"] = {int(k): v for k, v in d["messages"].items()}
        d["rho"] = _nan_array(d["rho"])
        d["grid"] = {k: _nan_array(v) for k, v in d["grid"].items()}
        return cls(**d)

    def plot(self, ax=None, x=None, y=None):
        """Map of the counts over the first two grid parameters."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots()
        names = list(self.grid)
        x = x or names[0]
        y = y or names[1]
        X, Y = self.grid[x], self.grid[y]
        m = ax.pcolormesh(X, Y, np.ma.masked_less(self.count, 0), shading="auto")
        plt.colorbar(m, ax=ax, label="unstable roots")
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        return ax


def count_unstable_grid(cf, grid_params: dict, *, safety: float = SAFETY,
                        axis_tol: float = AXIS_TOL, n_initial: int = N_INITIAL,
                        min_distance: float = MIN_DISTANCE, chunk: int = 2000,
                        on_failure: str = "raise", params: Mapping | None = None,
                        **fixed) -> UnstableGrid:
    """Unstable-root counts of ``cf`` over a grid of parameter values.

    Parameters
    ----------
    cf : CharacteristicFunction
    grid_params : dict of array_like
        Broadcastable arrays (e.g. from :func:`numpy.meshgrid`) of the varied
        parameters.
    on_failure : {"raise", "mark"}
        What to do with a point whose count cannot be certified: raise
        :class:`RootCountError`, or mark it with ``count = -1`` and its status.
    chunk : int
        Grid points evaluated together (memory control).
    params : mapping, optional
        Scalar values of the other parameters (any names).
    **fixed
        The same as keywords (fixed-name callers); they override ``params``.

    Returns
    -------
    UnstableGrid
    """
    if on_failure not in ("raise", "mark"):
        raise ValueError(f"on_failure must be 'raise' or 'mark', got {on_failure!r}")
    if not (np.isfinite(safety) and safety > 1):
        raise ValueError(f"safety must be a finite number > 1, got {safety!r}")
    arrays, flat = _grid_arrays(grid_params)
    fixed = merge_params(params, fixed)
    npts = arrays[0].size
    cf.param_values({**{k: 1.0 for k in flat}, **fixed})  # checks names and fixed values
    rho, neutral_vals = _bounds_and_neutral(cf, flat, fixed, npts)
    radius = safety * rho + 1e-12
    count, status, evaluations = _batch_counts(cf, flat, fixed, neutral_vals, radius, chunk,
                                               n_initial, min_distance)
    on_axis, messages = {}, {}
    for i in np.flatnonzero(count < 0):
        p = {**fixed, **{k: float(v[i]) for k, v in flat.items()}}
        nr = neutral_vals[i]
        ev = DeflatedFunction(cf, p, [(np.asarray(ln), k) for ln, k in nr])
        try:
            res = count_in_half_disc(ev, rho[i], radius[i], nr, p, axis_tol, n_initial, min_distance)
        except RootCountError as err:
            if on_failure == "raise":
                raise
            status[i] = "failed"
            messages[int(i)] = str(err)
            continue
        evaluations += res.evaluations
        count[i] = res.count
        status[i] = res.status
        if res.on_axis:
            on_axis[int(i)] = res.on_axis
    shape = arrays[0].shape
    grid = {k: a for k, a in zip(grid_params, arrays)}
    return UnstableGrid(count.reshape(shape), status.reshape(shape), on_axis,
                        rho.reshape(shape), evaluations, grid, fixed, messages)


def _grid_arrays(grid_params):
    """The broadcast grid arrays, and the same flattened ``{name: 1-d array}``."""
    if not grid_params:
        raise ValueError("grid_params is empty")
    arrays = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in grid_params.values()])
    for name, arr in zip(grid_params, arrays):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"grid parameter {name!r} has non-finite values")
    return arrays, {k: a.ravel() for k, a in zip(grid_params, arrays)}


def _bounds_and_neutral(cf, flat, fixed, npts):
    """Modulus bound ``rho`` (array) and neutral roots (list per point) at every grid point."""
    rho = np.empty(npts)
    neutral_vals = []
    for i in range(npts):
        p = {**fixed, **{k: float(v[i]) for k, v in flat.items()}}
        rho[i] = cf.modulus_bound(p)
        neutral_vals.append(cf.neutral(p))
    return rho, neutral_vals


def _batch_counts(cf, flat, fixed, neutral_vals, radius, chunk, n_initial, min_distance):
    """Counts on the plain half disc, ``chunk`` points at a time: ``(count, status, evaluations)``
    with ``count = -1`` where a point needs the scalar path."""
    npts = radius.size
    kinds = [k for _, k in neutral_vals[0]] if npts else []
    neutral_arr = [(np.array([nv[j][0] for nv in neutral_vals]), kinds[j])
                   for j in range(len(kinds))]
    count = np.full(npts, -1, dtype=int)
    status = np.full(npts, "ok", dtype=object)
    evaluations = 0
    contour = RightHalfDisc(1.0)
    for s in range(0, npts, chunk):
        sl = slice(s, min(s + chunk, npts))
        params = {**fixed, **{k: v[sl] for k, v in flat.items()}}
        ev = DeflatedFunction(cf, params, [(ln[sl], k) for ln, k in neutral_arr])
        wb = winding_numbers(ev, contour, sl.stop - sl.start, scale=radius[sl],
                             n_initial=n_initial, min_distance=min_distance)
        evaluations += int(wb.evaluations.sum())
        count[sl] = wb.count
        status[sl] = wb.status
    return count, status, evaluations

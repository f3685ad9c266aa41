"""The result of one swarm simulation: :class:`SimulationResult`."""

from __future__ import annotations

import json
import math

import numpy as np

from .._result import JsonResult
from .._json import to_jsonable
from .kernel import OBSERVABLE_COLUMNS
from .observables import GrowthFit

__all__ = ["SimulationResult", "to_jsonable"]


def _f(x):
    x = float(x)
    return x if math.isfinite(x) else None


class SimulationResult(JsonResult):
    """Outcome of :func:`ddecont.simulate.simulate`.

    Attributes
    ----------
    parameters : dict
        Everything the run used (state, a, tau, N, t_end, dt, K, steps, seed, noise, mean_field,
        m, alpha, beta, record_every, form).
    times : ndarray
        Record times.
    observables : dict of ndarray
        Columns of :data:`ddecont.simulate.kernel.OBSERVABLE_COLUMNS` (``t`` included).
    snapshots : dict
        ``{"t": (S,), "state": (S, 4, N)}``, rows ``(x, y, u, v)``.
    growth : GrowthFit
        Log-linear fit of the perturbation amplitude over the linear phase (ring: centre-of-mass
        speed ``|V|``; rotating: spread ``sqrt(<|r_i - R|^2>)``); nan for the random state.
    growth_rate, growth_rate_stderr : float
    peak_frequency : float
        Spectral peak (rad per unit time, lab frame, counter-clockwise positive) over the fit
        window: of ``X + iY`` for the rings (paper: ``omega_c = omega* - sqrt(a/m)``), of
        ``|r_j| - <|r_k|>`` for a random agent ``j`` for the rotating state (non-negative).
    final_state : str
        ``'ring'``, ``'rotating'`` or ``'other'`` (see :func:`~ddecont.simulate.observables.classify`).
    order_parameters : dict
        Medians over the final tenth of the run.
    final_configuration : ndarray (4, N)
    agent_steps_per_second : float
        ``N * steps / (time spent in the compiled kernel)``.
    diverged : bool
        The state stopped being finite (the run was cut short).
    """

    def __init__(self, *, parameters, observables, snapshots, growth, peak_frequency,
                 final_state, order_parameters, final_configuration, agent_steps_per_second,
                 wall_time, diverged=False, initial_info=None, history_bytes=0):
        self.parameters = dict(parameters)
        self.observables = {k: np.asarray(v) for k, v in observables.items()}
        self.snapshots = {"t": np.asarray(snapshots["t"], dtype=float),
                          "state": np.asarray(snapshots["state"], dtype=float)}
        self.growth = growth
        self.peak_frequency = float(peak_frequency)
        self.final_state = str(final_state)
        self.order_parameters = dict(order_parameters)
        self.final_configuration = np.asarray(final_configuration, dtype=float)
        self.agent_steps_per_second = float(agent_steps_per_second)
        self.wall_time = float(wall_time)
        self.diverged = bool(diverged)
        self.initial_info = dict(initial_info or {})
        self.history_bytes = int(history_bytes)

    @property
    def times(self):
        return self.observables["t"]

    @property
    def growth_rate(self) -> float:
        return self.growth.rate

    @property
    def growth_rate_stderr(self) -> float:
        return self.growth.stderr

    def __repr__(self):
        p = self.parameters
        return (f"SimulationResult(state={p.get('state')!r}, a={p.get('a')}, tau={p.get('tau')}, "
                f"N={p.get('N')}, t_end={p.get('t_end')}, form={p.get('form')!r}, "
                f"final_state={self.final_state!r}, growth_rate={self.growth_rate:.6g} "
                f"+/- {self.growth_rate_stderr:.2g}, peak_frequency={self.peak_frequency:.6g}, "
                f"agent_steps_per_second={self.agent_steps_per_second:.3g})")

    # ------------------------------------------------------------------ serialisation
    def to_dict(self) -> dict:
        """JSON-serialisable summary (no per-record arrays)."""
        return {
            "growth_rate": _f(self.growth_rate),
            "growth_rate_stderr": _f(self.growth_rate_stderr),
            "growth_window": [_f(x) for x in self.growth.window],
            "peak_frequency": _f(self.peak_frequency),
            "final_state": self.final_state,
            "agent_steps_per_second": _f(self.agent_steps_per_second),
            "wall_time": _f(self.wall_time),
            "diverged": self.diverged,
            "order_parameters": {k: (_f(v) if not isinstance(v, list) else [_f(x) for x in v])
                                 for k, v in self.order_parameters.items()},
            "parameters": to_jsonable(self.parameters),
            "initial_state": to_jsonable(self.initial_info),
        }

    def save(self, path) -> None:
        """Write observables, snapshots and metadata to an NPZ file (no pickles).

        Exactly ``path`` is written (no ``.npz`` is appended), atomically through
        :func:`ddecont._io.atomic_write_with`: a failure leaves no partial file.
        """
        from .._io import atomic_write_with

        meta = self.to_dict()
        meta["growth"] = self.growth.to_dict()
        arrays = {f"obs_{k}": v for k, v in self.observables.items()}
        atomic_write_with(path, lambda fh: np.savez_compressed(
            fh, meta=np.array(json.dumps(meta)), snap_t=self.snapshots["t"],
            snap_state=self.snapshots["state"], final_configuration=self.final_configuration,
            **arrays))

    @classmethod
    def load(cls, path) -> "SimulationResult":
        """Read a file written by :meth:`save`, checking it against the format.

        Raises
        ------
        ValueError
            Naming the file and what is wrong: not a regular file or too large
            (:func:`ddecont._io.check_input_file`), not an NPZ archive, truncated,
            a missing or malformed entry (``meta`` JSON object, ``snap_t`` (S,),
            ``snap_state`` (S, 4, N), ``final_configuration`` (4, N), ``obs_t``
            and the other ``obs_*`` columns, 1-D of one length).
        """
        meta, obs, snaps, final = _read_npz(path)
        try:
            g = meta.get("growth", {})
            nan = math.nan
            growth = GrowthFit(g.get("rate") if g.get("rate") is not None else nan,
                               g.get("stderr") if g.get("stderr") is not None else nan,
                               [w if w is not None else nan for w in g.get("window", [nan, nan])],
                               g.get("npoints", 0))
            pk = meta.get("peak_frequency")
            asps = meta.get("agent_steps_per_second")
            return cls(parameters=meta["parameters"], observables=obs, snapshots=snaps,
                       growth=growth, peak_frequency=nan if pk is None else pk,
                       final_state=meta["final_state"], order_parameters=meta["order_parameters"],
                       final_configuration=final,
                       agent_steps_per_second=nan if asps is None else asps,
                       wall_time=meta.get("wall_time") or nan, diverged=meta.get("diverged", False),
                       initial_info=meta.get("initial_state"))
        except (TypeError, ValueError, KeyError) as exc:
            raise ValueError(f"{path}: not a valid ddecont simulation file (bad 'meta' value: "
                             f"{type(exc).__name__}: {exc})") from None

    # ------------------------------------------------------------------ pictures
    def plot(self, ax=None):
        """Time series of the order parameters (NaN where undefined) and of the perturbation
        amplitude; see :func:`ddecont.plotting.plot_order_parameters`.  Returns the axes."""
        from ..plotting.simulation import plot_order_parameters

        return plot_order_parameters(self, ax=ax)

    def amplitude(self):
        """The perturbation amplitude drawn beside the order parameters (log scale):
        ``|V|`` of the centre-of-mass velocity for the ring states, the spread for the
        rotating state, ``None`` otherwise."""
        kind = self.parameters.get("state")
        o = self.observables
        if kind in ("ring", "ring-split"):
            return np.hypot(o["VX"], o["VY"])
        if kind == "rotating":
            return o["spread"]
        return None

    def plot_snapshot(self, index=-1, ax=None, arrow_scale=None, frame="lab"):
        """Snapshot in the x-y plane as in the paper's Fig. 1b (agents red, velocities blue) in
        the lab or co-moving frame; see :func:`ddecont.plotting.plot_snapshot`."""
        from ..plotting.simulation import plot_snapshot

        return plot_snapshot(self, index, ax=ax, frame=frame, arrow_scale=arrow_scale)


def observables_from_table(table) -> dict:
    """Split a recorded ``(rows, NCOL)`` table into named columns."""
    return {name: table[:, k].copy() for k, name in enumerate(OBSERVABLE_COLUMNS)}


def _read_npz(path):
    """Entries of a simulation file, validated (see :meth:`SimulationResult.load`)."""
    import zipfile

    from .._io import MAX_READ_BYTES, check_input_file

    check_input_file(path, what="simulation file")

    def bad(why):
        return ValueError(f"{path}: not a valid ddecont simulation file ({why})")

    try:
        with open(path, "rb") as fh:
            magic = fh.read(4)
        if magic[:2] != b"PK":
            raise bad("not an NPZ (zip) archive" if magic else "the file is empty")
        z = np.load(path, allow_pickle=False)
        if not hasattr(z, "files"):
            raise bad("a single .npy array, not an NPZ archive")
        with z:
            total = sum(i.file_size for i in z.zip.infolist())
            if total > MAX_READ_BYTES:
                raise bad(f"{total} bytes uncompressed, over the limit of {MAX_READ_BYTES}")
            for name in ("meta", "snap_t", "snap_state", "final_configuration", "obs_t"):
                if name not in z.files:
                    raise bad(f"no {name!r} entry")
            meta = json.loads(str(z["meta"][()]))
            obs = {k[4:]: z[k] for k in z.files if k.startswith("obs_")}
            snaps = {"t": z["snap_t"], "state": z["snap_state"]}
            final = z["final_configuration"]
    except (zipfile.BadZipFile, EOFError, OSError, KeyError, UnicodeDecodeError,
            RecursionError) as exc:
        raise bad(f"unreadable or truncated: {type(exc).__name__}: {exc}") from None
    except ValueError as exc:  # json errors, pickled object arrays, bad headers
        if str(exc).startswith(f"{path}:"):
            raise
        raise bad(f"{type(exc).__name__}: {exc}") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("parameters"), dict):
        raise bad("'meta' is not a JSON object with 'parameters'")
    if not isinstance(meta.get("final_state"), str) or not isinstance(
            meta.get("order_parameters"), dict):
        raise bad("'meta' lacks 'final_state' or 'order_parameters'")
    if not isinstance(meta.get("growth", {}), dict):
        raise bad("'meta.growth' is not an object")
    arrays = [("snap_t", snaps["t"]), ("snap_state", snaps["state"]),
              ("final_configuration", final)] + [(f"obs_{k}", v) for k, v in obs.items()]
    for name, arr in arrays:
        if arr.dtype.kind not in "fiu":
            raise bad(f"{name!r} holds {arr.dtype} values, not numbers")
    S = snaps["t"].shape
    if len(S) != 1 or snaps["state"].ndim != 3 or snaps["state"].shape[:2] != (S[0], 4):
        raise bad(f"snapshots of shapes {S} and {snaps['state'].shape}, expected (S,) and "
                  "(S, 4, N)")
    if final.ndim != 2 or final.shape[0] != 4:
        raise bad(f"'final_configuration' of shape {final.shape}, expected (4, N)")
    n = obs["t"].shape
    if any(v.ndim != 1 or v.shape != n for v in obs.values()):
        raise bad("the 'obs_*' columns are not 1-D arrays of one length")
    return meta, obs, snaps, final

"""The simulation driver: :func:`simulate` runs Eq. (1) from a named initial state.

See :mod:`ddecont.simulate.kernel` for the scheme (RK4, ``dt = tau/K``, Hermite history, ring
buffer) and the noise convention, :mod:`ddecont.simulate.initial` for the states and histories,
:mod:`ddecont.simulate.observables` for what is measured.
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np

from .._validation import check_finite, check_params, check_int
from . import kernel as _k
from . import limits as _limits
from .initial import PERTURBATION, initial_condition, check_n
from .observables import classify, growth_rate, linear_phase, order_parameters, peak_frequency
from .result import SimulationResult, observables_from_table

__all__ = ["simulate", "choose_steps", "DEFAULT_DT_FACTOR", "MAX_RECORDS"]

#: Default step: ``dt <= DEFAULT_DT_FACTOR * min(sqrt(m/a), m/alpha)`` (fast time scales of Eq. 1).
DEFAULT_DT_FACTOR = 0.1
#: Default record spacing is about 0.1 time units, but never more than this many records.
MAX_RECORDS = 200_000
#: Steps per kernel call (progress granularity) is about this many agent-steps.
CHUNK_AGENT_STEPS = 20_000_000
#: Saturation threshold of the linear phase, relative to the state's scale.
SATURATION = 1e-2


def choose_steps(tau, dt=None, K=None, *, a=1.0, m=1.0, alpha=1.0):
    """Return ``(K, dt)`` with ``dt = tau/K``.

    With ``K`` given it is used; with ``dt`` given ``K = ceil(tau/dt)`` (so the step used is
    ``<= dt``); otherwise ``dt <= DEFAULT_DT_FACTOR * min(sqrt(m/a), m/alpha)`` and ``K >= 4``.
    """
    if K is not None:
        K = check_int("K", K, 1)
        if dt is not None:
            dt = check_finite("dt", dt)
            if not math.isclose(dt, tau / K, rel_tol=1e-9):
                raise ValueError(f"parameters 'dt' and 'K' disagree: tau/K = {tau / K!r}, "
                                 f"dt = {dt!r} (give one of them)")
        return K, tau / K
    if dt is not None:
        dt = check_finite("dt", dt)
        if not dt > 0:
            raise ValueError(f"parameter 'dt' must be positive, got {dt!r}")
        K = max(1, math.ceil(tau / dt * (1 - 1e-12)))
        return K, tau / K
    target = DEFAULT_DT_FACTOR * min(math.sqrt(m / a), m / alpha)
    K = max(4, math.ceil(tau / target))
    return K, tau / K


def _snapshot_steps(snapshots, steps, dt):
    if snapshots is None:
        return np.array([0, steps])
    if np.isscalar(snapshots) and not isinstance(snapshots, str):
        n = check_int("snapshots", snapshots, 0)
        if n == 0:
            return np.array([steps])
        if n == 1:
            return np.array([steps])
        return np.unique(np.round(np.linspace(0, steps, n)).astype(np.int64))
    ts = np.asarray(snapshots, dtype=float).ravel()
    if not np.all(np.isfinite(ts)) or np.any(ts < 0) or np.any(ts > steps * dt * (1 + 1e-12)):
        raise ValueError(f"parameter 'snapshots': times must lie in [0, t_end], got {ts.tolist()}")
    return np.unique(np.clip(np.round(ts / dt).astype(np.int64), 0, steps))


def simulate(state, a, tau, N, t_end, dt=None, K=None, seed=0, noise=0.0, mean_field=False,
             m=1.0, alpha=1.0, beta=1.0, record_every=None, snapshots=5, *, branch=0,
             perturbation=PERTURBATION, fit_window=None, progress=None) -> SimulationResult:
    """Integrate Eq. (1) from a named state and measure it.

    Parameters
    ----------
    state : {'ring', 'ring-split', 'rotating', 'random'} or InitialCondition
        Initial state (:mod:`ddecont.simulate.initial`); history = the unperturbed state's motion.
    a, tau, m, alpha, beta : float > 0
        Coupling, delay, mass, self-propulsion, friction (Eq. 1).
    N : int >= 2
        Number of agents.
    t_end : float > 0
        Final time (rounded to a whole number of steps).
    dt, K : optional
        Step ``dt = tau/K`` (see :func:`choose_steps`).
    seed : int or None
        Seeds the perturbation, the tracked agent and the noise (independent streams).
    noise : float >= 0
        Noise intensity ``D``: ``<xi_ik(t) xi_jl(t')> = 2 D delta_ij delta_kl delta(t-t')``.
    mean_field : bool
        ``a [Rcm(t-tau) - r_i]`` (N >> 1) instead of the exact ``j != i`` sum.
    record_every : int, optional
        Steps between observable records (default: about 0.1 time units, at most
        :data:`MAX_RECORDS` records).
    snapshots : int or sequence of float
        Number of evenly spaced snapshots (including t = 0 and t_end), or their times.
    branch : int
        Branch of the rotating state (Eq. 8).
    perturbation : float
        Half-width of the uniform phase/radius perturbations (paper: 1e-5).
    fit_window : (t0, t1), optional
        Window of the growth-rate fit and spectrum; default: the second half of the linear phase
        (from t = 0 to saturation at ``SATURATION * scale``, or to the end of the run).
    progress : callable, optional
        ``progress(steps_done, steps_total)`` after every kernel call.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        Bad input (non-finite, out of range, N < 2, ...).
    StateDoesNotExist
        The rotating state does not exist at these parameters.
    """
    t_wall = time.perf_counter()
    p, N, D, seed = _check_model(a, tau, m, alpha, beta, t_end, N, noise, seed)
    g = _grid(p, N, dt, K, record_every, snapshots, bool(mean_field))
    ss_init, ss_track, ss_noise = np.random.SeedSequence(seed).spawn(3)
    ic = initial_condition(state, a=p["a"], tau=p["tau"], N=N, m=p["m"], alpha=p["alpha"],
                           beta=p["beta"], rng=np.random.default_rng(ss_init), branch=branch,
                           perturbation=perturbation)
    if ic.N != N:
        raise ValueError(f"initial condition has {ic.N} agents, N = {N}")
    track = int(np.random.default_rng(ss_track).integers(N))
    sigma = math.sqrt(2.0 * D * g.dt) / p["m"]
    run = _Integration(ic, p, g, bool(mean_field), sigma, np.random.default_rng(ss_noise), track)
    run.advance(progress)

    obs = observables_from_table(run.table[:run.row])
    params = run.parameters(seed=seed, noise=D, perturbation=perturbation)
    growth, peak = _measure(ic, obs, p, fit_window)
    final = "other" if not run.ok else classify(obs)
    asps = N * run.step / run.kernel_time if run.kernel_time > 0 else math.nan
    return SimulationResult(
        parameters=params, observables=obs,
        snapshots={"t": np.array(run.snaps_t),
                   "state": np.array(run.snaps_s).reshape(-1, 4, N)},
        growth=growth, peak_frequency=peak, final_state=final,
        order_parameters=order_parameters(obs), final_configuration=run.st,
        agent_steps_per_second=asps, wall_time=time.perf_counter() - t_wall,
        diverged=not run.ok, initial_info=ic.info,
        history_bytes=run.hist.nbytes + run.cm_hist.nbytes)


def _check_model(a, tau, m, alpha, beta, t_end, N, noise, seed):
    """Checked ``(params, N, D, seed)``; the message of a bad one names it."""
    p = check_params(a=a, tau=tau, m=m, alpha=alpha, beta=beta, t_end=t_end)
    N = check_n(N)
    D = check_finite("noise", noise)
    if D < 0:
        raise ValueError(f"parameter 'noise' must be >= 0, got {D!r}")
    if seed is not None:
        seed = check_int("seed", seed, 0)
    return p, N, D, seed


class _Grid(NamedTuple):
    """The time grid of a run: ``dt = tau/K``, ``steps`` steps, records every ``record_every``
    steps, snapshots at the steps ``snap_steps``."""
    K: int
    dt: float
    steps: int
    record_every: int
    snap_steps: np.ndarray


def _grid(p, N, dt, K, record_every, snapshots, mean_field) -> _Grid:
    """The run's :class:`_Grid`, within the simulator's bounds (:mod:`.limits`)."""
    K, dt = choose_steps(p["tau"], dt, K, a=p["a"], m=p["m"], alpha=p["alpha"])
    _limits.check_steps(p["t_end"] / dt, t_end=p["t_end"], dt=dt)  # before rounding: may be inf
    steps = max(1, int(math.ceil(p["t_end"] / dt - 1e-9)))
    if record_every is None:
        record_every = max(1, int(round(0.1 / dt)), math.ceil(steps / MAX_RECORDS))
    record_every = check_int("record_every", record_every, 1)
    n_snap = (check_int("snapshots", snapshots, 0) if np.isscalar(snapshots)
              and not isinstance(snapshots, str) else
              2 if snapshots is None else len(np.atleast_1d(np.asarray(snapshots, dtype=object))))
    _limits.check_run(N=N, K=K, steps=steps, record_every=record_every, n_snapshots=n_snap,
                      mean_field=mean_field, tau=p["tau"], dt=dt, t_end=p["t_end"],
                      ncol=_k.NCOL)
    return _Grid(K, dt, steps, record_every, _snapshot_steps(snapshots, steps, dt))


class _Integration:
    """The state, history ring buffers and observable table of one run, advanced by the kernel.

    History on the grid ``t_{-K} .. t_0``: slot ``s`` holds step ``s - K``; slot ``K`` holds the
    left limit at 0 (the unperturbed motion) until step ``K``, when the perturbed initial state
    replaces it (:meth:`advance`).
    """

    def __init__(self, ic, p, g, mean_field, sigma, rng, track):
        self.ic, self.p, self.g, self.mean_field = ic, p, g, mean_field
        self.sigma, self.rng, self.track = sigma, rng, track
        H = np.ascontiguousarray(ic.history(g.dt * np.arange(-g.K, 1)))
        self.cm_hist = np.ascontiguousarray(H.mean(axis=2))
        self.hist = H if not mean_field else np.zeros((1, 4, 1))
        self.head = g.K
        self.st = ic.state.copy()
        self.table = np.full((g.steps // g.record_every + 1, _k.NCOL), np.nan)
        _k.observe(self.st, 0.0, track, self.table[0])
        self.row, self.step, self.kernel_time, self.ok = 1, 0, 0.0, True
        self.snaps_t, self.snaps_s = [], []

    def parameters(self, **extra) -> dict:
        """``SimulationResult.parameters``: the run's model, grid and form, plus ``extra``."""
        p, g, mf = self.p, self.g, self.mean_field
        out = {"state": self.ic.kind, "a": p["a"], "tau": p["tau"], "N": self.st.shape[1],
               "t_end": g.steps * g.dt, "dt": g.dt, "K": g.K, "steps": g.steps,
               "seed": extra["seed"], "noise": extra["noise"], "mean_field": mf,
               "form": "mean-field" if mf else "exact", "m": p["m"], "alpha": p["alpha"],
               "beta": p["beta"], "record_every": g.record_every,
               "perturbation": extra["perturbation"], "tracked_agent": self.track}
        return out

    def _kernel(self, n):
        p, g = self.p, self.g
        args = (self.head, self.step, n, g.dt, p["a"], p["alpha"], p["beta"], p["m"], self.sigma,
                self.rng, g.record_every, self.table, self.row, self.track)
        if self.mean_field:
            return _k.advance_mean_field(self.st, self.cm_hist, *args)
        return _k.advance_exact(self.st, self.hist, self.cm_hist, *args)

    def advance(self, progress=None):
        """Run to ``g.steps`` (or until the state stops being finite), taking the snapshots."""
        g = self.g
        self._kernel(0)  # compile / load from cache outside the timed region
        snap = set(g.snap_steps.tolist())
        stops = sorted(snap | {g.steps} | ({g.K} if g.K < g.steps else set()))
        if 0 in snap:
            self.snaps_t.append(0.0)
            self.snaps_s.append(self.st.copy())
        chunk = max(1, CHUNK_AGENT_STEPS // self.st.shape[1])
        for stop in stops:
            while self.step < stop and self.ok:
                t0 = time.perf_counter()
                self.head, done, self.row, self.ok = self._kernel(min(stop - self.step, chunk))
                self.kernel_time += time.perf_counter() - t0
                self.step += done
                if progress is not None:
                    progress(self.step, g.steps)
            if not self.ok:
                break
            if self.step == g.K:
                # From step K on the delayed stage-1 value is the right limit at t = 0: the
                # perturbed initial state replaces the history's left limit in its slot.
                s0 = (self.head + 1) % (g.K + 1)
                self.cm_hist[s0] = self.ic.state.mean(axis=1)
                if not self.mean_field:
                    self.hist[s0] = self.ic.state
            if self.step in snap and self.step > 0:
                self.snaps_t.append(self.step * g.dt)
                self.snaps_s.append(self.st.copy())


def _measure(ic, obs, p, fit_window):
    """Growth fit and peak frequency for the state kind (see SimulationResult)."""
    t = obs["t"]
    z_cm = obs["X"] + 1j * obs["Y"]
    if ic.kind in ("ring", "ring-split"):
        amp = np.hypot(obs["VX"], obs["VY"])       # |R'|: blind to the neutral translation
        scale = math.sqrt(p["alpha"] / p["beta"])  # free speed
        signal = z_cm
    elif ic.kind == "rotating":
        amp = obs["spread"]                          # modes with sum_j A_j = sum_j B_j = 0
        scale = ic.scale
        signal = obs["agent_radius_dev"]
    else:
        half = t.size // 2
        from .observables import GrowthFit
        w = (t[half], t[-1]) if t.size else (math.nan, math.nan)
        pk = peak_frequency(t[half:], z_cm[half:]) if t.size - half >= 4 else math.nan
        return GrowthFit(math.nan, math.nan, w, 0), pk
    if fit_window is None:
        k0, k1 = linear_phase(t, amp, scale, saturation=SATURATION)
        k1 = max(k1, k0 + 1)
        kh = k0 + (k1 - k0) // 2
        fit_window = (t[kh], t[k1 - 1])
    g = growth_rate(t, amp, scale, window=fit_window)
    sel = (t >= fit_window[0]) & (t <= fit_window[1])
    pk = peak_frequency(t[sel], signal[sel]) if sel.sum() >= 4 else math.nan
    return g, pk

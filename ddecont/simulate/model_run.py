"""Simulation of any :class:`~ddecont.models.file.DDEModel`: :func:`simulate_model`.

The model ``x'(t) = F(x(t), x(t - tau_1), ..., x(t - tau_m); p)`` is integrated by the
engine's generic integrator :func:`ddecont.periodic.integrate.integrate` (classical RK4 with
step ``dt <= min tau_k``, delayed values from the cubic Hermite interpolant of the stored
solution; global error ``O(dt^4)``) from a constant history

.. math:: x(t) = x_0 + \\varepsilon u, \\qquad t \\le 0,

``x_0`` the model's equilibrium ``x*`` (or the values given in ``initial``) and ``u`` uniform
in ``[-1, 1]^n`` from ``seed`` (``epsilon = perturbation``).  The swarm of Hindes et al. has
its own fast kernel (:func:`ddecont.simulate.simulate`), a special case of this path: with
identical agents it reproduces ``examples/models/swarm_meanfield.toml`` integrated here to
round-off (``tests/test_simulate_model.py``).

Measured: the leading exponent ``lam`` of the deviation ``y(t) = x(t) - x*`` over the
second half of its linear phase (from ``t = 0`` until the size of the state, the sup-norm of
the segment ``y(s), t - max tau <= s <= t``, exceeds ``1e-2 max(1, max|x*|)`` or falls to
round-off, :func:`ddecont.simulate.observables.linear_phase`), by linear prediction
of order two (Prony): the samples ``y_k = y(k Delta)`` of one mode pair obey
``y_{k+2} = a y_{k+1} + b y_k`` for every component, ``(a, b)`` from least squares, and
``lam = log(z) / Delta`` for the root ``z`` of ``z^2 = a z + b`` of largest modulus.
``growth_rate = Re lam`` and ``frequency = |Im lam|`` are what the rightmost characteristic
root predicts (``ddecont stability --model``) once the faster modes have died out.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._json import to_jsonable
from .._result import JsonResult
from .._validation import check_finite, check_int, check_params
from .observables import linear_phase

__all__ = ["simulate_model", "ModelSimulation", "DEFAULT_PERTURBATION", "MAX_MODEL_STEPS"]

#: Half-width of the default perturbation of the history.
DEFAULT_PERTURBATION = 1e-6
#: Most RK4 steps of one run (the integrator is numpy, about 0.4 ms a step).
MAX_MODEL_STEPS = 200_000
#: Default step: ``dt = min tau / K <= STEP_FACTOR / max(1, sum_k |A_k|)``.
STEP_FACTOR = 0.05
#: End of the linear phase, relative to ``max(1, max|x*|)`` (as the swarm's runs).
SATURATION = 1e-2


class ModelSimulation(JsonResult):
    """Outcome of :func:`simulate_model`.

    Attributes
    ----------
    model : str
    variables : tuple of str
    parameters, equilibrium, history, final : dict
        ``{name: value}``; ``history`` is the constant ``x(t), t <= 0``.
    t, x : ndarray
        The grid from ``-max tau`` to ``t_end`` and the solution on it (``(len(t), n)``).
    growth_rate, frequency : float
        ``Re lam`` and ``|Im lam|`` of the leading exponent (module doc); ``nan`` where the
        window is too short or the fit failed (``message`` says why).
    growth_window : (float, float)
    fit_residual : float
        RMS of the linear-prediction residual relative to the RMS of the samples.
    diverged : bool
        The solution stopped being finite (cut there; ``final`` is the last finite state, at
        ``t_reached`` in the JSON).
    run : dict
        ``t_end``, ``dt``, ``steps``, ``seed``, ``perturbation``, ``wall_time``.
    """

    def __init__(self, model, variables, parameters, equilibrium, history, t, x, fit, diverged,
                 run):
        self.model, self.variables = model, tuple(variables)
        self.parameters, self.equilibrium = dict(parameters), dict(equilibrium)
        self.history, self.t, self.x = dict(history), t, x
        self.final = {v: float(x[-1, j]) for j, v in enumerate(self.variables)}
        self.growth_rate, self.frequency = fit["growth_rate"], fit["frequency"]
        self.growth_window, self.fit_residual = fit["window"], fit["residual"]
        self.message = fit["message"]
        self.diverged, self.run = bool(diverged), dict(run)

    def to_dict(self) -> dict:
        """The ``ddecont simulate --model FILE --json`` object."""
        return to_jsonable({
            "model": self.model, "variables": list(self.variables),
            "parameters": self.parameters, "equilibrium": self.equilibrium,
            "history": self.history, "final": self.final,
            "growth_rate": self.growth_rate, "frequency": self.frequency,
            "growth_window": list(self.growth_window), "fit_residual": self.fit_residual,
            "diverged": self.diverged, "t_reached": float(self.t[-1]) if self.t.size else 0.0,
            "message": self.message, **self.run})

    def save(self, path) -> None:
        """Write ``t``, ``x`` and the :meth:`to_dict` metadata (``meta``, JSON) to an NPZ file,
        atomically (:func:`ddecont._io.atomic_write_with`); exactly ``path`` is written."""
        import json

        from .._io import atomic_write_with

        meta = json.dumps(self.to_dict(), allow_nan=False)
        atomic_write_with(path, lambda fh: np.savez_compressed(
            fh, meta=np.array(meta), t=self.t, x=self.x, variables=np.array(self.variables)))

    def __repr__(self):
        return (f"ModelSimulation(model={self.model!r}, t_end={self.run['t_end']:g}, "
                f"growth_rate={self.growth_rate:.6g}, frequency={self.frequency:.6g}, "
                f"diverged={self.diverged})")


def simulate_model(model, params=None, *, t_end, dt=None, perturbation=DEFAULT_PERTURBATION,
                   seed=0, initial=None, fit_window=None) -> ModelSimulation:
    """Integrate ``model`` from a constant history near its equilibrium (module doc).

    Parameters
    ----------
    model : DDEModel
    params : mapping, optional
        ``{name: value}`` of model parameters (defaults filled).
    t_end : float > 0
    dt : float, optional
        Step, at most the smallest delay; default ``min tau / K`` with ``K`` the smallest
        integer making ``dt <= STEP_FACTOR / max(1, sum_k ||A_k||)`` (``A_k`` the
        linearisation at the equilibrium), so that the breaking points ``t = j min tau`` lie on
        the grid.
    perturbation : float >= 0
        Half-width of the uniform perturbation of the history.
    seed : int >= 0
    initial : mapping, optional
        ``{variable: value}``: the history's constant instead of the equilibrium value.
    fit_window : (t0, t1), optional
        Window of the exponent fit (default: the second half of the linear phase).

    Returns
    -------
    ModelSimulation

    Raises
    ------
    ValueError
        Bad input (the message names it), or more than :data:`MAX_MODEL_STEPS` steps.
    """
    from ..models.vector_field import vector_field
    from ..periodic.integrate import integrate

    wall = time.perf_counter()
    vf = vector_field(model)
    p = vf.parameter_vector(dict(params or {}))
    t_end = check_params(t_end=t_end)["t_end"]
    eps = check_finite("perturbation", perturbation)
    if eps < 0:
        raise ValueError(f"parameter 'perturbation' must be >= 0, got {eps!r}")
    seed = check_int("seed", seed, 0)
    xeq = vf.equilibrium(p)
    dt = _step(vf, p, xeq, dt)
    steps = math.ceil(t_end / dt - 1e-9)
    if steps > MAX_MODEL_STEPS:
        raise ValueError(f"parameter 't_end' = {t_end:g} needs {steps} steps of dt = {dt:.3g}, "
                         f"over the limit of {MAX_MODEL_STEPS}")
    x0 = _history(vf, xeq, initial)
    x0 = x0 + eps * np.random.default_rng(seed).uniform(-1.0, 1.0, vf.n)
    with np.errstate(all="ignore"):
        traj = integrate(vf, p, x0, t_end, dt)
    t, x = traj.t, traj.x
    bad = np.flatnonzero(~np.all(np.isfinite(x), axis=1))
    diverged = bad.size > 0
    if diverged:
        t, x = t[:bad[0]], x[:bad[0]]
    fit = leading_exponent(t, x - xeq[None, :], max(1.0, float(np.max(np.abs(xeq)))), vf, p,
                           xeq, fit_window)
    names = vf.variables
    run = {"t_end": float(steps * dt), "dt": float(dt), "steps": int(steps), "seed": seed,
           "perturbation": eps, "wall_time": time.perf_counter() - wall}
    return ModelSimulation(model.name, names, dict(zip(vf.parameters, map(float, p))),
                           dict(zip(names, map(float, xeq))), dict(zip(names, map(float, x0))),
                           t, x, fit, diverged, run)


def _linear_scale(vf, p, xeq) -> float:
    """``sum_k ||A_k||_2`` of the linearisation at ``xeq``: a bound of the fast rates."""
    return float(sum(np.linalg.norm(a, 2) for a in vf.linearisation(xeq, p)))


def _step(vf, p, xeq, dt) -> float:
    tau_min = float(np.min(vf.delays(p)))
    if dt is not None:
        dt = check_finite("dt", dt)
        if not 0 < dt <= tau_min:
            raise ValueError(f"parameter 'dt' must be in (0, min delay = {tau_min:g}], got {dt!r}")
        return dt
    target = STEP_FACTOR / max(1.0, _linear_scale(vf, p, xeq))
    return tau_min / max(1, math.ceil(tau_min / target))


def _history(vf, xeq, initial) -> np.ndarray:
    x0 = np.array(xeq, dtype=float)
    for name, value in dict(initial or {}).items():
        if name not in vf.variables:
            raise ValueError(f"initial value for {name!r}: not a variable of the model "
                             f"({', '.join(vf.variables)})")
        x0[vf.variables.index(name)] = check_finite(name, value)
    return x0


def segment_norm(t, Y, tau_max) -> np.ndarray:
    """``max |Y(s)|`` over ``s in [t_k - tau_max, t_k]`` (max norm): the size of the DDE's
    state, the solution segment, at every ``t_k``.  Unlike ``|Y(t_k)|`` it does not pass
    through zero with an oscillating mode."""
    a = np.max(np.abs(Y), axis=1) if Y.size else np.zeros(0)
    if a.size < 2:
        return a
    w = min(a.size, max(1, int(round(tau_max / (t[1] - t[0])))) + 1)
    run = np.lib.stride_tricks.sliding_window_view(a, w).max(axis=1)
    return np.concatenate([np.maximum.accumulate(a[:w - 1]), run])


def leading_exponent(t, Y, scale, vf, p, xeq, window=None) -> dict:
    """``lam`` of the deviation ``Y`` (``(len(t), n)``) by order-two linear prediction.

    Returns ``{"growth_rate", "frequency", "window", "residual", "message"}`` (module doc);
    the samples are ``Delta = s dt`` apart, ``s`` making ``Delta`` about
    ``0.5 / max(1, sum_k ||A_k||)`` (a few samples per fastest oscillation).
    """
    nan = {"growth_rate": math.nan, "frequency": math.nan, "residual": math.nan}
    sel0 = t >= 0
    amp = segment_norm(t, Y, float(np.max(vf.delays(p))))[sel0]
    t, Y = t[sel0], Y[sel0]
    if window is None:
        k0, k1 = linear_phase(t, amp, scale, saturation=SATURATION)
        if k1 - k0 < 8:
            return dict(nan, window=(math.nan, math.nan),
                        message="no linear phase to fit (the deviation saturates or decays to "
                                "round-off at once)")
        window = (t[k0 + (k1 - k0) // 2], t[k1 - 1])
    sel = (t >= window[0]) & (t <= window[1])
    dt = t[1] - t[0] if t.size > 1 else math.nan
    stride = max(1, int(0.5 / max(1.0, _linear_scale(vf, p, xeq)) / dt))
    Ys = Y[sel][::stride]
    if len(Ys) < 8:
        return dict(nan, window=tuple(window), message="fit window too short (under 8 samples)")
    Ys = Ys / np.max(np.abs(Ys), axis=0, where=np.ones_like(Ys, bool), initial=1e-300)
    A = np.concatenate([np.column_stack([Ys[1:-1, j], Ys[:-2, j]]) for j in range(Ys.shape[1])])
    b = np.concatenate([Ys[2:, j] for j in range(Ys.shape[1])])
    (ca, cb), *_ = np.linalg.lstsq(A, b, rcond=None)
    resid = float(np.sqrt(np.mean((A @ [ca, cb] - b) ** 2) / max(np.mean(b ** 2), 1e-300)))
    z = np.roots([1.0, -ca, -cb]).astype(complex)
    z = z[np.argmax(np.abs(z))]
    if not abs(z) > 0:
        return dict(nan, window=tuple(window), message="linear prediction failed (root 0)")
    lam = np.log(z) / (stride * dt)
    return {"growth_rate": float(lam.real), "frequency": float(abs(lam.imag)),
            "window": (float(window[0]), float(window[1])), "residual": resid, "message": ""}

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
second half of its linear phase: the longest stretch of ``t >= 0`` where the size of the state,
the sup-norm of the segment ``y(s), t - max tau <= s <= t``, lies between ``FLOOR = 1e-11`` (a
decay down to round-off) and ``SATURATION = 1e-4`` times ``max(1, max|x*|)`` (from ``t = 0``
for a small perturbation; the nonlinear terms bias the fit by about the relative size of the
deviation, which the default perturbation ``1e-6`` keeps two decades below the bound), by
linear prediction of order two (Prony): the samples ``y_k = y(k Delta)`` of one mode pair obey
``y_{k+2} = a y_{k+1} + b y_k`` for every component, ``(a, b)`` from least squares, and
``lam = log(z) / Delta`` for the root ``z`` of ``z^2 = a z + b`` of largest modulus (a
translation-invariant variable, whose neutral root 0 is a constant, enters differenced).
``growth_rate = Re lam`` and ``frequency = |Im lam|`` are what the rightmost characteristic
root predicts (``ddecont stability --model``) once the faster modes have died out.
``growth_rate_error`` and ``frequency_error`` are estimates, not bounds: the difference of the
fits on the two halves of the window (faster modes, onset of the nonlinear terms) plus ``16/15``
of the change when the run up to the window's end is repeated at half the step (the RK4 error,
Richardson).
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._json import to_jsonable
from .._result import JsonResult
from .._validation import check_finite, check_int, check_params

__all__ = ["simulate_model", "ModelSimulation", "DEFAULT_PERTURBATION", "MAX_MODEL_STEPS"]

#: Half-width of the default perturbation of the history.
DEFAULT_PERTURBATION = 1e-6
#: Most RK4 steps of one run (the integrator is numpy, about 25 us a step).
MAX_MODEL_STEPS = 200_000
#: Default step: ``dt = min tau / K <= STEP_FACTOR / max(1, sum_k |A_k|)``.
STEP_FACTOR = 0.05
#: Bound of the linear phase, relative to ``max(1, max|x*|)``: two decades above the default
#: perturbation (at ``1e-2``, as the swarm's runs, the fit took in the weakly nonlinear phase).
SATURATION = 1e-4
#: Below ``FLOOR max(1, max|x*|)`` a decaying deviation is round-off.
FLOOR = 1e-11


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
    growth_rate_error, frequency_error : float
        Estimated errors: the difference of the fits on the two halves of the window plus ``16/15`` of the change when the run is repeated at ``dt / 2``.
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
        self.growth_rate_error = fit["growth_rate_error"]
        self.frequency_error = fit["frequency_error"]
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
            "growth_rate_error": self.growth_rate_error, "frequency_error": self.frequency_error,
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
        Window of the exponent fit (default: the second half of the linear phase, module
        doc).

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
    scale = max(1.0, float(np.max(np.abs(xeq))))
    fit = leading_exponent(t, x - xeq[None, :], scale, vf, p, xeq, fit_window)
    if math.isfinite(fit["growth_rate"]):
        _add_step_error(fit, vf, p, x0, xeq, scale, dt, float(t[-1]))
    names = vf.variables
    run = {"t_end": float(steps * dt), "dt": float(dt), "steps": int(steps), "seed": seed,
           "perturbation": eps, "wall_time": time.perf_counter() - wall}
    return ModelSimulation(model.name, names, dict(zip(vf.parameters, map(float, p))),
                           dict(zip(names, map(float, xeq))), dict(zip(names, map(float, x0))),
                           t, x, fit, diverged, run)


def _add_step_error(fit, vf, p, x0, xeq, scale, dt, t_last) -> None:
    """Add to ``fit``'s errors the change of ``lam`` when the run up to the end of the window
    is repeated at ``dt / 2`` and fitted on the same samples: ``16/15`` of it is the RK4
    discretisation error of ``lam`` at ``dt`` (``O(dt^4)``, Richardson)."""
    from ..periodic.integrate import integrate

    with np.errstate(all="ignore"):
        fine = integrate(vf, p, x0, min(fit["window"][1], t_last), dt / 2)
    again = leading_exponent(fine.t, fine.x - xeq[None, :], scale, vf, p, xeq, fit["window"],
                             stride=2 * fit["stride"])
    for key in ("growth_rate", "frequency"):
        d = abs(again[key] - fit[key]) * 16 / 15
        fit[key + "_error"] = fit[key + "_error"] + d if math.isfinite(d) else math.inf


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


def leading_exponent(t, Y, scale, vf, p, xeq, window=None, stride=None) -> dict:
    """``lam`` of the deviation ``Y`` (``(len(t), n)``) by order-two linear prediction.

    Returns ``{"growth_rate", "frequency", "growth_rate_error", "frequency_error", "window",
    "residual", "message"}`` (module doc); the samples are ``Delta = s dt`` apart, ``s`` making
    ``Delta`` about ``0.5 / max(1, sum_k ||A_k||)`` (a few samples per fastest oscillation)
    unless ``stride`` gives ``s``.  A variable along which the model is translation invariant
    (``vf.translations``) carries the neutral mode ``c e_j`` (root 0), a constant: its samples
    are differenced first (``z^k`` stays ``z^k`` up to a factor ``z - 1``).  The errors here are
    the differences of ``Re lam`` and ``|Im lam|`` fitted on the two halves of the window (faster modes dying out in the first half, the nonlinear terms growing in the
    second, and round-off all move it); ``"stride"`` is ``s``.
    """
    nan = {"growth_rate": math.nan, "frequency": math.nan, "growth_rate_error": math.nan,
           "frequency_error": math.nan, "residual": math.nan}
    sel0 = t >= 0
    amp = segment_norm(t, Y, float(np.max(vf.delays(p))))[sel0]
    t, Y = t[sel0], Y[sel0]
    if window is None:
        window, why = _linear_window(t, amp, scale)
        if window is None:
            return dict(nan, window=(math.nan, math.nan), message=why)
    sel = (t >= window[0]) & (t <= window[1])
    dt = t[1] - t[0] if t.size > 1 else math.nan
    if stride is None:
        stride = max(1, int(0.5 / max(1.0, _linear_scale(vf, p, xeq)) / dt))
    Ys = Y[sel][::stride]
    if vf.translations:       # a neutral shift c e_j (the root 0) is a constant: difference it
        Ys = np.concatenate([Ys[1:], np.diff(Ys, axis=0)], axis=1)[:, _diffed(vf)]
    if len(Ys) < 8:
        return dict(nan, window=tuple(window), message="fit window too short (under 8 samples)")
    lam, resid = _prony(Ys)
    halves = [_prony(Ys[:len(Ys) // 2])[0], _prony(Ys[len(Ys) // 2:])[0]]
    if not all(np.isfinite([lam, *halves])):
        return dict(nan, window=tuple(window), message="linear prediction failed (root 0)")
    lam, halves = lam / (stride * dt), [h / (stride * dt) for h in halves]
    return {"growth_rate": float(lam.real), "frequency": float(abs(lam.imag)),
            "growth_rate_error": abs(halves[0].real - halves[1].real),
            "frequency_error": abs(abs(halves[0].imag) - abs(halves[1].imag)),
            "window": (float(window[0]), float(window[1])), "residual": resid, "message": "",
            "stride": stride}


def _diffed(vf) -> list:
    """Columns of ``[Y[1:], diff(Y)]`` keeping the differences of the translation variables."""
    return [j + vf.n * (j in vf.translations) for j in range(vf.n)]


def _linear_window(t, amp, scale):
    """The default fit window: the second half of the linear phase, the longest stretch of
    records with ``FLOOR * scale <= amp <= SATURATION * scale`` (from ``t = 0`` for a small
    perturbation; after it has decayed below the bound for a large one); ``(window, None)`` or
    ``(None, why)``."""
    ok = np.isfinite(amp) & (amp <= SATURATION * scale) & (amp >= FLOOR * scale)
    if not np.any(amp <= SATURATION * scale):
        return None, (f"no linear phase to fit: the deviation exceeds {SATURATION:g} of the "
                      f"state's scale ({scale:g}) throughout; a smaller perturbation is needed")
    edges = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
    runs = edges.reshape(-1, 2)
    k0, k1 = runs[np.argmax(runs[:, 1] - runs[:, 0])] if runs.size else (0, 0)
    if k1 - k0 < 8:
        return None, ("no linear phase to fit (the deviation saturates or decays to round-off "
                      "at once)")
    return (t[k0 + (k1 - k0) // 2], t[k1 - 1]), None


def _prony(Ys):
    """``(log z, residual)`` of the order-two linear prediction of the samples ``Ys`` (module
    doc), ``z`` the root of largest modulus (``nan`` where it is 0)."""
    Ys = Ys / np.max(np.abs(Ys), axis=0, where=np.ones_like(Ys, bool), initial=1e-300)
    A = np.concatenate([np.column_stack([Ys[1:-1, j], Ys[:-2, j]]) for j in range(Ys.shape[1])])
    b = np.concatenate([Ys[2:, j] for j in range(Ys.shape[1])])
    (ca, cb), *_ = np.linalg.lstsq(A, b, rcond=None)
    resid = float(np.sqrt(np.mean((A @ [ca, cb] - b) ** 2) / max(np.mean(b ** 2), 1e-300)))
    z = np.roots([1.0, -ca, -cb]).astype(complex)
    z = z[np.argmax(np.abs(z))]
    return (np.log(z) if abs(z) > 0 else complex(math.nan, math.nan)), resid

"""Initial states and initial histories for simulations of Eq. (1).

Every builder returns an :class:`InitialCondition`: the (perturbed) state at ``t = 0`` and the
*unperturbed* state's own motion on ``[-tau, 0]`` (the ring rotating, the rotating state's
centre of mass moving on its circle, the random swarm moving ballistically), evaluated on the
integration grid.  The history is therefore smooth; the perturbation is a jump at ``t = 0``
which the integrator treats as such (left limit for ``t < 0``, right limit afterwards).

Conventions: positions and velocities in the lab frame, counter-clockwise rotation positive,
polar form ``r_j = rho_j (cos phi_j, sin phi_j)``.

Perturbation (paper's protocol, Sec. II A): independent uniform ``A_j`` (phase) and ``B_j``
(radius) in ``[-eps, eps]``, ``eps = 1e-5``, applied as ``phi_j -> phi_j + A_j``,
``rho_j -> rho_j + B_j`` with ``A_j' = B_j' = 0`` (velocity ``rho_j phi_j'`` tangent).
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import check_finite, check_params
from ..models.swarm.states import ring_state, rotating_state

__all__ = ["InitialCondition", "STATES", "ring_initial", "ring_split_initial",
           "rotating_initial", "random_initial", "initial_condition", "PERTURBATION"]

#: Half-width of the uniform perturbations of A_j and B_j (paper: 1e-5).
PERTURBATION = 1e-5

STATES = ("ring", "ring-split", "rotating", "random")


class InitialCondition:
    """Initial state and history of a swarm simulation.

    Attributes
    ----------
    state : ndarray, shape (4, N)
        ``(x, y, u, v)`` at ``t = 0`` (perturbed).
    history : callable
        ``history(t)`` for an array ``t`` in ``[-tau, 0]`` returns ``(len(t), 4, N)``: the
        unperturbed motion (left limit at ``t = 0``).
    kind : str
        One of :data:`STATES`.
    scale : float
        Length scale of the state (ring radius, rotating-state radius, spread of the random swarm),
        used to decide when perturbations have saturated.
    info : dict
        State parameters (radius, angular velocity, ...).
    """

    def __init__(self, state, history, kind, scale, info):
        self.state = np.ascontiguousarray(state, dtype=float)
        self.history = history
        self.kind = kind
        self.scale = float(scale)
        self.info = dict(info)

    @property
    def N(self) -> int:
        return self.state.shape[1]

    def __repr__(self):
        return f"InitialCondition(kind={self.kind!r}, N={self.N}, info={self.info})"


def check_n(N) -> int:
    if isinstance(N, bool) or not float(N).is_integer():
        raise ValueError(f"parameter 'N' must be an integer >= 2, got {N!r}")
    N = int(N)
    if N < 2:
        raise ValueError(f"parameter 'N' must be an integer >= 2 (agents), got {N}")
    return N


def _check_eps(eps) -> float:
    eps = check_finite("perturbation", eps)
    if eps < 0:
        raise ValueError(f"parameter 'perturbation' must be >= 0, got {eps!r}")
    return eps


def _circular(rho, phase0, omega, t):
    """Uniform circular motion ``rho e^{i(phase0 + omega t)}``: returns (len(t), 4, N)."""
    t = np.asarray(t, dtype=float)[:, None]
    ph = phase0[None, :] + omega[None, :] * t
    out = np.empty((t.shape[0], 4, phase0.size))
    out[:, 0] = rho * np.cos(ph)
    out[:, 1] = rho * np.sin(ph)
    out[:, 2] = -rho * omega * np.sin(ph)
    out[:, 3] = rho * omega * np.cos(ph)
    return out


def _perturbed_circular(rho, phase0, omega, A, B):
    """State at t = 0 of ``(rho + B) e^{i(phase0 + A + omega t)}``, velocity tangent."""
    rr = rho + B
    ph = phase0 + A
    return np.stack([rr * np.cos(ph), rr * np.sin(ph),
                     -rr * omega * np.sin(ph), rr * omega * np.cos(ph)])


def _perturbations(rng, N, eps):
    A = rng.uniform(-eps, eps, N) if eps > 0 else np.zeros(N)
    B = rng.uniform(-eps, eps, N) if eps > 0 else np.zeros(N)
    return A, B


def ring_initial(*, a, tau, N, m=1.0, alpha=1.0, beta=1.0, rng=None,
                 perturbation=PERTURBATION) -> InitialCondition:
    """Ring (milling) state, Eq. (7), all agents counter-clockwise.

    ``rho_j = sqrt(m alpha/(beta a))``, ``phi_j = 2 pi (j-1)/N + sqrt(a/m) t``; history: the ring
    rotating on ``[-tau, 0]``; state at 0 perturbed by ``A_j, B_j``.
    """
    N = check_n(N)
    rs = ring_state(a=a, tau=tau, m=m, alpha=alpha, beta=beta)
    rng = np.random.default_rng(rng)
    eps = _check_eps(perturbation)
    phase0 = 2.0 * np.pi * np.arange(N) / N
    omega = np.full(N, rs.angular_velocity)
    A, B = _perturbations(rng, N, eps)
    state = _perturbed_circular(rs.radius, phase0, omega, A, B)
    return InitialCondition(state, lambda t: _circular(rs.radius, phase0, omega, t), "ring",
                            rs.radius, {"radius": rs.radius,
                                        "angular_velocity": rs.angular_velocity})


def ring_split_initial(*, a, tau, N, m=1.0, alpha=1.0, beta=1.0, rng=None,
                       perturbation=PERTURBATION) -> InitialCondition:
    """Ring with half the agents counter-rotating (paper Sec. II A, Fig. 1a squares).

    Agents ``0 .. ceil(N/2)-1`` rotate counter-clockwise (``+sqrt(a/m)``), the others clockwise
    (``-sqrt(a/m)``).  In the N >> 1 limit (centre of mass at rest) Eq. (7)'s radius
    ``sqrt(m alpha/(beta a))`` does not depend on the direction, so the concentric ring has the
    same radius.  Each sub-ring is uniformly spaced; the clockwise one is staggered by half its
    spacing so that no two agents start at the same point.
    """
    N = check_n(N)
    rs = ring_state(a=a, tau=tau, m=m, alpha=alpha, beta=beta)
    rng = np.random.default_rng(rng)
    eps = _check_eps(perturbation)
    n_plus = (N + 1) // 2
    n_minus = N - n_plus
    phase0 = np.concatenate([2 * np.pi * np.arange(n_plus) / n_plus,
                             2 * np.pi * (np.arange(n_minus) + 0.5) / max(n_minus, 1)])
    omega = np.concatenate([np.full(n_plus, rs.angular_velocity),
                            np.full(n_minus, -rs.angular_velocity)])
    A, B = _perturbations(rng, N, eps)
    state = _perturbed_circular(rs.radius, phase0, omega, A, B)
    return InitialCondition(state, lambda t: _circular(rs.radius, phase0, omega, t),
                            "ring-split", rs.radius,
                            {"radius": rs.radius, "angular_velocity": rs.angular_velocity,
                             "n_counter_clockwise": n_plus, "n_clockwise": n_minus})


def rotating_initial(*, a, tau, N, m=1.0, alpha=1.0, beta=1.0, branch=0, rng=None,
                     perturbation=PERTURBATION) -> InitialCondition:
    """Rotating state, Eqs. (8)-(9): every agent at ``R e^{i Omega t}``.

    History: the collapsed swarm circling (radius ``R``, angular velocity ``Omega > 0``) on
    ``[-tau, 0]``; state at 0 perturbed by ``A_j, B_j`` about that common point.

    Raises
    ------
    StateDoesNotExist
        When Eqs. (8)-(9) have no solution (from :func:`ddecont.models.swarm.states.rotating_state`).
    """
    N = check_n(N)
    st = rotating_state(a=a, tau=tau, m=m, alpha=alpha, beta=beta, branch=branch)
    rng = np.random.default_rng(rng)
    eps = _check_eps(perturbation)
    phase0 = np.zeros(N)
    omega = np.full(N, st.Omega)
    A, B = _perturbations(rng, N, eps)
    state = _perturbed_circular(st.R, phase0, omega, A, B)
    return InitialCondition(state, lambda t: _circular(st.R, phase0, omega, t), "rotating",
                            st.R, {"R": st.R, "Omega": st.Omega, "branch": st.branch})


def random_initial(*, a, tau, N, m=1.0, alpha=1.0, beta=1.0, rng=None,
                   perturbation=None) -> InitialCondition:
    """Random swarm: positions uniform in the disc of radius ``2 sqrt(m alpha/(beta a))``
    (twice the ring radius), velocities of the free speed ``sqrt(alpha/beta)`` in uniformly
    random directions.  History: ballistic motion ``r_i(t) = r_i(0) + v_i t`` on ``[-tau, 0]``.
    """
    N = check_n(N)
    p = check_params(a=a, tau=tau, m=m, alpha=alpha, beta=beta)
    rng = np.random.default_rng(rng)
    L = 2.0 * math.sqrt(p["m"] * p["alpha"] / (p["beta"] * p["a"]))
    rad = L * np.sqrt(rng.uniform(0.0, 1.0, N))
    ang = rng.uniform(0.0, 2 * np.pi, N)
    dirn = rng.uniform(0.0, 2 * np.pi, N)
    speed = math.sqrt(p["alpha"] / p["beta"])
    state = np.stack([rad * np.cos(ang), rad * np.sin(ang),
                      speed * np.cos(dirn), speed * np.sin(dirn)])

    def history(t, s=state.copy()):
        t = np.asarray(t, dtype=float)[:, None]
        out = np.empty((t.shape[0], 4, N))
        out[:, 0] = s[0] + s[2] * t
        out[:, 1] = s[1] + s[3] * t
        out[:, 2] = s[2]
        out[:, 3] = s[3]
        return out

    return InitialCondition(state, history, "random", L / 2, {"disc_radius": L, "speed": speed})


_BUILDERS = {"ring": ring_initial, "ring-split": ring_split_initial,
             "rotating": rotating_initial, "random": random_initial}


def initial_condition(state, **kwargs) -> InitialCondition:
    """Dispatch on the state name (one of :data:`STATES`) or pass an InitialCondition through."""
    if isinstance(state, InitialCondition):
        return state
    if state not in _BUILDERS:
        raise ValueError(f"parameter 'state' must be one of {', '.join(STATES)}; got {state!r}")
    if state != "rotating":
        kwargs.pop("branch", None)
    if state == "random":
        kwargs.pop("perturbation", None)
    return _BUILDERS[state](**kwargs)

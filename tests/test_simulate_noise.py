"""Noise: reproducibility with a seed and the statistics of the noise convention.

Convention: <xi_ik(t) xi_jl(t')> = 2 D delta_ij delta_kl delta(t - t').  With the coupling made
negligible (a = 1e-8), each agent's speed s = |v| relaxes to s0 = sqrt(alpha/beta); linearised,
m ds = -2 alpha (s - s0) dt + sqrt(2 D) dW_par, an Ornstein-Uhlenbeck process with stationary
variance D/(2 alpha m).  The scheme (RK4 step, then the velocity kick sqrt(2 D dt)/m N(0,1)) has
the discrete stationary variance sigma^2 dt/(1 - rho^2), rho the RK4 amplification factor of
exp(-gamma dt), gamma = 2 alpha/m: a weak bias of relative size ~gamma dt.  The heading diffuses freely: m s0 dtheta = sqrt(2 D) dW_perp, so
Var[theta(T) - theta(0)] = 2 D T/(m s0)^2.
"""


import numpy as np

from ddecont.simulate import simulate


def test_same_seed_same_run_other_seed_other_run():
    kw = dict(a=1.0, tau=1.0, N=30, t_end=10, noise=1e-3, snapshots=2)
    r1 = simulate("ring", seed=7, **kw)
    r2 = simulate("ring", seed=7, **kw)
    r3 = simulate("ring", seed=8, **kw)
    assert np.array_equal(r1.final_configuration, r2.final_configuration)
    assert np.array_equal(r1.observables["X"], r2.observables["X"])
    assert not np.allclose(r1.final_configuration, r3.final_configuration, atol=1e-8)
    # the perturbation does not depend on whether noise is on (independent streams)
    r0 = simulate("ring", seed=7, **dict(kw, noise=0.0))
    assert np.array_equal(r0.snapshots["state"][0], r1.snapshots["state"][0])


def _speeds_and_headings(D, m=1.0, alpha=1.0, beta=1.0, seed=0, K=2):
    times = np.arange(5.0, 45.0, 1.0)
    res = simulate("random", a=1e-8, tau=0.1, N=300, t_end=45.0, K=K, noise=D, m=m,
                   alpha=alpha, beta=beta, seed=seed, snapshots=times, mean_field=True)
    s = res.snapshots["state"]
    return np.hypot(s[:, 2], s[:, 3]), np.unwrap(np.arctan2(s[:, 3], s[:, 2]), axis=0), times


def test_speed_variance_matches_ornstein_uhlenbeck():
    # fine step: the continuum closed form; 12000 samples -> a few percent statistical error
    for D, m, alpha in [(1e-4, 1.0, 1.0), (2e-4, 2.0, 0.5)]:
        speed, _, _ = _speeds_and_headings(D, m=m, alpha=alpha, K=20)   # dt = 0.005
        var = speed.var()
        expect = D / (2 * alpha * m)
        assert abs(var / expect - 1) < 0.05, (var, expect)


def test_speed_variance_at_coarse_step_matches_the_scheme():
    D, dt = 1e-4, 0.05
    speed, _, _ = _speeds_and_headings(D, K=2)
    x = -2.0 * dt
    rho = 1 + x + x**2 / 2 + x**3 / 6 + x**4 / 24
    expect = 2 * D * dt / (1 - rho**2)
    assert abs(speed.var() / expect - 1) < 0.05, (speed.var(), expect)
    assert speed.var() / (D / 2) > 1.05          # the O(gamma dt) bias is really there


def test_heading_diffusion_matches_noise_intensity():
    D = 1e-4
    _, theta, times = _speeds_and_headings(D)
    dth = theta[-1] - theta[0]
    T = times[-1] - times[0]
    expect = 2 * D * T          # m = s0 = 1
    assert abs(dth.var() / expect - 1) < 0.25, (dth.var(), expect)   # 300 samples


def test_noise_free_run_is_deterministic_across_seeds_when_unperturbed():
    kw = dict(a=1.0, tau=1.0, N=10, t_end=5, perturbation=0.0, snapshots=0)
    assert np.array_equal(simulate("ring", seed=1, **kw).final_configuration,
                          simulate("ring", seed=2, **kw).final_configuration)

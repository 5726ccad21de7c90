import math

import numpy as np
import pytest

from csph_cli.analysis import theory as th

CASES = [(1.4, 0.65, 2.76), (2.41, 0.3, 3.99)]


@pytest.mark.parametrize("period,depth,length", CASES)
def test_wavelength_known_values(period, depth, length):
    assert round(th.wavelength(period, depth), 2) == length


@pytest.mark.parametrize("period", [0.5, 1.4, 2.41, 10.0, 30.0])
@pytest.mark.parametrize("depth", [0.05, 0.3, 0.65, 5.0, 100.0])
def test_dispersion_residual(period, depth):
    k = th.wavenumber(period, depth)
    omega = 2 * math.pi / period
    assert abs(9.81 * k * math.tanh(k * depth) - omega**2) / omega**2 < 1e-10


@pytest.mark.parametrize("period,depth,_", CASES)
def test_piston_closed_form_vs_integral(period, depth, _):
    kd = th.wavenumber(period, depth) * depth
    closed = 2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd)
    assert th.wavemaker_height_to_stroke("piston", period, depth) == pytest.approx(closed, 1e-14)
    numeric = th.wavemaker_height_to_stroke_profile(np.ones_like, period, depth)
    assert abs(numeric - closed) < 1e-10


@pytest.mark.parametrize("period,depth,_", CASES)
def test_flap_closed_form_vs_integral(period, depth, _):
    kd = th.wavenumber(period, depth) * depth
    closed = (
        4
        * math.sinh(kd)
        * (kd * math.sinh(kd) - math.cosh(kd) + 1)
        / (kd * (math.sinh(2 * kd) + 2 * kd))
    )
    assert abs(th.wavemaker_height_to_stroke("flap", period, depth) - closed) < 1e-12
    numeric = th.wavemaker_height_to_stroke_profile(lambda z: z / depth, period, depth)
    assert abs(numeric - closed) < 1e-10


@pytest.mark.parametrize("hinge", [-0.2, 0.1, 0.25])
def test_flap_with_hinge_vs_integral(hinge):
    period, depth = 1.4, 0.65

    def profile(z):
        return np.clip((z - hinge) / (depth - hinge), 0.0, None)

    numeric = th.wavemaker_height_to_stroke_profile(profile, period, depth, z_min=hinge)
    closed = th.wavemaker_height_to_stroke("flap", period, depth, hinge_z=hinge)
    assert abs(numeric - closed) < 1e-10
    # A higher hinge moves less water per stroke, so it makes smaller waves.
    assert closed < th.wavemaker_height_to_stroke("piston", period, depth)


def test_hinge_above_swl_rejected():
    with pytest.raises(ValueError):
        th.wavemaker_height_to_stroke("flap", 1.4, 0.65, hinge_z=0.65)
    with pytest.raises(ValueError):
        th.wavemaker_height_to_stroke("wedge", 1.4, 0.65)


@pytest.mark.parametrize("kind,hinge", [("piston", 0.0), ("flap", 0.0), ("flap", 0.2)])
def test_stroke_height_inverse(kind, hinge):
    s = th.stroke_for_height(kind, 0.09, 1.4, 0.65, hinge_z=hinge)
    assert s > 0.09 / 2  # H/S < 2 always (shallow-water piston limit)
    assert th.height_for_stroke(kind, s, 1.4, 0.65, hinge_z=hinge) == pytest.approx(0.09, 1e-14)


@pytest.mark.parametrize("z,expected", [(0.25, 0.23), (0.40, 0.28), (0.50, 0.334), (0.55, 0.37)])
def test_standing_wave_u_amplitude_known_values(z, expected):
    # T 1.4 s, d 0.65 m, H 0.09 m, first velocity antinode from the wall (x = L/4).
    # Note: ~0.37 m/s is reached at z = 0.55 (0.10 m below SWL); at z = 0.50 it is 0.334.
    period, depth, height = 1.4, 0.65, 0.09
    x = th.wavelength(period, depth) / 4
    amp = th.standing_wave_u_amplitude(x, z, height, period, depth)
    assert abs(amp - expected) < 0.01
    t = np.linspace(0, period, 2001)
    u, _ = th.standing_wave_velocity(x, z, t, height, period, depth)
    assert np.max(np.abs(u)) == pytest.approx(amp, rel=1e-5)


def test_velocity_and_eta_follow_from_potential():
    period, depth, height = 1.4, 0.65, 0.09
    x = np.linspace(0, 3, 7)[:, None]
    t = np.linspace(0, 2 * period, 11)[None, :]
    dt = 1e-5
    phi = th.standing_wave_potential
    # eta = -(1/g) dphi/dt at z = d (central difference in t).
    phi_t = (
        phi(x, depth, t + dt, height, period, depth) - phi(x, depth, t - dt, height, period, depth)
    ) / (2 * dt)
    eta = th.standing_wave_eta(x, t, height, period, depth)
    np.testing.assert_allclose(-phi_t / 9.81, eta, atol=1e-8)
    # u = dphi/dx, w = dphi/dz.
    z, h = 0.3, 1e-6
    u, w = th.standing_wave_velocity(x, z, t, height, period, depth)
    u_fd = (phi(x + h, z, t, height, period, depth) - phi(x - h, z, t, height, period, depth)) / (
        2 * h
    )
    w_fd = (phi(x, z + h, t, height, period, depth) - phi(x, z - h, t, height, period, depth)) / (
        2 * h
    )
    np.testing.assert_allclose(u, u_fd, atol=1e-8)
    np.testing.assert_allclose(w, w_fd, atol=1e-8)
    # No flow through the wall, and kinematic surface condition w(z=d) = d eta/dt.
    assert np.allclose(th.standing_wave_velocity(0.0, z, t, height, period, depth)[0], 0.0)
    eta_t = (
        th.standing_wave_eta(x, t + dt, height, period, depth)
        - th.standing_wave_eta(x, t - dt, height, period, depth)
    ) / (2 * dt)
    _, w_top = th.standing_wave_velocity(x, depth, t, height, period, depth)
    np.testing.assert_allclose(w_top, eta_t, atol=1e-7)


def test_miche_limit():
    period, depth = 1.4, 0.65
    k = th.wavenumber(period, depth)
    expected = 0.142 * 2 * math.pi / k * math.tanh(k * depth)
    assert th.breaking_steepness_limit(period, depth) == pytest.approx(expected, 1e-14)
    # Deep water: H/L -> 0.142.
    assert th.breaking_steepness_limit(2.0, 500.0) / th.wavelength(2.0, 500.0) == pytest.approx(
        0.142, 1e-9
    )


def test_bed_streaming_is_longuet_higgins_formula():
    """u_s = -(3 / (4 omega)) U0 dU0/dx with U0 the near-bed orbital amplitude, and its size
    for the paper's Table 3 wave (H 0.06 m standing, T 2.41 s, d 0.3 m): 2.3 cm/s at L/8."""
    height, period, depth = 0.06, 2.41, 0.3
    k, omega = th.wavenumber(period, depth), 2 * np.pi / period
    x = np.linspace(0.05, 0.45, 9) * (2 * np.pi / k)  # inside (0, L/2), sin kx > 0
    dx = 1e-6
    u0 = th.standing_wave_u_amplitude(x, 0.0, height, period, depth)
    du0 = (th.standing_wave_u_amplitude(x + dx, 0.0, height, period, depth)
           - th.standing_wave_u_amplitude(x - dx, 0.0, height, period, depth)) / (2 * dx)
    us = th.standing_wave_bed_streaming(x, height, period, depth)
    np.testing.assert_allclose(us, -0.75 / omega * u0 * du0, rtol=1e-6, atol=1e-9)
    eighth = 0.25 * np.pi / k
    assert abs(th.standing_wave_bed_streaming(eighth, height, period, depth) + 0.02308) < 5e-5


def test_wavemaker_force_tends_to_the_long_wave_pressure_and_converges_in_modes():
    """A piston in shallow water: the wave's pressure rho g H/2 over the depth; the evanescent
    series converged at 60 modes; the roots lie on their branches."""
    from csph_cli.analysis import theory as t

    period, depth, stroke = 20.0, 0.3, 0.02
    height = stroke * t.wavemaker_height_to_stroke("piston", period, depth)
    force = t.wavemaker_force_amplitude("piston", stroke, period, depth)
    assert force == pytest.approx(1000.0 * 9.81 * depth * height / 2, rel=0.005)
    for kind in ("piston", "flap"):
        s = t.stroke_for_height(kind, 0.06, 2.41, 0.3)
        a = t.wavemaker_force_amplitude(kind, s, 2.41, 0.3)
        b = t.wavemaker_force_amplitude(kind, s, 2.41, 0.3, n_modes=120)
        assert a == pytest.approx(b, rel=1e-6)
    kn = t.evanescent_wavenumbers(1.4, 0.65, 5)
    omega2 = (2 * math.pi / 1.4) ** 2
    assert np.allclose(omega2 + 9.81 * kn * np.tan(kn * 0.65), 0.0, atol=1e-8)
    assert np.all((kn * 0.65 > (np.arange(1, 6) - 0.5) * math.pi)
                  & (kn * 0.65 < np.arange(1, 6) * math.pi))


def test_progressive_bed_streaming_less_its_eulerian_part_is_the_stokes_drift_at_the_bed():
    from csph_cli.analysis.theory import progressive_bed_streaming, stokes_drift

    height, k, depth = 0.05, math.pi, 0.3
    omega = math.sqrt(9.81 * k * math.tanh(k * depth))
    euler, lagrange = progressive_bed_streaming(height, omega, k, depth)
    u_bed = 0.5 * height * omega / math.sinh(k * depth)
    assert euler == pytest.approx(0.75 * u_bed ** 2 * k / omega)
    assert lagrange - euler == pytest.approx(float(stokes_drift(0.0, height, omega, k, depth)))
    # at the surface: a^2 omega k cosh(2 k d) / (2 sinh^2 k d)
    a = 0.5 * height
    assert float(stokes_drift(depth, height, omega, k, depth)) == pytest.approx(
        a * a * omega * k * math.cosh(2 * k * depth) / (2 * math.sinh(k * depth) ** 2))

"""Linear theory of a flume's start-up (analysis.flume_transient) against its steady limits."""

import math

import numpy as np
import pytest

from csph_cli.analysis import standing as st
from csph_cli.analysis import theory
from csph_cli.analysis.flume_transient import (
    flume_pressure_head,
    flume_surface,
    flume_velocity,
    paddle_ramp,
)

T, D, H, RAMP = 1.4, 0.65, 0.09, 2.8
OMEGA = 2 * math.pi / T


def first_harmonic(t, eta, t_lo, t_hi):
    win = (t >= t_lo) & (t <= t_hi)
    _, amp, _ = st.harmonic_fit(t[win], eta[win], OMEGA)
    return amp


def test_the_ramp_is_the_paddles():
    g = paddle_ramp(np.array([-1.0, 0.0, 1.4, 2.8, 5.0]), RAMP)
    assert g == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0])


def test_an_open_flume_settles_to_the_wavemakers_height():
    """Long after the ramp's front has passed, Biesel's transfer gives exactly H."""
    x = 3.0
    t, eta = flume_surface([x], 40.0, kind="flap", height=H, period=T, depth=D, ramp=RAMP)
    arrival = RAMP + x / theory.group_velocity(T, D)
    amp = first_harmonic(t, eta, arrival + 15.0, 40.0)
    assert 2 * amp[0] == pytest.approx(H, rel=5e-3)


def test_nothing_arrives_before_the_fastest_wave():
    """Linear water waves travel no faster than sqrt(g d): the gauge is still before that."""
    x = 5.0
    t, eta = flume_surface([x], 6.0, kind="flap", height=H, period=T, depth=D, ramp=RAMP)
    early = t < 0.8 * x / math.sqrt(9.81 * D)
    assert np.max(np.abs(eta[early, 0])) < 2e-3 * H


def test_a_wall_makes_a_standing_wave_of_height_h_at_the_wall():
    """With the wall's reflection alone (images=1), the steady field is eq. (19): antinode H
    at the wall, a node L/4 out."""
    wall = 5.4
    L = theory.wavelength(T, D)
    x = [wall, wall - L / 4, wall - L / 2]
    t, eta = flume_surface(x, 40.0, kind="flap", height=H, period=T, depth=D, ramp=RAMP,
                           wall_x=wall, images=1)
    amp = first_harmonic(t, eta, 30.0, 40.0)
    assert amp[0] == pytest.approx(H, rel=5e-3)
    assert amp[1] < 0.02 * H
    assert amp[2] == pytest.approx(H, rel=1e-2)


def test_the_standing_waves_velocity_is_linear_theorys_at_the_node_and_zero_at_the_wall():
    wall, z = 5.4, 0.25
    L = theory.wavelength(T, D)
    t, u = flume_velocity([wall - L / 4, wall], z, 40.0, kind="flap", height=H, period=T,
                          depth=D, ramp=RAMP, wall_x=wall, images=1)
    amp = first_harmonic(t, u, 30.0, 40.0)
    expected = float(theory.standing_wave_u_amplitude(L / 4, np.array([z]), H, T, D)[0])
    assert amp[0] == pytest.approx(expected, rel=5e-3)
    assert amp[1] < 1e-3 * expected


def test_the_standing_waves_pressure_at_the_wall_is_linear_theorys():
    """The dynamic pressure head on the wall in the steady standing wave: H cosh(kz) / cosh(kd)
    (the surface's amplitude at z = d)."""
    wall = 5.4
    k = theory.wavenumber(T, D)
    for z in (0.1, 0.4, D):
        t, head = flume_pressure_head([wall], z, 40.0, kind="flap", height=H, period=T,
                                      depth=D, ramp=RAMP, wall_x=wall, images=1)
        amp = first_harmonic(t, head, 30.0, 40.0)
        assert amp[0] == pytest.approx(H * math.cosh(k * z) / math.cosh(k * D), rel=5e-3)


def test_the_pressure_head_at_the_still_level_is_the_surface():
    """cosh(kz) / cosh(kd) is 1 at z = d for every component: the head there is eta, sample by
    sample, transient and all."""
    kw = dict(kind="flap", height=H, period=T, depth=D, ramp=RAMP, wall_x=5.4)
    t, eta = flume_surface([3.0, 5.4], 12.0, **kw)
    t2, head = flume_pressure_head([3.0, 5.4], D, 12.0, **kw)
    assert np.array_equal(t, t2)
    assert np.allclose(head, eta, rtol=0, atol=1e-12)


def test_a_far_wall_changes_nothing_before_its_reflection_can_arrive():
    """In a long flume the later images travel further than the FFT's signal is long: summed,
    their slow tail wrapped round into the window (2 % of H at 1 m). Images that cannot arrive
    by t_end are left out, so before the first reflection can arrive the closed flume is the
    open one."""
    wall, x, t_end = 12.0, 1.0, 12.4
    t, open_eta = flume_surface([x], t_end, kind="flap", height=H, period=T, depth=D,
                                ramp=RAMP)
    _, closed = flume_surface([x], t_end, kind="flap", height=H, period=T, depth=D, ramp=RAMP,
                              wall_x=wall)
    first_back = (2 * wall - x) / math.sqrt(9.81 * D)  # no linear wave is faster
    early = t < first_back
    assert np.max(np.abs(closed[early, 0] - open_eta[early, 0])) < 2e-3 * H

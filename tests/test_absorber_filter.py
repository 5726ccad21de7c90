"""The active absorber's filter (model/absorption.filter_return) on synthetic signals: exact at
the design frequency, blind to a constant and to a steady creep."""

import math

import numpy as np
import pytest

from csph_cli.model import params as pm
from csph_cli.model.absorption import filter_constants, filter_return
from csph_cli.model.paddle_state import new_paddle_state

PERIOD, GAIN, COS = 1.0, 2.5, 0.8
OMEGA = 2 * math.pi / PERIOD
DT = PERIOD / 4000  # omega dt 1.6e-3, as in a flume's run (2e-4 s steps, T 1.2 s: 1.0e-3)


def drive(signal, periods: float, q: float = 0.7):
    """(t, X_c, U_c) for D = signal(t), one step at a time."""
    prm = pm.pack(PAD_OMEGA=OMEGA, ABS_TAU=10 * PERIOD, ABS_Q=q, ABS_GAIN=GAIN, ABS_COS=COS)
    pst = new_paddle_state()
    constants = filter_constants(prm)
    n = int(round(periods * PERIOD / DT))
    t = DT * np.arange(1, n + 1)
    out = np.empty((n, 2))
    for i in range(n):
        out[i] = filter_return(prm, pst, signal(t[i]), DT, *constants)
    return t, out[:, 0], out[:, 1]


def test_at_the_design_frequency_the_correction_is_minus_g_d_over_2cos_in_phase():
    """U_c = -G D / (2 cos k x_p) at omega: unit gain, no lag, the slow means' lead turned
    back (left in, it would send back 2 sin(0.9 deg) = 3.1 % of the wave)."""
    t, x, u = drive(lambda s: 0.01 * math.cos(OMEGA * s), 80)
    last = t > t[-1] - 2 * PERIOD
    amp = GAIN / (2 * COS) * 0.01
    basis = np.column_stack([np.cos(OMEGA * t[last]), np.sin(OMEGA * t[last])])
    (cu, su), *_ = np.linalg.lstsq(basis, u[last], rcond=None)
    assert math.hypot(cu, su) / amp == pytest.approx(1.0, abs=1e-3)
    assert abs(math.atan2(su, -cu)) < 2 * OMEGA * DT  # the semi-implicit steps' own lag
    (cx, sx), *_ = np.linalg.lstsq(basis, x[last], rcond=None)
    assert math.hypot(cx, sx) * OMEGA / amp == pytest.approx(1.0, abs=1e-3)
    assert abs(math.atan2(-sx, -cx) - 0.5 * math.pi) < 2 * OMEGA * DT  # a quarter period behind


def test_a_constant_or_a_steady_creep_leaves_the_paddle_at_its_mean():
    """A gauge bias (a constant) and a level that creeps at a steady rate: after 20 time
    constants the correction is within a thousandth of what one slow-mean stage would hold
    (10 T times the rate, through the band-pass's gain bw / omega^2 to X_c)."""
    rate = 1e-3  # m/s
    t, x, _ = drive(lambda s: 0.004 + rate * s, 200)
    one_stage = GAIN / (2 * COS) * (OMEGA / 0.7) / OMEGA ** 2 * 10 * PERIOD * rate
    assert np.max(np.abs(x[t > t[-1] - 10 * PERIOD])) < 1e-3 * one_stage


def test_the_excursion_is_the_integral_of_the_velocity():
    """X_c and U_c come from the same states: the step's change of X_c is U_c dt (to the
    semi-implicit scheme's order), whatever the signal, so the paddle's line and its particles'
    velocities agree."""
    rng = np.random.default_rng(3)
    noise = rng.normal(size=4001)
    t, x, u = drive(lambda s: 0.01 * noise[int(s / DT) % 4001], 8)
    dx = np.diff(x)
    assert np.max(np.abs(dx - u[1:] * DT)) < 0.02 * np.max(np.abs(dx))

"""Active wave absorption at the paddle: the paddle's velocity corrected from the surface
elevation measured in front of it (Schaffer & Klopman 2000, the linear time-domain form; the
AWAS of Altomare et al. 2017 is the same idea).

A paddle velocity U (at the still-water level, towards the fluid) makes a progressive wave
eta = U / G with G = omega / (H/S)(omega), the linear wavemaker transfer at the design frequency
(analysis/theory.py). A wave eta_R coming back stands against the rigid paddle with 2 eta_R at
its face; the paddle absorbs it by generating -eta_R, i.e. by the correction U_c = -G eta_R.
Each step:

  eta_M   the measured surface (mean of three points 2 h .. 3 h in front of the paddle's still-
          water point, where the fluid kernel sum is complete)
  eta_own (U_target(t - tau) + U_c(t - tau)) / G: the paddle's own waves at that distance
          (tau = offset / (omega / k), the phase lag of the distance; U_c(t - tau) from the
          band-pass's quadrature, exact at omega)
  D       eta_M - eta_own: what came back, doubled by the paddle (times cos k x_p at the gauge)
  D - m   less its slow mean m (time constant ABS_TAU, started at the first value), and that
          less its own slow mean (the same constant): a gauge's bias at rest, a set-up, or a
          level read that creeps at a steady rate (docs/verification/loads.md) never offsets the
          paddle; the two stages lead the phase at omega by 2 atan(1 / (omega ABS_TAU)), 1.8
          degrees at ten periods, which the correction turns back
  y       that through a band-pass of quality Q centred on omega: unit gain and zero phase at
          the design frequency, so it adds no lag there, and no mean; it removes noise and
          harmonics away from omega
  U_c     -G y / (2 cos k x_p), and X_c = its integral, both read from the band-pass's two
          states (X_c = scale bw x1, U_c = scale bw x2, turned back by the slow means' lead
          and divided by their gain at omega): there is no integration constant, so the
          paddle cannot drift (the trouble DualSPHysics users report); |X_c| <= ABS_LIMIT.

Limits: linear theory, one frequency (the design one: harmonics and other frequencies are
absorbed with the wrong gain and phase, or, far from omega, not at all); the paddle's
evanescent near field is not subtracted.
"""

import math

from .jit import serial
from .paddle import excursion_now, paddle_excursion
from .paddle_state import (
    BANDPASS_X1,
    BANDPASS_X2,
    CORRECTION_T,
    CORRECTION_U,
    CORRECTION_X,
    RETURN_MEAN,
    RETURN_MEAN_STARTED,
    RETURN_TREND,
)
from .params import (
    ABS_COS,
    ABS_DELAY,
    ABS_GAIN,
    ABS_LIMIT,
    ABS_OFFSET,
    ABS_Q,
    ABS_SCAN_FROM,
    ABS_SWL,
    ABS_TAU,
    PAD_AMP,
    PAD_DIR,
    PAD_OMEGA,
    PAD_RAMP,
    PAD_X,
    ZMAX,
    H,
)
from .probes import surface_level


@serial
def surface_before_paddle(S, prm, pst, cstart, t):
    """eta_M: the mean surface height (z) at three points 2 h, 2.5 h and 3 h in front of the
    paddle's still-water point at time t, scanned up from ABS_SCAN_FROM (mid-depth); NaN if none is
    wet."""
    d = -1.0 if prm[PAD_DIR] < 0.0 else 1.0
    x_swl = prm[PAD_X] + d * excursion_now(prm, pst, t)[0]
    h = prm[H]
    total, wet = 0.0, 0
    for j in range(3):
        xp = x_swl + d * (prm[ABS_OFFSET] + (j - 1) * 0.5 * h)
        level = surface_level(S, prm, cstart, xp, prm[ABS_SCAN_FROM], prm[ZMAX], 0.25 * h)
        if math.isfinite(level):
            total += level
            wet += 1
    return total / wet if wet > 0 else math.nan


@serial
def filter_constants(prm):
    """(bw, scale, lead) of the correction: the band-pass's width omega/Q, the factor from its
    states to the paddle's correction, and the slow means' phase lead at omega, which the
    correction turns back (their gain there, 1 / (1 + 1/(omega tau)^2), is divided out in
    scale), so that at omega the absorber is exact."""
    omega = prm[PAD_OMEGA]
    wt = omega * prm[ABS_TAU]
    scale = -(1.0 + 1.0 / (wt * wt)) * prm[ABS_GAIN] / (2.0 * prm[ABS_COS])
    return omega / prm[ABS_Q], scale, 2.0 * math.atan(1.0 / wt)


@serial
def filter_return(prm, pst, came_back, dt, bw, scale, lead):
    """What came back (D) through the two slow-mean stages and the band-pass, one step of
    length dt: the correction's excursion and velocity (X_c, U_c), before the limit; bw,
    scale, lead from filter_constants."""
    omega = prm[PAD_OMEGA]
    # the slow mean of D (the gauge's bias at rest, a set-up) is taken out before the filter,
    # starting from the first value, so that a constant bias never offsets the paddle
    if pst[RETURN_MEAN_STARTED] == 0.0:
        pst[RETURN_MEAN], pst[RETURN_MEAN_STARTED] = came_back, 1.0
    pst[RETURN_MEAN] += dt / prm[ABS_TAU] * (came_back - pst[RETURN_MEAN])
    came_back -= pst[RETURN_MEAN]
    # a second stage takes out what the first leaves of a steady creep (tau times its rate):
    # the band-pass passes a slow input to X_c at the gain bw / omega^2, so a level that creeps
    # would hold the paddle off its mean position for as long as it creeps
    pst[RETURN_TREND] += dt / prm[ABS_TAU] * (came_back - pst[RETURN_TREND])
    came_back -= pst[RETURN_TREND]
    # band-pass y = (omega/Q) x2 with x1' = x2, x2' = D - omega^2 x1 - (omega/Q) x2
    # (semi-implicit Euler; omega dt is of order 1e-3)
    x2_rate = came_back - omega * omega * pst[BANDPASS_X1] - bw * pst[BANDPASS_X2]
    x2 = pst[BANDPASS_X2] + dt * x2_rate
    pst[BANDPASS_X1] += dt * x2
    pst[BANDPASS_X2] = x2
    # X_c = scale bw (x1 cos lead - x2 sin lead / omega), the band-pass's sinusoid delayed by
    # lead, and U_c its exact derivative: no integration constant to drift
    c, s_w = math.cos(lead), math.sin(lead) / omega
    return (scale * bw * (c * pst[BANDPASS_X1] - s_w * x2),
            scale * bw * (c * x2 - s_w * x2_rate))


@serial
def absorb_step(S, prm, pst, cstart, t, dt):
    """One step of the absorber at time t (the end of a step of length dt): measure, filter and
    set the correction's excursion and velocity in the paddle state pst (module docstring)."""
    eta_m = surface_before_paddle(S, prm, pst, cstart, t) - prm[ABS_SWL]
    if not math.isfinite(eta_m):
        eta_m = 0.0
    omega, gain, delay = prm[PAD_OMEGA], prm[ABS_GAIN], prm[ABS_DELAY]
    u_target = paddle_excursion(t - delay, prm[PAD_AMP], omega, prm[PAD_RAMP])[1]
    # the correction's own wave left the paddle tau ago, and the correction is the band-pass's
    # sinusoid turned back by the slow means' lead: the band-pass's velocity turned back by
    # omega tau + lead through its quadrature (u' / omega = -omega x1 scale bw)
    bw, scale, lead = filter_constants(prm)
    u_c = scale * bw * pst[BANDPASS_X2]
    u_quad = -scale * bw * omega * pst[BANDPASS_X1]
    turn = omega * delay + lead
    u_own = u_c * math.cos(turn) - u_quad * math.sin(turn)
    cx, cu = filter_return(prm, pst, eta_m - (u_target + u_own) / gain, dt, bw, scale, lead)
    limit = prm[ABS_LIMIT]
    if cx > limit:
        cx, cu = limit, 0.0
    elif cx < -limit:
        cx, cu = -limit, 0.0
    pst[CORRECTION_X], pst[CORRECTION_U], pst[CORRECTION_T] = cx, cu, t

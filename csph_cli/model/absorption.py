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
  D - m   less its slow mean m (time constant ABS_TAU, started at the first value): a gauge's
          bias at rest or a set-up never offsets the paddle
  y       that through a band-pass of quality Q centred on omega: unit gain and zero phase at
          the design frequency, so it adds no lag there, and no mean; it removes noise and
          harmonics away from omega
  U_c     -G y / (2 cos k x_p), and X_c = its integral, both read from the band-pass's two
          states (X_c = scale bw x1, U_c = scale bw x2): there is no integration constant, so
          the paddle cannot drift (the trouble DualSPHysics users report); |X_c| <= ABS_LIMIT.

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
def absorb_step(S, prm, pst, cstart, t, dt):
    """One step of the absorber at time t (the end of a step of length dt): measure, filter and
    set the correction's excursion and velocity in the paddle state pst (module docstring)."""
    eta_m = surface_before_paddle(S, prm, pst, cstart, t) - prm[ABS_SWL]
    if not math.isfinite(eta_m):
        eta_m = 0.0
    omega, gain, delay = prm[PAD_OMEGA], prm[ABS_GAIN], prm[ABS_DELAY]
    u_target = paddle_excursion(t - delay, prm[PAD_AMP], omega, prm[PAD_RAMP])[1]
    # the correction's own wave left the paddle tau ago: a sinusoid at omega, turned back by
    # omega tau through its quadrature (u' / omega = -(omega/Q) omega x1 scale)
    bw = omega / prm[ABS_Q]
    scale = -gain / (2.0 * prm[ABS_COS])
    u_c = scale * bw * pst[BANDPASS_X2]
    u_quad = -scale * bw * omega * pst[BANDPASS_X1]
    u_own = u_c * math.cos(omega * delay) - u_quad * math.sin(omega * delay)
    came_back = eta_m - (u_target + u_own) / gain
    # the slow mean of D (the gauge's bias at rest, a set-up) is taken out before the filter,
    # starting from the first value, so that a constant bias never offsets the paddle
    if pst[RETURN_MEAN_STARTED] == 0.0:
        pst[RETURN_MEAN], pst[RETURN_MEAN_STARTED] = came_back, 1.0
    pst[RETURN_MEAN] += dt / prm[ABS_TAU] * (came_back - pst[RETURN_MEAN])
    came_back -= pst[RETURN_MEAN]
    # band-pass y = (omega/Q) x2 with x1' = x2, x2' = D - omega^2 x1 - (omega/Q) x2
    # (semi-implicit Euler; omega dt is of order 1e-3); the correction is X_c = scale bw x1,
    # U_c = scale bw x2 = X_c': one state, no integration constant to drift
    x2 = pst[BANDPASS_X2] + dt * (came_back - omega * omega * pst[BANDPASS_X1]
                                  - bw * pst[BANDPASS_X2])
    pst[BANDPASS_X1] += dt * x2
    pst[BANDPASS_X2] = x2
    cx, cu = scale * bw * pst[BANDPASS_X1], scale * bw * x2
    limit = prm[ABS_LIMIT]
    if cx > limit:
        cx, cu = limit, 0.0
    elif cx < -limit:
        cx, cu = -limit, 0.0
    pst[CORRECTION_X], pst[CORRECTION_U], pst[CORRECTION_T] = cx, cu, t

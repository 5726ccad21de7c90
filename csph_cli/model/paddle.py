"""Prescribed wavemaker motion: a flap hinged at (x0, hinge_z) or a piston.

The paddle's horizontal excursion at the still-water level is X(t) = ramp(t) (S/2) sin(omega t),
with ramp(t) = (1 - cos(pi t / t_ramp)) / 2 for t < t_ramp, else 1 (a smooth start). A flap turns
by theta(t) = asin(X(t) / arm), arm = d - hinge_z, so that its point at the still-water level moves
by exactly X(t); a piston translates by X(t). X > 0 is towards the fluid: +x for a paddle with
PAD_DIR = +1, -x for one facing -x (fluid at smaller x), whose motion is the mirror image.

With active absorption (absorption.py) a correction X_c(t) = CORRECTION_X + CORRECTION_U (t -
CORRECTION_T), read from the paddle state (paddle_state.py), is added to X(t); it is zero, and
the motion exactly the prescribed one, otherwise.
"""

import math

from .jit import kernel, parallel, prange
from .paddle_state import CORRECTION_T, CORRECTION_U, CORRECTION_X
from .params import (
    PAD_AMP,
    PAD_ARM,
    PAD_DIR,
    PAD_HZ,
    PAD_OMEGA,
    PAD_RAMP,
    PAD_TYPE,
    PAD_X,
    PADDLE_FLAP,
    PADDLE_PISTON,
)
from .state import KIND, NX, NXR, NZ, NZR, PADDLE, XR, ZR, U, W, X, Z


@kernel
def paddle_excursion(t, amp, omega, t_ramp):
    """X(t) and dX/dt at the still-water level, with the smooth start-up ramp."""
    s, ds = math.sin(omega * t), omega * math.cos(omega * t)
    if t_ramp > 0.0 and t < t_ramp:
        g = 0.5 * (1.0 - math.cos(math.pi * t / t_ramp))
        dg = 0.5 * math.pi / t_ramp * math.sin(math.pi * t / t_ramp)
        return amp * g * s, amp * (dg * s + g * ds)
    return amp * s, amp * ds


@kernel
def excursion_now(prm, pst, t):
    """The paddle's excursion and velocity at the still-water level: the prescribed motion
    plus the absorption's correction from the paddle state pst (zero unless absorbing)."""
    ex, dex = paddle_excursion(t, prm[PAD_AMP], prm[PAD_OMEGA], prm[PAD_RAMP])
    cu = pst[CORRECTION_U]
    return ex + pst[CORRECTION_X] + cu * (t - pst[CORRECTION_T]), dex + cu


@kernel
def flap_angle(ex, dex, arm):
    """theta and dtheta/dt of a flap whose still-water point is at excursion ex, speed dex
    (positive: top towards the fluid)."""
    theta = math.asin(ex / arm)
    return theta, dex / (arm * math.cos(theta))


@parallel
def move_paddle(S, n, prm, pst, t):
    """Place the paddle particles at time t and give them the paddle's velocity (pst: the
    paddle state)."""
    kind = int(prm[PAD_TYPE])
    d = -1.0 if prm[PAD_DIR] < 0.0 else 1.0  # an unset direction (0) is the usual +x
    ex, dex = excursion_now(prm, pst, t)
    if kind == PADDLE_FLAP:
        theta, dtheta = flap_angle(ex, dex, prm[PAD_ARM])
        ct, st = math.cos(theta), d * math.sin(theta)
        w = d * dtheta
        hx, hz = prm[PAD_X], prm[PAD_HZ]
        for i in prange(n):
            if S[KIND, i] == PADDLE:
                # rotation of the rest offset (rx, rz) about the hinge: clockwise facing +x
                rx, rz = S[XR, i] - hx, S[ZR, i] - hz
                ox, oz = rx * ct + rz * st, -rx * st + rz * ct
                S[X, i], S[Z, i] = hx + ox, hz + oz
                S[U, i], S[W, i] = w * oz, -w * ox
                # the normal into the fluid turns with the flap (mDBC's ghost nodes)
                nx, nz = S[NXR, i], S[NZR, i]
                S[NX, i], S[NZ, i] = nx * ct + nz * st, -nx * st + nz * ct
    elif kind == PADDLE_PISTON:
        for i in prange(n):
            if S[KIND, i] == PADDLE:
                S[X, i], S[Z, i] = S[XR, i] + d * ex, S[ZR, i]
                S[U, i], S[W, i] = d * dex, 0.0

"""Passive absorption: a damping zone where the fluid's velocity relaxes towards zero."""

import math

from .jit import parallel, prange
from .params import DAMP_A, DAMP_B, DAMP_RATE
from .state import FLUID, KIND, U, W, X


@parallel
def damp_velocity(S, n, prm, dt):
    """u, w <- u, w exp(-r(x) dt) with r = DAMP_RATE s^2, s = (x - a) / (b - a) clipped to
    [0, 1]: nothing at a, the full rate at b and beyond (a quadratic ramp, so that the zone's
    start reflects little; a > b lays the zone at the left-hand end)."""
    a, b, rate = prm[DAMP_A], prm[DAMP_B], prm[DAMP_RATE]
    for i in prange(n):
        if S[KIND, i] != FLUID:
            continue
        s = (S[X, i] - a) / (b - a)
        if s <= 0.0:
            continue
        if s > 1.0:
            s = 1.0
        f = math.exp(-rate * s * s * dt)
        S[U, i] *= f
        S[W, i] *= f

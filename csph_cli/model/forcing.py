"""The oscillating horizontal body force of a case's `forcing` (Stokes' second problem)."""

import math

from .jit import kernel
from .params import FORCE_AMP, FORCE_OMEGA, GX


@kernel
def body_force_now(prm, t):
    """GX = amplitude cos(omega t), the force per unit mass that eq. (3) adds to every fluid
    particle, for the rate evaluation at time t; nothing without `forcing`."""
    if prm[FORCE_OMEGA] > 0.0:
        prm[GX] = prm[FORCE_AMP] * math.cos(prm[FORCE_OMEGA] * t)

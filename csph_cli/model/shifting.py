"""Particle shifting (Lind et al. 2012, in the form of Skillen et al. 2013 used by DualSPHysics):
each fluid particle moves down its concentration gradient by dr = -A h |u| dt grad C, with the
free surface detected from the divergence of position; at the surface only the tangential part
of the shift is kept, so no particle is pushed out of the water. Not in the paper."""

import math

from .jit import parallel, prange
from .params import SHIFT_A, SHIFT_SURFACE, H
from .state import CGX, CGZ, DIVR, FLUID, KIND, U, W, X, Z


@parallel
def apply_shifting(S, n, prm, dt):
    """dr = -A h |u| dt grad C from rows CGX, CGZ (grad C_a = sum_b V_b grad_a W_ab) and DIVR
    (div r_a = -sum_b V_b r_ab . grad_a W_ab, about 2 inside a 2D fluid). Where div r is below
    the threshold SHIFT_SURFACE (1.5 in 2D) the particle is at the surface and the component along
    n = -grad C / |grad C| is removed."""
    coef, fs, h = prm[SHIFT_A], prm[SHIFT_SURFACE], prm[H]
    for i in prange(n):
        if S[KIND, i] != FLUID:
            continue
        speed = math.sqrt(S[U, i] ** 2 + S[W, i] ** 2)
        sx = -coef * h * speed * dt * S[CGX, i]
        sz = -coef * h * speed * dt * S[CGZ, i]
        if S[DIVR, i] < fs:
            g = math.sqrt(S[CGX, i] ** 2 + S[CGZ, i] ** 2)
            if g > 0.0:
                nx, nz = -S[CGX, i] / g, -S[CGZ, i] / g
                along = sx * nx + sz * nz
                sx -= along * nx
                sz -= along * nz
        S[X, i] += sx
        S[Z, i] += sz

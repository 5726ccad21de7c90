"""Binning particle velocities on a regular grid, for time-and-space averages (steady streaming)."""

import math

from .jit import serial
from .state import FLUID, KIND, U, W, X, Z


@serial
def accumulate_velocity(S, x0, z0, cell, slot, sum_u, sum_w, count):
    """Add every fluid particle's (u, w) to the sums of the grid cell it is in, in period `slot`
    of the (n_periods, nx, nz) sums and counts (one mean per period: their spread is the error
    of the mean).

    Serial on purpose: it scatters into shared cells, and it runs a few hundred times a period.
    """
    _, nx, nz = count.shape
    for i in range(S.shape[1]):
        if S[KIND, i] != FLUID:
            continue
        # floor, not int(): int() truncates towards zero and would put a particle just left of
        # (or below) the grid into its first cell
        ix = int(math.floor((S[X, i] - x0) / cell))
        iz = int(math.floor((S[Z, i] - z0) / cell))
        if 0 <= ix < nx and 0 <= iz < nz:
            sum_u[slot, ix, iz] += S[U, i]
            sum_w[slot, ix, iz] += S[W, i]
            count[slot, ix, iz] += 1

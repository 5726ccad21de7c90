"""Binning particle velocities on a regular grid, for time-and-space averages (steady streaming)."""

from .jit import serial
from .state import FLUID, KIND, U, W, X, Z


@serial
def accumulate_velocity(S, x0, z0, cell, sum_u, sum_w, count):
    """Add every fluid particle's (u, w) to the sums of the grid cell it is in.

    Serial on purpose: it scatters into shared cells, and it runs a few hundred times a run.
    """
    nx, nz = count.shape
    for i in range(S.shape[1]):
        if S[KIND, i] != FLUID:
            continue
        ix = int((S[X, i] - x0) / cell)
        iz = int((S[Z, i] - z0) / cell)
        if 0 <= ix < nx and 0 <= iz < nz:
            sum_u[ix, iz] += S[U, i]
            sum_w[ix, iz] += S[W, i]
            count[ix, iz] += 1

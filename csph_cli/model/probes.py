"""SPH interpolation at fixed points, for gauges: Shepard-normalised fluid sums."""

import math

import numpy as np

from .cells import cell_coords, row_span
from .jit import parallel, prange, serial
from .kernel import cubic_w
from .params import CELL_REACH, SIGMA, H
from .state import FLUID, KIND, MASS, RETIRED, RHO, P, U, W, X, Z


@serial
def interpolate_at(S, prm, cstart, xp, zp):
    """Kernel sum sum_b V_b W and Shepard averages of u, w, p at (xp, zp) over fluid b."""
    h, sigma = prm[H], prm[SIGMA]
    reach = int(prm[CELL_REACH])
    support2 = 4.0 * h * h
    wsum = 0.0
    us = 0.0
    ws = 0.0
    ps = 0.0
    ix, iz = cell_coords(xp, zp, prm)
    for jz in range(iz - reach, iz + reach + 1):
        first, last = row_span(cstart, prm, ix, jz, reach)
        for b in range(first, last):
            if S[KIND, b] != FLUID:
                continue
            dx = xp - S[X, b]
            dz = zp - S[Z, b]
            r2 = dx * dx + dz * dz
            if r2 >= support2:
                continue
            vw = S[MASS, b] / S[RHO, b] * cubic_w(math.sqrt(r2) / h, sigma)
            wsum += vw
            us += vw * S[U, b]
            ws += vw * S[W, b]
            ps += vw * S[P, b]
    if wsum <= 0.0:
        return 0.0, math.nan, math.nan, math.nan
    return wsum, us / wsum, ws / wsum, ps / wsum


@serial
def surface_level(S, prm, cstart, xp, z_lo, z_hi, dz):
    """Free surface above (xp, z_lo): the first height where the kernel sum falls below 1/2.

    Scans upward in steps dz from z_lo (just above the bed) and interpolates linearly between
    the last wet and first dry sample; NaN if the column is dry at z_lo.
    """
    prev_z = z_lo
    prev_w, _, _, _ = interpolate_at(S, prm, cstart, xp, z_lo)
    if prev_w < 0.5:
        return math.nan
    z = z_lo + dz
    while z <= z_hi:
        wz, _, _, _ = interpolate_at(S, prm, cstart, xp, z)
        if wz < 0.5:
            return prev_z + (prev_w - 0.5) / (prev_w - wz) * (z - prev_z)
        prev_z, prev_w = z, wz
        z += dz
    return z_hi


@serial
def volume_beyond(S, xp):
    """Volume (per metre width) of fluid, in play or retired, lying at x > xp."""
    total = 0.0
    for i in range(S.shape[1]):
        kind = S[KIND, i]
        if (kind == FLUID or kind == RETIRED) and S[X, i] > xp:
            total += S[MASS, i] / S[RHO, i]
    return total


@parallel
def sample_points(S, prm, cstart, xs, zs, kinds, z_hi, dz, out):
    """All gauges at once into out (n_gauges, 2): kind 0 surface level (scanned up from zs),
    1 velocity (u, w at zs), 2 pressure (p at zs), 3 fluid volume beyond xs."""
    for g in prange(xs.shape[0]):
        if kinds[g] == 3:
            out[g, 0] = volume_beyond(S, xs[g])
            out[g, 1] = math.nan
        elif kinds[g] == 0:
            out[g, 0] = surface_level(S, prm, cstart, xs[g], zs[g], z_hi, dz)
            out[g, 1] = math.nan
        else:
            wsum, u, w, p = interpolate_at(S, prm, cstart, xs[g], zs[g])
            if kinds[g] == 1:
                out[g, 0], out[g, 1] = u, w
            else:
                out[g, 0], out[g, 1] = p, math.nan


def gauge_buffer(n_gauges: int) -> np.ndarray:
    """Preallocated output of `sample_points`."""
    return np.zeros((n_gauges, 2), dtype=np.float64)

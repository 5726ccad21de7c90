"""The bed's Stokes layer, too thin for any spacing, stood in for by its effect on the mean flow
(`sph.bed_layer`): over a free-slip bed, the near-bed band's mean velocity is relaxed towards
the steady streaming that a laminar Stokes layer drives at its edge (Longuet-Higgins 1953),
computed from the band's own oscillation; along a sloped face, optionally, the velocity along
it. docs/theory/bed-layer.md gives the formula and its
limits."""

import math

import numpy as np

from .jit import kernel, parallel, prange, serial
from .state import FLUID, KIND, U, W, X, Z


@kernel
def band_station(S, i, x0, width, band_top, band_slope):
    """The station whose band fluid particle i is in, or -1: below the station's top line,
    band_top at the station's centre rising at band_slope (0 over a flat bed; a sloped face's
    slope, the top then the face's line raised by the band's thickness across it)."""
    j = int(math.floor((S[X, i] - x0) / width))
    if 0 <= j < band_top.shape[0]:
        top = band_top[j] + band_slope[j] * (S[X, i] - (x0 + (j + 0.5) * width))
        if S[Z, i] < top:
            return j
    return -1


@serial
def sample_bed_band(S, n, x0, width, band_top, band_slope, tx, tz, sum_u, count):
    """Per station (width `width` from x0), the sum and the count of the velocity along the bed,
    u tx + w tz ((tx, tz) the station's unit tangent; (1, 0) over a flat bed), over the fluid
    particles in the station's band. Serial: it scatters into shared stations, once per
    sample."""
    nst = sum_u.shape[0]
    for j in range(nst):
        sum_u[j] = 0.0
        count[j] = 0.0
    for i in range(n):
        if S[KIND, i] != FLUID:
            continue
        j = band_station(S, i, x0, width, band_top, band_slope)
        if j >= 0:
            if tz[j] == 0.0:
                sum_u[j] += S[U, i]
            else:
                sum_u[j] += S[U, i] * tx[j] + S[W, i] * tz[j]
            count[j] += 1.0


@parallel
def nudge_bed_band(S, n, x0, width, band_top, band_slope, tx, tz, du):
    """The velocity along the bed += du[station] for every fluid particle in a station's band:
    the relaxation's impulse over one sampling interval (no race: each particle writes only its
    own velocity)."""
    for i in prange(n):
        if S[KIND, i] != FLUID:
            continue
        j = band_station(S, i, x0, width, band_top, band_slope)
        if j >= 0:
            if tz[j] == 0.0:
                S[U, i] += du[j]
            else:
                S[U, i] += du[j] * tx[j]
                S[W, i] += du[j] * tz[j]


def edge_streaming(amplitude: np.ndarray, gradient: np.ndarray, omega: float) -> np.ndarray:
    """The Eulerian streaming at the edge of a laminar Stokes layer under a near-bed velocity
    Re{U(x) exp(i omega t)}: u_s = -(3 / (4 omega)) Re{(1 - i) U* dU/dx} (Longuet-Higgins 1953;
    a standing wave's -(3 / (4 omega)) U dU/dx and a progressive wave's (3/4) |U|^2 k / omega are
    its two limits)."""
    return -0.75 / omega * np.real((1.0 - 1.0j) * np.conj(amplitude) * gradient)


def local_fit(x: np.ndarray, f: np.ndarray, weight: np.ndarray, half_width: float,
              period: float | None) -> tuple[np.ndarray, np.ndarray]:
    """(f, d f / dx) at each of the evenly spaced stations x from a weighted cubic fitted over
    the stations within half_width (across the seam where the flume is periodic, `period` its
    length, the stations then spanning it): the noise of a few particles a station averaged
    out over the fit's reach. A cubic, because a straight line's value and slope of a sine over
    +-22.5 degrees are 2.6 % and 1.5 % short, and the streaming goes as their product; the
    cubic's are within 0.05 %. nan where fewer than five stations with weight lie in reach.
    f may be (n, m): its columns, fitted over the same stations, share one solve."""
    n = x.size
    step = (x[-1] - x[0]) / (n - 1) if n > 1 else half_width
    # a station is in reach once, even where the period is short beside the fit
    reach = min(int(half_width / step + 1e-9), (n - 1) // 2 if period is not None else n - 1)
    offsets = np.arange(-reach, reach + 1)
    index = np.arange(n)[:, None] + offsets[None, :]  # (station, neighbour)
    inside = (index >= 0) & (index < n)
    if period is not None:
        index, inside = index % n, np.ones_like(inside)
    index = np.clip(index, 0, n - 1)
    column = f.ndim == 1
    f = f[:, None] if column else f
    good = (weight > 0) & np.isfinite(f).all(axis=1)
    w = np.where(inside & good[index], weight[index], 0.0)
    s = offsets * step / half_width  # scaled, so the normal equations stay well conditioned
    powers = s[:, None] ** np.arange(7)  # (neighbour, s^0 .. s^6)
    # a sum in a fixed order, not a BLAS product (whose round-off moves with its thread count)
    normal = (w[:, :, None] * powers[None, :, :]).sum(axis=1)
    normal = normal[:, np.arange(4)[:, None] + np.arange(4)[None, :]]  # (station, 4, 4)
    weighted = w[:, :, None] * np.where(good[:, None], f, 0.0)[index]  # (station, neighbour, m)
    rhs = np.einsum("jim,ik->jkm", weighted, powers[:, :4])
    value = np.full(f.shape, np.nan, dtype=np.result_type(f, float))
    slope = np.full(f.shape, np.nan, dtype=np.result_type(f, float))
    enough = (w > 0).sum(axis=1) >= 5
    if enough.any():
        coef = np.linalg.solve(normal[enough], rhs[enough])  # (station, 4, m)
        value[enough] = coef[:, 0]
        slope[enough] = coef[:, 1] / half_width
    return (value[:, 0], slope[:, 0]) if column else (value, slope)

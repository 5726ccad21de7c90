"""SPH interpolation at fixed points, for gauges: first-order corrected fluid sums, with the
walls' share of the kernel taken out of the wet fraction that finds the surface."""

import math

import numpy as np

from .boundary_mdbc import ghost_extrapolation
from .cells import cell_coords, fluid_segment, row_segment, row_segments, wrapped_x
from .jit import parallel, prange, serial
from .kernel import cubic_grad_factor, cubic_w
from .params import BOUNDARY, BOUNDARY_LENNARD_JONES, CELL_REACH, SIGMA, H
from .state import FLUID, KIND, MASS, RETIRED, RHO, P, U, W, X, Z


@serial
def interpolate_at(S, prm, cstart, xp, zp):
    """At (xp, zp): u, w, p from the fluid by the first-order corrected interpolation (Liu &
    Liu 2006; exact for linear fields, so a support cut by a wall or the surface does not
    shift the reading), Shepard averages where the fluid around does not fix a gradient
    (boundary_mdbc.py's test); NaN with no fluid around. Lennard-Jones walls: Shepard
    averages."""
    h, sigma = prm[H], prm[SIGMA]
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
    bu0 = bu1 = bu2 = bw0 = bw1 = bw2 = bp0 = bp1 = bp2 = 0.0
    xp = wrapped_x(xp, prm)
    ix, iz = cell_coords(xp, zp, prm)
    for jz in range(iz - reach, iz + reach + 1):
        for seg in range(segments):
            if not fluid_segment(seg, prm):  # the fluid's ranges alone
                continue
            first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
            xp_image = xp + shift  # as this range sees it
            for b in range(first, last):
                if S[KIND, b] != FLUID:
                    continue
                dx = xp_image - S[X, b]
                dz = zp - S[Z, b]
                r2 = dx * dx + dz * dz
                if r2 >= support2:
                    continue
                r = math.sqrt(r2)
                v = S[MASS, b] / S[RHO, b]
                w = v * cubic_w(r / h, sigma)
                f = v * cubic_grad_factor(r / h, r, h, sigma)
                gx, gz = f * dx, f * dz
                ex, ez = -dx, -dz
                a00 += w
                a01 += ex * w
                a02 += ez * w
                a10 += gx
                a11 += ex * gx
                a12 += ez * gx
                a20 += gz
                a21 += ex * gz
                a22 += ez * gz
                u_b, w_b, p_b = S[U, b], S[W, b], S[P, b]
                bu0 += u_b * w
                bu1 += u_b * gx
                bu2 += u_b * gz
                bw0 += w_b * w
                bw1 += w_b * gx
                bw2 += w_b * gz
                bp0 += p_b * w
                bp1 += p_b * gx
                bp2 += p_b * gz
    if a00 <= 0.0:
        return math.nan, math.nan, math.nan
    if int(prm[BOUNDARY]) == BOUNDARY_LENNARD_JONES:
        # the paper's walls: eq. (10) carries the load in the rows next to them, so the
        # water's pressure there is no field to extend; Shepard averages, as the paper's
        return bu0 / a00, bw0 / a00, bp0 / a00
    u = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, bu0, bu1, bu2,
                            bu0 / a00, h, 0.0, 0.0, 0.0)
    w = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, bw0, bw1, bw2,
                            bw0 / a00, h, 0.0, 0.0, 0.0)
    p = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, bp0, bp1, bp2,
                            bp0 / a00, h, 0.0, 0.0, 0.0)
    return u, w, p


@serial
def wet_fraction(S, prm, cstart, xp, zp):
    """At (xp, zp): sum_f V W / (1 - sum_w V W), the fluid's share of the kernel that walls
    leave (1 in water beside a wall as far from it); the fluid's kernel sum alone beside
    Lennard-Jones walls. What the surface and run-up scans read, without interpolate_at's
    corrected values."""
    h, sigma = prm[H], prm[SIGMA]
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    fluid = 0.0
    wall = 0.0
    xp = wrapped_x(xp, prm)
    ix, iz = cell_coords(xp, zp, prm)
    for jz in range(iz - reach, iz + reach + 1):
        for seg in range(segments):
            first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
            xp_image = xp + shift  # as this range sees it
            for b in range(first, last):
                kind = S[KIND, b]
                if kind == RETIRED:
                    continue
                dx = xp_image - S[X, b]
                dz = zp - S[Z, b]
                r2 = dx * dx + dz * dz
                if r2 >= support2:
                    continue
                w = S[MASS, b] / S[RHO, b] * cubic_w(math.sqrt(r2) / h, sigma)
                if kind == FLUID:
                    fluid += w
                else:
                    wall += w
    if int(prm[BOUNDARY]) == BOUNDARY_LENNARD_JONES:
        return fluid
    return fluid / max(1.0 - wall, 0.2)  # a point inside the solid has no fluid share to find


FULL = 0.99  # of the kernel sum's plateau: the water fills the kernel there (beyond its noise)


@serial
def surface_level(S, prm, cstart, xp, z_lo, z_hi, dz):
    """Free surface above (xp, z_lo): the water's depth in the column as the kernel spreads it,
    z_lo plus the wet fraction's integral (trapezoids of dz) up to where no fluid is within the
    kernel's reach (droplets higher up left out).

    The integral over a column of sum_f V_f W is sum_f V_f times the kernel's marginal in x, the
    water's volume per length there, however its particles are arranged under the surface; a
    threshold (where the wet fraction falls below 1/2) follows the arrangement instead, and
    rises as the lattice's top rows fill in while the water's volume and its highest particle
    stay put (0.2 dx in 30 s, a still tank at dx 0.04). Beside Lennard-Jones walls, which the
    wet fraction does not take out, the fluid's kernel sum is short wherever a wall or the bed
    cuts the kernel: there the integral is taken over its plateau (its highest value in the
    column) from the highest point where it reaches FULL of that. NaN if the column is dry
    (wet fraction below 1/2) at z_lo.
    """
    w = wet_fraction(S, prm, cstart, xp, z_lo)
    if w < 0.5:
        return math.nan
    cut = int(prm[BOUNDARY]) == BOUNDARY_LENNARD_JONES
    # beside Lennard-Jones walls the plateau is the highest value so far: the base is always at
    # or above the highest value's sample, so from there on the plateau is the column's own
    plateau = w if cut else 1.0
    prev_w = 1.0 if cut else w
    base, depth = z_lo, 0.0
    z = z_lo + dz
    while z <= z_hi:
        w = wet_fraction(S, prm, cstart, xp, z)
        if cut and w >= FULL * plateau:
            plateau = max(plateau, w)
            base, depth = z, 0.0
        else:
            depth += 0.5 * (prev_w + w / plateau) * dz
            if w == 0.0:
                break
        prev_w = w / plateau
        z += dz
    return base + depth


@serial
def surface_crossing(S, prm, cstart, xp, z_lo, z_hi, dz):
    """Free surface above (xp, z_lo) as DualSPHysics' gauges read it: the first height where the
    wet fraction falls below 1/2 (scanned up in steps dz, linear between the last wet and the
    first dry sample); NaN if the column is dry at z_lo. It follows where the particles stand,
    so it reads a wave's amplitude nearer its energy's than surface_level does, and it follows
    their arrangement under the surface too, so a still level read so rises as the top rows
    fill in (docs/verification/surface_gauge.md)."""
    prev_z = z_lo
    prev_w = wet_fraction(S, prm, cstart, xp, z_lo)
    if prev_w < 0.5:
        return math.nan
    z = z_lo + dz
    while z <= z_hi:
        wz = wet_fraction(S, prm, cstart, xp, z)
        if wz < 0.5:
            return prev_z + (prev_w - 0.5) / (prev_w - wz) * (z - prev_z)
        prev_z, prev_w = z, wz
        z += dz
    return z_hi


@serial
def runup_level(S, prm, cstart, x0, z0, tx, tz, nx, nz, offset, length, ds, bridge, share):
    """Run-up along a face, as a wire `offset` in front of it reads it: from (x0, z0) on the
    face (the wire at (x0, z0) + offset (nx, nz)), up along (tx, tz) in steps ds, the height
    where the water's surface crosses the wire (the wet fraction falls through `share`, what a
    level surface gives there: surface_share) for the last time before a dry stretch longer
    than `bridge`: a shorter dry stretch in the water (the gaps between the particles that
    slide down a wall) does not end the wetted length, a drop farther up does not extend it.
    The start's height if the start is dry, the wire's end if the water reaches it."""
    px, pz = x0 + offset * nx, z0 + offset * nz
    wet = wet_fraction(S, prm, cstart, px, pz)
    if wet < share:
        return pz
    prev_s, prev_w = 0.0, wet
    s_wet = -1.0  # where the wire last went dry, along it (-1: wet so far)
    s = ds
    while s <= length:
        wet = wet_fraction(S, prm, cstart, px + s * tx, pz + s * tz)
        if wet < share <= prev_w:
            s_wet = prev_s + (prev_w - share) / (prev_w - wet) * (s - prev_s)
        elif wet >= share:
            s_wet = -1.0
        if s_wet >= 0.0 and s - s_wet > bridge:
            return pz + s_wet * tz
        prev_s, prev_w = s, wet
        s += ds
    if s_wet >= 0.0:
        return pz + s_wet * tz
    return pz + length * tz


@serial
def surface_share(nx, nz, offset, h, sigma):
    """The wet fraction (wet_fraction's, beside layered walls) at a point `offset` in front of a
    straight face of normal (nx, nz) into the water, at the height of a level surface: the
    kernel's integral over the water (below the point, in front of the face) over that in front
    of the face. 1/2 at a vertical wall; less on a sloped face, where the water beside the point
    is a wedge, so that a threshold of 1/2 puts the surface there half a spacing low (dx 0.05,
    a 2:1 face: the share is 0.27). A midpoint rule on 400 x 400 cells of the support's
    square."""
    m = 400
    step = 4.0 * h / m
    water = 0.0
    open_ = 0.0
    for i in range(m):
        x = -2.0 * h + (i + 0.5) * step
        for j in range(m):
            z = -2.0 * h + (j + 0.5) * step
            w = cubic_w(math.sqrt(x * x + z * z) / h, sigma)
            if w == 0.0:
                continue
            if x * nx + z * nz >= -offset:
                open_ += w
                if z < 0.0:
                    water += w
    return water / open_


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
    """All gauges at once into out (n_gauges, 2): kind 0 surface level (the column's depth,
    scanned up from zs), 1 velocity (u, w at zs), 2 pressure (p at zs), 3 fluid volume beyond
    xs, 4 surface level where the wet fraction falls through 1/2."""
    for g in prange(xs.shape[0]):
        if kinds[g] == 3:
            out[g, 0] = volume_beyond(S, xs[g])
            out[g, 1] = math.nan
        elif kinds[g] == 0:
            out[g, 0] = surface_level(S, prm, cstart, xs[g], zs[g], z_hi, dz)
            out[g, 1] = math.nan
        elif kinds[g] == 4:
            out[g, 0] = surface_crossing(S, prm, cstart, xs[g], zs[g], z_hi, dz)
            out[g, 1] = math.nan
        else:
            u, w, p = interpolate_at(S, prm, cstart, xs[g], zs[g])
            if kinds[g] == 1:
                out[g, 0], out[g, 1] = u, w
            else:
                out[g, 0], out[g, 1] = p, math.nan


def gauge_buffer(n_gauges: int) -> np.ndarray:
    """Preallocated output of `sample_points`."""
    return np.zeros((n_gauges, 2), dtype=np.float64)

"""Modified dynamic boundary (mDBC, English et al. 2021): a boundary particle's density is the
fluid's density interpolated, first-order consistently, at a ghost node mirrored into the fluid
along the wall normal, then extrapolated back to the particle along that normal.

The gradient is trusted only where the ghost's neighbours fix it: a ghost under a thin film or
at a jet's edge has a nearly singular system, whose solution turns the water's noise into wild
wall densities (50x the noise over a 2.5-particle film; at a dam break's impact a stalled time
step and particles through the wall). There a Shepard average stands in, as DualSPHysics'
newer mDBC also does on a condition number: of the water's densities each carried
hydrostatically to the boundary particle's own height, and never below rho0. So a wall
particle above the water, whose ghost reaches only the water below it, stays at the
atmosphere's pressure instead of taking that water's (a plain Shepard average gave the dry
top of a still tank's side wall 0.3-0.4 kPa, which pushed the water off it and set the tank
sloshing), and one under a film carries the film's pressure plus its own depth below it. Such
a particle, its ghost out of the water, takes part in the water's pressure term only as far as
its ghost is wet (pressure_terms_against_mdbc)."""

import math

from .cells import boundary_end, cell_coords, fluid_segment, row_segment, row_segments, wrapped_x
from .diffusion import hydrostatic_density_step
from .jit import kernel, parallel, prange
from .kernel import kernel_grad_factor, kernel_w
from .params import (
    BOUNDARY,
    BOUNDARY_MDBC,
    CELL_REACH,
    GAMMA,
    GZ,
    KERNEL,
    MDBC_VELOCITY,
    MDBC_VELOCITY_FREE_SLIP,
    MDBC_VELOCITY_ZERO,
    PADDLE_BOUNDARY,
    RHO_REF,
    SIGMA_K,
    H,
)
from .sharing import dealt_slice, slice_bounds, slice_count, thread_count
from .state import (
    FIXED,
    FLUID,
    KIND,
    LAPSE,
    MASS,
    NX,
    NZ,
    PADDLE,
    RHO,
    UV,
    WD,
    WET,
    WV,
    U,
    W,
    X,
    Z,
)
from .terms import lennard_jones_factor

DET_MIN = 1e-3  # below it the corrected system is ill-posed (too few fluid neighbours)
COND_MAX = 50.0  # above it (length-free infinity-norm condition number) the gradient is not trusted
# an mDBC particle at the atmosphere's pressure takes part in the water's pressure term in
# proportion to its ghost's kernel sum of water up to this, in full above it: the sum is about
# 0.5-0.7 at the top row's height, 0.2-0.3 one row above and under 0.1 two rows above
WET_MIN = 0.5


@parallel
def mdbc_density(S, n, prm, cstart):
    """rho_a = rho_g + (r_a - r_g) . grad rho_g with r_g = r_a + 2 d_a n_a, where [rho_g,
    grad rho_g] solves the 3x3 corrected-SPH system of the fluid around r_g (Liu & Liu 2006);
    with too few neighbours or a condition number above COND_MAX (the system made length-free:
    unknowns rho, h grad rho) the hydrostatic Shepard average, with none rho0. Reads fluid
    rows, writes only boundary rows, so the parallel loop has no races."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    rho_ref, gamma, g = prm[RHO_REF], prm[GAMMA], -prm[GZ]
    walls = int(prm[BOUNDARY]) == BOUNDARY_MDBC
    paddle = walls or prm[PADDLE_BOUNDARY] > 0.0  # or the paddle alone, beside dynamic walls
    mirrored = int(prm[MDBC_VELOCITY]) != MDBC_VELOCITY_ZERO  # no_slip or free_slip
    free_slip = int(prm[MDBC_VELOCITY]) == MDBC_VELOCITY_FREE_SLIP
    nb = boundary_end(cstart, prm, n)
    threads = thread_count(prm)
    for j in prange(slice_count(threads)):  # the walls' work shared (sharing.py)
        lo_b, hi_b, _, _ = slice_bounds(dealt_slice(j, threads), nb, n, threads)
        for a in range(lo_b, hi_b):
            k = S[KIND, a]
            if not ((k == FIXED and walls) or (k == PADDLE and paddle)):
                continue
            nx, nz, d = S[NX, a], S[NZ, a], S[WD, a]
            xg = wrapped_x(S[X, a] + 2.0 * d * nx, prm)
            zg = S[Z, a] + 2.0 * d * nz
            # A (3x3, row-major) and the right-hand side
            a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
            b0 = b1 = b2 = b3 = 0.0
            u0 = u1 = u2 = w0 = w1 = w2 = 0.0  # the velocity's right-hand sides (mirrored)
            ix, iz = cell_coords(xg, zg, prm)
            for jz in range(iz - reach, iz + reach + 1):
                for seg in range(segments):
                    if not fluid_segment(seg, prm):  # the fluid's ranges alone
                        continue
                    first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                    xg_image = xg + shift  # as this range sees it
                    for b in range(first, last):
                        if S[KIND, b] != FLUID:
                            continue
                        dx = xg_image - S[X, b]
                        dz = zg - S[Z, b]
                        r2 = dx * dx + dz * dz
                        if r2 >= support2:
                            continue
                        r = math.sqrt(r2)
                        q = r / h
                        v = S[MASS, b] / S[RHO, b]
                        w = kernel_w(q, sigma, code) * v
                        f = kernel_grad_factor(q, r, h, sigma, code) * v
                        gx, gz = f * dx, f * dz  # V_b grad_g W(r_g - r_b)
                        ex, ez = -dx, -dz  # r_b - r_g
                        rho_b = S[RHO, b]
                        a00 += w
                        a01 += ex * w
                        a02 += ez * w
                        a10 += gx
                        a11 += ex * gx
                        a12 += ez * gx
                        a20 += gz
                        a21 += ex * gz
                        a22 += ez * gz
                        b0 += rho_b * w
                        b1 += rho_b * gx
                        b2 += rho_b * gz
                        # b's density carried to a's height along still water's profile
                        # through b: rho_b + (rho^H_a - rho^H_b)
                        b3 += (rho_b + hydrostatic_density_step(rho_b, g * S[LAPSE, b], gamma,
                                                                S[Z, b] - S[Z, a])) * w
                        if mirrored:
                            ub, wb = S[U, b], S[W, b]
                            u0 += ub * w
                            u1 += ub * gx
                            u2 += ub * gz
                            w0 += wb * w
                            w1 += wb * gx
                            w2 += wb * gz
            S[WET, a] = a00
            shepard = b3 / a00 if a00 > 0.0 else rho_ref
            # never below the atmosphere's: a wall does not pull on the water
            S[RHO, a] = max(ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                                b0, b1, b2, shepard, h, d, nx, nz), rho_ref)
            if mirrored:
                # no_slip, v_a = 2 v_wall - v_ghost: the profile through the ghost and the particle
                # meets the wall's velocity at the face, halfway (d = 0: the ghost's own value);
                # free_slip: only the normal part is mirrored, so the face carries no shear
                ug = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, u0, u1, u2,
                                         u0 / a00 if a00 > 0.0 else 0.0, h, 0.0, nx, nz)
                wg = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, w0, w1, w2,
                                         w0 / a00 if a00 > 0.0 else 0.0, h, 0.0, nx, nz)
                if free_slip:
                    vn = (ug - S[U, a]) * nx + (wg - S[W, a]) * nz
                    S[UV, a] = ug - 2.0 * vn * nx
                    S[WV, a] = wg - 2.0 * vn * nz
                else:
                    S[UV, a] = 2.0 * S[U, a] - ug
                    S[WV, a] = 2.0 * S[W, a] - wg


@kernel
def ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, b0, b1, b2, fallback, h, d,
                        nx, nz):
    """A field at a point 2 d n behind a ghost from the ghost's sums: the corrected system
    [A][f_g, grad f_g] = b solved and extrapolated over -2 d n; `fallback` (the caller's
    Shepard average) where the system is empty, singular or ill-conditioned."""
    if a00 <= 0.0:
        return fallback
    # the system in length-free form (unknowns rho, h d rho/dx, h d rho/dz): its
    # condition number says whether the ghost's neighbours fix a gradient at all
    c01, c02 = a01 / h, a02 / h
    c10, c20 = a10 * h, a20 * h
    m00 = a11 * a22 - a12 * a21
    m01 = c10 * a22 - a12 * c20
    m02 = c10 * a21 - a11 * c20
    det = a00 * m00 - c01 * m01 + c02 * m02
    if abs(det) < DET_MIN * a00 * a00 * a00:
        return fallback
    # inverse by cofactors (row-major i00 .. i22)
    i00 = m00 / det
    i01 = -(c01 * a22 - c02 * a21) / det
    i02 = (c01 * a12 - c02 * a11) / det
    i10 = -m01 / det
    i11 = (a00 * a22 - c02 * c20) / det
    i12 = -(a00 * a12 - c02 * c10) / det
    i20 = m02 / det
    i21 = -(a00 * a21 - c01 * c20) / det
    i22 = (a00 * a11 - c01 * c10) / det
    norm_a = max(abs(a00) + abs(c01) + abs(c02), abs(c10) + abs(a11) + abs(a12),
                 abs(c20) + abs(a21) + abs(a22))
    norm_i = max(abs(i00) + abs(i01) + abs(i02), abs(i10) + abs(i11) + abs(i12),
                 abs(i20) + abs(i21) + abs(i22))
    if norm_a * norm_i > COND_MAX:
        return fallback
    e1, e2 = b1 * h, b2 * h
    rho_g = i00 * b0 + i01 * e1 + i02 * e2
    gxr = (i10 * b0 + i11 * e1 + i12 * e2) / h
    gzr = (i20 * b0 + i21 * e1 + i22 * e2) / h
    return rho_g - 2.0 * d * (nx * gxr + nz * gzr)


@kernel
def contact_guard_factor(r2, vdotr, r0, d_coef, n1, n2, c0):
    """The contact guard between a fluid and an mDBC particle, f with acceleration f (r_a -
    r_b): eq. (10) with r0 = sph.mdbc_guard dx (0.6) and its damping (contact_damping_factor).
    The mDBC particle's pressure comes from the water's, so a film at rho0 is not pushed back
    as it closes on the wall, and the kernel's gradient vanishes as r -> 0. In flow along a
    wall the nearest boundary particle is a spacing away, so it acts only on a particle about
    to pass; above 0.5 because the gap between two particles of a row is half a spacing from
    each."""
    return lennard_jones_factor(r2, r0, d_coef, n1, n2) + contact_damping_factor(r2, vdotr, r0,
                                                                                 c0)


@kernel
def contact_damping_factor(r2, vdotr, r0, c0):
    """The contact guard's dissipative half, f with acceleration f (r_a - r_b): (c0 / r0) v_n
    (1 - r / r0) for a fluid particle closing on an mDBC particle (v_n = -v_ab . r_ab / r > 0)
    nearer than r0, else 0. The rate c0 / r0 is the water-hammer deceleration (rho0 c0 v_n on
    a particle's face, over its mass) spread over the guard's reach: it takes the closing speed
    out before the spring of eq. (10) has to, whose force grows as r^-13 and would shrink the
    time step a thousandfold for a jet arriving at a few metres a second. c0 / r0 times the
    step (at most 0.6 dx / c0 under CFL 0.3 and h = 2 dx) stays below 1, so the explicit
    update does not overshoot; two boundary particles a spacing apart cannot both be near."""
    if vdotr >= 0.0 or r2 >= r0 * r0:
        return 0.0
    r = math.sqrt(r2)
    return -(c0 / r0) * vdotr / r2 * (1.0 - r / r0)


@kernel
def pressure_terms_against_mdbc(pr2_a, pr2_b, wet_b, dx, dz, nx, nz):
    """The fluid particle's and the mDBC particle's p / rho^2 in their pair. Behind the
    particle (on its solid side, r_ab . n_b < 0: overtopped water falling past a wall's back),
    where its pressure, the water's in front of it, means nothing, the water's share is at
    most 0, so its own tension does not hold it to the wall's back. A particle at rho0 whose
    ghost sees less than WET_MIN of water is the wall above the water, partly dry: both shares
    scaled by its wetness, so that it pushes the water off itself only as far as it is wet (the
    water's share p_a / rho_a^2 pushes it away from every neighbour present, and the dry wall
    pushed a still tank's top corners off its walls, where the air elsewhere beyond the surface
    pushes nothing, and set the tank sloshing). At rho0 with its
    ghost in water it is the wall under water in tension, and keeps its part."""
    if dx * nx + dz * nz < 0.0:
        pr2_a = max(pr2_a, 0.0)
    if pr2_b <= 0.0 and wet_b < WET_MIN:
        share = wet_b / WET_MIN
        return share * pr2_a, share * pr2_b
    return pr2_a, pr2_b

"""Modified dynamic boundary (mDBC, English et al. 2021): a boundary particle's density is the
fluid's density interpolated, first-order consistently, at a ghost node mirrored into the fluid
along the wall normal, then extrapolated back to the particle along that normal.

The gradient is trusted only where the ghost's neighbours fix it: a ghost under a thin film or
at a jet's edge has a nearly singular system, whose solution turns the water's noise into wild
wall densities (50x the noise over a 2.5-particle film; at a dam break's impact a stalled time
step and particles through the wall). There the Shepard average stands in, as DualSPHysics'
newer mDBC also does on a condition number."""

import math

from .cells import cell_coords, row_span
from .jit import kernel, parallel, prange
from .kernel import kernel_grad_factor, kernel_w
from .params import BOUNDARY, BOUNDARY_MDBC, CELL_REACH, KERNEL, MDBC_PADDLE, RHO_REF, SIGMA_K, H
from .state import FIXED, FLUID, KIND, MASS, NX, NZ, PADDLE, RHO, WD, X, Z
from .terms import lennard_jones_factor

DET_MIN = 1e-3  # below it the corrected system is ill-posed (too few fluid neighbours)
COND_MAX = 50.0  # above it (length-free infinity-norm condition number) the gradient is not trusted


@parallel
def mdbc_density(S, n, prm, cstart):
    """rho_a = rho_g + (r_a - r_g) . grad rho_g with r_g = r_a + 2 d_a n_a, where [rho_g,
    grad rho_g] solves the 3x3 corrected-SPH system of the fluid around r_g (Liu & Liu 2006);
    with too few neighbours or a condition number above COND_MAX (the system made length-free:
    unknowns rho, h grad rho) a Shepard average, with none rho0. Reads fluid rows, writes only
    boundary rows, so the parallel loop has no races."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    reach = int(prm[CELL_REACH])
    support2 = 4.0 * h * h
    rho_ref = prm[RHO_REF]
    walls = int(prm[BOUNDARY]) == BOUNDARY_MDBC
    paddle = walls or prm[MDBC_PADDLE] > 0.0  # or the paddle alone, beside dynamic walls
    for a in prange(n):
        k = S[KIND, a]
        if not ((k == FIXED and walls) or (k == PADDLE and paddle)):
            continue
        nx, nz, d = S[NX, a], S[NZ, a], S[WD, a]
        xg = S[X, a] + 2.0 * d * nx
        zg = S[Z, a] + 2.0 * d * nz
        # A (3x3, row-major) and the right-hand side
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        b0 = b1 = b2 = 0.0
        ix, iz = cell_coords(xg, zg, prm)
        for jz in range(iz - reach, iz + reach + 1):
            first, last = row_span(cstart, prm, ix, jz, reach)
            for b in range(first, last):
                if S[KIND, b] != FLUID:
                    continue
                dx = xg - S[X, b]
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
        S[RHO, a] = ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                        b0, b1, b2, h, d, nx, nz, rho_ref)


@kernel
def ghost_extrapolation(a00, a01, a02, a10, a11, a12, a20, a21, a22, b0, b1, b2, h, d, nx, nz,
                        rho_ref):
    """The boundary particle's density from its ghost's sums: the corrected system [A][rho_g,
    grad rho_g] = b solved and extrapolated over -2 d n; the Shepard average b0 / a00 where the
    system is singular or ill-conditioned; rho0 with no fluid at all."""
    if a00 <= 0.0:
        return rho_ref
    # the system in length-free form (unknowns rho, h d rho/dx, h d rho/dz): its
    # condition number says whether the ghost's neighbours fix a gradient at all
    c01, c02 = a01 / h, a02 / h
    c10, c20 = a10 * h, a20 * h
    m00 = a11 * a22 - a12 * a21
    m01 = c10 * a22 - a12 * c20
    m02 = c10 * a21 - a11 * c20
    det = a00 * m00 - c01 * m01 + c02 * m02
    if abs(det) < DET_MIN * a00 * a00 * a00:
        return b0 / a00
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
        return b0 / a00
    e1, e2 = b1 * h, b2 * h
    rho_g = i00 * b0 + i01 * e1 + i02 * e2
    gxr = (i10 * b0 + i11 * e1 + i12 * e2) / h
    gzr = (i20 * b0 + i21 * e1 + i22 * e2) / h
    return rho_g - 2.0 * d * (nx * gxr + nz * gzr)


@kernel
def contact_guard_factor(r2, r0, d_coef, n1, n2):
    """Eq. (10) with r0 = sph.mdbc_guard dx (0.6), between a fluid and an mDBC particle: the
    latter's pressure comes from the water's, so a film at rho0 is not pushed back as it closes
    on the wall, and the kernel's gradient vanishes as r -> 0. In flow along a wall the nearest
    boundary particle is a spacing away, so it acts only on a particle about to pass; above 0.5
    because the gap between two particles of a row is half a spacing from each."""
    return lennard_jones_factor(r2, r0, d_coef, n1, n2)

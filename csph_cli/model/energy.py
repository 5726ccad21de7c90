"""The energy budget of the fluid: kinetic, potential, elastic (Tait) and the walls' stored
energy (the Lennard-Jones springs, or the dynamic boundary particles' own elastic energy)."""

import math

from .cells import cell_coords, row_segment, row_segments
from .jit import parallel, prange
from .params import (
    B_TAIT,
    BOUNDARY,
    BOUNDARY_LENNARD_JONES,
    BOUNDARY_MDBC,
    CELL_REACH,
    GAMMA,
    GUARD_R0,
    GZ,
    LJ_D,
    LJ_N1,
    LJ_N2,
    LJ_R0,
    PADDLE_BOUNDARY,
    RHO_REF,
)
from .state import FIXED, FLUID, KIND, MASS, PADDLE, RHO, U, W, X, Z


@parallel
def energies(S, prm, cstart):
    """(kinetic, potential, elastic, wall) energy of the fluid, J per metre width.

    elastic: m e(rho) with e = int_rho0^rho p / rho'^2 drho' for eq. (9);
    wall: the potential of the Lennard-Jones force (10), U(r) = D [((r0/r)^n1 - 1)/n1 -
    ((r0/r)^n2 - 1)/n2] for r < r0; with dynamic boundary particles, their own m e(rho) (their
    density follows continuity, so the work of their pressure on the fluid is stored there;
    mDBC particles, whose density is set from the water, store nothing but the same potential
    with r0 = the contact guard's radius, where sph.mdbc_guard is on). So kinetic +
    potential + elastic + wall changes only by the paddle's work and by what viscosity, density
    diffusion, XSPH and the Shepard filter dissipate.
    """
    rho0, b, gamma, g = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], -prm[GZ]
    boundary = int(prm[BOUNDARY])
    springs = boundary == BOUNDARY_LENNARD_JONES
    mdbc_walls = boundary == BOUNDARY_MDBC
    mdbc_paddle = mdbc_walls or prm[PADDLE_BOUNDARY] > 0.0
    d_lj, r0, n1, n2 = prm[LJ_D], prm[LJ_R0], prm[LJ_N1], prm[LJ_N2]
    guard_r0 = prm[GUARD_R0]  # the contact guard, set only where mDBC particles exist
    guard = guard_r0 > 0.0
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    scale = b / (rho0 ** gamma * (gamma - 1.0))
    kinetic = 0.0
    potential = 0.0
    elastic = 0.0
    wall = 0.0
    for a in prange(S.shape[1]):
        kind = S[KIND, a]
        if kind != FLUID:
            if springs or not (kind == FIXED or kind == PADDLE):
                continue
            if (kind == FIXED and mdbc_walls) or (kind == PADDLE and mdbc_paddle):
                continue
            rho = S[RHO, a]
            wall += S[MASS, a] * (scale * (rho ** (gamma - 1.0) - rho0 ** (gamma - 1.0))
                                  + b * (1.0 / rho - 1.0 / rho0))
            continue
        m, rho = S[MASS, a], S[RHO, a]
        kinetic += 0.5 * m * (S[U, a] ** 2 + S[W, a] ** 2)
        potential += m * g * S[Z, a]
        elastic += m * (scale * (rho ** (gamma - 1.0) - rho0 ** (gamma - 1.0))
                        + b * (1.0 / rho - 1.0 / rho0))
        if not (springs or guard):
            continue
        # the springs of eq. (10): every wall particle, or the mDBC ones the guard acts on
        radius = r0 if springs else guard_r0
        ix, iz = cell_coords(S[X, a], S[Z, a], prm)
        spring = 0.0
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = S[X, a] + shift  # as this range sees it
                for j in range(first, last):
                    kind_j = S[KIND, j]
                    if kind_j != FIXED and kind_j != PADDLE:
                        continue
                    if not springs and not (mdbc_walls or kind_j == PADDLE):
                        continue
                    r = math.hypot(xa_image - S[X, j], S[Z, a] - S[Z, j])
                    if r < radius:
                        q = radius / r
                        spring += d_lj * ((q ** n1 - 1.0) / n1 - (q ** n2 - 1.0) / n2)
        wall += m * spring
    return kinetic, potential, elastic, wall

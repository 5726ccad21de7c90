"""Loads on boundaries: the force the fluid exerts on each boundary particle, equal and opposite
to the boundary's share of the fluid's momentum rates (eqs. (4) and (10), and the modern
scheme's wall terms), for force and wall-pressure gauges. Run only at gauge instants, and only
where a case has such a gauge."""

import math

from .boundary_mdbc import contact_guard_factor, pressure_terms_against_mdbc
from .cells import cell_coords, fluid_segment, row_segment, row_segments
from .jit import parallel, prange
from .kernel import kernel_grad_factor
from .params import (
    ALPHA,
    BETA,
    BOUNDARY,
    BOUNDARY_LENNARD_JONES,
    BOUNDARY_MDBC,
    C_REF,
    CELL_REACH,
    GUARD_R0,
    KERNEL,
    LJ_D,
    LJ_N1,
    LJ_N2,
    LJ_R0,
    MDBC_VELOCITY,
    MDBC_VELOCITY_ZERO,
    NU,
    PADDLE_BOUNDARY,
    R2_SOFTENING,
    SIGMA_K,
    VISCOSITY,
    VISCOSITY_ARTIFICIAL,
    VISCOSITY_LAMINAR_SPS,
    WALL_VISCOSITY,
    H,
)
from .state import (
    FLUID,
    ID,
    KIND,
    MASS,
    NX,
    NZ,
    PADDLE,
    RETIRED,
    RHO,
    TXX,
    TXZ,
    TZZ,
    UV,
    WET,
    WV,
    C,
    P,
    U,
    W,
    X,
    Z,
)
from .terms import lennard_jones_factor
from .turbulence import sps_pair
from .viscosity import artificial_viscosity_pair, laminar_viscosity, momentum_pair


@parallel
def boundary_reactions(S, n, prm, cstart, wanted, out):
    """out[:, id] = (Fx, Fz, x, z, u, w) of every boundary particle whose id is wanted: the
    force per metre width that the fluid around it exerts on it, minus the sum over fluid a of
    m_a times a's acceleration due to it (Lennard-Jones walls: eq. (10); dynamic and mDBC
    walls: eq. (4) with the wall viscosity, and the contact guard at mDBC particles), then its
    position and velocity. Writes only the columns of its own ids: no races."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    eta2, alpha, beta = prm[R2_SOFTENING], prm[ALPHA], prm[BETA]
    lj_d, r0, n1, n2 = prm[LJ_D], prm[LJ_R0], prm[LJ_N1], prm[LJ_N2]
    boundary = int(prm[BOUNDARY])
    lj = boundary == BOUNDARY_LENNARD_JONES
    mdbc = boundary == BOUNDARY_MDBC
    guard_r0 = prm[GUARD_R0]
    guard2 = guard_r0 * guard_r0
    c_ref = prm[C_REF]
    paddle_mdbc = prm[PADDLE_BOUNDARY] > 0.0
    laminar = int(prm[VISCOSITY]) != VISCOSITY_ARTIFICIAL
    sps = int(prm[VISCOSITY]) == VISCOSITY_LAMINAR_SPS
    mirrored = int(prm[MDBC_VELOCITY]) != MDBC_VELOCITY_ZERO  # no_slip or free_slip
    nu, wall_visc = prm[NU], prm[WALL_VISCOSITY]
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    for b in prange(n):
        kind_b = S[KIND, b]
        if kind_b == FLUID or kind_b == RETIRED:
            continue
        ib = int(S[ID, b])
        if not wanted[ib]:
            continue
        xb, zb, ub, wb = S[X, b], S[Z, b], S[U, b], S[W, b]
        rho_b = S[RHO, b]
        pr2_b = S[P, b] / (rho_b * rho_b)
        mdbc_b = mdbc or (paddle_mdbc and kind_b == PADDLE)
        guarded = guard_r0 > 0.0 and mdbc_b
        fx = 0.0
        fz = 0.0
        ix, iz = cell_coords(xb, zb, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                if not fluid_segment(seg, prm):  # the fluid's ranges alone
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xb_image = xb + shift  # as this range sees it
                for a in range(first, last):
                    if S[KIND, a] != FLUID:
                        continue
                    dx = S[X, a] - xb_image  # r_ab = r_a - r_b, as in the fluid's gather
                    dz = S[Z, a] - zb
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    m_a = S[MASS, a]
                    if lj:
                        f = lennard_jones_factor(r2, r0, lj_d, n1, n2)
                        fx -= m_a * f * dx
                        fz -= m_a * f * dz
                        continue
                    if guarded and r2 < guard2:
                        f = contact_guard_factor(r2, (S[U, a] - ub) * dx + (S[W, a] - wb) * dz,
                                                 guard_r0, lj_d, n1, n2, c_ref)
                        fx -= m_a * f * dx
                        fz -= m_a * f * dz
                    r = math.sqrt(r2)
                    grad_f = kernel_grad_factor(r / h, r, h, sigma, code)
                    rho_a = S[RHO, a]
                    du = S[U, a] - ub
                    dw = S[W, a] - wb
                    inv_r2e = 1.0 / (r2 + eta2)
                    pr2_a, pr2_bb = S[P, a] / (rho_a * rho_a), pr2_b
                    if mdbc_b:  # as the fluid's gather
                        pr2_a, pr2_bb = pressure_terms_against_mdbc(pr2_a, pr2_b, S[WET, b], dx,
                                                                    dz, S[NX, b], S[NZ, b])
                    if laminar:
                        s = momentum_pair(S[MASS, b], pr2_a, pr2_bb, 0.0, grad_f)
                        sv = laminar_viscosity(S[MASS, b], nu, rho_a, rho_b, grad_f, r2, inv_r2e)
                        if mirrored and mdbc_b:  # as the fluid's gather
                            du, dw = S[U, a] - S[UV, b], S[W, a] - S[WV, b]
                        fx -= m_a * (s * dx + sv * du)
                        fz -= m_a * (s * dz + sv * dw)
                        if sps:  # tau is zero at the boundary particle
                            tx, tz = sps_pair(S[MASS, b], S[TXX, a] / rho_a, S[TXZ, a] / rho_a,
                                              S[TZZ, a] / rho_a, 0.0, 0.0, 0.0, grad_f, dx, dz)
                            fx -= m_a * tx
                            fz -= m_a * tz
                    else:
                        pi_ab = wall_visc * artificial_viscosity_pair(
                            du * dx + dw * dz, inv_r2e, h, rho_a, rho_b, S[C, a], S[C, b], alpha,
                            beta)
                        s = momentum_pair(S[MASS, b], pr2_a, pr2_bb, pi_ab, grad_f)
                        fx -= m_a * s * dx
                        fz -= m_a * s * dz
        out[0, ib] = fx
        out[1, ib] = fz
        out[2, ib] = xb
        out[3, ib] = zb
        out[4, ib] = ub
        out[5, ib] = wb

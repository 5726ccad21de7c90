"""The sub-particle-scale (SPS) turbulence closure of `viscosity: laminar_sps` (not in the
paper; Dalrymple & Rogers 2006, as SPHysics and DualSPHysics have it): a Smagorinsky eddy
viscosity beside the laminar term, for breaking and run-up where the flow is rougher than a
spacing.

Per fluid particle, from the velocity gradient over its neighbours (the walls' particles with
the velocity they show the laminar term), the stress over the density

    tau_ij / rho = 2 nu_t (S_ij - S_kk delta_ij / 3) - (2/3) C_I dx^2 |S|^2 delta_ij,
    nu_t = (C_s dx)^2 |S|,   |S| = sqrt(2 S_ij S_ij),   C_s = 0.12, C_I = 0.0066,

then in the momentum equation (1/rho) d tau_ij / d x_j = sum_b m_b (tau_a / rho_a^2 +
tau_b / rho_b^2) . grad_a W_ab, with tau = 0 at boundary particles.
"""

import math

from .cells import cell_coords, fluid_segment, row_segment, row_segments
from .jit import kernel, parallel, prange
from .kernel import kernel_grad_factor
from .params import (
    BOUNDARY,
    BOUNDARY_LENNARD_JONES,
    BOUNDARY_MDBC,
    CELL_REACH,
    KERNEL,
    MDBC_VELOCITY,
    MDBC_VELOCITY_ZERO,
    PADDLE_BOUNDARY,
    SIGMA_K,
    SPS_BLIN,
    SPS_SMAGORINSKY,
    H,
)
from .state import FLUID, KIND, PADDLE, TXX, TXZ, TZZ, UV, VOL, WV, U, W, X, Z


@kernel
def sps_stress_tensor(dudx, dudz, dwdx, dwdz, smag, blin):
    """Dalrymple & Rogers (2006): (tau_xx, tau_xz, tau_zz) / rho from the velocity gradient;
    smag = (C_s dx)^2, blin = (2/3) C_I dx^2."""
    shear = dudz + dwdx  # 2 S_xz
    s2 = 2.0 * (dudx * dudx + dwdz * dwdz) + shear * shear  # |S|^2 = 2 S_ij S_ij
    nu_t = smag * math.sqrt(s2)
    isotropic = -(2.0 / 3.0) * nu_t * (dudx + dwdz) - blin * s2
    return (2.0 * nu_t * dudx + isotropic, nu_t * shear, 2.0 * nu_t * dwdz + isotropic)


@kernel
def sps_pair(m_b, txx_a, txz_a, tzz_a, txx_b, txz_b, tzz_b, grad_f, dx, dz):
    """(1/rho) div tau for one pair, (ax, az): m_b (tau_a / rho_a^2 + tau_b / rho_b^2) .
    grad_a W, the t arguments being tau / rho^2 (grad_a W = grad_f (dx, dz))."""
    sxx, sxz, szz = txx_a + txx_b, txz_a + txz_b, tzz_a + tzz_b
    return (m_b * grad_f * (sxx * dx + sxz * dz), m_b * grad_f * (sxz * dx + szz * dz))


@parallel
def sps_stress(S, n, prm, cstart):
    """Rows TXX, TXZ, TZZ: tau / rho of every fluid particle from the velocity gradient
    grad v_a = sum_b V_b (v_b - v_a) (x) grad_a W over fluid and dynamic or mDBC boundary
    neighbours; zero at boundary particles. A gather: no races."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    smag, blin = prm[SPS_SMAGORINSKY], prm[SPS_BLIN]
    boundary = int(prm[BOUNDARY])
    walls_count = boundary != BOUNDARY_LENNARD_JONES  # Lennard-Jones particles carry no field
    mdbc = boundary == BOUNDARY_MDBC
    paddle_mdbc = prm[PADDLE_BOUNDARY] > 0.0
    mirrored = int(prm[MDBC_VELOCITY]) != MDBC_VELOCITY_ZERO  # no_slip or free_slip
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    for a in prange(n):
        S[TXX, a] = 0.0
        S[TXZ, a] = 0.0
        S[TZZ, a] = 0.0
        if S[KIND, a] != FLUID:
            continue
        xa, za, ua, wa = S[X, a], S[Z, a], S[U, a], S[W, a]
        dudx = dudz = dwdx = dwdz = 0.0
        ix, iz = cell_coords(xa, za, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                if not (walls_count or fluid_segment(seg, prm)):
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = xa + shift  # as this range sees it
                for b in range(first, last):
                    if b == a:
                        continue
                    kind_b = S[KIND, b]
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    ub, wb = S[U, b], S[W, b]
                    mdbc_b = kind_b != FLUID and (mdbc or (paddle_mdbc and kind_b == PADDLE))
                    if mirrored and mdbc_b:  # the wall's mirrored velocity (mdbc_density)
                        ub, wb = S[UV, b], S[WV, b]
                    r = math.sqrt(r2)
                    f = kernel_grad_factor(r / h, r, h, sigma, code) * S[VOL, b]
                    dudx += (ub - ua) * f * dx
                    dudz += (ub - ua) * f * dz
                    dwdx += (wb - wa) * f * dx
                    dwdz += (wb - wa) * f * dz
        S[TXX, a], S[TXZ, a], S[TZZ, a] = sps_stress_tensor(dudx, dudz, dwdx, dwdz, smag, blin)

"""One fused gather per fluid particle: eqs. (3), (4)-(7), (10), (11) and the time-step bound."""

import math

from .cells import cell_coords, kind_segment, kind_segments
from .jit import kernel, parallel, prange
from .kernel import cubic_grad_factor, cubic_w
from .params import (
    ALPHA,
    BETA,
    C_REF,
    CELL_REACH,
    DELTA,
    GX,
    GZ,
    LJ_D,
    LJ_N1,
    LJ_N2,
    LJ_R0,
    NCX,
    NCZ,
    R2_SOFTENING,
    SIGMA,
    XSPH,
    H,
)
from .state import (
    AX,
    AZ,
    DRHO,
    DT_BOUND,
    FLUID,
    KIND,
    MASS,
    PADDLE,
    PADDLE_POWER,
    RHO,
    VX,
    VZ,
    C,
    P,
    U,
    W,
    X,
    Z,
)
from .terms import (
    artificial_viscosity,
    continuity_term,
    density_diffusion_term,
    lennard_jones_factor,
    momentum_factor,
    viscous_signal,
    xsph_term,
)


@kernel
def wall_pairs(S, first, last, xa, za, support2, r0, lj_d, n1, n2):
    """Eq. (10) from the boundary particles first .. last - 1 (x_a as that range sees it):
    the acceleration and the paddle's power per unit mass."""
    ax = az = power = 0.0
    for b in range(first, last):
        dx = xa - S[X, b]
        dz = za - S[Z, b]
        r2 = dx * dx + dz * dz
        if r2 >= support2:
            continue
        f = lennard_jones_factor(r2, r0, lj_d, n1, n2)
        ax += f * dx
        az += f * dz
        if S[KIND, b] == PADDLE:  # power of the paddle's force, per unit mass
            power += f * (dx * S[U, b] + dz * S[W, b])
    return ax, az, power


@kernel
def fluid_pairs(S, a, first, last, xa, za, ua, wa, rho_a, pr2_a, c_a, support2, h, inv_h,
                sigma, eta2, alpha, beta, delta, c_ref):
    """Eqs. (3), (4)-(7), (11) from the fluid particles first .. last - 1: the sums of D,
    the acceleration, the XSPH velocity and the largest viscous signal."""
    drho = ax = az = vx = vz = vsig = 0.0
    for b in range(first, last):
        dx = xa - S[X, b]
        dz = za - S[Z, b]
        r2 = dx * dx + dz * dz
        if r2 >= support2 or b == a:
            continue
        r = math.sqrt(r2)
        q = r * inv_h
        grad_f = cubic_grad_factor(q, r, h, sigma)
        m_b, rho_b = S[MASS, b], S[RHO, b]
        du = ua - S[U, b]
        dw = wa - S[W, b]
        vdotr = du * dx + dw * dz
        rho_bar = 0.5 * (rho_a + rho_b)
        inv_r2e = 1.0 / (r2 + eta2)  # shared by eq. (6) and the signal speed
        pi_ab = artificial_viscosity(vdotr, inv_r2e, h, rho_bar, 0.5 * (c_a + S[C, b]), alpha,
                                     beta)
        drho += continuity_term(m_b, grad_f, du, dw, dx, dz)
        if delta > 0.0:
            drho += density_diffusion_term(delta, h, c_ref, m_b / rho_b, rho_a, rho_b, grad_f,
                                           r2, eta2)
        s = momentum_factor(m_b, pr2_a, S[P, b] / (rho_b * rho_b), pi_ab, grad_f)
        ax += s * dx
        az += s * dz
        w_ab = cubic_w(q, sigma)
        vx += xsph_term(m_b, rho_bar, -du, w_ab)
        vz += xsph_term(m_b, rho_bar, -dw, w_ab)
        vsig = max(vsig, viscous_signal(vdotr, inv_r2e, h))
    return drho, ax, az, vx, vz, vsig


@parallel
def compute_rates(S, n, prm, cstart):
    """Rates D (3), F (4) with (5)-(7), (10) and gravity, U (11) of every fluid particle.

    Writes rows DRHO, AX, AZ, VX, VZ, DT_BOUND, the particle's bound on dt before the CFL
    factor: min(sqrt(h / |F_a|), h / (c_a + max_b |h u_ab . r_ab / (r_ab^2 + eta^2)|)), and
    PADDLE_POWER, the power the paddle's wall force puts into the particle (for the energy budget).
    With prm[DELTA] > 0 the density diffusion term (Molteni & Colagrossi 2009) is added to D.
    Each cell row gives the boundary's range and the fluid's, within the grid (x_a as it is);
    periodic in x, the ranges past the grid's ends follow, x_a shifted by a period.
    A gather: each particle writes only its own rows, so the parallel loop has no races.
    """
    h, sigma, eta2 = prm[H], prm[SIGMA], prm[R2_SOFTENING]
    alpha, beta, eps = prm[ALPHA], prm[BETA], prm[XSPH]
    lj_d, r0, n1, n2 = prm[LJ_D], prm[LJ_R0], prm[LJ_N1], prm[LJ_N2]
    gx, gz = prm[GX], prm[GZ]
    delta, c_ref = prm[DELTA], prm[C_REF]
    reach = int(prm[CELL_REACH])
    ends = kind_segments(prm)  # 1, or 3 periodic in x (the ranges past the two ends)
    ncells = int(prm[NCX]) * int(prm[NCZ])
    support2 = 4.0 * h * h
    inv_h = 1.0 / h  # q = r / h by a product: a division less per pair
    for a in prange(n):
        if S[KIND, a] != FLUID:
            continue
        xa, za, ua, wa = S[X, a], S[Z, a], S[U, a], S[W, a]
        rho_a, p_a, c_a = S[RHO, a], S[P, a], S[C, a]
        pr2_a = p_a / (rho_a * rho_a)  # once a particle, not once a pair
        drho = ax = az = vx = vz = vsig = power = 0.0
        ix, iz = cell_coords(xa, za, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(ends):
                first, last, shift = kind_segment(cstart, prm, ix, jz, reach, seg, 0)
                fx, fz, fp = wall_pairs(S, first, last, xa + shift, za, support2, r0, lj_d,
                                        n1, n2)
                ax += fx
                az += fz
                power += fp
                first, last, shift = kind_segment(cstart, prm, ix, jz, reach, seg, ncells)
                d, fx, fz, x1, z1, v = fluid_pairs(S, a, first, last, xa + shift, za, ua, wa,
                                                   rho_a, pr2_a, c_a, support2, h, inv_h, sigma,
                                                   eta2, alpha, beta, delta, c_ref)
                drho += d
                ax += fx
                az += fz
                vx += x1
                vz += z1
                vsig = max(vsig, v)
        ax += gx
        az += gz
        S[DRHO, a] = drho
        S[PADDLE_POWER, a] = S[MASS, a] * power
        S[AX, a] = ax
        S[AZ, a] = az
        S[VX, a] = ua + eps * vx
        S[VZ, a] = wa + eps * vz
        fmag = math.sqrt(ax * ax + az * az)
        dt_force = math.sqrt(h / fmag) if fmag > 0.0 else math.inf
        S[DT_BOUND, a] = min(dt_force, h / (c_a + vsig))

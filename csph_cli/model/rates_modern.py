"""The modern scheme's fused gather: the paper's continuity (3) and momentum (4) with a choice
of kernel, boundary model, viscosity and density diffusion (model/params.py codes), chosen once
per run; each option is a uniform branch that the processor predicts, not a per-pair test of
data. The paper's own scheme keeps its own gather (rates.py), untouched and as fast as it was.

The pair terms come from terms.py, diffusion.py and viscosity.py; p / rho^2 and m / rho are
taken once per particle (eos.equation_of_state_all) and 1 / (r^2 + eta^2) once per pair, since
divisions dominate the cost of a pair."""

import math

import numpy as np

from .boundary_mdbc import contact_guard_factor, pressure_terms_against_mdbc
from .cells import boundary_end, cell_coords, fluid_segment, row_segment, row_segments
from .diffusion import (
    antuono_diffusion,
    diffusion_factor,
    fourtakas_diffusion,
    hydrostatic_density_step,
    molteni_diffusion,
)
from .jit import kernel, parallel, prange, serial
from .kernel import kernel_grad_factor, kernel_w
from .pairs_once import ACC_ROWS, fluid_pairs_once
from .params import (
    ALPHA,
    B_TAIT,
    BETA,
    BOUNDARY,
    BOUNDARY_LENNARD_JONES,
    BOUNDARY_MDBC,
    C_REF,
    CELL_REACH,
    DELTA,
    DIFFUSION,
    DIFFUSION_ANTUONO,
    DIFFUSION_FOURTAKAS,
    GAMMA,
    GUARD_R0,
    GX,
    GZ,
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
    RHO_REF,
    SHIFT_A,
    SIGMA_K,
    VISCOSITY,
    VISCOSITY_ARTIFICIAL,
    VISCOSITY_LAMINAR,
    VISCOSITY_LAMINAR_SPS,
    WALL_VISCOSITY,
    XSPH,
    H,
)
from .sharing import dealt_slice, slice_bounds, slice_count, slice_particle, thread_count
from .state import (
    AX,
    AZ,
    CGX,
    CGZ,
    DIVR,
    DRHO,
    DT_BOUND,
    FLUID,
    GRX,
    GRZ,
    KIND,
    LAPSE,
    MASS,
    NX,
    NZ,
    PADDLE,
    PADDLE_POWER,
    PR2,
    RETIRED,
    RHO,
    TXX,
    TXZ,
    TZZ,
    UV,
    VOL,
    VX,
    VZ,
    WET,
    WV,
    C,
    U,
    W,
    X,
    Z,
)
from .terms import (
    continuity_term,
    lennard_jones_factor,
    xsph_term,
)
from .turbulence import sps_pair
from .viscosity import (
    artificial_viscosity_pair,
    laminar_viscosity,
    laminar_viscosity_reciprocal,
    momentum_pair,
)


@kernel
def fluid_pairs(S, a, first, last, xa_image, pa, acc, consts, code, diffusion, laminar, sps,
                eps, shifting):
    """Eqs. (3)-(4) over one range of fluid neighbours b of the fluid particle a: the sums
    drho ... divr carried on in the order of the range, the options as arguments (constants
    at the preset's call site, so that the compiler drops the other options' branches). pa: a's
    values, acc: the sums so far, consts: the run's constants (tuples: 31 arguments at most)."""
    za, ua, wa, rho_a, c_a, pr2_a, gra_x, gra_z, txx_a, txz_a, tzz_a, lapse_a = pa
    drho, ax, az, vx, vz, vsig, cgx, cgz, divr = acc
    (h, inv_h, sigma, eta2, support2, delta_hc, rho_ref, g, b_tait, gamma, nu, alpha,
     beta) = consts
    for b in range(first, last):
        dx = xa_image - S[X, b]
        dz = za - S[Z, b]
        r2 = dx * dx + dz * dz
        if r2 >= support2 or b == a:
            continue
        r = math.sqrt(r2)
        q = r * inv_h
        grad_f = kernel_grad_factor(q, r, h, sigma, code)
        m_b, rho_b, v_b = S[MASS, b], S[RHO, b], S[VOL, b]
        du = ua - S[U, b]
        dw = wa - S[W, b]
        vdotr = du * dx + dw * dz
        if laminar:  # one division for both reciprocals (the divider bounds a pair's time)
            rho_sum = rho_a + rho_b
            inv_both = 1.0 / ((r2 + eta2) * rho_sum)
            inv_r2e = inv_both * rho_sum
        else:
            inv_r2e = 1.0 / (r2 + eta2)
        drho += continuity_term(m_b, grad_f, du, dw, dx, dz)
        if diffusion > 0:
            factor = diffusion_factor(delta_hc, v_b, grad_f, r2, inv_r2e)
            if diffusion == DIFFUSION_FOURTAKAS:
                drho += fourtakas_diffusion(factor, rho_a, rho_b,
                                        hydrostatic_density_step(rho_a, lapse_a, gamma, dz))
            elif diffusion == DIFFUSION_ANTUONO:
                gsum = (gra_x + S[GRX, b]) * dx + (gra_z + S[GRZ, b]) * dz
                drho += antuono_diffusion(factor, rho_a, rho_b, gsum)
            else:
                drho += molteni_diffusion(factor, rho_a, rho_b)
        if laminar:
            s = momentum_pair(m_b, pr2_a, S[PR2, b], 0.0, grad_f)
            sv = laminar_viscosity_reciprocal(m_b, nu, grad_f, r2, inv_both)
            ax += s * dx + sv * du
            az += s * dz + sv * dw
            if sps:
                tx, tz = sps_pair(m_b, txx_a, txz_a, tzz_a, S[TXX, b] / rho_b,
                                  S[TXZ, b] / rho_b, S[TZZ, b] / rho_b, grad_f,
                                  dx, dz)
                ax += tx
                az += tz
        else:
            pi_ab = artificial_viscosity_pair(vdotr, inv_r2e, h, rho_a, rho_b,
                                              c_a, S[C, b], alpha, beta)
            s = momentum_pair(m_b, pr2_a, S[PR2, b], pi_ab, grad_f)
            ax += s * dx
            az += s * dz
        if eps > 0.0:
            w_ab = kernel_w(q, sigma, code)
            vx += xsph_term(m_b, 0.5 * (rho_a + rho_b), -du, w_ab)
            vz += xsph_term(m_b, 0.5 * (rho_a + rho_b), -dw, w_ab)
        if shifting:
            cgx += v_b * grad_f * dx
            cgz += v_b * grad_f * dz
            divr -= v_b * grad_f * r2
        vsig = max(vsig, abs(h * vdotr * inv_r2e))
    return drho, ax, az, vx, vz, vsig, cgx, cgz, divr


@kernel
def wall_pairs(S, a, first, last, xa_image, pa, acc, consts, wall_consts, code, lj, mdbc,
               paddle_mdbc, guard, laminar, mirrored, sps, shifting):
    """Eqs. (3)-(4) over one range of boundary neighbours b of the fluid particle a, the wall's
    model among them (Lennard-Jones, dynamic, mDBC with its contact guard) and the paddle's
    power; as fluid_pairs, the sums carried on and the options as arguments."""
    za, ua, wa, rho_a, c_a, pr2_a, gra_x, gra_z, txx_a, txz_a, tzz_a, lapse_a = pa
    drho, ax, az, vsig, cgx, cgz, divr, power = acc
    (h, inv_h, sigma, eta2, support2, delta_hc, rho_ref, g, b_tait, gamma, nu, alpha,
     beta) = consts
    r0, lj_d, n1, n2, guard_r0, guard2, c_ref, wall_visc = wall_consts
    for b in range(first, last):
        dx = xa_image - S[X, b]
        dz = za - S[Z, b]
        r2 = dx * dx + dz * dz
        if r2 >= support2:
            continue
        kind_b = S[KIND, b]
        if lj:
            f = lennard_jones_factor(r2, r0, lj_d, n1, n2)
            ax += f * dx
            az += f * dz
            if kind_b == PADDLE:
                power += f * (dx * S[U, b] + dz * S[W, b])
            continue
        mdbc_b = mdbc or (paddle_mdbc and kind_b == PADDLE)
        pr2_ab, pr2_b = pr2_a, S[PR2, b]
        if mdbc_b:
            pr2_ab, pr2_b = pressure_terms_against_mdbc(pr2_a, pr2_b, S[WET, b], dx, dz,
                                                        S[NX, b], S[NZ, b])
        if guard and mdbc_b and r2 < guard2:
            f = contact_guard_factor(r2, (ua - S[U, b]) * dx + (wa - S[W, b]) * dz,
                                     guard_r0, lj_d, n1, n2, c_ref)
            ax += f * dx
            az += f * dz
            if kind_b == PADDLE:
                power += f * (dx * S[U, b] + dz * S[W, b])
        r = math.sqrt(r2)
        grad_f = kernel_grad_factor(r * inv_h, r, h, sigma, code)
        m_b, rho_b, v_b = S[MASS, b], S[RHO, b], S[VOL, b]
        du = ua - S[U, b]
        dw = wa - S[W, b]
        vdotr = du * dx + dw * dz
        inv_r2e = 1.0 / (r2 + eta2)
        drho += continuity_term(m_b, grad_f, du, dw, dx, dz)
        if laminar:
            s = momentum_pair(m_b, pr2_ab, pr2_b, 0.0, grad_f)
            sv = laminar_viscosity(m_b, nu, rho_a, rho_b, grad_f, r2, inv_r2e)
            if mirrored and mdbc_b:  # the wall's mirrored velocity (mdbc_density)
                fx = s * dx + sv * (ua - S[UV, b])
                fz = s * dz + sv * (wa - S[WV, b])
            else:
                fx = s * dx + sv * du
                fz = s * dz + sv * dw
            if sps:  # tau is zero at a boundary particle
                tx, tz = sps_pair(m_b, txx_a, txz_a, tzz_a, 0.0, 0.0, 0.0, grad_f,
                                  dx, dz)
                fx += tx
                fz += tz
        else:
            pi_ab = wall_visc * artificial_viscosity_pair(
                vdotr, inv_r2e, h, rho_a, rho_b, c_a, S[C, b], alpha, beta)
            s = momentum_pair(m_b, pr2_ab, pr2_b, pi_ab, grad_f)
            fx = s * dx
            fz = s * dz
        ax += fx
        az += fz
        if kind_b == PADDLE:  # power of the paddle's force on a, per unit mass
            power += fx * S[U, b] + fz * S[W, b]
        if shifting:
            cgx += v_b * grad_f * dx
            cgz += v_b * grad_f * dz
            divr -= v_b * grad_f * r2
        vsig = max(vsig, abs(h * vdotr * inv_r2e))
    return drho, ax, az, vsig, cgx, cgz, divr, power


@serial
def compute_rates_modern(S, n, prm, cstart):
    """Rates DRHO, AX, AZ, VX, VZ, the dt bound DT_BOUND and the paddle's power PADDLE_POWER of
    every fluid particle, the continuity rate of dynamic boundary particles, and with shifting the
    concentration gradient CGX, CGZ and divergence of position DIVR. A gather: no races."""
    compute_rates_modern_paths(S, n, prm, cstart, True)


@serial
def compute_rates_modern_once(S, n, prm, cstart, pairs):
    """compute_rates_modern, with the preset's fluid-fluid pairs taken once each
    (pairs_once.py; pairs: its (>= n, ACC_ROWS) accumulator) where the run's options are the
    preset's; the same rates to round-off, the same to the bit on any thread count."""
    if preset_options(prm) and pairs.shape[0] >= n:
        fluid_pairs_once(S, n, prm, cstart, pairs)
        gather_rates(S, n, prm, cstart, True, pairs, True)
    else:
        gather_rates(S, n, prm, cstart, True, pairs, False)


@serial
def compute_rates_modern_paths(S, n, prm, cstart, specialise):
    """compute_rates_modern; specialise=False runs the general loops even where the run's
    options are the preset's (the test that both paths agree to the bit)."""
    gather_rates(S, n, prm, cstart, specialise, np.zeros((1, ACC_ROWS)), False)


@kernel
def preset_options(prm):
    """Whether the run's options are the preset's: Wendland, the laminar term alone, Fourtakas,
    no XSPH, no shifting, mDBC walls with the contact guard (the wall's velocity, mirrored or
    not, left to the run)."""
    return (int(prm[KERNEL]) == 1 and int(prm[VISCOSITY]) == VISCOSITY_LAMINAR
            and int(prm[DIFFUSION]) == DIFFUSION_FOURTAKAS and prm[XSPH] == 0.0
            and not prm[SHIFT_A] > 0.0 and int(prm[BOUNDARY]) == BOUNDARY_MDBC
            and prm[GUARD_R0] > 0.0)


@parallel
def gather_rates(S, n, prm, cstart, specialise, pairs, once):
    """compute_rates_modern_paths; once: the fluid-fluid pairs' sums are in pairs already
    (fluid_pairs_once), and the gather adds the boundary's."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    eta2, alpha, beta, eps = prm[R2_SOFTENING], prm[ALPHA], prm[BETA], prm[XSPH]
    lj_d, r0, n1, n2 = prm[LJ_D], prm[LJ_R0], prm[LJ_N1], prm[LJ_N2]
    gx, gz = prm[GX], prm[GZ]
    boundary, diffusion = int(prm[BOUNDARY]), int(prm[DIFFUSION])
    lj = boundary == BOUNDARY_LENNARD_JONES
    dbc = boundary != BOUNDARY_LENNARD_JONES
    mdbc = boundary == BOUNDARY_MDBC
    paddle_mdbc = prm[PADDLE_BOUNDARY] > 0.0  # the paddle by mDBC beside dynamic walls
    guard_r0 = prm[GUARD_R0]  # the contact guard of mDBC particles (contact_guard_factor)
    guard = guard_r0 > 0.0
    guard2 = guard_r0 * guard_r0
    laminar = int(prm[VISCOSITY]) != VISCOSITY_ARTIFICIAL
    sps = int(prm[VISCOSITY]) == VISCOSITY_LAMINAR_SPS
    mirrored = int(prm[MDBC_VELOCITY]) != MDBC_VELOCITY_ZERO  # no_slip or free_slip
    nu = prm[NU]
    wall_visc = prm[WALL_VISCOSITY]
    c_ref = prm[C_REF]
    delta_hc = prm[DELTA] * h * c_ref
    rho_ref, b_tait, gamma, g = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], -prm[GZ]
    shifting = prm[SHIFT_A] > 0.0
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    inv_h = 1.0 / h  # q = r / h by a product: a division less per pair
    preset = specialise and preset_options(prm)  # the preset's terms, compiled in below
    consts = (h, inv_h, sigma, eta2, support2, delta_hc, rho_ref, g, b_tait, gamma, nu, alpha,
              beta)
    wall_consts = (r0, lj_d, n1, n2, guard_r0, guard2, c_ref, wall_visc)
    nb = boundary_end(cstart, prm, n)
    threads = thread_count(prm)
    for j in prange(slice_count(threads)):  # the walls' work shared (sharing.py)
        lo_b, hi_b, lo_f, hi_f = slice_bounds(dealt_slice(j, threads), nb, n, threads)
        for o in range(hi_b - lo_b + hi_f - lo_f):
            a = slice_particle(o, lo_b, hi_b, lo_f)
            kind_a = S[KIND, a]
            if kind_a == RETIRED:
                continue
            xa, za, ua, wa = S[X, a], S[Z, a], S[U, a], S[W, a]
            rho_a, c_a = S[RHO, a], S[C, a]
            ix, iz = cell_coords(xa, za, prm)
            if kind_a != FLUID:
                # a boundary particle: continuity from the fluid around it (dynamic boundary);
                # mDBC sets its density from the ghost node instead (boundary_mdbc.py)
                drho = 0.0
                if dbc and not mdbc and not (paddle_mdbc and kind_a == PADDLE):
                    for jz in range(iz - reach, iz + reach + 1):
                        for seg in range(segments):
                            if not fluid_segment(seg, prm):
                                continue
                            first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                            xa_image = xa + shift  # as this range sees it
                            for b in range(first, last):
                                dx = xa_image - S[X, b]
                                dz = za - S[Z, b]
                                r2 = dx * dx + dz * dz
                                if r2 >= support2:
                                    continue
                                r = math.sqrt(r2)
                                grad_f = kernel_grad_factor(r / h, r, h, sigma, code)
                                drho += continuity_term(S[MASS, b], grad_f, ua - S[U, b],
                                                        wa - S[W, b], dx, dz)
                S[DRHO, a] = drho
                continue
            drho = 0.0
            ax = 0.0
            az = 0.0
            vx = 0.0
            vz = 0.0
            vsig = 0.0
            power = 0.0
            cgx = 0.0
            cgz = 0.0
            divr = 0.0
            if once:
                drho, ax, az, vsig = pairs[a, 0], pairs[a, 1], pairs[a, 2], pairs[a, 3]
            gra_x, gra_z = S[GRX, a], S[GRZ, a]
            pr2_a = S[PR2, a]
            txx_a = txz_a = tzz_a = 0.0
            if sps:  # tau_a / rho_a^2
                txx_a, txz_a, tzz_a = S[TXX, a] / rho_a, S[TXZ, a] / rho_a, S[TZZ, a] / rho_a
            pa = (za, ua, wa, rho_a, c_a, pr2_a, gra_x, gra_z, txx_a, txz_a, tzz_a,
                  g * S[LAPSE, a])
            for jz in range(iz - reach, iz + reach + 1):
                for seg in range(segments):
                    first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                    xa_image = xa + shift  # as this range sees it
                    if fluid_segment(seg, prm):
                        if once:  # taken already, each pair once
                            continue
                        # fluid neighbours: no test of a neighbour's kind (the cells hold them
                        # apart); the preset's options as constants, so that its loop carries none
                        # of the other options' branches
                        if preset:
                            drho, ax, az, vx, vz, vsig, cgx, cgz, divr = fluid_pairs(
                                S, a, first, last, xa_image, pa,
                                (drho, ax, az, vx, vz, vsig, cgx, cgz, divr),
                                consts, 1, DIFFUSION_FOURTAKAS, True, False, 0.0, False)
                        else:
                            drho, ax, az, vx, vz, vsig, cgx, cgz, divr = fluid_pairs(
                                S, a, first, last, xa_image, pa,
                                (drho, ax, az, vx, vz, vsig, cgx, cgz, divr),
                                consts, code, diffusion, laminar, sps, eps, shifting)
                        continue
                    # boundary neighbours: the wall's model, its guard, the paddle's power
                    if preset:
                        drho, ax, az, vsig, cgx, cgz, divr, power = wall_pairs(
                            S, a, first, last, xa_image, pa,
                            (drho, ax, az, vsig, cgx, cgz, divr, power), consts, wall_consts,
                            1, False, True, False, True, True, mirrored, False, False)
                    else:
                        drho, ax, az, vsig, cgx, cgz, divr, power = wall_pairs(
                            S, a, first, last, xa_image, pa,
                            (drho, ax, az, vsig, cgx, cgz, divr, power), consts, wall_consts,
                            code, lj, mdbc, paddle_mdbc, guard, laminar, mirrored, sps, shifting)
            ax += gx
            az += gz
            S[DRHO, a] = drho
            S[PADDLE_POWER, a] = S[MASS, a] * power
            S[AX, a] = ax
            S[AZ, a] = az
            S[VX, a] = ua + eps * vx
            S[VZ, a] = wa + eps * vz
            S[CGX, a] = cgx
            S[CGZ, a] = cgz
            S[DIVR, a] = divr
            fmag = math.sqrt(ax * ax + az * az)
            dt_force = math.sqrt(h / fmag) if fmag > 0.0 else math.inf
            S[DT_BOUND, a] = min(dt_force, h / (c_a + vsig))

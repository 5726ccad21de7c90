"""Density diffusion terms for the continuity equation (not in the paper; the modern scheme).

Each term is delta h c0 V_b psi_ab . grad_a W_ab for one fluid pair, written with the gradient
factor F (grad_a W = F r_ab, r_ab = r_a - r_b), so r_ab . grad_a W = F r^2.
"""

import math

from .cells import cell_coords, fluid_segment, row_segment, row_segments
from .jit import kernel, parallel, prange
from .kernel import kernel_grad_factor
from .params import CELL_REACH, KERNEL, SIGMA_K, H
from .state import FLUID, GRX, GRZ, KIND, MASS, RHO, X, Z


@kernel
def diffusion_factor(delta_hc, v_b, grad_f, r2, inv_r2e):
    """delta h c0 V_b F r^2 / (r^2 + eta^2): what the three forms share (F r^2 = r_ab.grad W)."""
    return delta_hc * v_b * grad_f * r2 * inv_r2e


@kernel
def molteni_diffusion(factor, rho_a, rho_b):
    """Molteni & Colagrossi (2009): psi_ab = 2 (rho_b - rho_a) r_ba / (r^2 + eta^2)."""
    return 2.0 * factor * (rho_a - rho_b)


@kernel
def binomial_step(x, m):
    """(1 + x)^m - 1 by its binomial series to x^5 instead of a pow per pair; for |x| below
    0.01 (a kernel support's hydrostatic step: the sound speed is at least ten times the
    fastest flow) the first neglected term is below 1e-10 of the result."""
    return m * x * (1.0 + ((m - 1.0) * 0.5) * x * (
        1.0 + ((m - 2.0) * (1.0 / 3.0)) * x * (1.0 + ((m - 3.0) * 0.25) * x * (
            1.0 + ((m - 4.0) * 0.2) * x))))


@kernel
def hydrostatic_density_difference(rho_ref, g, b_tait, gamma, dz):
    """rho^H_b - rho^H_a = rho0 [(1 + rho0 g dz / B)^(1/gamma) - 1] for dz = z_a - z_b, the
    profile from the surface (Fourtakas et al. 2019; the hydrostatic Shepard filter's)."""
    # every factor but dz is a constant of the run, which a gather computes once: no division
    # is left per pair
    return rho_ref * binomial_step((rho_ref * g / b_tait) * dz, 1.0 / gamma)


@kernel
def hydrostatic_density_step(rho_a, lapse_g, gamma, dz):
    """rho^H_b - rho^H_a along still water's profile through a's density, dp = rho g dz with
    eq. (9), for dz = z_a - z_b: rho_a [(1 + u)^m - 1], u = (1 - 1/gamma) lapse_g dz, m = 1 /
    (gamma - 1), lapse_g = rho_a g / (B + p_a) (state.LAPSE times g); exact but for the
    series' truncation (binomial_step); gamma 1 is the limit, rho_a [exp(x) - 1] with x =
    lapse_g dz."""
    if gamma == 1.0:
        x = lapse_g * dz
        return rho_a * x * (1.0 + 0.5 * x * (1.0 + (1.0 / 3.0) * x * (1.0 + 0.25 * x * (
            1.0 + 0.2 * x))))
    return rho_a * binomial_step(((gamma - 1.0) / gamma) * lapse_g * dz, 1.0 / (gamma - 1.0))


@kernel
def fourtakas_diffusion(factor, rho_a, rho_b, drho_hydro):
    """Fourtakas et al. (2019): Molteni's term on the density less its hydrostatic part,
    psi_ab = 2 [(rho_b - rho_a) - (rho^H_b - rho^H_a)] r_ba / (r^2 + eta^2); rho^H along still
    water's profile through a (hydrostatic_density_step), so that the term is zero in water at
    the momentum equation's rest at any depth."""
    return 2.0 * factor * (rho_a - rho_b + drho_hydro)


@kernel
def antuono_diffusion(factor, rho_a, rho_b, gsum_dot_r):
    """Antuono et al. (2010, 2012) delta-SPH: psi_ab = 2 (rho_b - rho_a) r_ba / (r^2 + eta^2)
    - (grad rho^L_a + grad rho^L_b), gsum_dot_r = (grad rho^L_a + grad rho^L_b) . r_ab, both
    parts with the same r^2 / (r^2 + eta^2), so a linear density field gives exactly zero."""
    return factor * (2.0 * (rho_a - rho_b) - gsum_dot_r)


@parallel
def renormalised_density_gradient(S, n, prm, cstart):
    """grad rho^L_a = sum_b (rho_b - rho_a) L_a grad_a W V_b over fluid b, with L_a the inverse
    of sum_b V_b (r_b - r_a) (x) grad_a W (Randles & Libersky 1996): exact for linear fields,
    also where the support is truncated; rows GRX, GRZ (Antuono et al. 2012)."""
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    for a in prange(n):
        S[GRX, a] = 0.0
        S[GRZ, a] = 0.0
        if S[KIND, a] != FLUID:
            continue
        xa, za, rho_a = S[X, a], S[Z, a], S[RHO, a]
        gx = gz = 0.0
        mxx = mxz = mzx = mzz = 0.0
        ix, iz = cell_coords(xa, za, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                if not fluid_segment(seg, prm):  # the fluid's ranges alone
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = xa + shift  # as this range sees it
                for b in range(first, last):
                    if b == a or S[KIND, b] != FLUID:
                        continue
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    r = math.sqrt(r2)
                    f = kernel_grad_factor(r / h, r, h, sigma, code) * S[MASS, b] / S[RHO, b]
                    # V_b grad_a W = f (dx, dz); (r_b - r_a) = -(dx, dz)
                    gx += (S[RHO, b] - rho_a) * f * dx
                    gz += (S[RHO, b] - rho_a) * f * dz
                    mxx -= dx * f * dx
                    mxz -= dx * f * dz
                    mzx -= dz * f * dx
                    mzz -= dz * f * dz
        det = mxx * mzz - mxz * mzx
        if abs(det) < 1e-3:  # too few neighbours to renormalise (a lone drop): plain gradient
            S[GRX, a], S[GRZ, a] = gx, gz
            continue
        # L = M^-1 with M[i][j] = sum V_b (r_b - r_a)_i (grad W)_j; grad rho = L^T-free form:
        # solve M^T g = raw gradient so that a linear field is reproduced exactly
        S[GRX, a] = (mzz * gx - mzx * gz) / det
        S[GRZ, a] = (-mxz * gx + mxx * gz) / det

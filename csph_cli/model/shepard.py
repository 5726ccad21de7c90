"""Shepard density filter, eq. (18), and its hydrostatic form for the modern scheme."""

import math

from .cells import cell_coords, fluid_segment, row_segment, row_segments
from .diffusion import hydrostatic_density_difference
from .jit import parallel, prange
from .kernel import cubic_w, kernel_w
from .params import B_TAIT, CELL_REACH, GAMMA, GZ, KERNEL, RHO_REF, SIGMA, SIGMA_K, H
from .state import FLUID, KIND, MASS, RHO, RHO0, X, Z


@parallel
def shepard_filter(S, n, prm, cstart):
    """Eq. (18): rho_a = sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab over fluid b, self included.

    Reads RHO, writes the filtered values through the scratch row RHO0, then copies them back,
    so no particle reads a neighbour's already-filtered density.
    """
    h, sigma = prm[H], prm[SIGMA]
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    for a in prange(n):
        if S[KIND, a] != FLUID:
            S[RHO0, a] = S[RHO, a]
            continue
        xa, za = S[X, a], S[Z, a]
        num = 0.0
        den = 0.0
        ix, iz = cell_coords(xa, za, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                if not fluid_segment(seg, prm):  # the fluid's ranges alone
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = xa + shift  # as this range sees it
                for b in range(first, last):
                    if S[KIND, b] != FLUID:
                        continue
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    w_ab = cubic_w(math.sqrt(r2) / h, sigma)
                    num += S[MASS, b] * w_ab
                    den += S[MASS, b] / S[RHO, b] * w_ab
        S[RHO0, a] = num / den
    for a in prange(n):
        S[RHO, a] = S[RHO0, a]


@parallel
def shepard_filter_hydrostatic(S, n, prm, cstart):
    """Eq. (18) on the density less its hydrostatic part, with the run's kernel (the modern
    scheme): rho_a = sum_b V_b W_ab (rho_b - (rho^H_b - rho^H_a)) / sum_b V_b W_ab over fluid b.

    Eq. (18) is a weighted mean of the neighbours' densities; where the support is cut (at the
    bed, a wall, the surface) the neighbours sit on one side only, so in still water it pulls
    the bed's fluid towards the lighter water above it and the surface's towards the heavier
    water below (a still tank's bed pressure +4.0 % with the filter every 30 steps). Taking the
    hydrostatic difference out first (as Fourtakas et al. 2019 do for density diffusion) leaves a
    hydrostatic column as it is, cut support or not; with no gravity it is eq. (18). The
    difference is taken from a's own density, rho^H_b - rho_a = rho0 [(rho_a / rho0)^gamma +
    rho0 g (z_a - z_b) / B]^(1/gamma) - rho_a, exact in a hydrostatic column at any depth
    (Fourtakas' form, taken from the surface, is off by (1 - 2 / gamma) rho0 g d / B of itself
    at depth d: 0.35 % at the bed of a 0.4 m tank, which the filter would then impose).
    """
    h, sigma, code = prm[H], prm[SIGMA_K], int(prm[KERNEL])
    rho_ref, b_tait, gamma, g = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], -prm[GZ]
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    support2 = 4.0 * h * h
    for a in prange(n):
        if S[KIND, a] != FLUID:
            S[RHO0, a] = S[RHO, a]
            continue
        xa, za, rho_a = S[X, a], S[Z, a], S[RHO, a]
        # rho_a [(1 + rho0 g dz / (B P_a))^(1/gamma) - 1] with P_a = (rho_a / rho0)^gamma,
        # by the same series as Fourtakas' term
        ratio = rho_a / rho_ref
        b_a = b_tait * ratio ** gamma
        num = 0.0
        den = 0.0
        ix, iz = cell_coords(xa, za, prm)
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                if not fluid_segment(seg, prm):  # the fluid's ranges alone
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = xa + shift  # as this range sees it
                for b in range(first, last):
                    if S[KIND, b] != FLUID:
                        continue
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    vw = S[MASS, b] / S[RHO, b] * kernel_w(math.sqrt(r2) / h, sigma, code)
                    num += vw * (S[RHO, b] - ratio * hydrostatic_density_difference(
                        rho_ref, g, b_a, gamma, dz))
                    den += vw
        S[RHO0, a] = num / den
    for a in prange(n):
        S[RHO, a] = S[RHO0, a]

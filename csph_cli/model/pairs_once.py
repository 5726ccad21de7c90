"""The modern preset's fluid-fluid pairs of eqs. (3)-(4) taken once each, both particles' sums
written from the one evaluation (the root, the kernel's gradient and the products shared), into
acc (DRHO, AX, AZ rows summed, VSIG the largest); rates_modern's gather adds the boundary's
pairs and finishes.

Each pair is taken by the particle of the lower index, so a pair's partner lies in its own row
of cells or the `reach` rows above, within `reach` columns. The cells are grouped in tiles of
at least 2 reach columns and reach rows, taken in four passes by the tiles' parity across and
up: no two tiles of a pass write into one particle, so a pass's tiles, cut into one run a
thread of about equal water, run in parallel, and every sum is taken in an order that the cells
fix, the same whatever the thread count. A tile
is walked row by row of cells, so that the neighbours' rows stay in the core's cache from one
cell to the next. Columns whose neighbours wrap round a periodic flume's seam are taken after,
one by one."""

import math

from .cells import fluid_segment, row_segment, row_segments
from .diffusion import diffusion_factor, fourtakas_diffusion, hydrostatic_density_step
from .jit import kernel, parallel, prange
from .kernel import kernel_grad_factor
from .params import (
    B_TAIT,
    C_REF,
    CELL_REACH,
    DELTA,
    GAMMA,
    GZ,
    NCX,
    NCZ,
    NU,
    PERIOD,
    R2_SOFTENING,
    RHO_REF,
    SIGMA_K,
    H,
)
from .sharing import thread_count
from .state import LAPSE, MASS, PR2, RHO, VOL, U, W, X, Z
from .terms import continuity_term
from .viscosity import laminar_viscosity_reciprocal, momentum_pair

ACC_ROWS = 4  # acc's columns: drho, ax, az (sums), vsig (the largest), a particle's in a row
TILE_COLUMNS = 16  # a tile's width in columns of cells, at least 2 reach
TILE_ROWS = 16  # its height in rows of cells, at least reach


@kernel
def tile_weight(cstart, ncells, ncx, first, last, bottom, top):
    """The fluid particles in the cells first .. last - 1 of rows bottom .. top - 1 (a row's
    cells are consecutive slots)."""
    w = 0
    for iz in range(bottom, top):
        row = ncells + iz * ncx
        w += cstart[row + last] - cstart[row + first]
    return w


@kernel
def cell_pairs_once(S, prm, cstart, acc, ix, iz, consts):
    """Every fluid pair whose lower-index particle lies in cell (ix, iz) (Wendland, the laminar
    term, Fourtakas' diffusion: the preset's terms, as rates_modern.fluid_pairs has them)."""
    h, inv_h, sigma, eta2, support2, delta_hc, rho_ref, g, b_tait, gamma, nu = consts
    reach = int(prm[CELL_REACH])
    segments = row_segments(prm)
    ncx, ncz = int(prm[NCX]), int(prm[NCZ])
    cell = ncx * ncz + iz * ncx + ix
    for a in range(cstart[cell], cstart[cell + 1]):
        xa, za, ua, wa = S[X, a], S[Z, a], S[U, a], S[W, a]
        rho_a, m_a, v_a, pr2_a = S[RHO, a], S[MASS, a], S[VOL, a], S[PR2, a]
        lapse_a = g * S[LAPSE, a]
        drho = 0.0
        ax = 0.0
        az = 0.0
        vsig = acc[a, 3]
        for jz in range(iz, iz + reach + 1):  # the rows below hold lower indices only
            for seg in range(segments):
                if not fluid_segment(seg, prm):
                    continue
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                xa_image = xa + shift
                for b in range(max(first, a + 1), last):
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    r = math.sqrt(r2)
                    grad_f = kernel_grad_factor(r * inv_h, r, h, sigma, 1)
                    m_b, rho_b, v_b, pr2_b = S[MASS, b], S[RHO, b], S[VOL, b], S[PR2, b]
                    du = ua - S[U, b]
                    dw = wa - S[W, b]
                    vdotr = du * dx + dw * dz
                    rho_sum = rho_a + rho_b
                    inv_both = 1.0 / ((r2 + eta2) * rho_sum)
                    inv_r2e = inv_both * rho_sum
                    # a from b
                    drho += continuity_term(m_b, grad_f, du, dw, dx, dz)
                    drho += fourtakas_diffusion(
                        diffusion_factor(delta_hc, v_b, grad_f, r2, inv_r2e), rho_a, rho_b,
                        hydrostatic_density_step(rho_a, lapse_a, gamma, dz))
                    s = momentum_pair(m_b, pr2_a, pr2_b, 0.0, grad_f)
                    sv = laminar_viscosity_reciprocal(m_b, nu, grad_f, r2, inv_both)
                    ax += s * dx + sv * du
                    az += s * dz + sv * dw
                    # b from a: r, u and the kernel's gradient turn round
                    acc[b, 0] += continuity_term(m_a, grad_f, -du, -dw, -dx, -dz)
                    acc[b, 0] += fourtakas_diffusion(
                        diffusion_factor(delta_hc, v_a, grad_f, r2, inv_r2e), rho_b, rho_a,
                        hydrostatic_density_step(rho_b, g * S[LAPSE, b], gamma, -dz))
                    s = momentum_pair(m_a, pr2_b, pr2_a, 0.0, grad_f)
                    sv = laminar_viscosity_reciprocal(m_a, nu, grad_f, r2, inv_both)
                    acc[b, 1] -= s * dx + sv * du
                    acc[b, 2] -= s * dz + sv * dw
                    v = abs(h * vdotr * inv_r2e)
                    vsig = max(vsig, v)
                    acc[b, 3] = max(acc[b, 3], v)
        acc[a, 0] += drho
        acc[a, 1] += ax
        acc[a, 2] += az
        acc[a, 3] = vsig


@kernel
def tile_of(m, across, colour, lo, hi, width, height, ncz):
    """Tile m of pass `colour` (row by row of tiles): its columns first .. last - 1 and rows
    bottom .. top - 1 of cells."""
    first = lo + (2 * (m % across) + colour % 2) * width
    bottom = (2 * (m // across) + colour // 2) * height
    return first, min(first + width, hi), bottom, min(bottom + height, ncz)


@parallel
def fluid_pairs_once(S, n, prm, cstart, acc):
    """acc (>= n, ACC_ROWS) from every fluid pair of the state, each taken once (module
    docstring)."""
    h, sigma = prm[H], prm[SIGMA_K]
    rho_ref, b_tait, gamma, g = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], -prm[GZ]
    consts = (h, 1.0 / h, sigma, prm[R2_SOFTENING], 4.0 * h * h, prm[DELTA] * h * prm[C_REF],
              rho_ref, g, b_tait, gamma, prm[NU])
    for i in prange(n):
        for k in range(ACC_ROWS):
            acc[i, k] = 0.0
    reach = int(prm[CELL_REACH])
    ncx, ncz = int(prm[NCX]), int(prm[NCZ])
    width = max(TILE_COLUMNS, 2 * reach)
    height = max(TILE_ROWS, reach)
    periodic = prm[PERIOD] > 0.0
    lo = reach if periodic else 0  # the first and last `reach` columns wrap round the seam
    hi = ncx - reach if periodic else ncx
    columns = (max(hi - lo, 0) + width - 1) // width
    bands = (ncz + height - 1) // height
    ncells = ncx * ncz
    threads = thread_count(prm)
    for colour in range(4):
        across = (columns - colour % 2 + 1) // 2
        up = (bands - colour // 2 + 1) // 2
        total = 0
        for m in range(across * up):
            first, last, bottom, top = tile_of(m, across, colour, lo, hi, width, height, ncz)
            total += tile_weight(cstart, ncells, ncx, first, last, bottom, top)
        if total == 0:
            continue
        # the pass's tiles in order, cut into one run a thread of about equal water (a tile
        # goes to the run its middle particle falls in), whatever part of the scene holds it
        for t in prange(threads):
            before = 0
            for m in range(across * up):
                first, last, bottom, top = tile_of(m, across, colour, lo, hi, width, height,
                                                   ncz)
                w = tile_weight(cstart, ncells, ncx, first, last, bottom, top)
                if w > 0 and (threads * (2 * before + w)) // (2 * total) == t:
                    for iz in range(bottom, top):
                        for ix in range(first, last):
                            cell_pairs_once(S, prm, cstart, acc, ix, iz, consts)
                before += w
    for ix in range(max(hi, lo), ncx):
        for iz in range(ncz):
            cell_pairs_once(S, prm, cstart, acc, ix, iz, consts)
    for ix in range(min(lo, ncx)):
        for iz in range(ncz):
            cell_pairs_once(S, prm, cstart, acc, ix, iz, consts)

"""Cell-linked list by counting sort, and the reordering of particles by cell.

Cells are square, of side 2h / reach (reach 1: the kernel support; reach 2: half of it), numbered
row by row: c = iz * ncx + ix. The boundary particles and the fluid are binned apart, the
boundary's first: boundary particles of cell c have the slot c, fluid particles the slot
ncells + c. After `sort_by_cell`, the particles of slot k are the contiguous index range
cstart[k] .. cstart[k + 1] - 1, so one kind's cells ix-reach..ix+reach of one row are one
range too: a neighbour search visits 2 reach + 1 rows of two ranges, the boundary's and the
fluid's (`row_segment`), and a gather that wants one kind visits its ranges alone.
Retired particles go to a last, virtual slot (2 ncells) that nobody searches.

Periodic in x (PERIOD > 0, `geometry.periodic: x`), the grid spans exactly one period, and the
cells past one end of a row are those at the other end, their particles seen a period away: a
search visits up to three ranges a row and kind (`row_segment`), and `bin_particles` brings a
particle that left the period back in at the other end as it bins it.
"""

from .jit import kernel, parallel, prange, serial
from .params import CELL, CELL_REACH, NCX, NCZ, PERIOD, XMIN, ZMIN, H
from .state import FLUID, KIND, N_CARRIED, RETIRED, X, Z


@kernel
def cell_coords(x, z, prm):
    """The (ix, iz) of the cell holding (x, z), clamped to the grid."""
    ncx, ncz = int(prm[NCX]), int(prm[NCZ])
    ix = int((x - prm[XMIN]) / prm[CELL])
    iz = int((z - prm[ZMIN]) / prm[CELL])
    ix = min(max(ix, 0), ncx - 1)
    iz = min(max(iz, 0), ncz - 1)
    return ix, iz


@kernel
def kind_segments(prm):
    """How many ranges a search visits per cell row and kind: 1, or 3 periodic in x."""
    return 3 if prm[PERIOD] > 0.0 else 1


@kernel
def row_segments(prm):
    """How many ranges a search visits per cell row: those of the boundary, then the fluid's."""
    return 2 * kind_segments(prm)


@kernel
def row_segment(cstart, prm, ix, jz, reach, seg):
    """Range `seg` of the cells ix - reach .. ix + reach in cell row jz, and the shift to add to
    x_a before it meets the range's particles (once a range, not per pair). The first
    kind_segments are the boundary particles', the rest the fluid's (`fluid_segment`); within a
    kind: 0, those within the grid; 1 and 2 (periodic in x), those past its left end (the
    row's last cells, a period to the left: + PERIOD) and past its right end (its first
    cells, a period to the right: - PERIOD). Empty off the grid or past no end."""
    per = kind_segments(prm)
    if seg >= per:
        return kind_segment(cstart, prm, ix, jz, reach, seg - per,
                            int(prm[NCX]) * int(prm[NCZ]))
    return kind_segment(cstart, prm, ix, jz, reach, seg, 0)


@kernel
def boundary_end(cstart, prm, n):
    """Where the boundary's slots end and the fluid's begin (bin_particles sorts by kind)."""
    return min(cstart[int(prm[NCX]) * int(prm[NCZ])], n)


@kernel
def fluid_segment(seg, prm):
    """Whether range `seg` of a row holds fluid particles (else boundary ones)."""
    return seg >= kind_segments(prm)


@kernel
def kind_segment(cstart, prm, ix, jz, reach, seg, offset):
    """row_segment within one kind, whose slots start at `offset` (0 boundary, ncells
    fluid)."""
    ncx = int(prm[NCX])
    if jz < 0 or jz >= int(prm[NCZ]):
        return 0, 0, 0.0
    row = offset + jz * ncx
    if seg == 0:
        return (cstart[row + max(ix - reach, 0)], cstart[row + min(ix + reach, ncx - 1) + 1],
                0.0)
    if seg == 1:
        if ix - reach >= 0:
            return 0, 0, 0.0
        return cstart[row + ncx + ix - reach], cstart[row + ncx], prm[PERIOD]
    if ix + reach <= ncx - 1:
        return 0, 0, 0.0
    return cstart[row], cstart[row + ix + reach - ncx + 1], -prm[PERIOD]


@kernel
def wrapped_x(x, prm):
    """x brought into the period [XMIN, XMIN + PERIOD) (periodic in x; else x as it is)."""
    period, x0 = prm[PERIOD], prm[XMIN]
    if period <= 0.0 or x0 <= x < x0 + period:  # a point inside keeps its bits
        return x
    return x0 + (x - x0) % period


@serial
def bin_particles(S, n, prm, cell_of, cursor, cstart, order):
    """Counting sort: order[k] is the k-th particle by kind (boundary, fluid, retired) and cell;
    cstart holds the slots' ranges (2 ncells + 2 entries; cursor 2 ncells + 1).
    Periodic in x, a fluid particle that crossed an end of the period comes in at the other
    end first (its cell is where it is now)."""
    ncx = int(prm[NCX])
    ncells = ncx * int(prm[NCZ])
    periodic = prm[PERIOD] > 0.0
    cursor[:] = 0
    for i in range(n):
        kind = S[KIND, i]
        if kind == RETIRED:
            c = 2 * ncells
        else:
            if periodic and kind == FLUID:
                S[X, i] = wrapped_x(S[X, i], prm)
            ix, iz = cell_coords(S[X, i], S[Z, i], prm)
            c = iz * ncx + ix + (ncells if kind == FLUID else 0)
        cell_of[i] = c
        cursor[c] += 1
    cstart[0] = 0
    for c in range(2 * ncells + 1):
        cstart[c + 1] = cstart[c] + cursor[c]
        cursor[c] = cstart[c]
    for i in range(n):
        c = cell_of[i]
        order[cursor[c]] = i
        cursor[c] += 1


@parallel
def permute_carried(S, S2, order, n, rows):
    """S2[:, k] = S[:, order[k]] for the first `rows` rows, those a particle carries."""
    for k in prange(n):
        src = order[k]
        for f in range(rows):
            S2[f, k] = S[f, src]


def sort_by_cell(S, S2, prm, cell_of, cursor, cstart, order, rows=N_CARRIED):
    """Bin, then permute S into S2; the caller swaps the two. Python wrapper for tests."""
    n = S.shape[1]
    bin_particles(S, n, prm, cell_of, cursor, cstart, order)
    permute_carried(S, S2, order, n, rows)


@parallel
def count_pairs(S, n, prm, cstart, out):
    """out[0, a], out[1, a]: the candidates a fluid particle's search visits and those within
    the kernel's support 2h (what a gather evaluates); zero for the others. For `csph bench`."""
    reach = int(prm[CELL_REACH])
    support2 = 4.0 * prm[H] * prm[H]
    segments = row_segments(prm)
    for a in prange(n):
        out[0, a] = 0.0
        out[1, a] = 0.0
        if S[KIND, a] != FLUID:
            continue
        xa, za = S[X, a], S[Z, a]
        ix, iz = cell_coords(xa, za, prm)
        seen = 0
        near = 0
        for jz in range(iz - reach, iz + reach + 1):
            for seg in range(segments):
                first, last, shift = row_segment(cstart, prm, ix, jz, reach, seg)
                for b in range(first, last):
                    seen += 1
                    dx = xa + shift - S[X, b]
                    dz = za - S[Z, b]
                    if b != a and dx * dx + dz * dz < support2:
                        near += 1
        out[0, a] = seen
        out[1, a] = near

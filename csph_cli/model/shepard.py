"""Shepard density filter, eq. (18)."""

import math

from .cells import cell_coords, row_span
from .jit import parallel, prange
from .kernel import cubic_w
from .params import CELL_REACH, SIGMA, H
from .state import FLUID, KIND, MASS, RHO, RHO0, X, Z


@parallel
def shepard_filter(S, n, prm, cstart):
    """Eq. (18): rho_a = sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab over fluid b, self included.

    Reads RHO, writes the filtered values through the scratch row RHO0, then copies them back,
    so no particle reads a neighbour's already-filtered density.
    """
    h, sigma = prm[H], prm[SIGMA]
    reach = int(prm[CELL_REACH])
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
            first, last = row_span(cstart, prm, ix, jz, reach)
            for b in range(first, last):
                if S[KIND, b] != FLUID:
                    continue
                dx = xa - S[X, b]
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

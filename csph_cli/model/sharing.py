"""How a parallel loop shares its particles among the threads.

numba's prange hands each of T threads an equal, contiguous share of the iterations. Particles
sorted by kind and cell put the boundary's first and the bed's water before the rest, so the
walls' work, which only some particles have, would fall to the first thread. A loop over the
slices j of slice_count(T), each over the particles of slice dealt_slice(j, T)
(slice_bounds, slice_particle), instead cuts both the boundary range [0, nb) and the fluid
range [nb, n) into SLICES_PER_THREAD * T slices, and thread t takes slices t, t + T, t + 2 T
... of each kind, in order: spread over the whole scene (so a flume's bed rows, the first few
per cent of its water, are shared too), each slice contiguous in memory, and on one thread
each kind's particles in their own order. A gather's sums do not depend on which thread takes
a particle, so no result depends on T, the parameter array's THREADS (thread_count)."""

from .jit import kernel
from .params import THREADS

SLICES_PER_THREAD = 256


@kernel
def thread_count(prm):
    """The threads the loops share their work among (THREADS, set before each advance)."""
    return max(int(prm[THREADS]), 1)


@kernel
def slice_count(threads):
    """The slices of each kind's range."""
    return SLICES_PER_THREAD * threads


@kernel
def dealt_slice(j, threads):
    """The slice that iteration j of a prange over slice_count(threads) takes: numba's share
    of thread t is j in [256 t, 256 t + 256), which takes slices t, t + T, t + 2 T ..."""
    return (j % SLICES_PER_THREAD) * threads + j // SLICES_PER_THREAD


@kernel
def slice_bounds(s, nb, n, threads):
    """Slice s's boundary particles [lo_b, hi_b) and fluid particles [lo_f, hi_f)."""
    slices = slice_count(threads)
    share_b = (nb + slices - 1) // slices
    share_f = (n - nb + slices - 1) // slices
    lo_b = min(s * share_b, nb)
    lo_f = min(nb + s * share_f, n)
    return lo_b, min(lo_b + share_b, nb), lo_f, min(lo_f + share_f, n)


@kernel
def slice_particle(o, lo_b, hi_b, lo_f):
    """The o-th particle of a slice (its boundary particles first, then its fluid ones)."""
    return lo_b + o if o < hi_b - lo_b else lo_f + (o - (hi_b - lo_b))

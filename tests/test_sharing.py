"""How parallel loops share particles among threads (model/sharing.py): every particle once,
and each thread's share spread over both kinds' ranges, each kind in its order."""

import numpy as np
import pytest

from csph_cli.model.sharing import (
    SLICES_PER_THREAD,
    dealt_slice,
    slice_bounds,
    slice_count,
    slice_particle,
)


def _taken(nb, n, threads, iterations):
    out = []
    for j in iterations:
        lo_b, hi_b, lo_f, hi_f = slice_bounds(dealt_slice(j, threads), nb, n, threads)
        out += [slice_particle(o, lo_b, hi_b, lo_f) for o in range(hi_b - lo_b + hi_f - lo_f)]
    return np.array(out, dtype=int)


@pytest.mark.parametrize("nb, n", [(0, 0), (0, 7), (7, 7), (3, 1000), (3548, 22463),
                                   (2561, 2562)])
@pytest.mark.parametrize("threads", [1, 2, 3, 4])
def test_every_particle_is_dealt_once(nb, n, threads):
    taken = _taken(nb, n, threads, range(slice_count(threads)))
    assert np.array_equal(np.sort(taken), np.arange(n))


@pytest.mark.parametrize("threads", [1, 2, 4])
def test_each_threads_share_spans_both_ranges_in_order(threads):
    nb, n = 3548, 22463
    per = slice_count(threads) // threads  # numba's static share of each thread
    for t in range(threads):
        mine = _taken(nb, n, threads, range(t * per, (t + 1) * per))
        boundary, fluid = mine[mine < nb], mine[mine >= nb]
        # a T-th of each kind, from one end of its range to the other, in order
        assert abs(boundary.size - nb / threads) <= 2 * nb / SLICES_PER_THREAD
        assert abs(fluid.size - (n - nb) / threads) <= 2 * (n - nb) / SLICES_PER_THREAD
        assert boundary.min() < 0.01 * nb and boundary.max() > 0.99 * nb
        assert fluid.min() < nb + 0.01 * (n - nb) and fluid.max() > n - 0.01 * (n - nb) - 1
        assert np.all(np.diff(boundary) > 0) and np.all(np.diff(fluid) > 0)

"""The modern preset's fluid pairs taken once each (model/pairs_once.py): the same rates as the
gather that takes each pair from both sides, to round-off, and the same to the bit on one
thread and on two."""


import numba
import numpy as np
import pytest

from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.loop_modern import prepare_rates
from csph_cli.model.pairs_once import ACC_ROWS
from csph_cli.model.rates_modern import (
    compute_rates_modern,
    compute_rates_modern_once,
    preset_options,
)
from csph_cli.workflows import bench

ROWS = (st.DRHO, st.AX, st.AZ, st.DT_BOUND, st.PADDLE_POWER)


def _moving_state(size=3000, steps=30):
    # the bench's dam break, the preset: 86 x 75 cells, its water in tiles of all four colours
    model = bench.settled_model(size, steps)
    assert preset_options(model.prm)  # the path under test, not the gather's fallback
    return model


def _rates(model, once, threads=None, shared=None):
    """The rates on `threads` threads, the work shared as among `shared` (sharing.py; by
    default as many)."""
    S, prm = model.S.copy(), model.prm.copy()
    old = numba.get_num_threads()
    try:
        if threads is not None:
            numba.set_num_threads(threads)
        prm[pm.THREADS] = shared or numba.get_num_threads()
        if once:
            compute_rates_modern_once(S, model.n, prm, model.cstart,
                                      np.zeros((model.n, ACC_ROWS)))
        else:
            compute_rates_modern(S, model.n, prm, model.cstart)
    finally:
        numba.set_num_threads(old)
    return S


def test_pairs_once_give_the_gathers_rates_to_round_off():
    model = _moving_state()
    fl = model.S[st.KIND] == st.FLUID
    both, once = _rates(model, False), _rates(model, True)
    for row in ROWS:
        scale = np.max(np.abs(both[row, fl])) or 1.0
        assert np.max(np.abs(once[row, fl] - both[row, fl])) <= 1e-12 * scale, row


def test_pairs_once_are_the_same_to_the_bit_on_one_thread_and_two():
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one thread only")
    model = _moving_state()
    fl = model.S[st.KIND] == st.FLUID
    one = _rates(model, True, 1)
    # shared as among 2 and run on 2; as among 4 (runs and slices past the threads) on 2; as
    # among 2 on 1: the sums do not depend on who takes what
    for threads, shared in ((2, 2), (2, 4), (1, 2)):
        other = _rates(model, True, threads, shared)
        for row in ROWS:
            assert np.array_equal(one[row, fl], other[row, fl]), (threads, shared, row)


# 4 columns of cells (all beside the seam), 10 (one tile and the seam's), 40 (three tiles across)
@pytest.mark.parametrize("length", [0.8, 2.0, 8.0])
def test_pairs_once_across_a_periodic_seam(length):
    from test_modern import jitter

    from csph_cli.case import case_from_dict
    from csph_cli.run.assemble import build_model
    from csph_cli.scene import build_scene

    case = case_from_dict({"name": "p", "fluid": {"spacing": 0.05, "depth": 0.3},
                           "geometry": {"walls": [[[0.0, 0.0], [length, 0.0]]], "periodic": "x"},
                           "time": {"end": 0.2}, "sph": {"scheme": "modern"}})
    model = build_model(case, build_scene(case))
    jitter(model)
    prepare_rates(model.S, model.n, model.prm, model.cstart)
    assert preset_options(model.prm)
    fl = model.S[st.KIND] == st.FLUID
    both, once = _rates(model, False), _rates(model, True)
    for row in ROWS:
        scale = np.max(np.abs(both[row, fl])) or 1.0
        assert np.max(np.abs(once[row, fl] - both[row, fl])) <= 1e-12 * scale, row

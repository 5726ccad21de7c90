"""The modern preset's fluid pairs taken once each (model/pairs_once.py): the same rates as the
gather that takes each pair from both sides, to round-off, and the same to the bit on one
thread and on two."""

import math

import numba
import numpy as np
import pytest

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
    model = bench.build(size)  # the bench's dam break, the preset
    model.advance(math.inf, steps)
    prepare_rates(model.S, model.n, model.prm, model.cstart)
    assert preset_options(model.prm)  # the path under test, not the gather's fallback
    return model


def _rates(model, once, threads=None):
    S = model.S.copy()
    old = numba.get_num_threads()
    try:
        if threads is not None:
            numba.set_num_threads(threads)
        if once:
            compute_rates_modern_once(S, model.n, model.prm, model.cstart,
                                      np.zeros((model.n, ACC_ROWS)))
        else:
            compute_rates_modern(S, model.n, model.prm, model.cstart)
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
    one, two = _rates(model, True, 1), _rates(model, True, 2)
    for row in ROWS:
        assert np.array_equal(one[row, fl], two[row, fl]), row


@pytest.mark.parametrize("length", [0.8, 2.0])  # 4 columns of cells (all past the passes), 10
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

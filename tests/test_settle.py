"""fluid.settle: a relaxed start before t = 0 (Model.settle)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from csph_cli.case import case_from_dict
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.run.assemble import build_model
from csph_cli.run.runner import run_case
from csph_cli.scene import build_scene

TANK = [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]


def still_tank(tmp_path, settle=None, dx=0.04):
    fluid = {"spacing": dx, "depth": 0.4}
    if settle:
        fluid["settle"] = settle
    return case_from_dict({"name": "s", "fluid": fluid, "geometry": {"walls": [TANK]},
                           "sph": {"boundary": "mdbc"},
                           "time": {"end": 2.0}, "output": {"dir": str(tmp_path)},
                           "gauges": {"every": 0.01, "points": [
                               {"name": "eta", "kind": "surface", "x": 0.5}]}})


def swing_after_1s(path, dx):
    with xr.open_dataset(path / "gauges.nc") as ds:
        t, eta = ds.time.values, ds.eta.values
    return float(np.ptp(eta[t >= 1.0])) / dx


def test_a_still_tank_s_surface_holds_from_the_start_and_from_a_settled_one(tmp_path):
    """mDBC walls' particles above the water take part in its pressure term only as far as
    their ghosts are wet, so the top corners are not driven off the walls and the surface
    stays within a tenth of a spacing after the first second; so does a second's relaxed
    start."""
    dx = 0.04
    run_case(still_tank(tmp_path / "raw", dx=dx), progress=False)
    run_case(still_tank(tmp_path / "settled", {"time": 1.0}, dx=dx), progress=False)
    raw, settled = swing_after_1s(tmp_path / "raw", dx), swing_after_1s(tmp_path / "settled", dx)
    assert raw < 0.1 and settled < 0.1, (raw, settled)


def test_settle_leaves_the_clock_the_paddle_and_the_damping_as_the_case_has_them():
    case = case_from_dict({
        "name": "p", "fluid": {"spacing": 0.05, "depth": 0.3},
        "geometry": {"walls": [[[-0.2, 0.0], [3.0, 0.0], [3.0, 0.6]]],
                     "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.6, "period": 1.2,
                                   "height": 0.03}},
        "time": {"end": 1.0}})
    m = build_model(case, build_scene(case))
    before = m.prm.copy()
    paddle = m.S[st.KIND] == st.PADDLE
    rest = np.sort(m.S[st.X, paddle])
    result = m.settle(0.3, 10.0)
    assert result.ok and m.t == 0.0 and m.step == 0
    assert np.array_equal(m.prm[[pm.PAD_TYPE, pm.DAMP_A, pm.DAMP_B, pm.DAMP_RATE]],
                          before[[pm.PAD_TYPE, pm.DAMP_A, pm.DAMP_B, pm.DAMP_RATE]])
    fluid = m.S[st.KIND] == st.FLUID
    assert np.all(m.S[st.U, fluid] == 0.0) and np.all(m.S[st.W, fluid] == 0.0)
    # the paddle stood where it stands at t = 0 all along
    assert np.allclose(np.sort(m.S[st.X, m.S[st.KIND] == st.PADDLE]), rest)

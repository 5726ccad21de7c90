"""Loads on walls: the boundary particles' reactions (model/loads.py), the parts and wall-pressure
windows they are summed over (scene/wall_gauges.py), and force / wall-pressure gauges."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from csph_cli.case import case_from_dict
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.eos import equation_of_state_all
from csph_cli.model.loads import boundary_reactions
from csph_cli.model.rates import compute_rates
from csph_cli.model.rates_modern import compute_rates_modern
from csph_cli.model.turbulence import sps_stress
from csph_cli.run.assemble import build_model
from csph_cli.run.runner import run_case
from csph_cli.scene import SceneError, build_scene

TANK = [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
RHO_G = 1000.0 * 9.81


def tank(dx=0.05, depth=0.4, gauges=None, end=1.0, out=None, **sph):
    d = {"name": "t", "fluid": {"spacing": dx, "depth": depth}, "geometry": {"walls": [TANK]},
         "time": {"end": end}, "sph": sph}
    if gauges:
        d["gauges"] = {"every": 0.01, "points": gauges}
    if out:
        d["output"] = {"dir": str(out)}
    return case_from_dict(d)


def jittered(case, seed=5):
    """The case's model with its fluid moved and stirred, some of it closing on the bed."""
    m = build_model(case, build_scene(case))
    S = m.S  # model.sort() below swaps in a new array: m.S is read again after it
    rng = np.random.default_rng(seed)
    dx = case.fluid.spacing
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    S[st.X, fl] += rng.uniform(-0.2, 0.2, fl.size) * dx
    S[st.Z, fl] += rng.uniform(-0.3, 0.1, fl.size) * dx
    S[st.U, fl] = rng.normal(0, 0.2, fl.size)
    S[st.W, fl] = rng.normal(0, 0.2, fl.size)
    S[st.RHO] *= 1.0 + rng.uniform(-0.005, 0.005, S.shape[1])
    equation_of_state_all(S, m.n, m.prm)
    m.sort()
    equation_of_state_all(m.S, m.n, m.prm)
    return m


def test_lennard_jones_reactions_match_eq_10_summed_by_brute_force():
    case = tank(scheme="paper")
    m = jittered(case)
    S, prm = m.S, m.prm
    fl, bd = S[st.KIND] == st.FLUID, S[st.KIND] != st.FLUID
    ex = S[st.X, fl][:, None] - S[st.X, bd][None, :]
    ez = S[st.Z, fl][:, None] - S[st.Z, bd][None, :]
    r2 = ex ** 2 + ez ** 2
    r0, d = prm[pm.LJ_R0], prm[pm.LJ_D]
    q = np.where(r2 < r0 * r0, r0 * r0 / r2, 1.0)
    f = np.where(r2 < r0 * r0, d * (q ** (0.5 * prm[pm.LJ_N1]) - q ** (0.5 * prm[pm.LJ_N2]))
                 / r2, 0.0)
    mass = S[st.MASS, fl][:, None]
    want = -np.array([(mass * f * ex).sum(axis=0), (mass * f * ez).sum(axis=0)])
    ids = S[st.ID, bd].astype(np.int64)
    got = m.load_sampler(ids)()[:2, ids]
    assert np.abs(want).max() > 1.0  # some fluid is inside r0 of the bed
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())


@pytest.mark.parametrize("sph", [{}, {"viscosity": "artificial", "alpha": 0.3},
                                 {"boundary": "dynamic"}, {"boundary": "dynamic",
                                                           "mdbc_guard": 0.0},
                                 {"scheme": "paper"},
                                 {"viscosity": "laminar_sps", "nu": 1e-3}])
def test_reactions_are_what_the_boundary_exerts_on_the_fluid(sph):
    """Fluid-fluid pair forces cancel, so the fluid's momentum rate less gravity is the
    boundary's force on it: the reactions summed over every boundary particle are its
    negative, to round-off, in a disordered, moving tank."""
    case = tank(**sph)
    m = jittered(case)
    S = m.S
    if case.sph.is_paper:
        compute_rates(S, m.n, m.prm, m.cstart)
    else:
        if case.sph.viscosity == "laminar_sps":
            sps_stress(S, m.n, m.prm, m.cstart)
        compute_rates_modern(S, m.n, m.prm, m.cstart)
    ids = S[st.ID, S[st.KIND] != st.FLUID].astype(np.int64)
    out = m.load_sampler(ids)()
    fl = S[st.KIND] == st.FLUID
    on_fluid = np.array([np.sum(S[st.MASS, fl] * S[st.AX, fl]),
                         np.sum(S[st.MASS, fl] * (S[st.AZ, fl] + case.gravity))])
    got = out[:2, ids].sum(axis=1)
    assert np.abs(on_fluid).max() > 1.0  # the walls do hold the water
    np.testing.assert_allclose(got, -on_fluid, rtol=1e-9, atol=1e-9 * np.abs(on_fluid).max())


def test_the_reactions_kernel_writes_only_the_ids_asked_for():
    case = tank()
    m = build_model(case, build_scene(case))
    out = np.full((6, m.n), 7.0)
    wanted = np.zeros(m.n, dtype=np.bool_)
    wanted[m.n_fluid] = True  # the first fixed particle
    boundary_reactions(m.S, m.n, m.prm, m.cstart, wanted, out)
    assert np.all(out[:, :m.n_fluid] == 7.0) and np.all(out[:, m.n_fluid + 1:] == 7.0)


def test_a_still_tank_loads_its_walls_hydrostatically(tmp_path):
    """rho g d^2 / 2 on each side wall, the water's weight on the bed, rho g d^3 / 6 about the
    wall's foot, rho g (d - z) on the wall at mid-depth: time means once the start-up's
    acoustic swing has settled (dx 0.05: 8 rows, the coarsest sensible)."""
    d = 0.4
    gauges = [{"name": "left", "kind": "force", "part": "walls.0.0", "about": [0.0, 0.0]},
              {"name": "bed", "kind": "force", "part": "walls.0.1"},
              {"name": "right", "kind": "force", "part": "walls.0.2"},
              {"name": "all", "kind": "force", "part": "walls.0"},
              {"name": "pw", "kind": "wall_pressure", "x": 1.0, "z": 0.2, "diameter": 0.1}]
    case = tank(0.05, d, gauges, end=2.0, out=tmp_path)
    run_case(case, progress=False)
    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        g = ds.load()
    late = g.time.values >= 1.0

    def mean(v):
        return float(g[v].values[late].mean())

    side = RHO_G * d * d / 2
    assert -mean("left_fx") == pytest.approx(side, rel=0.02)
    assert mean("right_fx") == pytest.approx(side, rel=0.02)
    assert -mean("bed_fz") == pytest.approx(RHO_G * d * 1.0, rel=0.01)
    assert mean("left_m") == pytest.approx(RHO_G * d ** 3 / 6, rel=0.04)
    # the whole tank: no net horizontal push, the water's weight down
    assert abs(mean("all_fx")) < 1e-3 * side
    assert -mean("all_fz") == pytest.approx(RHO_G * d * 1.0, rel=0.01)
    assert mean("pw_p") == pytest.approx(RHO_G * (d - 0.2), rel=0.03)
    assert g["left_fx"].attrs["units"] == "N/m" and g["pw_p"].attrs["units"] == "Pa"


def test_a_paddle_force_gauge_reads_power(tmp_path):
    case = case_from_dict({
        "name": "p", "fluid": {"spacing": 0.05, "depth": 0.3},
        "geometry": {"walls": [[[-0.2, 0.0], [3.0, 0.0], [3.0, 0.6]]],
                     "wavemaker": {"type": "piston", "x": 0.0, "top_z": 0.6, "period": 1.2,
                                   "height": 0.03, "ramp": 0.0}},
        "time": {"end": 0.6}, "output": {"dir": str(tmp_path)},
        "gauges": {"every": 0.02, "points": [{"name": "pad", "kind": "force",
                                             "part": "paddle"}]}})
    run_case(case, progress=False)
    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        g = ds.load()
    # the water pushes the piston back (-x, about rho g d^2 / 2 at rest), and the piston feeds
    # it energy on average over its forward stroke
    assert float(g.pad_fx.values.max()) < 0.0
    assert -float(g.pad_fx.values[0]) == pytest.approx(RHO_G * 0.3 ** 2 / 2, rel=0.1)
    assert float(g.pad_power.values[1:].mean()) > 0.0


@pytest.mark.parametrize("gauge,key,what", [
    ({"name": "f", "kind": "force", "part": "walls.3"}, "gauges.points[0].part",
     "'walls.3' is no part of this case"),
    ({"name": "f", "kind": "force", "part": "paddle"}, "gauges.points[0].part",
     "the case has no wavemaker"),
    ({"name": "p", "kind": "wall_pressure", "x": 0.5, "z": 0.2}, "gauges.points[0].x",
     "from the nearest wall line"),
    ({"name": "p", "kind": "wall_pressure", "x": 0.0, "z": 0.2, "diameter": 1.0},
     "gauges.points[0].diameter", "wider than its wall segment"),
])
def test_a_wall_gauge_that_cannot_be_read_is_one_clear_line(gauge, key, what):
    with pytest.raises(SceneError) as err:
        build_scene(tank(gauges=[gauge]))
    msg = str(err.value)
    assert msg.startswith(key) and what in msg and "\n" not in msg, msg


@pytest.mark.parametrize("breakwater", [None, {"toe_x": 2.0, "slope": "2:1", "crest_z": 0.5}])
def test_the_parts_share_each_boundary_particle_s_load_once(breakwater):
    """Over the parts that make up the scene, each fixed particle's force is counted once (the
    shares add to the identity); a corner block's particles, behind a side wall and the bed,
    give the wall their horizontal load and the bed their vertical."""
    walls = [[0.0, 0.6], [0.0, 0.0], [3.0, 0.0], [3.0, 0.6]]
    parts = ["walls.0.0", "walls.0.1", "walls.0.2"] + (["breakwater"] if breakwater else [])
    geometry = {"walls": [walls]} | ({"breakwater": breakwater} if breakwater else {})
    case = case_from_dict({
        "name": "s", "fluid": {"spacing": 0.05, "depth": 0.3}, "geometry": geometry,
        "time": {"end": 0.1}, "gauges": {"every": 0.01, "points": [
            {"name": f"g{k}", "kind": "force", "part": part} for k, part in enumerate(parts)]}})
    scene = build_scene(case)
    total = np.zeros((scene.fixed.shape[0], 2, 2))
    for g in scene.wall_gauges:
        total[g.rows] += g.shares if g.shares is not None else np.eye(2)
    assert np.allclose(total, np.eye(2))
    left, bed = scene.wall_gauges[0], scene.wall_gauges[1]
    block = np.flatnonzero((scene.fixed[:, 0] < 0.0) & (scene.fixed[:, 1] < 0.0))
    assert block.size == case.sph.boundary_layers ** 2
    for g, own in ((left, [[1.0, 0.0], [0.0, 0.0]]), (bed, [[0.0, 0.0], [0.0, 1.0]])):
        at = np.searchsorted(g.rows, block)
        assert np.array_equal(g.rows[at], block)
        assert np.allclose(g.shares[at], own)


def test_a_scene_without_wall_gauges_resolves_none():
    scene = build_scene(tank(gauges=[{"name": "e", "kind": "surface", "x": 0.5}]))
    assert scene.wall_gauges == []


def test_runup_wires_read_the_still_level_at_a_wall_and_on_a_slope(tmp_path):
    """At rest the highest wetted point up a vertical wall is the still level, within the
    spacing's tenth that the start's settling moves it, and up a 2:1 face too (mDBC walls;
    measured here: 0.15 dx low at the wall, 0.04-0.08 dx on the face over 6 s; read at a wet
    fraction of 1/2 the face's wire was 0.47 dx low, the wedge of water beside it giving 0.27
    at a level surface)."""
    dx, d = 0.05, 0.3
    case = case_from_dict({
        "sph": {"boundary": "mdbc"},
        "name": "r", "fluid": {"spacing": dx, "depth": d},
        "geometry": {"walls": [[[0.0, 0.6], [0.0, 0.0], [3.0, 0.0], [3.0, 0.6]]],
                     "breakwater": {"toe_x": 2.0, "slope": "2:1", "crest_z": 0.5}},
        "time": {"end": 1.5}, "output": {"dir": str(tmp_path)},
        "gauges": {"every": 0.02, "points": [
            {"name": "wall", "kind": "runup", "x": 0.0, "z": 0.1},
            {"name": "face", "kind": "runup", "x": 2.2, "z": 0.1},
            {"name": "eta", "kind": "surface", "x": 1.0}]}})
    run_case(case, progress=False)
    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        g = ds.load()
    late = g.time.values >= 0.5
    level = float(g.eta.values[late].mean())
    assert float(g.wall.values[late].mean()) == pytest.approx(level, abs=0.3 * dx)
    assert float(g.face.values[late].mean()) == pytest.approx(level, abs=0.2 * dx)
    assert abs(level) < 0.2 * dx
    assert g.face.attrs["units"] == "m"


@pytest.mark.parametrize("gauge,key,what", [
    ({"name": "r", "kind": "runup", "x": 1.0, "z": 0.6}, "gauges.points[0].z",
     "above the still level"),
    ({"name": "r", "kind": "runup", "x": 0.5, "z": 0.0}, "gauges.points[0].x",
     "lies on a level line"),
])
def test_a_runup_wire_that_cannot_be_read_is_one_clear_line(gauge, key, what):
    with pytest.raises(SceneError) as err:
        build_scene(tank(gauges=[gauge]))
    msg = str(err.value)
    assert msg.startswith(key) and what in msg and "\n" not in msg, msg


def test_point_gauges_read_the_same_beside_a_wall_as_away_from_it(tmp_path):
    """Pressure gauges 0.5 to 3 h from the bed and from a side wall read rho g (d - z) alike,
    and surface gauges as near the wall read the still level: the first-order corrected
    interpolation and the walls' share taken out of the wet fraction (a fluid-only Shepard
    average read 8-12 % low here, and the surface half a spacing low or nothing at 0.5 h)."""
    dx, d = 0.04, 0.4
    h = 2.0 * dx
    pts = [{"name": "eta_far", "kind": "surface", "x": 0.5}]
    for k, m in enumerate((0.5, 1.0, 2.0, 3.0)):
        pts += [{"name": f"bed{k}", "kind": "pressure", "x": 0.5, "z": m * h},
                {"name": f"side{k}", "kind": "pressure", "x": 1.0 - m * h, "z": 0.2},
                {"name": f"eta{k}", "kind": "surface", "x": 1.0 - m * h}]
    run_case(tank(dx, d, pts, end=2.0, out=tmp_path), progress=False)
    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        g = ds.load()
    late = g.time.values >= 1.0

    def mean(v):
        return float(g[v].values[late].mean())

    bed = [mean(f"bed{k}_p") / (RHO_G * (d - m * h)) - 1 for k, m in enumerate((0.5, 1, 2, 3))]
    side = [mean(f"side{k}_p") / (RHO_G * (d - 0.2)) - 1 for k in range(4)]
    assert max(abs(e) for e in bed + side) < 0.02, (bed, side)
    assert max(side) - min(side) < 0.003, side
    far = mean("eta_far")
    for k in range(4):
        assert abs(mean(f"eta{k}") - far) < 0.25 * dx, (k, mean(f"eta{k}"), far)


def test_the_checks_take_wall_gauges_without_a_place():
    """`csph check`'s warnings pass over a force gauge, which names a part, not a point."""
    from csph_cli.run.checks import warnings

    case = tank(gauges=[{"name": "f", "kind": "force", "part": "walls.0"},
                        {"name": "p", "kind": "wall_pressure", "x": 0.0, "z": 0.2}])
    assert isinstance(warnings(case, build_scene(case)), list)


def test_the_checks_warn_of_the_wall_surface_beside_dynamic_walls_in_waves():
    """Beside dynamic-boundary walls a run-up wire and a surface gauge at a wall read low in
    waves (docs/verification/loads.md): `csph check` says so, and not for mDBC walls, a gauge
    away from the walls or still water."""
    from csph_cli.run.checks import warnings

    def flume(boundary, wavemaker=True):
        data = {"name": "w", "sph": {"scheme": "modern", "boundary": boundary},
                "fluid": {"spacing": 0.05, "depth": 0.3},
                "geometry": {"walls": [[[-0.1, 0.0], [4.0, 0.0], [4.0, 0.5]]]},
                "time": {"end": 1.0}, "output": {"dir": "unused"},
                "gauges": {"every": 0.1, "points": [
                    {"name": "wire", "kind": "runup", "x": 4.0, "z": 0.1},
                    {"name": "near", "kind": "surface", "x": 3.9},
                    {"name": "far", "kind": "surface", "x": 2.0}]}}
        if wavemaker:
            data["geometry"]["wavemaker"] = {"type": "piston", "x": 0.0, "top_z": 0.5,
                                             "period": 1.4, "height": 0.04}
        else:
            data["geometry"]["walls"][0][0] = [0.0, 0.5]
        case = case_from_dict(data)
        return [w.split(":")[0] for w in warnings(case, build_scene(case))
                if "dynamic-boundary" in w]

    assert flume("dynamic") == ["gauge wire", "gauge near"]
    assert flume("mdbc") == []
    assert flume("dynamic", wavemaker=False) == []


def test_a_runup_wire_bridges_a_gap_in_the_water_but_not_a_drop_above_it():
    """A dry stretch of the wire shorter than RUNUP_BRIDGE within the water (the gaps between
    particles sliding down a wall) does not end the wetted length; a longer one does."""
    from csph_cli.scene.wall_gauges import RUNUP_BRIDGE, RUNUP_OFFSET

    dx, d = 0.05, 0.3
    case = case_from_dict({
        "sph": {"boundary": "mdbc"}, "name": "r", "fluid": {"spacing": dx, "depth": d},
        "geometry": {"walls": [[[0.0, 0.6], [0.0, 0.0], [1.0, 0.0], [1.0, 0.6]]]},
        "time": {"end": 0.1}, "output": {"dir": "unused"}})
    model = build_model(case, build_scene(case))
    model.sort()

    def wire(bridge):
        return model.runup(0.0, 0.05, 0.0, 1.0, 1.0, 0.0, RUNUP_OFFSET * dx, 0.5, 0.25 * dx,
                           bridge * dx, 0.5)

    assert wire(RUNUP_BRIDGE) == pytest.approx(d, abs=0.3 * dx)
    S = model.S
    fluid = S[st.KIND] == st.FLUID
    # a gap: the fluid within 3 dx of the wall taken out over one spacing at mid-depth
    gap = fluid & (S[st.X] < 3 * dx) & (np.abs(S[st.Z] - 0.15) < 0.6 * dx)
    S[st.KIND, gap] = st.RETIRED
    model.sort()
    assert wire(RUNUP_BRIDGE) == pytest.approx(d, abs=0.3 * dx)
    assert wire(0.0) < 0.15 + dx
    # a deeper gap (three rows) ends it
    S = model.S
    gap = (S[st.KIND] == st.FLUID) & (S[st.X] < 3 * dx) & (np.abs(S[st.Z] - 0.15) < 1.6 * dx)
    S[st.KIND, gap] = st.RETIRED
    model.sort()
    assert wire(RUNUP_BRIDGE) < 0.15 + dx


def test_a_level_surface_s_wet_fraction_beside_a_face():
    """probes.surface_share: 1/2 beside a vertical wall at any offset (the water is half the
    open kernel by symmetry); on a face at angle beta, beta / pi at the face itself (the water
    a wedge of angle beta in the open half-plane), rising towards 1/2 with the offset."""
    from csph_cli.model.kernel import sigma_2d
    from csph_cli.model.probes import surface_share

    h = 0.1
    sigma = sigma_2d(h)
    for offset in (0.0, 0.25 * h, 0.5 * h):
        assert surface_share(-1.0, 0.0, offset, h, sigma) == pytest.approx(0.5, abs=1e-9)
    beta = math.atan(0.5)  # a 2:1 face
    n = (-math.sin(beta), math.cos(beta))
    assert surface_share(*n, 0.0, h, sigma) == pytest.approx(beta / math.pi, abs=2e-3)
    shares = [surface_share(*n, o * h, h, sigma) for o in (0.0, 0.25, 0.5, 1.0)]
    assert all(a < b < 0.5 for a, b in zip(shares, shares[1:], strict=False))


def test_a_paddles_mean_power_is_fitted_beside_its_harmonics():
    """`csph validate loads` reads the paddle's mean power beside the rest force times its
    velocity (23 W/m at the wave's frequency against a mean of 0.76 in its linear piston flume):
    exact over any window, where a plain mean over 1.98 periods is several per cent off."""
    from csph_cli.analysis.standing import harmonics_fit

    omega = 2 * np.pi / 2.41
    t = np.arange(7.23, 7.23 + 1.98 * 2.41, 0.01)
    power = 0.76 + 23.4 * np.sin(omega * t + 0.3) + 0.7 * np.cos(2 * omega * t - 1.0)
    assert harmonics_fit(t, power, omega, 3)[0][0] == pytest.approx(0.76, rel=1e-9)
    assert abs(np.mean(power) / 0.76 - 1) > 0.05


def test_the_held_column_s_thrust_is_the_weight_above_integrated_over_the_depth():
    """`csph validate loads` sets its side-wall force beside the thrust of the water the scene
    holds: the column laid at eq. (9)'s density under rho0 g (d - z), whose pressure at depth D
    is the weight above it; rho0 g d^2 / 2 in the incompressible limit, about g d / (3 c^2)
    above it otherwise."""
    from csph_cli.model.eos import tait_density
    from csph_cli.workflows.validate.loads import held_column_thrust

    rho0, g, d, gamma = 1000.0, 9.81, 0.4, 7.0
    c = 12.0 * math.sqrt(g * d)
    b = rho0 * c * c / gamma
    depth = np.linspace(0.0, d, 20001)
    rho = tait_density(rho0 * g * depth, rho0, b, gamma)
    weight_above = g * np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1])
                                                        * np.diff(depth))])
    thrust = np.sum(0.5 * (weight_above[1:] + weight_above[:-1]) * np.diff(depth))
    assert held_column_thrust(d, rho0, g, b, gamma) == pytest.approx(thrust, rel=1e-7)
    excess = held_column_thrust(d, rho0, g, b, gamma) / (rho0 * g * d * d / 2) - 1.0
    assert excess == pytest.approx(g * d / (3 * c * c), rel=0.02)
    assert held_column_thrust(d, rho0, g, b * 1e4, gamma) == pytest.approx(
        rho0 * g * d * d / 2, rel=1e-6)


def test_validate_loads_says_when_a_run_ends_before_its_means_start(tmp_path, monkeypatch):
    """A still scene that ends (or stops) before the means' start has no figures: NaN, with a
    line that says why, not a traceback."""
    from csph_cli.workflows.validate import loads

    monkeypatch.setattr(loads, "END", 0.2)
    said = []
    r = loads.measure("tank", 0.05, {}, tmp_path, said.append)
    assert any("before the means'" in line for line in said), said
    assert math.isnan(r["mean_speed"]["left wall"]["mean"])
    assert math.isnan(r["loads"]["left wall Fx"]["value"])


def test_the_loads_at_the_start_are_this_state_s_not_the_buffers_memory():
    """At t = 0, before any step, the mDBC particles' loads read their wetness and ghost
    velocities as the first step computes them: the same after the second buffer is spoilt and
    the particles reordered, and after those rows are computed again."""
    from csph_cli.model.loop_modern import prepare_rates

    case = tank(boundary="mdbc")
    m = build_model(case, build_scene(case))
    ids = m.S[st.ID, m.S[st.KIND] != st.FLUID].astype(np.int64)
    sample = m.load_sampler(ids)
    first = sample()[:2].copy()
    assert np.all(np.isfinite(first)) and np.abs(first).max() > 1.0
    m.S2[:] = np.nan
    m.sort()
    np.testing.assert_array_equal(sample()[:2], first)
    prepare_rates(m.S, m.n, m.prm, m.cstart)
    np.testing.assert_array_equal(sample()[:2], first)

"""Periodic x (`geometry.periodic: x`) and the oscillating body force (`forcing`): the gather
sees each particle's nearest image across the seam (against the brute-force reference), a
periodic scene is the same wherever the seam falls, still water stays still and in the
period, the force drives the free stream it should, and what cannot be periodic is refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_cli import _one_line_error
from test_modern import assert_gather_matches_reference, jitter
from typer.testing import CliRunner

from csph_cli.case import case_from_dict
from csph_cli.cli import app
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.loop_modern import finish_densities, prepare_rates
from csph_cli.model.rates_modern import compute_rates_modern
from csph_cli.run.assemble import build_model
from csph_cli.run.runner import run_case
from csph_cli.scene import build_scene


def periodic(spacing=0.05, length=0.8, depth=0.3, forcing=None, **sph):
    data = {"name": "p", "fluid": {"spacing": spacing, "depth": depth},
            "geometry": {"walls": [[[0.0, 0.0], [length, 0.0]]], "periodic": "x"},
            "time": {"end": 0.2}, "sph": {"scheme": "modern", **sph}}
    if forcing:
        data["forcing"] = forcing
    case = case_from_dict(data)
    return case, build_model(case, build_scene(case))


def test_the_lattice_and_the_bed_repeat_across_the_seam():
    _, m = periodic()
    S, dx = m.S, 0.05
    for kind in (st.FLUID, st.FIXED):
        xs = np.unique(np.round(S[st.X, S[st.KIND] == kind] / dx, 9))
        assert np.allclose(xs, np.arange(16) + 0.5)  # 16 columns, half a spacing off each end
    assert m.prm[pm.PERIOD] == pytest.approx(0.8)
    assert m.prm[pm.XMIN] == 0.0 and int(m.prm[pm.NCX]) * m.prm[pm.CELL] == pytest.approx(0.8)


@pytest.mark.parametrize("sph", [{"boundary": "dynamic"},
                                 {"boundary": "dynamic", "viscosity": "laminar", "nu": 1e-3,
                                  "density_diffusion": {"type": "antuono", "delta": 0.1}}])
def test_periodic_rates_match_brute_force_with_the_nearest_image(sph):
    _, m = periodic(**sph)
    jitter(m)
    S = m.S
    near_seam = (S[st.KIND] == st.FLUID) & ((S[st.X] < 0.2) | (S[st.X] > 0.6))
    assert near_seam.sum() > 20
    assert_gather_matches_reference(m)  # the reference takes the nearest image


def test_a_periodic_scene_is_the_same_wherever_the_seam_falls():
    """The same water, laid from a seam a quarter period along: every particle's rates equal
    to round-off (a particle beside the seam in one is mid-flume in the other)."""
    _, a = periodic(boundary="mdbc")
    _, b = periodic(boundary="mdbc")
    for m in (a, b):
        jitter(m)
    shift = 0.2
    S = b.S
    S[st.X] = np.where(S[st.KIND] == st.FLUID, (a.S[st.X] + shift) % 0.8, S[st.X])
    b.S[st.Z], b.S[st.U], b.S[st.W] = a.S[st.Z], a.S[st.U], a.S[st.W]
    b.S[st.RHO] = a.S[st.RHO]
    # the bed of b is a's moved by the shift too (it is uniform: the same positions, re-matched)
    for m in (a, b):
        finish_densities(m.S, m.n, m.prm)
        m.sort()
        prepare_rates(m.S, m.n, m.prm, m.cstart)
        compute_rates_modern(m.S, m.n, m.prm, m.cstart)
    fa = a.S[:, a.S[st.KIND] == st.FLUID]
    fb = b.S[:, b.S[st.KIND] == st.FLUID]
    fa, fb = fa[:, np.argsort(fa[st.ID])], fb[:, np.argsort(fb[st.ID])]
    for row in (st.DRHO, st.AX, st.AZ):
        assert np.max(np.abs(fa[row] - fb[row])) <= 1e-9 * np.max(np.abs(fa[row])), row


def test_still_water_in_a_periodic_flume_stays_still_and_in_its_period(tmp_path):
    case, _ = periodic()
    data = case.model_dump(mode="json")
    data["time"]["end"] = 0.5
    data["output"] = {"dir": str(tmp_path)}
    run = run_case(case_from_dict(data), progress=False)
    p = run.model.particles()
    fluid = p["kind"] == 0
    assert run.summary["n_retired"] == 0
    assert fluid.sum() == run.summary["n_fluid"] == 16 * 6
    assert np.all((p["x"][fluid] >= 0.0) & (p["x"][fluid] < 0.8 + 1e-9))
    assert np.max(np.hypot(p["u"][fluid], p["w"][fluid])) < 0.01 * math.sqrt(9.81 * 0.3)


def test_the_body_force_drives_the_free_stream_and_carries_water_across_the_seam(tmp_path):
    """An oscillating force of amplitude A = U0 omega moves the water far from the bed as
    U0 sin(omega t) (no advection in a uniform flow); with U0 / omega of a few spacings every
    particle crosses the seam and comes back, and none is lost."""
    period, u0 = 0.5, 0.6
    case, _ = periodic(spacing=0.05, forcing={"amplitude": u0 * 2 * math.pi / period,
                                              "period": period})
    data = case.model_dump(mode="json")
    data["time"]["end"] = 0.375  # three quarters of a period: u = -U0 far from the bed
    data["output"] = {"dir": str(tmp_path)}
    run = run_case(case_from_dict(data), progress=False)
    p = run.model.particles()
    fluid = p["kind"] == 0
    assert fluid.sum() == run.summary["n_fluid"] and run.summary["n_retired"] == 0
    top = fluid & (p["z"] > 0.15)
    assert np.mean(p["u"][top]) == pytest.approx(-u0, rel=0.05)
    assert np.all((p["x"][fluid] >= 0.0) & (p["x"][fluid] < 0.8 + 1e-9))


runner = CliRunner()
BED = "[[[0, 0], [0.8, 0]]]"


@pytest.mark.parametrize("geometry, says", [
    (f"{{walls: {BED}, periodic: x, wavemaker: {{type: piston, x: 0.1, top_z: 0.5, "
     "period: 1, height: 0.01}}", "geometry.wavemaker"),
    ("{walls: [[[0, 0.5], [0, 0], [0.8, 0]]], periodic: x}", "geometry.walls"),
    ("{walls: [[[0, 0], [0.8, 0.1]]], periodic: x}", "geometry.walls"),
    ("{walls: [[[0, 0], [0.81, 0]]], periodic: x}", "fluid.spacing"),
    ("{walls: [[[0, 0], [0.2, 0]]], periodic: x}", "geometry.periodic"),
])
def test_what_cannot_be_periodic_is_one_clear_line(tmp_path, geometry, says):
    path = tmp_path / "case.yaml"
    path.write_text(f"name: p\nfluid: {{spacing: 0.05, depth: 0.3}}\ngeometry: {geometry}\n"
                    "time: {end: 0.1}\n")
    _one_line_error(runner.invoke(app, ["check", str(path)]), says)


@pytest.mark.slow
def test_the_stokes_layer_slips_at_the_presets_walls_and_not_with_no_slip(tmp_path):
    """`csph validate stokes`'s runs at delta = 4 dx (coarse, dx 0.02): with the wall
    particles' own velocity the layer's first row runs about a quarter of U0 too fast (the
    no-slip point 0.7 dx behind the face); with mdbc_velocity: no_slip within 6 %; the free
    stream within 2 % of U0 either way."""
    import xarray as xr

    from csph_cli.workflows.validate import stokes as sk

    found = {}
    for label in ("mdbc", "mdbc, no_slip"):
        case = case_from_dict(sk.case_data(0.02, 4, sk.WALLS[label], {}, tmp_path / label))
        run_case(case, progress=False)
        heights = np.array([p.z for p in case.gauges.points])
        with xr.open_dataset(tmp_path / label / "gauges.nc") as ds:
            found[label] = sk.measure(ds.load(), heights, 4 * 0.02)
    assert 0.15 < found["mdbc"]["amplitude_error"] < 0.35
    assert abs(found["mdbc, no_slip"]["amplitude_error"]) < 0.06
    assert found["mdbc, no_slip"]["phase_error_deg"] < 4.0
    for m in found.values():
        assert m["free_stream"] == pytest.approx(1.0, abs=0.02)


def wave_case(tmp_path=None, spacing=0.04, height=0.04, end=0.2, gauges=None, **extra):
    data = {"name": "w", "fluid": {"spacing": spacing, "depth": 0.3},
            "geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]], "periodic": "x"},
            "initial_wave": {"height": height}, "time": {"end": end},
            "sph": {"scheme": "modern"}, **extra}
    if tmp_path is not None:
        data["output"] = {"dir": str(tmp_path)}
    if gauges:
        data["gauges"] = {"every": 0.02, "points": gauges}
    return case_from_dict(data)


def test_the_initial_wave_holds_the_waves_mass_and_linear_theorys_velocity():
    """Each column filled to d + a cos(kx) to a node, the still water's mass in all; u, w and
    the pressure of linear theory at each particle."""
    dx, a, d = 0.02, 0.02, 0.3
    case = wave_case(spacing=dx, height=2 * a)
    scene = build_scene(case)
    still = build_scene(case_from_dict({**case.model_dump(mode="json"), "initial_wave": None}))
    assert scene.n_fluid == still.n_fluid  # cos kx averages to nothing over the period
    k = 2 * math.pi / 2.0
    omega = math.sqrt(9.81 * k * math.tanh(k * d))
    assert scene.initial_wave.omega == pytest.approx(omega)
    columns = np.round(scene.fluid_x / dx - 0.5).astype(int)
    count = np.bincount(columns)
    x_col = (np.arange(count.size) + 0.5) * dx
    assert np.max(np.abs(count * dx - (d + a * np.cos(k * x_col)))) <= dx
    m = build_model(case, scene)
    fluid = m.S[st.KIND] == st.FLUID
    S = m.S[:, fluid]
    x, z = S[st.X], S[st.Z]
    u_lin = a * omega * np.cosh(k * z) / math.sinh(k * d) * np.cos(k * x)
    w_lin = a * omega * np.sinh(k * z) / math.sinh(k * d) * np.sin(k * x)
    assert np.allclose(S[st.U], u_lin) and np.allclose(S[st.W], w_lin)
    p_lin = 1000 * 9.81 * (d - z + a * np.cos(k * x) * np.cosh(k * z) / math.cosh(k * d))
    assert np.allclose(S[st.P], np.maximum(p_lin, 0.0), atol=1.0)


def test_the_initial_wave_runs_towards_plus_x_at_its_celerity(tmp_path):
    """At dx 0.02 (15 spacings deep, a one spacing), over one period: the crest at x = 0
    arrives at L/4 a quarter period later, and the height holds within 15 %."""
    from csph_cli.analysis.standing import harmonic_fit

    xs = (0.01, 0.51)
    case = wave_case(tmp_path, spacing=0.02, end=1.4,
                     gauges=[{"name": f"e{i}", "kind": "surface", "x": x}
                             for i, x in enumerate(xs)])
    run = run_case(case, progress=False)
    assert run.summary["status"] == "ok"
    import xarray as xr

    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        t = ds["time"].values
        eta = np.column_stack([ds["e0"].values, ds["e1"].values])
    omega = build_scene(case).initial_wave.omega
    win = t <= 2 * math.pi / omega
    _, amp, phase = harmonic_fit(t[win], eta[win], omega)
    assert np.all(np.abs(amp / 0.02 - 1.0) < 0.15), amp
    lag = (phase[1] - phase[0]) % (2 * math.pi)  # eta = a cos(k x - omega t): L/4 lags pi/2
    assert lag == pytest.approx(math.pi / 2, abs=0.25)


@pytest.mark.parametrize("change, says", [
    ({"geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]]}}, "initial_wave"),
    ({"initial_wave": {"height": 0.3}}, "initial_wave.height"),
    ({"geometry": {"walls": [[[0.0, 0.0], [1.0, 0.05], [2.0, 0.0]]], "periodic": "x"}},
     "initial_wave"),
    ({"fluid": {"spacing": 0.04, "depth": 0.3, "settle": {"time": 1.0}}}, "fluid.settle"),
])
def test_an_initial_wave_that_cannot_be_is_one_clear_line(tmp_path, change, says):
    import yaml

    data = {"name": "w", "fluid": {"spacing": 0.04, "depth": 0.3},
            "geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]], "periodic": "x"},
            "initial_wave": {"height": 0.04}, "time": {"end": 0.1}, **change}
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(data))
    _one_line_error(runner.invoke(app, ["check", str(path)]), says)


@pytest.mark.slow
def test_progressive_streaming_reads_the_stokes_drift_between_its_two_means(tmp_path):
    """`csph validate progressive_streaming`'s flume at dx 2 / 64 m (10 spacings deep, 6 gauge
    rows; at dx 0.04 the 2 rows above the edge are too few to fit), the preset: the particles'
    mean drift less the gauges' Eulerian mean is the Stokes drift through the depth within
    25 % (1.02 at b8c38fa), and the near-bed means point the wave's way."""
    from csph_cli.workflows.validate import progressive as pg

    dx = 2.0 / 64
    run = run_case(case_from_dict(pg.case_data(dx, {}, tmp_path)), progress=False)
    assert run.summary["status"] == "ok"
    m = pg.measure(tmp_path, dx)
    assert m["judged"]
    assert m["stokes_drift_ratio"] == pytest.approx(1.0, abs=0.25)
    assert m["eulerian_edge"] > 0 and m["lagrangian_edge"] > m["eulerian_edge"]

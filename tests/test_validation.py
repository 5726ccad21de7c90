"""The validation's measuring code on exactly known waves, and one short run of each validation."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from csph_cli.analysis import standing as st
from csph_cli.analysis import standing_wall as sw
from csph_cli.analysis import theory
from csph_cli.workflows.validate import zhang2001 as zh
from csph_cli.workflows.validate.convergence import observed_order

WAVES_ON = 2.5  # s: the synthetic wall gauges are at rest before (the control: 0.3-1.9 s)


def synthetic_gauges(tmp_path, offset=-0.004, noise=0.0):
    """Gauge series of an exact standing wave, laid out as the validation's gauges: the surface
    row linear (eq. 19), the wall's run-up, pressures and load the second-order wave of the same
    amplitude (analysis.standing_wall), still water until WAVES_ON."""
    case, f = zh.validation_case(0.02, tmp_path)
    k = 2 * math.pi / f["L"]
    t = np.arange(0.0, 14.0 + 1e-9, zh.SAMPLE_EVERY)
    rng = np.random.default_rng(0)
    data = {}
    rho_g, d, H, T = zh.RHO_G, f["depth"], f["height"], f["period"]
    on = t >= WAVES_ON
    force, moment = (np.where(on, v, 0.0) for v in sw.wall_load(t, H, T, d, rho=rho_g / 9.81))
    for g in case.gauges.points:
        X = f["wall_x"] - g.x if g.x is not None else 0.0
        if g.kind == "runup":
            data[g.name] = xr.DataArray(np.where(on, sw.wall_surface(t, H, T, d), 0.0) + offset,
                                        dims="time")
        elif g.kind == "wall_pressure":
            p = rho_g * (d - g.z) + np.where(on, sw.wall_pressure([g.z], t, H, T, d,
                                                                  rho=rho_g / 9.81)[:, 0], 0.0)
            data[f"{g.name}_p"] = xr.DataArray(p, dims="time", attrs={"gauge_z": g.z})
        elif g.kind == "force":  # the water pushes the wall at the far end towards +x
            data[f"{g.name}_fx"] = xr.DataArray(rho_g * d * d / 2 + force, dims="time")
            data[f"{g.name}_m"] = xr.DataArray(-(rho_g * d ** 3 / 6 + moment), dims="time")
        elif g.kind == "surface":
            eta = theory.standing_wave_eta(X, t, f["height"], f["period"], f["depth"]) + offset
            data[g.name] = xr.DataArray(eta + noise * rng.standard_normal(t.size), dims="time",
                                        attrs={"gauge_x": g.x})
        elif g.kind == "velocity":
            u, w = theory.standing_wave_velocity(X, g.z, t, f["height"], f["period"],
                                                 f["depth"])
            for comp, v in (("u", u), ("w", w)):
                data[f"{g.name}_{comp}"] = xr.DataArray(v, dims="time",
                                                        attrs={"gauge_x": g.x, "gauge_z": g.z})
    assert k > 0
    return xr.Dataset(data, coords={"time": t}), f


def test_window_from_group_velocity():
    cg = theory.group_velocity(1.4, 0.65)
    # c_g = n L / T with L = 2.7588 m, kd = 1.4804, n = (1 + 2kd / sinh 2kd) / 2 = 0.6537
    assert cg == pytest.approx(0.6537 * 2.7588 / 1.4, abs=0.001)
    lo, hi = st.clean_window(5.4, 2.76, 1.4, 0.65, 2.8)
    assert lo == pytest.approx(2.8 + (5.4 + 2.76) / cg)
    assert hi == pytest.approx(1.4 + (3 * 5.4 - 2.76) / cg)
    assert hi - lo > 1.4


def test_harmonic_fit_recovers_amplitude_phase_mean():
    t = np.linspace(0, 7, 351)
    y = 0.3 + 0.05 * np.cos(2 * t - 0.7)
    mean, amp, phase = st.harmonic_fit(t, y, 2.0)
    assert (mean[0], amp[0], phase[0]) == pytest.approx((0.3, 0.05, 0.7), abs=1e-12)


def test_extrema_are_refined_between_samples():
    x = np.linspace(0, 3, 31)
    y = np.abs(np.cos(2 * math.pi / 2.76 * x))
    assert st.local_extrema(x, y, "min") == pytest.approx([0.69, 2.07], abs=0.01)
    assert st.nearest(st.local_extrema(x, y, "max"), 1.38) == pytest.approx(1.38, abs=0.02)


def test_exact_standing_wave_gives_zero_error(tmp_path):
    gauges, f = synthetic_gauges(tmp_path)
    r = zh.analyse(gauges, f)
    m = r["metrics"]
    assert r["window_clean"]
    assert m["surface_rms_crest"]["value"] < 1e-3 and m["surface_rms_trough"]["value"] < 1e-3
    L = f["L"]
    assert m["node1_position"]["value"] == pytest.approx(L / 4, abs=0.01)
    assert m["node2_position"]["value"] == pytest.approx(3 * L / 4, abs=0.01)
    assert m["antinode1_position"]["value"] == pytest.approx(L / 2, abs=0.03)
    assert m["wavelength_formed"]["value"] == pytest.approx(L, abs=0.02)
    assert m["wall_amplitude"]["value"] == pytest.approx(f["height"], rel=0.01)
    # eq. (19) is an incident wave of height H and its full reflection
    assert m["standing_amplitude_wall_fit"]["value"] == pytest.approx(f["height"], rel=1e-3)
    assert m["incident_height_at_wall"]["value"] == pytest.approx(f["height"], rel=1e-3)
    assert m["wall_reflection"]["value"] == pytest.approx(1.0, abs=1e-3)
    # linear theory of the same flume and window: not H (the window is not steady), and the
    # run is judged against it as well
    lin = m["standing_amplitude_wall_fit_linear_window"]["value"]
    assert 0.9 * f["height"] < lin < 1.1 * f["height"]
    vs = m["standing_amplitude_wall_fit_vs_linear_window"]
    assert vs["reference"] == lin
    assert vs["error_percent"] == pytest.approx(100 * (f["height"] / lin - 1), rel=1e-3)
    # the wall's run-up, pressures and load of that exact wave against linear theory
    wall = {k: v for k, v in m.items() if k.startswith(("runup", "wall_pressure", "wall_force",
                                                         "wall_moment"))
            and "_2nd" not in k and not k.endswith("_linear_window")}
    mean = wall.pop("wall_force_mean")  # the set-up of second order beside rho g d^2 / 2
    assert mean["value"] - mean["reference"] == pytest.approx(
        m["wall_force_mean_2nd"]["reference"], rel=1e-3)
    n_pressures = sum(k.startswith("wall_pressure_amplitude")
                      and not k.endswith(("_vs_runup", "_linear_window")) for k in m)
    assert n_pressures == 6  # every 0.1 m up the wall from 0.1 m, below the still level
    # run-up against both splits; each pressure against the fitted and the run-up's amplitude;
    # force and moment against the three; the mean force
    assert len(wall) == 2 + 2 * n_pressures + 6
    for key, v in wall.items():
        assert abs(v["error_percent"]) < 0.01, (key, v)
    # against linear theory of the same flume and window at the wall, gauge by gauge: the
    # window is not steady, so its amplitudes lie below the endless standing wave's (the
    # ramp's train not yet full there), a little more at depth
    window = {k: v for k, v in m.items() if k.endswith("_vs_linear_window")
              and k.startswith("wall_pressure")}
    assert len(window) == n_pressures
    for key, v in window.items():
        steady = v["value"]  # the exact wave's own amplitude
        assert 0.85 * steady < v["reference"] < steady, (key, v)
    # the same pressures at the wave number of the wave length formed: linear theory's here
    formed = {k: v for k, v in m.items() if k.endswith("_formed_k")}
    assert len(formed) == n_pressures
    length_error = m["wavelength_formed"]["error_percent"]
    for key, v in formed.items():
        assert abs(v["error_percent"]) < 0.01 + 2 * abs(length_error), (key, v, length_error)
    # against second order, each beyond its reading at rest: the run-up, force, moment and the
    # pressures wet through the trough (z 0.1 ... 0.5 m); the means of single gauges are a few
    # pascals, so they are held to an absolute tolerance
    second = {k: v for k, v in m.items() if k.endswith("_2nd")}
    assert len(second) == 4 * (3 + 5)
    for key, v in second.items():
        assert v["value"] == pytest.approx(v["reference"], rel=2e-3, abs=0.02), (key, v)
    assert m["wall_force_mean_2nd"]["reference"] > 0
    assert m["mean_level_offset"]["value"] == pytest.approx(-0.004, abs=1e-9)
    # the gauge at 0.40 m below still water sits at z = 0.25: linear theory 0.226 m/s
    lin = m["U_linear_theory_same_point"]["value"]
    assert lin == pytest.approx(0.226, abs=0.002)
    assert m["U_node_max"]["value"] == pytest.approx(lin, rel=0.01)
    assert m["U_node_max"]["error_percent"] == pytest.approx(100 * (lin - 0.37) / 0.37,
                                                             rel=0.02)


def test_noisy_wave_still_measured(tmp_path):
    gauges, f = synthetic_gauges(tmp_path, noise=0.005)
    m = zh.analyse(gauges, f)["metrics"]
    assert m["surface_rms_crest"]["value"] == pytest.approx(0.005 / 0.18, rel=0.5)
    assert m["node1_position"]["value"] == pytest.approx(f["L"] / 4, abs=0.05)


def test_observed_order_of_a_power_law():
    dx = [0.04, 0.03, 0.02]
    assert observed_order(dx, [5 * d ** 1.5 for d in dx]) == pytest.approx(1.5)


def test_zhang_validation_end_to_end_short(tmp_path):
    """A coarse, short run through the whole workflow: files and every metric written."""
    out = tmp_path / "zh"
    data = zh.run_one(0.065, out, end=3.0, echo=lambda *a: None)
    assert not data["window_clean"]
    saved = json.loads((out / "validation.json").read_text())
    for key in ("U_node_max", "surface_rms_crest", "node1_position", "wavelength_formed"):
        assert set(saved["metrics"][key]) >= {"value", "reference", "error_percent"}
    assert math.isfinite(saved["metrics"]["U_node_max"]["value"])
    for name in ["report.md", *saved["figures"]]:
        assert (out / name).exists()
    assert "Table 2" in (out / "report.md").read_text()


def test_still_tank_validation_end_to_end_short(tmp_path):
    from csph_cli.workflows.validate.still_tank import run_still_tank

    r = run_still_tank(tmp_path / "st", spacing=0.05, end=1.0, echo=lambda *a: None,
                       sph={"scheme": "paper"})
    m = r["metrics"]
    assert m["wall_penetration"]["value"] == 0
    assert m["velocity_noise"]["value"] < 0.2
    assert abs(m["bed_pressure_at_gauge_depth"]["error_percent"]) < 15
    assert (tmp_path / "st" / "report.md").exists()
    # the modern scheme (mDBC walls): fluid stays in, the bed's own pressure within 2.5 % of
    # rho g (d + dx/2) at its first row, and the mean level after the first second within
    # 0.1 dx of the start, taken over two periods of the tank's second mode (0.8 s) so that
    # the start's swing does not bias it by its phase; the swing itself (0.14 dx after 1 s at
    # dx 0.02, docs/verification/loads.md) is not asked here
    r = run_still_tank(tmp_path / "sm", spacing=0.05, end=2.6, echo=lambda *a: None,
                       sph={"scheme": "modern"})
    m = r["metrics"]
    assert m["wall_penetration"]["value"] == 0
    assert abs(m["bed_pressure_boundary"]["error_percent"]) < 2.5
    assert abs(m["surface_drift_after_1s_dx"]["value"]) < 0.1
    # with the dynamic boundary's walls: the bed's pressure within 5 %, and a surface that
    # holds still from the start
    r = run_still_tank(tmp_path / "sd", spacing=0.05, end=1.5, echo=lambda *a: None,
                       sph={"scheme": "modern", "boundary": "dynamic"})
    m = r["metrics"]
    assert m["wall_penetration"]["value"] == 0
    assert abs(m["bed_pressure_boundary"]["error_percent"]) < 5
    assert abs(m["surface_drift_after_1s_dx"]["value"]) < 0.1
    assert m["surface_oscillation_after_1s_dx"]["value"] < 0.1


def test_a_partial_standing_wave_splits_into_its_two_waves():
    """A row of gauges over one L: a 0.04 m wave towards the wall and 0.01 m back, recovered
    with the wall at x = 0 and a misfit of zero."""
    from csph_cli.analysis.wave_separation import split_row

    t, X = np.arange(0.0, 10.0, 0.01), np.arange(0.1, 2.7, 0.05)
    omega, k = 2 * math.pi / 1.4, 2.28
    eta = (0.04 * np.cos(omega * t[:, None] + k * X) + 0.01 * np.cos(omega * t[:, None] - k * X))
    a_i, a_r, misfit = split_row(t, eta, -X, omega, k, 2.0, 9.0)
    assert (abs(a_i), abs(a_r)) == pytest.approx((0.04, 0.01), abs=1e-9)
    assert abs(a_i + a_r) == pytest.approx(0.05, abs=1e-9) and misfit < 1e-9


def fake_run_folder(tmp_path, status="interrupted", t_end=12.0):
    """A zhang2001 validation's run/ folder holding the exact standing wave's gauges."""
    from csph_cli.case import resolved_yaml

    gauges, f = synthetic_gauges(tmp_path)
    case, _ = zh.validation_case(0.02, tmp_path)
    run = tmp_path / "run"
    run.mkdir(exist_ok=True)
    (run / "case.yaml").write_text(resolved_yaml(case))
    gauges.sel(time=slice(0, t_end)).to_netcdf(run / "gauges.nc")
    (run / "summary.json").write_text(json.dumps({
        "status": status, "t_end": t_end, "n_fluid": 1, "n_boundary": 1, "steps": 1,
        "wall_time_s": 1.0, "particle_steps_per_s": 1.0, "threads": 1}))
    return run, f


def test_a_run_stopped_after_its_window_is_measured_from_its_folder(tmp_path):
    """`csph validate zhang2001 --from RUN`: the same numbers as from the gauges themselves."""
    run, f = fake_run_folder(tmp_path)
    out = tmp_path / "measured"
    data = zh.measure_run(run, out, echo=lambda *a: None)
    assert data["window_clean"] and data["status"] == "interrupted"
    assert data["spacing"] == 0.02 and data["scheme"] == "paper"
    m = data["metrics"]
    assert m["standing_amplitude_wall_fit"]["value"] == pytest.approx(f["height"], rel=1e-3)
    assert m["surface_rms_crest"]["value"] < 1e-3
    assert "stopped there, after the window's end" in (out / "report.md").read_text()


def test_a_run_stopped_inside_its_window_is_refused(tmp_path):
    run, _ = fake_run_folder(tmp_path, t_end=10.0)
    with pytest.raises(ValueError, match="stopped after the clean window's end"):
        zh.measure_run(run, tmp_path / "measured", echo=lambda *a: None)

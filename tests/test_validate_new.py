"""The propagation and dam-break validations: their measuring code on exactly known signals and
particles, the experiments' data files, and one coarse, short run of each."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from csph_cli.analysis import theory
from csph_cli.workflows.validate import dambreak as db
from csph_cli.workflows.validate import propagation as pr

pytestmark = pytest.mark.slow  # whole scenes, seconds each: not in make test-fast


def decaying_wave(alpha=0.08, k_factor=0.95, H0=0.08, theta=0.4, noise=0.0):
    """Gauge series of a progressive wave H0/2 e^(-alpha x) cos(omega t - k x + theta)."""
    omega = 2 * math.pi / pr.PERIOD
    k = k_factor * theory.wavenumber(pr.PERIOD, pr.DEPTH)
    t = np.arange(0.0, pr.end_time() + 1e-9, pr.SAMPLE_EVERY)
    rng = np.random.default_rng(1)
    data = {pr.gauge_name(x): xr.DataArray(
        0.5 * H0 * np.exp(-alpha * x) * np.cos(omega * t - k * x + theta)
        + noise * rng.standard_normal(t.size), dims="time", attrs={"gauge_x": float(x)})
        for x in pr.GAUGE_X}
    return xr.Dataset(data, coords={"time": t}), k, omega


def test_gauge_window_whole_periods_between_arrival_and_reflection():
    cg = theory.group_velocity(pr.PERIOD, pr.DEPTH)
    lo, hi, n = pr.gauge_window(7.0)
    assert lo == pytest.approx(pr.RAMP + 7.0 / cg)
    assert n == 3 and hi == pytest.approx(lo + 3 * pr.PERIOD)
    assert hi <= (2 * pr.FLUME - 7.0) / cg < hi + pr.PERIOD
    assert pr.gauge_window(7.0, t_end=lo + 0.5)[2] == 0  # cut by the run's end: nothing
    assert pr.end_time() == pytest.approx(hi + 2 * pr.SAMPLE_EVERY, abs=0.01)


def test_decay_and_phase_speed_of_a_known_wave_are_recovered():
    alpha, H0 = 0.08, 0.08
    gauges, k, omega = decaying_wave(alpha=alpha, H0=H0)
    r = pr.measure(gauges)
    assert r["decay"]["slope"] == pytest.approx(-alpha, rel=1e-6)
    assert r["decay"]["loss_percent_per_m"] == pytest.approx(100 * (1 - math.exp(-alpha)))
    assert r["decay"]["H0"] == pytest.approx(H0, rel=1e-6)
    assert r["phase"]["c"] == pytest.approx(omega / k, rel=1e-6)
    m = pr.metrics_of(r)
    assert m["H_at_1m"]["value"] == pytest.approx(H0 * math.exp(-alpha), rel=1e-6)
    c_lin = theory.wavelength(pr.PERIOD, pr.DEPTH) / pr.PERIOD
    assert m["phase_speed"]["error_percent"] == pytest.approx(100 * (1 / 0.95 - 1), rel=1e-4)
    assert m["phase_speed"]["reference"] == pytest.approx(c_lin)
    assert m["height_loss_per_metre"]["error"] == pytest.approx(100 * (1 - math.exp(-alpha)))
    # every gauge of the fit range has at least one whole period
    assert all(g["periods"] >= 1 for g in r["gauges"] if g["x"] <= 7.0)


def test_decay_fit_tolerates_noise_and_no_decay():
    gauges, _, _ = decaying_wave(alpha=0.0, noise=0.003)
    r = pr.measure(gauges)
    assert abs(r["decay"]["loss_percent_per_m"]) < 0.5
    assert r["decay"]["H0"] == pytest.approx(0.08, rel=0.02)


def test_front_position_follows_the_bed_and_skips_drops():
    dx = 0.02
    bx, bz = np.meshgrid(np.arange(dx, 1.0, dx), np.arange(dx, 0.4, dx))
    tongue = np.arange(1.0, 2.0 + 1e-9, dx)  # a thin layer running ahead on the bed
    x = np.concatenate([bx.ravel(), tongue, [2.5, 2.9]])
    z = np.concatenate([bz.ravel(), np.full(tongue.size, dx), [dx, 0.5]])  # a drop, a splash
    assert db.front_position(x, z, dx) == pytest.approx(2.0 + 0.5 * dx)
    assert db.front_position(bx.ravel(), bz.ravel(), dx) == pytest.approx(bx.max() + 0.5 * dx)
    assert math.isnan(db.front_position(np.array([1.0]), np.array([0.5]), dx))


def test_front_error_against_data_on_a_known_front():
    a, g, wall = 0.6, 9.81, 3.22
    T_ref = np.array([1.0, 2.0, 3.0, 4.8, 5.5])
    ref = {"T": T_ref, "Z": 0.5 + T_ref}
    t = np.linspace(0, 1.0, 101)
    T = t * math.sqrt(2 * g / a)
    front = a * (0.5 + T + 0.1)  # Z_sim = Z_exp + 0.1 along the line Z = 0.5 + T
    f = db.front_error(t, front, a, g, wall, 0.01, ref)
    assert f["rms"] == pytest.approx(0.1)
    # T = 4.8: the run's front has reached the far wall (Z 5.37); T = 5.5: the data's too
    assert f["n"] == 3 and f["T_max"] == 3.0


def test_first_peak_and_rms_on_a_known_series():
    t = np.linspace(2.0, 4.0, 2001)
    p = np.where(t < 2.5, np.nan, 0.0) + np.where((t > 2.6) & (t < 2.7), 1.5, 0.4)
    peak = db.first_peak(t, np.nan_to_num(p, nan=0.0))
    assert peak["arrival"] == pytest.approx(2.5, abs=0.002)
    assert peak["peak"] == 1.5 and 2.6 < peak["peak_time"] < 2.7
    ref_t, ref_p = np.array([2.2, 2.55, 3.0, 3.5, 5.0]), np.array([0.0, 0.4, 0.5, 0.4, 9.9])
    err = db.rms_error(t, p, ref_t, ref_p)  # the dry part reads 0; 5.0 was never reached
    assert err["rms"] == pytest.approx(math.sqrt(0.01 / 4))
    assert err["to"] == 3.5 and err["coverage"] == pytest.approx((3.5 - 2.2) / 2.8)


def test_moving_average_keeps_a_level_and_removes_alternating_noise():
    t = np.arange(0.0, 2.0, 0.005)
    p = 0.5 + 0.3 * (-1.0) ** np.arange(t.size)
    assert np.allclose(db.moving_average(t, np.full(t.size, 0.5)), 0.5)
    assert np.allclose(db.moving_average(t, p)[30:-30], 0.5, atol=0.3 / 19)


def test_reference_data_files_load_with_the_expected_shape_and_range():
    mm = db.load_reference("martin_moyce_1952.csv")
    assert set(mm) == {"a_inch", "T", "Z"} and mm["T"].size == 25
    for inch in (1.125, 2.25):
        sel = mm["a_inch"] == inch
        assert np.all(np.diff(mm["T"][sel]) > 0) and np.all(np.diff(mm["Z"][sel]) > 0)
    assert 1.0 < mm["Z"].min() and mm["Z"].max() < 14.0
    bu = db.load_reference(db.BUCHNER.data)
    assert bu["t_star"].size == 98 and 2.0 < bu["t_star"][0] < bu["t_star"][-1] < 7.5
    assert -0.05 < bu["p_star"].min() and bu["p_star"].max() < 1.0
    lo = db.load_reference(db.LOBOVSKY.data)
    assert lo["t_star"].size == 184 and np.all(np.diff(lo["t_star"]) > 0)
    exp = db.first_peak(lo["t_star"], lo["p_star"])
    assert exp["peak"] == pytest.approx(3.0441) and exp["peak_time"] == pytest.approx(2.45462)
    exp = db.first_peak(bu["t_star"], bu["p_star"])
    assert exp["peak"] == pytest.approx(0.68698) and exp["arrival"] == pytest.approx(2.49148)


def test_lobovsky_peak_spread_in_their_scaling():
    peaks = db.load_peaks(db.LOBOVSKY.peaks)
    assert list(peaks) == ["S1", "S2", "S3", "S4"]
    assert peaks["S1"]["z"] == pytest.approx(0.003) and peaks["S4"]["z"] == pytest.approx(0.08)
    # 91.44 mbar over rho g H = 997 * 9.81 * 0.3 Pa = 29.34 mbar
    assert peaks["S1"]["median"] == pytest.approx(3.116, abs=1e-3)
    for st in peaks.values():
        assert st["lo"] < st["median"] < st["hi"]
    assert db.sensor_face(db.LOBOVSKY, 0.0025) == pytest.approx(0.0042)
    assert db.sensor_face(db.LOBOVSKY, 0.005) == pytest.approx(0.005)
    assert db.sensor_face(db.BUCHNER, 0.01) == pytest.approx(0.01)


def test_propagation_end_to_end_coarse_and_short(tmp_path):
    out = tmp_path / "prop"
    data = pr.run_propagation(out, spacing=0.08, end=7.0, echo=lambda *a: None)
    saved = json.loads((out / "validation.json").read_text())
    for key in ("H_at_1m", "height_loss_per_metre", "phase_speed"):
        assert set(saved["metrics"][key]) >= {"value", "reference", "error", "error_percent"}
    assert math.isfinite(data["metrics"]["H_at_1m"]["value"])
    assert data["run"]["status"] == "ok"
    # the numbers, not only their keys: at dx 0.08 (H = 1.1 dx) the wave at 1 m is within 15 %
    # of the target (measured +5.0 %), its phase speed within 5 % of linear theory (-2.6 %)
    m = data["metrics"]
    assert abs(m["H_at_1m_over_target"]["value"] - 1.0) < 0.15
    assert abs(m["phase_speed"]["error_percent"]) < 5.0
    for name in ["report.md", *saved["figures"]]:
        assert (out / name).exists()
    assert "Windows" in (out / "report.md").read_text()
    # the report written again from the finished run takes the height its case.yaml says
    assert pr.run_height(out / "run") == pr.HEIGHT
    case_yaml = out / "run" / "case.yaml"
    case_yaml.write_text(case_yaml.read_text().replace("height: 0.09", "height: 0.045"))
    summary = json.loads((out / "run" / "summary.json").read_text())
    again = pr.write_report(out, summary, pr.validation_case(0.08, out).sph, echo=lambda *a: None)
    assert again["target_height_m"] == 0.045
    assert again["metrics"]["H_at_1m"]["reference"] == pytest.approx(0.045)


def test_dambreak_end_to_end_coarse_and_short(tmp_path):
    out = tmp_path / "db"
    data = db.run_dambreak(out, spacing=0.08, end=0.5, echo=lambda *a: None)
    saved = json.loads((out / "validation.json").read_text())
    assert set(saved["runs"]) == {"martin_moyce", "buchner", "lobovsky"}
    for key in ("front_rms", "buchner_P1_peak", "lobovsky_S1_rms", "buchner_P1_point_peak",
                "lobovsky_S1_peak_vs_spread", "lobovsky_S4_peak_vs_spread",
                "buchner_far_wall_force_peak"):
        assert set(saved["metrics"][key]) >= {"value", "reference", "error", "error_percent"}
    # the sensors' face is the spacing where the transducer's is narrower
    assert "face 40.0 mm" in saved["metrics"]["lobovsky_S1_peak_vs_spread"]["note"]
    assert math.isfinite(data["metrics"]["front_rms"]["value"])
    assert saved["metrics"]["buchner_P1_peak"]["reference"] == pytest.approx(0.68698)
    # the numbers: over its first 0.5 s the coarse surge front follows Martin & Moyce within
    # 0.1 of the column's width (RMS, measured 0.054), and the water reaches Lobovsky's
    # sensor 1 within 10 % of the experiment's time (+2.7 %)
    m = data["metrics"]
    assert m["front_rms"]["value"] < 0.1
    assert abs(m["lobovsky_S1_point_arrival_time"]["error_percent"]) < 10.0
    for name in ["report.md", *saved["figures"]]:
        assert (out / name).exists()


def test_scheme_override_reaches_every_validation_case(tmp_path):
    from csph_cli.workflows.validate import zhang2001 as zh

    sph = {"scheme": "modern"}
    assert pr.validation_case(0.08, tmp_path, sph=sph).sph.scheme == "modern"
    assert db.case_of(db.BUCHNER, 0.08, tmp_path, None, sph).sph.scheme == "modern"
    assert zh.validation_case(0.065, tmp_path, sph=sph)[0].sph.scheme == "modern"
    assert zh.with_sph({"sph": {"alpha": 0.02}}, sph)["sph"] == {"alpha": 0.02, **sph}
    # no override: the library's default scheme (`csph validate` itself passes --scheme paper
    # unless told otherwise)
    assert pr.validation_case(0.08, tmp_path).sph.scheme == "modern"


def test_validate_rejects_an_unknown_scheme_in_one_line():
    from typer.testing import CliRunner

    from csph_cli.cli import app

    result = CliRunner().invoke(app, ["validate", "dambreak", "--scheme", "bogus"])
    assert result.exit_code == 2 and "--scheme" in result.output
    assert "Traceback" not in result.output


def test_ablation_rows_and_a_stopped_row_print_dashes():
    from csph_cli.workflows.validate.ablation import ROWS, row_of
    from csph_cli.workflows.validate.propagation import validation_case

    assert list(ROWS)[0] == "paper" and ROWS["modern"][1] == {"scheme": "modern"}
    # a case without sph.scheme is modern: every other row builds on the paper's scheme by name
    resolved = {n: validation_case(None, Path("x"), sph=s).sph for n, (_, s) in ROWS.items()}
    assert resolved["paper"].is_paper and resolved["paper"].kernel == "cubic"
    assert resolved["wendland"].kernel == "wendland" and resolved["wendland"].xsph == 0.5
    assert resolved["dynamic"].boundary == "dynamic" and resolved["dynamic"].shepard_every == 30
    assert resolved["modern"].scheme == "modern"
    nan = float("nan")
    data = {"metrics": {"H_at_1m_over_target": {"value": nan},
                        "height_loss_per_metre": {"value": nan},
                        "phase_speed": {"error_percent": None}},
            "run": {"status": "density far from rho0", "n_fluid": 10, "n_boundary": 2,
                    "steps": 5, "wall_time_s": 1.0}}
    row = row_of("pec", data)
    assert row[2:5] == ["-", "-", "-"] and row[6] == 12


def test_ablation_resumes_only_a_finished_row_of_the_same_resolved_scheme(tmp_path):
    import yaml

    from csph_cli.scene import build_scene
    from csph_cli.workflows.validate.ablation import ROWS, measured
    from csph_cli.workflows.validate.propagation import validation_case

    sph = ROWS["dynamic"][1]
    (tmp_path / "run").mkdir()
    case = validation_case(None, tmp_path, sph=sph)
    stored = case.model_dump(mode="json")
    del stored["sph"]["lj"]["D"]  # a key added since the row ran: read as its default
    (tmp_path / "run" / "case.yaml").write_text(yaml.safe_dump(stored))
    scene = build_scene(case)
    data = {"run": {"status": "ok", "n_fluid": int(scene.fluid_x.size),
                    "n_boundary": scene.n_boundary}, "metrics": {}}
    (tmp_path / "validation.json").write_text(json.dumps(data))
    assert measured(tmp_path, None, sph) == data
    data["run"]["n_boundary"] -= 2  # laid by an earlier layout code
    (tmp_path / "validation.json").write_text(json.dumps(data))
    assert measured(tmp_path, None, sph) is None
    data["run"]["n_boundary"] += 2
    assert measured(tmp_path, None, ROWS["symplectic"][1]) is None  # another scheme
    assert measured(tmp_path, 0.02, sph) is None  # another spacing
    data["run"]["status"] = "interrupted"
    (tmp_path / "validation.json").write_text(json.dumps(data))
    assert measured(tmp_path, None, sph) is None
    # a modern row with the Shepard filter stored before `shepard_form` existed ran eq. (18),
    # not today's hydrostatic form: run again
    shepard = ROWS["modern_shepard"][1]
    case = validation_case(None, tmp_path, sph=shepard)
    scene = build_scene(case)
    data["run"] = {"status": "ok", "n_fluid": int(scene.fluid_x.size),
                   "n_boundary": scene.n_boundary}
    (tmp_path / "validation.json").write_text(json.dumps(data))
    stored = case.model_dump(mode="json")
    del stored["sph"]["shepard_form"]
    (tmp_path / "run" / "case.yaml").write_text(yaml.safe_dump(stored))
    assert measured(tmp_path, None, shepard) is None
    stored["sph"]["shepard_form"] = "hydrostatic"
    (tmp_path / "run" / "case.yaml").write_text(yaml.safe_dump(stored))
    assert measured(tmp_path, None, shepard) == data


def test_ablation_report_keeps_the_rows_measured_before(tmp_path):
    """`--rows` picks what runs; the report lists every row measured in the folder."""
    import yaml

    from csph_cli.scene import build_scene
    from csph_cli.workflows.validate.ablation import ROWS, run_ablation
    from csph_cli.workflows.validate.propagation import validation_case

    metrics = {"H_at_1m_over_target": {"value": 0.9}, "height_loss_per_metre": {"value": 1.0},
               "phase_speed": {"error_percent": 0.1}}
    for name in ("dynamic", "symplectic"):
        folder = tmp_path / name
        (folder / "run").mkdir(parents=True)
        case = validation_case(None, folder, sph=ROWS[name][1])
        (folder / "run" / "case.yaml").write_text(yaml.safe_dump(case.model_dump(mode="json")))
        scene = build_scene(case)
        (folder / "validation.json").write_text(json.dumps({"metrics": metrics, "run": {
            "status": "ok", "n_fluid": int(scene.fluid_x.size), "n_boundary": scene.n_boundary,
            "steps": 1, "wall_time_s": 1.0}}))
    table = run_ablation(tmp_path, rows=["symplectic"], echo=lambda *_: None)
    assert [r[0] for r in table] == ["dynamic", "symplectic"]
    assert "| dynamic |" in (tmp_path / "ablation.md").read_text()


def test_linear_window_reference_is_the_ramped_flaps_transient():
    """Linear theory measured in the validation's own windows: near the target at 1 m, not
    flat over 1-7 m (the ramp's overshoot and the wall's forerunner), and a solver that
    matched it would lose nothing against it while an e^(-alpha x) decay shows as alpha."""
    linear = pr.linear_window(pr.end_time())
    h1 = next(r["H"] for r in linear["gauges"] if r["x"] == 1.0)
    assert h1 == pytest.approx(pr.HEIGHT, rel=0.01)
    assert abs(linear["decay"]["loss_percent_per_m"]) > 0.1
    same = pr.vs_linear_window(linear, linear)
    assert same["decay"]["slope"] == pytest.approx(0.0, abs=1e-12)
    alpha = 0.01
    decayed = {"gauges": [dict(r, H=r["H"] * math.exp(-alpha * r["x"]))
                          for r in linear["gauges"]]}
    rel = pr.vs_linear_window(decayed, linear)
    assert rel["decay"]["slope"] == pytest.approx(-alpha, rel=1e-9)
    m = pr.metrics_of(decayed | {"decay": linear["decay"], "phase": linear["phase"]}, linear)
    assert m["height_loss_per_metre_vs_linear_window"]["value"] == pytest.approx(
        100 * (1 - math.exp(-alpha)))
    assert m["H_at_1m_over_linear_window"]["value"] == pytest.approx(math.exp(-alpha))

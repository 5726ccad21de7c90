"""Active absorption at the paddle and the passive damping zone, on small real flumes."""

import math

import numpy as np
import pytest
import xarray as xr

from csph_cli.analysis.theory import wavenumber
from csph_cli.analysis.wave_separation import (
    by_period,
    damping_rate,
    paddle_re_reflection,
    separate,
    window_starts,
)
from csph_cli.case import CaseError, case_from_dict
from csph_cli.model import paddle_state as ps
from csph_cli.model import params as pm
from csph_cli.model.damping import damp_velocity
from csph_cli.model.state import FLUID, KIND, U, W, X, new_state
from csph_cli.run.runner import run_case

pytestmark = pytest.mark.slow  # whole scenes, seconds each: not in make test-fast

PERIOD, DEPTH = 1.2, 0.2
# a row over one wave length (1.5 m): its RMS is the flume's wave energy, whatever the nodes'
# places, which the walls' rows move by fractions of a spacing
GAUGES = [round(0.3 + 0.1 * i, 2) for i in range(16)]


def mini_flume(absorption: str, kind: str = "flap", end: float = 24.0) -> dict:
    """1.3 wave lengths of flume closed by a vertical wall: every wave comes back to the paddle."""
    return {
        "name": f"mini_{kind}_{absorption}", "fluid": {"spacing": 0.04, "depth": DEPTH},
        "geometry": {"walls": [[[-0.1, 0.0], [2.0, 0.0], [2.0, 0.4]]],
                     "wavemaker": {"type": kind, "x": 0.0, "top_z": 0.4, "period": PERIOD,
                                   "height": 0.03, "ramp": 2 * PERIOD,
                                   "absorption": absorption}},
        # h 1.7 dx, the preset's until 2026-12-18, for which these thresholds were measured:
        # the rigid paddle's beat over periods 6-20 depends on how the re-reflections' phases
        # fall in this short flume, which the kernel's width moves (at 2.0 dx its swing is
        # 5.6 % against 14 %, while the absorbing run's scatter is 4.1 % against 3.7 %)
        # mDBC walls: there the rigid paddle's beat stands clear of the particle noise over
        # the row (12.0 % against the absorber's 2.4 %); beside the preset's dynamic walls,
        # on the layout where the water is as deep as asked, it beats 7 %
        "sph": {"scheme": "modern", "h_factor": 1.7, "boundary": "mdbc"}, "time": {"end": end},
        "output": {"frames_every": 0},
        "gauges": {"every": 0.02, "points": [{"name": f"e{i}", "kind": "surface", "x": x}
                                             for i, x in enumerate(GAUGES)]},
    }


def period_rms(out) -> np.ndarray:
    """RMS surface elevation over the gauges, period by period."""
    with xr.open_dataset(out / "gauges.nc") as ds:
        t = ds.time.values
        eta = np.column_stack([ds[f"e{i}"].values for i in range(len(GAUGES))])
    rms = []
    for start in np.arange(0.0, t[-1] - PERIOD + 1e-9, PERIOD):
        win = eta[(t >= start) & (t < start + PERIOD)]
        rms.append(np.sqrt(np.nanmean((win - np.nanmean(win, axis=0)) ** 2)))
    return np.asarray(rms)


def spread(values) -> float:
    """Period-to-period scatter of the wave's energy: std / mean (a beat swings it, noise
    alone leaves a few per cent at this coarse spacing, where H is 0.75 dx)."""
    return float(np.std(values) / np.mean(values))


@pytest.fixture(scope="module")
def flume_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("absorb")
    return {a: run_case(case_from_dict(mini_flume(a), source="test"), root / a, progress=False)
            for a in ("active", "none")}


def test_with_absorption_the_standing_wave_settles_without_it_it_beats(flume_runs):
    """Over periods 6-20 (after the first return of the wave) the absorbing flume's wave
    energy scatters by a few per cent from period to period; the rigid paddle's
    re-reflections make it beat (measured over the row: 2.4 % against 12.0 %)."""
    settled = spread(period_rms(flume_runs["active"].out_dir)[6:])
    beating = spread(period_rms(flume_runs["none"].out_dir)[6:])
    assert settled < 0.05
    assert beating > 0.10
    assert beating > 3 * settled


def test_the_absorbing_paddle_does_not_drift(flume_runs):
    """The correction's mean over the last periods stays a small fraction of the stroke.
    Measured: 0.14 mm of its 69.7 mm stroke (de3bb10), the level read in front of the paddle
    at rest rising 0.8 mm over 12 s as the water settles, which the two slow-mean stages take
    out."""
    info = flume_runs["active"].summary["absorption"]
    assert abs(info["correction_mean_last_10_periods"]) < 0.1 * info["stroke"]


def test_the_absorbing_paddle_records_its_correction(flume_runs):
    """paddle.csv records the correction, which absorbed something; a rigid run writes none."""
    result = flume_runs["active"]
    info = result.summary["absorption"]
    assert info["correction_max"] > 0.05 * info["stroke"]  # it did absorb something
    track = np.loadtxt(result.out_dir / "paddle.csv", delimiter=",", skiprows=1)
    assert track.shape[1] == 3 and track[-1, 0] == pytest.approx(24.0, abs=0.05)
    assert "absorption" not in flume_runs["none"].summary
    assert not (flume_runs["none"].out_dir / "paddle.csv").exists()


def test_a_piston_absorbs_too(tmp_path):
    run = run_case(case_from_dict(mini_flume("active", "piston"), source="test"), tmp_path,
                   progress=False)
    assert run.summary["status"] == "ok"
    assert spread(period_rms(tmp_path)[6:]) < 0.05
    info = run.summary["absorption"]
    assert abs(info["correction_mean_last_10_periods"]) < 0.1 * info["stroke"]


def test_absorption_off_reads_yaml_false():
    data = mini_flume("none")
    data["geometry"]["wavemaker"]["absorption"] = False
    assert case_from_dict(data, source="t").geometry.wavemaker.absorption == "none"
    data["geometry"]["wavemaker"]["absorption"] = "passive"
    with pytest.raises(CaseError, match="absorption"):
        case_from_dict(data, source="t")


def test_separation_recovers_incident_and_reflected_waves():
    """A synthetic partial standing wave: A_I, A_R back to round-off, and the re-reflection
    ratio of a known paddle reflection."""
    omega, k = 2 * math.pi / PERIOD, wavenumber(PERIOD, DEPTH)
    t = np.arange(0, 6 * PERIOD, 0.01)
    x = np.linspace(0.2, 1.2, 8)
    a_i, a_r = 0.02 * np.exp(0.3j), 0.008 * np.exp(-1.1j)
    field = np.real((a_i * np.exp(-1j * k * x)[None] + a_r * np.exp(1j * k * x)[None])
                    * np.exp(1j * omega * t)[:, None])
    got_i, got_r = separate(t, field, x, omega, k, 0.0, t[-1])
    assert got_i == pytest.approx(a_i, abs=1e-9) and got_r == pytest.approx(a_r, abs=1e-9)
    alone = 0.018 * np.exp(0.3j)  # the same paddle in a flume that reflects nothing
    assert paddle_re_reflection([a_i], [a_r], [alone])[0] == pytest.approx(0.002 / 0.008)
    rows = by_period(t, field, x, PERIOD, k, 0.0)
    assert len(rows["start"]) == 5
    np.testing.assert_allclose(np.abs(rows["reflected"]), 0.008, rtol=1e-6)
    assert len(by_period(t, field, x, PERIOD, k, 0.0, periods=3)["start"]) == 3
    # a decaying pair (2 % of amplitude per m) is found, and split at x = 0 with it
    decay = 0.02
    damped = np.real((a_i * np.exp(-(1j * k + decay) * x)[None]
                      + a_r * np.exp((1j * k + decay) * x)[None]) * np.exp(1j * omega * t)[:, None])
    starts = window_starts(t, PERIOD, 0.0, 2)
    assert damping_rate(t, damped, x, PERIOD, k, starts, 2) == pytest.approx(decay, abs=1e-3)
    got_i, got_r = separate(t, damped, x, omega, k, 0.0, t[-1], damping=decay)
    assert got_i == pytest.approx(a_i, abs=1e-9) and got_r == pytest.approx(a_r, abs=1e-9)


def test_the_damping_zone_ramps_from_nothing_to_its_rate():
    S = new_state(4)
    S[KIND] = FLUID
    S[X] = [0.5, 1.0, 1.5, 2.5]  # before, at the start, half-way, beyond the end
    S[U], S[W] = 1.0, -1.0
    prm = pm.pack(damp_a=1.0, damp_b=2.0, damp_rate=10.0)
    damp_velocity(S, 4, prm, 0.01)
    expected = np.exp(-10.0 * np.array([0.0, 0.0, 0.25, 1.0]) * 0.01)
    np.testing.assert_allclose(S[U], expected, rtol=1e-14)
    np.testing.assert_allclose(S[W], -expected, rtol=1e-14)


def test_a_damping_zone_without_length_is_refused():
    data = mini_flume("none")
    data["geometry"]["damping_zone"] = {"x": [1.5, 1.5]}
    with pytest.raises(CaseError, match="damping_zone"):
        case_from_dict(data, source="t")


def test_the_streaming_fit_recovers_longuet_higgins():
    """`csph validate streaming`'s fit: on the theory's own bed streaming (plus an offset) the
    amplitude comes back exactly and the cells' spacing at L/4."""
    from csph_cli.analysis.theory import standing_wave_bed_streaming
    from csph_cli.workflows.validate import streaming as vs

    k = wavenumber(vs.PERIOD, vs.DEPTH)
    xw = np.linspace(0.02, 2 * np.pi / k, 60)
    u = standing_wave_bed_streaming(xw, 0.05, vs.PERIOD, vs.DEPTH) + 0.001
    a, b, c = vs.fit_row(xw, u, 2 * k)
    expected = -0.375 * 0.05 ** 2 * (2 * np.pi / vs.PERIOD) * k / np.sinh(k * vs.DEPTH) ** 2
    assert a == pytest.approx(expected, rel=1e-9) and abs(b) < 1e-12
    assert c == pytest.approx(0.001, rel=1e-9)
    assert np.pi / vs.best_wavenumber(xw, u, k) == pytest.approx(0.25 * 2 * np.pi / k, rel=0.01)


def test_a_damping_zone_reflects_little(tmp_path):
    """The mini flume opened into a damping zone one wave length long (1.5 m, rate 10/s) instead
    of the wall: over periods 6-12 the reflected wave at the gauges is a few per cent of the
    incident one (measured 0.029-0.050, mean 0.038, here; 0.024 in `csph validate absorption`'s
    longer zone and finer flume), where the wall gives 0.64-0.99 in the same windows."""
    data = mini_flume("none")
    data["geometry"]["walls"] = [[[-0.1, 0.0], [3.5, 0.0], [3.5, 0.4]]]
    data["geometry"]["damping_zone"] = {"x": [2.0, 3.5]}
    run_case(case_from_dict(data, source="test"), tmp_path, progress=False)
    with xr.open_dataset(tmp_path / "gauges.nc") as ds:
        t = ds.time.values
        eta = np.column_stack([ds[f"e{i}"].values for i in range(len(GAUGES))])
    rows = by_period(t, eta, np.array(GAUGES), PERIOD, wavenumber(PERIOD, DEPTH), 6 * PERIOD)
    kr = np.abs(rows["reflected"]) / np.abs(rows["incident"])
    assert kr.mean() < 0.08, kr


def _synthetic_run(folder, a_inc, a_ref, periods, decay=0.0):
    """gauges.nc of the absorption flume's gauge row: per whole period n, an incident wave of
    complex amplitude a_inc[n] and a reflected one a_ref[n] at x = 0, each losing amplitude
    as e^(-decay distance) in the sense it travels (linear, exact per window)."""
    import json

    from csph_cli.workflows.validate import absorption as ab

    folder.mkdir(parents=True)
    omega = 2 * np.pi / ab.PERIOD
    k = wavenumber(ab.PERIOD, ab.DEPTH)
    t = np.arange(0.0, periods * ab.PERIOD + 1e-9, 0.04)
    n = np.minimum((t / ab.PERIOD).astype(int), periods - 1)
    data = {}
    for i, x in enumerate(ab.GAUGE_X):
        eta = np.real(a_inc[n] * np.exp(1j * (k * x - omega * t) - decay * x)
                      + a_ref[n] * np.exp(1j * (-k * x - omega * t) + decay * x))
        data[f"e{i:02d}"] = ("time", eta)
    xr.Dataset(data, coords={"time": t}).to_netcdf(folder / "gauges.nc")
    (folder / "summary.json").write_text(json.dumps({"t_end": float(t[-1]), "absorption": {}}))


def test_absorption_measure_recovers_the_paddle_reflection_and_its_floor(tmp_path):
    """Synthetic runs in a flume that loses 3 % of a wave's amplitude per metre: a paddle that
    sends back 5 % of what reaches it is measured as 0.05 at the paddle, a rigid one that
    sends back 85 % as 0.85, the flume's decay is found, and the zone run's 2 % scatter (from
    period to period, averaged over a three-period window) sets a floor below 0.025."""
    from csph_cli.workflows.validate import absorption as ab

    rng = np.random.default_rng(3)
    a0, periods, decay = 0.018, 40, 0.03
    phases = np.exp(1j * rng.uniform(0, 2 * np.pi, periods))
    zone_inc = a0 * (1 + 0.02 * phases)
    a_ref = 0.8 * a0 * np.exp(1j * 0.7) * np.ones(periods)
    _synthetic_run(tmp_path / "zone", zone_inc, 0.02 * a0 * np.ones(periods), periods, decay)
    _synthetic_run(tmp_path / "wall", a0 + 0.05 * a_ref, a_ref, periods, decay)
    _synthetic_run(tmp_path / "rigid", a0 + 0.85 * a_ref, a_ref, periods, decay)
    m = ab.measure({k: tmp_path / k for k in ("zone", "wall", "rigid")})
    assert m["flume_decay_per_m"] == pytest.approx(decay, abs=1.5e-3)
    assert m["rigid_at_paddle"] == pytest.approx(0.85, rel=0.02)
    assert m["paddle_reflection"] == pytest.approx(0.05, rel=0.15)  # a0 from the zone's mean
    assert 0.002 < m["floor"] < 0.02 / 0.8
    assert m["zone_reflection"] == pytest.approx(0.02, rel=0.1)


def test_a_three_period_window_keeps_a_slow_mode_out_of_the_split():
    """A long-wave mode at 0.64 omega (the 6 m flume's 3.76 s mode) with a quarter of the
    wave's amplitude: a one-period harmonic fit takes it partly for the wave, a three-period
    one hardly (the reason the absorption validation uses three)."""
    omega, k = 2 * math.pi / PERIOD, wavenumber(PERIOD, DEPTH)
    t = np.arange(0, 12 * PERIOD, 0.02)
    x = np.linspace(0.5, 5.5, 21)
    a_i, a_r = 0.02, 0.006 * np.exp(1.0j)
    wave = np.real((a_i * np.exp(-1j * k * x)[None] + a_r * np.exp(1j * k * x)[None])
                   * np.exp(1j * omega * t)[:, None])
    k_slow = wavenumber(PERIOD / 0.64, DEPTH)
    slow = 0.005 * np.cos(k_slow * (x[None] - 6.0)) * np.cos(0.64 * omega * t + 0.4)[:, None]
    errors = {}
    for n in (1, 3):
        rows = by_period(t, wave + slow, x, PERIOD, k, 0.0, periods=n)
        errors[n] = np.median(np.abs(rows["reflected"] - a_r)) / abs(a_r)
    assert errors[3] < 0.5 * errors[1], errors


def test_absorption_flumes_take_sph_keys_over_the_modern_preset():
    """`csph validate absorption --set sph.viscosity=artificial`: the three flumes get it."""
    from csph_cli.workflows.validate import absorption as ab

    for kind in ("zone", "wall", "rigid"):
        case = case_from_dict(ab.case_data(kind, 0.05, {"viscosity": "artificial"}), "t")
        assert case.sph.scheme == "modern" and case.sph.viscosity == "artificial"
        assert case_from_dict(ab.case_data(kind, 0.05), "t").sph.departures == {}


@pytest.mark.parametrize("kind", ["flap", "piston"])
def test_the_domain_box_holds_the_paddle_at_its_furthest_excursion(kind):
    """Water follows the face back; had the box not room for the paddle's largest excursion
    (S/2 plus the absorber's largest correction, a flap's top (top - hinge) / arm times that),
    it would be retired as if it had left the flume while still in front of the face (the
    2:1 slope at dx 0.01 lost 17 particles so at 16 s before the box was widened)."""
    from csph_cli.model.paddle import move_paddle
    from csph_cli.model.state import PADDLE, XR, ZR
    from csph_cli.run.assemble import build_model
    from csph_cli.scene import build_scene

    case = case_from_dict(mini_flume("active", kind))
    scene = build_scene(case)
    model = build_model(case, scene)
    S, prm = model.S, model.prm
    limit = model.paddle.absorbing.limit
    assert limit > 0.0 and prm[pm.XMIN] < scene.box[0]
    # the prescribed motion at its furthest back, the correction at its limit the same way
    t = case.geometry.wavemaker.ramp + 0.75 * PERIOD
    pst = model.paddle_state
    pst[ps.CORRECTION_X], pst[ps.CORRECTION_U], pst[ps.CORRECTION_T] = -limit, 0.0, t
    move_paddle(S, model.n, prm, pst, t)
    pad = np.flatnonzero(S[KIND] == PADDLE)
    face = pad[S[XR, pad] >= S[XR, pad].max() - 1e-9]  # the row the water meets
    reach = 0.5 * model.paddle.stroke + limit
    # the row lies half a spacing behind the face (x = 0 at rest), turned with the flap
    behind = 0.5 * case.fluid.spacing
    assert S[XR, face] == pytest.approx(-behind)
    if kind == "flap":
        behind *= np.sqrt(1.0 - (reach / model.paddle.arm) ** 2)  # cos(theta)
        reach *= (S[ZR, face].max() - model.paddle.hinge_z) / model.paddle.arm
    assert S[X, face].min() == pytest.approx(-reach - behind, abs=0.02 * reach)
    assert S[X, face].min() > prm[pm.XMIN]


def test_the_bed_layer_budget_splits_the_edge_ratio(tmp_path):
    """`csph validate streaming`'s account of a bed_layer run: on stations laid as a standing
    wave's (|U| 0.97 of linear theory's, the imposed streaming 0.9 of Longuet-Higgins', the band
    holding 0.8 of it, NaN stations over the structure left out) each factor comes back, and
    their product with the edge row's is the edge row's ratio."""
    from csph_cli.analysis.theory import standing_wave_bed_streaming
    from csph_cli.workflows.validate import streaming as vs

    k, omega, a = wavenumber(vs.PERIOD, vs.DEPTH), 2 * np.pi / vs.PERIOD, 0.05
    x = np.arange(-0.15, vs.WALL + 0.3, 0.02)
    xw = vs.WALL - x
    amp = 0.97 * a * omega / np.sinh(k * vs.DEPTH) * np.abs(np.sin(k * xw))
    imposed = -0.9 * standing_wave_bed_streaming(xw, a, vs.PERIOD, vs.DEPTH)  # the flume's u
    band = 0.8 * imposed + 0.002
    bad = x > vs.WALL
    rows = ["x_m,amplitude_m_s,phase_rad,band_mean_m_s,edge_streaming_m_s,held_m_s2"]
    for i in range(x.size):
        vals = (amp[i], 0.0, band[i], imposed[i], 0.0) if not bad[i] else (np.nan,) * 5
        rows.append(",".join(f"{v:.12g}" for v in (x[i], *vals)))
    (tmp_path / "bed_layer.csv").write_text("\n".join(rows) + "\n")
    lh = -0.375 * a ** 2 * omega * k / np.sinh(k * vs.DEPTH) ** 2
    edge = 0.7 * lh
    b = vs.bed_layer_budget(tmp_path, a, edge)
    assert b["imposed_over_theory"] == pytest.approx(0.9, rel=1e-6)
    assert b["band_over_imposed"] == pytest.approx(0.8, rel=1e-6)
    assert b["band_U_over_linear"] == pytest.approx(0.97, rel=1e-6)
    product = b["imposed_over_theory"] * b["band_over_imposed"] * b["edge_over_band"]
    assert product == pytest.approx(edge / lh, rel=1e-9)
    assert vs.bed_layer_budget(tmp_path / "absent", a, edge) is None
    # over the streaming's window: the periods of bed_layer_periods.csv within it, averaged
    # (0.7 and 0.9 of the streaming imposed, the mean 0.8), the period before it left out
    lines = ["t_s,x_m,band_mean_m_s,edge_streaming_m_s"]
    for t_end, hold in ((vs.PERIOD, 0.1), (2 * vs.PERIOD, 0.7), (3 * vs.PERIOD, 0.9)):
        us = np.where(bad, np.nan, imposed)
        lines += [f"{t_end + 0.003:.12g},{x[i]:.12g},{hold * us[i]:.12g},{us[i]:.12g}"
                  for i in range(x.size)]
    (tmp_path / "bed_layer_periods.csv").write_text("\n".join(lines) + "\n")
    over = vs.bed_layer_budget(tmp_path, a, edge, (vs.PERIOD, 3 * vs.PERIOD))
    assert over["periods"] == 2
    assert over["band_over_imposed"] == pytest.approx(0.8, rel=1e-6)
    assert over["imposed_over_theory"] == pytest.approx(0.9, rel=1e-6)
    assert over["band_U_over_linear"] == pytest.approx(0.97, rel=1e-6)
    last = vs.bed_layer_budget(tmp_path, a, edge, (10 * vs.PERIOD, 12 * vs.PERIOD))
    assert last["periods"] == 1 and last["band_over_imposed"] == pytest.approx(0.8, rel=1e-6)


def test_the_eulerian_bed_gauges_give_the_streamings_amplitude(tmp_path):
    """`csph validate streaming`'s Eulerian reading: bed gauges whose u is a standing wave's
    oscillation plus a steady seaward -u = A sin(2 k x_w) + C give back A over whole periods,
    with no spread from period to period."""
    import xarray as xr

    from csph_cli.workflows.validate import streaming as vs

    k, omega = wavenumber(vs.PERIOD, vs.DEPTH), 2 * np.pi / vs.PERIOD
    t = np.arange(0.0, 12 * vs.PERIOD, 0.02)
    big_a, c = -0.012, 0.001
    data = {}
    for i, x in enumerate(vs.BED_GAUGE_X):
        xw = vs.WALL - x
        u = -(big_a * np.sin(2 * k * xw) + c) + 0.2 * np.sin(k * xw) * np.cos(omega * t)
        data[f"u_bed{i:02d}_u"] = xr.DataArray(u, dims="time",
                                               attrs={"gauge_x": float(x), "gauge_z": 0.02})
    xr.Dataset(data, coords={"time": t}).to_netcdf(tmp_path / "gauges.nc")
    e = vs.eulerian_bed(tmp_path, vs.PERIOD, 11 * vs.PERIOD, k, 10)
    assert e["A"] == pytest.approx(big_a, rel=2e-3)
    assert e["A_se"] < 1e-3 * abs(big_a)

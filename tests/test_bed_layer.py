"""`sph.bed_layer` and `mdbc_velocity: free_slip`: the edge-streaming formula against
Longuet-Higgins' two limits, the slope fit, the free-slip wall's mirrored velocity, the
callback's demodulation and relaxation on a prescribed oscillation, and its refusals."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from test_cli import _one_line_error
from test_modern import tank
from typer.testing import CliRunner

from csph_cli.analysis import theory
from csph_cli.case import CaseError, case_from_dict
from csph_cli.cli import app
from csph_cli.model import state as st
from csph_cli.model.bed_streaming import edge_streaming, local_fit
from csph_cli.model.boundary_mdbc import mdbc_density
from csph_cli.run.assemble import bed_layer_of, build_model
from csph_cli.run.bed_layer import BedStreaming
from csph_cli.scene import build_scene


def test_the_edge_streaming_is_longuet_higgins_standing_and_progressive():
    d, period, height = 0.3, 1.6, 0.04
    k = theory.wavenumber(period, d)
    omega = 2.0 * math.pi / period
    x = np.linspace(0.05, 2.0, 40)
    u0 = height * omega / math.sinh(k * d)  # the standing wave's near-bed amplitude / sin kx
    standing = edge_streaming(u0 * np.sin(k * x) + 0j, u0 * k * np.cos(k * x) + 0j, omega)
    assert np.allclose(standing, theory.standing_wave_bed_streaming(x, height, period, d),
                       rtol=1e-12, atol=1e-15)
    a = 0.5 * height
    ub = a * omega / math.sinh(k * d)
    travelling = edge_streaming(ub * np.exp(-1j * k * x), -1j * k * ub * np.exp(-1j * k * x),
                                omega)
    eulerian, _ = theory.progressive_bed_streaming(height, omega, k, d)
    assert np.allclose(travelling, eulerian, rtol=1e-12)


def test_at_a_wall_the_flumes_frame_gives_the_theorys_seaward_streaming():
    """A standing wave against a wall at x_W, in the flume's frame (u positive towards the
    wall): the imposed streaming, turned seaward as `csph validate streaming` reads it, is the
    theory's (x_w = x_W - x, positive seaward): towards the wall within L/4 of it."""
    from csph_cli.workflows.validate.streaming import seaward

    d, period, a, wall = 0.3, 2.41, 0.05, 8.0
    k, omega = theory.wavenumber(period, d), 2.0 * math.pi / period
    x = np.linspace(5.0, 7.95, 30)
    u0 = a * omega / math.sinh(k * d)
    flume = edge_streaming(u0 * np.sin(k * (wall - x)) + 0j,
                           -k * u0 * np.cos(k * (wall - x)) + 0j, omega)
    assert np.all(flume[wall - x < 0.2 * math.pi / k] > 0)  # towards the wall near it
    assert np.allclose(seaward(flume), theory.standing_wave_bed_streaming(wall - x, a, period, d),
                       rtol=1e-12, atol=1e-15)


def test_the_line_fit_is_exact_for_a_line_and_wraps_across_the_seam():
    x = (np.arange(50) + 0.5) * 0.04  # a period of 2 m
    w = np.ones_like(x)
    value, slope = local_fit(x, 3.0 * x - 1.0, w, 0.17, None)
    assert np.allclose(slope, 3.0) and np.allclose(value, 3.0 * x - 1.0)  # the ends too
    k = math.pi
    wave = np.exp(-1j * k * x)
    value, slope = local_fit(x, wave, w, 2.0 / 16, 2.0)
    assert np.all(np.isfinite(slope))  # the ends too: their neighbours lie across the seam
    assert np.allclose(slope, -1j * k * wave, rtol=1e-3)
    assert np.allclose(value, wave, rtol=1e-3)
    gaps = w.copy()
    gaps[10:14] = 0.0  # stations with nobody in them take no part, but get the line's value
    value, slope = local_fit(x, np.where(gaps > 0, wave, np.nan), gaps, 0.17, 2.0)
    assert np.allclose(value[10:14], wave[10:14], rtol=2e-3)  # across a gap of 4
    assert np.isnan(local_fit(x, wave, gaps, 0.09, 2.0)[1][11:13]).all()


def test_free_slip_walls_mirror_only_the_normal_velocity():
    """Under mdbc_velocity: free_slip a bed particle shows the laminar term its ghost's
    tangential velocity and the mirror of its normal one: a linear field in the water gives
    u_shown = u_ghost and w_shown = -w_ghost at the bed (the face carries no shear)."""
    _, m = tank(boundary="mdbc", viscosity="laminar", nu=1e-3, mdbc_velocity="free_slip")
    S = m.S
    fl, bd = S[st.KIND] == st.FLUID, S[st.KIND] == st.FIXED
    S[st.U, fl] = 0.3 + 2.0 * S[st.Z, fl] - 0.5 * S[st.X, fl]
    S[st.W, fl] = 0.7 * S[st.X, fl]
    mdbc_density(S, m.n, m.prm, m.cstart)
    xg = S[st.X] + 2 * S[st.WD] * S[st.NX]
    zg = S[st.Z] + 2 * S[st.WD] * S[st.NZ]
    bed = bd & (np.abs(S[st.NZ] - 1.0) < 1e-12) & (xg > 0.15) & (xg < 0.85)
    assert bed.sum() > 10
    x, z = xg[bed], zg[bed]
    assert np.allclose(S[st.UV, bed], 0.3 + 2.0 * z - 0.5 * x, rtol=0, atol=1e-9)
    assert np.allclose(S[st.WV, bed], -0.7 * x, rtol=0, atol=1e-9)


def _wave_case(**sph):
    return case_from_dict({
        "name": "b", "fluid": {"spacing": 0.04, "depth": 0.3},
        "geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]], "periodic": "x"},
        "initial_wave": {"height": 0.05},
        "time": {"end": 1.0},
        "sph": {"mdbc_velocity": "free_slip", "bed_layer": sph}})


def _fed_one_window(case, velocity, along_face=False):
    """The bed-layer callback of `case`, fed one window of samples in which every fluid particle
    moves at velocity(t, x) along the bed (u alone) or, along_face, along the first face
    station's tangent; (cb, model, spec, u and w as the last sample set them)."""
    scene = build_scene(case)
    model = build_model(case, scene)
    spec = bed_layer_of(case, scene)
    cb = BedStreaming(model, spec)
    S = model.S
    fluid = S[st.KIND] == st.FLUID
    face = cb.slope != 0.0
    tx, tz = (cb.tx[face][0], cb.tz[face][0]) if along_face else (1.0, 0.0)
    for i in range(cb.n_samples):
        v = velocity(i * cb.interval, S[st.X, fluid])
        S[st.U, fluid] = v * tx
        if along_face:
            S[st.W, fluid] = v * tz
        set_u, set_w = S[st.U].copy(), S[st.W].copy()
        cb(SimpleNamespace(model=model))
    return cb, model, spec, set_u, set_w


def test_the_callback_imposes_the_streaming_of_the_oscillation_it_samples():
    """The band's particles given u = U cos(omega t - k x) + m0 at every sample: after one
    window the callback finds U's amplitude and phase, m0, and (3/4) U^2 k / omega, and moves
    the band's u by (u_s - m0) (dt / tau + dt^2 / tau_i^2) (its first relaxation and held
    parts); particles above the band are left alone."""
    case = _wave_case(window=1, relaxation=2.0)
    big_u, m0 = 0.1, -0.003
    spec = bed_layer_of(case, build_scene(case))
    k, omega = spec.wavenumber, spec.omega
    cb, model, spec, before, _ = _fed_one_window(
        case, lambda t, x: big_u * np.cos(omega * t - k * x) + m0)
    S = model.S
    fluid = S[st.KIND] == st.FLUID
    band = fluid & (S[st.Z] < spec.bed_z + spec.thickness)
    assert band.sum() > 50 and (fluid & ~band).sum() > 100
    amp, mean, target = cb.last
    us = 0.75 * big_u ** 2 * k / omega
    assert np.allclose(np.abs(amp), big_u, rtol=0.02)
    assert np.allclose(mean, m0, atol=1e-4 * big_u)
    assert np.allclose(target, us, rtol=0.02)  # stations 2 dx wide at dx 0.04
    moved = S[st.U] - before
    tau = 2.0 * 2.0 * math.pi / omega
    step = (us - m0) * (cb.interval / tau + (cb.interval / (cb.INTEGRAL_TIME * tau)) ** 2)
    assert np.allclose(moved[band], step, rtol=0.05)
    assert np.all(moved[fluid & ~band] == 0.0)
    # the whole period is kept: its stations' band mean and streaming, as the last window's
    (t_end, means, targets), = cb.periods
    assert np.array_equal(means, mean, equal_nan=True)
    assert np.array_equal(targets, target, equal_nan=True)


def test_the_periods_are_written_and_kept_by_a_checkpoint(tmp_path):
    """bed_layer_periods.csv: a row per station and whole period, the band's mean and u_s over
    it; a checkpoint carries them."""
    case = _wave_case(window=1)
    spec = bed_layer_of(case, build_scene(case))
    k, omega = spec.wavenumber, spec.omega
    cb, model, spec, _, _ = _fed_one_window(case, lambda t, x: 0.1 * np.cos(omega * t - k * x))
    cb.out = tmp_path
    cb.finalize(None)
    rows = np.genfromtxt(tmp_path / "bed_layer_periods.csv", delimiter=",", names=True)
    assert rows.size == cb.x.size and np.allclose(rows["x_m"], cb.x)
    assert np.allclose(rows["edge_streaming_m_s"], cb.last[2], rtol=1e-5, equal_nan=True)
    again = BedStreaming(model, spec)
    again.restore(cb.state())
    assert len(again.periods) == 1
    assert np.array_equal(again.periods[0][1], cb.periods[0][1], equal_nan=True)


def _face_case(slope="2:1", faces=True):
    return case_from_dict({
        "name": "f", "fluid": {"spacing": 0.02, "depth": 0.3},
        "geometry": {"walls": [[[-0.1, 0.0], [3.0, 0.0]]],
                     "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.6, "period": 2.41,
                                   "height": 0.06},
                     "breakwater": {"toe_x": 2.0, "slope": slope, "crest_z": 0.6}},
        "time": {"end": 1.0},
        "sph": {"mdbc_velocity": "free_slip", "bed_layer": {"faces": faces}}})


def test_face_stations_lie_on_the_face_below_the_troughs():
    """`bed_layer.faces`: on a 2:1 face the stations wholly on it, from the toe to where the bed
    reaches the still level less the wave height, take part with the face's slope and a band as
    deep across the face as over the bed; the toe's corner station and the crest none; without
    `faces` the bed alone, as before."""
    case = _face_case()
    scene = build_scene(case)
    cb = BedStreaming(build_model(case, scene), bed_layer_of(case, scene))
    face = cb.slope != 0.0
    assert face.any()
    assert np.all(cb.slope[face] == pytest.approx(0.5, rel=1e-9))
    assert np.all(cb.x[face] - 0.5 * cb.width >= 2.0 - 1e-9)
    assert np.all(cb.bed[face] + 0.25 * cb.width < 0.3 - 0.06)
    assert cb.x[face].max() + 0.5 * cb.width > 2.0 + 2 * (0.24 - 0.5 * 0.02) - 2 * cb.width
    depth_across = (cb.band_top[face] - cb.bed[face]) / cb.secant[face]
    assert np.allclose(depth_across, 2.0 * 0.02, rtol=1e-12)
    assert np.allclose(cb.tx[face] ** 2 + cb.tz[face] ** 2, 1.0)
    off = BedStreaming(build_model(_face_case(faces=False), scene),
                       bed_layer_of(_face_case(faces=False), scene))
    assert np.all(off.slope == 0.0)
    assert np.array_equal(np.isfinite(off.band_top), np.isfinite(cb.band_top) & ~face)


def test_on_a_face_the_streaming_is_the_velocity_along_it():
    """Every fluid particle moving along the face's tangent at V = U cos(omega t - k x) + m0:
    the face's stations read U and m0, impose (3/4) U^2 (k / sec) / omega, the wave's
    streaming along a path sec = sqrt(1 + slope^2) longer, and move the band along the face."""
    case = _face_case()
    big_u, m0 = 0.1, -0.003
    spec = bed_layer_of(case, build_scene(case))
    k, omega = spec.wavenumber, spec.omega
    cb, model, _, before_u, before_w = _fed_one_window(
        case, lambda t, x: big_u * np.cos(omega * t - k * x) + m0, along_face=True)
    S = model.S
    fluid = S[st.KIND] == st.FLUID
    face = cb.slope != 0.0
    tx, tz = cb.tx[face][0], cb.tz[face][0]
    amp, mean, target = cb.last
    inner = face & np.isfinite(target)
    assert inner.sum() >= 5
    assert np.allclose(np.abs(amp[inner]), big_u, rtol=0.02)
    assert np.allclose(mean[inner], m0, atol=2e-4 * big_u)
    us = 0.75 * big_u ** 2 * (k / cb.secant[inner]) / omega
    assert np.allclose(target[inner], us, rtol=0.03)
    du, dw = S[st.U] - before_u, S[st.W] - before_w
    moved = fluid & (np.abs(dw) > 0)
    assert moved.any()
    assert np.allclose(dw[moved], du[moved] * tz / tx, rtol=1e-9)


def test_a_face_where_the_wave_steepens_takes_no_part():
    """A face's station takes part only while the orbit's excursion is short beside the length
    that U changes over, |dU/ds| / omega <= MAX_FACE_EXCURSION: U growing up the face at
    2 / s in x (0.69 omega along it) imposes nothing there, at 0.2 / s what the formula asks."""
    case = _face_case()
    omega = bed_layer_of(case, build_scene(case)).omega
    for growth, imposed in ((2.0, False), (0.2, True)):
        cb, *_ = _fed_one_window(
            case, lambda t, x, g=growth: (0.1 + g * np.clip(x - 2.0, 0.0, None))
            * np.cos(omega * t), along_face=True)
        face = cb.slope != 0.0
        amp, _, target = cb.last
        inner = face & np.isfinite(np.abs(amp))
        assert inner.sum() >= 5
        if imposed:
            grad = growth / cb.secant[inner]
            expected = -0.75 / omega * np.abs(amp[inner]) * grad
            assert np.allclose(target[inner], expected, rtol=0.02)
        else:
            assert np.all(np.isnan(target[inner]))


def test_a_checkpoint_keeps_the_window():
    case = _wave_case()
    scene = build_scene(case)
    model = build_model(case, scene)
    cb = BedStreaming(model, bed_layer_of(case, scene))
    for _ in range(5):
        cb(SimpleNamespace(model=model))
    again = BedStreaming(model, bed_layer_of(case, scene))
    again.restore(cb.state())
    assert again.taken == 5 and np.array_equal(again.held, cb.held)
    assert np.array_equal(again.impulses, cb.impulses)
    assert np.array_equal(np.isnan(again.ring), np.isnan(cb.ring))
    assert np.allclose(again.ring[np.isfinite(cb.ring)], cb.ring[np.isfinite(cb.ring)])


@pytest.mark.parametrize("sph, words", [
    ({"bed_layer": {}}, ("sph.bed_layer", "free_slip")),
    ({"mdbc_velocity": "free_slip", "bed_layer": {"thickness": 5.0}},
     ("sph.bed_layer.thickness", "half the depth")),
])
def test_a_bed_layer_that_cannot_work_is_refused(tmp_path, sph, words):
    path = tmp_path / "c.yaml"
    import yaml

    path.write_text(yaml.safe_dump({
        "name": "c", "fluid": {"spacing": 0.04, "depth": 0.3},
        "geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]], "periodic": "x"},
        "initial_wave": {"height": 0.05}, "time": {"end": 1.0}, "sph": sph}))
    _one_line_error(CliRunner().invoke(app, ["check", str(path)]), *words)


def test_a_bed_layer_needs_a_wave_period():
    with pytest.raises(CaseError, match="wave period"):
        case_from_dict({
            "name": "c", "fluid": {"spacing": 0.04, "depth": 0.3},
            "geometry": {"walls": [[[0.0, 0.0], [2.0, 0.0]]], "periodic": "x"},
            "time": {"end": 1.0},
            "sph": {"mdbc_velocity": "free_slip", "bed_layer": {}}})


@pytest.mark.slow
def test_the_band_is_held_at_the_streaming_of_a_progressive_wave(tmp_path):
    """`csph validate progressive_streaming`'s flume at dx 2 / 64 m with bed_layer: over the
    window (periods 6-16) the band's mean is the streaming it imposes within 10 %, and what it
    imposes is Longuet-Higgins' of the band's own oscillation within 3 %: split into the waves
    travelling each way, U = A exp(-ikx) + B exp(ikx), (3/4) (|A|^2 - |B|^2) k / omega (the
    linear start leaves a backward wave of 0.17 of the forward one here)."""
    from csph_cli.run.runner import run_case
    from csph_cli.workflows.validate import progressive as pg

    dx = 2.0 / 64
    sph = {"mdbc_velocity": "free_slip", "bed_layer": {}}
    run = run_case(case_from_dict(pg.case_data(dx, sph, tmp_path)), progress=False)
    assert run.summary["status"] == "ok"
    history = np.genfromtxt(tmp_path / "bed_layer_history.csv", delimiter=",", names=True)
    k, omega = pg.wave()
    window = history["t_s"] > pg.FROM * 2.0 * math.pi / omega
    imposed = history["edge_streaming_m_s"][window].mean()
    assert history["band_mean_m_s"][window].mean() == pytest.approx(imposed, rel=0.10)
    last = np.genfromtxt(tmp_path / "bed_layer.csv", delimiter=",", names=True)
    ok = np.isfinite(last["edge_streaming_m_s"])
    x = last["x_m"][ok]
    u = last["amplitude_m_s"][ok] * np.exp(1j * last["phase_rad"][ok])
    (ahead, back), *_ = np.linalg.lstsq(np.column_stack([np.exp(-1j * k * x),
                                                         np.exp(1j * k * x)]), u, rcond=None)
    form = 0.75 * (abs(ahead) ** 2 - abs(back) ** 2) * k / omega
    assert np.mean(last["edge_streaming_m_s"][ok]) == pytest.approx(form, rel=0.03)


def test_the_band_mean_is_the_samples_mean_over_the_interval_after_each():
    """band_means over a window of u = m + U cos wt + U2 cos 2wt: m over the window and over
    the last quarter period whatever the phase it ends at; a nudge of du after each sample
    adds du / 2 (the saw's mean over the interval after it)."""
    from csph_cli.run.bed_layer import band_means

    omega, n, m, big_u, du = 2.0, 32, 0.01, 0.08, 0.002
    for shift in range(0, n, 5):
        t = (shift + np.arange(n)) * (2.0 * np.pi / omega) / n
        u = (m + big_u * np.cos(omega * t) + 0.2 * big_u * np.cos(2 * omega * t + 1.0))[:, None]
        now, whole = band_means(u, np.zeros_like(u), t, omega, n // 4)
        assert whole == pytest.approx([m], rel=1e-9)
        assert now == pytest.approx([m], rel=1e-9)
        now, whole = band_means(u, np.full_like(u, du), t, omega, n // 4)
        assert now == pytest.approx([m + du / 2], rel=1e-9)

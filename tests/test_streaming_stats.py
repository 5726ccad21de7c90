"""Error bars of the steady streaming: per-period means, their standard error, which extrema of
psi count as found cells, and the accumulator's per-period slots."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from csph_cli.analysis import streaming as sa
from csph_cli.model.averaging import accumulate_velocity
from csph_cli.model.state import FIXED, FLUID, KIND, U, W, X, Z, new_state
from csph_cli.run.checkpoint import CheckpointMismatch
from csph_cli.run.monitors import StreamingAverage


def cellular_u(a=1.0, depth=0.3, n_cells=4, cell=0.02, amp=1e-3):
    """u of psi = amp sin(pi x / a) sin(pi z / d): cells of width a, alternating sense (the
    first counterclockwise), peak u = amp pi / d (about 0.01 m/s)."""
    x = (np.arange(int(round(n_cells * a / cell))) + 0.5) * cell
    z = (np.arange(int(round(depth / cell))) + 0.5) * cell
    X_, Z_ = np.meshgrid(x, z, indexing="ij")
    return x, z, amp * math.pi / depth * np.sin(math.pi * X_ / a) * np.cos(math.pi * Z_ / depth)


def judged(x, z, u_k):
    psi_k = sa.psi_periods(u_k, z[1] - z[0])
    psi, se = sa.mean_and_se(psi_k)
    rule = sa.significance_rule(u_k.shape[0], int(np.isfinite(psi).sum()))
    return sa.judge_cells(sa.find_cells(x, z, psi, radius=0.25), x, z, se, rule), rule


def test_student_t_against_tables():
    assert sa.t_critical(0.05, 1) == pytest.approx(12.706, abs=1e-3)
    assert sa.t_critical(0.05, 7) == pytest.approx(2.3646, abs=1e-4)
    assert sa.t_critical(0.01, 15) == pytest.approx(2.9467, abs=1e-4)
    assert sa.t_critical(0.05, 100000) == pytest.approx(1.95996, abs=1e-3)
    assert sa.t_two_sided_p(2.3646, 7) == pytest.approx(0.05, abs=1e-4)
    assert sa.t_two_sided_p(0.0, 3) == pytest.approx(1.0)


def test_standard_error_is_sigma_over_sqrt_n():
    rng = np.random.default_rng(11)
    x, z, u0 = cellular_u()
    sigma, n = 2e-3, 16
    u_k = u0 + sigma * rng.standard_normal((n, *u0.shape))
    mean, se = sa.mean_and_se(u_k)
    # 3000 cells: the mean of SE^2 is unbiased for sigma^2 / N; the median of SE sits at
    # sqrt(median chi2_15 / 15) = 0.978 of sigma / sqrt(N)
    assert math.sqrt(np.mean(se ** 2)) == pytest.approx(sigma / math.sqrt(n), rel=0.03)
    assert np.median(se) == pytest.approx(0.978 * sigma / math.sqrt(n), rel=0.03)
    assert np.sqrt(np.mean((mean - u0) ** 2)) == pytest.approx(sigma / math.sqrt(n), rel=0.05)
    # the SE(N) curve, from the first n periods: about 1/sqrt(n)
    curve = sa.se_by_periods(u_k, np.ones(u0.shape, bool))
    assert [r["periods"] for r in curve] == list(range(2, n + 1))
    by_n = {r["periods"]: r["median_se"] for r in curve}
    assert by_n[16] / by_n[4] == pytest.approx(0.5, rel=0.1)
    # one period: no error bar
    assert np.isnan(sa.mean_and_se(u_k[:1])[1]).all()


def test_psi_error_is_the_spread_of_the_period_psi():
    rng = np.random.default_rng(2)
    x, z, u0 = cellular_u()
    u_k = u0 + 1e-3 * rng.standard_normal((6, *u0.shape))
    psi_k = sa.psi_periods(u_k, z[1] - z[0])
    # psi is linear in u: psi of the mean flow is the mean of the period psi fields
    direct = sa.stream_function(sa.residual_circulation(sa.smooth(u_k.mean(axis=0))), z[1] - z[0])
    np.testing.assert_allclose(psi_k.mean(axis=0), direct, atol=1e-15)
    _, se = sa.mean_and_se(psi_k)
    np.testing.assert_allclose(se, psi_k.std(axis=0, ddof=1) / math.sqrt(6))


def test_strong_cells_found_with_their_senses():
    rng = np.random.default_rng(5)
    x, z, u0 = cellular_u()
    # noise of the size of the signal in every cell and period (as the SPH noise of one period)
    u_k = u0 + 0.01 * rng.standard_normal((8, *u0.shape))
    cells, rule = judged(x, z, u_k)
    found = [c for c in cells if c["found"]]
    assert rule["determined"] and rule["dof"] == 7 and rule["n_tests"] == u0.size
    assert len(found) == 4
    for m, c in enumerate(found):
        assert c["x"] == pytest.approx(m + 0.5, abs=0.15)
        assert c["sense"] == (1 if m % 2 == 0 else -1)
        assert c["rotation"] == ("anticlockwise" if m % 2 == 0 else "clockwise")
        assert c["t"] > rule["t_critical"] and c["confidence"] > 0.95
    assert sa.cell_spacing(found) == pytest.approx(1.0, abs=0.2)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_pure_noise_gives_no_found_cell(seed):
    rng = np.random.default_rng(seed)
    x, z, u0 = cellular_u()
    u_k = 0.01 * rng.standard_normal((8, *u0.shape))
    cells, rule = judged(x, z, u_k)
    assert len(cells) > 5  # the finder still reports extrema of the noise...
    assert not any(c["found"] for c in cells)  # ...none of which passes the threshold
    # the reason for the Bonferroni threshold: a plain t > 2 would call some noise a cell
    assert any(c["t"] > 2.0 for c in cells)


def test_one_period_finds_nothing_and_says_so():
    x, z, u0 = cellular_u()
    cells, rule = judged(x, z, u0[None])
    assert not rule["determined"] and "no error bar" in rule["note"]
    assert len(cells) == 4 and not any(c["found"] for c in cells)
    assert all(c["t"] is None and c["confidence"] is None for c in cells)


def test_period_fields_use_the_whole_periods():
    count = np.full((3, 4, 2), 10, dtype=np.int64)
    sum_u = np.stack([np.full((4, 2), v) for v in (10.0, 30.0, 500.0)])
    f = sa.period_fields(sum_u, sum_u, count, complete=[True, True, False])
    assert f["n_periods"] == 2 and not f["pooled"]
    np.testing.assert_allclose(f["u_k"][:, 0, 0], [1.0, 3.0])  # the partial slot left out
    f = sa.period_fields(sum_u, sum_u, count, complete=[True, False, False])
    assert f["n_periods"] == 1 and f["pooled"]
    assert f["u_k"][0, 0, 0] == pytest.approx(540.0 / 30)  # every sample, pooled
    # a cell wet in one period only is not wet in every period
    count[1, 0, 0] = 1
    assert not sa.period_fields(sum_u, sum_u, count)["wet"][0, 0]


def cell(x, psi, found, sense=None, z=0.1, confidence=0.99):
    return {"x": x, "z": z, "psi": psi, "sense": sense or (1 if psi > 0 else -1),
            "found": found, "confidence": confidence if found else 0.3}


def test_secondary_cell_verdicts():
    main, inner = cell(7.6, 2e-4, True), cell(7.8, -5e-5, True)
    assert sa.secondary_verdict([main, inner], 8.0, 1.0)["verdict"] == "yes"
    weak = dict(inner, found=False, confidence=0.3)
    v = sa.secondary_verdict([main, weak], 8.0, 1.0)
    assert v["verdict"] == "not significant" and v["confidence"] == 0.3
    v = sa.secondary_verdict([main], 8.0, 1.0)
    assert v["verdict"] == "no" and v["confidence"] == 0.99
    v = sa.secondary_verdict([dict(main, found=False)], 8.0, 1.0)
    assert v["verdict"] == "not significant"


def test_accumulator_adds_each_period_into_its_slot():
    S = new_state(4)
    S[KIND] = [FLUID, FLUID, FIXED, FLUID]
    S[X] = [0.05, 0.15, 0.05, -0.01]  # the last just left of the grid: not binned
    S[Z] = [0.05, 0.05, 0.05, 0.05]
    S[U], S[W] = [1.0, 2.0, 9.0, 9.0], [0.5, 0.0, 9.0, 9.0]
    sum_u, sum_w = np.zeros((3, 2, 1)), np.zeros((3, 2, 1))
    count = np.zeros((3, 2, 1), dtype=np.int64)
    accumulate_velocity(S, 0.0, 0.0, 0.1, 1, sum_u, sum_w, count)
    accumulate_velocity(S, 0.0, 0.0, 0.1, 1, sum_u, sum_w, count)
    S[U] *= -1
    accumulate_velocity(S, 0.0, 0.0, 0.1, 2, sum_u, sum_w, count)
    assert count[0].sum() == 0
    np.testing.assert_array_equal(count[1, :, 0], [2, 2])
    np.testing.assert_array_equal(count[2, :, 0], [1, 1])
    np.testing.assert_allclose(sum_u[1, :, 0], [2.0, 4.0])
    np.testing.assert_allclose(sum_w[1, :, 0], [1.0, 0.0])
    np.testing.assert_allclose(sum_u[2, :, 0], [-1.0, -2.0])


def averaging_run(periods, spp=4):
    """A StreamingAverage fed at every instant the time loop would fire it (start to stop)."""
    S = new_state(1)
    S[KIND], S[X], S[Z] = FLUID, 0.05, 0.05
    model = SimpleNamespace(S=S, t=0.0)
    avg = StreamingAverage(model, 1.0, periods, 2.0, 0.1, (0.0, 0.2, 0.0, 0.1))
    avg.samples_per_period = spp
    avg.interval = 2.0 / spp
    avg.n_instants = max(1, math.ceil(periods * spp - 1e-6))
    i = 0
    while avg.start + i * avg.interval <= avg.stop * (1 + 1e-12):
        model.t = avg.start + i * avg.interval
        S[U] = float(i // spp)  # the period number, so each slot has its own mean
        avg(SimpleNamespace(model=model))
        i += 1
    return avg


def test_streaming_average_keeps_one_slot_a_period_and_restores():
    avg = averaging_run(3)
    # the instant at the window's end (the phase of its start) is left out: 4 a period
    np.testing.assert_array_equal(avg.slot_samples, [4, 4, 4])
    assert avg.samples == 12 and avg.complete.all()
    np.testing.assert_array_equal(avg.count[:, 0, 0], [4, 4, 4])
    np.testing.assert_allclose(avg.sum_u[:, 0, 0], [0.0, 4.0, 8.0])
    state = json.loads(json.dumps(avg.state()))  # as a checkpoint stores it
    again = averaging_run(3)
    again.sum_u[:] = 0
    again.restore(state)
    np.testing.assert_array_equal(again.sum_u, avg.sum_u)
    np.testing.assert_array_equal(again.slot_samples, avg.slot_samples)
    with pytest.raises(CheckpointMismatch):
        averaging_run(2).restore(state)
    half = averaging_run(0.5)  # a fractional window: one partial slot
    assert half.n_slots == 1 and half.samples == 2 and not half.complete.any()
    # a state of another grid (here the 2-D sums of another layout) is refused in one line
    other = {"sum_u": half.sum_u[0].tolist(), "sum_w": half.sum_w[0].tolist(),
             "count": half.count[0].tolist(), "samples": 2, "slot_samples": [2]}
    with pytest.raises(CheckpointMismatch, match="streaming grid"):
        half.restore(other)


def test_written_field_reanalyses_the_same(tmp_path):
    """write_streaming on a synthetic accumulator in the 2:1 case, then reanalyse from the
    files: the same findings, and the figures."""
    from csph_cli.case import load_case
    from csph_cli.run.streaming_report import reanalyse, write_streaming

    case = load_case("cases/slope_2to1.yaml", {"analysis.steady_streaming.periods": 4})
    rng = np.random.default_rng(9)
    cellw, n = 0.05, 4
    x0 = -0.1
    nx, nz = int(round(9.5 / cellw)), int(round(0.45 / cellw))
    xs = x0 + (np.arange(nx) + 0.5) * cellw
    zs = (np.arange(nz) + 0.5) * cellw
    X_, Z_ = np.meshgrid(xs, zs, indexing="ij")
    water = (Z_ < 0.3) & (X_ < 8.0 + 2 * Z_)  # the 2:1 face: 2 along, 1 up
    u0 = 0.01 * np.sin(2 * math.pi * X_ / 1.0) * np.cos(math.pi * Z_ / 0.3)
    count = np.where(water, 200, 0)[None].repeat(n, axis=0).astype(np.int64)
    u_k = u0 + 0.002 * rng.standard_normal((n, nx, nz))
    avg = SimpleNamespace(
        sum_u=u_k * count, sum_w=0.002 * rng.standard_normal((n, nx, nz)) * count, count=count,
        complete=np.ones(n, bool), n_slots=n, start=11.57, stop=11.57 + n * 2.41, period=2.41,
        samples=800, samples_per_period=200, cell=cellw, centres=(xs, zs))
    info = write_streaming(tmp_path, avg, case, 0.3)
    assert info["periods_used"] == 4 and info["significance"]["determined"]
    assert info["n_cells"] >= 4 and info["secondary_at_toe"] in ("yes", "no", "not significant")
    assert info["reflection_x"] == pytest.approx(8.6)  # the 2:1 face at still water
    assert info["antinodes_x"][0] == pytest.approx(8.6)  # from the reflection point seawards
    assert info["nodes_x"][0] == pytest.approx(8.6 - info["wavelength_linear"] / 4)
    assert [r["periods"] for r in info["se_by_periods"]] == [2, 3, 4]
    for name in ("streaming.png", "streaming_toe.png", "streaming_se.png", "streaming.nc"):
        assert (tmp_path / name).exists()
    first = json.loads((tmp_path / "streaming.json").read_text())
    again = reanalyse(tmp_path, case, 0.3)
    assert again["n_cells"] == first["n_cells"] and again["n_candidates"] == first["n_candidates"]
    assert [c["t"] for c in again["cells"]] == pytest.approx([c["t"] for c in first["cells"]])


@pytest.mark.parametrize("spacing, depth, cell", [(0.03, 0.3, 0.02), (0.04, 0.3, 0.02),
                                                  (0.01, 0.3, 0.05), (0.02, 0.65, 0.06)])
def test_the_streaming_grid_has_its_edges_between_the_lattice_rows(spacing, depth, cell):
    """The steady-streaming grid's cells are a whole number of rows tall (two at least, the
    nearest to the cell asked) and their edges lie half a pitch from every fluid row, at any
    spacing, the rows' pitch fitted to the depth or not."""
    from csph_cli.case import case_from_dict
    from csph_cli.run.runner import streaming_grid
    from csph_cli.scene import build_scene

    scene = build_scene(case_from_dict({
        "name": "g", "fluid": {"spacing": spacing, "depth": depth},
        "geometry": {"walls": [[[0.0, 0.0], [3.0, 0.0], [3.0, depth + 0.2]]],
                     "wavemaker": {"type": "flap", "x": 0.0, "top_z": depth + 0.2, "period": 2.0,
                                   "height": 0.02}},
        "time": {"end": 1.0}}))
    side, z0 = streaming_grid(cell, scene)
    pitch = scene.pitch[1]
    rows = side / pitch
    assert rows == pytest.approx(round(rows)) and round(rows) >= 2
    assert abs(side - cell) <= 0.5 * pitch + 1e-12 or round(rows) == 2
    phase = ((np.unique(np.round(scene.fluid_z, 9)) - z0) / pitch) % 1.0
    assert np.allclose(phase, 0.5, atol=1e-6)

"""`csph validate still_water`: the study's flumes at rest, read region by region against the
waves' mean flow (workflows/validate/still_water.py), on synthetic run folders of known fields."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from typer.testing import CliRunner

from csph_cli.case import case_from_dict
from csph_cli.cli import app
from csph_cli.workflows.validate import still_water as sw

X = np.arange(-0.33, 9.0, 0.04)
Z = np.arange(0.01, 0.62, 0.04)


def run_folder(root: Path, face: str, height: float, speed, wet_top: float = 0.27,
               cells=()) -> Path:
    """A finished run's files: its case, its mean speed on the study's grid (the cells up to
    wet_top wet in each of 10 periods, and in front of the toe), the cells its analysis
    listed."""
    out = root / f"{face.replace(':', 'to')}_{height:g}"
    data = sw.case_data(face, 0.02, {}, out)
    data["geometry"]["wavemaker"]["height"] = height
    out.mkdir(parents=True)
    (out / "case.yaml").write_text(yaml.safe_dump(data))
    xx, zz = np.meshgrid(X, Z, indexing="ij")
    field = speed(xx, zz)
    wet = (zz < wet_top) & (xx < 8.0) & (xx > 0.0)
    count = np.where(wet, 100, 0)[None].repeat(10, axis=0)
    xr.Dataset({"speed": (("x", "z"), np.where(wet, field, np.nan)),
                "count_period": (("period", "x", "z"), count),
                "period_complete": (("period",), np.ones(10, np.int8))},
               coords={"x": X, "z": Z}).to_netcdf(out / "streaming.nc")
    (out / "streaming.json").write_text(json.dumps(
        {"cells": list(cells), "significance": {"t_critical": 6.5}}))
    (out / "summary.json").write_text(json.dumps({"wall_time_s": 1.0, "status": "ok"}))
    return out


def test_the_still_water_case_is_the_study_s_flume_at_rest():
    for face, bed_end in sw.FACES.items():
        case = case_from_dict(sw.case_data(face, 0.02, {}, Path("x")))
        assert case.geometry.wavemaker.height == sw.HEIGHT_AT_REST
        assert case.geometry.wavemaker.absorption == "active"
        assert str(case.geometry.breakwater.slope) == face
        assert case.geometry.walls[0][-1] == [bed_end, 0.0]
        assert case.time.end == pytest.approx(45.79)
        assert case.analysis.steady_streaming.start == pytest.approx(21.69)
        assert case.analysis.steady_streaming.periods == 10
        assert case.sph.bed_layer is not None and case.sph.mdbc_velocity == "free_slip"


def test_regions_read_the_mean_speed_of_their_wet_cells(tmp_path):
    """1 mm/s before x = 6 m, 0.2 beyond; the bed row 0.1 everywhere: each region's mean is
    the mean of its wet cells, the near-bed region the lowest row alone."""
    def speed(x, z):
        return np.where(z < 0.02, 1e-4, np.where(x < 6.0, 1e-3, 2e-4))

    m = sw.measure(run_folder(tmp_path, "2:1", 1e-6, speed))
    r = m["regions"]
    rows = np.count_nonzero(Z < 0.27)
    assert r[sw.NEAR_BED]["mean"] == pytest.approx(0.1)
    assert r["last metre"]["mean"] == pytest.approx((0.1 + 0.2 * (rows - 1)) / rows)
    assert r["mid-flume"]["max"] == pytest.approx(1.0)
    assert r["face, first 0.6 m"] is None  # nothing wet behind the toe in this field
    assert m["at_rest"] and m["face"] == "2:1" and m["cells_found"] == 0


def test_the_rest_is_judged_against_the_waves_over_the_cells_wet_in_both(tmp_path):
    """The rest at 0.1 mm/s with a 5 mm/s cell high up, where the waves' troughs dry the
    flume: left out; the waves at 2 mm/s: every region at 5 %."""
    rest = sw.measure(run_folder(tmp_path, "vertical", 1e-6,
                                 lambda x, z: np.where(z > 0.24, 5e-3, 1e-4), wet_top=0.27))
    waves = sw.measure(run_folder(tmp_path, "vertical", 0.06,
                                  lambda x, z: np.full(x.shape, 2e-3), wet_top=0.2))
    c = sw.against_waves(rest, waves)
    assert c["ratio"]["last wave length"] == pytest.approx(0.05)
    assert c["ratio"][sw.NEAR_BED] == pytest.approx(0.05)
    assert c["cells_over_goal_share"] == 0.0
    assert sw.verdict(rest, c) == {"near_bed": True, "nothing_found": True,
                                   "below_share_of_waves": True}


def test_a_cell_found_at_rest_or_a_fast_bed_misses_the_goals(tmp_path):
    rest = sw.measure(run_folder(tmp_path, "1:2", 1e-6, lambda x, z: np.full(x.shape, 8e-4),
                                 cells=[{"found": True, "t": 9.0}]))
    assert sw.verdict(rest, None) == {"near_bed": False, "nothing_found": False}
    assert rest["strongest_t"] == 9.0


def test_validate_still_water_from_runs_writes_its_report(tmp_path):
    rest = run_folder(tmp_path, "2:1", 1e-6, lambda x, z: np.full(x.shape, 1e-4))
    waves = run_folder(tmp_path, "2:1", 0.06, lambda x, z: np.full(x.shape, 4e-3))
    out = tmp_path / "report"
    r = CliRunner().invoke(app, ["validate", "still_water", "--from", str(rest), "--from",
                                 str(waves), "--out", str(out)])
    assert r.exit_code == 0, r.output
    result = json.loads((out / "validation.json").read_text())
    (run,) = result["runs"]
    assert run["against_waves"]["ratio"]["last metre"] == pytest.approx(0.025)
    assert "all met" in (out / "report.md").read_text()


def test_validate_still_water_wants_a_run_at_rest(tmp_path):
    waves = run_folder(tmp_path, "2:1", 0.06, lambda x, z: np.full(x.shape, 4e-3))
    for args, needle in [([str(waves)], "a run at rest"), ([str(tmp_path)], "not a finished")]:
        r = CliRunner().invoke(app, ["validate", "still_water", "--from", *args])
        lines = [line for line in r.output.splitlines() if line.strip()]
        assert r.exit_code == 2 and len(lines) == 1 and needle in lines[0], r.output

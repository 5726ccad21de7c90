import json

import meshio
import numpy as np
import pytest
import xarray as xr

from csph_cli.output import FrameWriter, GaugeWriter, read_pvd_times, write_json, write_text
from csph_cli.output.frames import read_pvd_files


def _frame_data(n, seed):
    rng = np.random.default_rng(seed)
    return {
        "x": rng.random(n),
        "z": rng.random(n),
        "u": rng.standard_normal(n),
        "w": rng.standard_normal(n),
        "pressure": rng.random(n) * 1e3,
        "density": 1000 + rng.random(n),
        "ids": np.arange(n) + 10 * seed,
        "kinds": np.array([0, 1, 2] * (n // 3) + [0] * (n % 3)),
    }


def test_frames_roundtrip(tmp_path):
    writer = FrameWriter(tmp_path)
    times = [0.0, 0.05, 0.1]
    data = [_frame_data(7 + i, i) for i in range(3)]
    paths = [writer.write(t, **d) for t, d in zip(times, data, strict=False)]
    writer.close()
    writer.close()  # safe to call twice

    assert [p.name for p in paths] == [f"frame_{i:05d}.vtu" for i in range(3)]
    for path, d in zip(paths, data, strict=False):
        mesh = meshio.read(path)
        n = len(d["x"])
        assert mesh.points.shape == (n, 3) and mesh.points.dtype == np.float64
        np.testing.assert_array_equal(mesh.points[:, 0], d["x"])
        np.testing.assert_array_equal(mesh.points[:, 1], 0.0)
        np.testing.assert_array_equal(mesh.points[:, 2], d["z"])
        assert mesh.cells[0].type == "vertex" and mesh.cells[0].data.shape == (n, 1)
        pd = mesh.point_data
        assert set(pd) == {"id", "kind", "velocity", "pressure", "density"}
        assert pd["id"].dtype == np.int64 and pd["kind"].dtype == np.int32
        assert pd["velocity"].shape == (n, 3) and pd["velocity"].dtype == np.float64
        np.testing.assert_array_equal(pd["id"], d["ids"])
        np.testing.assert_array_equal(pd["kind"], d["kinds"])
        np.testing.assert_array_equal(pd["velocity"][:, 0], d["u"])
        np.testing.assert_array_equal(pd["velocity"][:, 1], 0.0)
        np.testing.assert_array_equal(pd["velocity"][:, 2], d["w"])
        np.testing.assert_array_equal(pd["pressure"], d["pressure"])
        assert pd["pressure"].dtype == np.float64 and pd["density"].dtype == np.float64
        assert "ascii" not in path.read_bytes()[:2000].decode("latin-1")

    pvd = tmp_path / "frames.pvd"
    assert read_pvd_times(pvd) == times
    assert read_pvd_files(pvd) == [f"frames/frame_{i:05d}.vtu" for i in range(3)]
    assert all((tmp_path / f).is_file() for f in read_pvd_files(pvd))
    # Only the final files remain: no hidden temporaries.
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted(
        ["frames", "frames.pvd"] + [p.name for p in paths]
    )


GAUGES = [
    {"name": "wg1", "kind": "surface", "x": 2.0, "z": None},
    {"name": "adv", "kind": "velocity", "x": 3.5, "z": 0.25},
    {"name": "pt", "kind": "pressure", "x": 4.0, "z": 0.1},
]


def test_gauges_flush_and_reopen(tmp_path):
    path = tmp_path / "gauges.nc"
    case = "name: test\nwave:\n  period: 1.4\n"
    gw = GaugeWriter(path, GAUGES, case, attrs={"csph_version": "0.1", "dx": 0.01, "gpu": True})
    assert gw.variables == ["wg1", "adv_u", "adv_w", "pt_p"]

    gw.flush()  # zero samples is still a valid file
    with xr.open_dataset(path, engine="netcdf4") as ds:
        assert ds.sizes["time"] == 0 and set(ds.data_vars) == set(gw.variables)

    gw.append(0.0, {"wg1": 0.01, "adv_u": 0.2, "adv_w": -0.1, "pt_p": 100.0})
    gw.append(0.1, {"wg1": float("nan"), "adv_u": 0.3})  # missing -> NaN
    gw.flush()
    with xr.open_dataset(path, engine="netcdf4") as ds:
        np.testing.assert_array_equal(ds["time"].values, [0.0, 0.1])
        assert ds["time"].attrs["units"] == "s"
        assert ds.attrs["case"] == case and ds.attrs["csph_version"] == "0.1"
        assert ds.attrs["dx"] == 0.01
        assert ds["wg1"].attrs["units"] == "m" and "x=2 m" in ds["wg1"].attrs["long_name"]
        assert "gauge_z" not in ds["wg1"].attrs
        assert ds["adv_u"].attrs["units"] == "m/s" and ds["adv_w"].attrs["gauge_z"] == 0.25
        assert ds["pt_p"].attrs["units"] == "Pa" and ds["pt_p"].attrs["kind"] == "pressure"
        assert ds["adv_u"].attrs["gauge_x"] == 3.5
        np.testing.assert_array_equal(ds["adv_u"].values, [0.2, 0.3])
        assert np.isnan(ds["wg1"].values[1]) and np.isnan(ds["pt_p"].values[1])

    gw.append(0.2, {"wg1": 0.02})
    gw.close()
    with xr.open_dataset(path, engine="netcdf4") as ds:
        np.testing.assert_array_equal(ds["time"].values, [0.0, 0.1, 0.2])
        assert ds["wg1"].values[2] == 0.02
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gauges.nc"]


def test_gauges_reject_unknown_variable(tmp_path):
    gw = GaugeWriter(tmp_path / "g.nc", GAUGES, "")
    with pytest.raises(ValueError, match="wg2"):
        gw.append(0.0, {"wg2": 1.0})


def test_summary_json_numpy_roundtrip(tmp_path):
    path = tmp_path / "summary.json"
    data = {
        "steps": np.int64(12),
        "dt": np.float32(0.5),
        "ok": np.bool_(True),
        "xs": np.arange(3),
        "name": "run",
        "b": 1,
    }
    write_json(path, data)
    back = json.loads(path.read_text())
    assert back == {"steps": 12, "dt": 0.5, "ok": True, "xs": [0, 1, 2], "name": "run", "b": 1}
    assert list(back) == list(data)  # key order kept
    write_text(tmp_path / "log.txt", "hello\n")
    assert (tmp_path / "log.txt").read_text() == "hello\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.txt", "summary.json"]

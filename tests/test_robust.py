"""Runs that never lose their data: checkpoints and resume, SIGINT, SIGTERM, SIGKILL."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import flume_dict

from csph_cli.case import case_from_dict
from csph_cli.run.runner import run_case

pytestmark = pytest.mark.slow  # whole scenes, seconds each: not in make test-fast

CSPH = str(Path(sys.executable).with_name("csph"))


def _gauges(path):
    with xr.open_dataset(path) as ds:
        return ds.load()


def test_resume_gives_the_same_gauges(tmp_path):
    data = flume_dict(spacing=0.05, end=0.4)
    data["output"] = {"frames_every": 0.1, "checkpoint_every": 0.2}
    whole = run_case(case_from_dict(data, "t"), out_dir=tmp_path / "whole", progress=False)
    # a run that stops after its checkpoint at 0.2 s (as if killed), then resumed to 0.4 s
    data["time"]["end"] = 0.25
    run_case(case_from_dict(data, "t"), out_dir=tmp_path / "cut", progress=False)
    data["time"]["end"] = 0.4
    resumed = run_case(case_from_dict(data, "t"), out_dir=tmp_path / "cut", progress=False,
                       resume=True)
    assert resumed.summary["status"] == "ok"
    assert resumed.summary["steps"] == whole.summary["steps"]
    a, b = _gauges(tmp_path / "whole" / "gauges.nc"), _gauges(tmp_path / "cut" / "gauges.nc")
    assert np.array_equal(a["time"].values, b["time"].values)
    for var in a.data_vars:
        np.testing.assert_allclose(b[var].values, a[var].values, rtol=1e-10, atol=1e-12)
    times = [float(t) for t in
             __import__("csph_cli.output", fromlist=["x"]).read_pvd_times(
                 tmp_path / "cut" / "frames.pvd")]
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])


def test_resume_refuses_a_checkpoint_of_another_case(tmp_path):
    data = flume_dict(spacing=0.05, end=0.1)
    data["output"] = {"checkpoint_every": 0.05}
    run_case(case_from_dict(data, "t"), out_dir=tmp_path / "a", progress=False)
    case_file = tmp_path / "other.yaml"
    other = flume_dict(spacing=0.04, end=0.2)
    case_file.write_text(yaml.safe_dump(other))
    proc = subprocess.run([CSPH, "run", str(case_file), "--resume", str(tmp_path / "a")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "checkpoint" in proc.stderr


def _start_long_run(tmp_path):
    data = flume_dict(spacing=0.04, end=60.0)
    data["output"] = {"frames_every": 0.05}
    data["gauges"]["every"] = 0.01
    case_file = tmp_path / "long.yaml"
    case_file.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    proc = subprocess.Popen([CSPH, "run", str(case_file), "--out", str(out), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (out / "frames.pvd").exists() or len(list((out / "frames").glob("*.vtu"))) < 3:
        if proc.poll() is not None or time.time() > deadline:
            proc.kill()
            pytest.fail(f"the run did not start: {proc.communicate()}")
        time.sleep(0.2)
    return proc, out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_ends_the_run_cleanly(tmp_path, sig):
    proc, out = _start_long_run(tmp_path)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=180)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    g = _gauges(out / "gauges.nc")
    assert g["time"].size >= 5 and float(g["time"][-1]) <= summary["t_end"] + 1e-9
    import meshio

    from csph_cli.output import read_pvd_times
    times = read_pvd_times(out / "frames.pvd")
    assert times[-1] == pytest.approx(summary["t_end"])  # the last frame is where it stopped
    meshio.read(out / "frames" / sorted(p.name for p in (out / "frames").glob("*.vtu"))[-1])


def test_sigkill_leaves_readable_outputs(tmp_path):
    proc, out = _start_long_run(tmp_path)
    time.sleep(1.0)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    g = _gauges(out / "gauges.nc")  # flushed with every frame, written atomically
    assert g["time"].size > 0
    # the collection lists only complete frames (a kill mid-write may leave a temporary file
    # beside them, never a broken frame under a frame's name)
    import meshio

    from csph_cli.output.frames import read_pvd_files
    for name in read_pvd_files(out / "frames.pvd"):
        meshio.read(out / name)


def test_an_interrupted_validation_ends_quietly_without_a_report(tmp_path):
    """Ctrl-C in a validation's run: exit 130, one 'interrupted' line, no traceback, the run's
    summary says interrupted, and no report is measured from half a run."""
    out = tmp_path / "st"
    proc = subprocess.Popen([CSPH, "validate", "still_tank", "--spacing", "0.05", "--end", "60",
                             "--threads", "1", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (out / "run" / "gauges.nc").exists():
        if time.time() > deadline or proc.poll() is not None:
            proc.kill()
            pytest.fail(f"the run did not start: {proc.communicate()}")
        time.sleep(0.2)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    assert json.loads((out / "run" / "summary.json").read_text())["status"] == "interrupted"
    assert not (out / "report.md").exists()


def test_a_checkpoint_of_an_older_layout_is_refused_in_one_line(tmp_path):
    """A checkpoint of another format (the meta record's or the state's rows) is refused with
    what to do, never read into the wrong rows."""
    import json

    from csph_cli.run.assemble import build_model
    from csph_cli.run.checkpoint import CheckpointMismatch, load_checkpoint, save_checkpoint
    from csph_cli.scene import build_scene

    case = case_from_dict(flume_dict(spacing=0.05, end=0.1), "t")
    model = build_model(case, build_scene(case))
    path = tmp_path / "checkpoint.npz"
    save_checkpoint(path, model, [])
    load_checkpoint(path, model, [])  # its own is read
    with np.load(path) as data:
        S, meta = data["S"], json.loads(str(data["meta"]))
    np.savez(path, S=S[:-2], meta=np.array(json.dumps(meta)))  # the rows of an older csph
    with pytest.raises(CheckpointMismatch, match="rows"):
        load_checkpoint(path, model, [])
    meta["version"] = 2
    np.savez(path, S=S, meta=np.array(json.dumps(meta)))
    with pytest.raises(CheckpointMismatch, match="format 2"):
        load_checkpoint(path, model, [])

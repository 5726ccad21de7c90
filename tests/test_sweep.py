"""`csph sweep`: tiny still tanks on a local Dask cluster, the restart, a failing run beside a
good one, and one-line errors before anything runs (docs/user/sweeps.md)."""

import csv
import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from csph_cli.cli import app

pytestmark = pytest.mark.slow  # whole scenes, seconds each: not in make test-fast

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()


@pytest.fixture(scope="module", autouse=True)
def compiled(tmp_path_factory):
    """One tiny run here first: with a cold numba cache the kernels compile once, in this
    process, and the workers load them from the cache instead of each compiling them."""
    from csph_cli.case import load_case
    from csph_cli.run.runner import run_case

    out = tmp_path_factory.mktemp("warm")
    run_case(load_case(ROOT / "cases" / "still_tank.yaml", {
        "fluid.spacing": 0.05, "time.end": 0.002, "output.dir": str(out)}), progress=False)


@pytest.fixture
def tanks(tmp_path, monkeypatch):
    """Two copies of cases/still_tank.yaml (tank_a, tank_b) in tmp_path, the current folder."""
    monkeypatch.chdir(tmp_path)
    text = (ROOT / "cases" / "still_tank.yaml").read_text()
    for name in ("tank_a", "tank_b"):
        (tmp_path / f"{name}.yaml").write_text(text.replace("name: still_tank", f"name: {name}"))
    return tmp_path


def _write(path: Path, data) -> Path:
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def _table(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_a_sweep_runs_on_a_local_cluster_and_restarts(tanks):
    sweep = _write(tanks / "tiny.yaml", {
        "name": "tiny", "cases": ["tank_a.yaml", "tank_b.yaml"],
        "parameters": {"gravity": [9.81]},  # one value: not in the folders' names
        "set": {"time.end": 0.02}})
    result = runner.invoke(app, ["sweep", str(sweep), "--set", "fluid.spacing=0.05"])
    assert result.exit_code == 0, result.output
    out = tanks / "runs" / "tiny"
    rows = _table(out / "sweep.csv")
    assert [r["run"] for r in rows] == ["tank_a", "tank_b"]
    for r in rows:
        assert r["status"] == "ok" and r["reused"] == "False" and r["gravity"] == "9.81"
        assert int(r["steps"]) > 0 and int(r["particles"]) == int(r["n_fluid"]) + int(
            r["n_boundary"]) and float(r["wall_time_s"]) > 0 and r["spacing"] == "0.05"
        case = yaml.safe_load((out / r["run"] / "case.yaml").read_text())
        assert case["time"]["end"] == 0.02 and case["fluid"]["spacing"] == 0.05
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["n_ran"] == 2 and meta["n_failed"] == 0 and meta["cluster"]["local"]
    assert meta["wall_time_s"] > 0 and meta["run_wall_time_sum_s"] == pytest.approx(
        sum(float(r["wall_time_s"]) for r in rows))
    assert (out / "sweep.nc").exists()
    stamp = (out / "tank_a" / "summary.json").stat().st_mtime_ns

    again = runner.invoke(app, ["sweep", str(sweep), "--set", "fluid.spacing=0.05"])
    assert again.exit_code == 0, again.output
    assert "2 runs, 0 to run, 2 reused" in again.output and "dask:" not in again.output
    assert (out / "tank_a" / "summary.json").stat().st_mtime_ns == stamp
    assert [r["reused"] for r in _table(out / "sweep.csv")] == ["True", "True"]
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["n_ran"] == 0 and [i["n_ran"] for i in meta["invocations"]] == [2, 0]

    # another resolved case in the same folder is not the finished run
    from csph_cli.workflows.sweep import finished_summary
    from csph_cli.workflows.sweep_plan import plan_sweep

    plan = plan_sweep(sweep, {"fluid.spacing": 0.05})
    assert finished_summary(out / "tank_a", plan.runs[0].case_data)["status"] == "ok"
    other = plan_sweep(sweep, {"fluid.spacing": 0.05, "sph.alpha": 0.02})
    assert finished_summary(out / "tank_a", other.runs[0].case_data) is None


def test_a_stopped_run_goes_on_from_its_checkpoint(tanks):
    """A run whose folder holds a checkpoint of the same case but no finished summary (the
    sweep was stopped mid-way) is resumed, not started again, and ends where a run from t = 0
    ends; a checkpoint of another case is not used."""
    sweep = _write(tanks / "ck.yaml", {
        "name": "ck", "cases": ["tank_a.yaml"],
        "set": {"fluid.spacing": 0.05, "time.end": 0.05, "output.checkpoint_every": 0.02}})
    assert runner.invoke(app, ["sweep", str(sweep)]).exit_code == 0
    run_dir = tanks / "runs" / "ck" / "tank_a"
    fresh = json.loads((run_dir / "summary.json").read_text())
    assert fresh["resumed_from_t"] is None
    (run_dir / "summary.json").unlink()  # as if stopped after its last checkpoint (t = 0.04)

    again = runner.invoke(app, ["sweep", str(sweep)])
    assert again.exit_code == 0, again.output
    assert "1 to run (1 from their checkpoints), 0 reused" in again.output
    resumed = json.loads((run_dir / "summary.json").read_text())
    assert resumed["resumed_from_t"] == pytest.approx(0.04, abs=2e-3)
    assert resumed["status"] == "ok" and resumed["steps"] == fresh["steps"]
    assert resumed["t_end"] == fresh["t_end"]
    # the work done, not the wall time (timing on a shared machine is noise): a resumed run
    # steps only from its checkpoint on
    assert fresh["steps_run"] == fresh["steps"]
    assert 0 < resumed["steps_run"] < fresh["steps_run"]
    meta = json.loads((tanks / "runs" / "ck" / "sweep.json").read_text())
    assert meta["runs"][0]["resumed"] is True

    from csph_cli.workflows.sweep import resumable
    from csph_cli.workflows.sweep_plan import plan_sweep

    other = plan_sweep(sweep, {"sph.alpha": 0.02})
    assert not resumable(run_dir, other.runs[0].case_data)


def test_a_key_csph_gained_since_a_run_was_written_does_not_make_it_a_stranger(tanks):
    """A case.yaml written before csph had a key (the key absent) is the planned case where the
    plan holds that key's default, and another case where it holds anything else."""
    from csph_cli.case import resolved_yaml
    from csph_cli.workflows.sweep_plan import plan_sweep, same_case

    sweep = _write(tanks / "gain.yaml", {"name": "gain", "cases": ["tank_a.yaml"]})
    plan = plan_sweep(sweep, {"fluid.spacing": 0.05})
    written = yaml.safe_load(resolved_yaml(plan.runs[0].case))
    assert written["output"]["checkpoint_every"] == 0.0
    del written["output"]["checkpoint_every"]  # as if the key came after the run
    path = _write(tanks / "case.yaml", written)
    assert same_case(path, plan.runs[0].case_data)
    other = plan_sweep(sweep, {"fluid.spacing": 0.05, "output.checkpoint_every": 0.5})
    assert not same_case(path, other.runs[0].case_data)
    changed = plan_sweep(sweep, {"fluid.spacing": 0.06})
    assert not same_case(path, changed.runs[0].case_data)


def test_a_run_from_before_a_key_is_matched_by_what_it_did_then(tanks):
    """A flap flume's case.yaml from before `absorption_q` (its absorber had Q = 2) is not
    today's default (Q = 0.7), and is the case that asks for Q = 2."""
    from csph_cli.case import resolved_yaml
    from csph_cli.workflows.sweep_plan import plan_sweep, same_case

    (tanks / "flap.yaml").write_text((ROOT / "cases" / "paper" / "zhang2001.yaml").read_text())
    sweep = _write(tanks / "flap_sweep.yaml", {
        "name": "flap", "cases": ["flap.yaml"],
        "set": {"fluid.spacing": 0.05, "geometry.wavemaker.absorption": "active"}})
    today = plan_sweep(sweep, {})
    written = yaml.safe_load(resolved_yaml(today.runs[0].case))
    del written["geometry"]["wavemaker"]["absorption_q"]
    path = _write(tanks / "case.yaml", written)
    assert not same_case(path, today.runs[0].case_data)
    then = plan_sweep(sweep, {"geometry.wavemaker.absorption_q": 2.0})
    assert same_case(path, then.runs[0].case_data)


def test_a_failing_run_does_not_stop_the_other(tanks):
    """A density range far tighter than the hydrostatic start stops its run at the first step
    (unstable); the run beside it finishes. On a cluster of our own, through --scheduler."""
    from distributed import LocalCluster

    sweep = _write(tanks / "mixed.yaml", {
        "name": "mixed", "cases": ["tank_a.yaml"],
        "parameters": {"sph.density_range": [[0.5, 1.5], [0.999, 1.001]]},
        "set": {"fluid.spacing": 0.05, "time.end": 0.02, "sph.out_of_range": "stop"}})
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        result = runner.invoke(app, ["sweep", str(sweep), "--scheduler",
                                     cluster.scheduler_address, "--out", "sw"])
    assert result.exit_code == 3, result.output
    assert "Traceback" not in result.output
    assert "failed tank_a__sph.density_range=0.999,1.001: density far from rho0" in result.output
    assert "diagnosis: {'what': 'density far from rho0'" in result.output
    rows = {r["run"]: r for r in _table(tanks / "sw" / "sweep.csv")}
    good, bad = rows["tank_a__sph.density_range=0.5,1.5"], rows[
        "tank_a__sph.density_range=0.999,1.001"]
    assert good["status"] == "ok" and good["t_end"] == "0.02"
    assert bad["status"] == "density far from rho0" and int(bad["steps"]) <= 2
    assert bad["sph.density_range"] == "[0.999, 1.001]" and bad["diagnosis.particle.id"] != ""
    meta = json.loads((tanks / "sw" / "sweep.json").read_text())
    assert meta["n_failed"] == 1 and not meta["cluster"]["local"]

    from csph_cli.workflows.compare import expand_run_dirs

    said = []
    assert expand_run_dirs([tanks / "sw"], said.append) == [tanks / "sw" / good["run"]]
    assert "leaving out 1" in said[0]


@pytest.mark.parametrize("data, args, words", [
    ({"name": "x", "case": ["tank_a.yaml"]}, [], ["x.yaml: case: unknown key", "allowed: name"]),
    ({"name": "x", "cases": ["tank_a.yaml"], "parameters": {"sph.schem": ["paper"]}}, [],
     ["override sph.schem: unknown key", "allowed: scheme"]),
    ({"name": "x", "cases": ["tank_a.yaml"], "parameters": {"sph.scheme": "paper"}}, [],
     ["parameters.sph.scheme: must be a list of values", "[paper, modern]"]),
    ({"name": "x", "cases": ["tank_a.yaml"], "parameters": {"fluid.spacing": [0.05, -1]}}, [],
     ["fluid.spacing: must be > 0"]),
    ({"name": "x", "cases": ["nope.yaml"]}, [], ["cases: nope.yaml: file not found"]),
    ({"name": "x", "cases": ["tank_a.yaml"], "parameters": {"fluid.spacing": [0.05]}},
     ["--set", "fluid.spacing=0.1"], ["--set fluid.spacing: the sweep varies it"]),
])
def test_a_bad_sweep_fails_in_one_line_before_anything_runs(tanks, data, args, words):
    result = runner.invoke(app, ["sweep", str(_write(tanks / "x.yaml", data)), *args])
    text = result.output.strip()
    assert result.exit_code == 2, text
    assert "Traceback" not in text and len(text.splitlines()) == 1, text
    for w in words:
        assert w in text, text
    assert not (tanks / "runs").exists()


def test_the_local_cluster_workers_run_without_dask_s_profiler():
    """The workers inherit the quiet settings: no 10 ms stack sampling beside a run, the event
    loop ticking once a second (csph_cli/workflows/sweep.py, LOCAL_CLUSTER_CONFIG)."""
    import dask

    from csph_cli.workflows.sweep import connect

    def settings():
        return (dask.config.get("distributed.worker.profile.enabled"),
                dask.config.get("distributed.admin.tick.interval"))

    with connect(None, 1, 1) as (client, info):
        seen = list(client.run(settings).values())
    assert info.local and info.workers == 1
    assert seen == [(False, "1s")]


def test_a_run_on_a_worker_writes_its_files_under_a_local_lock():
    """Inside a worker xarray would take a cluster-wide lock for every variable of every
    gauges.nc rewrite; the run's context gives it a process lock (local_file_locks)."""
    from csph_cli.workflows.sweep import connect

    def schedulers():
        from xarray.backends.locks import get_dask_scheduler

        from csph_cli.workflows.sweep import local_file_locks

        plain = get_dask_scheduler()
        with local_file_locks():
            inside = get_dask_scheduler()
        return plain, inside

    with connect(None, 1, 1) as (client, _):
        assert client.submit(schedulers, pure=False).result() == ("distributed", "threaded")


@pytest.mark.parametrize("sweep_file", sorted(Path(__file__).parent.parent.glob("sweeps/*.yaml")),
                         ids=lambda p: p.name)
def test_every_sweep_file_of_the_repository_plans(sweep_file, monkeypatch):
    """Each study the docs point to resolves and validates run by run (its scenes built once) at
    a coarse spacing, so a key renamed in the schema cannot leave a study that fails to start."""
    from csph_cli.workflows.sweep_plan import plan_sweep
    monkeypatch.chdir(sweep_file.parent.parent)  # case paths are relative to the repository
    plan = plan_sweep(sweep_file, {"fluid.spacing": 0.05})
    assert plan.runs

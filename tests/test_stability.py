"""The stability watch and the energy budget on scenes with known answers."""

import numpy as np
import pytest
from conftest import flume_dict, tank_dict

from csph_cli.assemble import build_model
from csph_cli.callbacks import EnergyMonitor, StabilityWatch
from csph_cli.case import case_from_dict
from csph_cli.model.state import FLUID, ID, KIND, RETIRED, W, Z
from csph_cli.runner import run_case
from csph_cli.scene import build_scene
from csph_cli.simulation import Simulation
from csph_cli.stability import energy_drift, verdict


def _setup(data):
    case = case_from_dict(data, "t")
    scene = build_scene(case)
    return case, scene, build_model(case, scene)


def test_a_particle_shot_through_the_bed_is_caught_as_a_leak():
    case, scene, model = _setup(tank_dict(spacing=0.05, end=0.02))
    watch = StabilityWatch(model, scene.segments)
    S = model.S
    fluid = np.flatnonzero(S[KIND] == FLUID)
    victim = fluid[np.argmin(S[Z, fluid])]
    victim_id = int(S[ID, victim])
    S[W, victim] = -400.0  # crosses the bed row within one step
    Simulation(model, 0.02, [watch]).run()
    assert victim_id in watch.leaked_ids
    assert S[KIND, np.flatnonzero(S[ID] == victim_id)[0]] == RETIRED
    assert watch.summary()["n_leaked"] >= 1


def test_closed_inviscid_sloshing_conserves_energy():
    """No viscosity, XSPH or Shepard filter: only the time integration can change E."""
    data = tank_dict(spacing=0.05, end=0.5)
    data["fluid"] = {"spacing": 0.05, "blocks": [{"x": [0.0, 0.5], "z": [0.0, 0.4]},
                                                 {"x": [0.5, 1.0], "z": [0.0, 0.2]}]}
    data["sph"] = {"alpha": 0.0, "xsph": 0.0, "shepard_every": 0}
    case, scene, model = _setup(data)
    energy = EnergyMonitor(model, 0.05)
    Simulation(model, 0.5, [energy]).run()
    a = np.asarray(energy.rows)
    total = a[:, 1:5].sum(axis=1)
    released = a[0, 2] - a[:, 2].min()
    assert a[:, 1].max() > 0.2 * released  # the water really moves
    assert abs(total[-1] - total[0]) < 0.05 * released
    assert energy_drift(energy.rows) == pytest.approx(0.0, abs=0.05)


def test_the_paddle_does_positive_work_and_the_budget_closes(tmp_path):
    data = flume_dict(spacing=0.05, end=2.0)
    data["output"] = {}
    data["gauges"] = None
    result = run_case(case_from_dict({k: v for k, v in data.items() if v is not None}, "t"),
                      out_dir=tmp_path / "w", progress=False, energy_every=0.1)
    work = result.summary["paddle_work"]
    assert work > 0
    a = np.asarray(result.energy)
    gained = a[-1, 1:5].sum() - a[0, 1:5].sum()
    # the fluid keeps most of what the paddle put in; the rest is dissipated, none is created
    assert -0.5 * work < gained - work < 0.05 * work


def test_verdicts():
    assert verdict({"status": "ok", "n_leaked": 0}) == "stable"
    assert verdict({"status": "ok", "n_leaked": 3}).startswith("leaks")
    assert verdict({"status": "density far from rho0", "n_leaked": 0}).startswith("unstable")

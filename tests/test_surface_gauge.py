"""The surface gauge (model/probes.surface_level) reads the water's depth in its column: on the
initial lattice the top of the top row of cells, beside a wall as far from it, under both
schemes' walls; and the same depth however the particles under the surface are arranged."""

import numpy as np
import pytest
from conftest import tank_dict

from csph_cli.case import case_from_dict
from csph_cli.model import state as st
from csph_cli.run.assemble import build_model
from csph_cli.scene import build_scene


def _tank(scheme, dx, depth):
    case = case_from_dict(tank_dict(spacing=dx, depth=depth, sph={"scheme": scheme}),
                          source="test")
    return build_model(case, build_scene(case))


def _levels(model, xs, dx):
    sample = model.gauge_sampler(xs, [dx] * len(xs), ["surface"] * len(xs), 1.2, 0.25 * dx)
    return sample()[:, 0]


@pytest.mark.parametrize("scheme", ["paper", "modern"])
@pytest.mark.parametrize("dx", [0.05, 0.04])
def test_on_the_lattice_the_gauge_reads_the_still_level_beside_a_wall_as_far_from_it(scheme, dx):
    """x from mid-tank to one spacing from the side wall, where the kernel is cut by it
    (Lennard-Jones walls leave the fluid's kernel sum there at its plateau, well below 1)."""
    depth = 0.4
    xs = [0.5, 0.5 + 0.25 * dx, 0.3, 2.2 * dx, dx, 1.0 - dx]
    levels = _levels(_tank(scheme, dx, depth), xs, dx)
    assert np.max(np.abs(levels - depth)) < 0.01 * dx, (levels - depth) / dx


def test_the_reading_does_not_depend_on_how_the_top_rows_are_arranged():
    """The top two rows stirred up and down by up to a third of a spacing (the same water):
    the depth read moves by less than 0.01 dx."""
    dx, depth = 0.04, 0.4
    model = _tank("modern", dx, depth)
    xs = [0.3, 0.5, 0.7]
    before = _levels(model, xs, dx)
    S = model.S
    top = np.flatnonzero((S[st.KIND] == st.FLUID) & (S[st.Z] > depth - 2 * dx))
    rng = np.random.default_rng(3)
    S[st.Z, top] += rng.uniform(-1.0 / 3.0, 1.0 / 3.0, top.size) * dx
    model.sort()
    after = _levels(model, xs, dx)
    assert np.max(np.abs(after - before)) < 0.01 * dx, (after - before) / dx


def test_a_dry_column_reads_nothing():
    dx = 0.05
    model = _tank("modern", dx, 0.4)
    assert np.isnan(model.gauge_sampler([0.5], [0.6], ["surface"], 1.2, 0.25 * dx)()[0, 0])


def test_the_threshold_method_reads_the_lattice_half_a_spacing_above_its_top_row():
    """On the initial lattice the wet fraction falls through 1/2 at the top of the top row of
    cells, as the column's depth reads it."""
    dx, depth = 0.04, 0.4
    model = _tank("modern", dx, depth)
    xs = [0.3, 0.5 + 0.25 * dx]
    level = model.gauge_sampler(xs, [dx] * 2, ["surface_threshold"] * 2, 1.2, 0.25 * dx)()[:, 0]
    assert np.max(np.abs(level - depth)) < 0.05 * dx, (level - depth) / dx


def test_a_standing_start_carries_its_energy_and_both_methods_read_its_height(tmp_path,
                                                                              monkeypatch):
    """initial_wave.form standing: all the wave's energy kinetic at the start, rho g a^2 / 4 per
    unit area; at the first peak (a quarter period on) the two methods read the row's first
    harmonic within a few per cent of the energy's amplitude, the depth below it and the
    threshold above (at dx 0.02 -1.3 % and +1.0 %: docs/verification/surface_gauge.md)."""
    from csph_cli.workflows.validate import surface_gauge as sg

    monkeypatch.setattr(sg, "DEPTH", 0.32)  # eight rows at dx 0.04
    monkeypatch.setattr(sg, "PERIODS", 1)
    result = sg.run_surface_gauge(tmp_path, spacing=0.04, echo=lambda *a: None)
    assert abs(result["energy_amplitude_start"] / (0.5 * sg.HEIGHT) - 1.0) < 0.005
    depth = result["methods"]["depth"]["height_ratio"]["value"]
    threshold = result["methods"]["threshold"]["height_ratio"]["value"]
    assert 0.95 < depth < 1.0 < threshold < 1.03, (depth, threshold)
    assert result["methods"]["depth"]["mean_level_drift_dx"]["value"] < 0.02

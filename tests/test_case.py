"""Tests of csph_cli.case: YAML case files -> validated Case, one-line CaseError messages."""

from __future__ import annotations

import copy

import pytest

from csph_cli.case import Case, CaseError, case_from_dict, load_case, resolved_yaml

FULL = """\
name: zhang2001
gravity: 9.81
fluid:
  spacing: 0.02
  depth: 0.65
  blocks: [{x: [0.0, 0.6], z: [0.0, 0.6]}]
  density: 1000.0
geometry:
  walls:
    - [[0.0, 1.0], [0.0, 0.0], [5.4, 0.0], [5.4, 1.0]]
  wavemaker:
    type: flap
    x: 0.0
    hinge_z: 0.0
    top_z: 1.0
    period: 1.4
    height: 0.09
    stroke: null
    ramp: 2.8
  breakwater:
    toe_x: 5.4
    slope: 1:2
    crest_z: 0.75
sph:
  h_factor: 1.3
  sound_speed_factor: 12
  gamma: 7
  alpha: 0.01
  beta: 0.0
  xsph: 0.5
  shepard_every: 30
  lj: {n1: 12, n2: 4, D: null}
  cfl: 0.3
time:
  end: 14.0
output:
  dir: null
  frames_every: 0.0
gauges:
  every: 0.01
  points:
    - {name: eta_wall, kind: surface, x: 5.3}
    - {name: node1, kind: velocity, x: 4.71, z: 0.25}
    - {name: p_bed, kind: pressure, x: 2.0, z: 0.02}
"""

MINIMAL = """\
name: mini
fluid: {spacing: 0.05, depth: 0.5}
geometry:
  walls: [[[0, 1], [0, 0], [4, 0], [4, 1]]]
  wavemaker: {type: piston, x: 0.1, top_z: 1.0, period: 2.0, stroke: 0.1}
time: {end: 3}
"""


def minimal_dict() -> dict:
    return {
        "name": "mini",
        "fluid": {"spacing": 0.05, "depth": 0.5},
        "geometry": {"walls": [[[0, 1], [0, 0], [4, 0], [4, 1]]]},
        "time": {"end": 3.0},
    }


def write(tmp_path, text: str, name: str = "x.yaml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def error_of(fn, *args, **kwargs) -> str:
    """Message of the CaseError raised by fn; it must be one line."""
    with pytest.raises(CaseError) as info:
        fn(*args, **kwargs)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


def dict_error(data: dict) -> str:
    msg = error_of(case_from_dict, data, "c.yaml")
    assert msg.startswith("c.yaml: ")
    return msg


def file_error(tmp_path, text: str, **kwargs) -> str:
    path = write(tmp_path, text)
    msg = error_of(load_case, path, **kwargs)
    assert msg.startswith(path + ": ")
    return msg


# ---------------------------------------------------------------- valid cases and round-trips

def test_full_example_loads_and_round_trips(tmp_path):
    case = load_case(write(tmp_path, FULL))
    assert case.geometry.wavemaker.type == "flap"
    assert case.geometry.breakwater.slope == "1:2"
    assert [g.name for g in case.gauges.points] == ["eta_wall", "node1", "p_bed"]
    text = resolved_yaml(case)
    assert load_case(write(tmp_path, text, "r.yaml")) == case
    assert case_from_dict(case.model_dump()) == case


def test_minimal_fills_defaults_and_round_trips(tmp_path):
    case = load_case(write(tmp_path, MINIMAL))
    # no sph section: the modern preset (docs/notes/2026-12-fidelity.md), every value filled in
    assert case.sph.scheme == "modern" and case.sph.kernel == "wendland"
    assert case.sph.boundary == "mdbc" and case.sph.boundary_layers == 4
    assert case.sph.alpha == 0.01 and case.sph.shepard_every == 0
    assert case.sph.lj.n1 == 12 and case.sph.lj.D is None
    paper = load_case(write(tmp_path, MINIMAL + "sph: {scheme: paper}\n", "p.yaml"))
    assert paper.sph.shepard_every == 30 and paper.sph.kernel == "cubic" and paper.sph.is_paper
    assert case.gravity == 9.81 and case.fluid.density == 1000.0
    assert case.geometry.wavemaker.ramp == 2 * 2.0
    assert case.output.dir is None and case.gauges is None
    text = resolved_yaml(case)
    assert "ramp: 4.0" in text and "alpha: 0.01" in text
    assert load_case(write(tmp_path, text, "r.yaml")) == case


@pytest.mark.parametrize(("slope", "angle"), [("1:2", 63.43), ("2:1", 26.57),
                                              ("vertical", 90.0), ("30", 30.0)])
def test_unquoted_slope_is_not_sexagesimal(tmp_path, slope, angle):
    text = FULL.replace("slope: 1:2", f"slope: {slope}")
    case = load_case(write(tmp_path, text))
    assert case.geometry.breakwater.face_angle_deg == pytest.approx(angle, abs=0.005)
    again = load_case(write(tmp_path, resolved_yaml(case), "r.yaml"))
    assert again == case


def test_numbers_in_scientific_notation_are_numbers(tmp_path):
    """YAML 1.1 reads 1e-6 (no decimal point) and 1.5e1 (no exponent sign) as strings; a case
    file reads them as YAML 1.2 does, as numbers."""
    text = (MINIMAL.replace("time: {end: 3}", "time: {end: 1.5e1}")
            + "sph: {scheme: modern, nu: 1e-6, cfl: 3E-1}\n")
    case = load_case(write(tmp_path, text))
    assert case.time.end == 15.0
    assert case.sph.nu == 1e-6 and case.sph.cfl == pytest.approx(0.3)


def test_int_slope_from_plain_yaml_is_degrees():
    data = minimal_dict()
    data["geometry"]["breakwater"] = {"toe_x": 3.0, "slope": 62, "crest_z": 0.7}
    assert case_from_dict(data).geometry.breakwater.face_angle_deg == 62.0


@pytest.mark.parametrize("slope", ["steep", "1:0", "a:b", 0, 95, True])
def test_bad_slope(slope):
    data = minimal_dict()
    data["geometry"]["breakwater"] = {"toe_x": 3.0, "slope": slope, "crest_z": 0.7}
    msg = dict_error(data)
    assert "geometry.breakwater.slope:" in msg and "allowed: 'vertical', 'a:b'" in msg


def test_blocks_alone_are_enough_and_tuples_work():
    data = minimal_dict()
    data["fluid"] = {"spacing": 0.05, "blocks": [{"x": (0.0, 1.0), "z": (0.0, 0.5)}]}
    assert case_from_dict(data).fluid.blocks[0].x == [0.0, 1.0]


# ---------------------------------------------------------------- one-line errors

def test_unknown_key_top_level_and_nested():
    data = minimal_dict()
    data["colour"] = "blue"
    msg = dict_error(data)
    assert msg.startswith("c.yaml: colour: unknown key; allowed: name, gravity, fluid")
    data = minimal_dict()
    data["sph"] = {"foo": 1}
    assert dict_error(data) == (
        "c.yaml: sph.foo: unknown key; allowed: scheme, kernel, h_factor, sound_speed_factor, "
        "gamma, viscosity, alpha, beta, wall_viscosity, nu, xsph, shepard_every, shepard_form, "
        "boundary, paddle_boundary, mdbc_guard, mdbc_velocity, boundary_layers, lj, "
        "density_diffusion, bed_layer, integrator, shifting, cfl, out_of_range, density_range")
    data = minimal_dict()
    data["sph"] = {"lj": {"n3": 1}}
    assert dict_error(data) == "c.yaml: sph.lj.n3: unknown key; allowed: n1, n2, D"


@pytest.mark.parametrize("bad", ["0.02", True])
def test_spacing_wrong_type(bad):
    data = minimal_dict()
    data["fluid"]["spacing"] = bad
    assert dict_error(data) == f"c.yaml: fluid.spacing: must be a number (got {bad!r})"


def test_negative_spacing(tmp_path):
    msg = file_error(tmp_path, MINIMAL.replace("spacing: 0.05", "spacing: -0.1"))
    assert msg.endswith("x.yaml: fluid.spacing: must be > 0 (got -0.1)")


def test_range_names_both_bounds():
    data = minimal_dict()
    data["sph"] = {"h_factor": 5}
    assert dict_error(data) == "c.yaml: sph.h_factor: must be <= 3 (got 5); allowed: 0.5 to 3"


def test_missing_required_section():
    data = minimal_dict()
    del data["time"]
    assert dict_error(data) == "c.yaml: time: required key missing"


def test_literal_lists_allowed_values():
    data = minimal_dict()
    data["geometry"]["wavemaker"] = {"type": "hinge", "x": 0, "top_z": 1, "period": 1,
                                     "height": 0.1}
    msg = dict_error(data)
    assert msg.startswith("c.yaml: geometry.wavemaker.type: not an allowed value (got 'hinge')")
    assert "allowed: 'flap' or 'piston'" in msg


def test_empty_file(tmp_path):
    msg = file_error(tmp_path, "# nothing here\n")
    assert msg.endswith(": empty file; a case needs at least name, fluid, geometry, time")


def test_not_yaml(tmp_path):
    msg = file_error(tmp_path, "name: [unclosed\n")
    assert ": not valid YAML (line " in msg


def test_duplicate_yaml_key(tmp_path):
    assert "duplicate key 'name'" in file_error(tmp_path, MINIMAL + "name: again\n")


def test_top_level_list(tmp_path):
    assert ": top level must be a mapping" in file_error(tmp_path, "- a\n- b\n")


def test_file_not_found(tmp_path):
    path = str(tmp_path / "nope.yaml")
    assert error_of(load_case, path) == f"{path}: file not found"


def test_bad_case_name():
    data = minimal_dict()
    data["name"] = "my case/1"
    assert dict_error(data).startswith("c.yaml: name: not usable as a folder name")


def gauges_case(points: list) -> dict:
    data = minimal_dict()
    data["gauges"] = {"every": 0.01, "points": points}
    return data


def test_duplicate_gauge_names():
    msg = dict_error(gauges_case([{"name": "g", "kind": "surface", "x": 1.0},
                                  {"name": "g", "kind": "surface", "x": 2.0}]))
    assert msg.startswith("c.yaml: gauges.points.1.name: duplicate gauge name (got 'g')")


def test_velocity_gauge_needs_z_and_surface_forbids_it():
    msg = dict_error(gauges_case([{"name": "v", "kind": "velocity", "x": 1.0}]))
    assert msg == "c.yaml: gauges.points.0.z: required for velocity gauges"
    msg = dict_error(gauges_case([{"name": "s", "kind": "surface", "x": 1.0, "z": 0.1}]))
    assert msg.startswith("c.yaml: gauges.points.0.z: not used by surface gauges (got 0.1)")


def test_a_surface_method_only_on_surface_gauges_and_one_of_two():
    msg = dict_error(gauges_case([{"name": "v", "kind": "velocity", "x": 1.0, "z": 0.1,
                                   "method": "threshold"}]))
    assert msg.startswith("c.yaml: gauges.points.0.method: not used by velocity gauges "
                          "(got 'threshold')"), msg
    msg = dict_error(gauges_case([{"name": "s", "kind": "surface", "x": 1.0,
                                   "method": "crossing"}]))
    assert msg.startswith("c.yaml: gauges.points.0.method:"), msg
    assert "depth" in msg and "threshold" in msg, msg


def test_both_height_and_stroke(tmp_path):
    msg = file_error(tmp_path, MINIMAL.replace("stroke: 0.1", "stroke: 0.1, height: 0.05"))
    assert "geometry.wavemaker: exactly one of height or stroke must be given" in msg


def test_block_order_and_top_z():
    data = minimal_dict()
    data["fluid"]["blocks"] = [{"x": [1.0, 0.0], "z": [0.0, 0.5]}]
    assert dict_error(data).startswith("c.yaml: fluid.blocks.0.x: must be [lo, hi] with lo < hi")
    data = minimal_dict()
    data["geometry"]["wavemaker"] = {"type": "flap", "x": 0, "hinge_z": 0.5, "top_z": 0.2,
                                     "period": 1, "height": 0.1}
    assert dict_error(data).startswith("c.yaml: geometry.wavemaker.top_z: must be > hinge_z")


def test_several_errors_report_first_and_count():
    data = minimal_dict()
    data["fluid"]["spacing"] = -1
    data["time"]["end"] = -1
    assert dict_error(data).endswith("(got -1) (+1 more)")


# ---------------------------------------------------------------- overrides

def test_overrides_apply(tmp_path):
    path = write(tmp_path, MINIMAL)
    case = load_case(path, {"fluid.spacing": 0.04, "time.end": 3.5, "output.dir": "x",
                            "sph.lj.D": 2.0})
    assert case.fluid.spacing == 0.04 and case.time.end == 3.5
    assert case.output.dir == "x" and case.sph.lj.D == 2.0
    assert load_case(path).fluid.spacing == 0.05  # the file itself is untouched


def test_override_errors(tmp_path):
    msg = file_error(tmp_path, MINIMAL, overrides={"fluid.spacingg": 0.04})
    assert msg.endswith(": override fluid.spacingg: unknown key; allowed: spacing, depth, "
                        "blocks, density, jitter, settle")
    msg = file_error(tmp_path, MINIMAL, overrides={"fluid.spacing": "fine"})
    assert msg.endswith(": fluid.spacing: must be a number (got 'fine')")


def test_resolved_yaml_round_trips_every_field(tmp_path):
    case = load_case(write(tmp_path, FULL))
    data = copy.deepcopy(case.model_dump())
    assert Case.model_validate(data) == case
    again = load_case(write(tmp_path, resolved_yaml(case), "r.yaml"))
    assert again.model_dump() == case.model_dump()


def test_a_stored_case_without_a_newer_key_reads_as_what_csph_did_then():
    """case/history.py: a case.yaml from before `absorption_q` ran with Q = 2 (today's default
    is 0.7), one from before `paddle_boundary` had the paddle as the walls; a key whose parent is
    absent (no wavemaker) is not made up, and a key that is there is kept."""
    from csph_cli.case.history import with_before_keys

    stored = {"sph": {"scheme": "modern"}, "geometry": {"wavemaker": {"type": "flap"}}}
    filled = with_before_keys(stored)
    assert filled["geometry"]["wavemaker"]["absorption_q"] == 2.0
    assert filled["sph"]["paddle_boundary"] == "same" and filled["sph"]["shepard_form"] == "plain"
    assert filled["sph"]["mdbc_guard"] == 0.0
    assert "absorption_q" not in stored["geometry"]["wavemaker"]  # a copy
    assert "wavemaker" not in with_before_keys({"sph": {}, "geometry": {}})["geometry"]
    kept = with_before_keys({"sph": {"shepard_form": "hydrostatic"}})
    assert kept["sph"]["shepard_form"] == "hydrostatic"


@pytest.mark.parametrize("scheme,q", [("modern", 0.7), ("paper", 1.0)])
def test_the_absorbers_q_left_out_is_the_schemes(scheme, q):
    """geometry.wavemaker.absorption_q left out: 0.7 under the modern scheme, 1.0 under the
    paper's (whose paddle wanders 14 % of its stroke at 0.7); given, it is kept."""
    from csph_cli.case import case_from_dict

    def case(**wm):
        return case_from_dict({
            "name": "q", "fluid": {"spacing": 0.05, "depth": 0.3}, "time": {"end": 1.0},
            "sph": {"scheme": scheme},
            "geometry": {"walls": [[[0.0, 0.6], [0.0, 0.0], [5.0, 0.0], [5.0, 0.6]]],
                         "wavemaker": {"type": "piston", "x": 0.0, "top_z": 0.6,
                                       "period": 2.0, "height": 0.02, "absorption": "active",
                                       **wm}}})
    assert case().geometry.wavemaker.absorption_q == q
    assert case(absorption_q=2.5).geometry.wavemaker.absorption_q == 2.5

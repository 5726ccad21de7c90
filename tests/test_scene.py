"""Tests of csph_cli.scene: boundary rows, the wet lattice and the geometric errors.

Expected counts are worked out from the rules in layout.py's docstring: a square lattice of
spacing dx aligned with the paddle (or the leftmost wall) in x and with z = 0; a node is filled
when its dx-square cell lies below the still level (or inside a block) and kept when it is at
least GAP = 0.9 dx from every boundary line, in front of the paddle and outside the breakwater.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from csph_cli.case import case_from_dict
from csph_cli.scene import SceneError, build_scene

GAP = 0.9
TANK = [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]


def tank_case(spacing=0.05, depth=0.5, walls=None, blocks=None, gauges=None):
    fluid = {"spacing": spacing}
    if depth is not None:
        fluid["depth"] = depth
    if blocks is not None:
        fluid["blocks"] = blocks
    d = {"name": "t", "fluid": fluid, "geometry": {"walls": [walls or TANK]},
         "time": {"end": 1.0}, "sph": {"scheme": "paper"}}  # the paper's single wall row
    if gauges is not None:
        d["gauges"] = {"points": gauges}
    return case_from_dict(d)


TOE, CREST, DEPTH, BACK = 1.5, 0.5, 0.3, 3.0


def flume_case(slope, spacing=0.02, wm_x=0.0, gauges=None):
    d = {"name": "b", "fluid": {"spacing": spacing, "depth": DEPTH},
         "geometry": {"walls": [[[-0.1, 0.0], [BACK, 0.0]]],
                      "wavemaker": {"type": "flap", "x": wm_x, "top_z": 0.6, "period": 1.5,
                                    "height": 0.03},
                      "breakwater": {"toe_x": TOE, "slope": slope, "crest_z": CREST}},
         "time": {"end": 1.0}, "sph": {"scheme": "paper"}}
    if gauges is not None:
        d["gauges"] = {"points": gauges}
    return case_from_dict(d)


def seg_distance(px, pz, segs):
    """Distance from points to a list of segments (x1, z1, x2, z2), written here afresh."""
    px, pz = np.asarray(px, float), np.asarray(pz, float)
    best = np.full(px.shape, np.inf)
    for x1, z1, x2, z2 in segs:
        ex, ez = x2 - x1, z2 - z1
        t = np.clip(((px - x1) * ex + (pz - z1) * ez) / (ex * ex + ez * ez), 0.0, 1.0)
        best = np.minimum(best, np.hypot(px - x1 - t * ex, pz - z1 - t * ez))
    return best


def polyline(points):
    return [(*points[i], *points[i + 1]) for i in range(len(points) - 1)]


def cot(slope):
    return {"vertical": 0.0, "1:2": 0.5, "2:1": 2.0}[slope]


def face_x(slope, z):
    return TOE + cot(slope) * z


def solid_interior(slope, x, z):
    """Strictly inside the breakwater solid (toe, face, crest, back at x = BACK, bed)."""
    return (z > 1e-12) & (z < CREST - 1e-12) & (x > face_x(slope, z) + 1e-12) & (x < BACK)


def flume_lines(slope):
    top = face_x(slope, CREST)
    return [(-0.1, 0.0, BACK, 0.0), (0.0, 0.0, 0.0, 0.6),
            (TOE, 0.0, top, CREST), (top, CREST, BACK, CREST)]


# --------------------------------------------------------------------------- 1. still tank
def test_still_tank_fluid_count_and_gap():
    dx = 0.05
    s = build_scene(tank_case(dx, 0.5))
    # x nodes k dx in [0.9 dx, 1 - 0.9 dx]: k = 1..19; z nodes: j dx >= 0.9 dx and
    # j dx + dx / 2 <= 0.5: j = 1..9.  19 * 9 = 171.
    assert s.n_fluid == 171
    k = np.round(s.fluid_x / dx)
    j = np.round(s.fluid_z / dx)
    assert np.allclose(s.fluid_x, k * dx, atol=1e-12) and np.allclose(s.fluid_z, j * dx, atol=1e-12)
    assert set(zip(k.astype(int), j.astype(int), strict=True)) == {
        (a, b) for a in range(1, 20) for b in range(1, 10)}
    assert np.min(seg_distance(s.fluid_x, s.fluid_z, polyline(TANK))) >= GAP * dx - 1e-12
    assert s.still_level == 0.5 and np.all(s.fluid_surface == 0.5)
    assert s.wave_height == 0.0 and s.paddle.shape == (0, 2)


@pytest.mark.parametrize("dx,depth", [(0.04, 0.5), (0.03, 0.41), (0.025, 0.3)])
def test_still_tank_count_follows_the_rules(dx, depth):
    s = build_scene(tank_case(dx, depth))
    nx = sum(1 for i in range(-2, 60) if GAP * dx - 1e-12 <= i * dx <= 1.0 - GAP * dx + 1e-12)
    nz = sum(1 for j in range(-2, 60)
             if j * dx >= GAP * dx - 1e-12 and j * dx + 0.5 * dx <= depth + 1e-9 * dx)
    assert s.n_fluid == nx * nz


def test_still_tank_wall_particles():
    dx = 0.05
    s = build_scene(tank_case(dx, 0.5))
    b = s.fixed
    d = seg_distance(b[:, 0], b[:, 1], polyline(TANK))
    assert np.max(d) < 1e-12  # on the walls
    # 0.8 / dx + 1 per side wall, 1 / dx + 1 on the bed, two shared corners
    assert b.shape[0] == 17 + 21 + 17 - 2
    nn = np.hypot(b[:, None, 0] - b[None, :, 0], b[:, None, 1] - b[None, :, 1])
    np.fill_diagonal(nn, np.inf)
    assert np.allclose(nn.min(axis=1), dx, rtol=1e-9)
    # the walls are covered: no stretch longer than ~dx without a particle
    t = np.linspace(0, 1, 401)
    for x1, z1, x2, z2 in polyline(TANK):
        px, pz = x1 + t * (x2 - x1), z1 + t * (z2 - z1)
        gap = np.min(np.hypot(px[:, None] - b[None, :, 0], pz[:, None] - b[None, :, 1]), axis=1)
        assert np.max(gap) <= 0.5 * dx + 1e-12


def test_still_tank_box_contains_walls_with_margin():
    s = build_scene(tank_case(0.05, 0.5))
    xmin, xmax, zmin, zmax = s.box
    h = 1.3 * 0.05
    assert xmin <= -4 * h + 1e-12 and xmax >= 1 + 4 * h - 1e-12
    assert zmin <= -4 * h + 1e-12 and zmax >= 0.8 + 4 * h - 1e-12


# --------------------------------------------------------------------------- 2. breakwaters
SLOPES = ["vertical", "1:2", "2:1"]


@pytest.mark.parametrize("slope", SLOPES)
def test_flume_fluid_outside_solid_and_behind_nothing(slope):
    dx = 0.02
    s = build_scene(flume_case(slope, dx))
    x, z = s.fluid_x, s.fluid_z
    assert s.n_fluid > 500
    assert not np.any(solid_interior(slope, x, z))
    assert np.all(x > 0.0)  # in front of the paddle at x = 0
    assert np.all(x < face_x(slope, z))  # seaward of the face
    assert np.min(seg_distance(x, z, flume_lines(slope))) >= GAP * dx - 1e-12
    assert np.all(z + 0.5 * dx <= DEPTH + 1e-12)
    assert np.allclose(x / dx, np.round(x / dx), atol=1e-9)  # aligned with the paddle
    assert np.allclose(z / dx, np.round(z / dx), atol=1e-9)  # and with the bed


@pytest.mark.parametrize("slope", SLOPES)
def test_flume_fluid_fills_up_to_the_face(slope):
    """Every lattice row below still water is full from the paddle to GAP dx off the face."""
    dx = 0.02
    s = build_scene(flume_case(slope, dx))
    x, z = s.fluid_x, s.fluid_z
    rows = [j for j in range(1, 100) if j * dx + 0.5 * dx <= DEPTH + 1e-12]
    assert sorted(set(np.round(z / dx).astype(int))) == rows
    sin_a = 1.0 / math.hypot(1.0, cot(slope))
    for j in rows:
        zj = j * dx
        # largest lattice x with (face_x - x) sin(angle) >= GAP dx
        k_max = math.floor((face_x(slope, zj) - GAP * dx / sin_a) / dx + 1e-9)
        xr = np.sort(x[np.abs(z - zj) < 1e-9])
        assert np.allclose(xr, dx * np.arange(1, k_max + 1), atol=1e-9), (slope, zj)
    top = rows[-1] * dx
    if slope == "2:1":  # the wet region runs up the gentle slope, well beyond the toe
        assert x.max() > TOE + 0.8 * cot(slope) * top
        assert np.sum(x > TOE) > 50


@pytest.mark.parametrize("slope", SLOPES)
def test_flume_boundary_particles(slope):
    dx = 0.02
    s = build_scene(flume_case(slope, dx))
    b = s.fixed
    assert not np.any(solid_interior(slope, b[:, 0], b[:, 1]))
    # every fixed particle lies on a boundary line (bed, face or crest)
    lines = flume_lines(slope)
    fixed_lines = [lines[0], lines[2], lines[3]]
    assert np.max(seg_distance(b[:, 0], b[:, 1], fixed_lines)) < 1e-12
    # face and crest are covered every ~dx
    for x1, z1, x2, z2 in fixed_lines[1:]:
        t = np.linspace(0, 1, 200)
        px, pz = x1 + t * (x2 - x1), z1 + t * (z2 - z1)
        gap = np.min(np.hypot(px[:, None] - b[None, :, 0], pz[:, None] - b[None, :, 1]), axis=1)
        assert np.max(gap) <= 0.55 * dx, (slope, x1, z1)
    nn = np.hypot(b[:, None, 0] - b[None, :, 0], b[:, None, 1] - b[None, :, 1])
    np.fill_diagonal(nn, np.inf)
    assert nn.min() >= 0.5 * dx - 1e-12 and nn.min(axis=1).max() <= 1.1 * dx
    # the paddle: a row on x = 0 from the hinge (0) to the top (0.6), spacing dx; no wall
    # particle doubles it
    p = s.paddle
    assert np.allclose(p[:, 0], 0.0) and p[:, 1].min() == 0.0 and p[:, 1].max() == 0.6
    assert np.allclose(np.diff(np.sort(p[:, 1])), dx)
    assert np.min(np.hypot(b[:, None, 0] - p[None, :, 0], b[:, None, 1] - p[None, :, 1])) \
        >= 0.5 * dx
    assert s.wave_height == 0.03 and s.still_level == DEPTH


@pytest.mark.parametrize("slope", ["1:2", "2:1"])
def test_bed_level_on_sloped_face(slope):
    s = build_scene(flume_case(slope, 0.02))
    assert s.bed_level(0.7) == 0.0
    assert s.bed_level(TOE - 0.01) == 0.0
    for frac in (0.1, 0.35, 0.6, 0.95):
        x = TOE + frac * DEPTH * cot(slope)
        assert s.bed_level(x) == pytest.approx((x - TOE) / cot(slope), abs=1e-12)


def test_bed_level_vertical_is_the_bed():
    s = build_scene(flume_case("vertical", 0.02))
    assert s.bed_level(1.0) == 0.0 and s.bed_level(TOE - 1e-6) == 0.0


# --------------------------------------------------------------------------- 3. dam break
def test_block_only_case():
    dx = 0.05
    walls = [[0.0, 1.0], [0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
    s = build_scene(tank_case(dx, None, walls=walls, blocks=[{"x": [0.0, 0.6], "z": [0.0, 0.4]}]))
    x, z = s.fluid_x, s.fluid_z
    # x: k = 1..11 (cell inside [0, 0.6], >= 0.9 dx off the wall); z: j = 1..7
    assert s.n_fluid == 11 * 7
    assert np.all(x - 0.5 * dx >= -1e-12) and np.all(x + 0.5 * dx <= 0.6 + 1e-12)
    assert np.all(z + 0.5 * dx <= 0.4 + 1e-12)
    assert s.still_level == 0.4 and np.all(s.fluid_surface == 0.4)


def test_depth_plus_block():
    dx = 0.05
    walls = [[0.0, 1.0], [0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
    s = build_scene(tank_case(dx, 0.2, walls=walls, blocks=[{"x": [0.0, 0.6], "z": [0.0, 0.6]}]))
    z = s.fluid_z
    left = s.fluid_x < 0.6
    assert np.all(s.fluid_surface[left] == 0.6)
    assert np.all(s.fluid_surface[~left] == 0.2) and np.all(z[~left] + 0.5 * dx <= 0.2 + 1e-12)
    assert np.sum(left) == 11 * 11 and np.sum(~left) == (39 - 11) * 3


# --------------------------------------------------------------------------- 4. errors
def one_line_error(case, key):
    with pytest.raises(SceneError) as err:
        build_scene(case)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith(key), msg
    return msg


def test_gauge_outside_domain():
    case = tank_case(gauges=[{"name": "g", "kind": "surface", "x": 0.5},
                             {"name": "far", "kind": "surface", "x": 50.0}])
    one_line_error(case, "gauges.points[1].x")
    case = tank_case(gauges=[{"name": "deep", "kind": "pressure", "x": 0.5, "z": -3.0}])
    one_line_error(case, "gauges.points[0].z")


def test_wavemaker_behind_toe():
    one_line_error(flume_case("1:2", wm_x=TOE + 0.1), "geometry.wavemaker.x")
    one_line_error(flume_case("vertical", wm_x=TOE), "geometry.wavemaker.x")


def test_too_many_lattice_nodes_fails_fast(monkeypatch):
    """The node count is checked before any particle is laid out (not timed: a shared machine's
    clock is noise), so a too-fine spacing fails at once instead of filling memory first."""
    from csph_cli.scene import layout

    def never(*args, **kwargs):
        raise AssertionError("particles laid out before the node count was checked")

    monkeypatch.setattr(layout, "_fixed_particles", never)
    monkeypatch.setattr(layout, "_wet_lattice", never)
    msg = one_line_error(flume_case("2:1", spacing=1e-4), "fluid.spacing")
    assert "5e+07" in msg


def test_block_outside_walls():
    one_line_error(tank_case(depth=None, blocks=[{"x": [5.0, 6.0], "z": [0.0, 0.5]}]), "fluid")
    one_line_error(tank_case(depth=None, blocks=[{"x": [0.2, 0.6], "z": [1.0, 1.4]}]), "fluid")


@pytest.mark.parametrize("depth", [0.49, 0.5])
def test_water_just_below_the_wall_top(depth):
    # walls 0.5 high, dx 0.04: x nodes k = 1..24, z nodes j dx + 0.02 <= depth
    dx = 0.04
    walls = [[0.0, 0.5], [0.0, 0.0], [1.0, 0.0], [1.0, 0.5]]
    s = build_scene(tank_case(dx, depth, walls=walls))
    nz = sum(1 for j in range(1, 20) if j * dx + 0.5 * dx <= depth + 1e-9)
    assert s.n_fluid == 24 * nz


def test_collinear_segments_that_do_not_overlap_do_not_cross():
    from csph_cli.scene.geometry import crosses_segments

    seg = np.array([[0.0, 0.0, 1.0, 0.0]])
    ax, az, bx, bz = (np.array([v]) for v in (2.0, 0.0, 3.0, 0.0))
    assert not crosses_segments(ax, az, bx, bz, seg)[0]
    assert crosses_segments(np.array([0.5]), np.array([-1.0]), np.array([0.5]),
                            np.array([1.0]), seg)[0]
    assert crosses_segments(np.array([0.5]), np.array([0.0]), np.array([1.5]),
                            np.array([0.0]), seg)[0]


def test_a_face_that_reaches_the_flume_end_leaves_no_nan_rows():
    """A 2:1 face from x = 5 reaches its crest (x = 6.5) beyond the end wall at 5.4: no crest
    is left, and the dynamic boundary's rows stay finite (a zero-length crest gave NaN)."""
    from conftest import flume_dict

    data = flume_dict(spacing=0.05)
    data["geometry"]["breakwater"] = {"toe_x": 5.0, "slope": "2:1", "crest_z": 0.75}
    data["sph"] = {"scheme": "modern"}
    scene = build_scene(case_from_dict(data, "t"))
    for arr in (scene.fixed, scene.fixed_normals, scene.fixed_wall_distance, scene.paddle):
        assert np.isfinite(arr).all()
    assert scene.fluid_x.size > 0 and np.isfinite(scene.fluid_x).all()


def test_a_repeated_wall_point_is_no_segment():
    """A wall polyline that repeats a point (a zero-length segment) lays the same boundary as
    one that does not, with layered (dynamic) walls too."""
    from conftest import tank_dict

    scenes = []
    for walls in ([[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]],
                  [[0.0, 0.8], [0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]):
        data = tank_dict()
        data["geometry"]["walls"] = [walls]
        data["sph"] = {"scheme": "modern"}
        scenes.append(build_scene(case_from_dict(data, "t")))
    assert np.isfinite(scenes[1].fixed).all()
    np.testing.assert_array_equal(scenes[0].fixed, scenes[1].fixed)
    np.testing.assert_array_equal(scenes[0].fluid_x, scenes[1].fluid_x)


def test_jitter_moves_particles_off_the_lattice_within_bounds():
    """fluid.jitter: every particle within jitter dx of its node in x and z, none closer than
    the start gap to a line, the count and the still level's rows unchanged, and the same
    offsets every time (a fixed seed)."""
    from csph_cli.scene.layout import GAP

    dx, j = 0.02, 0.2
    base = build_scene(flume_case("2:1", spacing=dx))
    data = flume_case("2:1", spacing=dx).model_dump(mode="json")
    data["fluid"]["jitter"] = j
    shaken = build_scene(case_from_dict(data))
    again = build_scene(case_from_dict(data))
    assert shaken.fluid_x.size == base.fluid_x.size
    ddx, ddz = shaken.fluid_x - base.fluid_x, shaken.fluid_z - base.fluid_z
    bound = j * dx * (1 + 1e-12)
    assert np.max(np.abs(ddx)) <= bound and np.max(np.abs(ddz)) <= bound
    assert np.mean(np.hypot(ddx, ddz) > 0) > 0.8  # most moved; the rest held by a line
    assert np.all(shaken.fluid_z <= shaken.fluid_surface - 0.5 * dx + 1e-9)
    assert np.array_equal(shaken.fluid_x, again.fluid_x)
    segs = np.array([[-0.1, 0.0, BACK, 0.0]])
    near_bed = shaken.fluid_x > 0.1
    assert np.min(seg_distance(shaken.fluid_x[near_bed], shaken.fluid_z[near_bed], segs)) \
        >= GAP * dx - 1e-12


def test_jitter_beyond_a_quarter_spacing_is_refused():
    from csph_cli.case import CaseError

    data = flume_case("2:1").model_dump(mode="json")
    data["fluid"]["jitter"] = 0.3
    with pytest.raises(CaseError) as err:
        case_from_dict(data)
    assert "fluid.jitter" in str(err.value) and "\n" not in str(err.value)

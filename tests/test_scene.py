"""Tests of csph_cli.scene: boundary rows, the wet lattice and the geometric errors.

Expected counts are worked out from the rules in layout.py's docstring: a case's lines are the
wall faces; the fluid fills a lattice of pitch dx (fitted where the water's extent is not a whole
number of spacings: `fitted_pitch`) whose nodes lie half a pitch off the paddle (or the leftmost
wall) in x and off z = 0, x = x0 + (i + 1/2) dx, z = (j + 1/2) dz; a node is filled when its
cell lies below the still level (or inside a block), z + dz/2 <= depth, and kept when it is in
front of the paddle, outside the breakwater and, beside the paper's Lennard-Jones walls, at
least GAP = 0.4 dx from every boundary line (beside layered walls, anywhere in front of it). So
a still tank of depth d holds d / dz rows: exactly the water asked.

Boundary particles (layers.py) lie behind the lines: layer k is the line moved (k + 1/2) dx into
the solid and lengthened as far at both ends; the paper's Lennard-Jones walls used here
(`scheme: paper`) are layer 0 alone, one row half a spacing behind each face. The paddle's row
lies half a spacing behind its line, from the hinge to top_z, not lengthened.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from csph_cli.case import case_from_dict
from csph_cli.scene import SceneError, build_scene

GAP = 0.4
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


def flume_case(slope, spacing=0.02, wm_x=0.0, gauges=None, scheme="paper"):
    d = {"name": "b", "fluid": {"spacing": spacing, "depth": DEPTH},
         "geometry": {"walls": [[[-0.1, 0.0], [BACK, 0.0]]],
                      "wavemaker": {"type": "flap", "x": wm_x, "top_z": 0.6, "period": 1.5,
                                    "height": 0.03},
                      "breakwater": {"toe_x": TOE, "slope": slope, "crest_z": CREST}},
         "time": {"end": 1.0}, "sph": {"scheme": scheme}}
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


def row_behind(seg, into_solid, back, grow=None, grow_end=None):
    """The segment moved `back` along the unit normal into_solid and lengthened `grow` (back
    unless given) at its start and `grow_end` (grow unless given) at its end: a boundary row
    behind a face (layer 0 at back = dx / 2; a negative grow shortens it, at a free end)."""
    grow = back if grow is None else grow
    grow_end = grow if grow_end is None else grow_end
    x1, z1, x2, z2 = seg
    length = math.hypot(x2 - x1, z2 - z1)
    tx, tz = (x2 - x1) / length, (z2 - z1) / length
    nx, nz = into_solid
    return (x1 + back * nx - grow * tx, z1 + back * nz - grow * tz,
            x2 + back * nx + grow_end * tx, z2 + back * nz + grow_end * tz)


def gap_along(segs, pts, n=401):
    """Largest distance from a point of the segments to the nearest of pts."""
    t = np.linspace(0, 1, n)
    worst = 0.0
    for x1, z1, x2, z2 in segs:
        px, pz = x1 + t * (x2 - x1), z1 + t * (z2 - z1)
        gap = np.min(np.hypot(px[:, None] - pts[None, :, 0], pz[:, None] - pts[None, :, 1]),
                     axis=1)
        worst = max(worst, float(np.max(gap)))
    return worst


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


def flume_rows(slope, dx, grow=None):
    """Layer 0 of the fixed lines (bed, face, crest): dx / 2 behind each, into the solid,
    lengthened dx / 2 (or grow) where lines meet (the toe, the face's top) and shortened dx / 2
    at the free ends (the bed's two ends, behind the paddle beyond its one row and under the
    solid's back, and the crest's end at the flume's end), where the solid ends with the line."""
    bed, _paddle, face, crest = flume_lines(slope)
    c = cot(slope)
    into_face = (1.0 / math.hypot(1.0, c), -c / math.hypot(1.0, c))  # right of toe -> top
    joint = 0.5 * dx if grow is None else grow
    free = -0.5 * dx if grow is None else grow
    return [row_behind(bed, (0.0, -1.0), 0.5 * dx, free, free),
            row_behind(face, into_face, 0.5 * dx, joint, joint),
            row_behind(crest, (0.0, -1.0), 0.5 * dx, joint, free)]


def in_the_water(slope, x, z):
    """Strictly on the fluid's side of the bed, face and crest (above the bed, seaward of the
    face or above the crest)."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    return (z > 1e-12) & ((x < face_x(slope, z) - 1e-12) | (z > CREST + 1e-12))


# --------------------------------------------------------------------------- 1. still tank
def test_still_tank_fluid_count_and_gap():
    dx = 0.05
    s = build_scene(tank_case(dx, 0.5))
    # x nodes (i + 1/2) dx in [0.4 dx, 1 - 0.4 dx]: i = 0..19; z nodes (j + 1/2) dx >= 0.4 dx
    # with (j + 1) dx <= 0.5: j = 0..9.  20 * 10 = 200: the 1 m x 0.5 m of water asked for.
    assert s.n_fluid == 200
    k = np.round(s.fluid_x / dx - 0.5)
    j = np.round(s.fluid_z / dx - 0.5)
    assert np.allclose(s.fluid_x, (k + 0.5) * dx, atol=1e-12)
    assert np.allclose(s.fluid_z, (j + 0.5) * dx, atol=1e-12)
    assert set(zip(k.astype(int), j.astype(int), strict=True)) == {
        (a, b) for a in range(0, 20) for b in range(0, 10)}
    assert np.min(seg_distance(s.fluid_x, s.fluid_z, polyline(TANK))) >= GAP * dx - 1e-12
    assert s.still_level == 0.5 and np.all(s.fluid_surface == 0.5)
    assert s.wave_height == 0.0 and s.paddle.shape == (0, 2)


@pytest.mark.parametrize("dx,depth", [(0.04, 0.5), (0.03, 0.41), (0.025, 0.3)])
def test_still_tank_count_follows_the_rules(dx, depth):
    s = build_scene(tank_case(dx, depth))
    # the pitches: (0.04, 0.5) 1 m / 25 and 0.5 m / 12 (12.5 rounds to even); (0.03, 0.41)
    # 1 m / 33 and 0.41 / 14; (0.025, 0.3) dx both ways. Counts 25 x 12 = 300, 33 x 14 = 462,
    # 40 x 12 = 480
    px, pz = (1.0 / round(1.0 / dx), depth / round(depth / dx))
    nx = sum(1 for i in range(-2, 60)
             if GAP * dx - 1e-12 <= (i + 0.5) * px <= 1.0 - GAP * dx + 1e-12)
    nz = sum(1 for j in range(-2, 60)
             if (j + 0.5) * pz >= GAP * dx - 1e-12 and (j + 1) * pz <= depth + 1e-9 * dx)
    assert s.n_fluid == nx * nz
    assert s.n_fluid == {0.04: 300, 0.03: 462, 0.025: 480}[dx]
    assert s.pitch == pytest.approx((px, pz), rel=1e-12)


@pytest.mark.parametrize("scheme", ["paper", "modern"])
@pytest.mark.parametrize("dx,depth,length", [(0.04, 0.65, 1.0), (0.02, 0.65, 1.01),
                                             (0.03, 0.3, 2.0), (0.05, 0.5, 1.0)])
def test_the_water_laid_is_the_water_asked(scheme, dx, depth, length):
    """Whatever d / dx and L / dx: the rows end half a pitch below the level asked, the columns
    half a pitch before the end wall, and the fluid's volumes (m / rho at t = 0) add up to
    L d (beside the paper's walls, less the strips its 0.4 dx start gap leaves, none here: the
    lattice's first nodes lie half a pitch out)."""
    from csph_cli.model.state import FLUID, KIND, MASS, RHO
    from csph_cli.run.assemble import build_model

    walls = [[0.0, 1.0], [0.0, 0.0], [length, 0.0], [length, 1.0]]
    case = case_from_dict({"name": "t", "fluid": {"spacing": dx, "depth": depth},
                           "geometry": {"walls": [walls]}, "time": {"end": 1.0},
                           "sph": {"scheme": scheme}})
    s = build_scene(case)
    px, pz = s.pitch
    assert round(length / px) * px == pytest.approx(length, rel=1e-12)
    assert round(depth / pz) * pz == pytest.approx(depth, rel=1e-12)
    assert abs(px / dx - 1.0) <= 0.5 / round(length / dx) + 1e-12
    assert abs(pz / dx - 1.0) <= 0.5 / round(depth / dx) + 1e-12
    assert s.fluid_z.max() == pytest.approx(depth - 0.5 * pz, rel=1e-12)
    assert s.fluid_x.max() == pytest.approx(length - 0.5 * px, rel=1e-12)
    assert s.fluid_x.min() == pytest.approx(0.5 * px, rel=1e-12)
    model = build_model(case, s)
    S = model.S[:, :model.n]
    fluid = S[KIND] == FLUID
    assert np.sum(S[MASS][fluid] / S[RHO][fluid]) == pytest.approx(length * depth, rel=1e-12)


def test_still_tank_wall_particles():
    dx = 0.05
    s = build_scene(tank_case(dx, 0.5))
    b = s.fixed
    # the one row of the paper's walls: each wall moved dx / 2 away from the water (x = -dx/2,
    # z = -dx/2, x = 1 + dx/2), lengthened dx / 2 where two meet, so the corners are filled,
    # and shortened dx / 2 at the walls' free tops, where the solid ends with the line
    left, bed, right = polyline(TANK)  # the left wall runs down from its top, the right one up
    half = 0.5 * dx
    rows = [row_behind(left, (-1.0, 0.0), half, -half, half),
            row_behind(bed, (0.0, -1.0), half),
            row_behind(right, (1.0, 0.0), half, half, -half)]
    assert np.allclose(s.leak_lines, rows, atol=1e-12)
    assert np.max(seg_distance(b[:, 0], b[:, 1], rows)) < 1e-12  # on the rows
    d = seg_distance(b[:, 0], b[:, 1], polyline(TANK))
    # half a spacing behind the walls (the two bed corners lie diagonally off a wall's end),
    # none on the water's side, none above the walls' tops
    assert np.all((np.abs(d - 0.5 * dx) < 1e-12) | (np.abs(d - math.sqrt(0.5) * dx) < 1e-12))
    assert np.all((b[:, 0] < 0.0) | (b[:, 0] > 1.0) | (b[:, 1] < 0.0))
    assert np.sum(np.abs(d - 0.5 * dx) > 1e-12) == 2
    assert b[:, 1].max() == pytest.approx(0.8 - 0.5 * dx, abs=1e-12)
    # 0.8 / dx + 1 per side wall, 1.05 / dx + 1 on the bed, two shared corners
    assert b.shape[0] == 17 + 22 + 17 - 2
    nn = np.hypot(b[:, None, 0] - b[None, :, 0], b[:, None, 1] - b[None, :, 1])
    np.fill_diagonal(nn, np.inf)
    assert np.allclose(nn.min(axis=1), dx, rtol=1e-9)
    # the walls are covered: no stretch of the row longer than ~dx without a particle, so no
    # point of a wall face is farther than the diagonal sqrt(1/2) dx from one
    assert gap_along(rows, b) <= 0.5 * dx + 1e-12
    assert gap_along(polyline(TANK), b) <= math.sqrt(0.5) * dx + 1e-12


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
    # aligned with the paddle and the bed: nodes half a spacing off them
    assert np.allclose(x / dx - 0.5, np.round(x / dx - 0.5), atol=1e-9)
    assert np.allclose(z / dx - 0.5, np.round(z / dx - 0.5), atol=1e-9)


@pytest.mark.parametrize("scheme, gap", [("paper", GAP), ("modern", 0.0)])
@pytest.mark.parametrize("slope", SLOPES)
def test_flume_fluid_fills_up_to_the_face(slope, scheme, gap):
    """Every lattice row below still water is full from the paddle to the face: beside the
    paper's Lennard-Jones walls up to GAP dx off it, beside the modern preset's layered (mDBC)
    walls up to the last node in front of it, so that the rows hold the water up to the face."""
    dx = 0.02
    s = build_scene(flume_case(slope, dx, scheme=scheme))
    x, z = s.fluid_x, s.fluid_z
    # rows z = (j + 1/2) dx with (j + 1) dx <= DEPTH: j = 0..14, DEPTH / dx = 15 rows
    rows = [j for j in range(0, 100) if (j + 1) * dx <= DEPTH + 1e-12]
    assert rows == list(range(15))
    assert sorted(set(np.round(z / dx - 0.5).astype(int))) == rows
    sin_a = 1.0 / math.hypot(1.0, cot(slope))
    for j in rows:
        zj = (j + 0.5) * dx
        # columns x = (i + 1/2) dx from i = 0 (half a spacing off the paddle) to the largest
        # with (face_x - x) sin(angle) >= gap dx (and > 0)
        k_max = math.floor((face_x(slope, zj) - max(gap * dx, 1e-9) / sin_a) / dx - 0.5 + 1e-9)
        xr = np.sort(x[np.abs(z - zj) < 1e-9])
        assert np.allclose(xr, dx * (np.arange(0, k_max + 1) + 0.5), atol=1e-9), (slope, zj)
    top = (rows[-1] + 0.5) * dx
    if slope == "2:1":  # the wet region runs up the gentle slope, well beyond the toe
        assert x.max() > TOE + 0.8 * cot(slope) * top
        assert np.sum(x > TOE) > 50


@pytest.mark.parametrize("gap, lo, hi", [(None, 0.985, 1.015), (0.4, 0.80, 0.95)])
def test_a_sloped_face_s_water_fills_the_kernel(gap, lo, hi, monkeypatch):
    """Beside layered walls (the modern preset's mDBC) the fluid and wall particles together
    fill the kernel of every fluid particle near a 2:1 face, sum_b dx^2 W_ab within 1.5 % of
    1: the water reaches the face. The Lennard-Jones walls' 0.4 dx gap, laid beside them,
    leaves a sliver of water out along the face and sums of 0.85-0.92, under which still water
    fell into the face at nearly g and circulated for tens of seconds
    (docs/notes/2026-12-21-walls.md)."""
    import csph_cli.scene.layout as layout
    from csph_cli.model.kernel import wendland_of_r

    wendland = np.vectorize(wendland_of_r)  # the preset's kernel
    if gap is not None:
        monkeypatch.setattr(layout, "start_gap", lambda boundary: gap)
    dx = 0.02
    s = build_scene(flume_case("2:1", dx, scheme="modern"))
    h = 2.0 * dx  # the preset's kernel
    bx, bz = s.fixed[:, 0], s.fixed[:, 1]
    beta = math.atan(0.5)
    n = (-math.sin(beta), math.cos(beta))  # the face's normal into the water
    fx, fz = s.fluid_x, s.fluid_z
    off = (fx - TOE) * n[0] + fz * n[1]  # distance in front of the face
    # near the face, away from the toe, the bed and the surface
    near = (off < 2.0 * dx) & (fz > 3 * h) & (fz < DEPTH - 3 * h) & (fx > TOE)
    assert near.sum() > 5
    sums = []
    for i in np.flatnonzero(near):
        r_f = np.hypot(fx - fx[i], fz - fz[i])
        r_b = np.hypot(bx - fx[i], bz - fz[i])
        sums.append(dx * dx * (wendland(r_f, h).sum() + wendland(r_b, h).sum()))
    assert lo < min(sums) and max(sums) < hi


@pytest.mark.parametrize("slope", SLOPES)
def test_flume_boundary_particles(slope):
    dx = 0.02
    s = build_scene(flume_case(slope, dx))
    b = s.fixed
    # every fixed particle lies on layer 0 of a fixed line (bed, face or crest): the line moved
    # dx / 2 into the solid, lengthened dx / 2 at its ends; those are the scene's leak lines
    rows = flume_rows(slope, dx)
    assert np.allclose(s.leak_lines, rows, atol=1e-12)
    assert np.max(seg_distance(b[:, 0], b[:, 1], rows)) < 1e-12
    # behind the lines means on the side away from the fluid: no fixed particle in the water
    # (above the bed and seaward of the face or above the crest), the rows' lengthened ends
    # included
    wet = in_the_water(slope, b[:, 0], b[:, 1])
    assert not np.any(wet), (slope, b[wet].tolist())
    # inside the solid only that one row: none deeper than dx / 2 behind the face or crest
    lines = flume_lines(slope)
    inside = solid_interior(slope, b[:, 0], b[:, 1])
    assert np.any(inside)
    assert np.max(seg_distance(b[inside, 0], b[inside, 1], lines[2:])) <= 0.5 * dx + 1e-12
    # face and crest are covered every ~dx: along their rows, over the whole face and crest;
    # at the convex corner where a sloped face meets the crest the two rows, laid apart, meet
    # off each other's lattice and the merge of close points leaves up to 0.6 dx there
    corner = np.array([face_x(slope, CREST), CREST])
    for seg in flume_rows(slope, dx, grow=0.0)[1:]:
        t = np.linspace(0, 1, 200)
        pts = np.column_stack([seg[0] + t * (seg[2] - seg[0]), seg[1] + t * (seg[3] - seg[1])])
        gap = np.min(np.hypot(pts[:, None, 0] - b[None, :, 0], pts[:, None, 1] - b[None, :, 1]),
                     axis=1)
        at_corner = np.hypot(*(pts - corner).T) < 1.5 * dx
        assert gap[~at_corner].max() <= 0.55 * dx, (slope, seg)
        assert gap.max() <= 0.6 * dx, (slope, seg)
    nn = np.hypot(b[:, None, 0] - b[None, :, 0], b[:, None, 1] - b[None, :, 1])
    np.fill_diagonal(nn, np.inf)
    assert nn.min() >= 0.5 * dx - 1e-12 and nn.min(axis=1).max() <= 1.1 * dx
    # the paddle: a row half a spacing behind its line, x = -dx/2, from the hinge (0) to the
    # top (0.6), spacing dx; no wall particle doubles it
    p = s.paddle
    assert np.allclose(p[:, 0], -0.5 * dx) and p[:, 1].min() == 0.0 and p[:, 1].max() == 0.6
    assert p.shape[0] == 31 and np.allclose(np.diff(np.sort(p[:, 1])), dx)
    assert np.min(np.hypot(b[:, None, 0] - p[None, :, 0], b[:, None, 1] - p[None, :, 1])) \
        >= 0.5 * dx - 1e-12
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
    # x = (i + 1/2) dx: i = 0..11 (cell inside [0, 0.6], >= 0.4 dx off the wall);
    # z = (j + 1/2) dx: j = 0..7 (cell below 0.4): the block's 0.6 x 0.4 exactly
    assert s.n_fluid == 12 * 8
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
    # 40 columns i = 0..39 in the 2 m tank: 12 in the block (0.6 high: 12 rows), the other
    # 28 under 0.2 (4 rows)
    assert np.sum(left) == 12 * 12 and np.sum(~left) == (40 - 12) * 4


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

    monkeypatch.setattr(layout, "layered_boundary", never)
    monkeypatch.setattr(layout, "_wet_lattice", never)
    msg = one_line_error(flume_case("2:1", spacing=1e-4), "fluid.spacing")
    assert "5e+07" in msg


def test_block_outside_walls():
    one_line_error(tank_case(depth=None, blocks=[{"x": [5.0, 6.0], "z": [0.0, 0.5]}]), "fluid")
    one_line_error(tank_case(depth=None, blocks=[{"x": [0.2, 0.6], "z": [1.0, 1.4]}]), "fluid")


@pytest.mark.parametrize("depth", [0.49, 0.5])
def test_water_just_below_the_wall_top(depth):
    # walls 0.5 high, dx 0.04: x nodes (i + 1/2) dx, i = 0..24; z nodes (j + 1/2) dx with
    # (j + 1) dx <= depth: j = 0..11 for both depths (12 rows, 25 * 12 = 300)
    dx = 0.04
    walls = [[0.0, 0.5], [0.0, 0.0], [1.0, 0.0], [1.0, 0.5]]
    s = build_scene(tank_case(dx, depth, walls=walls))
    nz = sum(1 for j in range(0, 20) if (j + 1) * dx <= depth + 1e-9)
    assert nz == 12
    assert s.n_fluid == 25 * nz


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
    from csph_cli.scene.layout import LJ_GAP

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
        >= LJ_GAP * dx - 1e-12


def test_jitter_beside_layered_walls_keeps_the_water_in_front_of_every_line():
    """Beside the preset's walls the lattice reaches the lines (no start gap), so a jittered
    node near a sloped wall must not land behind it: every particle stays above a beach drawn
    as a wall line (no breakwater's solid to test against), and most still move."""
    # the beach's foot off the lattice's columns, so that nodes stand close above its line
    # (without the crossing test 6 of them land below it)
    x0 = 2.011
    dx, beach = 0.02, [[-0.1, 0.0], [x0, 0.0], [x0 + 1.0, 0.5]]

    def beach_case(jitter):
        return case_from_dict({
            "name": "beach", "fluid": {"spacing": dx, "depth": 0.3, "jitter": jitter},
            "geometry": {"walls": [beach], "wavemaker": {"type": "flap", "x": 0.0,
                                                         "top_z": 0.6, "period": 1.5,
                                                         "height": 0.03}},
            "time": {"end": 1.0}, "sph": {"scheme": "modern"}})

    s = build_scene(beach_case(0.25))
    x, z = s.fluid_x, s.fluid_z
    assert np.all(z > 0.0) and np.all(x > 0.0)
    assert np.all(z > (x - x0) / 2.0)  # above the beach's line
    base = build_scene(beach_case(0.0))
    assert np.mean(np.hypot(x - base.fluid_x, z - base.fluid_z) > 0) > 0.8


def test_jitter_beyond_a_quarter_spacing_is_refused():
    from csph_cli.case import CaseError

    data = flume_case("2:1").model_dump(mode="json")
    data["fluid"]["jitter"] = 0.3
    with pytest.raises(CaseError) as err:
        case_from_dict(data)
    assert "fluid.jitter" in str(err.value) and "\n" not in str(err.value)

"""From a validated case to particles: boundary rows behind every line, fluid where it is wet.

A case's lines are the faces of its walls, bed, breakwater and paddle. Boundary particles lie in
rows behind them, the first half a spacing behind (scene/layers.py), and the fluid fills a
lattice whose nodes lie half a pitch in front of the bed (z = dz/2, 3 dz/2, ...) and of the
paddle (or the leftmost wall) in x, so that every fluid particle stands for the cell of water
around it and carries its mass: a still tank of `depth` d holds d / dz rows, its top row half a
pitch below the still level, and the fluid's effective bed and walls are the case's lines for
every boundary type (the first fluid row a whole spacing from the first boundary row, where the
dynamic boundaries hold it and where eq. (10)'s r0 = dx puts it at rest). The pitch is dx where
the water's extent is a whole number of spacings; elsewhere it is fitted (`fitted_pitch`): the
rows to the still level (or the highest block's top), the columns of water laid by depth from
the paddle to the first vertical face the water meets (an end wall, a vertical breakwater), a
stretch of at most 1 / (2 n) over n spacings. Without it the water would stop up to half a
spacing short of the level or the wall asked for, or run half a spacing past it: d 0.65 m at
dx 0.02 was laid 0.64 m deep.

A node is filled when its cell lies below the still-water level or inside a block,
and wet when it is reachable from the interior without crossing a boundary line (a flood fill
from the outside marks what is not), in front of the paddle, outside the breakwater and far
enough from every boundary line (`start_gap`). Beside layered walls (dynamic, mDBC) that is
any distance in front of the line: a node whose centre is in the water has more than half its
cell there, so on a sloped face, where the lattice's nodes fall at every distance from the
line, the fluid still fills the water up to the face. A gap there leaves a sliver of missing
water along the face: the fluid's kernel sums are short by up to 15 % (dx 0.04, a 2:1 face)
and the pressure falls the water into the face at nearly g, which sets still water
circulating for tens of seconds. Beside layered walls the breakwater's own particles are the
same lattice's nodes behind its face (layers.lattice_face), and so is a sloped wall line (a
beach drawn as a wall: layers.lattice_band), so that water and solid fill one lattice: rows
laid parallel to a sloped face stand at every distance from the water's nodes, down to half a
spacing, and the start's uneven pressures there stir still water for tens of seconds. Beside
the Lennard-Jones walls, whose repulsion reaches a spacing from their row (eq. (10), r0 = dx),
fluid keeps LJ_GAP dx from the line.
"""

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..case import Case
from ..case.schema import WALL_GAUGES
from . import geometry as geo
from .initial_wave import WaveStart, lay_wave, wave_fields, wave_start
from .layers import layered_boundary
from .wall_gauges import WallGauge, resolve_wall_gauges

LJ_GAP = 0.4  # beside Lennard-Jones walls, the least start distance of fluid from a line, in dx
# (the lattice puts its first row 0.5 in front of a line it is aligned with)
MAX_LATTICE_NODES = 50_000_000


class SceneError(ValueError):
    """A case that validates but describes an impossible scene; str() is one line with the key."""


@dataclass
class Scene:
    """Particles of a case at t = 0 and the geometry facts later layers need."""

    spacing: float
    pitch: tuple[float, float]  # the fluid lattice's (column, row) spacing: dx, unless fitted
    fluid_x: np.ndarray
    fluid_z: np.ndarray
    fluid_surface: np.ndarray  # free-surface height above each fluid particle at rest
    fixed: np.ndarray  # (k, 2) fixed boundary particles
    paddle: np.ndarray  # (k, 2) paddle particles at rest
    box: tuple[float, float, float, float]  # xmin, xmax, zmin, zmax: leaving it retires fluid
    segments: np.ndarray  # fixed boundary lines (walls and breakwater), (k, 4): the faces
    leak_lines: np.ndarray  # the same lines at the first boundary row, half a spacing behind
    still_level: float  # still-water level (depth, or the top of the highest block)
    wave_height: float  # H used in c_s and D (0 without a wavemaker)
    breakwater: np.ndarray | None = None  # solid polygon corners
    period: tuple[float, float] | None = None  # periodic in x: (start, length) of the period
    notes: list[str] = field(default_factory=list)
    wall_gauges: list[WallGauge] = field(default_factory=list)  # force and wall-pressure gauges
    # dynamic boundaries: unit normals into the fluid and distances to the wall face (mDBC)
    fixed_normals: np.ndarray | None = None
    fixed_wall_distance: np.ndarray | None = None
    paddle_normals: np.ndarray | None = None
    paddle_wall_distance: np.ndarray | None = None
    # initial_wave: the fluid's velocities at t = 0 (else at rest) and the wave's parameters
    fluid_u: np.ndarray | None = None
    fluid_w: np.ndarray | None = None
    initial_wave: WaveStart | None = None

    @property
    def n_fluid(self) -> int:
        return int(self.fluid_x.size)

    @property
    def n_boundary(self) -> int:
        return int(self.fixed.shape[0] + self.paddle.shape[0])

    def bed_level(self, x: float) -> float:
        """Highest fixed boundary line under the still level at x (the local bed), or 0."""
        best = 0.0
        for x1, z1, x2, z2 in self.segments:
            if x1 == x2 or not min(x1, x2) <= x <= max(x1, x2):
                continue
            z = z1 + (x - x1) * (z2 - z1) / (x2 - x1)
            if best < z < self.still_level:
                best = z
        return best


def build_scene(case: Case) -> Scene:
    """Lay out the boundary and fluid particles of a case."""
    dx = case.fluid.spacing
    geom = case.geometry
    wall_segs = np.concatenate([geo.polyline_segments(line) for line in geom.walls])
    segments = wall_segs
    face_and_crest = None
    all_x = list(segments[:, 0]) + list(segments[:, 2])
    all_z = list(segments[:, 1]) + list(segments[:, 3])

    wm = geom.wavemaker
    paddle_seg = np.zeros((0, 4))
    if wm is not None:
        z_low = wm.hinge_z if wm.type == "flap" else 0.0
        paddle_seg = np.array([[wm.x, z_low, wm.x, wm.top_z]])
        all_x.append(wm.x)
        all_z.append(wm.top_z)

    bw_poly = None
    if geom.breakwater is not None:
        bw = geom.breakwater
        bw_poly = geo.breakwater_polygon(bw.toe_x, bw.face_angle_deg, bw.crest_z, max(all_x))
        # toe -> top of the face -> end of the crest (none where the face reaches the end)
        face_and_crest = geo.polyline_segments(bw_poly[:3])
        segments = np.concatenate([segments, face_and_crest])
        all_x += list(bw_poly[:, 0])
        all_z += list(bw_poly[:, 1])

    xmin, xmax, zmin, zmax = min(all_x), max(all_x), min(all_z), max(all_z)
    still = _still_level(case)
    z_wet = max([still] + [b.z[1] for b in case.fluid.blocks])
    nodes = (float(xmax - xmin) / dx + 5) * (float(max(zmax, z_wet) - zmin) / dx + 5)
    if nodes > MAX_LATTICE_NODES:
        raise SceneError(f"fluid.spacing: {dx:g} would need about {nodes:.2g} lattice nodes; "
                         f"allowed: at most {MAX_LATTICE_NODES:.0e} (use a larger spacing)")

    if wm is not None and bw_poly is not None and wm.x >= geom.breakwater.toe_x:
        raise SceneError(f"geometry.wavemaker.x: {wm.x:g} is at or behind the breakwater toe "
                         f"({geom.breakwater.toe_x:g}); allowed: a paddle seaward of the toe")

    period, seams = None, np.zeros((0, 4))
    if geom.periodic == "x":
        period = _period(case, xmin, xmax)
        # the ends of the period close the flood fill, not the water: they are no walls
        seams = np.array([[x, zmin - 10 * dx, x, zmax + z_wet + 10 * dx] for x in (xmin, xmax)])
    gap = start_gap(case.sph.boundary) * dx
    # the lattice fitted to the water asked for: rows to the still level (or the highest
    # block's top), columns to the end wall of water laid by depth (a block keeps dx)
    dz = fitted_pitch(still, dx)
    x0 = wm.x if wm is not None else xmin
    dxc = dx
    if case.fluid.depth is not None and period is None:
        dxc = column_pitch(x0, -1.0 if getattr(wm, "facing", "+x") == "-x" else 1.0,
                           segments, still, dx)
    fx, fz, surf = _wet_lattice(case, segments, paddle_seg, bw_poly, x0, (dxc, dz), still,
                                (xmin, xmax, zmin), gap, seams)
    if fx.size == 0:
        raise SceneError("fluid: no fluid particle fits inside the walls (check fluid.depth / "
                         "fluid.blocks against geometry.walls; walls must rise above the water)")
    wave = None
    if case.initial_wave is not None:
        wave, bed = _initial_wave(case, wall_segs, period, still)
        fx, fz, surf = lay_wave(fx, fz, period[0], bed, wave, dxc, dz)
    if case.fluid.jitter > 0.0:
        fx, fz = _jittered(fx, fz, surf, case.fluid.jitter * dx,
                           np.concatenate([segments, paddle_seg]), bw_poly, dx, gap)

    velocity = {}
    if wave is not None:
        surf, fu, fw = wave_fields(fx, fz, period[0], bed, wave)
        velocity = {"fluid_u": fu, "fluid_w": fw}

    facing = -1.0 if getattr(wm, "facing", "+x") == "-x" else 1.0
    # beside layered walls the breakwater and sloped wall lines are the fluid lattice's own
    # nodes behind them: one lattice, no gap or overlap where a sloped face cuts it
    lattice = (x0, dxc, dz) if case.sph.boundary != "lennard_jones" else None
    walls, pad, rows = layered_boundary(wall_segs, face_and_crest, bw_poly, paddle_seg, facing,
                                        np.column_stack([fx, fz]), dx, case.sph.boundary_layers,
                                        lattice)
    fixed, paddle = walls.points, pad.points
    boundary_rows = {}
    if case.sph.boundary != "lennard_jones":  # the Lennard-Jones force needs no normals
        boundary_rows = {"fixed_normals": walls.normals,
                         "fixed_wall_distance": walls.wall_distance,
                         "paddle_normals": pad.normals, "paddle_wall_distance": pad.wall_distance}

    h = case.sph.h_factor * dx
    margin = 4.0 * h + case.sph.boundary_layers * dx
    top = max(zmax, z_wet)  # a periodic flume's bed line lies below its water
    box = (xmin - margin, xmax + margin, zmin - margin, top + max(margin, 0.5 * (top - zmin)))
    _check_gauges(case, box)
    wave_height = _wave_height(case, still) if wave is None else wave.height
    scene = Scene(spacing=dx, pitch=(dxc, dz), fluid_x=fx, fluid_z=fz, fluid_surface=surf,
                  fixed=fixed, paddle=paddle, box=box, segments=segments, leak_lines=rows,
                  still_level=still, wave_height=wave_height, breakwater=bw_poly, period=period,
                  initial_wave=wave, **velocity, **boundary_rows)
    if case.gauges is not None and any(g.kind in WALL_GAUGES for g in case.gauges.points):
        scene.wall_gauges = resolve_wall_gauges(case, scene, _scene_error)
    return scene


def _initial_wave(case: Case, wall_segs, period, still):
    """The wave of `initial_wave` (scene/initial_wave.py) and the bed's level under it."""
    beds = np.concatenate([wall_segs[:, 1], wall_segs[:, 3]])
    if np.ptp(beds) > 1e-9:
        raise SceneError("initial_wave: the bed must be flat (geometry.walls one level line); "
                         f"it runs from z = {beds.min():g} to {beds.max():g}")
    bed = float(beds[0])
    iw = case.initial_wave
    try:
        wave = wave_start(iw.height, iw.wave_lengths, period[1], still - bed, case.gravity,
                          standing=iw.form == "standing")
    except ValueError as err:
        raise SceneError(str(err)) from None
    return wave, bed


def _scene_error(key: str, message: str):
    raise SceneError(f"{key}: {message}")


def _still_level(case: Case) -> float:
    if case.fluid.depth is not None:
        return case.fluid.depth
    return max(b.z[1] for b in case.fluid.blocks)


def _wave_height(case: Case, still: float) -> float:
    wm = case.geometry.wavemaker
    if wm is None:
        return 0.0
    if wm.height is not None:
        return wm.height
    from ..analysis.theory import height_for_stroke

    return height_for_stroke(wm.type, wm.stroke, wm.period, still,
                             wm.hinge_z if wm.type == "flap" else 0.0, case.gravity)


def fitted_pitch(length: float, dx: float) -> float:
    """The lattice's spacing along a length the water fills: dx where the length is a whole
    number of spacings, else the length over the nearest whole number of them (a stretch of at
    most 1 / (2 n) over n spacings), so that the water ends where the case puts its end."""
    count = length / dx
    n = max(1, round(count))
    if length <= 0.0 or abs(count - n) <= 1e-9 * max(1.0, count):
        return dx
    return length / n


def column_pitch(x0: float, direction: float, segments: np.ndarray, still: float,
                 dx: float) -> float:
    """The columns' spacing: fitted from the lattice's origin x0 (the paddle's face, else the
    leftmost wall) to the first vertical face the still water meets in `direction` (an end wall,
    a vertical breakwater), dx where there is none."""
    vertical = np.abs(segments[:, 0] - segments[:, 2]) <= 1e-9 * dx
    wet = np.minimum(segments[:, 1], segments[:, 3]) < still
    ahead = (segments[vertical & wet, 0] - x0) * direction
    ahead = ahead[ahead > dx]
    return fitted_pitch(float(ahead.min()), dx) if ahead.size else dx


def start_gap(boundary: str) -> float:
    """The least distance, in dx, of a fluid particle's start from a boundary line (module
    docstring): LJ_GAP beside Lennard-Jones walls, else none (any node in front of the line)."""
    return LJ_GAP if boundary == "lennard_jones" else 0.0


def _clear_of(px, pz, cut, gap, dx) -> np.ndarray:
    """Nodes at least `gap` from every line of `cut`, and never on a line (half a cell out)."""
    return geo.distance_to_segments(px, pz, cut) >= max(gap, 1e-9 * dx)


def _jittered(fx, fz, surface, amplitude, cut, bw_poly, dx, gap, seed=20101):
    """Each node moved by a uniform offset of up to `amplitude` in x and z, where the moved
    particle still keeps `gap` from every boundary line without crossing one (a node nearer a
    line than the offset could otherwise land behind it), stays out of the breakwater and
    below its free surface less half a spacing; elsewhere it stays on its node."""
    rng = np.random.default_rng(seed)
    jx = fx + rng.uniform(-amplitude, amplitude, fx.size)
    jz = fz + rng.uniform(-amplitude, amplitude, fz.size)
    ok = _clear_of(jx, jz, cut, gap, dx) & ~geo.crosses_segments(fx, fz, jx, jz, cut)
    ok &= jz <= surface - 0.5 * dx + 1e-9 * dx
    if bw_poly is not None:
        ok &= ~geo.inside_polygon(jx, jz, bw_poly)
    return np.where(ok, jx, fx), np.where(ok, jz, fz)


def _period(case: Case, x0: float, x1: float) -> tuple[float, float]:
    """(start, length) of a periodic flume's period: the walls' x extent, a whole number of
    spacings (else the lattice would not repeat across the seam) and at least 5 h (else a
    particle would meet itself through the seam)."""
    dx, length = case.fluid.spacing, x1 - x0
    count = length / dx
    if abs(count - round(count)) > 1e-6:
        raise SceneError(f"fluid.spacing: {dx:g} does not divide the period of {length:g} m "
                         f"(geometry.walls' x extent) into whole spacings; allowed: "
                         f"{length:g} / n for a whole n")
    h = case.sph.h_factor * dx
    if length < 5.0 * h - 1e-9 * dx:
        raise SceneError(f"geometry.periodic: the period of {length:g} m is shorter than 5 h "
                         f"({5 * h:g} m); allowed: walls at least that long")
    return float(x0), float(length)


def _wet_lattice(case, segments, paddle_seg, bw_poly, x0, pitch, still, lows, gap, seams):
    """Flood-fill the lattice (origin x0, spacings `pitch` = (dx, dz)) from its outer ring;
    what the fill cannot reach is the interior (`seams`: lines that close the fill and nothing
    else, a periodic flume's ends)."""
    xmin, xmax, zmin = lows
    dx, dz = pitch
    blocks = case.fluid.blocks
    z_wet = max([still] + [b.z[1] for b in blocks])
    i_lo = int(math.floor((xmin - x0) / dx)) - 2
    i_hi = int(math.ceil((xmax - x0) / dx)) + 2
    xs = x0 + dx * (np.arange(i_lo, i_hi + 1) + 0.5)
    # rows only up to the highest one that can be filled: a row above the wall tops would let
    # the flood fill from outside pour over the walls into the flume
    z_row_top = int(math.floor(z_wet / dz - 1.0 + 1e-9))
    zs = dz * (np.arange(int(math.floor(zmin / dz)) - 2, z_row_top + 1) + 0.5)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    nx, nz = gx.shape
    cut = np.concatenate([segments, paddle_seg])
    # edges between 4-neighbours that cross a boundary line are closed
    closed = np.concatenate([cut, seams])
    open_x = ~geo.crosses_segments(gx[:-1, :], gz[:-1, :], gx[1:, :], gz[1:, :], closed)
    open_z = ~geo.crosses_segments(gx[:, :-1], gz[:, :-1], gx[:, 1:], gz[:, 1:], closed)
    outside = np.zeros((nx, nz), dtype=bool)
    queue = deque()
    for i in range(nx):
        for j in range(nz):
            # the outer ring, except the top row: the free surface is open, not outside
            if i in (0, nx - 1) or j == 0:
                outside[i, j] = True
                queue.append((i, j))
    while queue:
        i, j = queue.popleft()
        for di, dj, ok in ((1, 0, i < nx - 1 and open_x[i, j]), (-1, 0, i > 0 and open_x[i - 1, j]),
                           (0, 1, j < nz - 1 and open_z[i, j]),
                           (0, -1, j > 0 and open_z[i, j - 1])):
            if ok and not outside[i + di, j + dj]:
                outside[i + di, j + dj] = True
                queue.append((i + di, j + dj))
    px, pz = gx.ravel(), gz.ravel()
    wet = ~outside.ravel()
    wet &= _clear_of(px, pz, cut, gap, dx)
    if case.geometry.wavemaker is not None:
        wm = case.geometry.wavemaker
        wet &= (px > wm.x) if wm.facing != "-x" else (px < wm.x)
    if bw_poly is not None:
        wet &= ~geo.inside_polygon(px, pz, bw_poly)
    # a node is filled when its cell (dx by dz) lies in the water: below the still level or
    # inside a block
    eps = 1e-9 * case.fluid.spacing
    half, half_z = 0.5 * dx, 0.5 * dz
    filled = np.zeros(px.shape, dtype=bool)
    surface = np.full(px.shape, -np.inf)
    if case.fluid.depth is not None:
        below = pz + half_z <= still + eps
        filled |= below
        surface = np.where(below, still, surface)
    for b in blocks:
        inb = ((px - half >= b.x[0] - eps) & (px + half <= b.x[1] + eps)
               & (pz - half_z >= b.z[0] - eps) & (pz + half_z <= b.z[1] + eps))
        filled |= inb
        surface = np.where(inb, np.maximum(surface, b.z[1]), surface)
    wet &= filled
    return px[wet], pz[wet], surface[wet]


def _check_gauges(case: Case, box) -> None:
    if case.gauges is None:
        return
    xmin, xmax, zmin, zmax = box
    for k, g in enumerate(case.gauges.points):
        if g.x is None:  # a force gauge names a part, not a place
            continue
        if not xmin <= g.x <= xmax:
            raise SceneError(f"gauges.points[{k}].x: {g.x:g} is outside the domain; allowed: "
                             f"{xmin:.3g} to {xmax:.3g}")
        if g.z is not None and not zmin <= g.z <= zmax:
            raise SceneError(f"gauges.points[{k}].z: {g.z:g} is outside the domain; allowed: "
                             f"{zmin:.3g} to {zmax:.3g}")

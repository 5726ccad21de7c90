"""Which boundary particles a force or wall-pressure gauge reads, resolved once from the case.

Parts: `paddle`; `breakwater` (its face and crest); `walls.N`, the N-th polyline of
geometry.walls (from 0); `walls.N.M`, its M-th segment. A fixed boundary particle belongs to
the line it lies straight behind, nearest by distance to the line's extension among those it
is behind (the rows behind a face belong to that face). A particle of a corner's block, behind
two lines within the boundary's depth of each, carries the load of both: the kernel reaches it
across either face, so its force is split into its components along the two faces' normals,
each face taking its own (a bed takes the vertical push of the water in a corner, a side wall
the horizontal, the thrust at the wall's foot included). A wall-pressure gauge is
snapped to the nearest fixed line and reads the particles of that line whose foot on it lies
within half its diameter of the gauge's foot: the normal force on them over the width their
first row stands for (a transducer's face).
"""

from dataclasses import dataclass

import numpy as np

from . import geometry as geo
from .layers import ROW_OFFSET, fluid_side, segment_normals

SNAP_TOLERANCE = 1.0  # a wall gauge's point must lie within this many spacings of a wall line
RUNUP_OFFSET = 0.5  # spacings in front of the face where the run-up wire reads (the first row)
RUNUP_BRIDGE = 2.0  # spacings: a dry stretch of the wire this short within the water is a gap


@dataclass
class WallGauge:
    name: str
    kind: str  # "force", "wall_pressure" or "runup"
    rows: np.ndarray  # indices into the scene's boundary particles (fixed, then paddle)
    # force: (rows, 2, 2) the part's share of each row's force (the identity, or at a corner
    # the projection onto the part's face normal along the other face's); None: all identity
    shares: np.ndarray | None = None
    about: tuple[float, float] = (0.0, 0.0)  # force: the moment's point
    normal: tuple[float, float] = (0.0, 0.0)  # wall_pressure: the face's normal into the water
    width: float = 0.0  # wall_pressure: the face the reading is the mean pressure over (m)
    paddle: bool = False  # force on the paddle: its power too
    # runup: the wire's foot on the face, its direction up the face and its length
    start: tuple[float, float] = (0.0, 0.0)
    along: tuple[float, float] = (0.0, 0.0)
    length: float = 0.0


def wall_parts(case) -> dict[str, list[int]]:
    """Part name -> indices of its lines among the scene's fixed lines (walls, then the
    breakwater's face and crest, as scene.segments)."""
    parts: dict[str, list[int]] = {}
    k = 0
    for n, line in enumerate(case.geometry.walls):
        segs = geo.polyline_segments(line)
        parts[f"walls.{n}"] = list(range(k, k + len(segs)))
        for m in range(len(segs)):
            parts[f"walls.{n}.{m}"] = [k + m]
        k += len(segs)
    return parts


def behind_depths(points: np.ndarray, segments: np.ndarray, normals: np.ndarray,
                  reach: float) -> np.ndarray:
    """(n_points, n_segments): how far each point lies straight behind each line (its distance
    behind the line's extension, over the segment lengthened by reach at both ends); inf where
    it does not."""
    d = np.full((points.shape[0], segments.shape[0]), np.inf)
    for i, (x1, z1, x2, z2) in enumerate(segments):
        length = np.hypot(x2 - x1, z2 - z1)
        tx, tz = (x2 - x1) / length, (z2 - z1) / length
        along = (points[:, 0] - x1) * tx + (points[:, 1] - z1) * tz
        behind = -((points[:, 0] - x1) * normals[i, 0] + (points[:, 1] - z1) * normals[i, 1])
        over = (along >= -reach) & (along <= length + reach) & (behind > 0.0)
        d[over, i] = behind[over]
    return d


def nearest_lines(depths: np.ndarray, reach: float) -> np.ndarray:
    """(n_points, n_segments): whether each line is the one a point lies nearest behind
    (depths: behind_depths); several where they are as near."""
    best = depths.min(axis=1, keepdims=True)
    return np.isfinite(best) & (depths <= best + 1e-9 * max(reach, 1e-12))


def load_lines(near: np.ndarray, depths: np.ndarray, normals: np.ndarray,
               reach: float) -> np.ndarray:
    """(n_points, n_segments): the lines whose load each point carries. A point of a corner's
    block, behind two lines that are not parallel and within reach of both, carries both: the
    water presses on it across either face. Any other point carries the lines it lies nearest
    behind (near: nearest_lines)."""
    carried = near.copy()
    behind = depths <= reach
    for p in np.flatnonzero(behind.sum(axis=1) == 2):
        i, j = np.flatnonzero(behind[p])
        if abs(normals[i, 0] * normals[j, 1] - normals[i, 1] * normals[j, 0]) > 1e-6:
            carried[p] = behind[p]
    return carried


def part_shares(near: np.ndarray, normals: np.ndarray, lines: list[int]) -> np.ndarray:
    """(n_points, 2, 2) the matrix that takes a point's force to the share of it on these
    lines: the identity where all its nearest lines are among them, zero where none is, and
    at a corner of one of them with another n_i (e_i . N^-1) with N = [n_i n_j], the part of
    the force along n_i when it is written as a n_i + b n_j."""
    mine = np.zeros(near.shape[1], dtype=bool)
    mine[lines] = True
    out = np.zeros((near.shape[0], 2, 2))
    for p in range(near.shape[0]):
        idx = np.flatnonzero(near[p])
        ins = mine[idx]
        if ins.all():
            out[p] = np.eye(2)
        elif ins.any():
            i, j = idx[ins][0], idx[~ins][0]
            n_mat = np.column_stack([normals[i], normals[j]])
            if abs(np.linalg.det(n_mat)) < 1e-6:  # parallel faces: no corner to split
                out[p] = 0.5 * np.eye(2)
            else:
                out[p] = np.outer(normals[i], np.linalg.inv(n_mat)[0])
    return out


def resolve_wall_gauges(case, scene, error) -> list[WallGauge]:
    """The wall gauges of a case, each with the particles it reads; error(key, message) raises
    the scene's one-line error."""
    parts = wall_parts(case)
    n_walls = sum(len(v) for k, v in parts.items() if k.count(".") == 1)
    if scene.breakwater is not None:
        parts["breakwater"] = list(range(n_walls, scene.segments.shape[0]))
    reach = (case.sph.boundary_layers + ROW_OFFSET) * scene.spacing
    fluid = np.column_stack([scene.fluid_x, scene.fluid_z])
    normals = (segment_normals(scene.segments)
               * fluid_side(scene.segments, fluid, scene.spacing)[:, None])
    depths = behind_depths(scene.fixed, scene.segments, normals, reach)
    near = nearest_lines(depths, reach)
    carried = load_lines(near, depths, normals, reach)
    n_fixed = scene.fixed.shape[0]
    out = []
    for k, g in enumerate(case.gauges.points):
        key = f"gauges.points[{k}]"
        if g.kind == "force":
            about = tuple(g.about) if g.about is not None else (0.0, 0.0)
            if g.part == "paddle":
                if scene.paddle.shape[0] == 0:
                    error(f"{key}.part", "'paddle': the case has no wavemaker; allowed: "
                          + ", ".join(sorted(parts)))
                rows = n_fixed + np.arange(scene.paddle.shape[0])
                out.append(WallGauge(g.name, g.kind, rows, about=about, paddle=True))
                continue
            if g.part not in parts:
                allowed = sorted(parts) + (["paddle"] if scene.paddle.shape[0] else [])
                error(f"{key}.part", f"{g.part!r} is no part of this case; allowed: "
                      + ", ".join(allowed))
            rows = np.flatnonzero(carried[:, parts[g.part]].any(axis=1))
            out.append(WallGauge(g.name, g.kind, rows, about=about,
                                 shares=part_shares(carried[rows], normals, parts[g.part])))
        elif g.kind == "wall_pressure":
            alone = near & (near.sum(axis=1, keepdims=True) == 1)
            out.append(_pressure_gauge(g, key, scene, alone, normals, error))
        elif g.kind == "runup":
            out.append(_runup_gauge(g, key, scene, normals, error))
    return out


def _snap(g, key, scene, error):
    """The fixed line nearest to the gauge's point (index, and the point's foot on it)."""
    segs = scene.segments
    dist = np.array([geo.distance_to_segments(np.array([g.x]), np.array([g.z]),
                                              segs[i:i + 1])[0] for i in range(segs.shape[0])])
    i = int(np.argmin(dist))
    if dist[i] > SNAP_TOLERANCE * scene.spacing:
        error(f"{key}.x", f"({g.x:g}, {g.z:g}) is {dist[i]:.3g} m from the nearest wall line; "
              f"allowed: a point on a wall or the breakwater's face (within {SNAP_TOLERANCE:g} "
              "spacing)")
    return i


def _runup_gauge(g, key, scene, normals, error) -> WallGauge:
    """A run-up wire up the line the point lies on, from the point's foot to the line's upper
    end, RUNUP_OFFSET spacings in front of the face."""
    i = _snap(g, key, scene, error)
    x1, z1, x2, z2 = scene.segments[i]
    if z2 < z1:
        x1, z1, x2, z2 = x2, z2, x1, z1
    length = float(np.hypot(x2 - x1, z2 - z1))
    tx, tz = (x2 - x1) / length, (z2 - z1) / length
    if tz <= 0.0:
        error(f"{key}.x", f"({g.x:g}, {g.z:g}) lies on a level line; allowed: a point on a "
              "slope or a wall, where water runs up")
    s0 = float(np.clip((g.x - x1) * tx + (g.z - z1) * tz, 0.0, length))
    foot = (x1 + s0 * tx, z1 + s0 * tz)
    if foot[1] >= scene.still_level:
        error(f"{key}.z", f"{g.z:g} is at or above the still level ({scene.still_level:g}); "
              "allowed: a point on the face below it, where the wire starts in the water")
    return WallGauge(g.name, g.kind, np.zeros(0, dtype=np.int64),
                     normal=(float(normals[i, 0]), float(normals[i, 1])), start=foot,
                     along=(float(tx), float(tz)), length=length - s0)


def _pressure_gauge(g, key, scene, own, normals, error) -> WallGauge:
    """own: (n_fixed, n_segments), whether a particle belongs to a line alone; normals: the
    lines' unit normals into the water."""
    dx = scene.spacing
    segs = scene.segments
    i = _snap(g, key, scene, error)
    x1, z1, x2, z2 = segs[i]
    length = float(np.hypot(x2 - x1, z2 - z1))
    tx, tz = (x2 - x1) / length, (z2 - z1) / length
    diameter = g.diameter if g.diameter is not None else dx
    if diameter > length:
        error(f"{key}.diameter", f"{diameter:g} m is wider than its wall segment "
              f"({length:.3g} m, from ({x1:g}, {z1:g}) to ({x2:g}, {z2:g})); allowed: at most "
              "the segment's length")
    if diameter < dx:
        error(f"{key}.diameter", f"{diameter:g} m is narrower than the spacing ({dx:g} m); "
              "allowed: at least one spacing")
    s0 = float(np.clip((g.x - x1) * tx + (g.z - z1) * tz, 0.0, length))
    b = scene.fixed
    s = (b[:, 0] - x1) * tx + (b[:, 1] - z1) * tz
    behind = np.abs((b[:, 0] - x1) * tz - (b[:, 1] - z1) * tx)
    window = own[:, i] & (np.abs(s - s0) <= 0.5 * diameter + 1e-9 * dx)
    first_row = window & (np.abs(behind - ROW_OFFSET * dx) < 0.25 * dx)
    if not first_row.any():
        error(f"{key}.diameter", f"{diameter:g} m holds no boundary particle of the wall at "
              f"({g.x:g}, {g.z:g}); allowed: a wider face")
    return WallGauge(g.name, g.kind, np.flatnonzero(window),
                     normal=(float(normals[i, 0]), float(normals[i, 1])),
                     width=float(first_row.sum()) * dx)

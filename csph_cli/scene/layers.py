"""Boundary particles in several layers, with normals, for dynamic boundaries (DBC, mDBC).

A case's line is the wall's face: layer k is the line moved (k + 1/2) dx into the solid (and
lengthened as far at its ends, so that corners are filled), and the first row of fluid lies half
a spacing in front of the line, a whole spacing from layer 0 (English et al. 2021). Each particle
carries the unit normal of its line into the fluid and its distance to the face (mDBC's ghost
node mirrors it there). The paper's Lennard-Jones walls are layer 0 alone.
"""

from dataclasses import dataclass

import numpy as np

from . import geometry as geo


@dataclass
class Layers:
    points: np.ndarray  # (k, 2)
    normals: np.ndarray  # (k, 2), unit, into the fluid
    wall_distance: np.ndarray  # (k,) from the particle to the wall face (mDBC)


def empty_layers() -> Layers:
    return Layers(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0))


def segment_normals(segments: np.ndarray) -> np.ndarray:
    """Unit left normals (-ez, ex) / |e| of each segment."""
    ex, ez = segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1]
    length = np.hypot(ex, ez)
    return np.column_stack([-ez / length, ex / length])


def fluid_side(segments: np.ndarray, fluid: np.ndarray, dx: float) -> np.ndarray:
    """+1 where a segment's fluid lies on its left, -1 on its right: per segment from the fluid
    particles within 2 dx of it, else from the majority of the segments that see fluid (a
    polyline is drawn around its water in one sense), else towards the fluid's centroid."""
    normals = segment_normals(segments)
    votes = np.zeros(segments.shape[0])
    for k, (x1, z1, _x2, _z2) in enumerate(segments):
        near = geo.distance_to_segments(fluid[:, 0], fluid[:, 1], segments[k:k + 1]) < 2.0 * dx
        if near.any():
            side = (fluid[near, 0] - x1) * normals[k, 0] + (fluid[near, 1] - z1) * normals[k, 1]
            votes[k] = np.sign(side).sum()
    sides = np.sign(votes)
    undecided = sides == 0
    if undecided.any():
        majority = np.sign(votes.sum())
        if majority == 0 and fluid.shape[0]:
            centre = fluid.mean(axis=0)
            mid = 0.5 * (segments[:, :2] + segments[:, 2:])
            majority_each = np.sign(((centre - mid) * normals).sum(axis=1))
            sides[undecided] = np.where(majority_each[undecided] == 0, 1.0,
                                        majority_each[undecided])
        else:
            sides[undecided] = majority if majority != 0 else 1.0
    return sides


ROW_OFFSET = 0.5  # layer 0 lies this many spacings behind the face


def free_ends(segments: np.ndarray, others: np.ndarray, tol: float,
              paddle: np.ndarray | None = None, paddle_reach: float = 0.0) -> np.ndarray:
    """(k, 2): whether each segment's start and end meet no other segment of `segments` or
    `others` (a wall's top, a bed's end). There the solid ends with the line: its rows stop
    half a spacing short of the end instead of running on to fill a corner, where they would
    stand up into the air or the water beyond it. An end within paddle_reach of the paddle's
    line (a bed running under the paddle's rows) is no free end: its rows run on under them."""
    every = np.concatenate([segments, others]) if others.size else segments
    out = np.ones((segments.shape[0], 2), dtype=bool)
    for i, seg in enumerate(segments):
        for e, (x, z) in enumerate((seg[:2], seg[2:])):
            if paddle is not None and paddle.shape[0] and geo.distance_to_segments(
                    np.array([x]), np.array([z]), paddle)[0] < paddle_reach:
                out[i, e] = False
                continue
            for j, other in enumerate(every):
                if j == i:
                    continue
                d = geo.distance_to_segments(np.array([x]), np.array([z]), other[None, :])[0]
                if d < tol:
                    out[i, e] = False
                    break
    return out


def lay(segments: np.ndarray, into_fluid: np.ndarray, dx: float, n_layers: int,
        extend_ends: bool = True, free: np.ndarray | None = None) -> Layers:
    """n_layers rows of points along each segment, row k moved (k + 1/2) dx against its normal
    (behind the face, which is the line itself). Points
    of a lengthened end lie beyond the line's corner: their normal points at that corner, so
    mDBC's ghost node lands in the water diagonally, not beside it."""
    pts, nrm, dist = [], [], []
    if free is None:
        free = np.zeros((segments.shape[0], 2), dtype=bool)
    for (x1, z1, x2, z2), (nx, nz), (free1, free2) in zip(segments, into_fluid, free,
                                                          strict=True):
        ex, ez = x2 - x1, z2 - z1
        length = np.hypot(ex, ez)
        tx, tz = ex / length, ez / length
        for k in range(n_layers):
            back = (k + ROW_OFFSET) * dx
            grow1 = -ROW_OFFSET * dx if free1 else (back if extend_ends else 0.0)
            grow2 = -ROW_OFFSET * dx if free2 else (back if extend_ends else 0.0)
            a = np.array([x1 - grow1 * tx - back * nx, z1 - grow1 * tz - back * nz])
            b = np.array([x2 + grow2 * tx - back * nx, z2 + grow2 * tz - back * nz])
            row = geo.points_along(np.array([[*a, *b]]), dx)
            along = (row[:, 0] - x1) * tx + (row[:, 1] - z1) * tz
            # nearest point of the line: its foot, or the end beyond which the point lies
            t = np.clip(along, 0.0, length)
            foot = np.column_stack([x1 + t * tx, z1 + t * tz])
            normal = np.tile([nx, nz], (row.shape[0], 1))
            gap = foot - row
            gap_len = np.hypot(gap[:, 0], gap[:, 1])
            beyond = (np.abs(along - t) > 1e-9 * dx) & (gap_len > 1e-9 * dx)
            normal[beyond] = gap[beyond] / gap_len[beyond, None]
            pts.append(row)
            nrm.append(normal)
            dist.append(np.where(beyond, gap_len, back))
    if not pts:
        return empty_layers()
    return Layers(np.concatenate(pts), np.concatenate(nrm), np.concatenate(dist))


def lattice_face(segments: np.ndarray, poly: np.ndarray, lattice: tuple[float, float, float],
                 dx: float, n_layers: int) -> Layers:
    """The breakwater's face and crest as the fluid lattice's own nodes inside the solid, within
    n_layers spacings of the lines (`lattice`: x0 and the column and row pitch, nodes at
    x0 + (i + 1/2) px, (j + 1/2) pz): fluid and boundary then fill one lattice, with no gap or
    overlap where a sloped face cuts it. Each node's normal points at its nearest point of the
    lines, its wall distance the distance to it, so mDBC's ghost mirrors it about the face."""
    x0, px, pz = lattice
    depth = n_layers * dx
    lo, hi = poly.min(axis=0) - depth, poly.max(axis=0) + depth
    xs = x0 + px * (np.arange(np.floor((lo[0] - x0) / px), np.ceil((hi[0] - x0) / px)) + 0.5)
    zs = pz * (np.arange(np.floor(lo[1] / pz), np.ceil(hi[1] / pz)) + 0.5)
    gx, gz = (a.ravel() for a in np.meshgrid(xs, zs, indexing="ij"))
    best, foot_x, foot_z = geo.nearest_on_segments(gx, gz, segments)
    inside = geo.inside_polygon(gx, gz, poly) & (best > 1e-9 * dx) & (best < depth)
    points = np.column_stack([gx, gz])[inside]
    normals = (np.column_stack([foot_x, foot_z])[inside] - points) / best[inside, None]
    return Layers(points, normals, best[inside])


def sloped(segments: np.ndarray, dx: float) -> np.ndarray:
    """Lines neither level nor plumb: the lattice meets rows parallel to them at every
    distance."""
    e = np.abs(segments[:, 2:] - segments[:, :2])
    return (e[:, 0] > 1e-9 * dx) & (e[:, 1] > 1e-9 * dx)


def lattice_band(segments: np.ndarray, into_fluid: np.ndarray,
                 lattice: tuple[float, float, float], dx: float, n_layers: int,
                 joined: np.ndarray) -> Layers:
    """Sloped wall lines as the fluid lattice's own nodes behind them (lattice_face's rule for
    an open line): the nodes on each line's solid side within n_layers spacings of it, each
    with the normal and distance of its nearest point of the line (beyond an end, the end's),
    so that a beach drawn as a wall fills one lattice with the water above it. Beyond an end
    `joined` to a line laid in rows, none: that line's lengthened rows fill the corner. Nodes
    that poke out in front of another line at a corner are dropped later (not_in_fluid)."""
    x0, px, pz = lattice
    depth = n_layers * dx
    out = [empty_layers()]
    for seg, (nx, nz), (shut1, shut2) in zip(segments, into_fluid, joined, strict=True):
        lo = np.minimum(seg[:2], seg[2:]) - depth
        hi = np.maximum(seg[:2], seg[2:]) + depth
        xs = x0 + px * (np.arange(np.floor((lo[0] - x0) / px), np.ceil((hi[0] - x0) / px))
                        + 0.5)
        zs = pz * (np.arange(np.floor(lo[1] / pz), np.ceil(hi[1] / pz)) + 0.5)
        gx, gz = (a.ravel() for a in np.meshgrid(xs, zs, indexing="ij"))
        best, foot_x, foot_z = geo.nearest_on_segments(gx, gz, seg[None, :])
        behind = (gx - seg[0]) * nx + (gz - seg[1]) * nz < 0.0
        e = seg[2:] - seg[:2]
        along = ((gx - seg[0]) * e[0] + (gz - seg[1]) * e[1]) / (e[0] ** 2 + e[1] ** 2)
        band = (behind & (best > 1e-9 * dx) & (best < depth) & ~(shut1 & (along < 0.0))
                & ~(shut2 & (along > 1.0)))
        points = np.column_stack([gx, gz])[band]
        normals = (np.column_stack([foot_x, foot_z])[band] - points) / best[band, None]
        out.append(Layers(points, normals, best[band]))
    return Layers(np.concatenate([o.points for o in out]),
                  np.concatenate([o.normals for o in out]),
                  np.concatenate([o.wall_distance for o in out]))


def keep(layers: Layers, mask: np.ndarray) -> Layers:
    return Layers(layers.points[mask], layers.normals[mask], layers.wall_distance[mask])


def merge(first: Layers, second: Layers, tol: float) -> Layers:
    """first, then the points of second not within tol of a point already kept."""
    both = Layers(np.concatenate([first.points, second.points]),
                  np.concatenate([first.normals, second.normals]),
                  np.concatenate([first.wall_distance, second.wall_distance]))
    return keep(both, unique_mask(both.points, both.wall_distance, tol))


def unique_mask(points: np.ndarray, rank: np.ndarray, tol: float) -> np.ndarray:
    """Keep one point of each cluster closer than tol: the one nearest its wall face (the lowest
    rank), ties to the earlier; a grid hash keeps it O(n)."""
    order = np.lexsort((np.arange(points.shape[0]), rank))
    cell = np.floor(points / tol).astype(np.int64)
    taken: dict[tuple[int, int], list[int]] = {}
    out = np.zeros(points.shape[0], dtype=bool)
    for i in order:
        cx, cz = cell[i]
        clash = False
        for ox in (-1, 0, 1):
            for oz in (-1, 0, 1):
                for j in taken.get((cx + ox, cz + oz), ()):
                    if np.hypot(*(points[i] - points[j])) < tol:
                        clash = True
                        break
                if clash:
                    break
            if clash:
                break
        if not clash:
            out[i] = True
            taken.setdefault((cx, cz), []).append(i)
    return out


def not_in_fluid(layers: Layers, segments: np.ndarray, into_fluid: np.ndarray,
                 dx: float, n_layers: int) -> np.ndarray:
    """Points that lie on or behind the boundary lines near them (not in the water): the
    lengthened rows of one line must not poke out in front of another at a convex corner, and
    must stay where they fill a concave one."""
    p = layers.points
    reach = (n_layers + 0.5) * dx
    front_over = np.zeros(p.shape[0], dtype=bool)  # in front of a line, over the line
    front_beyond = np.zeros(p.shape[0], dtype=bool)  # in front of a line, beyond its ends
    on_a_line = np.zeros(p.shape[0], dtype=bool)  # on or just behind a line, over it
    for (x1, z1, x2, z2), (nx, nz) in zip(segments, into_fluid, strict=True):
        ex, ez = x2 - x1, z2 - z1
        length = np.hypot(ex, ez)
        along = ((p[:, 0] - x1) * ex + (p[:, 1] - z1) * ez) / length
        ahead = (p[:, 0] - x1) * nx + (p[:, 1] - z1) * nz
        over = (along > 0.25 * dx) & (along < length - 0.25 * dx)
        near_ends = (along > -reach) & (along < length + reach)
        # every row lies at least half a spacing behind its own line: a point in front of any
        # line, by however little, is in the water
        front = (ahead > 1e-6 * dx) & (ahead < reach)
        front_over |= front & over
        front_beyond |= front & ~over & near_ends
        on_a_line |= over & (ahead <= 1e-6 * dx) & (ahead > -reach)
    # beyond one line's end and on another line: a concave corner, filled; beyond an end and
    # on no line: poking out of a convex corner into the water
    return ~(front_over | (front_beyond & ~on_a_line))


def first_rows(lines: np.ndarray, into_fluid: np.ndarray, dx: float,
               free: np.ndarray) -> np.ndarray:
    """The lines of layer 0: each line moved half a spacing behind its face and lengthened as
    far at both ends, so that the rows of two lines meeting at a corner still close it, or
    shortened as far at a free end (free_ends), where the solid ends. Fluid that crosses one
    has gone through the boundary (a leak); between the face and layer 0 it has only pressed on
    it."""
    e = lines[:, 2:] - lines[:, :2]
    t = e / np.hypot(e[:, 0], e[:, 1])[:, None]
    shift = -ROW_OFFSET * dx * into_fluid
    sign = np.where(free, -1.0, 1.0)
    grow1 = ROW_OFFSET * dx * sign[:, :1] * t
    grow2 = ROW_OFFSET * dx * sign[:, 1:] * t
    return np.column_stack([lines[:, :2] + shift - grow1, lines[:, 2:] + shift + grow2])


def layered_boundary(wall_segs, bw_segs, bw_poly, paddle_seg, paddle_facing: float,
                     fluid: np.ndarray, dx: float, n_layers: int,
                     lattice: tuple[float, float, float] | None = None
                     ) -> tuple[Layers, Layers, np.ndarray]:
    """(fixed, paddle) layers of a scene: walls and the breakwater's face and crest, and the
    paddle's layers behind its line (towards -facing), none below its hinge; and the lines of
    the fixed boundary's layer 0 (first_rows). With `lattice` (the fluid's), the breakwater is
    the lattice's nodes inside it (lattice_face), else rows parallel to its lines."""
    paddle = empty_layers()
    if paddle_seg.shape[0]:
        normal = np.array([[paddle_facing, 0.0]])
        paddle = lay(paddle_seg, normal, dx, n_layers, extend_ends=False)
        paddle = keep(paddle, paddle.points[:, 1] <= paddle_seg[0, 3] + 1e-9)
    wall_normals = segment_normals(wall_segs) * fluid_side(wall_segs, fluid, dx)[:, None]
    others = np.concatenate([bw_segs, paddle_seg]) if bw_poly is not None else paddle_seg
    reach = (n_layers + ROW_OFFSET) * dx  # how far the paddle's rows stand behind it
    wall_free = free_ends(wall_segs, others, 0.5 * dx, paddle_seg, reach)
    on_lattice = sloped(wall_segs, dx) if lattice is not None else np.zeros(len(wall_segs), bool)
    walls = lay(wall_segs[~on_lattice], wall_normals[~on_lattice], dx, n_layers,
                free=wall_free[~on_lattice])
    if on_lattice.any():
        # sloped wall lines as the lattice's nodes behind them, as the breakwater's face; the
        # rows of level and plumb lines close their corners, and a node of the band nearer
        # than 0.9 pitch to one of their rows is left out, so the two do not crowd there
        rows_ends = wall_segs[~on_lattice].reshape(-1, 2)
        band_segs = wall_segs[on_lattice]
        joined = np.column_stack([
            np.any(np.hypot(*(rows_ends[None] - band_segs[:, None, k:k + 2]).transpose(2, 0, 1))
                   < 1e-9 * dx, axis=1) for k in (0, 2)]) if rows_ends.size else \
            np.zeros((len(band_segs), 2), dtype=bool)
        band_normals = wall_normals[on_lattice]
        band = lattice_band(band_segs, band_normals, lattice, dx, n_layers, joined)
        # a row's point behind a sloped line and nearer it than its own line (the lengthened
        # rows of a short crest reach under the slope) is the band's place: left out
        p = walls.points
        theirs = np.zeros(p.shape[0], dtype=bool)
        for seg, (nx, nz) in zip(band_segs, band_normals, strict=True):
            d = geo.distance_to_segments(p[:, 0], p[:, 1], seg[None, :])
            behind = (p[:, 0] - seg[0]) * nx + (p[:, 1] - seg[1]) * nz < 0.0
            theirs |= behind & (d < n_layers * dx) & (d < walls.wall_distance - 1e-9 * dx)
        walls = keep(walls, ~theirs)
        clear = 0.9 * min(lattice[1], lattice[2])
        lo, hi = band.points.min(axis=0) - clear, band.points.max(axis=0) + clear
        near = walls.points[np.all((walls.points >= lo) & (walls.points <= hi), axis=1)]
        if near.shape[0] and band.points.shape[0]:
            gap = np.min(np.hypot(band.points[:, None, 0] - near[None, :, 0],
                                  band.points[:, None, 1] - near[None, :, 1]), axis=1)
            band = keep(band, gap >= clear)
        walls = merge(walls, band, 0.5 * dx)
    lines, normals, free = wall_segs, wall_normals, wall_free
    if bw_poly is not None:
        face_normals = segment_normals(bw_segs)
        mid = 0.5 * (bw_segs[:, :2] + bw_segs[:, 2:]) + 1e-6 * face_normals
        inward = geo.inside_polygon(mid[:, 0], mid[:, 1], bw_poly)
        face_normals[inward] *= -1.0
        face_free = free_ends(bw_segs, np.concatenate([wall_segs, paddle_seg]), 0.5 * dx)
        face = (lattice_face(bw_segs, bw_poly, lattice, dx, n_layers) if lattice is not None
                else lay(bw_segs, face_normals, dx, n_layers, free=face_free))
        # wall rows inside the solid are replaced by the face's rows
        outline = np.column_stack([bw_poly, np.roll(bw_poly, -1, axis=0)])
        inside = geo.inside_polygon(walls.points[:, 0], walls.points[:, 1], bw_poly)
        near = geo.distance_to_segments(walls.points[:, 0], walls.points[:, 1], outline) < 0.5 * dx
        walls = merge(face, keep(walls, ~inside | near), 0.5 * dx)
        lines = np.concatenate([wall_segs, bw_segs])
        normals = np.concatenate([wall_normals, face_normals])
        free = np.concatenate([wall_free, face_free])
    else:
        walls = merge(walls, empty_layers(), 0.5 * dx)
    dry = not_in_fluid(walls, lines, normals, dx, n_layers)
    if bw_poly is not None:
        # inside the breakwater is never water: the bed runs on under the solid, and its line
        # must not strike the face's rows near the toe
        dry |= geo.inside_polygon(walls.points[:, 0], walls.points[:, 1], bw_poly)
    walls = keep(walls, dry)
    if paddle.points.shape[0]:
        # the paddle's own rows replace the walls' where they meet (the bed under the hinge)
        d = np.min(np.hypot(walls.points[:, None, 0] - paddle.points[None, :, 0],
                            walls.points[:, None, 1] - paddle.points[None, :, 1]), axis=1)
        behind = (walls.points[:, 0] - paddle_seg[0, 0]) * paddle_facing < -0.5 * dx
        above_hinge = walls.points[:, 1] > paddle_seg[0, 1] + 0.5 * dx
        walls = keep(walls, (d >= 0.5 * dx) & ~(behind & above_hinge))
    return walls, paddle, first_rows(lines, normals, dx, free)

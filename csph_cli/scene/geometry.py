"""Boundary lines as segments, the breakwater solid, and the distance / crossing tests on them."""

import math

import numpy as np


def polyline_segments(points) -> np.ndarray:
    """(k, 4) array of segments x1, z1, x2, z2 of a polyline given as [[x, z], ...]. A repeated
    point is no segment: a zero-length one has no direction (its normal and its boundary rows
    would be NaN)."""
    p = np.asarray(points, dtype=np.float64)
    seg = np.column_stack([p[:-1, 0], p[:-1, 1], p[1:, 0], p[1:, 1]])
    return seg[np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]) > 0.0]


def breakwater_polygon(toe_x: float, face_angle_deg: float, crest_z: float,
                       x_back: float) -> np.ndarray:
    """Corners of the breakwater solid: toe, top of the face, crest to x_back, down to the bed."""
    run = crest_z / math.tan(math.radians(face_angle_deg)) if face_angle_deg < 90.0 else 0.0
    top_x = toe_x + run
    return np.array([[toe_x, 0.0], [top_x, crest_z], [max(x_back, top_x), crest_z],
                     [max(x_back, top_x), 0.0]])


def points_along(segments: np.ndarray, spacing: float) -> np.ndarray:
    """Points every ~spacing along each segment, ends included, shared ends not repeated."""
    out = []
    for x1, z1, x2, z2 in segments:
        n = max(1, int(round(math.hypot(x2 - x1, z2 - z1) / spacing)))
        t = np.arange(n + 1) / n
        out.append(np.column_stack([x1 + t * (x2 - x1), z1 + t * (z2 - z1)]))
    if not out:
        return np.zeros((0, 2))
    return drop_close(np.concatenate(out), 0.5 * spacing)


def drop_close(points: np.ndarray, tol: float, keep: np.ndarray | None = None) -> np.ndarray:
    """Remove points closer than tol to an earlier point (or to any point of `keep`)."""
    kept: list[np.ndarray] = []
    ref = np.zeros((0, 2)) if keep is None else keep
    for p in points:
        if ref.shape[0] and np.min(np.hypot(*(ref - p).T)) < tol:
            continue
        kept.append(p)
        ref = np.vstack([ref, p])
    return np.array(kept).reshape(-1, 2)


def _feet(px: np.ndarray, pz: np.ndarray, segments: np.ndarray):
    """Per segment, the nearest point of it to each point (x, z)."""
    for x1, z1, x2, z2 in segments:
        ex, ez = x2 - x1, z2 - z1
        length2 = ex * ex + ez * ez
        t = np.zeros_like(px) if length2 == 0 else ((px - x1) * ex + (pz - z1) * ez) / length2
        t = np.clip(t, 0.0, 1.0)
        yield x1 + t * ex, z1 + t * ez


def distance_to_segments(px: np.ndarray, pz: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Shortest distance from each point to any of the segments."""
    best = np.full(px.shape, np.inf)
    for fx, fz in _feet(px, pz, segments):
        best = np.minimum(best, np.hypot(px - fx, pz - fz))
    return best


def nearest_on_segments(px: np.ndarray, pz: np.ndarray, segments: np.ndarray):
    """(distance, foot_x, foot_z): distance_to_segments and the nearest point of the segments
    (of the first, where several are as near)."""
    best = np.full(px.shape, np.inf)
    foot_x, foot_z = np.full(px.shape, np.nan), np.full(px.shape, np.nan)
    for fx, fz in _feet(px, pz, segments):
        d = np.hypot(px - fx, pz - fz)
        nearer = d < best
        best = np.where(nearer, d, best)
        foot_x, foot_z = np.where(nearer, fx, foot_x), np.where(nearer, fz, foot_z)
    return best, foot_x, foot_z


def crosses_segments(ax, az, bx, bz, segments: np.ndarray) -> np.ndarray:
    """Whether each short segment a-b crosses or touches any boundary segment."""
    hit = np.zeros(np.shape(ax), dtype=bool)
    for x1, z1, x2, z2 in segments:
        d1 = _orient(x1, z1, x2, z2, ax, az)
        d2 = _orient(x1, z1, x2, z2, bx, bz)
        d3 = _orient(ax, az, bx, bz, x1, z1)
        d4 = _orient(ax, az, bx, bz, x2, z2)
        # the bounding-box test rules out collinear segments that do not overlap
        boxes = ((np.minimum(ax, bx) <= max(x1, x2)) & (np.maximum(ax, bx) >= min(x1, x2))
                 & (np.minimum(az, bz) <= max(z1, z2)) & (np.maximum(az, bz) >= min(z1, z2)))
        hit |= (d1 * d2 <= 0) & (d3 * d4 <= 0) & boxes
    return hit


def _orient(x1, z1, x2, z2, px, pz):
    return (x2 - x1) * (pz - z1) - (z2 - z1) * (px - x1)


def inside_polygon(px: np.ndarray, pz: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd rule point-in-polygon test."""
    inside = np.zeros(px.shape, dtype=bool)
    n = poly.shape[0]
    for i in range(n):
        x1, z1 = poly[i]
        x2, z2 = poly[(i + 1) % n]
        if z1 == z2:
            continue
        straddles = (z1 > pz) != (z2 > pz)
        x_cross = x1 + (pz - z1) * (x2 - x1) / (z2 - z1)
        inside ^= straddles & (px < x_cross)
    return inside


def outside_convex(segments: np.ndarray, poly: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The parts of the segments outside the open convex polygon: a segment on its outline
    stays whole, one through it is split (Cyrus-Beck clipping)."""
    area = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    turn = 1.0 if area > 0 else -1.0  # inward side of each edge, for either orientation
    edges = np.column_stack([poly, np.roll(poly, -1, axis=0)])
    out = []
    for x1, z1, x2, z2 in segments:
        lo, hi = _inside_span(x1, z1, x2, z2, edges, turn, tol)
        if lo >= hi:
            out.append([x1, z1, x2, z2])
            continue
        for a, b in ((0.0, lo), (hi, 1.0)):
            if b - a > tol:
                out.append([x1 + a * (x2 - x1), z1 + a * (z2 - z1),
                            x1 + b * (x2 - x1), z1 + b * (z2 - z1)])
    return np.array(out, dtype=np.float64).reshape(-1, 4)


def _inside_span(x1, z1, x2, z2, edges, turn, tol):
    """Parameter interval [lo, hi] of segment 1-2 strictly inside the polygon (lo >= hi: none)."""
    lo, hi = 0.0, 1.0
    scale = tol * max(1.0, float(np.abs(edges).max()))
    for ax, az, bx, bz in edges:
        f0 = turn * _orient(ax, az, bx, bz, x1, z1) / math.hypot(bx - ax, bz - az)
        f1 = turn * _orient(ax, az, bx, bz, x2, z2) / math.hypot(bx - ax, bz - az)
        df = f1 - f0
        if abs(df) < scale:  # parallel to the edge: inside all along, or nowhere
            if f0 <= scale:
                return 1.0, 0.0
            continue
        t = -f0 / df
        if df > 0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
    return lo, hi

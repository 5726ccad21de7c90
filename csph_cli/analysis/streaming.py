"""Steady streaming: the period-averaged flow on a grid, its stream function and its cells.

Pure numpy on gridded fields, so every function is tested on analytic cellular flows.
Sense of rotation: in the (x, z) plane with z up, counterclockwise is positive (vorticity
dw/dx - du/dz > 0); the stream function psi (u = dpsi/dz, w = -dpsi/dx) has a maximum at the
centre of a counterclockwise cell and a minimum at a clockwise one.
"""

import math

import numpy as np


def mean_field(sum_u, sum_w, count, min_samples: int = 1):
    """(u_mean, w_mean, speed) from the accumulated sums; NaN where a cell saw too few samples."""
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(count >= min_samples, sum_u / count, np.nan)
        w = np.where(count >= min_samples, sum_w / count, np.nan)
    return u, w, np.hypot(u, w)


def always_wet(count: np.ndarray, fraction: float = 0.8) -> np.ndarray:
    """Cells that held water for the whole window: sample count at least `fraction` of the
    median count of the occupied cells. Cells near the free surface are wet only part of the
    period; their mean is biased (it averages crests only) and is left out."""
    occupied = count[count > 0]
    if occupied.size == 0:
        return np.zeros(count.shape, dtype=bool)
    return count >= fraction * np.median(occupied)


def residual_circulation(u: np.ndarray) -> np.ndarray:
    """u minus its depth mean in each column: the mean (Eulerian) return current below the
    troughs is uniform-ish in depth; removing it leaves the recirculation cells."""
    finite = np.isfinite(u)
    n = finite.sum(axis=1, keepdims=True)
    mean = np.where(finite, u, 0.0).sum(axis=1, keepdims=True) / np.maximum(n, 1)
    return u - mean


def stream_function(u: np.ndarray, dz: float) -> np.ndarray:
    """psi(x, z) = integral of u dz from the bottom of each column (dry cells count as still),
    on a grid indexed [ix, iz]; psi is NaN where u is."""
    filled = np.nan_to_num(u, nan=0.0)
    psi = np.cumsum(filled, axis=1) * dz - 0.5 * filled * dz  # midpoint rule at cell centres
    return np.where(np.isfinite(u), psi, np.nan)


def smooth(field: np.ndarray, passes: int = 2) -> np.ndarray:
    """A few passes of a 3x3 box average over the finite values (noise of the particle average)."""
    f = np.asarray(field, dtype=float)
    for _ in range(passes):
        ok = np.isfinite(f)
        v = np.pad(np.where(ok, f, 0.0), 1)
        n = np.pad(ok.astype(float), 1)
        total = sum(v[1 + i:v.shape[0] - 1 + i, 1 + j:v.shape[1] - 1 + j]
                    for i in (-1, 0, 1) for j in (-1, 0, 1))
        count = sum(n[1 + i:n.shape[0] - 1 + i, 1 + j:n.shape[1] - 1 + j]
                    for i in (-1, 0, 1) for j in (-1, 0, 1))
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.where(ok, total / count, np.nan)
    return f


def find_cells(x: np.ndarray, z: np.ndarray, psi: np.ndarray, radius: float,
               threshold: float = 0.15) -> list[dict]:
    """Recirculation cells: extrema of psi over a neighbourhood of `radius` (m), at cells whose
    eight neighbours are all wet, whose strength |psi - median of the neighbourhood| is at least
    `threshold` of the largest such strength.

    Returns cells sorted by x: centre (x, z), sense (+1 counterclockwise, -1 clockwise),
    strength (prominence: the depth of the extremum against the median of its neighbourhood)
    and psi there (|psi| is the flux the cell turns over, m^2/s).
    """
    dx = x[1] - x[0]
    r = max(1, int(round(radius / dx)))
    candidates = []
    nx, nz = psi.shape
    for i in range(1, nx - 1):
        for j in range(1, nz - 1):
            v = psi[i, j]
            ring = psi[i - 1:i + 2, j - 1:j + 2]
            if not math.isfinite(v) or not np.isfinite(ring).all():
                continue  # on the edge of the grid or of the water: not a centre
            block = psi[max(0, i - r):i + r + 1, max(0, j - r):j + r + 1]
            finite = block[np.isfinite(block)]
            if finite.size < 0.5 * block.size:
                continue  # at the edge of the water: not a centre
            for sense, is_extreme in ((1, v >= finite.max()), (-1, v <= finite.min())):
                if is_extreme:
                    strength = abs(v - float(np.median(finite)))
                    candidates.append({"x": float(x[i]), "z": float(z[j]), "sense": sense,
                                       "strength": strength, "psi": float(v)})
    if not candidates:
        return []
    top = max(c["strength"] for c in candidates)
    # one centre per cell: a flat top gives several equal extrema side by side; keep the
    # strongest of each sense within the radius
    cells: list[dict] = []
    for c in sorted(candidates, key=lambda c: -c["strength"]):
        if c["strength"] < threshold * top:
            break
        if all(o["sense"] != c["sense"] or math.hypot(o["x"] - c["x"], o["z"] - c["z"]) > radius
               for o in cells):
            cells.append(c)
    return sorted(cells, key=lambda c: c["x"])


def cell_spacing(cells: list[dict]) -> float:
    """Median x-distance between neighbouring cell centres."""
    xs = sorted(c["x"] for c in cells)
    return float(np.median(np.diff(xs))) if len(xs) > 1 else math.nan


def secondary_at_toe(cells: list[dict], toe_x: float, quarter: float) -> dict:
    """The main cell at the toe (the one turning over the largest flux |psi| within a quarter
    wave length of it) and whether another cell sits inside it (its centre within half a
    quarter wave length of the main one's) - the paper's secondary cell on the 2:1 slope."""
    near = [c for c in cells if abs(c["x"] - toe_x) <= quarter]
    if not near:
        return {"main": None, "secondary": None, "has_secondary": False}
    main = max(near, key=lambda c: abs(c["psi"]))
    inner = [c for c in near if c is not main
             and math.hypot(c["x"] - main["x"], c["z"] - main["z"]) <= 0.5 * quarter]
    second = max(inner, key=lambda c: abs(c["psi"])) if inner else None
    return {"main": main, "secondary": second, "has_secondary": second is not None}


def noise_ratio(u: np.ndarray) -> float:
    """RMS of the cell-to-cell scatter of u (u minus its 3x3 smoothed self) over the RMS of the
    smoothed field. Near 0: a smooth mean flow; near 1 or above: particle noise dominates and
    extrema of its stream function are not cells."""
    smooth_u = smooth(u, passes=1)
    scatter = u - smooth_u
    ok = np.isfinite(scatter) & np.isfinite(smooth_u)
    if not ok.any():
        return math.nan
    signal = math.sqrt(float(np.mean(smooth_u[ok] ** 2)))
    return math.sqrt(float(np.mean(scatter[ok] ** 2))) / signal if signal > 0 else math.inf

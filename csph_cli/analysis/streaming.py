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


# --- error bars from the spread of the period means -------------------------------------------
#
# Each whole period of the averaging window is averaged on its own (slot k of the accumulator);
# the N period means are treated as N independent measurements of the steady field. Their mean is
# the estimate, std(ddof=1) / sqrt(N) its standard error. The stream function is linear in u (for
# a fixed wet mask: smoothing, removing the depth mean and integrating are all linear), so psi of
# the mean flow is the mean of the period psi fields, and their spread is its error.

ALPHA = 0.05  # the chance, at most, that pure noise gives any found cell in the study region


def period_means(sum_u: np.ndarray, sum_w: np.ndarray, count: np.ndarray):
    """(u_k, w_k): the mean of each period slot (arrays shaped (n, nx, nz)); NaN where a slot
    saw no sample."""
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(count > 0, sum_u / count, np.nan)
        w = np.where(count > 0, sum_w / count, np.nan)
    return u, w


def wet_every_period(count: np.ndarray, fraction: float = 0.8) -> np.ndarray:
    """Cells wet all the time in every period slot (always_wet of each slot, all of them)."""
    return np.logical_and.reduce([always_wet(c, fraction) for c in count])


def period_fields(sum_u, sum_w, count, complete=None) -> dict:
    """The period means the error bars are built from: the complete slots when there are at
    least two (a partial last slot is left out of both the mean and its error), else the pooled
    mean of every sample as a single 'period' (its error is then undefined).

    Returns u_k, w_k (n, nx, nz; NaN outside `wet`), wet (nx, nz), n_periods, pooled."""
    sum_u, sum_w, count = (np.asarray(a) for a in (sum_u, sum_w, count))
    if sum_u.ndim == 2:
        sum_u, sum_w, count = sum_u[None], sum_w[None], count[None]
    complete = np.ones(count.shape[0], bool) if complete is None else np.asarray(complete, bool)
    pooled = int(complete.sum()) < 2
    if pooled:
        sum_u, sum_w, count = (a.sum(axis=0, keepdims=True) for a in (sum_u, sum_w, count))
    else:
        sum_u, sum_w, count = sum_u[complete], sum_w[complete], count[complete]
    u_k, w_k = period_means(sum_u, sum_w, count)
    wet = wet_every_period(count)
    u_k, w_k = (np.where(wet, f, np.nan) for f in (u_k, w_k))
    return {"u_k": u_k, "w_k": w_k, "wet": wet, "n_periods": u_k.shape[0], "pooled": pooled,
            "count": count.sum(axis=0)}


def mean_and_se(f_k: np.ndarray):
    """Mean over the periods (axis 0) and its standard error std(ddof=1) / sqrt(N); the error is
    NaN with a single period (no spread to judge it by)."""
    n = f_k.shape[0]
    mean = f_k.mean(axis=0)
    if n < 2:
        return mean, np.full(mean.shape, np.nan)
    return mean, f_k.std(axis=0, ddof=1) / math.sqrt(n)


def psi_periods(u_k: np.ndarray, dz: float, passes: int = 2) -> np.ndarray:
    """Stream function of each period's residual circulation (the same steps as for the mean:
    smooth, minus the depth mean, integrate from the bed), shaped like u_k."""
    return np.array([stream_function(residual_circulation(smooth(u, passes)), dz) for u in u_k])


def se_by_periods(f_k: np.ndarray, mask: np.ndarray) -> list[dict]:
    """Median standard error over `mask` from the first n periods, n = 2..N: how the error falls
    with the length of the window (about as 1/sqrt(n) for independent periods)."""
    out = []
    for n in range(2, f_k.shape[0] + 1):
        se = f_k[:n].std(axis=0, ddof=1) / math.sqrt(n)
        vals = se[mask & np.isfinite(se)]
        out.append({"periods": n, "median_se": float(np.median(vals)) if vals.size else math.nan})
    return out


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny, qab, qap, qam = 1e-300, a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        m2 = 2 * m
        for aa in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                   -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def _betainc(a: float, b: float, x: float) -> float:
    """Regularized incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_two_sided_p(t: float, dof: int) -> float:
    """P(|T| >= t) for Student's t with `dof` degrees of freedom."""
    if not math.isfinite(t):
        return 0.0 if t > 0 else math.nan
    return _betainc(0.5 * dof, 0.5, dof / (dof + t * t))


def t_critical(p: float, dof: int) -> float:
    """The t with P(|T| >= t) = p (two-sided), by bisection."""
    lo, hi = 0.0, 1.0
    while t_two_sided_p(hi, dof) > p:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_two_sided_p(mid, dof) > p else (lo, mid)
        if hi - lo < 1e-10 * hi:
            break
    return 0.5 * (lo + hi)


def significance_rule(n_periods: int, n_tests: int, alpha: float = ALPHA) -> dict:
    """The threshold a cell's t = |psi| / SE(psi) must pass to count as found: the two-sided
    Student-t quantile with N - 1 degrees of freedom at the level alpha / n_tests (Bonferroni
    over every wet grid point of the study region, where a cell centre could be), so that pure
    noise gives any found cell in the region with a chance of at most alpha, however the extrema
    were picked. Undefined (nothing is found) with fewer than two periods."""
    n_tests = max(1, int(n_tests))
    if n_periods < 2:
        return {"determined": False, "alpha": alpha, "n_tests": n_tests, "dof": 0,
                "t_critical": math.nan,
                "note": "one period (or less): no spread of period means, so no error bar; "
                        "nothing counts as found (the noise ratio is the only guide)"}
    dof = n_periods - 1
    return {"determined": True, "alpha": alpha, "n_tests": n_tests, "dof": dof,
            "t_critical": t_critical(alpha / n_tests, dof),
            "note": f"found: |psi| > t_critical x SE(psi) at the centre; t_critical is the "
                    f"two-sided Student-t ({dof} dof) quantile at {alpha:g} / {n_tests} "
                    f"(Bonferroni over the wet grid points of the region): a family-wise "
                    f"confidence of {100 * (1 - alpha):g} %"}


def judge_cells(cells: list[dict], x: np.ndarray, z: np.ndarray, psi_se: np.ndarray,
                rule: dict) -> list[dict]:
    """Add to each cell its SE(psi), t = |psi| / SE, the pointwise and family-wise two-sided p,
    its confidence (1 - family-wise p) and whether it is found (t > rule's t_critical)."""
    for c in cells:
        i, j = int(np.argmin(np.abs(x - c["x"]))), int(np.argmin(np.abs(z - c["z"])))
        se = float(psi_se[i, j])
        c["rotation"] = "anticlockwise" if c["sense"] > 0 else "clockwise"
        c["se_psi"] = se if math.isfinite(se) else None
        if not rule["determined"] or not math.isfinite(se):
            c.update({"t": None, "p_pointwise": None, "p_family": None, "confidence": None,
                      "found": False})
            continue
        t = abs(c["psi"]) / se if se > 0 else (math.inf if c["psi"] != 0 else math.nan)
        p = t_two_sided_p(t, rule["dof"]) if not math.isnan(t) else math.nan
        p_family = min(1.0, p * rule["n_tests"]) if math.isfinite(p) else math.nan
        c.update({"t": t if math.isfinite(t) else None, "p_pointwise": p, "p_family": p_family,
                  "confidence": 1.0 - p_family if math.isfinite(p_family) else None,
                  "found": bool(t > rule["t_critical"])})
    return cells


def secondary_verdict(cells: list[dict], toe_x: float, quarter: float) -> dict:
    """The paper's secondary cell at the toe, judged: 'yes' when a found cell sits inside a found
    main cell at the toe (secondary_at_toe over the found cells); 'not significant' when only
    unfound extrema make one, or nothing at the toe is found; 'no' when a found main cell has no
    other extremum inside it. `confidence` is that of the cell the verdict rests on (the
    secondary for yes / not significant, the main cell for no)."""
    found = secondary_at_toe([c for c in cells if c.get("found")], toe_x, quarter)
    every = secondary_at_toe(cells, toe_x, quarter)
    if found["has_secondary"]:
        return {"verdict": "yes", "main": found["main"], "secondary": found["secondary"],
                "confidence": found["secondary"]["confidence"]}
    if found["main"] is not None and not every["has_secondary"]:
        return {"verdict": "no", "main": found["main"], "secondary": None,
                "confidence": found["main"]["confidence"]}
    second = every["secondary"]
    return {"verdict": "not significant", "main": found["main"] or every["main"],
            "secondary": second, "confidence": second["confidence"] if second else None}

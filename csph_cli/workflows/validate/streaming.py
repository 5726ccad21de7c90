"""`csph validate streaming`: the bed streaming of the standing wave at a vertical wall against
Longuet-Higgins (1953), and its cells against L/4 (Carter, Liu & Mei 1973).

The flume is the breakwater study's vertical-wall case (flap at x = 0, wall at 8 m, d 0.3 m,
T 2.41 s, H 0.06 m) with an absorbing paddle, so that the standing wave is steady, and the
streaming averaged over 10 periods from 9 T. In each of the lowest rows of the averaging grid the
period-mean seaward velocity -u(x) (the theory's direction: away from the wall) over the wave
length in front of the wall is fitted by least squares with

    -u = A sin(2 k x_w) + B cos(2 k x_w) + C,      x_w = wall - x,

period by period (the spread of the N fits is A's standard error), against
A_LH = -(3/8) a^2 omega k / sinh^2(kd) (analysis/theory.py), a the standing wave's amplitude at
its antinode: measured (a_i + a_r of the gauges' envelope over the same window) and the target
(H, full reflection). The row below d/3 where |A| is largest is the edge of the model's boundary
layer (its effective viscosity is the artificial one, some 1e-3 m2/s, so the layer is a few cm).
The cells' spacing: the wavenumber kappa of the best fit u = A sin(kappa x_w + phi) + C over
a scan, spacing pi / kappa, against L/4 = pi / (2 k).
"""

import math
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from ...analysis import theory
from ...analysis.reflection import envelope_reflection
from ...analysis.standing import harmonic_fit
from ...case import case_from_dict, load_case
from ...case import reference as ref
from ...case.presets import overlay
from ...output import write_json, write_text
from ...output.report import figure, markdown_table, save, text_table
from ...run.runner import read_summary, run_case

DEPTH, PERIOD, HEIGHT = (ref.STUDY[k] for k in ("depth", "period", "height"))
WALL, PADDLE = 8.0, 0.0
START_PERIODS, PERIODS = 9, 10
SPACING = 0.03
NEAR_BED = DEPTH / 3  # the grid rows examined: centres above the bed, below d/3
GAUGE_X = np.round(WALL - 0.05 - 0.1 * np.arange(30), 2)  # the study's reflection row
# the Eulerian mean near the bed: velocity gauges one spacing up (the middle of the bed
# layer's band of two rows) over the wave length before the wall
BED_GAUGE_X = np.round(WALL - 0.025 - 0.05 * np.arange(80), 3)


def case_data(spacing: float, sph: dict | None, out: Path) -> dict:
    """The study's vertical-wall flume, absorbing, averaged over the steady state."""
    start = START_PERIODS * PERIOD
    return {
        "name": "streaming_wall", "fluid": {"spacing": spacing, "depth": DEPTH},
        "geometry": {"walls": [[[-0.1, 0.0], [WALL + 0.6, 0.0]]],
                     "wavemaker": {"type": "flap", "x": PADDLE, "top_z": 0.6, "period": PERIOD,
                                   "height": HEIGHT, "ramp": 2 * PERIOD,
                                   "absorption": "active"},
                     "breakwater": {"toe_x": WALL, "slope": "vertical", "crest_z": 0.6}},
        "sph": dict(sph or {"scheme": "modern"}),
        "time": {"end": start + PERIODS * PERIOD + 0.05},
        "output": {"frames_every": 0, "dir": str(out)},
        "analysis": {"steady_streaming": {"start": start, "periods": PERIODS, "cell": 0.02}},
        "gauges": {"every": 0.02, "points": [{"name": f"eta_r{i:02d}", "kind": "surface",
                                              "x": float(x)} for i, x in enumerate(GAUGE_X)]
                   + [{"name": f"u_bed{i:02d}", "kind": "velocity", "x": float(x),
                       "z": spacing} for i, x in enumerate(BED_GAUGE_X)]},
    }


def standing_amplitude(run_dir: Path, t_lo: float, t_hi: float, k: float) -> dict:
    """a = a_i + a_r (the antinode's amplitude) and Kr from the reflection row's envelope."""
    with xr.open_dataset(run_dir / "gauges.nc") as ds:
        t = ds["time"].values
        names = sorted(n for n in ds.data_vars if n.startswith("eta_r"))
        xs = np.array([float(ds[n].attrs["gauge_x"]) for n in names])
        eta = np.column_stack([ds[n].values for n in names])
    win = (t >= t_lo) & (t <= t_hi)
    _, amp, _ = harmonic_fit(t[win], eta[win], 2 * math.pi / PERIOD)
    env = envelope_reflection(amp, WALL - xs, k)
    return {"a": 0.5 * env["H_max"], "Kr": env["Kr"]}


def seaward(u_flume: np.ndarray) -> np.ndarray:
    """The mean flow away from the wall, the theory's direction (x_w = wall - x grows seaward),
    from the flume's u (positive towards +x, the wall)."""
    return -np.asarray(u_flume)


def fit_row(xw: np.ndarray, u: np.ndarray, kappa: float) -> tuple[float, float, float]:
    """(A, B, C) of u = A sin(kappa x_w) + B cos(kappa x_w) + C, NaNs left out."""
    ok = np.isfinite(u)
    if ok.sum() < 5:
        return math.nan, math.nan, math.nan
    basis = np.column_stack([np.sin(kappa * xw[ok]), np.cos(kappa * xw[ok]), np.ones(ok.sum())])
    coef, *_ = np.linalg.lstsq(basis, u[ok], rcond=None)
    return float(coef[0]), float(coef[1]), float(coef[2])


def best_wavenumber(xw: np.ndarray, u: np.ndarray, k: float) -> float:
    """kappa in [1.2 k, 2.8 k] whose sinusoid (free phase and offset) fits u best."""
    best, best_res = math.nan, math.inf
    ok = np.isfinite(u)
    for kappa in np.linspace(1.2 * k, 2.8 * k, 161):
        a, b, c = fit_row(xw, u, kappa)
        res = np.sum((u[ok] - a * np.sin(kappa * xw[ok]) - b * np.cos(kappa * xw[ok]) - c) ** 2)
        if res < best_res:
            best, best_res = float(kappa), res
    return best


def before_wall(x: np.ndarray) -> np.ndarray:
    """Which of x lie within the wave length before the wall: the span every row, band and gauge
    profile is fitted over."""
    return (x < WALL) & (x > WALL - theory.wavelength(PERIOD, DEPTH))


def longuet_higgins_A(a: float) -> float:
    """A_LH = -(3/8) a^2 omega k / sinh^2(kd): the theory's amplitude of sin(2 k x_w) in the
    seaward bed streaming of a standing wave of amplitude a at the study's flume."""
    k = theory.wavenumber(PERIOD, DEPTH)
    return -0.375 * (2 * math.pi / PERIOD) * k / math.sinh(k * DEPTH) ** 2 * a ** 2


def band_over_window(run_dir: Path, t_lo: float, t_hi: float):
    """(x, band mean, edge streaming) per station averaged over the whole periods of
    bed_layer_periods.csv that lie within [t_lo, t_hi] (the streaming's own window), and how
    many periods; None without the file or such a period."""
    path = run_dir / "bed_layer_periods.csv"
    if not path.exists():
        return None
    table = np.genfromtxt(path, delimiter=",", names=True)
    slack = 0.1 * PERIOD  # a sample lands within a step of the period's end
    inside = (table["t_s"] - PERIOD >= t_lo - slack) & (table["t_s"] <= t_hi + slack)
    ends = np.unique(table["t_s"][inside])
    if ends.size == 0:
        return None
    x = np.unique(table["x_m"])
    band = np.full((ends.size, x.size), np.nan)
    edge = np.full((ends.size, x.size), np.nan)
    for p, t_end in enumerate(ends):
        rows = table[table["t_s"] == t_end]
        where = np.searchsorted(x, rows["x_m"])
        band[p, where], edge[p, where] = rows["band_mean_m_s"], rows["edge_streaming_m_s"]
    with warnings.catch_warnings():  # a station over the structure is NaN in every period
        warnings.simplefilter("ignore", RuntimeWarning)
        return x, np.nanmean(band, axis=0), np.nanmean(edge, axis=0), int(ends.size)


def bed_layer_budget(run_dir: Path, a: float, edge_A: float,
                     window: tuple[float, float] | None = None) -> dict | None:
    """Where the edge row's shortfall against Longuet-Higgins lies, on a run with
    `sph.bed_layer`: the edge streaming that the treatment imposed from the band's own
    oscillation, and the band's mean, each projected on sin(2 k x_w) over the wave length
    before the wall as the rows are, against the theory for the measured a and against each
    other; and the band's orbital amplitude |U| against linear theory's a omega / sinh(kd)
    |sin k x_w| (bed_layer.csv, the last window). The band and the streaming imposed are the
    means over the streaming's own `window` (bed_layer_periods.csv) where the run wrote it,
    else the last window's (`periods` 1). None without bed_layer.csv."""
    path = run_dir / "bed_layer.csv"
    if not path.exists():
        return None
    k = theory.wavenumber(PERIOD, DEPTH)
    omega = 2 * math.pi / PERIOD
    table = np.genfromtxt(path, delimiter=",", names=True)
    over = band_over_window(run_dir, *window) if window is not None else None
    if over is not None:
        x_b, band_u, edge_u, periods = over
    else:
        x_b, band_u, edge_u, periods = (table["x_m"], table["band_mean_m_s"],
                                        table["edge_streaming_m_s"], 1)
    region_b = before_wall(x_b)
    xw_b = WALL - x_b[region_b]
    imposed = fit_row(xw_b, seaward(edge_u[region_b]), 2 * k)[0]
    band = fit_row(xw_b, seaward(band_u[region_b]), 2 * k)[0]
    lh = longuet_higgins_A(a)
    x = table["x_m"]
    region = before_wall(x)
    shape = np.abs(np.sin(k * (WALL - x[region])))
    amp = table["amplitude_m_s"][region]
    ok = np.isfinite(amp)
    linear = a * omega / math.sinh(k * DEPTH)
    return {"A_imposed": imposed, "A_band": band, "periods": periods,
            "imposed_over_theory": imposed / lh,
            "band_over_imposed": band / imposed, "edge_over_band": edge_A / band,
            "band_U_over_linear": float(np.sum(amp[ok] * shape[ok]) / np.sum(shape[ok] ** 2))
            / linear}


def eulerian_bed(run_dir: Path, t_lo: float, t_hi: float, k: float, n: int) -> dict | None:
    """The bed gauges' (velocity gauges one spacing up) seaward mean flow over each of the n
    periods from t_lo, each fitted with A sin(2 k x_w) + B cos + C as the grid's rows are: A of
    the periods' mean profile and its standard error; None for a run without them."""
    with xr.open_dataset(run_dir / "gauges.nc") as ds:
        names = sorted(v for v in ds.data_vars if v.startswith("u_bed") and v.endswith("_u"))
        if not names:
            return None
        t = ds["time"].values
        x = np.array([float(ds[v].attrs["gauge_x"]) for v in names])
        z = float(ds[names[0]].attrs["gauge_z"])
        u = seaward(np.column_stack([ds[v].values for v in names]))
    region = before_wall(x)
    xw = WALL - x[region]
    edges = t_lo + (t_hi - t_lo) * np.arange(n + 1) / n
    means = np.array([np.nanmean(u[(t >= a) & (t < b)][:, region], axis=0)
                      for a, b in zip(edges[:-1], edges[1:], strict=True)])
    per = np.array([fit_row(xw, row, 2 * k)[0] for row in means])
    a_mean = fit_row(xw, means.mean(axis=0), 2 * k)[0]
    return {"z": z, "A": a_mean, "A_se": float(np.std(per, ddof=1) / math.sqrt(n))
            if n > 1 else math.nan, "u": means.mean(axis=0).tolist(), "x_from_wall": xw.tolist()}


def measure(run_dir: Path) -> dict:
    """The bed streaming of one finished run against the theory."""
    k = theory.wavenumber(PERIOD, DEPTH)
    L = 2 * math.pi / k
    with xr.open_dataset(run_dir / "streaming.nc") as ds:
        x, z = ds["x"].values, ds["z"].values
        u_k = seaward(ds["u_period"].values)
        complete = ds["period_complete"].values.astype(bool)
        t_lo, t_hi = float(ds.attrs["window_start_s"]), float(ds.attrs["window_end_s"])
    u_k = u_k[complete] if complete.sum() >= 2 else u_k
    n = u_k.shape[0]
    region = before_wall(x)
    xw = WALL - x[region]
    stand = standing_amplitude(run_dir, t_lo, t_hi, k)
    rows = []
    for j in np.flatnonzero((z > 0) & (z < NEAR_BED)):
        per = np.array([fit_row(xw, u_k[p, region, j], 2 * k) for p in range(n)])
        mean_u = np.nanmean(u_k[:, region, j], axis=0)
        a_mean = fit_row(xw, mean_u, 2 * k)[0]
        se = float(np.nanstd(per[:, 0], ddof=1) / math.sqrt(n)) if n > 1 else math.nan
        kappa = best_wavenumber(xw, mean_u, k)
        rows.append({"z": float(z[j]), "A": a_mean, "A_se": se,
                     "ratio_measured_a": a_mean / longuet_higgins_A(stand["a"]),
                     "ratio_target": a_mean / longuet_higgins_A(HEIGHT),
                     "cell_spacing": math.pi / kappa, "cell_spacing_over_quarter_L":
                         (math.pi / kappa) / (L / 4), "u": mean_u.tolist()})
    best = max(rows, key=lambda r: abs(r["A"]) if math.isfinite(r["A"]) else -1)
    eulerian = eulerian_bed(run_dir, t_lo, t_hi, k, n)
    if eulerian is not None:
        eulerian["ratio_measured_a"] = eulerian["A"] / longuet_higgins_A(stand["a"])
    summary = read_summary(run_dir)
    label = load_case(run_dir / "case.yaml").sph.label  # the scheme and what departs from it
    return {"run": str(run_dir), "scheme": label, "spacing": summary["spacing"],
            "status": summary["status"], "wall_time_s": summary["wall_time_s"],
            "periods": n, "window_s": [t_lo, t_hi], "a_measured": stand["a"], "Kr": stand["Kr"],
            "A_theory_measured_a": longuet_higgins_A(stand["a"]),
            "A_theory_target": longuet_higgins_A(HEIGHT), "rows": rows, "edge": best,
            "bed_layer": bed_layer_budget(run_dir, stand["a"], best["A"], (t_lo, t_hi)),
            "eulerian": eulerian,
            "x_from_wall": xw.tolist(), "quarter_L": L / 4}


HEADER = ["scheme", "dx", "periods", "a (m)", "edge z (m)", "A (m/s)", "SE", "A / LH (a)",
          "A / LH (H)", "cell spacing / (L/4)", "wall (s)"]


def row_of(m: dict) -> list:
    e = m["edge"]
    return [m["scheme"], m["spacing"], m["periods"], m["a_measured"], e["z"], e["A"], e["A_se"],
            e["ratio_measured_a"], e["ratio_target"], e["cell_spacing_over_quarter_L"],
            m["wall_time_s"]]


def figure_of(results: list[dict], out: Path) -> str:
    fig, ax = figure(figsize=(9, 4))
    xs = np.linspace(0, results[0]["quarter_L"] * 4, 200)
    for m in results:
        e = m["edge"]
        ax.plot(m["x_from_wall"], e["u"], "o-", ms=3, lw=0.8,
                label=f"{m['scheme']} dx {m['spacing']} (z {e['z']:.3f} m)")
        ax.plot(xs, theory.standing_wave_bed_streaming(xs, m["a_measured"], PERIOD, DEPTH), "--",
                lw=0.8, label=f"Longuet-Higgins, measured a = {m['a_measured']:.3f} m")
    ax.plot(xs, theory.standing_wave_bed_streaming(xs, HEIGHT, PERIOD, DEPTH), "k:",
            label=f"Longuet-Higgins, a = H = {HEIGHT} m")
    for q in range(1, 4):
        ax.axvline(q * results[0]["quarter_L"], color="0.8", lw=0.6)
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel("distance from the wall (m); grey: every L/4")
    ax.set_ylabel("period-mean seaward velocity -u near the bed (m/s)")
    ax.legend(fontsize=7)
    save(fig, out / "bed_streaming.png")
    return "bed_streaming.png"


def budget_lines(results: list[dict]) -> list[str]:
    """The report's account of the edge row's ratio on runs with `sph.bed_layer`: the product
    of what the band's oscillation asks (imposed / LH), what the band holds of it, and what the
    edge row carries of the band's mean."""
    lines = []
    for m in results:
        e = m.get("eulerian")
        if e:
            lines.append(
                f"- {m['scheme']}, dx {m['spacing']}: the Eulerian mean {e['z']:.3f} m up "
                f"(velocity gauges every 0.05 m, the periods' means): A {e['A']:.5f} +- "
                f"{e['A_se']:.5f} m/s, {e['ratio_measured_a']:.3f} of Longuet-Higgins (a); "
                f"the grid's edge row is the particles' mean in its cells, a mass-flux mean.")
        b = m.get("bed_layer")
        if b:
            lines.append(
                f"- {m['scheme']}, dx {m['spacing']} (the band over {b.get('periods', 1)} "
                f"period(s)): the edge streaming imposed from the "
                f"band's oscillation {b['imposed_over_theory']:.3f} of Longuet-Higgins (a); the "
                f"band's mean {b['band_over_imposed']:.3f} of it; the edge row "
                f"{b['edge_over_band']:.3f} of the band's mean; the band's |U| "
                f"{b['band_U_over_linear']:.3f} of linear theory's for the measured a.")
    return lines + [""] if lines else []


def run_streaming(out: Path, schemes=("paper", "modern"), spacing: float | None = None,
                  runs: list[Path] | None = None, progress: bool = False, echo=print,
                  sph: dict | None = None) -> dict:
    """Run the flume for each scheme (or measure finished `runs`), then report. sph: keys laid
    over each scheme (`csph validate streaming --set sph.KEY=VALUE`)."""
    out.mkdir(parents=True, exist_ok=True)
    if not runs:
        runs = []
        for scheme in schemes:
            run_dir = out / f"run_{scheme}"
            case = case_from_dict(case_data(spacing or SPACING,
                                            overlay(sph or {}, {"scheme": scheme}), run_dir),
                                  source="validate streaming")
            run_case(case, run_dir, progress=progress)
            runs.append(run_dir)
    results = [measure(Path(r)) for r in runs]
    fig = figure_of(results, out)
    data = {"case": "streaming", "reference": "Longuet-Higgins (1953); Carter, Liu & Mei (1973)",
            "results": [{k: v for k, v in m.items() if k not in ("x_from_wall",)}
                        for m in results], "figures": [fig]}
    write_json(out / "validation.json", data)
    rows = [row_of(m) for m in results]
    write_text(out / "report.md", "\n".join([
        "# Validation: steady streaming at a vertical wall", "",
        __doc__.split("\n\n", 1)[1].strip(), "",
        markdown_table(HEADER, rows), "",
        "A: the fitted amplitude of sin(2 k x_w) of the seaward mean flow (-u) in the row where "
        "it is largest (negative: towards the wall near it, i.e. from the nodes to the "
        "antinodes, as the theory). "
        "A / LH (a): against the theory with the measured standing amplitude; (H): with the "
        "target's. SE: the spread of the period-by-period fits / sqrt(N).", "",
        *budget_lines(results),
        f"![bed streaming]({fig})", ""]))
    echo(text_table(HEADER, rows))
    return data

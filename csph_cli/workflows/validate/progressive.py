"""`csph validate progressive_streaming`: the mean flow under a progressive wave over a flat
bed, Eulerian and Lagrangian, against Longuet-Higgins (1953).

A periodic flume one wave length long (`geometry.periodic: x`, L 2 m, d 0.3 m) is started from
a linear wave (`initial_wave`, H 0.05 m, kd 0.94), no paddle, no wall across it. Over the
window (the last 10 of 16 periods) it measures:
- the wave: the first harmonic of a row of surface gauges, period by period; a = sqrt(<a_i^2>)
  over the window (the streaming goes as a^2), and its decay;
- the Eulerian mean: velocity gauges in columns across the period, time-mean per period,
  averaged over x (the mean flow is uniform in x); the row below d/3 where it is largest is
  the edge of the model's bed layer, against (3/4) U^2 k / omega, U = a omega / sinh(k d);
- the Lagrangian mean: each particle's displacement over each period (frames one period apart,
  tracked by id, taken the short way round the seam), binned by height; at the edge row against
  (5/4) U^2 k / omega, and its excess over the Eulerian mean through the depth against the Stokes
  drift a^2 omega k cosh(2 k s) / (2 sinh^2 k d).
The standard errors are the spread of the period means over sqrt(N).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import meshio
import numpy as np
import xarray as xr

from ...analysis import theory
from ...analysis.standing import harmonic_fit
from ...case import case_from_dict
from ...case.presets import overlay
from ...output import write_json, write_text
from ...output.frames import read_pvd_files, read_pvd_times
from ...output.report import figure, markdown_table, save, text_table
from ...run.runner import run_case
from ...scene.initial_wave import wave_start

DEPTH, LENGTH, HEIGHT = 0.3, 2.0, 0.05
PERIODS, FROM = 16, 6  # simulated; the window starts after FROM periods
SPACING = 0.02
COLUMNS = 8  # gauge columns across the period
SAMPLES = 40  # gauge samples a period
NEAR_BED = DEPTH / 3
# the wall and viscosity treatments compared, each sph keys laid over the default scheme
ROWS = {"modern": {}, "modern, no_slip": {"mdbc_velocity": "no_slip"},
        "modern, free_slip": {"mdbc_velocity": "free_slip"},
        "modern, bed_layer": {"mdbc_velocity": "free_slip", "bed_layer": {}},
        "paper": {"scheme": "paper"}}
GOAL = 0.10  # within 10 % of Longuet-Higgins (issue 26)
# a wave that has lost more than half its height by the window's end carries no streaming to
# judge (the paper's scheme damps a free wave so): its row is reported, not judged
KEPT = 0.5


def wave() -> tuple[float, float]:
    """(k, omega) of the flume's wave, as the scene starts it."""
    w = wave_start(HEIGHT, 1, LENGTH, DEPTH, theory.G)
    return w.wavenumber, w.omega


def gauge_rows(spacing: float) -> int:
    """The velocity gauges' rows, a spacing apart: below the trough by a spacing or more."""
    return int((DEPTH - 0.5 * HEIGHT - 2.0 * spacing) / spacing)


def case_data(spacing: float, sph: dict, out: Path) -> dict:
    k, omega = wave()
    period = 2.0 * math.pi / omega
    xs = [(i + 0.5) * LENGTH / COLUMNS + 0.25 * spacing for i in range(COLUMNS)]
    rows = gauge_rows(spacing)
    points = [{"name": f"eta{i}", "kind": "surface", "x": x} for i, x in enumerate(xs)]
    points += [{"name": f"u{i}_{j:03d}", "kind": "velocity", "x": x, "z": (j + 0.5) * spacing}
               for i, x in enumerate(xs) for j in range(rows)]
    return {
        "name": "progressive_streaming",
        "fluid": {"spacing": spacing, "depth": DEPTH},
        "geometry": {"walls": [[[0.0, 0.0], [LENGTH, 0.0]]], "periodic": "x"},
        "initial_wave": {"height": HEIGHT, "wave_lengths": 1},
        "sph": sph,
        "time": {"end": PERIODS * period + 1e-6},
        "output": {"dir": str(out), "frames_every": period},
        "gauges": {"every": period / SAMPLES, "points": points},
    }


def _period_windows(t: np.ndarray, period: float) -> list[np.ndarray]:
    return [(t >= p * period - 1e-9) & (t < (p + 1) * period - 1e-9)
            for p in range(FROM, PERIODS)]


def wave_amplitude(ds: xr.Dataset, period: float) -> dict:
    t = ds["time"].values
    names = sorted(n for n in ds.data_vars if n.startswith("eta"))
    eta = np.column_stack([ds[n].values for n in names])
    omega = 2.0 * math.pi / period
    per = []
    for win in _period_windows(t, period):
        _, amp, _ = harmonic_fit(t[win], eta[win], omega)
        per.append(float(np.mean(amp)))
    per = np.array(per)
    return {"a": float(np.sqrt(np.mean(per ** 2))), "a_first": float(per[0]),
            "a_last": float(per[-1]), "a_start": 0.5 * HEIGHT}


def eulerian_mean(ds: xr.Dataset, period: float, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """The period means of u at each row, averaged over the columns: (mean, SE) over rows."""
    t = ds["time"].values
    u = np.stack([np.column_stack([ds[f"u{i}_{j:03d}_u"].values for j in range(rows)])
                  for i in range(COLUMNS)])  # (columns, time, rows)
    per = np.array([np.nanmean(u[:, win, :], axis=(0, 1)) for win in _period_windows(t, period)])
    return per.mean(axis=0), per.std(axis=0, ddof=1) / math.sqrt(per.shape[0])


def _fluid_by_id(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    mesh = meshio.read(path)
    d = mesh.point_data
    fluid = d["kind"] == 0
    order = np.argsort(d["id"][fluid])
    return (d["id"][fluid][order], mesh.points[fluid, 0][order], mesh.points[fluid, 2][order])


def lagrangian_mean(run_dir: Path, period: float, spacing: float,
                    bins: int) -> tuple[np.ndarray, np.ndarray]:
    """Each particle's drift over each whole period, binned by its mean height (bins of one
    spacing from the bed): (mean, SE) per bin over the periods."""
    files = read_pvd_files(run_dir / "frames.pvd")
    times = np.array(read_pvd_times(run_dir / "frames.pvd"))
    picks = [int(np.argmin(np.abs(times - p * period))) for p in range(FROM, PERIODS + 1)]
    frames = [_fluid_by_id(run_dir / files[i]) for i in picks]
    per = []
    for (id0, x0, z0), (id1, x1, z1), i0, i1 in zip(frames, frames[1:], picks, picks[1:],
                                                    strict=False):
        both, a, b = np.intersect1d(id0, id1, return_indices=True)
        dx_move = (x1[b] - x0[a] + 0.5 * LENGTH) % LENGTH - 0.5 * LENGTH
        drift = dx_move / (times[i1] - times[i0])
        row = np.floor(0.5 * (z0[a] + z1[b]) / spacing).astype(int)
        ok = (row >= 0) & (row < bins)
        sums = np.bincount(row[ok], weights=drift[ok], minlength=bins)
        counts = np.bincount(row[ok], minlength=bins)
        per.append(np.where(counts > 0, sums / np.maximum(counts, 1), np.nan))
    per = np.array(per)
    seen = np.isfinite(per).sum(axis=0)  # the bins above the crests hold nobody
    mean, se = np.full(bins, np.nan), np.full(bins, np.nan)
    ok = seen >= 2
    mean[ok] = np.nanmean(per[:, ok], axis=0)
    se[ok] = np.nanstd(per[:, ok], axis=0, ddof=1) / np.sqrt(seen[ok])
    return mean, se


def measure(run_dir: Path, spacing: float) -> dict:
    k, omega = wave()
    period = 2.0 * math.pi / omega
    rows = gauge_rows(spacing)
    with xr.open_dataset(run_dir / "gauges.nc") as ds:
        ds = ds.load()
    amp = wave_amplitude(ds, period)
    z = (np.arange(rows) + 0.5) * spacing
    u_e, u_e_se = eulerian_mean(ds, period, rows)
    bins = int(math.ceil((DEPTH + HEIGHT) / spacing))
    u_l, u_l_se = lagrangian_mean(run_dir, period, spacing, bins)
    e_theory, l_theory = theory.progressive_bed_streaming(2.0 * amp["a"], omega, k, DEPTH)
    near = np.flatnonzero(z < NEAR_BED)
    edge = int(near[np.argmax(u_e[near])])
    drift = theory.stokes_drift(z, 2.0 * amp["a"], omega, k, DEPTH)
    excess = u_l[:rows] - u_e
    interior = np.arange(edge + 1, rows)
    stokes_ratio = float(np.sum(excess[interior] * drift[interior])
                         / np.sum(drift[interior] ** 2)) if interior.size else math.nan
    return {
        "run": str(run_dir), "spacing": spacing, "period": period, "wavenumber": k,
        "wave": amp, "judged": amp["a_last"] >= KEPT * amp["a_start"], "edge_z": float(z[edge]),
        "eulerian_edge": float(u_e[edge]), "eulerian_edge_se": float(u_e_se[edge]),
        "eulerian_theory": e_theory, "eulerian_ratio": float(u_e[edge] / e_theory),
        "lagrangian_edge": float(u_l[edge]), "lagrangian_edge_se": float(u_l_se[edge]),
        "lagrangian_theory": l_theory, "lagrangian_ratio": float(u_l[edge] / l_theory),
        "stokes_drift_ratio": stokes_ratio,
        "z": z.tolist(), "eulerian": u_e.tolist(), "eulerian_se": u_e_se.tolist(),
        "z_lagrangian": ((np.arange(bins) + 0.5) * spacing).tolist(),
        "lagrangian": u_l.tolist(), "lagrangian_se": u_l_se.tolist(),
        "stokes_drift": drift.tolist()}


HEADER = ["walls", "dx", "a (m), first .. last", "edge z (m)", "u_E (mm/s)", "u_E / (3/4)",
          "u_L (mm/s)", "u_L / (5/4)", "(u_L - u_E) / Stokes drift", "wall (s)"]


def _row(name: str, m: dict) -> list:
    w = m["wave"]
    wave = f"{w['a']:.4f} ({w['a_first']:.4f} .. {w['a_last']:.4f})"
    if not m["judged"]:
        return [name, m["spacing"], wave, "the wave decayed: not judged", "", "", "", "", "",
                f"{m['wall_time_s']:.0f}"]
    return [name, m["spacing"], wave, f"{m['edge_z']:.3f}",
            f"{1e3 * m['eulerian_edge']:.2f} +- {1e3 * m['eulerian_edge_se']:.2f}",
            f"{m['eulerian_ratio']:.2f}",
            f"{1e3 * m['lagrangian_edge']:.2f} +- {1e3 * m['lagrangian_edge_se']:.2f}",
            f"{m['lagrangian_ratio']:.2f}", f"{m['stokes_drift_ratio']:.2f}",
            f"{m['wall_time_s']:.0f}"]


def _figure(results: dict, out: Path) -> str:
    fig, axes = figure(1, len(results), figsize=(4 * len(results), 4.5), sharey=True,
                       squeeze=False)
    for ax, (name, m) in zip(axes[0], results.items(), strict=True):
        z, zl = np.array(m["z"]), np.array(m["z_lagrangian"])
        ax.errorbar(1e3 * np.array(m["eulerian"]), z, xerr=1e3 * np.array(m["eulerian_se"]),
                    fmt="o-", ms=3, lw=0.8, label="Eulerian (gauges)")
        ax.errorbar(1e3 * np.array(m["lagrangian"]), zl,
                    xerr=1e3 * np.array(m["lagrangian_se"]), fmt="s-", ms=3, lw=0.8,
                    label="Lagrangian (particles)")
        ax.plot(1e3 * np.array(m["stokes_drift"]), z, "k:", label="Stokes drift")
        ax.axvline(1e3 * m["eulerian_theory"], color="C0", ls="--", lw=0.8,
                   label="(3/4) U^2 k / omega")
        ax.axvline(1e3 * m["lagrangian_theory"], color="C1", ls="--", lw=0.8,
                   label="(5/4) U^2 k / omega")
        ax.set_title(f"{name}, dx {m['spacing']:g}", fontsize=9)
        ax.set_xlabel("period-mean u (mm/s)")
    axes[0][0].set_ylabel("z above the bed (m)")
    axes[0][0].legend(fontsize=7)
    save(fig, out / "progressive_streaming.png")
    return "progressive_streaming.png"


def run_progressive(out: Path, spacing: float | None = None, sph: dict | None = None,
                    echo=print) -> dict:
    spacing = spacing or SPACING
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, keys in ROWS.items():
        run_dir = out / name.replace(", ", "_")
        data = case_data(spacing, overlay(sph or {}, keys), run_dir)
        case = case_from_dict(data, source="validate progressive_streaming")
        run = run_case(case, progress=sys.stderr.isatty())
        m = measure(run.out_dir, spacing)
        m.update(label=case.sph.label, wall_time_s=run.summary["wall_time_s"],
                 status=run.summary["status"], n_fluid=run.summary["n_fluid"])
        results[name] = m
        echo(f"{name}: u_E {1e3 * m['eulerian_edge']:.2f} mm/s ({m['eulerian_ratio']:.2f} of "
             f"3/4), u_L {1e3 * m['lagrangian_edge']:.2f} mm/s ({m['lagrangian_ratio']:.2f} "
             f"of 5/4) at z {m['edge_z']:.3f} m"
             + ("" if m["judged"] else "; the wave decayed to "
                f"{m['wave']['a_last'] / m['wave']['a_start']:.2f} of its start: not judged"))
    rows = [_row(name, m) for name, m in results.items()]
    echo(text_table(HEADER, rows))
    fig = _figure(results, out)
    k, omega = wave()
    result = {"case": "progressive_streaming", "reference": "Longuet-Higgins (1953)",
              "spacing": spacing, "depth": DEPTH, "length": LENGTH, "height": HEIGHT,
              "period": 2.0 * math.pi / omega, "window_periods": [FROM, PERIODS],
              "sph_set": sph or {}, "goal": GOAL,
              "met": {n: m["judged"] and abs(m["eulerian_ratio"] - 1.0) <= GOAL
                      and abs(m["lagrangian_ratio"] - 1.0) <= GOAL for n, m in results.items()},
              "runs": results, "figures": [fig]}
    write_json(out / "validation.json", result)
    write_text(out / "report.md", "\n".join([
        "# Validation: the mean flow under a progressive wave", "",
        __doc__.split("\n\n", 1)[1].strip(), "",
        f"Wave: T {2 * math.pi / omega:.3f} s, kd {k * DEPTH:.3f}, ka at the start "
        f"{0.5 * k * HEIGHT:.3f}. u_E, u_L: at the edge row; a: the window's; the theory with "
        f"that a. Goal: within {100 * GOAL:g} % of both forms. A row whose wave is below "
        f"{KEPT:g} of its start by the window's end is not judged.", "",
        markdown_table(HEADER, rows), "", f"![profiles]({fig})", ""]))
    return result

"""`csph validate surface_gauge`: what a surface gauge reads of a wave whose height is known
from its energy.

A periodic flume one wave length long (L 2 m, d 0.3 m, no wall across it) starts from a linear
standing wave at its flat phase (`initial_wave.form: standing`, H 0.05 m at the antinodes, kd
0.94): the still lattice, every particle given the mode's velocity, all its energy kinetic. At
each flat phase after that (every half period) the energy is again all kinetic, so the wave's
amplitude then is a_E = sqrt(4 KE / (rho g L)) (per metre width), whatever gauges read; its
decay over the run is the model's own damping. Between two flat phases the surface peaks: a row
of eight gauges across the period, one read by each method on the same flow, gives the first
spatial harmonic of the surface, cos(k x), at each instant; its amplitude at the peak (a fit
of sin, cos omega t over the period about it) against the mean of a_E either side is the gauge's
reading of the wave's height. Their mean level over the row, against zero, is the gauge's drift.
The modern scheme only: on the paper's Lennard-Jones bed the water settles by half a spacing
in its first second, and the kinetic energy at a flat phase is then not the wave's alone.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ...case import case_from_dict
from ...output import write_json, write_text
from ...output.report import figure, markdown_table, metric, save, text_table
from ...run.monitors import EnergyMonitor
from ...run.runner import run_case
from ...scene.initial_wave import wave_start

DEPTH, LENGTH, HEIGHT = 0.3, 2.0, 0.05
SPACING = 0.02
PERIODS = 3
GAUGES = 8  # a row across the period: its first harmonic is exact for harmonics below 7
METHODS = ("depth", "threshold")
ENERGY_SAMPLES = 80  # a period: the kinetic energy's maxima within 0.1 % of their height
GOAL = 0.02  # the wave's height read within 2 % of its energy's
DRIFT_GOAL_DX = 0.1  # the row's mean level within 0.1 dx of rest over the run


def wave(gravity: float = 9.81):
    return wave_start(HEIGHT, 1, LENGTH, DEPTH, gravity, standing=True)


def gauge_x(spacing: float) -> np.ndarray:
    """The row's x, a quarter spacing off the lattice's columns."""
    return (np.arange(GAUGES) + 0.5) * LENGTH / GAUGES + 0.25 * spacing


def case_data(spacing: float, sph: dict, out: Path) -> dict:
    omega = wave().omega
    points = [{"name": f"{m}{i}", "kind": "surface", "x": float(x), "method": m}
              for m in METHODS for i, x in enumerate(gauge_x(spacing))]
    return {"name": "surface_gauge", "fluid": {"spacing": spacing, "depth": DEPTH},
            "geometry": {"walls": [[[0.0, 0.0], [LENGTH, 0.0]]], "periodic": "x"},
            "initial_wave": {"height": HEIGHT, "wave_lengths": 1, "form": "standing"},
            "sph": sph, "time": {"end": PERIODS * 2.0 * math.pi / omega},
            "output": {"dir": str(out)},
            "gauges": {"every": 2.0 * math.pi / omega / 200, "points": points}}


def energy_amplitude(kinetic: np.ndarray, rho: float, g: float) -> np.ndarray:
    """The standing wave's amplitude at a flat phase, where its energy rho g a^2 / 4 per unit
    area is all kinetic."""
    return np.sqrt(4.0 * np.maximum(kinetic, 0.0) / (rho * g * LENGTH))


def first_harmonic(eta: np.ndarray, xs: np.ndarray, k: float) -> tuple[np.ndarray, np.ndarray]:
    """(row mean, cos(k x) coefficient) of eta (n_t, n_gauges) at each instant."""
    basis = np.column_stack([np.ones(xs.size), np.cos(k * xs), np.sin(k * xs)])
    coef, *_ = np.linalg.lstsq(basis, eta.T, rcond=None)
    return coef[0], coef[1]


def peaks(t: np.ndarray, cos_part: np.ndarray, omega: float, t_end: float):
    """Each surface peak (between flat phases n T/2 and (n+1) T/2, the later a quarter of a
    half period before the run's end, so that its energy's largest lies in the run): its time
    and the period-T amplitude of cos_part over the period about it."""
    half = math.pi / omega
    out = []
    for n in range(int(t_end / half)):
        lo, hi = n * half, (n + 1) * half
        if hi > t_end - 0.25 * half:
            continue
        inside = (t >= lo) & (t < hi)
        t_peak = float(t[inside][np.argmax(np.abs(cos_part[inside]))])
        near = np.abs(t - t_peak) <= half
        basis = np.column_stack([np.sin(omega * t[near]), np.cos(omega * t[near])])
        coef, *_ = np.linalg.lstsq(basis, cos_part[near], rcond=None)
        out.append((n, t_peak, float(math.hypot(*coef))))
    return out


def run_surface_gauge(out: Path, spacing: float | None = None, sph: dict | None = None,
                      echo=print) -> dict:
    dx = spacing or SPACING
    out.mkdir(parents=True, exist_ok=True)
    case = case_from_dict(case_data(dx, dict(sph or {}), out / "run"),
                          source="validate:surface_gauge")
    w = wave(case.gravity)
    k, omega = w.wavenumber, w.omega
    half = math.pi / omega
    monitor = EnergyMonitor(2.0 * half / ENERGY_SAMPLES)
    run = run_case(case, progress=sys.stderr.isatty(), extra_callbacks=[monitor.bind])
    s = run.summary
    rho, g = case.fluid.density, case.gravity
    energy = np.asarray(monitor.rows)
    te, a_e = energy[:, 0], energy_amplitude(energy[:, 1], rho, g)
    with xr.open_dataset(run.out_dir / "gauges.nc") as ds:
        gauges = ds.load()
    t = gauges["time"].values
    xs = gauge_x(dx)

    def a_at_flat(tc: float) -> float:  # the kinetic energy's largest near a flat phase
        return float(a_e[np.abs(te - tc) < 0.25 * half].max())

    rows, per_method, series = [], {}, {}
    for m in METHODS:
        eta = np.column_stack([gauges[f"{m}{i}"].values for i in range(GAUGES)])
        mean, cos_part = first_harmonic(eta, xs, k)
        series[m] = (mean, cos_part)
        ratios = []
        for n, t_peak, amp in peaks(t, cos_part, omega, float(t[-1])):
            ref = math.sqrt(a_at_flat(n * half) * a_at_flat((n + 1) * half))
            ratios.append(amp / ref)
            rows.append([m, n, t_peak, 1e3 * amp, 1e3 * ref, 100.0 * (amp / ref - 1.0)])
        drift = float(np.max(np.abs(mean - mean[0])))
        per_method[m] = {
            "height_ratio": metric(float(np.median(ratios)), 1.0, "",
                                   "the row's first harmonic at the surface's peaks over the "
                                   "energy's amplitude then, median over the peaks; goal "
                                   f"within {GOAL:.0%}"),
            "height_ratio_range": [float(min(ratios)), float(max(ratios))],
            "mean_level_drift_dx": metric(drift / dx, None, "dx",
                                          "the row's mean level, its largest departure from "
                                          f"the start; goal below {DRIFT_GOAL_DX:g}"),
            "passes": bool(abs(np.median(ratios) - 1.0) <= GOAL and drift / dx < DRIFT_GOAL_DX),
        }
    header = ["method", "peak", "t (s)", "gauge (mm)", "energy's (mm)", "error %"]
    echo(text_table(header, rows))
    summary = [[m, v["height_ratio"]["value"], *v["height_ratio_range"],
                v["mean_level_drift_dx"]["value"], "yes" if v["passes"] else "no"]
               for m, v in per_method.items()]
    sum_header = ["method", "height ratio (median)", "lowest", "highest",
                  "mean level drift (dx)", "passes"]
    echo(text_table(sum_header, summary))

    fig, axes = figure(2, 1, figsize=(8, 5.5), sharex=True)
    for m in METHODS:
        axes[0].plot(t, 1e3 * series[m][1], lw=0.8, label=f"{m}: cos(kx) part")
        axes[1].plot(t, 1e3 * series[m][0], lw=0.8, label=f"{m}: row mean")
    axes[0].plot(te, 1e3 * a_e, "k.", ms=2, label="energy's amplitude (at flat phases)")
    axes[0].set_ylabel("mm")
    axes[0].legend(fontsize=7)
    axes[1].set_ylabel("mm")
    axes[1].set_xlabel("t (s)")
    axes[1].legend(fontsize=7)
    save(fig, out / "surface_gauge.png")
    result = {"case": "surface_gauge", "spacing": dx, **case.sph.record(),
              "wave": {"height": HEIGHT, "depth": DEPTH, "length": LENGTH,
                       "period": 2.0 * half, "kd": k * DEPTH, "ka": 0.5 * k * HEIGHT},
              "energy_amplitude_start": float(a_e[0]), "methods": per_method,
              "peaks": [dict(zip(("method", "peak", "t", "gauge_mm", "energy_mm", "error_percent"),
                                 r, strict=True)) for r in rows],
              "run": {key: s[key] for key in ("n_fluid", "n_boundary", "steps", "t_end",
                                              "wall_time_s", "particle_steps_per_s")}}
    write_json(out / "validation.json", result)
    write_text(out / "report.md", "\n".join([
        "# Validation: the surface gauge against a standing wave's energy", "",
        f"Periodic flume {LENGTH:g} m, depth {DEPTH:g} m, standing wave H {HEIGHT:g} m at the "
        f"antinodes (kd {k * DEPTH:.3f}, ka {0.5 * k * HEIGHT:.3f}, T {2 * half:.4f} s), dx {dx} "
        f"m, scheme {case.sph.label}; {s['t_end']:.2f} s simulated in {s['wall_time_s']:.1f} s "
        f"wall ({s['n_fluid']} fluid particles). The energy's amplitude at the start: "
        f"{1e3 * a_e[0]:.3f} mm (the wave asked for: {1e3 * HEIGHT / 2:.3f} mm).", "",
        markdown_table(sum_header, summary), "", markdown_table(header, rows), "",
        "![the row's first harmonic and mean](surface_gauge.png)", ""]))
    return result

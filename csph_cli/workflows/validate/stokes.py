"""`csph validate stokes`: Stokes' second problem, the first rung of the bed-streaming ladder.

A periodic flume (`geometry.periodic: x`), a flat bed, water driven by an oscillating
horizontal body force (`forcing`) so that far from the bed it moves as U0 sin(omega t); at the
bed a Stokes layer of thickness delta = sqrt(2 nu / omega). The viscosity is chosen so that the
layer is 2, 4 and 8 spacings thick, for each wall treatment; velocity gauges up the middle of
the flume give u(z, t), whose first harmonic over the last periods is compared with the exact
solution (analysis/theory.stokes_layer): the amplitude's largest error over the layer
(0 < z <= 5 delta) as a fraction of U0, and the phase's largest error in degrees where the
amplitude is at least 0.2 U0 (nearer the bed the phase of a vanishing signal means nothing).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ...analysis.standing import harmonic_fit
from ...analysis.theory import stokes_layer
from ...case import case_from_dict
from ...output import write_json, write_text
from ...output.report import figure, markdown_table, save, text_table
from ...run.runner import run_case

THICKNESSES = (2, 4, 8)  # delta, in spacings
# the wall treatments compared, each a row of sph keys beside the modern preset
WALLS = {"mdbc": {"boundary": "mdbc"},
         "mdbc, no_slip": {"boundary": "mdbc", "mdbc_velocity": "no_slip"},
         "dynamic": {"boundary": "dynamic"},
         "lennard_jones": {"boundary": "lennard_jones"}}
PERIOD = 1.0  # s, of the forcing
U0 = 0.02  # m/s, the free stream's amplitude: a particle's excursion U0 / omega ~ 0.3 dx
COLUMNS = 16  # the period is this many spacings long (at least 5 h)
PERIODS = 6  # simulated
FIT_PERIODS = 3  # the last ones, fitted
SAMPLES = 40  # gauge samples a period
LAYER_SPAN = 5.0  # the amplitude is judged over 0 < z <= LAYER_SPAN delta
PHASE_FROM = 0.2  # the phase is judged where |F| >= this
GOAL_AMPLITUDE = 0.02  # of U0, at delta = 4 dx (issue 26)
GOAL_PHASE_DEG = 2.0


def case_data(spacing: float, n_delta: int, walls: dict, sph: dict, out: Path) -> dict:
    """The periodic flume for a layer n_delta spacings thick beside the walls of `walls` (sph
    keys), with the other keys of `sph`."""
    omega = 2.0 * math.pi / PERIOD
    delta = n_delta * spacing
    depth = spacing * math.ceil(max(8.0 * delta, 24.0 * spacing) / spacing)
    length = COLUMNS * spacing
    x_mid = 0.5 * length + 0.25 * spacing  # between two particle columns
    rows = math.floor(min(6.0 * delta, depth - 2.0 * spacing) / spacing)
    points = [{"name": f"u{j:03d}", "kind": "velocity", "x": x_mid, "z": (j + 0.5) * spacing}
              for j in range(rows)]
    return {
        "name": f"stokes_{n_delta}dx",
        "fluid": {"spacing": spacing, "depth": depth},
        "geometry": {"walls": [[[0.0, 0.0], [length, 0.0]]], "periodic": "x"},
        "forcing": {"amplitude": U0 * omega, "period": PERIOD},
        "sph": {"scheme": "modern", **sph, **walls, "viscosity": "laminar",
                "nu": 0.5 * delta * delta * omega},
        "time": {"end": PERIODS * PERIOD},
        "output": {"dir": str(out)},
        "gauges": {"every": PERIOD / SAMPLES, "points": points},
    }


def measure(gauges: xr.Dataset, heights: np.ndarray, delta: float) -> dict:
    """The first harmonic of u at each height over the last FIT_PERIODS against the exact
    solution: its amplitude over U0 and phase lead, and the largest errors."""
    t = gauges["time"].values
    window = t >= t[-1] - FIT_PERIODS * PERIOD + 1e-9
    names = sorted(v for v in gauges.data_vars if v.endswith("_u"))
    u = np.column_stack([gauges[v].values for v in names])
    omega = 2.0 * math.pi / PERIOD
    _, amp, phase = harmonic_fit(t[window], u[window], omega)
    exact = stokes_layer(heights, delta)
    # y ~ amp cos(omega t - phase); U0 Im{F e^(i omega t)} = U0 |F| cos(omega t - (pi/2 - arg F))
    lead = np.pi / 2.0 - phase
    lead_error = np.degrees(np.angle(np.exp(1j * (lead - np.angle(exact)))))
    amp_ratio = amp / U0
    in_layer = heights <= LAYER_SPAN * delta
    phased = in_layer & (np.abs(exact) >= PHASE_FROM)
    amp_err = amp_ratio - np.abs(exact)
    worst = int(np.argmax(np.where(in_layer, np.abs(amp_err), -1.0)))
    return {"z": heights.tolist(), "amplitude": amp_ratio.tolist(),
            "exact_amplitude": np.abs(exact).tolist(), "lead_deg": np.degrees(lead).tolist(),
            "exact_lead_deg": np.degrees(np.angle(exact)).tolist(),
            "amplitude_error": float(amp_err[worst]), "amplitude_error_z": float(heights[worst]),
            "phase_error_deg": float(np.max(np.abs(lead_error[phased]))),
            "free_stream": float(np.mean(amp_ratio[heights > 4.0 * delta]))
            if np.any(heights > 4.0 * delta) else math.nan}


def run_stokes(out: Path, spacing: float | None = None, sph: dict | None = None,
               echo=print) -> dict:
    spacing = spacing or 0.01
    sph = {k: v for k, v in (sph or {}).items() if k != "scheme"}
    out.mkdir(parents=True, exist_ok=True)
    rows, results = [], {}
    for boundary, walls in WALLS.items():
        for n_delta in THICKNESSES:
            run_dir = out / f"{boundary.replace(', ', '_')}_{n_delta}dx"
            data = case_data(spacing, n_delta, walls, sph, run_dir)
            case = case_from_dict(data, source="validate:stokes")
            run = run_case(case, progress=sys.stderr.isatty())
            heights = np.array([p.z for p in case.gauges.points])
            with xr.open_dataset(run.out_dir / "gauges.nc") as ds:
                m = measure(ds.load(), heights, n_delta * spacing)
            m.update(nu=case.sph.nu, n_fluid=run.summary["n_fluid"],
                     wall_time_s=run.summary["wall_time_s"], status=run.summary["status"])
            results[f"{boundary}_{n_delta}"] = m
            rows.append([boundary, n_delta, f"{case.sph.nu:.3g}",
                         f"{100 * m['amplitude_error']:+.1f}",
                         f"{m['amplitude_error_z'] / (n_delta * spacing):.2f}",
                         f"{m['phase_error_deg']:.1f}", f"{m['free_stream']:.3f}",
                         f"{m['wall_time_s']:.0f}"])
            echo(f"{boundary} delta {n_delta} dx: amplitude error "
                 f"{100 * m['amplitude_error']:+.1f} % of U0 at z {m['amplitude_error_z']:.3f} "
                 f"m, phase error {m['phase_error_deg']:.1f} deg")
    header = ["walls", "delta / dx", "nu (m2/s)", "amplitude error (% of U0)",
              "at z / delta", "phase error (deg)", "free stream / U0", "wall time (s)"]
    echo(text_table(header, rows))
    _figure(results, spacing, out / "stokes.png")
    verdict = {b: {"amplitude_error": results[f"{b}_4"]["amplitude_error"],
                   "phase_error_deg": results[f"{b}_4"]["phase_error_deg"],
                   "met": abs(results[f"{b}_4"]["amplitude_error"]) <= GOAL_AMPLITUDE
                   and results[f"{b}_4"]["phase_error_deg"] <= GOAL_PHASE_DEG}
               for b in WALLS}
    result = {"case": "stokes", "spacing": spacing, "period": PERIOD, "u0": U0,
              "sph_set": sph, "goal": {"amplitude": GOAL_AMPLITUDE, "phase_deg": GOAL_PHASE_DEG,
                                       "at_delta_dx": 4}, "at_4dx": verdict, "runs": results}
    write_json(out / "validation.json", result)
    write_text(out / "report.md", "\n".join([
        "# Validation: Stokes' second problem", "",
        f"A periodic flume {COLUMNS} spacings long, dx {spacing:g} m, a flat bed at z = 0, "
        f"water driven to U0 sin(omega t) far from the bed (U0 {U0} m/s, T {PERIOD} s) by an "
        f"oscillating body force; the modern scheme with the walls of each row and the "
        f"laminar viscosity nu = delta^2 omega / 2. The first harmonic of u over the last "
        f"{FIT_PERIODS} of {PERIODS} periods, against u = U0 Im{{(1 - exp(-(1 + i) z / delta)) "
        f"e^(i omega t)}}: the amplitude's largest error for 0 < z <= {LAYER_SPAN:g} delta, "
        f"the phase's where the amplitude is at least {PHASE_FROM} U0. Goal at delta = 4 dx: "
        f"{100 * GOAL_AMPLITUDE:g} % and {GOAL_PHASE_DEG:g} degrees.", "",
        markdown_table(header, rows), "", "![profiles](stokes.png)", ""]))
    return result


def _figure(results: dict, spacing: float, path: Path) -> None:
    fig, axes = figure(1, 2, figsize=(10, 4.5), sharey=True)
    for boundary in WALLS:
        m = results[f"{boundary}_4"]
        z = np.array(m["z"]) / (4 * spacing)
        axes[0].plot(m["amplitude"], z, "o", ms=3, label=boundary)
        axes[1].plot(m["lead_deg"], z, "o", ms=3, label=boundary)
    m = results[f"{next(iter(WALLS))}_4"]
    z = np.array(m["z"]) / (4 * spacing)
    axes[0].plot(m["exact_amplitude"], z, "k-", label="exact")
    axes[1].plot(m["exact_lead_deg"], z, "k-", label="exact")
    axes[0].set_xlabel("amplitude of u / U0")
    axes[1].set_xlabel("phase lead over the free stream (deg)")
    axes[0].set_ylabel("z / delta (delta = 4 dx)")
    axes[0].legend()
    save(fig, path)

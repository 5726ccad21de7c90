"""`csph compare RUN_DIR ...`: the breakwater-slope study's table and figures from finished runs.

Per run: reflection coefficient from the envelope of the `eta_r*` surface gauges, maximum
near-bed velocity from the velocity gauges 0.06 m above the bed (the paper's Figure 9: from
gauges, not frames), the steady-streaming cells (streaming.json), particles and wall time.
"""

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from ..analysis import standing as st
from ..analysis.reflection import max_abs_in_window, reflection_from_gauges
from ..analysis.theory import wavelength
from ..case import CaseLoader
from ..output import write_json, write_text
from ..output.report import figure, markdown_table, save, text_table
from ..run.streaming_report import NOISE_LIMIT

NEAR_BED_Z = 0.06


class CompareError(ValueError):
    """A run folder that lacks what the comparison needs."""


def expand_run_dirs(paths: list[Path], echo=print) -> list[Path]:
    """The run folders to compare: a sweep folder (`csph sweep`: sweep.json, no summary.json)
    stands for its finished runs, in the sweep's order; its failed runs are left out, said."""
    dirs = []
    for path in map(Path, paths):
        if (path / "summary.json").exists() or not (path / "sweep.json").exists():
            dirs.append(path)
            continue
        try:
            runs = json.loads((path / "sweep.json").read_text()).get("runs", [])
        except (OSError, ValueError, AttributeError):
            raise CompareError(f"{path}: sweep.json is not a sweep's table") from None
        done = [r for r in runs if r.get("status") in ("ok", "fluid_lost")]
        if len(done) < len(runs):
            echo(f"{path}: leaving out {len(runs) - len(done)} unfinished or failed runs: "
                 + ", ".join(f"{r.get('name')} ({r.get('status')})" for r in runs
                             if r not in done))
        if not done:
            raise CompareError(f"{path}: a sweep without finished runs")
        dirs += [path / r["dir"] for r in done]
    return dirs


def load_run(run_dir: Path) -> dict:
    run_dir = Path(run_dir)
    needed = ["summary.json", "case.yaml", "gauges.nc"]
    missing = [n for n in needed if not (run_dir / n).exists()]
    if missing:
        raise CompareError(f"{run_dir}: missing {', '.join(missing)} (is it a finished run?)")
    case = yaml.load((run_dir / "case.yaml").read_text(), Loader=CaseLoader)
    if (run_dir.parent / "sweep.json").exists():  # a sweep's runs share case names: the folder's
        case["name"] = run_dir.name  # name (case__key=value) tells them apart in the report
    with xr.open_dataset(run_dir / "gauges.nc") as ds:
        gauges = ds.load()
    streaming = None
    if (run_dir / "streaming.json").exists():
        streaming = json.loads((run_dir / "streaming.json").read_text())
    return {"dir": run_dir, "case": case, "gauges": gauges, "streaming": streaming,
            "summary": json.loads((run_dir / "summary.json").read_text())}


def measure(run: dict) -> dict:
    case, gauges = run["case"], run["gauges"]
    wm, bw = case["geometry"]["wavemaker"], case["geometry"].get("breakwater")
    if bw is None:
        raise CompareError(f"{run['dir']}: the case has no breakwater")
    period, depth, toe = wm["period"], case["fluid"]["depth"], bw["toe_x"]
    length = wavelength(period, depth, case.get("gravity", 9.81))
    t = gauges["time"].values
    refl = sorted(v for v in gauges.data_vars if v.startswith("eta_r"))
    xr_ = np.array([gauges[v].attrs["gauge_x"] for v in refl])
    reach = toe - xr_.min() if refl else 0.0
    lo, hi = st.clean_window(toe - wm["x"], reach, period, depth, wm["ramp"])
    hi = min(hi, float(t[-1]))
    clean = hi - lo >= period
    if not clean:
        lo, hi = max(0.0, float(t[-1]) - 2 * period), float(t[-1])
    eta = np.column_stack([gauges[v].values for v in refl]) if refl else np.zeros((t.size, 0))
    r = reflection_from_gauges(t, eta, xr_, period, 2 * math.pi / length, lo, hi)
    bed = sorted(v for v in gauges.data_vars if v.endswith("_u")
                 and abs(gauges[v].attrs.get("gauge_z", -1) - NEAR_BED_Z) < 1e-9)
    xb = np.array([gauges[v].attrs["gauge_x"] for v in bed])
    ub = max_abs_in_window(t, np.column_stack([gauges[v].values for v in bed]), lo, hi) \
        if bed else np.zeros(0)
    order = np.argsort(xb)
    xb, ub = xb[order], ub[order]

    def at(x_target):
        return float(ub[np.argmin(np.abs(xb - x_target))]) if xb.size else math.nan

    s, sm = run["summary"], run["streaming"] or {}
    return {"name": case["name"], "slope": bw["slope"], "Kr": r["Kr"],
            "Kr_gauges": r["Kr_gauges"],
            "H_incident": r["H_incident"], "window_s": [lo, hi], "window_clean": clean,
            "u_bed_toe": at(toe), "u_bed_first_node": at(toe - length / 4),
            "u_bed_x": xb.tolist(), "u_bed_max": ub.tolist(), "toe_x": toe, "L": length,
            "max_streaming_speed": sm.get("max_mean_speed", math.nan),
            "n_cells": sm.get("n_cells"), "cell_spacing": sm.get("cell_spacing", math.nan),
            "cell_spacing_over_quarter_L": sm.get("cell_spacing_over_quarter_L", math.nan),
            "secondary_cell_at_toe": sm.get("secondary_cell_at_toe"),
            "streaming_noise_ratio": sm.get("noise_ratio", math.nan),
            # the error bars (streaming.json from before them has none of these)
            "n_candidates": sm.get("n_candidates"),
            "secondary_at_toe": sm.get("secondary_at_toe"),
            "secondary_at_toe_confidence": sm.get("secondary_at_toe_confidence"),
            "streaming_periods": sm.get("periods_used"),
            "streaming_significance": sm.get("significance"),
            "se_u_median": sm.get("se_u_median", math.nan),
            "particles": s["n_fluid"] + s["n_boundary"], "wall_time_s": s["wall_time_s"],
            "spacing": s.get("spacing"), "status": s["status"]}


HEADER = ["case", "slope", "Kr (fit)", "Kr (gauges)", "u_bed toe (m/s)", "u_bed 1st node (m/s)",
          "max streaming (m/s)", "cells found", "spacing/(L/4)", "secondary at toe", "periods",
          "SE u (m/s)", "noise ratio", "particles", "wall (s)"]


def streaming_columns(m: dict) -> tuple[str, str]:
    """The 'cells found' and 'secondary at toe' cells of the table: found of extrema and the
    toe verdict with its confidence where there are error bars; else (one period, or a
    streaming.json from before the error bars) the extrema marked n.s."""
    rule = m.get("streaming_significance") or {}
    if rule.get("determined"):
        verdict = m["secondary_at_toe"]
        conf = m.get("secondary_at_toe_confidence")
        if conf is not None:
            verdict += f" ({100 * conf:.0f} %)"
        return f"{m['n_cells']} of {m['n_candidates']}", verdict
    if m.get("secondary_at_toe") is not None:  # error bars undetermined: nothing is found
        return f"0 of {m['n_candidates']} (n.s.)", m["secondary_at_toe"]
    secondary = {True: "yes", False: "no", None: "-"}[m["secondary_cell_at_toe"]]
    noisy = not m["streaming_noise_ratio"] < NOISE_LIMIT
    if noisy:  # extrema of a noise-dominated field are not cells: say so beside them
        secondary += " (n.s.)"
    return f"{m['n_cells']}{' (n.s.)' if noisy else ''}", secondary


def row(m: dict) -> list:
    cells, secondary = streaming_columns(m)
    return [m["name"], m["slope"], m["Kr"], m["Kr_gauges"], m["u_bed_toe"], m["u_bed_first_node"],
            m["max_streaming_speed"], cells, m["cell_spacing_over_quarter_L"], secondary,
            m.get("streaming_periods"), m.get("se_u_median", math.nan),
            m["streaming_noise_ratio"], m["particles"], m["wall_time_s"]]


def compare(run_dirs: list[Path], out: Path, echo=print) -> list[dict]:
    out.mkdir(parents=True, exist_ok=True)
    runs = [load_run(d) for d in expand_run_dirs(run_dirs, echo)]
    results = [measure(r) for r in runs]
    rows = [row(m) for m in results]
    echo(text_table(HEADER, rows))
    fig, ax = figure(figsize=(7, 4))
    for m in results:
        ax.plot(m["toe_x"] - np.array(m["u_bed_x"]), m["u_bed_max"], "o-", ms=3,
                label=f"{m['name']} ({m['slope']})")
    ax.axvline(results[0]["L"] / 4, color="0.6", ls="--", label="first node, L/4")
    ax.set_xlabel("distance from the toe (m)")
    ax.set_ylabel(f"max |u| {NEAR_BED_Z} m above the bed (m/s)")
    ax.legend(fontsize=8)
    save(fig, out / "near_bed_velocity.png")
    streaming_panels(runs, results, out)
    write_json(out / "compare.json", {"runs": results})
    spacing = {m["spacing"] for m in results}
    write_text(out / "report.md", "\n".join([
        "# Breakwater slopes: steady streaming, near-bed velocity, reflection", "",
        f"Runs: {', '.join(str(r['dir']) for r in runs)} (spacing "
        f"{', '.join(str(s) for s in sorted(spacing))} m).", "",
        markdown_table(HEADER, rows), "",
        "Kr = (Hmax - Hmin)/(Hmax + Hmin) from the period-T amplitude of the surface gauges over "
        "3/4 of a wave length in front of the toe: 'fit' fits the envelope of a partial standing "
        "wave, A^2 = a_i^2 + a_r^2 + 2 a_i a_r cos(2kx + phi) (1 when the fit reaches the bound), "
        "'gauges' takes the largest and smallest gauge; near-bed velocities are max abs(u) of "
        "the gauges "
        f"{NEAR_BED_Z} m above the bed; both over the clean window "
        + "; ".join(f"{m['name']} {m['window_s'][0]:.2f}-{m['window_s'][1]:.2f} s"
                    + ("" if m["window_clean"] else " (not clean: run too short)")
                    for m in results) + ".", "",
        "Streaming cells come from the stream function psi of the period-mean flow minus its "
        "depth mean, over one wave length in front of the toe. Each period is averaged apart; "
        "SE = std of the period means / sqrt(N). An extremum of psi counts as a found cell when "
        "|psi| / SE(psi) passes the two-sided Student-t (N - 1 dof) quantile at 0.05 / (wet grid "
        "points of the region): family-wise 95 % (docs/verification/slopes.md, 'How it is "
        "answered'); 'cells found' is found of extrema, the secondary verdict carries its "
        "confidence. With one period there is no error bar: nothing is found (n.s.). The noise "
        "ratio (RMS cell-to-cell scatter of the mean u over its smoothed RMS) is kept beside it.",
        "",
        "![near-bed velocity](near_bed_velocity.png)", "",
        "![streaming at the toe](streaming_panels.png)", ""]))
    return results


def streaming_panels(runs: list[dict], results: list[dict], out: Path) -> None:
    """The slopes side by side on one scale: the same x-extent relative to the toe (-0.4 L to
    +0.15 L of the first run's L), one colour scale for the speed of the mean flow, the bed,
    the breakwater face and still water, streamlines, the found cells and the standing wave's
    antinodes and nodes (docs/verification/slopes.md)."""
    from ..output.report import draw_flume
    from ..run.streaming_report import (
        draw_streaming,
        flume,
        reflection_x,
        speed_norm,
        standing_marks,
    )

    fig, axes = figure(1, len(runs), figsize=(5 * len(runs), 3.6), squeeze=False)
    length = results[0]["L"]
    lo, hi = -0.4 * length, 0.15 * length
    panels = []
    for run, m in zip(runs, results, strict=True):
        path = run["dir"] / "streaming.nc"
        if not path.exists():
            panels.append(None)
            continue
        with xr.open_dataset(path) as ds:
            x, z = ds["x"].values, ds["z"].values
            u, w = ds["u_mean"].values, ds["w_mean"].values
            still = float(ds.attrs.get("still_level_m", run["case"]["fluid"]["depth"]))
        sel = (x >= m["toe_x"] + lo) & (x <= m["toe_x"] + hi)
        panels.append((x, z, u, w, still, np.hypot(u[sel], w[sel])))
    norm = speed_norm([p[5] for p in panels if p is not None])
    depth = max(float(r["case"]["fluid"]["depth"]) for r in runs)
    mesh = None
    for ax, run, m, panel in zip(axes[0], runs, results, panels, strict=True):
        if panel is None:
            ax.set_title(f"{m['name']}: no streaming.nc")
            continue
        x, z, u, w, still, _ = panel
        toe = m["toe_x"]
        fl = flume(run["case"])
        antinodes, nodes = standing_marks(reflection_x(fl, still), m["L"], toe + lo, toe + hi,
                                          fl["ahead"])
        cells = (run["streaming"] or {}).get("cells", [])
        mesh = draw_streaming(ax, x, z, u, w, cells, antinodes, nodes, norm, toe + lo, toe + hi,
                              shift=toe)
        draw_flume(ax, fl["walls"], fl["solid"], still, (toe + lo, toe + hi), shift=toe)
        ax.set_xlim(lo, hi)
        ax.set_ylim(0, depth * 1.3)
        cols = streaming_columns(m)
        ax.set_title(f"{m['name']} ({m['slope']}): cells {cols[0]}\nsecondary at toe: "
                     f"{cols[1]}", fontsize=9)
        ax.set_xlabel("x - x_toe (m)")
    axes[0][0].set_ylabel("z (m)")
    if mesh is not None:
        fig.colorbar(mesh, ax=axes[0][-1], label="mean speed (m/s), all panels")
    save(fig, out / "streaming_panels.png")

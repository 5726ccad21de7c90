"""What a run writes after its time loop when its case asks: the steady-streaming field (from
the run's StreamingAverage callback: its per-period sums, counts and grid), its error bars and
the cells found in it (docs/verification/slopes.md, "How it is answered")."""

import math
from pathlib import Path

import numpy as np
import xarray as xr

from ..analysis import streaming as sa
from ..analysis.theory import wavelength
from ..case import Case
from ..case.schema import Breakwater
from ..output import write_json
from ..output.atomic import atomic_path
from ..scene.geometry import breakwater_polygon

NOISE_LIMIT = 0.5  # above it the mean field is mostly particle noise (see noise_ratio)


# --- the flume: toe, breakwater outline, reflection point, standing-wave marks ----------------

def flume(case) -> dict:
    """Walls, the breakwater's outline (scene/geometry.breakwater_polygon, as the scene builds
    it), the toe (or the far wall) and the direction the waves travel, from a Case or from the
    plain mapping of a run's case.yaml."""
    if isinstance(case, dict):
        geom = case["geometry"]
        walls, bw, wm = geom["walls"], geom.get("breakwater"), geom.get("wavemaker") or {}
        bw = Breakwater.model_validate(bw) if bw is not None else None
        facing = wm.get("facing")
    else:
        geom = case.geometry
        walls, bw = geom.walls, geom.breakwater
        facing = geom.wavemaker.facing if geom.wavemaker is not None else None
    ahead = -1.0 if facing == "-x" else 1.0
    wall_x = [p[0] for line in walls for p in line]
    solid = None
    if bw is not None:
        solid = breakwater_polygon(bw.toe_x, bw.face_angle_deg, bw.crest_z, max(wall_x))
        toe = bw.toe_x
    else:  # the wall farthest from the paddle
        toe = ahead * max(ahead * v for v in wall_x)
    return {"walls": [[list(p) for p in line] for line in walls], "solid": solid, "toe_x": toe,
            "ahead": ahead}


def reflection_x(fl: dict, still_level: float) -> float:
    """Where the waves reflect: the breakwater face at still-water level (the toe for a vertical
    face), or the far wall."""
    if fl["solid"] is None:
        return fl["toe_x"]
    (x0, z0), (x1, z1) = fl["solid"][0], fl["solid"][1]
    frac = min(1.0, max(0.0, (still_level - z0) / (z1 - z0))) if z1 != z0 else 0.0
    return float(x0 + frac * (x1 - x0))


def standing_marks(x_reflect: float, length: float, lo: float, hi: float,
                   ahead: float = 1.0) -> tuple[list[float], list[float]]:
    """x of the standing wave's antinodes (of the surface; nodes of the horizontal velocity):
    at the reflection point and every L/2 seawards; and of its nodes: L/4 + n L/2 from it;
    those within [lo, hi], from the reflection point seawards."""
    antinodes, nodes = [], []
    half = 0.5 * length
    for n in range(int(max(abs(x_reflect - lo), abs(x_reflect - hi)) / half) + 2):
        for out, offset in ((antinodes, n * half), (nodes, 0.5 * half + n * half)):
            xv = x_reflect - ahead * offset
            if lo <= xv <= hi:
                out.append(float(xv))
    return antinodes, nodes


# --- the analysis of the per-period fields -----------------------------------------------------

def analyse(x, z, fields: dict, case: Case, still_level: float) -> tuple[dict, dict]:
    """streaming.json's content and the gridded results (mean u, w, speed, their SE, psi and its
    SE over the study region) from the per-period means (sa.period_fields)."""
    wm = case.geometry.wavemaker
    length = wavelength(wm.period, still_level, case.gravity)
    quarter = length / 4
    dz = z[1] - z[0] if z.size > 1 else 1.0
    fl = flume(case)
    toe, ahead = fl["toe_x"], fl["ahead"]
    x_refl = reflection_x(fl, still_level)
    # the study region: one wave length in front of the toe, where the standing wave stands
    # (the paddle's own near field has a stronger mean flow of its own)
    region = (ahead * (toe - x) <= length) & (ahead * (x - toe) <= 0.5 * length)
    u_k, w_k, n = fields["u_k"], fields["w_k"], fields["n_periods"]
    u, se_u = sa.mean_and_se(u_k)
    w, se_w = sa.mean_and_se(w_k)
    speed = np.hypot(u, w)
    xr_ = x[region]
    psi_k = sa.psi_periods(u_k[:, region], dz)
    psi_r, se_psi_r = sa.mean_and_se(psi_k)
    wet_r = np.isfinite(psi_r)
    rule = sa.significance_rule(n, int(wet_r.sum()))
    cells = sa.judge_cells(sa.find_cells(xr_, z, psi_r, radius=length / 16), xr_, z, se_psi_r,
                           rule)
    for c in cells:
        c["distance_from_toe"] = ahead * (toe - c["x"])
    found = [c for c in cells if c["found"]]
    toe_cells = sa.secondary_verdict(cells, toe, quarter)
    antinodes, nodes = standing_marks(x_refl, length, float(x.min()), float(x.max()), ahead)
    se_u_n = sa.se_by_periods(u_k[:, region], wet_r)
    se_psi_n = sa.se_by_periods(psi_k, wet_r)
    noise = sa.noise_ratio(u[region])

    def median(f):
        vals = f[wet_r & np.isfinite(f)]
        return float(np.median(vals)) if vals.size else math.nan

    summary = {
        "periods_used": n, "periods_pooled": fields["pooled"], "significance": rule,
        "noise_ratio": noise, "cells_significant": bool(found),
        "wavelength_linear": length, "quarter_wavelength": quarter, "toe_x": toe,
        "reflection_x": x_refl, "antinodes_x": antinodes, "nodes_x": nodes,
        "region_x": [float(xr_.min()), float(xr_.max())] if xr_.size else None,
        "cells": cells, "n_candidates": len(cells), "n_cells": len(found),
        "cell_spacing": sa.cell_spacing(found),
        "cell_spacing_over_quarter_L": sa.cell_spacing(found) / quarter,
        "cell_spacing_candidates_over_quarter_L": sa.cell_spacing(cells) / quarter,
        "toe_main_cell": toe_cells["main"], "toe_secondary_cell": toe_cells["secondary"],
        "secondary_at_toe": toe_cells["verdict"],
        "secondary_at_toe_confidence": toe_cells["confidence"],
        "secondary_cell_at_toe": toe_cells["verdict"] == "yes",
        "max_mean_speed": float(np.nanmax(speed[region])) if np.isfinite(speed[region]).any()
        else math.nan,
        "se_u_median": median(se_u[region]), "se_psi_median": median(se_psi_r),
        "se_by_periods": [{"periods": a["periods"], "se_u_median": a["median_se"],
                           "se_psi_median": b["median_se"]}
                          for a, b in zip(se_u_n, se_psi_n, strict=True)],
    }
    summary["findings"] = findings(summary)
    psi = np.full(u.shape, np.nan)
    se_psi = np.full(u.shape, np.nan)
    psi[region], se_psi[region] = psi_r, se_psi_r
    grids = {"u": u, "w": w, "speed": speed, "se_u": se_u, "se_w": se_w, "psi": psi,
             "se_psi": se_psi}
    return summary, grids


def _pct(p) -> str:
    return "-" if p is None else f"{100 * p:.1f} %"


def findings(s: dict) -> list[str]:
    """One sentence per finding, with how sure it is."""
    rule = s["significance"]
    out = []
    if not rule["determined"]:
        out.append(f"Error bars undetermined: {rule['note']}. {s['n_candidates']} extrema of psi, "
                   f"none counted as found.")
    else:
        out.append(f"{s['n_cells']} of {s['n_candidates']} extrema of psi found over "
                   f"{s['periods_used']} periods (t > {rule['t_critical']:.2f}, family-wise "
                   f"{100 * (1 - rule['alpha']):g} % over {rule['n_tests']} grid points).")
    for c in s["cells"]:
        se = "-" if c["se_psi"] is None else f"{c['se_psi']:.2g}"
        t = "-" if c["t"] is None else f"{c['t']:.1f}"
        out.append(f"{c['rotation']} cell at x {c['x']:.3f} m ({c['distance_from_toe']:.3f} m "
                   f"from the toe), z {c['z']:.3f} m: psi {c['psi']:.2g} +- {se} m^2/s, t {t}, "
                   f"confidence {_pct(c['confidence'])}: "
                   f"{'found' if c['found'] else 'not significant'}")
    out.append(f"secondary cell at the toe: {s['secondary_at_toe']} (confidence "
               f"{_pct(s['secondary_at_toe_confidence'])})")
    sp = s["cell_spacing_over_quarter_L"]
    out.append(f"spacing of the found cells: {sp:.2f} L/4" if math.isfinite(sp)
               else "spacing of the found cells: fewer than two found")
    return out


# --- writing -----------------------------------------------------------------------------------

def write_streaming(out: Path, avg, case: Case, still_level: float) -> dict:
    """streaming.nc, streaming.json and the streaming figures."""
    x, z = avg.centres
    fields = sa.period_fields(avg.sum_u, avg.sum_w, avg.count, avg.complete)
    summary, grids = analyse(x, z, fields, case, still_level)
    u_slot, w_slot = sa.period_means(avg.sum_u, avg.sum_w, avg.count)
    ds = xr.Dataset(
        {"u_mean": (("x", "z"), grids["u"], {"units": "m/s", "long_name": "period-mean "
                                             "horizontal velocity"}),
         "w_mean": (("x", "z"), grids["w"], {"units": "m/s",
                                             "long_name": "period-mean vertical velocity"}),
         "speed": (("x", "z"), grids["speed"], {"units": "m/s",
                                                "long_name": "speed of the mean flow"}),
         "count": (("x", "z"), avg.count.sum(axis=0),
                   {"long_name": "particle samples in the cell"}),
         "se_u": (("x", "z"), grids["se_u"], {"units": "m/s", "long_name": "standard error of "
                                              "u_mean: std of the period means / sqrt(N)"}),
         "se_w": (("x", "z"), grids["se_w"], {"units": "m/s",
                                              "long_name": "standard error of w_mean"}),
         "psi": (("x", "z"), grids["psi"], {"units": "m^2/s", "long_name": "stream function of "
                                            "the residual circulation (study region)"}),
         "se_psi": (("x", "z"), grids["se_psi"], {"units": "m^2/s", "long_name": "standard "
                                                  "error of psi, from the period psi fields"}),
         "u_period": (("period", "x", "z"), u_slot, {"units": "m/s", "long_name":
                                                     "mean horizontal velocity of each period"}),
         "w_period": (("period", "x", "z"), w_slot, {"units": "m/s", "long_name":
                                                     "mean vertical velocity of each period"}),
         "count_period": (("period", "x", "z"), avg.count,
                          {"long_name": "particle samples in the cell in each period"}),
         "period_complete": (("period",), avg.complete.astype(np.int8),
                             {"long_name": "1: the period was sampled whole"})},
        coords={"x": ("x", x, {"units": "m"}), "z": ("z", z, {"units": "m"}),
                "period": ("period", np.arange(avg.n_slots))},
        attrs={"window_start_s": avg.start, "window_end_s": avg.stop, "period_s": avg.period,
               "samples": avg.samples, "cell_m": avg.cell, "still_level_m": still_level,
               "periods_used": summary["periods_used"],
               "periods_pooled": int(summary["periods_pooled"]),
               "method": ("time-and-space average: every fluid particle's velocity is added to "
                          f"its grid cell at {avg.samples_per_period} evenly spaced instants per "
                          "period, each period apart (u_period = its sum / count); u_mean is "
                          "the mean of the whole periods' means (of every sample when fewer "
                          "than two periods are whole), kept (not NaN) only in cells wet for "
                          "the whole of every period (count >= 0.8 x the median); se = std of "
                          "the period means (ddof 1) / sqrt(N)"),
               "periods": case.analysis.steady_streaming.periods})
    with atomic_path(out / "streaming.nc") as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
    summary.update({"window_s": [avg.start, avg.stop], "samples": avg.samples})
    write_json(out / "streaming.json", summary)
    streaming_figures(out, x, z, grids, summary, case, still_level)
    return summary


# --- figures -----------------------------------------------------------------------------------

CLOCKWISE, ANTICLOCKWISE = "\u21bb", "\u21ba"  # the markers of found cells


def speed_norm(speeds):
    """One colour scale for several panels: 0 to the largest 98th percentile of their speeds."""
    from matplotlib.colors import Normalize

    tops = [np.nanpercentile(s, 98) for s in speeds if np.isfinite(s).any()]
    top = max(tops) if tops else 1.0
    return Normalize(0.0, top if top > 0 else 1.0)


def draw_streaming(ax, x, z, u, w, cells, antinodes, nodes, norm, lo, hi, shift=0.0,
                   density=1.0):
    """Speed of the mean flow (colour, on `norm`), its streamlines (white; none where the cells
    were not wet all the time), found cells' centres as rotation arrows (red clockwise, blue
    anticlockwise), extrema that are not significant as faint grey + / x, and the standing
    wave's antinodes (A) and nodes (N) as dotted lines. x is drawn minus `shift`."""
    import matplotlib.patheffects as pe

    sel = (x >= lo) & (x <= hi)
    xs, us, ws = x[sel] - shift, u[sel], w[sel]
    sp = np.hypot(us, ws)
    mesh = ax.pcolormesh(xs, z, np.ma.masked_invalid(sp.T), cmap="viridis", norm=norm,
                         shading="nearest", zorder=1)
    if xs.size >= 2 and z.size >= 2 and np.isfinite(sp).sum() >= 4:
        ax.streamplot(xs, z, np.ma.masked_invalid(us.T), np.ma.masked_invalid(ws.T),
                      color="w", density=density, linewidth=0.6, arrowsize=0.7, zorder=2)
    for xv, label, style in ([(v, "A", ":") for v in antinodes] + [(v, "N", "-.") for v in nodes]):
        if lo <= xv <= hi:
            ax.axvline(xv - shift, color="0.35", ls=style, lw=0.8, zorder=3)
            ax.text(xv - shift, 0.98, f" {label}", ha="left", va="top", fontsize=8,
                    color="0.25", transform=ax.get_xaxis_transform(), zorder=6)
    halo = [pe.withStroke(linewidth=2.5, foreground="w")]
    for c in cells:
        if not lo <= c["x"] <= hi:
            continue
        if c.get("found"):
            clockwise = c["sense"] < 0
            ax.text(c["x"] - shift, c["z"], CLOCKWISE if clockwise else ANTICLOCKWISE,
                    color="tab:red" if clockwise else "tab:blue", fontsize=15, ha="center",
                    va="center", fontweight="bold", path_effects=halo, zorder=6)
        else:
            ax.plot(c["x"] - shift, c["z"], "+" if c["sense"] > 0 else "x", color="0.6",
                    alpha=0.6, ms=5, zorder=5)
    return mesh


def streaming_figures(out: Path, x, z, grids: dict, summary: dict, case: Case,
                      still_level: float) -> None:
    from ..output.report import draw_flume, figure, save

    fl = flume(case)
    u, w = grids["u"], grids["w"]
    toe, quarter = summary["toe_x"], summary["quarter_wavelength"]
    rule = summary["significance"]
    how = (f"{summary['n_cells']} of {summary['n_candidates']} cells found over "
           f"{summary['periods_used']} periods (t > {rule['t_critical']:.1f})"
           if rule["determined"] else
           f"{summary['periods_used']} period: no error bars, no cell counted as found")
    for name, (lo, hi), size, density in (
            ("streaming.png", (float(x.min()), float(x.max())), (12, 3.6), 2.5),
            ("streaming_toe.png", (toe - 1.5 * quarter, toe + 0.5 * quarter), (8, 3.8), 1.2)):
        fig, ax = figure(figsize=size)
        sel = (x >= lo) & (x <= hi)
        norm = speed_norm([grids["speed"][sel]])
        mesh = draw_streaming(ax, x, z, u, w, summary["cells"], summary["antinodes_x"],
                              summary["nodes_x"], norm, lo, hi, density=density)
        fig.colorbar(mesh, ax=ax, label="mean speed (m/s)")
        draw_flume(ax, fl["walls"], fl["solid"], still_level, (lo, hi))
        ax.set_xlim(lo, hi)
        ax.set_ylim(min(0.0, float(z.min())), max(float(z.max()), still_level) * 1.08)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{case.name}: steady streaming; {how}\n{CLOCKWISE} clockwise, "
                     f"{ANTICLOCKWISE} anticlockwise found cells; grey +/x not significant; "
                     f"A/N antinodes/nodes (surface)", fontsize=9)
        save(fig, out / name)
    rows = summary["se_by_periods"]
    if rows:
        fig, ax = figure(figsize=(5, 3.4))
        n = np.array([r["periods"] for r in rows])
        se = np.array([r["se_u_median"] for r in rows])
        ax.loglog(n, se, "o-", label="median SE of u (study region)")
        if np.isfinite(se[0]):
            ax.loglog(n, se[0] * np.sqrt(n[0] / n), "k--", lw=0.8, label="1/sqrt(N)")
        ax.set_xlabel("periods averaged, N")
        ax.set_ylabel("SE of the mean u (m/s)")
        ax.set_title(f"{case.name}: error of the mean flow against N", fontsize=9)
        ax.legend(fontsize=8)
        save(fig, out / "streaming_se.png")


# --- again from the files ----------------------------------------------------------------------

def read_fields(ds) -> dict:
    """sa.period_fields from a streaming.nc: its per-period means and counts, or (a file from
    before per-period slots) its mean field as a single period."""
    if "count_period" in ds:
        count = ds["count_period"].values
        sum_u = np.nan_to_num(ds["u_period"].values) * count
        sum_w = np.nan_to_num(ds["w_period"].values) * count
        return sa.period_fields(sum_u, sum_w, count, ds["period_complete"].values.astype(bool))
    u, w = ds["u_mean"].values, ds["w_mean"].values
    return {"u_k": u[None], "w_k": w[None], "wet": np.isfinite(u), "n_periods": 1,
            "pooled": True, "count": ds["count"].values}


def reanalyse(run_dir: Path, case: Case, still_level: float) -> dict:
    """streaming.json and the figures again from a run's streaming.nc (after an analysis fix)."""
    with xr.open_dataset(run_dir / "streaming.nc") as ds:
        x, z = ds["x"].values, ds["z"].values
        fields = read_fields(ds)
        window = [ds.attrs["window_start_s"], ds.attrs["window_end_s"]]
        samples = ds.attrs["samples"]
    summary, grids = analyse(x, z, fields, case, still_level)
    summary.update({"window_s": window, "samples": int(samples)})
    write_json(run_dir / "streaming.json", summary)
    streaming_figures(run_dir, x, z, grids, summary, case, still_level)
    return summary

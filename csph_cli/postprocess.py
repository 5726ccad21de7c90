"""What a run writes after its time loop when its case asks: the steady-streaming field."""

import math
from pathlib import Path

import numpy as np
import xarray as xr

from .analysis import streaming as sa
from .analysis.theory import wavelength
from .callbacks import StreamingAverage
from .case import Case
from .output import write_json
from .output.atomic import atomic_path


def streaming_summary(x, z, u, w, case: Case, still_level: float) -> dict:
    """Cells of the mean flow (from its stream function), their spacing against L/4."""
    wm = case.geometry.wavemaker
    length = wavelength(wm.period, still_level, case.gravity)
    dz = z[1] - z[0] if z.size > 1 else 1.0
    psi = sa.stream_function(sa.smooth(u), dz)
    cells = sa.find_cells(x, z, psi, radius=length / 16)
    toe = case.geometry.breakwater.toe_x if case.geometry.breakwater else max(
        p[0] for line in case.geometry.walls for p in line)
    for c in cells:
        c["distance_from_toe"] = toe - c["x"]
    toe_cells = sa.secondary_at_toe(cells, toe, length / 4)
    speed = np.hypot(u, w)
    return {"wavelength_linear": length, "quarter_wavelength": length / 4, "toe_x": toe,
            "cells": cells, "n_cells": len(cells), "cell_spacing": sa.cell_spacing(cells),
            "cell_spacing_over_quarter_L": sa.cell_spacing(cells) / (length / 4),
            "toe_main_cell": toe_cells["main"], "toe_secondary_cell": toe_cells["secondary"],
            "secondary_cell_at_toe": toe_cells["has_secondary"],
            "max_mean_speed": float(np.nanmax(speed)) if np.isfinite(speed).any() else math.nan}


def write_streaming(out: Path, avg: StreamingAverage, case: Case, still_level: float) -> dict:
    """streaming.nc, streaming.json and the two streaming figures."""
    x, z = avg.centres
    u, w, speed = sa.mean_field(avg.sum_u, avg.sum_w, avg.count)
    cfg = case.analysis.steady_streaming
    ds = xr.Dataset(
        {"u_mean": (("x", "z"), u, {"units": "m/s", "long_name": "period-mean horizontal "
                                    "velocity"}),
         "w_mean": (("x", "z"), w, {"units": "m/s", "long_name": "period-mean vertical velocity"}),
         "speed": (("x", "z"), speed, {"units": "m/s", "long_name": "speed of the mean flow"}),
         "count": (("x", "z"), avg.count, {"long_name": "particle samples in the cell"})},
        coords={"x": ("x", x, {"units": "m"}), "z": ("z", z, {"units": "m"})},
        attrs={"window_start_s": avg.start, "window_end_s": avg.stop, "period_s": avg.period,
               "samples": avg.samples, "cell_m": avg.cell,
               "method": ("time-and-space average: every fluid particle's velocity is added to "
                          f"its grid cell at {avg.samples_per_period} evenly spaced instants per "
                          "period over the window; u_mean = sum / count"),
               "periods": cfg.periods})
    with atomic_path(out / "streaming.nc") as tmp:
        ds.to_netcdf(tmp, engine="netcdf4")
    summary = streaming_summary(x, z, u, w, case, still_level)
    summary.update({"window_s": [avg.start, avg.stop], "samples": avg.samples})
    write_json(out / "streaming.json", summary)
    streaming_figures(out, x, z, u, w, summary, case)
    return summary


def streaming_figures(out: Path, x, z, u, w, summary: dict, case: Case) -> None:
    from .validate.report import figure, save

    toe, quarter = summary["toe_x"], summary["quarter_wavelength"]
    for name, (lo, hi), step in (("streaming.png", (x.min(), x.max()), 4),
                                 ("streaming_toe.png", (toe - 1.5 * quarter,
                                                        toe + 0.5 * quarter), 1)):
        sel = (x >= lo) & (x <= hi)
        xs, us, ws = x[sel], u[sel], w[sel]
        X, Z = np.meshgrid(xs, z, indexing="ij")
        fig, ax = figure(figsize=(11 if step > 1 else 7, 3.2))
        sp = np.hypot(us, ws)
        q = ax.quiver(X[::step, ::1], Z[::step, ::1], us[::step, ::1], ws[::step, ::1],
                      sp[::step, ::1], cmap="viridis", scale_units="xy", angles="xy",
                      scale=np.nanmax(sp) / (step * (x[1] - x[0])) if np.isfinite(sp).any()
                      else 1.0)
        fig.colorbar(q, ax=ax, label="mean speed (m/s)")
        for c in summary["cells"]:
            if lo <= c["x"] <= hi:
                ax.plot(c["x"], c["z"], "r+" if c["sense"] > 0 else "bx", ms=9)
        if case.geometry.breakwater is not None:
            bw = case.geometry.breakwater
            run = bw.crest_z / math.tan(math.radians(bw.face_angle_deg)) \
                if bw.face_angle_deg < 90 else 0.0
            ax.plot([bw.toe_x, bw.toe_x + run], [0, bw.crest_z], "k-", lw=2)
        ax.set_xlim(lo, hi)
        ax.set_ylim(0, max(z.max(), 0.1))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{case.name}: steady streaming (+ counterclockwise, x clockwise cells)")
        save(fig, out / name)

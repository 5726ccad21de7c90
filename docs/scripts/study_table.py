"""The breakwater study's table from a sweep folder (docs/verification/slopes.md): for each run,
the time-mean speed of the mean flow over the last 1.2 m before the toe, mid-flume (x 1-6 m) and
over the face's first 0.6 m, the same in the lowest row of cells, the toe's main cell and the
secondary-cell verdict with their t against the family-wise threshold, and where the run has a
bed layer, its band's mean against its target from x = 1 m to the toe (and on the face, where
`bed_layer.faces` put stations there). Usage:
    .venv/bin/python docs/scripts/study_table.py runs/study_bed_dx0.02
"""
import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from csph_cli.workflows.validate.streaming import band_over_window


def region_speed(ds, x0, x1, bed_only=False):
    """Mean of |mean velocity| over the wet cells with x0 <= x < x1 (mm/s); bed_only: the
    lowest wet cell of each column (a cell wet in every period: above the band at dx 0.02)."""
    x = ds.x.values
    speed = ds.speed.values
    wet = ds["count"].values > 0
    cols = [i for i in range(x.size) if x0 <= x[i] < x1]
    values = []
    for i in cols:
        rows = np.flatnonzero(wet[i] & np.isfinite(speed[i]))
        if rows.size == 0:
            continue
        values.extend(speed[i, rows[:1]] if bed_only else speed[i, rows])
    return 1e3 * float(np.mean(values)) if values else float("nan")


def band_against_target(run: Path, x0: float, x1: float,
                        face: bool = False) -> tuple[float, float]:
    """bed_layer.csv over x0 <= x < x1 (face: its stations on a sloped face alone, with
    `bed_layer.faces`): the band's mean fitted to its target (least squares through 0) and the
    target's rms (mm/s), both over the streaming's window where the run wrote
    bed_layer_periods.csv, else the last window's; NaN without a bed layer."""
    path = run / "bed_layer.csv"
    if not path.exists():
        return float("nan"), float("nan")
    d = np.genfromtxt(path, delimiter=",", names=True)
    if face and "slope" not in d.dtype.names:
        return float("nan"), float("nan")
    target, band = d["edge_streaming_m_s"], d["band_mean_m_s"]
    with xr.open_dataset(run / "streaming.nc") as ds:
        window = (float(ds.attrs["window_start_s"]), float(ds.attrs["window_end_s"]))
    over = band_over_window(run, *window)
    if over is not None and np.array_equal(over[0], d["x_m"]):
        band, target = over[1], over[2]
    ok = np.isfinite(target) & np.isfinite(band) & (d["x_m"] >= x0) & (d["x_m"] < x1)
    if face:
        ok &= d["slope"] != 0.0
    target, band = target[ok], band[ok]
    if not ok.any():
        return float("nan"), float("nan")
    rms = float(np.sqrt(np.mean(target ** 2)))
    # at rest the target is round-off and the fit says nothing
    fit = float(np.sum(band * target) / np.sum(target ** 2)) if rms > 1e-4 else float("nan")
    return fit, 1e3 * rms


def summarise(run: Path) -> dict:
    rep = json.loads((run / "streaming.json").read_text())
    ds = xr.open_dataset(run / "streaming.nc")
    toe = rep["toe_x"]
    main = rep.get("toe_main_cell") or {}
    second = rep.get("toe_secondary_cell") or {}
    out = {"run": run.name, "t_crit": rep["significance"]["t_critical"],
           "found": sum(1 for c in rep["cells"] if c.get("found")), "extrema": len(rep["cells"])}
    for name, (x0, x1) in {"toe": (toe - 1.2, toe), "mid": (1.0, 6.0),
                           "face": (toe, toe + 0.6)}.items():
        out[f"speed_{name}"] = region_speed(ds, x0, x1)
        out[f"bed_{name}"] = region_speed(ds, x0, x1, bed_only=True)
    out["band_fit"], out["target_rms"] = band_against_target(run, 1.0, toe)
    out["face_fit"], out["face_rms"] = band_against_target(run, toe, toe + 2.0, face=True)
    out["main"] = (f"{main.get('rotation')} {main.get('distance_from_toe', float('nan')):.2f} m, "
                   f"z {main.get('z', float('nan')):.2f}, t {main.get('t', float('nan')):.1f}"
                   if main else "-")
    out["secondary"] = (f"{rep['secondary_at_toe']}"
                        + (f" ({second.get('rotation')} {second.get('distance_from_toe'):.2f} m,"
                           f" t {second.get('t'):.1f})" if second else ""))
    return out


def main(folder: str) -> None:
    rows = [summarise(p) for p in sorted(Path(folder).iterdir())
            if (p / "streaming.json").exists()]
    print("| run | mean speed, last 1.2 m / mid-flume / face 0.6 m (mm/s) "
          "| lowest wet cells, the same | bed layer at the end: band / target, target rms (mm/s) "
          "| the same on the face "
          "| extrema found (t_crit) "
          "| toe's main cell | secondary at the toe |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['run']} | {r['speed_toe']:.2f} / {r['speed_mid']:.2f} / {r['speed_face']:.2f} "
              f"| {r['bed_toe']:.2f} / {r['bed_mid']:.2f} / {r['bed_face']:.2f} "
              f"| {r['band_fit']:.2f}, {r['target_rms']:.1f} "
              f"| {r['face_fit']:.2f}, {r['face_rms']:.1f} "
              f"| {r['found']} of {r['extrema']} ({r['t_crit']:.2f}) | {r['main']} "
              f"| {r['secondary']} |")


if __name__ == "__main__":
    main(sys.argv[1])

"""`csph validate still_water`: the breakwater study's flumes at rest, the control that bounds
what the study may call streaming (a rung of the bed-streaming ladder, docs/verification/
still_water.md).

The three faces of the study (vertical, 1:2, 2:1; the flap at x = 0, the toe at 8 m, d 0.3 m)
run as the study runs them (`sweeps/slopes_bed_layer.yaml`: the modern preset, free-slip mDBC
walls with `bed_layer: longuet_higgins`, the absorbing flap, 45.79 s, the mean flow averaged
over 10 periods of 2.41 s from 21.69 s) with the paddle's height 1e-6 m. Whatever mean flow they
show is the scheme's own: the density diffusion's, the walls', the particles' noise.

Each run's time-mean speed is read over the cells wet in every period (the cells the study's
analysis reads) in regions: the last metre and the last wave length before the toe,
mid-flume (x 1-6 m), the face's first 0.6 m, and the lowest wet cell of each column over the
last wave length (near the bed). Goals (issue 26): near the bed below 0.5 mm/s; the study's
significance test finds no cell; and where a run with the waves of the same face is given
(`--from`), every region below 10 % of the waves' mean speed there, with the share of the last
wave length's cells where the rest's speed passes 10 % of the waves' mean speed over it.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ...analysis import theory
from ...analysis.streaming import wet_every_period
from ...case import case_from_dict, load_case
from ...case import reference as ref
from ...output import write_json, write_text
from ...output.report import markdown_table, text_table
from ...run.runner import read_summary, run_case

FACES = {"vertical": 8.6, "1:2": 8.6, "2:1": 9.4}  # the face and where its bed line ends (m)
SPACING = 0.02
HEIGHT_AT_REST = 1e-6  # m: the paddle moves, by round-off; everything else is the study's
START, PERIODS = 21.69, 10  # s, and periods averaged (the study's: 9 T, then 10 T)
END = 45.79
STUDY_SPH = {"scheme": "modern", "mdbc_velocity": "free_slip",
             "bed_layer": {"type": "longuet_higgins"}}
GOAL_NEAR_BED = 0.5e-3  # m/s
GOAL_SHARE_OF_WAVES = 0.10
AT_REST_BELOW = 1e-4  # m: a wavemaker height below this is a run at rest
NEAR_BED = "near the bed, last wave length"


def case_data(face: str, spacing: float, sph: dict, out: Path, end: float = END) -> dict:
    """The study's flume with this face, the paddle at rest."""
    s = ref.STUDY
    return {
        "name": f"still_water_{face.replace(':', 'to')}",
        "fluid": {"spacing": spacing, "depth": s["depth"]},
        "geometry": {"walls": [[[s["bed_from"], 0.0], [FACES[face], 0.0]]],
                     "wavemaker": {"type": "flap", "x": 0.0, "hinge_z": 0.0,
                                   "top_z": s["flap_top"], "period": s["period"],
                                   "height": HEIGHT_AT_REST, "ramp": s["ramp"],
                                   "absorption": "active"},
                     "breakwater": {"toe_x": s["toe_x"], "slope": face,
                                    "crest_z": s["crest_z"]}},
        "sph": {**STUDY_SPH, **sph},
        "time": {"end": end},
        "output": {"frames_every": 0, "dir": str(out)},
        "analysis": {"steady_streaming": {"start": START, "periods": PERIODS, "cell": 0.02}},
    }


def regions(toe: float, wavelength: float) -> dict[str, tuple[float, float]]:
    return {"last metre": (toe - 1.0, toe), "last wave length": (toe - wavelength, toe),
            "mid-flume": (1.0, 6.0), "face, first 0.6 m": (toe, toe + 0.6)}


def wet_cells(ds: xr.Dataset) -> np.ndarray:
    """The cells the study's analysis reads: wet in every complete period."""
    count = ds["count_period"].values
    complete = ds["period_complete"].values.astype(bool)
    return wet_every_period(count[complete] if complete.sum() >= 2 else count)


def lowest_wet(wet: np.ndarray) -> np.ndarray:
    """Each column's lowest wet cell (x, z grid)."""
    out = np.zeros(wet.shape, dtype=bool)
    for i in range(wet.shape[0]):
        rows = np.flatnonzero(wet[i])
        if rows.size:
            out[i, rows[0]] = True
    return out


def speeds_in(x: np.ndarray, speed: np.ndarray, mask: np.ndarray, x0: float, x1: float):
    """The speeds of the masked cells with x0 <= x < x1."""
    cols = (x >= x0) & (x < x1)
    return speed[cols][mask[cols]]


def region_stats(x: np.ndarray, speed: np.ndarray, wet: np.ndarray, toe: float,
                 wavelength: float) -> dict:
    """Mean and largest speed (mm/s) and the cells counted, region by region, over `wet`."""
    bands = regions(toe, wavelength)
    out = {}
    for name, (x0, x1) in bands.items():
        v = speeds_in(x, speed, wet, x0, x1)
        out[name] = ({"mean": 1e3 * float(v.mean()), "max": 1e3 * float(v.max()),
                      "cells": int(v.size)} if v.size else None)
    v = speeds_in(x, speed, lowest_wet(wet), *bands["last wave length"])
    out[NEAR_BED] = ({"mean": 1e3 * float(v.mean()), "max": 1e3 * float(v.max()),
                      "cells": int(v.size)} if v.size else None)
    return out


def measure(run_dir: Path) -> dict:
    """One finished run's mean flow by region (mm/s), its cells found and its face."""
    case = load_case(run_dir / "case.yaml")
    toe = case.geometry.breakwater.toe_x
    wavelength = 2.0 * math.pi / theory.wavenumber(case.geometry.wavemaker.period,
                                                    case.fluid.depth)
    with xr.open_dataset(run_dir / "streaming.nc") as ds:
        x = ds["x"].values
        speed = ds["speed"].values
        wet = wet_cells(ds) & np.isfinite(speed)
    report = json.loads((run_dir / "streaming.json").read_text())
    found = [c for c in report["cells"] if c.get("found")]
    strongest = max((abs(c.get("t", 0.0)) for c in report["cells"]), default=0.0)
    summary = read_summary(run_dir)
    return {"run": str(run_dir), "face": str(case.geometry.breakwater.slope),
            "height": case.geometry.wavemaker.height,
            "at_rest": case.geometry.wavemaker.height < AT_REST_BELOW,
            "spacing": case.fluid.spacing, "scheme": case.sph.label,
            "wall_time_s": summary.get("wall_time_s"), "status": summary.get("status"),
            "regions": region_stats(x, speed, wet, toe, wavelength),
            "cells_found": len(found), "extrema": len(report["cells"]),
            "t_critical": report["significance"]["t_critical"], "strongest_t": strongest,
            "toe_x": toe, "wavelength": wavelength, "_x": x, "_speed": speed, "_wet": wet}


def against_waves(rest: dict, waves: dict) -> dict:
    """Both runs over the cells wet in both (the waves' run reads none that its troughs dry),
    the rest's mean speed over the waves' region by region, and the share of the last wave
    length's cells where the rest's speed passes GOAL_SHARE_OF_WAVES of the waves' mean speed
    there (a cell by cell ratio would count the waves' own stagnation points)."""
    if rest["_speed"].shape != waves["_speed"].shape:
        return None  # another grid: another spacing or flume
    both = rest["_wet"] & waves["_wet"]
    args = (rest["_x"], both, rest["toe_x"], rest["wavelength"])
    r_stats = region_stats(args[0], rest["_speed"], *args[1:])
    w_stats = region_stats(args[0], waves["_speed"], *args[1:])
    ratios = {name: (r["mean"] / w_stats[name]["mean"]
                     if r and w_stats[name] and w_stats[name]["mean"] > 0 else None)
              for name, r in r_stats.items()}
    x0, x1 = regions(rest["toe_x"], rest["wavelength"])["last wave length"]
    r = speeds_in(rest["_x"], rest["_speed"], both, x0, x1)
    w = w_stats["last wave length"]
    share = (float(np.mean(1e3 * r > GOAL_SHARE_OF_WAVES * w["mean"])) if r.size and w
             else math.nan)
    return {"waves_run": waves["run"], "rest": r_stats, "waves": w_stats, "ratio": ratios,
            "cells_over_goal_share": share}


def verdict(rest: dict, compared: dict | None) -> dict:
    near = rest["regions"][NEAR_BED]["mean"] * 1e-3
    out = {"near_bed": near < GOAL_NEAR_BED, "nothing_found": rest["cells_found"] == 0}
    if compared is not None:
        out["below_share_of_waves"] = all(v < GOAL_SHARE_OF_WAVES
                                          for v in compared["ratio"].values() if v is not None)
    return out


def run_still_water(out: Path, spacing: float | None = None, sph: dict | None = None,
                    end: float | None = None, runs: list[Path] | None = None,
                    echo=print) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    if runs:
        measured = [measure(r) for r in runs]
    else:
        spacing = spacing or SPACING
        sph = {k: v for k, v in (sph or {}).items() if k != "scheme"}
        measured = []
        for face in FACES:
            data = case_data(face, spacing, sph, out / face.replace(":", "to"),
                             end=end or END)
            run = run_case(case_from_dict(data, source="validate:still_water"),
                           progress=sys.stderr.isatty())
            measured.append(measure(run.out_dir))
            echo(f"{face}: done in {run.summary['wall_time_s']:.0f} s")
    rests = [m for m in measured if m["at_rest"]]
    waves = {m["face"]: m for m in measured if not m["at_rest"]}
    names = list(regions(0.0, 1.0)) + [NEAR_BED]
    rows, results = [], []
    for m in rests:
        compared = against_waves(m, waves[m["face"]]) if m["face"] in waves else None
        v = verdict(m, compared)
        stats = compared["rest"] if compared else m["regions"]
        cells = [_cell(stats[n], compared["ratio"][n] if compared else None) for n in names]
        share = compared["cells_over_goal_share"] if compared else math.nan
        rows.append([m["face"], f"{m['spacing']:g}", *cells,
                     f"{m['cells_found']} of {m['extrema']} (t_crit {m['t_critical']:.2f}, "
                     f"strongest {m['strongest_t']:.1f})",
                     "-" if math.isnan(share) else f"{100 * share:.0f} %",
                     ", ".join(k for k, ok in v.items() if not ok) or "all met"])
        results.append({k: val for k, val in m.items() if not k.startswith("_")}
                       | {"against_waves": compared, "goals_met": v})
    header = ["face", "dx", *[f"{n} (mm/s)" for n in names], "cells found at rest",
              "last wave length's cells over 10 % of the waves' mean", "goals missed"]
    echo(text_table(header, rows))
    result = {"case": "still_water", "goal": {"near_bed_m_s": GOAL_NEAR_BED,
                                              "share_of_waves": GOAL_SHARE_OF_WAVES},
              "runs": results}
    write_json(out / "validation.json", result)
    write_text(out / "report.md", "\n".join([
        "# Validation: still water in the study flume", "",
        "The breakwater study's flumes with the paddle at rest (height 1e-6 m), run and "
        f"averaged as the study's (10 periods from {START} s). Time-mean speed over the cells "
        "wet in every period: mean (largest) in each region; where a run with waves of the "
        "same face was given, over the cells wet in both, with the ratio to the waves' mean "
        "there. Goals: near the bed (the run's own cells) below "
        f"{1e3 * GOAL_NEAR_BED:g} mm/s, no cell found, every region below "
        f"{100 * GOAL_SHARE_OF_WAVES:g} % of the waves'.", "",
        markdown_table(header, rows), ""]))
    return result


def _cell(r: dict | None, ratio: float | None) -> str:
    if r is None:
        return "-"
    text = f"{r['mean']:.2f} ({r['max']:.2f})"
    return text + (f", {100 * ratio:.0f} % of the waves'" if ratio is not None else "")

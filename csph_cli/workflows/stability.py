"""`csph stability`: a matrix of stiff and extreme scenes, each run and judged.

Per scene: reached the end or not, the smallest and median time step, the largest
|rho/rho0 - 1|, fluid through a wall (retired as leaked), fluid retired for leaving the domain,
and the energy budget drift: the change of kinetic + potential + elastic + wall-spring energy
minus the paddle's work, over the energy the scene sets in motion (so a dissipative run shows a
negative drift, -1 at most, and a run that gains energy from nowhere a positive one).
"""

import copy
import math
from pathlib import Path

import numpy as np

from ..case import case_from_dict
from ..case import reference as ref
from ..case.loader import apply_overrides
from ..output import write_json, write_text
from ..output.report import figure, markdown_table, save, text_table
from ..run.monitors import EnergyMonitor
from ..run.runner import run_case

TANK = [[[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]]


def still_tank(dx, end, **sph):
    return {"fluid": {"spacing": dx, "depth": 0.5}, "geometry": {"walls": TANK},
            "time": {"end": end}, "sph": sph}


def dambreak(dx, end, **sph):
    """The column 1.2 m long and 0.6 m high of Colagrossi & Landrini (2003) and Buchner (2002)."""
    return {"fluid": {"spacing": dx, "blocks": [ref.dambreak_column()]},
            "geometry": {"walls": ref.dambreak_walls()},
            "time": {"end": end}, "sph": sph}


def zhang(dx, end, height=0.09, **sph):
    return {"fluid": {"spacing": dx, "depth": ref.ZHANG["depth"]},
            "geometry": {"walls": ref.zhang_walls(), "wavemaker": ref.zhang_flap(height)},
            "time": {"end": end}, "sph": sph,
            "gauges": {"every": 0.02, "points": [
                {"name": "overtopping", "kind": "overtopping", "x": ref.ZHANG["wall_x"]}]}}


def slope_breaking(dx, end, height=0.12, **sph):
    """Twice the paper's wave height on the 2:1 slope; a piston, since a flap hinged at the bed
    would need a stroke of 0.5 m in 0.3 m of water for it."""
    return {"fluid": {"spacing": dx, "depth": 0.3},
            "geometry": {"walls": [[[-0.4, 0.0], [9.4, 0.0]]],
                         "wavemaker": {"type": "piston", "x": 0.0, "top_z": 0.7, "period": 2.41,
                                       "height": height, "ramp": 4.82},
                         "breakwater": {"toe_x": 8.0, "slope": "2:1", "crest_z": 0.6}},
            "time": {"end": end}, "sph": sph}


def beach_breaking(dx, end, height=0.12, **sph):
    """slope_breaking's wave on the same 2:1 face drawn as the flume's own wall line (a beach:
    scene/layers.lattice_band), run-up and backwash over a sloped wall."""
    data = slope_breaking(dx, end, height, **sph)
    del data["geometry"]["breakwater"]
    data["geometry"]["walls"] = [[[-0.4, 0.0], [8.0, 0.0], [9.2, 0.6], [9.4, 0.6]]]
    return data


def sloshing(dx, end, **sph):
    """A tank released from a 0.4 m step of the free surface: sloshing of large amplitude."""
    return {"fluid": {"spacing": dx, "blocks": [{"x": [0.0, 0.5], "z": [0.0, 0.5]},
                                                 {"x": [0.5, 1.0], "z": [0.0, 0.1]}]},
            "geometry": {"walls": TANK}, "time": {"end": end}, "sph": sph}


def matrix(quick: bool) -> list[tuple[str, str, dict]]:
    """(name, what it stresses, case dict) of every scene; quick: coarse and short, for CI."""
    if quick:
        return [
            ("still_long", "stiff: many steps at rest", still_tank(0.05, 2.0)),
            ("c40", "stiff: c_s factor 40", dambreak(0.05, 0.3, sound_speed_factor=40)),
            ("alpha0", "stiff: no artificial viscosity", dambreak(0.05, 0.3, alpha=0.0)),
            ("h1.0", "stiff: h = 1.0 dx", dambreak(0.05, 0.3, h_factor=1.0)),
            ("h2.0", "stiff: h = 2.0 dx", dambreak(0.05, 0.3, h_factor=2.0)),
            ("zhang_H0.18", "extreme: overtopped wall", zhang(0.065, 2.0, height=0.18)),
            ("dambreak_wall", "extreme: impact on the far wall", dambreak(0.05, 1.0)),
            ("sloshing", "extreme: large-amplitude sloshing", sloshing(0.05, 1.0)),
            ("dambreak_sps", "extreme: the impact with the SPS turbulence closure",
             dambreak(0.05, 1.0, viscosity="laminar_sps")),
        ]
    return [
        ("still_long", "stiff: a long still-tank run", still_tank(0.02, 10.0)),
        ("still_fine", "stiff: the finest spacing, dx 0.005", still_tank(0.005, 0.5)),
        ("c40", "stiff: c_s factor 40 (the top of 10..40)",
         dambreak(0.02, 1.0, sound_speed_factor=40)),
        ("alpha0", "stiff: alpha = 0, no artificial viscosity", zhang(0.03, 6.0, alpha=0.0)),
        ("h1.0", "stiff: h = 1.0 dx", dambreak(0.02, 1.0, h_factor=1.0)),
        ("h1.5", "stiff: h = 1.5 dx", dambreak(0.02, 1.0, h_factor=1.5)),
        ("h2.0", "stiff: h = 2.0 dx", dambreak(0.02, 1.0, h_factor=2.0)),
        ("zhang_H0.12", "extreme: Zhang test 2, wall overtopped", zhang(0.03, 12.0, 0.12)),
        ("zhang_H0.15", "extreme: Zhang test 3, wall overtopped", zhang(0.03, 12.0, 0.15)),
        ("zhang_H0.18", "extreme: Zhang test 4, wall overtopped", zhang(0.03, 12.0, 0.18)),
        ("dambreak_wall", "extreme: dam break hitting the far wall", dambreak(0.02, 2.0)),
        ("slope_breaking", "extreme: H 0.12 m (2x) breaking on the 2:1 slope",
         slope_breaking(0.02, 12.0)),
        ("beach_breaking", "extreme: the same wave breaking on a 2:1 beach drawn as a wall "
         "line", beach_breaking(0.02, 12.0)),
        ("sloshing", "extreme: large-amplitude sloshing", sloshing(0.02, 4.0)),
        ("dambreak_sps", "extreme: the dam break with the SPS turbulence closure",
         dambreak(0.02, 2.0, viscosity="laminar_sps")),
        ("slope_breaking_sps", "extreme: breaking on the 2:1 slope with the SPS closure",
         slope_breaking(0.02, 12.0, viscosity="laminar_sps")),
    ]


def energy_drift(rows) -> float:
    """(E(end) - E(0) - paddle work) / the energy the scene sets in motion, the largest of the
    paddle's work, the peak kinetic energy and the potential energy released; NaN without
    samples. -1: all of it dissipated (or carried out by retired fluid); > 0: energy gained."""
    if not rows or len(rows) < 2:
        return math.nan
    a = np.asarray(rows)
    total = a[:, 1] + a[:, 2] + a[:, 3] + a[:, 4]
    scale = max(np.max(np.abs(a[:, 5])), np.max(a[:, 1]), a[0, 2] - np.min(a[:, 2]), 1e-12)
    return float((total[-1] - total[0] - a[-1, 5]) / scale)


def verdict(s: dict) -> str:
    """stable | leaks (...) | unstable: <why>; a run that lost fluid still reached its end."""
    if s["status"] not in ("ok", "fluid_lost"):
        return f"unstable: {s['status']}"
    through = s["n_leaked"] + s.get("n_escaped", 0)
    if through or s["status"] == "fluid_lost":
        return (f"leaks ({through} through walls, "
                f"{100 * s.get('fluid_lost_fraction', 0.0):.1f} % of the fluid lost)")
    return "stable"


def run_scene(name: str, data: dict, out: Path) -> dict:
    data = copy.deepcopy(data)
    data["name"] = name
    data["output"] = {"dir": str(out / name)}
    case = case_from_dict(data, source=f"stability:{name}")
    energy = EnergyMonitor(case.time.end / 100)
    result = run_case(case, progress=False, extra_callbacks=[energy.bind])
    s = result.summary
    row = {"scene": name,
           "reached_end": s["status"] in ("ok", "fluid_lost") and s["t_end"] >= case.time.end,
           "t_end": s["t_end"], "dt_min_s": s["dt_min_s"], "dt_median_s": s["dt_median_s"],
           "density_deviation_max": s["density_deviation_max"], "n_leaked": s["n_leaked"],
           "n_retired": s["n_retired"], "fluid_lost_fraction": s["fluid_lost_fraction"],
           "energy_drift": energy_drift(energy.rows),
           "particles": s["n_fluid"] + s["n_boundary"], "steps": s["steps"],
           "wall_time_s": s["wall_time_s"], "status": s["status"], "diagnosis": s["diagnosis"]}
    row["verdict"] = verdict(s)
    row["energy"] = energy.rows
    return row


HEADER = ["scene", "what", "end", "dt min (s)", "dt median (s)", "max |rho/rho0-1|",
          "leaked", "retired", "energy drift", "verdict", "wall (s)"]


def stability(out: Path, quick: bool = False, density_diffusion: float = 0.1,
              echo=print, scheme: str = "modern", only: list[str] | None = None,
              sets: dict | None = None) -> dict:
    """The matrix with `scheme` for every scene (its stiff keys override that preset's); with
    the paper's scheme, each failing scene is run again with density diffusion added. only:
    these scenes, in this order; sets: dotted case overrides for every scene (`--set`)."""
    out.mkdir(parents=True, exist_ok=True)
    scenes = matrix(quick)
    if only:
        by_name = {name: (name, what, data) for name, what, data in scenes}
        unknown = [n for n in only if n not in by_name]
        if unknown:
            raise ValueError(f"--only: unknown scene {unknown[0]!r}; allowed: "
                             f"{', '.join(by_name)}")
        scenes = [by_name[n] for n in only]
    for name, _, data in scenes:
        data["sph"] = {"scheme": scheme, **data["sph"]}
        if sets:
            apply_overrides(data, sets, f"stability:{name}")
    rows = []

    def record(row):  # the matrix so far is on disk after every scene
        rows.append(row)
        write_json(out / "stability.json", {"quick": quick, "complete": False, "scenes": [
            {k: v for k, v in r.items() if k != "energy"} for r in rows]})

    for name, what, data in scenes:
        echo(f"-- {name}: {what}")
        record(run_scene(name, data, out) | {"what": what})
        if rows[-1]["status"] == "interrupted":  # a signal stops the matrix, not one scene
            echo("interrupted: the matrix so far is in stability.json")
            return {"scenes": rows}
    # the established remedy, density diffusion, for every scene the paper's scheme fails
    for (name, what, data), r in zip(scenes, list(rows), strict=True):
        if r["verdict"] != "stable" and scheme == "paper":
            d = copy.deepcopy(data)
            d["sph"]["density_diffusion"] = density_diffusion
            echo(f"-- {name}_delta: the same with density diffusion delta {density_diffusion}")
            record(run_scene(f"{name}_delta", d, out) | {"what": what + ", + delta-SPH"})
            if rows[-1]["status"] == "interrupted":
                return {"scenes": rows}
    table = [[r["scene"], r["what"], "yes" if r["reached_end"] else f"no ({r['t_end']:.3g} s)",
              r["dt_min_s"], r["dt_median_s"], r["density_deviation_max"], r["n_leaked"],
              r["n_retired"], r["energy_drift"], r["verdict"], r["wall_time_s"]] for r in rows]
    echo(text_table(HEADER, table))
    figures(rows, out)
    write_json(out / "stability.json", {"quick": quick, "scheme": scheme, "set": sets or {},
                                        "complete": True,
                                        "scenes": [
        {k: v for k, v in r.items() if k != "energy"} for r in rows]})
    write_text(out / "stability.md", "\n".join([
        f"# Stability matrix, scheme {scheme}" + (" (quick)" if quick else "")
        + "".join(f", {k} = {v}" for k, v in (sets or {}).items()), "",
        markdown_table(HEADER, table), "",
        "energy drift: (E(end) - E(0) - paddle work) / largest energy moved, E = kinetic + "
        "potential + elastic + wall-spring energy of the fluid (negative: dissipated).", "",
        "![energy and density of the worst scenes](stability.png)", ""]))
    return {"scenes": rows}


def figures(rows: list[dict], out: Path) -> None:
    worst = sorted(rows, key=lambda r: (r["verdict"] == "stable",
                                        -abs(r["energy_drift"]) if math.isfinite(
                                            r["energy_drift"]) else 0))[:4]
    fig, ax = figure(figsize=(8, 4))
    for r in worst:
        if r["energy"]:
            a = np.asarray(r["energy"])
            total = a[:, 1] + a[:, 2] + a[:, 3] + a[:, 4] - a[:, 5]
            ax.plot(a[:, 0], total - total[0], label=f"{r['scene']} ({r['verdict']})")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("E - E(0) - paddle work (J/m)")
    ax.legend(fontsize=8)
    ax.set_title("energy budget of the worst scenes")
    save(fig, out / "stability.png")

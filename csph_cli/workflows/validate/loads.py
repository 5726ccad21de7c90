"""`csph validate loads`: still water beside walls and faces, and the loads on them.

Two scenes at rest, each at every spacing asked: a closed tank 2 m long (vertical walls), and
the same tank with a 2:1 face standing in its right half. Measured after the water has settled:
- the time-mean speed of the flow, cell by cell, within 1 m of every wall and face (still
  water must stay still; goal below 0.5 mm/s);
- the still level at mid-tank against `depth` (goal within 0.1 dx);
- the horizontal force on each side wall against rho g d^2 / 2, the vertical force on the bed
  against rho g d times the tank's length, the moment on the left wall about its foot against
  rho g d^3 / 6 (force gauges, goal within 0.5 %); beside them the side wall's force and the
  bed's against the water the scene holds (laid at eq. (9)'s hydrostatic density, a weakly
  compressible column weighs g d / (2 c^2) more than rho g d: 0.35 % at the preset's c);
- the pressure on a side wall (wall_pressure gauges) and in the water above the bed at 0.5, 1,
  2 and 3 h (point pressure gauges) against rho g (d - z) (goal within 0.5 %).
And two wave flumes, a flap and a piston making the breakwater study's period in its depth
(T 2.41 s, d 0.3 m) at a height linear theory holds for (H 0.02 m: H/d 0.067, Ursell number
12, against the study's H 0.06 m, Ursell 37, whose first harmonic the flap makes 4.6 % high)
into a damping zone: the wave made (its incident height split from a row of surface gauges
1-3 m from the paddle), the paddle's force at the wave's frequency against linear wavemaker
theory, and its mean power against the energy flux E c_g of the wave asked for and of the net
wave measured (goal within 5 %).
"""

import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ...case import case_from_dict
from ...case import reference as ref
from ...model.state import FLUID, KIND, MASS, U, W, X, Z
from ...output import write_json, write_text
from ...output.report import markdown_table, text_table
from ...run.runner import run_case
from ...run.simulation import Callback, Schedule

LENGTH, DEPTH, WALL_TOP = 2.0, 0.4, 0.8
FACE_TOE, FACE_SLOPE, FACE_CREST = 1.0, "2:1", 0.48  # the crest ends 4 cm before the wall
END = 10.0  # s simulated
SETTLE = 5.0  # s: measured from here on (the start-up seiche has died down)
SAMPLE_EVERY = 0.05  # s: the mean-flow samples
CELL = 0.05  # m: the mean-flow grid
NEAR_WALL = 1.0  # m: the region "within 1 m of every wall and face"
GOALS = {"mean_speed": 0.5e-3, "level_dx": 0.1, "load": 0.005, "pressure": 0.005}
SCENES = ("tank", "slope", "beach", "flap", "piston")
# the study's period and depth; a height within linear wavemaker theory's reach
PADDLE_WAVE = {"period": ref.STUDY["period"], "depth": ref.STUDY["depth"], "height": 0.02}
PADDLE_ROW = [round(1.0 + 0.2 * i, 2) for i in range(11)]  # m: the surface row, about L/2
FLUME_LENGTH, DAMPING_FROM = 10.0, 7.0  # m: the flume, and where its damping zone starts
PADDLE_END = 12.0  # s: before what the zone sends back reaches the paddle
GOALS["paddle"] = 0.05


WET_SHARE = 0.5  # of the samples: a cell with fluid less often has no mean flow to read


class MeanFlow(Callback):
    """Time mean of the fluid's velocity on a grid of CELL squares, sampled every
    SAMPLE_EVERY from SETTLE on, over the samples at which a cell holds fluid; a cell that
    holds fluid at fewer than WET_SHARE of the samples (one the solid fills but for a corner,
    or the surface's) has no mean flow to read (NaN), as the steady-streaming analysis reads
    only cells wet throughout."""

    def __init__(self, model, nx: int, nz: int):
        self.model = model
        self.schedule = Schedule(SAMPLE_EVERY, SETTLE)
        self.su = np.zeros((nx, nz))
        self.sw = np.zeros((nx, nz))
        self.n = np.zeros((nx, nz))
        self.wet = np.zeros((nx, nz))
        self.samples = 0

    def __call__(self, sim) -> None:
        S = self.model.S
        f = S[KIND] == FLUID
        nx, nz = self.su.shape
        ix = np.clip((S[X, f] / CELL).astype(np.int64), 0, nx - 1)
        iz = np.clip((S[Z, f] / CELL).astype(np.int64), 0, nz - 1)
        np.add.at(self.su, (ix, iz), S[U, f])
        np.add.at(self.sw, (ix, iz), S[W, f])
        np.add.at(self.n, (ix, iz), 1.0)
        holds = np.zeros(self.n.shape, dtype=bool)
        holds[ix, iz] = True
        self.wet += holds
        self.samples += 1

    def finalize(self, sim) -> None:
        pass

    def speed(self) -> np.ndarray:
        """|time-mean velocity| per cell, NaN where fluid came at fewer than WET_SHARE of the
        samples."""
        n = np.where(self.wet >= WET_SHARE * max(self.samples, 1), self.n, np.nan)
        return np.hypot(self.su / n, self.sw / n)


def scene_case(scene: str, dx: float, sph: dict, out: Path, settle: dict | None = None) -> dict:
    walls = [[[0.0, WALL_TOP], [0.0, 0.0], [LENGTH, 0.0], [LENGTH, WALL_TOP]]]
    gauges = [{"name": "f_left", "kind": "force", "part": "walls.0.0", "about": [0.0, 0.0]},
              {"name": "f_bed", "kind": "force", "part": "walls.0.1"},
              {"name": "eta_mid", "kind": "surface", "x": 0.25 * LENGTH}]
    data = {"name": f"loads_{scene}", "fluid": {"spacing": dx, "depth": DEPTH,
                                                 **({"settle": settle} if settle else {})},
            "geometry": {"walls": walls}, "time": {"end": END}, "sph": dict(sph),
            "output": {"dir": str(out)}, "gauges": {"every": 0.01, "points": gauges}}
    if scene == "tank":
        gauges.append({"name": "f_right", "kind": "force", "part": "walls.0.2"})
    elif scene == "beach":  # the slope's face and crest drawn as the wall line itself
        run = FACE_CREST * float(FACE_SLOPE.split(":")[0]) / float(FACE_SLOPE.split(":")[1])
        data["geometry"]["walls"] = [[[0.0, WALL_TOP], [0.0, 0.0], [FACE_TOE, 0.0],
                                      [FACE_TOE + run, FACE_CREST], [LENGTH, FACE_CREST],
                                      [LENGTH, WALL_TOP]]]
    else:
        data["geometry"]["breakwater"] = {"toe_x": FACE_TOE, "slope": FACE_SLOPE,
                                          "crest_z": FACE_CREST}
    for k, frac in enumerate((0.25, 0.5, 0.75)):
        gauges.append({"name": f"pw{k}", "kind": "wall_pressure", "x": 0.0,
                       "z": frac * DEPTH, "diameter": max(2 * dx, 0.02)})
    h = case_from_dict(data, source="validate:loads").sph.h_factor * dx
    for k, m in enumerate((0.5, 1.0, 2.0, 3.0)):
        gauges.append({"name": f"pb{k}", "kind": "pressure", "x": 0.25 * LENGTH, "z": m * h})
    return data


def paddle_case(kind: str, dx: float, sph: dict, out: Path) -> dict:
    w = PADDLE_WAVE
    return {"name": f"loads_{kind}", "fluid": {"spacing": dx, "depth": w["depth"]},
            "geometry": {"walls": [[[-0.5, 0.0], [FLUME_LENGTH, 0.0], [FLUME_LENGTH, 0.7]]],
                         "wavemaker": {"type": kind, "x": 0.0, "top_z": 0.7,
                                       "period": w["period"], "height": w["height"],
                                       "ramp": 2 * w["period"]},
                         "damping_zone": {"x": [DAMPING_FROM, FLUME_LENGTH]}},
            "time": {"end": PADDLE_END}, "sph": dict(sph), "output": {"dir": str(out)},
            "gauges": {"every": 0.01, "points": [
                {"name": "pad", "kind": "force", "part": "paddle"},
                *({"name": f"e{i}", "kind": "surface", "x": x} for i, x in enumerate(PADDLE_ROW))]}}


def measure_paddle(kind: str, dx: float, sph: dict, out: Path, echo) -> dict:
    """The wave made, the paddle's force at the wave's frequency and its mean power, from a
    ramp and a period after it to the end, against linear wavemaker theory and the energy flux
    of the wave asked for and of the net wave measured (incident less reflected)."""
    from ...analysis import standing as st
    from ...analysis import theory
    from ...analysis.wave_separation import split_row

    case = case_from_dict(paddle_case(kind, dx, sph, out), source="validate:loads")
    run = run_case(case, progress=sys.stderr.isatty())
    with xr.open_dataset(out / "gauges.nc") as ds:
        g = ds.load()
    w = PADDLE_WAVE
    t = g["time"].values
    t_from = 3 * w["period"]
    win = t >= t_from
    omega = 2 * math.pi / w["period"]
    k = theory.wavenumber(w["period"], w["depth"], case.gravity)
    _, amp, _ = st.harmonic_fit(t[win], g["pad_fx"].values[win], omega)
    stroke = theory.stroke_for_height(kind, w["height"], w["period"], w["depth"])
    force = theory.wavemaker_force_amplitude(kind, stroke, w["period"], w["depth"],
                                             rho=case.fluid.density, g=case.gravity)
    eta = np.column_stack([g[f"e{i}"].values for i in range(len(PADDLE_ROW))])
    a_i, a_r, misfit = split_row(t, eta, np.asarray(PADDLE_ROW), omega, k, t_from, t[-1])
    # the mean fitted beside the first harmonics: the rest force times the paddle's velocity
    # (23 W/m at omega beside a mean of 0.76 in the linear piston flume) leaves a window's
    # plain mean off unless the window is whole periods to the sample
    power = float(st.harmonics_fit(t[win], g["pad_power"].values[win], omega, 3)[0][0])
    e_cg = (case.fluid.density * case.gravity / 8
            * theory.group_velocity(w["period"], w["depth"], case.gravity))
    flux, net = e_cg * w["height"] ** 2, e_cg * 4 * (abs(a_i) ** 2 - abs(a_r) ** 2)
    s = run.summary
    made = 2 * abs(a_i)
    result = {"scene": kind, "spacing": dx, "n_fluid": s["n_fluid"], "steps": s["steps"],
              "wall_time_s": s["wall_time_s"], "status": s["status"],
              "wave": {"incident height": made, "reflected height": 2 * abs(a_r),
                       "split misfit": misfit},
              "paddle": {"incident height": {"value": made, "reference": w["height"],
                                             "error": made / w["height"] - 1.0},
                         "force amplitude": {"value": float(amp[0]), "reference": force,
                                             "error": float(amp[0]) / force - 1.0},
                         "mean power": {"value": power, "reference": flux,
                                        "error": power / flux - 1.0},
                         "mean power / the net wave's flux": {
                             "value": power, "reference": net, "error": power / net - 1.0}}}
    echo(f"{kind} dx {dx:g}: incident height {made:.4f} m (asked {w['height']:g}), force "
         f"amplitude {amp[0]:.2f} N/m (linear wavemaker theory {force:.2f}), mean power "
         f"{power:.3f} W/m (E c_g {flux:.3f}; of the net wave measured {net:.3f})")
    return result


def measure(scene: str, dx: float, sph: dict, out: Path, echo, settle=None) -> dict:
    if scene in ("flap", "piston"):
        return measure_paddle(scene, dx, sph, out, echo)
    data = scene_case(scene, dx, sph, out, settle)
    case = case_from_dict(data, source="validate:loads")
    nx, nz = math.ceil(LENGTH / CELL), math.ceil(DEPTH / CELL)
    flows = []

    held = {}

    def make(model):
        fluid = model.S[KIND, :model.n] == FLUID
        held["mass"] = float(model.S[MASS, :model.n][fluid].sum())
        held["b"], held["gamma"] = model.physics.b_tait, model.physics.gamma
        flows.append(MeanFlow(model, nx, nz))
        return flows[0]

    run = run_case(case, progress=sys.stderr.isatty(),
                   extra_callbacks=[make])
    with xr.open_dataset(out / "gauges.nc") as ds:
        g = ds.load()
    late = g["time"].values >= SETTLE
    rho, grav = case.fluid.density, case.gravity
    d = DEPTH
    h = case.sph.h_factor * dx

    def mean(var):
        return float(np.mean(g[var].values[late])) if late.any() else math.nan

    def rel(value, ref):
        return {"value": value, "reference": ref, "error": value / ref - 1.0}

    speed = flows[0].speed()
    xc = (np.arange(nx) + 0.5) * CELL
    near_left = xc < NEAR_WALL
    if scene == "tank":
        near_right = xc > LENGTH - NEAR_WALL
    else:  # from 1 m before the toe to where the face meets the still level
        near_right = (xc > FACE_TOE - NEAR_WALL) & (xc < FACE_TOE + 2.0 * DEPTH)
    far_name = {"tank": "right wall", "slope": f"{FACE_SLOPE} face"}.get(
        scene, f"{FACE_SLOPE} beach (a wall line)")
    regions = {"left wall": near_left, far_name: near_right}
    speeds = {}
    for name, cols in regions.items():
        s = speed[cols]
        s = s[np.isfinite(s)]
        # a run that stopped before SETTLE has no samples: its figures are NaN, and say so
        speeds[name] = ({"mean": float(np.mean(s)), "max": float(np.max(s))} if s.size
                        else {"mean": math.nan, "max": math.nan})
    if run.summary["status"] != "ok" or not late.any():
        echo(f"{scene} dx {dx:g}: the run stopped at t = {run.summary['t_end']:.4g} s "
             f"({run.summary['status']}), before the means' {SETTLE:g} s: no figures")
    f_side = rho * grav * d * d / 2
    loads = {"left wall Fx": rel(-mean("f_left_fx"), f_side),
             "left wall moment about its foot": rel(mean("f_left_m"), rho * grav * d ** 3 / 6)}
    loads["left wall Fx against the held column"] = rel(
        -mean("f_left_fx"), held_column_thrust(d, rho, grav, held["b"], held["gamma"]))
    if scene == "tank":
        loads["right wall Fx"] = rel(mean("f_right_fx"), f_side)
        loads["bed Fz"] = rel(-mean("f_bed_fz"), rho * grav * d * LENGTH)
        loads["bed Fz against the water held"] = rel(-mean("f_bed_fz"), held["mass"] * grav)
    pressures = {}
    for k, frac in enumerate((0.25, 0.5, 0.75)):
        z = frac * d
        pressures[f"left wall, z = {z:g} m"] = rel(mean(f"pw{k}_p"), rho * grav * (d - z))
    for k, m in enumerate((0.5, 1.0, 2.0, 3.0)):
        z = m * h
        pressures[f"point gauge, {m:g} h above the bed"] = rel(mean(f"pb{k}_p"),
                                                               rho * grav * (d - z))
    level = mean("eta_mid") / dx
    s = run.summary
    result = {"scene": scene, "spacing": dx, "n_fluid": s["n_fluid"], "steps": s["steps"],
              "wall_time_s": s["wall_time_s"], "status": s["status"],
              "mean_speed": speeds, "still_level_dx": level, "loads": loads,
              "pressures": pressures}
    echo(f"{scene} dx {dx:g}: mean speed "
         + ", ".join(f"{k} {1e3 * v['mean']:.2f} mm/s (max {1e3 * v['max']:.2f})"
                     for k, v in speeds.items())
         + f"; still level {level:+.3f} dx")
    return result


def held_column_thrust(d: float, rho0: float, g: float, b: float, gamma: float) -> float:
    """The thrust (N/m) on a side wall of the water the scene holds: its fluid is laid at the
    density of eq. (9) under rho0 g (d - z) with mass rho dx^2, so a column's pressure at
    depth D is the weight above it, p(D) = g int_0^D rho0 (1 + rho0 g D' / B)^(1/gamma) dD',
    integrated here over the depth (rho0 g d^2 / 2 in the incompressible limit)."""
    a = rho0 * g / b
    k = 1.0 + 1.0 / gamma
    return b / k * (math.expm1((k + 1.0) * math.log1p(a * d)) / (a * (k + 1.0)) - d)


def run_loads(out: Path, spacings=(0.04, 0.02), scenes=SCENES, sph: dict | None = None,
              echo=print) -> dict:
    """Every scene at every spacing; writes report.md and validation.json into out."""
    sph = sph or {}
    out.mkdir(parents=True, exist_ok=True)
    results = [measure(scene, dx, sph, out / f"{scene}_dx{dx:g}", echo)
               for scene in scenes for dx in spacings]
    rows = []
    for r in results:
        where = f"{r['scene']}, dx {r['spacing']:g}"
        for name, v in r.get("paddle", {}).items():
            rows.append([where, f"paddle {name}", f"{v['value']:.4g} ({100 * v['error']:+.2f} %)",
                         f"{v['reference']:.4g}, within {100 * GOALS['paddle']:g} %",
                         _verdict(abs(v["error"]) < GOALS["paddle"])])
        if "paddle" in r:
            continue
        for name, v in r["mean_speed"].items():
            rows.append([where, f"mean speed within {NEAR_WALL:g} m of the {name}",
                         f"{1e3 * v['mean']:.2f} mm/s (cell max {1e3 * v['max']:.2f})",
                         "< 0.5 mm/s", _verdict(v["mean"] < GOALS["mean_speed"])])
        rows.append([where, "still level at mid-tank - depth", f"{r['still_level_dx']:+.3f} dx",
                     "within 0.1 dx", _verdict(abs(r["still_level_dx"]) < GOALS["level_dx"])])
        for group, goal in (("loads", GOALS["load"]), ("pressures", GOALS["pressure"])):
            for name, v in r[group].items():
                rows.append([where, name, f"{v['value']:.5g} ({100 * v['error']:+.2f} %)",
                             f"{v['reference']:.5g}, within {100 * goal:g} %",
                             _verdict(abs(v["error"]) < goal)])
    header = ["scene", "what", "csph", "reference, goal", "meets"]
    echo(text_table(header, rows))
    label = sph.get("scheme", "modern")
    write_json(out / "validation.json", {"case": "loads", "sph": sph, "scenes": results})
    write_text(out / "report.md", "\n".join([
        "# Validation: still water beside walls, and the loads on them", "",
        f"Scheme {label}{''.join(f', {k} {v}' for k, v in sph.items() if k != 'scheme')}; a "
        f"tank {LENGTH:g} m long with water {DEPTH:g} m deep at rest, the same tank with a "
        f"{FACE_SLOPE} breakwater face from x = {FACE_TOE:g} m, and with the same face drawn "
        f"as its wall line (a beach); {END:g} s, measured from {SETTLE:g} s "
        f"(mean flow on {CELL:g} m cells every {SAMPLE_EVERY:g} s).", "",
        markdown_table(header, rows), ""]))
    return {"scenes": results}


def _verdict(ok: bool) -> str:
    return "yes" if ok else "no"

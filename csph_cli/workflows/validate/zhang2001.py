"""`csph validate zhang2001`: the paper's Table 2 and Figure 4, with error against run time.

Runs cases/paper/zhang2001.yaml (Zhang, Cornett & Li 2001, test 1) with extra gauges: a row of
surface gauges over the first wave length from the wall and a column of velocity gauges at the
first node. In the clean window (see `analysis.standing.clean_window`) it measures the free-surface
profiles at a crest at the wall and half a period later against eq. (19), the nodes and
antinodes of the envelope, the wave length formed, and the maximum horizontal velocity at the
first node against the experiment, the paper's models and linear theory.
"""

import math
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from ...analysis import standing as st
from ...analysis import standing_wall as sw
from ...analysis import theory
from ...analysis.flume_transient import flume_pressure_head, flume_surface, flume_velocity
from ...analysis.wave_separation import split_row
from ...case import CaseLoader, case_from_dict
from ...case.presets import overlay
from ...output import write_json, write_text
from ...output.report import figure, markdown_table, metric, save, text_table
from ...run.runner import read_summary, run_case

CASE_FILE = Path(__file__).resolve().parents[3] / "cases" / "paper" / "zhang2001.yaml"
U_EXPERIMENT, U_RANS_VOF, U_PAPER = 0.37, 0.38, 0.3651
L_PAPER = 2.7
Z_BELOW_SWL = 0.40  # "40 cm depth" read as 0.40 m below still water (see the report)
PROFILE_STEP = 0.05
SAMPLE_EVERY = 0.02


def case_data(case_file: Path = CASE_FILE) -> dict:
    return yaml.load(Path(case_file).read_text(), Loader=CaseLoader)


def flume_facts(data: dict) -> dict:
    """Wall position, paddle position, depth and the waves of the case."""
    wm = data["geometry"]["wavemaker"]
    wall_x = max(p[0] for line in data["geometry"]["walls"] for p in line)
    d, period = data["fluid"]["depth"], wm["period"]
    length = theory.wavelength(period, d)
    return {"wall_x": wall_x, "paddle_x": wm["x"], "flume_length": wall_x - wm["x"],
            "depth": d, "period": period, "height": wm["height"],
            "ramp": wm.get("ramp", 2 * period), "L": length, "kind": wm["type"],
            "hinge_z": wm.get("hinge_z", 0.0)}


def with_sph(data: dict, sph: dict | None) -> dict:
    """The case data with `sph` overrides (`csph validate --scheme`, `--set sph.KEY=VALUE`)
    merged in, if any."""
    if sph:
        data["sph"] = overlay(data.get("sph") or {}, sph)
    return data


def validation_case(spacing: float | None, out: Path, end: float | None = None,
                    case_file: Path = CASE_FILE, sph: dict | None = None):
    """The shipped case with the validation's gauges, no frames, output under out/run."""
    data = with_sph(case_data(case_file), sph)
    f = flume_facts(data)
    dx = spacing or data["fluid"]["spacing"]
    data["fluid"]["spacing"] = dx
    if end is not None:
        data["time"]["end"] = end
    data["output"] = {"dir": str(out / "run")}
    reach = 1.15 * f["L"]
    xs = np.arange(1.5 * dx, reach, PROFILE_STEP)
    points = [{"name": f"eta_p{k:03d}", "kind": "surface", "x": float(f["wall_x"] - x)}
              for k, x in enumerate(xs)]
    x_node = f["wall_x"] - 0.25 * f["L"]
    zs = np.arange(0.05, f["depth"] - 0.04, 0.05)
    points += [{"name": f"u_node_{k:02d}", "kind": "velocity", "x": float(x_node),
                "z": float(z)} for k, z in enumerate(zs)]
    # at the wall itself: a run-up wire, transducers up its face and its load
    wall = _wall_part(data)
    points.append({"name": "runup_wall", "kind": "runup", "x": f["wall_x"], "z": 0.5 * f["depth"]})
    points += [{"name": f"pw_{k:02d}", "kind": "wall_pressure", "x": f["wall_x"], "z": float(z),
                "diameter": max(2.0 * dx, WALL_DIAMETER)}
               for k, z in enumerate(np.arange(0.1, f["depth"] - 0.04, 0.1))]
    points.append({"name": "f_wall", "kind": "force", "part": wall, "about": [f["wall_x"], 0.0]})
    data["gauges"] = {"every": SAMPLE_EVERY, "points": points}
    return case_from_dict(data, source=str(case_file)), f


WALL_DIAMETER = 0.02  # m: the wall transducers' face (at least 2 dx)
NEAR_REACH = 0.2  # of L: the near split's row ends short of the first node (L/4)


def _wall_part(data: dict) -> str:
    """The part name (walls.N.M) of the vertical segment at the flume's far end."""
    wall_x = flume_facts(data)["wall_x"]
    for n, line in enumerate(data["geometry"]["walls"]):
        for m, (a, b) in enumerate(zip(line[:-1], line[1:], strict=True)):
            if a[0] == b[0] == wall_x:
                return f"walls.{n}.{m}"
    raise ValueError("no vertical wall at the flume's far end")


def wall_loads(gauges: xr.Dataset, t, win, omega: float, k: float, d: float, standing: float,
               standing_near: float, rho_g: float, rest: tuple[float, float],
               k_formed: float = math.nan) -> dict:
    """The wall's run-up, pressures and load in the window: period-T amplitudes against linear
    standing-wave theory for the standing amplitude `standing` of the whole row's split, of the
    near split (`standing_near`) and of the run-up wire (pressure rho g A cosh kz / cosh kd,
    force rho g A tanh(kd) / k, moment about the wall's foot
    rho g A (kd sinh kd - cosh kd + 1) / (k^2 cosh kd)); the mean force against rho g d^2 / 2;
    then the second order (`second_order_loads`) for the near split's amplitude. With
    `k_formed`, the wave number of the wave length the run formed, the pressures also against
    linear theory for the run-up's amplitude at that wave number: what of their profile's
    departure is the flume's wave being shorter or longer than theory's, not the gauges."""
    out = {}
    if "runup_wall" not in gauges:
        return out
    _, a, *_ = _two_harmonics(t[win], gauges["runup_wall"].values[win], omega)
    out["runup_amplitude"] = metric(float(a[0]), standing, "m", "period-T amplitude of the "
                                    "run-up wire on the wall; reference the standing amplitude "
                                    "of the row's split")
    out["runup_amplitude_vs_near_fit"] = metric(float(a[0]), standing_near, "m",
                                                "the same against the near split's amplitude")
    names = sorted(v for v in gauges.data_vars if v.startswith("pw_"))
    zs = np.array([gauges[v].attrs["gauge_z"] for v in names])
    pressures = np.column_stack([gauges[v].values for v in names])
    _, pa, *_ = _two_harmonics(t[win], pressures[win], omega)

    def linear_pressure(amplitude: float, wavenumber: float) -> np.ndarray:
        """rho g A cosh(kz) / cosh(kd) at the gauges' heights."""
        return rho_g * amplitude * np.cosh(wavenumber * zs) / np.cosh(wavenumber * d)

    def pressure_metrics(key: str, reference: np.ndarray, note: str) -> None:
        for z, amp, ref in zip(zs, pa, reference, strict=True):
            out[key.format(z=z)] = metric(float(amp), float(ref), "Pa", note.format(z=z))

    pressure_metrics("wall_pressure_amplitude_z{z:.2f}", linear_pressure(standing, k),
                     "period-T amplitude on the wall at z = {z:.2f} m; linear theory for the "
                     "fitted standing amplitude")
    fx = gauges["f_wall_fx"].values
    mo = gauges["f_wall_m"].values
    mean, fa, *_ = _two_harmonics(t[win], np.column_stack([fx, mo])[win], omega)
    kd = k * d
    force = rho_g * math.tanh(kd) / k  # per metre of standing amplitude
    moment = rho_g * (kd * math.sinh(kd) - math.cosh(kd) + 1) / (k * k * math.cosh(kd))
    out["wall_force_amplitude"] = metric(float(fa[0]), standing * force, "N/m",
                                         "period-T amplitude of the horizontal force on the "
                                         "wall; linear theory")
    out["wall_moment_amplitude"] = metric(float(fa[1]), standing * moment, "N m/m",
                                          "about the wall's foot; linear theory")
    out["wall_force_amplitude_vs_near_fit"] = metric(float(fa[0]), standing_near * force, "N/m",
                                                     "linear theory for the near split's "
                                                     "amplitude")
    out["wall_moment_amplitude_vs_near_fit"] = metric(float(fa[1]), standing_near * moment,
                                                      "N m/m", "likewise")
    # the same theory for the wave the wall itself carries (its run-up wire's amplitude)
    at_wall = float(a[0])
    out["wall_force_amplitude_vs_runup"] = metric(float(fa[0]), at_wall * force, "N/m",
                                                  "linear theory for the run-up's amplitude")
    out["wall_moment_amplitude_vs_runup"] = metric(float(fa[1]), at_wall * moment, "N m/m",
                                                   "linear theory for the run-up's amplitude")
    pressure_metrics("wall_pressure_amplitude_z{z:.2f}_vs_runup", linear_pressure(at_wall, k),
                     "linear theory for the run-up's amplitude")
    if math.isfinite(k_formed):
        pressure_metrics("pressure_profile_z{z:.2f}_formed_k", linear_pressure(at_wall, k_formed),
                         "linear theory for the run-up's amplitude at the wave number of the "
                         "wave length formed")
    out["wall_force_mean"] = metric(float(abs(mean[0])), rho_g * d * d / 2, "N/m",
                                    "the window's mean horizontal force; reference the still "
                                    "water's rho g d^2 / 2 (the difference: the waves' mean)")
    out.update(second_order_loads(gauges, t, win, omega, d, standing_near, rho_g, rest))
    return out


def envelope_nodes(X: np.ndarray, amp: np.ndarray, length: float) -> tuple[float, float, float]:
    """The envelope's minima nearest L/4 and 3L/4 from the wall, and twice their spacing (the
    wave length the nodes say)."""
    minima = st.local_extrema(X, amp, "min")
    node1, node2 = st.nearest(minima, 0.25 * length), st.nearest(minima, 0.75 * length)
    return node1, node2, 2.0 * (node2 - node1) if math.isfinite(node1 + node2) else math.nan


def wall_pressures_linear_window(gauges: xr.Dataset, metrics: dict, omega: float, flume: dict,
                                 wall: float, t_lo: float, t_hi: float) -> dict:
    """The wall-pressure gauges' period-T amplitudes (wall_loads' metrics) against linear theory
    of the same flume and window at the wall (analysis.flume_transient: the ramp, dispersion,
    the wall and the paddle's re-reflection), height by height: what the solver loses, the
    window's transient and its shorter node spacing left out."""
    out = {}
    for name in sorted(v for v in gauges.data_vars if v.startswith("pw_")):
        z = float(gauges[name].attrs["gauge_z"])
        t_lin, head = flume_pressure_head([wall], z, t_hi, **flume)
        in_win = (t_lin >= t_lo) & (t_lin <= t_hi)
        _, lin, *_ = _two_harmonics(t_lin[in_win], head[in_win, 0], omega)
        measured = metrics[f"wall_pressure_amplitude_z{z:.2f}"]["value"]
        out[f"wall_pressure_amplitude_z{z:.2f}_vs_linear_window"] = metric(
            measured, RHO_G * float(lin[0]), "Pa", "period-T amplitude on the wall against "
            "linear theory of the same flume and window there")
    return out


def rest_window(flume_length: float, d: float, g: float = 9.81) -> tuple[float, float]:
    """The control: times at which the water at the wall is still at rest, before the fastest
    linear signal from the paddle, sqrt(g d), can reach it (after the first 0.3 s of start-up)."""
    return 0.3, 0.9 * flume_length / math.sqrt(g * d)


def _two_harmonics(t, y, omega):
    """Mean, period-T and period-T/2 amplitudes, and the fit's highest and lowest values over a
    period, per column of y: the two harmonics fitted together, since a window of no whole
    number of periods would otherwise fold part of the T/2 one into the period-T amplitude."""
    mean, amp, phase = st.harmonics_fit(t, y, omega, 2)
    s = np.linspace(0.0, 2 * math.pi / omega, 257)[:, None, None]
    fit = mean[None, :] + np.sum(amp[None] * np.cos(np.arange(1, 3) * omega * s - phase[None]),
                                 axis=-1)
    return mean, amp[:, 0], amp[:, 1], fit.max(axis=0), fit.min(axis=0)


def second_order_loads(gauges: xr.Dataset, t, win, omega: float, d: float, standing: float,
                       rho_g: float, rest) -> dict:
    """The wall's surface, pressures, force and moment against the second-order standing wave
    (analysis.standing_wall) of the fitted standing amplitude: the mean beyond the same gauge's
    reading at rest (`rest`, the control), the period-T/2 amplitude, and the highest (crest)
    and lowest (trough) values of the two-harmonic fit beyond the still water's."""
    period = 2 * math.pi / omega
    rho = rho_g / 9.81
    ts = sw.one_period(period)
    f_th, m_th = sw.wall_load(ts, standing, period, d, rho=rho)
    series = {"runup": (gauges["runup_wall"].values, sw.wall_surface(ts, standing, period, d),
                        "m", 1.0),
              "force": (gauges["f_wall_fx"].values, f_th, "N/m", 1.0),
              # counter-clockwise positive: the water pushing the right-hand wall gives m < 0
              "moment": (gauges["f_wall_m"].values, m_th, "N m/m", -1.0)}
    names = sorted(v for v in gauges.data_vars if v.startswith("pw_"))
    for v in names:
        z = float(gauges[v].attrs["gauge_z"])
        if z < d - 1.2 * standing:  # wet through the trough: the expansion holds there
            series[f"pressure_z{z:.2f}"] = (
                gauges[v].values, sw.wall_pressure([z], ts, standing, period, d, rho=rho)[:, 0],
                "Pa", 1.0)
    at_rest = (t >= rest[0]) & (t <= rest[1])
    out = {}
    for label, (measured, theory_series, unit, sign) in series.items():
        y = sign * np.asarray(measured, float)
        base = float(np.nanmean(y[at_rest]))
        mean, a1, a2, top, bottom = (float(v[0]) for v in _two_harmonics(t[win], y[win], omega))
        th_mean, _, th_a2 = sw.harmonics(theory_series)
        out[f"wall_{label}_mean_2nd"] = metric(
            mean - base, th_mean, unit, "the window's mean beyond the same gauge at rest "
            f"({rest[0]:.1f}-{rest[1]:.1f} s); second-order theory")
        out[f"wall_{label}_amplitude_2T_2nd"] = metric(
            a2, th_a2, unit, "amplitude of the period-T/2 harmonic; second-order theory")
        out[f"wall_{label}_crest_2nd"] = metric(
            top - base, float(theory_series.max()), unit, "highest value of the fit (mean, "
            "T and T/2 harmonics) beyond the gauge at rest; second-order theory")
        out[f"wall_{label}_trough_2nd"] = metric(
            bottom - base, float(theory_series.min()), unit, "lowest value, likewise")
    return out


RHO_G = 1000.0 * 9.81  # the case's water


def analyse(gauges: xr.Dataset, f: dict) -> dict:
    """Every number of the validation, from the gauge series of one run."""
    period, d, height, length = f["period"], f["depth"], f["height"], f["L"]
    omega, k = 2 * math.pi / period, 2 * math.pi / length
    t_lo, t_hi = st.clean_window(f["flume_length"], length, period, d, f["ramp"])
    t = gauges["time"].values
    t_hi = min(t_hi, float(t[-1]))
    clean = t_hi - t_lo >= period
    if not clean:  # a run too short for the clean window: measure its last two periods, flagged
        t_lo, t_hi = max(0.0, float(t[-1]) - 2 * period), float(t[-1])
    win = (t >= t_lo) & (t <= t_hi)
    names = sorted(v for v in gauges.data_vars if v.startswith("eta_p"))
    X = np.array([f["wall_x"] - gauges[v].attrs["gauge_x"] for v in names])
    eta = np.column_stack([gauges[v].values for v in names])
    mean, amp, phase = st.harmonic_fit(t[win], eta[win], omega)

    # nodes and antinodes of the envelope, against linear theory's L/4, 3L/4 and L/2, L
    node1, node2, formed = envelope_nodes(X, amp, length)
    anti1 = st.nearest(st.local_extrema(X, amp, "max"), 0.5 * length)

    # profiles at a crest at the wall and half a period later, about each gauge's mean level
    crests = st.phase_times(phase[0], omega, t_lo, t_hi - 0.5 * period)
    profiles = {}
    if crests.size:
        for label, when in (("crest", crests[0]), ("trough", crests[0] + 0.5 * period)):
            i = int(np.argmin(np.abs(t - when)))
            sign = 1.0 if label == "crest" else -1.0
            measured = eta[i] - mean
            exact = theory.standing_wave_eta(X, 0.0, height, period, d) * sign
            first = X <= length
            profiles[label] = {"time": float(t[i]), "X": X, "measured": measured,
                               "theory": exact,
                               "rms_over_2H": st.relative_rms(measured[first], exact[first],
                                                              2 * height)}

    # maximum horizontal velocity at the first node, over depth
    unames = sorted(v for v in gauges.data_vars if v.startswith("u_node_") and v.endswith("_u"))
    z = np.array([gauges[v].attrs["gauge_z"] for v in unames])
    umax = np.array([np.nanmax(np.abs(gauges[v].values[win])) for v in unames])
    _, uamp, _ = st.harmonic_fit(t[win], np.column_stack([gauges[v].values for v in unames])[win],
                                 omega)
    z_target = d - Z_BELOW_SWL
    j = int(np.argmin(np.abs(z - z_target)))
    u_linear = theory.standing_wave_u_amplitude(0.25 * length, z, height, period, d)
    wall_amp = float(amp[0])
    # the standing amplitude at the wall from the row: the gauges nearest the wall read low
    # (their fluid-only kernel sum is cut by the wall's layers, within the support 2 h: 3.4 dx
    # at h 1.7 dx, 4 dx at the preset's 2.0, so the row starts at its edge), so the
    # period-T harmonics of the gauges from 4 dx to one L out are split into the incident and
    # the reflected wave (Mansard & Funke, no decay over that L), carried to the wall
    dx = float(gauges.attrs.get("spacing", X[1] - X[0]))
    row = (X >= 4.0 * dx) & (X <= length)
    a_inc, a_ref, fit_residual = split_row(t, eta[:, row], -X[row], omega, k, t_lo, t_hi)
    standing_wall = abs(a_inc + a_ref)
    # the wall's own standing wave: the same split over the first antinode's lobe alone, where
    # the row is one standing wave (the envelope's antinodes grow towards the paddle, so the
    # whole row's split is an average over the flume)
    near = (X >= 4.0 * dx) & (X <= NEAR_REACH * length)
    n_inc, n_ref, near_residual = split_row(t, eta[:, near], -X[near], omega, k, t_lo, t_hi)
    standing_near = abs(n_inc + n_ref)
    # the same split of linear theory's surface at the same gauges in the same window: the
    # window is not steady (the ramp's overshoot behind its front, the paddle's re-reflection
    # arriving), so even exact linear theory does not give H there
    flume = {"kind": f["kind"], "height": height, "period": period, "depth": d,
             "ramp": f["ramp"], "wall_x": f["flume_length"], "hinge_z": f["hinge_z"],
             "dt": SAMPLE_EVERY}
    t_lin, eta_lin = flume_surface(f["flume_length"] - X, t_hi, **flume)
    l_inc, l_ref, _ = split_row(t_lin, eta_lin[:, row], -X[row], omega, k, t_lo, t_hi)
    standing_wall_linear = abs(l_inc + l_ref)
    # linear theory's own nodes in this window: the ramp's transient shapes its envelope too
    in_lin = (t_lin >= t_lo) & (t_lin <= t_hi)
    _, amp_lin, _ = st.harmonic_fit(t_lin[in_lin], eta_lin[in_lin], omega)
    formed_linear = envelope_nodes(X, amp_lin, length)[2]
    t_u, u_lin = flume_velocity([f["flume_length"] - 0.25 * length], float(z[j]), t_hi, **flume)
    win_u = (t_u >= t_lo) & (t_u <= t_hi)
    u_lin_max = float(np.max(np.abs(u_lin[win_u, 0])))
    u_lin_first = float(st.harmonic_fit(t_u[win_u], u_lin[win_u], omega)[1][0])
    m = {
        "U_node_max": metric(float(umax[j]), U_EXPERIMENT, "m/s",
                             f"max abs(u) at x = L/4 from the wall, z = {z[j]:.2f} m "
                             f"({d - z[j]:.2f} m below still water)"),
        "U_node_first_harmonic": metric(float(uamp[j]), U_EXPERIMENT, "m/s",
                                        "amplitude of the period-T harmonic of u there"),
        "U_linear_theory_same_point": metric(float(u_linear[j]), U_EXPERIMENT, "m/s"),
        "U_node_max_vs_linear_window": metric(
            float(umax[j]), u_lin_max, "m/s", "against linear theory of the same flume and "
            "window at that point (analysis.flume_transient)"),
        "U_node_first_harmonic_vs_linear_window": metric(
            float(uamp[j]), u_lin_first, "m/s", "the same, period-T harmonics"),
        # second order: the forcing of a standing wave by itself goes as cos^2 kx, sin^2 kx,
        # i.e. as 1 and cos 2kx, so phi_2 = A(z) cos 2kx sin 2wt (+ a function of t alone) and
        # u_2 = -2k A(z) sin 2kx sin 2wt, which vanishes at the node (2kx = pi)
        "U_second_order_theory_same_point": metric(
            float(u_linear[j]), U_EXPERIMENT, "m/s", "second-order standing-wave theory: its "
            "u_2 goes as sin 2kx, zero at the node x = L/4, so it is linear theory's value"),
        "surface_rms_crest": metric(profiles.get("crest", {}).get("rms_over_2H", math.nan),
                                    None, "of 2H", "RMS(eta - eq. 19) over 0 <= X <= L / 2H"),
        "surface_rms_trough": metric(profiles.get("trough", {}).get("rms_over_2H", math.nan),
                                     None, "of 2H", "half a period after the crest"),
        "node1_position": metric(node1, 0.25 * length, "m", "from the wall; reference L/4"),
        "node2_position": metric(node2, 0.75 * length, "m", "from the wall; reference 3L/4"),
        "antinode1_position": metric(anti1, 0.5 * length, "m", "from the wall; reference L/2"),
        "wavelength_formed": metric(formed, length, "m",
                                    f"2 x node spacing; linear dispersion {length:.3f} m, "
                                    f"the paper {L_PAPER} m"),
        "wavelength_formed_vs_linear_window": metric(
            formed, formed_linear, "m", "2 x node spacing against the same of linear theory's "
            "envelope in this flume and window (analysis.flume_transient): the transient's "
            "envelope grows towards the paddle and moves the nodes"),
        "wall_amplitude": metric(wall_amp, height, "m",
                                 "standing amplitude at the wall; eq. (19) gives H"),
        "standing_amplitude_wall_fit": metric(
            standing_wall, height, "m", "|A_I + A_R| at the wall, the row from 4 dx to L "
            f"split into incident and reflected waves (residual {fit_residual:.1%}); "
            "eq. (19) gives H"),
        "standing_amplitude_near_wall_fit": metric(
            standing_near, height, "m", f"|A_I + A_R| at the wall, the row from 4 dx to "
            f"{NEAR_REACH:g} L split likewise (residual {near_residual:.1%})"),
        "wall_gauge_amplitude_vs_near_fit": metric(
            wall_amp, standing_near * abs(math.cos(k * X[0])), "m",
            f"the surface gauge {X[0] / dx:.1f} dx from the wall against the near fit's "
            "standing wave there"),
        "incident_height_at_wall": metric(2 * abs(a_inc), height, "m",
                                          "the incident wave of that split, at the wall"),
        "wall_reflection": metric(abs(a_ref) / abs(a_inc), 1.0, "",
                                  "reflected over incident amplitude of that split"),
        "standing_amplitude_wall_fit_linear_window": metric(
            standing_wall_linear, height, "m", "the same split of linear theory's surface in "
            "this flume and window (analysis.flume_transient: the ramp, dispersion, the wall "
            f"and the paddle's re-reflection); its incident {2 * abs(l_inc) / height:.3f} H, "
            f"reflection {abs(l_ref) / abs(l_inc):.3f}"),
        "standing_amplitude_wall_fit_vs_linear_window": metric(
            standing_wall, standing_wall_linear, "m", "csph's split against linear theory's "
            "in the same window: what the solver loses"),
        "mean_level_offset": metric(float(np.nanmean(mean)), None, "m",
                                    "mean surface in the window minus the still level"),
    }
    m.update(wall_loads(gauges, t, win, omega, k, d, standing_wall, standing_near, RHO_G,
                        rest_window(f["flume_length"], d),
                        2 * math.pi / formed if formed > 0 else math.nan))
    m.update(wall_pressures_linear_window(gauges, m, omega, flume, f["flume_length"], t_lo,
                                          t_hi))
    return {"metrics": m, "window": [t_lo, t_hi], "window_clean": clean,
            "profiles": profiles, "envelope": {"X": X, "amplitude": amp},
            "node_velocity": {"z": z, "max": umax, "first_harmonic": uamp, "linear": u_linear},
            "k": k, "L": length}


def table2_rows(metrics: dict, label: str) -> list[list]:
    u, lin = metrics["U_node_max"]["value"], metrics["U_linear_theory_same_point"]["value"]
    return [["experiment, Zhang et al. 2001", U_EXPERIMENT, "-"],
            ["RANS-VOF, Yeganeh-Bakhtiary et al. 2010", U_RANS_VOF,
             f"{100 * (U_RANS_VOF - U_EXPERIMENT) / U_EXPERIMENT:+.2f} %"],
            ["CSPH, the paper", U_PAPER, f"{100 * (U_PAPER - U_EXPERIMENT) / U_EXPERIMENT:+.2f} %"],
            ["linear standing-wave theory, same point", lin,
             f"{100 * (lin - U_EXPERIMENT) / U_EXPERIMENT:+.2f} %"],
            ["second-order standing-wave theory, same point (u_2 is zero at a node)", lin,
             f"{100 * (lin - U_EXPERIMENT) / U_EXPERIMENT:+.2f} %"],
            [label, u, f"{100 * (u - U_EXPERIMENT) / U_EXPERIMENT:+.2f} %"]]


def figures(result: dict, gauges: xr.Dataset, f: dict, out: Path) -> list[str]:
    files = []
    H = f["height"]
    fig, axes = figure(2, 1, figsize=(8, 6), sharex=True)
    for ax, label in zip(axes, ("crest", "trough"), strict=True):
        p = result["profiles"].get(label)
        if p is None:
            continue
        ax.plot(p["X"], p["measured"], "o-", ms=3, label="csph")
        ax.plot(p["X"], p["theory"], "k--", label="eq. (19), linear theory")
        ax.set_ylabel("eta (m)")
        ax.set_title(f"{label} at the wall, t = {p['time']:.2f} s "
                     f"(RMS {100 * p['rms_over_2H']:.1f} % of 2H)")
        ax.axvline(f["L"], color="0.7", lw=0.8)
        ax.legend(loc="upper right")
    axes[-1].set_xlabel("distance from the wall X (m)")
    save(fig, out / "surface_profiles.png")
    files.append("surface_profiles.png")

    env = result["envelope"]
    fig, ax = figure(figsize=(8, 3.5))
    ax.plot(env["X"], env["amplitude"], "o-", ms=3, label="csph: period-T amplitude")
    ax.plot(env["X"], H * np.abs(np.cos(result["k"] * env["X"])), "k--", label="H |cos kX|")
    ax.set_xlabel("distance from the wall X (m)")
    ax.set_ylabel("amplitude (m)")
    ax.legend()
    save(fig, out / "envelope.png")
    files.append("envelope.png")

    nv = result["node_velocity"]
    fig, ax = figure(figsize=(5, 5))
    ax.plot(nv["max"], nv["z"], "o-", label="csph: max |u| in the window")
    ax.plot(nv["first_harmonic"], nv["z"], "s:", ms=4, label="csph: period-T amplitude")
    ax.plot(nv["linear"], nv["z"], "k--", label="linear theory")
    d = f["depth"]
    ax.plot([U_EXPERIMENT] * 2, [d - 0.40, 0.40], "r*", ms=12,
            label="experiment 0.37 m/s at '40 cm' (both readings)")
    ax.axhline(d, color="b", lw=0.8)
    ax.set_xlabel("max horizontal velocity at the first node (m/s)")
    ax.set_ylabel("z above the bed (m)")
    ax.legend(fontsize=8)
    save(fig, out / "node_velocity.png")
    files.append("node_velocity.png")

    t = gauges["time"].values
    fig, axes = figure(2, 1, figsize=(9, 5), sharex=True)
    axes[0].plot(t, gauges["eta_p000"].values)
    axes[0].set_ylabel("eta at the wall (m)")
    j = int(np.argmin(np.abs(nv["z"] - (d - Z_BELOW_SWL))))
    axes[1].plot(t, gauges[f"u_node_{j:02d}_u"].values)
    axes[1].set_ylabel(f"u at the node, z = {nv['z'][j]:.2f} m")
    axes[1].set_xlabel("t (s)")
    for ax in axes:
        ax.axvspan(*result["window"], color="0.9")
    save(fig, out / "gauges.png")
    files.append("gauges.png")
    return files


def run_one(spacing: float | None, out: Path, end: float | None = None, progress: bool = False,
            echo=print, sph: dict | None = None) -> dict:
    """Run, measure and report the validation at one spacing; returns validation.json's data."""
    out.mkdir(parents=True, exist_ok=True)
    case, f = validation_case(spacing, out, end, sph=sph)
    run = run_case(case, progress=progress)
    s = run.summary
    if s["status"] != "ok":
        raise RuntimeError(f"the validation run stopped: {s['status']} ({s.get('diagnosis')})")
    return measure(run.out_dir, s, case.fluid.spacing, case.sph.record(), f, out, echo)


def measure_run(run_dir: Path, out: Path, echo=print) -> dict:
    """`--from`: measure a run of this validation already on disk (its folder holds case.yaml,
    gauges.nc and summary.json), finished or stopped (status interrupted) once its gauges
    cover the clean window; the numbers are those `run_one` gives from the same gauges."""
    stored = case_data(run_dir / "case.yaml")
    case = case_from_dict(stored, source=str(run_dir / "case.yaml"))
    s = read_summary(run_dir)
    f = flume_facts(stored)
    t_lo, t_hi = st.clean_window(f["flume_length"], f["L"], f["period"], f["depth"], f["ramp"])
    if s["status"] not in ("ok", "interrupted") or s["t_end"] < t_hi:
        raise ValueError(f"{run_dir}: status {s['status']} at t = {s['t_end']:.2f} s; allowed: "
                         f"finished, or stopped after the clean window's end ({t_hi:.2f} s)")
    out.mkdir(parents=True, exist_ok=True)
    return measure(run_dir, s, case.fluid.spacing, case.sph.record(), f, out, echo)


def measure(run_dir: Path, s: dict, dx: float, sph_record: dict, f: dict, out: Path,
            echo=print) -> dict:
    """validation.json, report.md and the figures of one run's gauges."""
    with xr.open_dataset(run_dir / "gauges.nc") as ds:
        gauges = ds.load()
    result = analyse(gauges, f)
    files = figures(result, gauges, f, out)
    label = f"csph, dx {dx:g} m ({s['wall_time_s']:.0f} s wall, {s['threads']} threads)"
    rows = table2_rows(result["metrics"], label)
    data = {"case": "zhang2001", "spacing": dx, **sph_record,
            "run": {k: s[k] for k in (
        "n_fluid", "n_boundary", "steps", "t_end", "wall_time_s", "particle_steps_per_s",
        "threads")}, "status": s["status"], "window_s": result["window"],
        "window_clean": result["window_clean"], "metrics": result["metrics"],
        "figures": files}
    write_json(out / "validation.json", data)
    write_text(out / "report.md", report_text(data, rows, result, f))
    echo(text_table(["method", "U (m/s)", "error vs experiment"], rows))
    return data


def report_text(data: dict, rows: list[list], result: dict, f: dict) -> str:
    m = data["metrics"]
    r = data["run"]
    lo, hi = data["window_s"]
    lines = [
        "# Validation: Zhang, Cornett & Li (2001), test 1", "",
        f"T {f['period']} s, H {f['height']} m, d {f['depth']} m, flume {f['flume_length']} m, "
        f"scheme {data['scheme_label']}, "
        f"dx {data['spacing']} m: {r['n_fluid']} fluid + {r['n_boundary']} boundary particles, "
        f"{r['steps']} steps to t = {r['t_end']:.2f} s in {r['wall_time_s']:.0f} s wall "
        f"({r['particle_steps_per_s']:.3g} particle-steps/s, {r['threads']} threads)"
        + (", stopped there, after the window's end (measured with `--from`)."
           if data.get("status") == "interrupted" else "."), "",
        "## Time window",
        f"Measured over {lo:.2f} s to {hi:.2f} s. The full-height waves leave the paddle when the "
        f"{f['ramp']} s ramp ends and travel at the linear group velocity c_g = "
        f"{theory.group_velocity(f['period'], f['depth']):.3f} m/s; the standing wave stands "
        "within one wave length L of the wall once their reflection has come back that far "
        "(ramp + (W + L)/c_g), and the paddle's re-reflection of the reflected train (its ramp "
        "midpoint, leaving at ramp/2) spoils it from (ramp/2 + (3W - L)/c_g), W the "
        "paddle-to-wall distance."
        + ("" if data["window_clean"] else " **This run ended before a clean window of one "
           "period: its last two periods were measured instead, and the numbers below are not "
           "a validation.**"), "",
        "## Table 2: maximum horizontal orbital velocity at the first node", "",
        markdown_table(["method", "U (m/s)", "error vs experiment"], rows), "",
        "\"40 cm depth\" is read as 0.40 m below still water (z = "
        f"{f['depth'] - Z_BELOW_SWL:.2f} m); `node_velocity.png` shows the maximum over the whole "
        "depth, so the reader can see where 0.37 m/s sits. Linear theory gives 0.37 m/s only "
        "about 0.10 m below still water.", "",
        "## Surface, nodes and wave length", "",
        markdown_table(["metric", "csph", "reference", "error %", "note"],
                       [[k, v["value"], v["reference"], v["error_percent"], v["note"]]
                        for k, v in m.items()]), "",
        "![surface profiles](surface_profiles.png)", "", "![envelope](envelope.png)", "",
        "![velocity at the node](node_velocity.png)", "", "![gauges](gauges.png)", ""]
    return "\n".join(lines)

"""Case + scene -> Model: resolve the paper's constants (c_s, B, D, stroke) for one run."""

import math

import numpy as np

from ..analysis.theory import stroke_for_height, wavemaker_height_to_stroke, wavenumber
from ..case import Case
from ..ingredients import INGREDIENTS
from ..model.eos import tait_b
from ..model.model import Absorber, Model, Paddle, Physics
from ..scene import Scene, SceneError
from .bed_layer import BedLayerSpec


def physics_of(case: Case, scene: Scene) -> Physics:
    """c_s = factor sqrt(g (d + H)) (paper, eq. 9), B, h, and every ingredient's value."""
    sph, g = case.sph, case.gravity
    d, wave_h = scene.still_level, scene.wave_height
    c_ref = sph.sound_speed_factor * math.sqrt(g * (d + wave_h))
    values = sph.model_dump(mode="python")
    return Physics(
        spacing=scene.spacing, h=sph.h_factor * scene.spacing, rho_ref=case.fluid.density,
        gravity=g, depth=d, wave_height=wave_h, c_ref=c_ref,
        b_tait=tait_b(case.fluid.density, c_ref, sph.gamma), paper_loop=sph.is_paper,
        **{ing.name: values[ing.name] for ing in INGREDIENTS})


def paddle_of(case: Case, scene: Scene) -> Paddle | None:
    """The wavemaker motion; the stroke from linear wavemaker theory when a height is given."""
    wm = case.geometry.wavemaker
    if wm is None:
        return None
    hinge = wm.hinge_z if wm.type == "flap" else 0.0
    stroke = wm.stroke
    if stroke is None:
        stroke = stroke_for_height(wm.type, wm.height, wm.period, scene.still_level, hinge,
                                   case.gravity)
    arm = scene.still_level - hinge
    if wm.type == "flap" and 0.5 * stroke >= arm:
        raise SceneError(f"geometry.wavemaker: a flap stroke of {stroke:.3g} m would turn the "
                         f"flap past horizontal ({arm:.3g} m from hinge to still water); "
                         "allowed: stroke < 2 x that (a smaller height, or a piston)")
    absorber = None
    if wm.absorption == "active":
        d, g = scene.still_level, case.gravity
        amp = 0.5 * stroke
        # the correction may double the excursion, but a flap stays short of 0.9 x horizontal
        limit = amp if wm.type == "piston" else min(amp, 0.9 * arm - amp)
        absorber = Absorber(
            gain=(2.0 * math.pi / wm.period)
            / wavemaker_height_to_stroke(wm.type, wm.period, d, hinge, g),
            wavenumber=wavenumber(wm.period, d, g), still_level=d,
            scan_from=0.5 * (hinge + d), limit=max(limit, 0.0), quality=wm.absorption_q)
    return Paddle(kind=wm.type, x=wm.x, hinge_z=hinge, arm=arm, stroke=stroke,
                  omega=2.0 * math.pi / wm.period, ramp=wm.ramp,
                  direction=-1 if wm.facing == "-x" else 1, absorbing=absorber)


def forcing_of(case: Case) -> tuple[float, float] | None:
    """(amplitude, omega) of the case's oscillating body force, or None."""
    f = case.forcing
    return None if f is None else (f.amplitude, 2.0 * math.pi / f.period)


def build_model(case: Case, scene: Scene) -> Model:
    """The Model of a case at t = 0."""
    normals = wall_distance = None
    if scene.fixed_normals is not None:
        normals = np.concatenate([scene.fixed_normals, scene.paddle_normals])
        wall_distance = np.concatenate([scene.fixed_wall_distance, scene.paddle_wall_distance])
    model = Model(scene.fluid_x, scene.fluid_z, scene.fluid_surface, scene.fixed, scene.paddle,
                  scene.box, physics_of(case, scene), paddle_of(case, scene), normals,
                  wall_distance, scene.period, forcing_of(case),
                  None if scene.fluid_u is None else (scene.fluid_u, scene.fluid_w),
                  scene.pitch)
    zone = case.geometry.damping_zone
    if zone is not None:
        model.set_damping_zone(zone.x[0], zone.x[1], zone.rate)
    return model


def bed_layer_of(case: Case, scene: Scene) -> BedLayerSpec | None:
    """The stations and the wave of `sph.bed_layer`: along the period of a periodic flume,
    else across the scene; the wave's frequency is the paddle's or the initial wave's."""
    bl = case.sph.bed_layer
    if bl is None:
        return None
    if scene.period is not None:
        x0, length = scene.period
        x1, period_length = x0 + length, length
    else:
        x0, x1, _, _ = scene.box
        period_length = None
    bed_z = min(scene.bed_level(float(x)) for x in np.linspace(x0, x1, 201))
    if scene.initial_wave is not None:
        omega, k = scene.initial_wave.omega, scene.initial_wave.wavenumber
    else:
        period = case.geometry.wavemaker.period
        omega = 2.0 * math.pi / period
        k = wavenumber(period, scene.still_level - bed_z, case.gravity)
    return BedLayerSpec(omega=omega, wavenumber=k, x0=x0, x1=x1, bed_z=bed_z,
                        bed_level=scene.bed_level, spacing=scene.spacing,
                        thickness=bl.thickness * scene.spacing, relaxation=bl.relaxation,
                        window=bl.window, period_length=period_length, faces=bl.faces,
                        face_top=scene.still_level - scene.wave_height)

"""Pydantic v2 models of a case file (lengths in metres, times in seconds, z up, bed at z = 0).

Every model forbids unknown keys. Numbers and strings are strict: a YAML string "0.02" or a bool
is never taken as a number (an int is fine where a float is expected). Cross-field checks raise
``PydanticCustomError("case", ...)`` whose context may hold ``key`` (the offending sub-key),
``got`` (the value to show) and ``allowed``; the loader turns them into one-line messages.
Geometric checks (fluid inside the walls, ...) belong to another layer, not here.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    create_model,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from .. import ingredients
from .presets import ABSORBER_Q, DEFAULT_SCHEME, PRESETS, overlay

# Strict scalar types; ints are still accepted for floats by pydantic's strict float.
Num = Annotated[float, Strict()]
Pos = Annotated[float, Strict(), Field(gt=0)]
NonNeg = Annotated[float, Strict(), Field(ge=0)]
Int = Annotated[int, Strict()]
Str = Annotated[str, Strict()]
# YAML gives pairs and points as lists, so they are lists with a fixed length (not tuples).
Pair = Annotated[list[Num], Field(min_length=2, max_length=2)]
# a wall's vertex in metres: any flume lies within 10 km of its origin, and coordinates far
# beyond would overflow the geometry's cross products before any check could say so
Coord = Annotated[float, Strict(), Field(ge=-1e4, le=1e4)]
Point = Annotated[list[Coord], Field(min_length=2, max_length=2)]
Polyline = Annotated[list[Point], Field(min_length=2)]

_NAME_RE = re.compile(r"[A-Za-z0-9._-]+")
_GAUGE_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
SLOPE_ALLOWED = (
    "'vertical', 'a:b' (horizontal:vertical, a and b > 0) "
    "or a face angle in degrees, 0 < angle <= 90"
)


def _fail(msg: str, **ctx: object) -> PydanticCustomError:
    """A schema error; ctx keys: key (sub-key appended to the location), got, allowed."""
    return PydanticCustomError("case", msg, ctx)


def _preset_paddle(preset_value: str, boundary: object) -> str:
    """The preset's paddle boundary beside these walls: its mDBC paddle goes with its dynamic
    walls; beside other walls the paddle takes the walls' model."""
    return preset_value if boundary == "dynamic" else "same"


class _Model(BaseModel):
    # Lax at model level so tuples / model instances from code still work; scalars are strict.
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Block(_Model):
    x: Pair
    z: Pair

    @model_validator(mode="after")
    def _ordered(self) -> Block:
        for key in ("x", "z"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                raise _fail("must be [lo, hi] with lo < hi", key=key, got=[lo, hi])
        return self


class Settle(_Model):
    time: Annotated[float, Strict(), Field(gt=0, le=600)]  # s of relaxation before t = 0
    rate: Annotated[float, Strict(), Field(gt=0, le=1000)] = 10.0  # 1/s: u, w *= exp(-rate dt)


class Fluid(_Model):
    spacing: Pos
    depth: Pos | None = None
    blocks: list[Block] = []
    density: Pos = 1000.0
    # each particle moved off its lattice node by up to this fraction of dx in x and z (a fixed
    # seed, so runs repeat): a diagnostic against effects of the square start lattice
    jitter: Annotated[float, Strict(), Field(ge=0, le=0.25)] = 0.0
    # a relaxed start: the scene at rest, its fluid's velocities damped, before t = 0
    settle: Settle | None = None

    @model_validator(mode="after")
    def _has_water(self) -> Fluid:
        if self.depth is None and not self.blocks:
            raise _fail("needs depth or blocks (or both)", allowed="depth: <level>, blocks: [...]")
        return self


class Wavemaker(_Model):
    type: Literal["flap", "piston"]
    x: Num
    hinge_z: NonNeg = 0.0
    top_z: Num
    # a flume's waves last seconds; beyond an hour the dispersion relation underflows (k -> 0)
    period: Annotated[float, Strict(), Field(gt=0, le=3600)]
    height: Pos | None = None
    stroke: Pos | None = None
    ramp: NonNeg | None = None  # None -> 2 * period, filled in below so resolved cases show it
    # the side the fluid is on; None -> inferred from the walls (Geometry fills it in)
    facing: Literal["+x", "-x"] | None = None
    # active absorption of the waves coming back (model/absorption.py); YAML reads off as false
    absorption: Literal["none", "active"] = "none"
    # the quality Q of the absorber's band-pass about omega: unit gain and zero phase at omega
    # whatever Q; a lower Q absorbs a wider band (a flume's long-wave modes too) and lets the
    # paddle wander more; None -> the scheme's (presets.ABSORBER_Q), filled in by Case
    absorption_q: Annotated[float, Strict(), Field(ge=0.1, le=20)] | None = None

    @field_validator("absorption", mode="before")
    @classmethod
    def _absorption_off(cls, v: object) -> object:
        return "none" if v is False or v is None else v

    @model_validator(mode="after")
    def _check(self) -> Wavemaker:
        if self.type == "piston" and self.hinge_z != 0:
            raise _fail("only used by flap wavemakers", key="hinge_z", got=self.hinge_z,
                        allowed="0 or left out for a piston")
        if not self.top_z > self.hinge_z:
            raise _fail("must be > hinge_z", key="top_z", got=self.top_z,
                        allowed=f"> {self.hinge_z:g}")
        if (self.height is None) == (self.stroke is None):
            raise _fail("exactly one of height or stroke must be given",
                        got={"height": self.height, "stroke": self.stroke})
        if self.ramp is None:
            self.ramp = 2.0 * self.period
        return self


def _ratio(text: str) -> tuple[float, float] | None:
    """Parse 'a:b' (horizontal:vertical) with finite a, b > 0; None if it is not that."""
    parts = text.split(":")
    if len(parts) != 2:
        return None
    try:
        a, b = float(parts[0]), float(parts[1])
    except ValueError:
        return None
    if not (math.isfinite(a) and math.isfinite(b) and a > 0 and b > 0):
        return None
    return a, b


class Breakwater(_Model):
    toe_x: Num
    slope: str | float = "vertical"  # kept as the user wrote it, so it dumps back the same
    crest_z: Pos

    @field_validator("slope", mode="plain")
    @classmethod
    def _check_slope(cls, v: object) -> str | float:
        # Plain validator: one clear error instead of pydantic's per-union-member errors.
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            if math.isfinite(v) and 0 < v <= 90:
                return float(v)
        elif isinstance(v, str):
            s = v.strip()
            if s == "vertical" or _ratio(s) is not None:
                return s
        raise _fail("not a valid slope", got=v, allowed=SLOPE_ALLOWED)

    @property
    def face_angle_deg(self) -> float:
        """Angle of the seaward face from the horizontal, degrees (90 = vertical)."""
        if isinstance(self.slope, str):
            if self.slope == "vertical":
                return 90.0
            a, b = _ratio(self.slope)  # validated above
            return math.degrees(math.atan2(b, a))
        return float(self.slope)


class DampingZone(_Model):
    """Velocities relaxed towards zero between x[0] (nothing) and x[1] (the full rate, 1/s)."""
    x: Annotated[list[Num], Field(min_length=2, max_length=2)]
    rate: Pos = 10.0

    @model_validator(mode="after")
    def _length(self) -> DampingZone:
        if self.x[0] == self.x[1]:
            raise _fail("the zone has no length", key="x", got=self.x,
                        allowed="[start, end] with start != end (start > end: a left-hand zone)")
        return self


class Geometry(_Model):
    walls: Annotated[list[Polyline], Field(min_length=1)]
    wavemaker: Wavemaker | None = None
    breakwater: Breakwater | None = None
    damping_zone: DampingZone | None = None
    # x: what leaves the walls' right-hand end comes in at their left-hand end (the walls are
    # then one bed line across the period)
    periodic: Literal["x"] | None = None

    @model_validator(mode="after")
    def _periodic(self) -> Geometry:
        if self.periodic is None:
            return self
        for key in ("wavemaker", "breakwater"):
            if getattr(self, key) is not None:
                raise _fail("a periodic flume has no ends for it to stand at", key=key,
                            allowed="none with periodic: x")
        line = self.walls[0]
        xs = [p[0] for p in line]
        rising = all(b > a for a, b in zip(xs, xs[1:], strict=False))
        if len(self.walls) != 1 or not rising or abs(line[0][1] - line[-1][1]) > 1e-9:
            raise _fail("with periodic: x the walls are one bed line, left to right, at the "
                        "same height at both ends (a wall across the seam is not periodic)",
                        key="walls", got=self.walls,
                        allowed="[[[x0, z], ..., [x1, z]]] with x rising")
        return self

    @model_validator(mode="after")
    def _facing(self) -> Geometry:
        wm = self.wavemaker
        if wm is None:
            return self
        if wm.facing is None:  # a paddle in the left half of the walls faces +x
            xs = [p[0] for line in self.walls for p in line]
            left = wm.x <= 0.5 * (min(xs) + max(xs))
            wm.facing = "+x" if left or self.breakwater is not None else "-x"
        if wm.facing == "-x" and self.breakwater is not None:
            raise _fail("a breakwater needs a paddle facing +x (its solid runs to the right-hand "
                        "end)", key="wavemaker.facing", got=wm.facing, allowed="+x")
        return self


class LennardJones(_Model):
    n1: Int = 12
    n2: Annotated[int, Strict(), Field(gt=0)] = 4
    D: Pos | None = None

    @model_validator(mode="after")
    def _order(self) -> LennardJones:
        if not self.n1 > self.n2:
            raise _fail("must be > n2", key="n1", got=self.n1, allowed=f"> {self.n2}")
        return self


class DensityDiffusion(_Model):
    type: Literal["molteni", "antuono", "fourtakas"]
    delta: Annotated[float, Strict(), Field(gt=0, le=1)] = 0.1


class Shifting(_Model):
    type: Literal["lind"] = "lind"  # Fickian shifting, Lind et al. (2012)
    # A of dr = -A h |u| dt grad C
    coefficient: Annotated[float, Strict(), Field(gt=0, le=10)] = 2.0
    surface_threshold: Annotated[float, Strict(), Field(gt=0, le=2)] = 1.5  # div r below: surface


class BedLayer(_Model):
    """The bed's Stokes layer, thinner than any spacing, stood in for by the streaming it
    drives at its edge (Longuet-Higgins 1953), imposed on the near-bed band over a free-slip
    bed (run/bed_layer.py; docs/theory/bed-layer.md)."""
    type: Literal["longuet_higgins"] = "longuet_higgins"
    # the band's height above the bed, in spacings: the fluid rows whose mean is relaxed
    thickness: Annotated[float, Strict(), Field(gt=0, le=10)] = 2.0
    relaxation: Annotated[float, Strict(), Field(gt=0, le=100)] = 0.25  # periods
    window: Annotated[int, Strict(), Field(ge=1, le=20)] = 1  # periods of each demodulation
    # also along sloped faces (a breakwater's, a beach drawn as a wall line) below the wave's
    # troughs (the still level less the wave height), the velocity along the face
    faces: Annotated[bool, Strict()] = False


class _SPHRules(_Model):
    """The numerical scheme. `scheme` picks a preset (presets.py); every other key overrides
    one ingredient of it. The resolved case shows every value. The fields are made from the
    ingredient table (csph_cli/ingredients.py) below."""

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data: object) -> object:
        if not isinstance(data, dict):
            return data
        scheme = data.get("scheme", DEFAULT_SCHEME)
        if not isinstance(scheme, str) or scheme not in PRESETS:
            return data  # the Literal check says what is allowed (a list is not hashable)
        merged = {**overlay(PRESETS[scheme], data), "scheme": scheme}
        if "paddle_boundary" not in data:
            merged["paddle_boundary"] = _preset_paddle(merged["paddle_boundary"],
                                                       merged.get("boundary"))
        dd = merged.get("density_diffusion")
        # the scalar form of earlier versions: delta of Molteni & Colagrossi (2009), 0 = off
        if isinstance(dd, (int, float)) and not isinstance(dd, bool):
            if not 0 <= dd <= 1:
                raise _fail("must be {type: molteni | antuono | fourtakas, delta: ...}, or a "
                            "number 0 to 1 (Molteni's delta)", key="density_diffusion", got=dd)
            merged["density_diffusion"] = {"type": "molteni", "delta": float(dd)} if dd else None
        return merged

    @model_validator(mode="after")
    def _resolve(self) -> _SPHRules:
        lo, hi = self.density_range
        if not 0 < lo < 1 < hi:
            raise _fail("must be [lo, hi] with 0 < lo < 1 < hi (fractions of rho0)",
                        key="density_range", got=[lo, hi])
        if self.paddle_boundary == "mdbc" and self.boundary != "dynamic":
            raise _fail("mdbc is for a paddle beside dynamic walls (boundary: dynamic); with "
                        "boundary: mdbc the paddle has it already", key="paddle_boundary",
                        got=self.paddle_boundary, allowed="same, or mdbc with boundary: dynamic")
        if self.mdbc_velocity != "zero" and not (
                self.viscosity in ("laminar", "laminar_sps")
                and (self.boundary == "mdbc" or self.paddle_boundary == "mdbc")):
            raise _fail(f"{self.mdbc_velocity} is the velocity mDBC particles show the laminar "
                        "term", key="mdbc_velocity", got=self.mdbc_velocity,
                        allowed="zero, or no_slip or free_slip with viscosity: laminar (or "
                        "laminar_sps) and mDBC walls or paddle")
        if self.bed_layer is not None and not (self.boundary == "mdbc"
                                               and self.mdbc_velocity == "free_slip"):
            raise _fail("imposes the bed's streaming over a bed that makes none of its own",
                        key="bed_layer", allowed="boundary: mdbc with mdbc_velocity: free_slip")
        if self.boundary_layers is None:
            # enough rows to fill the kernel's support 2h behind a wall
            self.boundary_layers = (1 if self.boundary == "lennard_jones"
                                    else math.ceil(2.0 * self.h_factor - 1e-9))
        return self

    @property
    def departures(self) -> dict:
        """The keys whose value differs from the preset's, as plain values (what a run adds to
        its scheme; the reports print it beside the scheme's name)."""
        preset = type(self)(scheme=self.scheme).model_dump(mode="json")
        mine = self.model_dump(mode="json")
        # a paddle that follows other walls is implied by them, not chosen
        preset["paddle_boundary"] = _preset_paddle(PRESETS[self.scheme]["paddle_boundary"],
                                                   mine["boundary"])
        return {k: v for k, v in mine.items() if v != preset[k]}

    @property
    def label(self) -> str:
        """The scheme's name with what departs from it, e.g. 'modern, viscosity laminar'."""
        extra = ", ".join(f"{k} {v}" for k, v in self.departures.items())
        return f"{self.scheme}, {extra}" if extra else self.scheme

    def record(self) -> dict:
        """What a validation report records of the scheme (validation.json's keys)."""
        return {"scheme": self.scheme, "sph_departures": self.departures,
                "scheme_label": self.label}

    @property
    def is_paper(self) -> bool:
        """Every ingredient as in the paper (Molteni's diffusion allowed, as before): the
        paper's own compiled loop runs it."""
        paper = PRESETS["paper"]
        same = all(getattr(self, k) == paper[k] for k in (
            "kernel", "viscosity", "boundary", "integrator", "shifting", "out_of_range",
            "wall_viscosity", "shepard_form", "paddle_boundary"))
        dd = self.density_diffusion
        return same and (dd is None or dd.type == "molteni") and self.boundary_layers == 1


_SECTIONS = {"LennardJones": LennardJones, "DensityDiffusion": DensityDiffusion,
             "Shifting": Shifting, "BedLayer": BedLayer}


def _annotation(ing: ingredients.Ingredient) -> object:
    """The schema's type of an ingredient, from what the table allows."""
    allowed = ing.allowed
    if isinstance(allowed, ingredients.Choice):
        kind = Literal[allowed.words]
    elif isinstance(allowed, ingredients.Number):
        bounds = {} if allowed.low is None else {"gt" if allowed.above else "ge": allowed.low}
        if allowed.high is not None:
            bounds["le"] = allowed.high
        kind = Annotated[int if allowed.whole else float, Strict(), Field(**bounds)]
    elif isinstance(allowed, ingredients.Pair):
        kind = Pair
    else:
        kind = _SECTIONS[allowed.model]
        if allowed.optional:
            kind = kind | None
    if ing.paper is None or ing.modern is None:
        kind = kind | None  # none is a preset's value: filled in or off
    return kind


SPH = create_model(
    "SPH", __base__=_SPHRules, __module__=__name__,
    scheme=(Literal["paper", "modern"], DEFAULT_SCHEME),
    **{ing.name: (_annotation(ing), Field(description=ing.doc))
       for ing in ingredients.INGREDIENTS})


class Time(_Model):
    end: Pos


class Output(_Model):
    dir: Str | None = None  # None means runs/<name>; resolved by the runner, not here
    frames_every: NonNeg = 0.0  # 0 = no frames
    checkpoint_every: NonNeg = 0.0  # 0 = no checkpoints


POINT_GAUGES = ("surface", "velocity", "pressure", "overtopping")
# read from the boundary particles (model/loads.py) or along a face (the run-up wire)
WALL_GAUGES = ("force", "wall_pressure", "runup")


class Gauge(_Model):
    name: Str
    kind: Literal["surface", "velocity", "pressure", "overtopping", "force", "wall_pressure",
                  "runup"]
    x: Num | None = None
    z: Num | None = None
    # force: the part whose load is read, and the point the moment is taken about
    part: Str | None = None
    about: Point | None = None
    # wall_pressure: the face over which the transducer averages (m); None: one spacing
    diameter: Pos | None = None
    # surface: read by the column's depth (its water's volume per length) or by where the wet
    # fraction falls through 1/2, as DualSPHysics' gauges read (docs/verification/surface_gauge.md)
    method: Literal["depth", "threshold"] | None = None

    @field_validator("name")
    @classmethod
    def _identifier(cls, v: str) -> str:
        if not _GAUGE_NAME_RE.fullmatch(v):
            raise _fail("not a valid gauge name", got=v,
                        allowed="letters, digits, underscore; not starting with a digit")
        return v

    @model_validator(mode="after")
    def _keys_per_kind(self) -> Gauge:
        needs = {"surface": ("x",), "overtopping": ("x",), "velocity": ("x", "z"),
                 "pressure": ("x", "z"), "wall_pressure": ("x", "z"), "force": ("part",),
                 "runup": ("x", "z")}[self.kind]
        takes = {"wall_pressure": ("x", "z", "diameter"), "force": ("part", "about"),
                 "surface": ("x", "method")}.get(self.kind, needs)
        for key in needs:
            if getattr(self, key) is None:
                raise _fail(f"required for {self.kind} gauges", key=key)
        for key in ("x", "z", "part", "about", "diameter", "method"):
            if key not in takes and getattr(self, key) is not None:
                raise _fail(f"not used by {self.kind} gauges", key=key, got=getattr(self, key),
                            allowed=", ".join(takes))
        if self.kind == "surface" and self.method is None:
            self.method = "depth"
        return self


class Gauges(_Model):
    every: Pos = 0.01
    points: Annotated[list[Gauge], Field(min_length=1)]

    @model_validator(mode="after")
    def _unique(self) -> Gauges:
        seen: set[str] = set()
        for i, g in enumerate(self.points):
            if g.name in seen:
                raise _fail("duplicate gauge name", key=f"points.{i}.name", got=g.name,
                            allowed="unique names")
            seen.add(g.name)
        return self


class SteadyStreaming(_Model):
    start: NonNeg  # window start (s)
    # window length in wave periods; each whole period is averaged apart, and the spread of the
    # period means gives their error (docs/verification/slopes.md): 2 at least for error bars
    periods: Pos = 1.0
    cell: Pos  # averaging grid cell size (m)


class Analysis(_Model):
    steady_streaming: SteadyStreaming | None = None


class Forcing(_Model):
    """A horizontal body force per unit mass on the fluid, amplitude cos(2 pi t / period): the
    oscillating pressure gradient that drives the water over the bed under a wave (Stokes'
    second problem; `csph validate stokes`)."""
    amplitude: Annotated[float, Strict(), Field(gt=0, le=100)]  # m/s2
    period: Annotated[float, Strict(), Field(gt=0, le=3600)]  # s


class InitialWave(_Model):
    """A periodic flume started from a linear wave: progressive, travelling towards +x, surface
    a cos(k (x - x0)) with its velocity and pressure from linear theory (`csph validate
    progressive_streaming`); or standing, a cos(k (x - x0)) sin(omega t), started flat at rest
    level with its velocities at their largest (`csph validate surface_gauge`). Its wavelength
    is the period over `wave_lengths`; its wave period follows from the dispersion relation."""
    height: Pos  # m, crest to trough (at an antinode, for a standing wave)
    wave_lengths: Annotated[int, Strict(), Field(ge=1, le=100)] = 1  # in the period
    form: Literal["progressive", "standing"] = "progressive"


class Case(_Model):
    name: Str
    gravity: Pos = 9.81
    fluid: Fluid
    geometry: Geometry
    forcing: Forcing | None = None
    initial_wave: InitialWave | None = None
    sph: SPH = Field(default_factory=SPH)
    time: Time
    output: Output = Field(default_factory=Output)
    gauges: Gauges | None = None
    analysis: Analysis | None = None

    @model_validator(mode="after")
    def _absorber_of_the_scheme(self) -> Case:
        wm = self.geometry.wavemaker
        if wm is not None and wm.absorption_q is None:
            wm.absorption_q = ABSORBER_Q[self.sph.scheme]
        return self

    @model_validator(mode="after")
    def _streaming_needs_waves(self) -> Case:
        if (self.analysis is not None and self.analysis.steady_streaming is not None
                and self.geometry.wavemaker is None):
            raise _fail("needs geometry.wavemaker: its period sets the averaging window",
                        key="analysis.steady_streaming")
        return self

    @model_validator(mode="after")
    def _bed_layer_needs_a_wave(self) -> Case:
        bl = self.sph.bed_layer
        if bl is None:
            return self
        if self.geometry.wavemaker is None and self.initial_wave is None:
            raise _fail("needs a wave period: geometry.wavemaker or initial_wave",
                        key="sph.bed_layer")
        depth = self.fluid.depth
        if depth is not None and bl.thickness * self.fluid.spacing >= 0.5 * depth:
            raise _fail(f"{bl.thickness:g} spacings ({bl.thickness * self.fluid.spacing:g} m) "
                        f"is not a bed layer in water {depth:g} m deep",
                        key="sph.bed_layer.thickness", got=bl.thickness,
                        allowed=f"< {0.5 * depth / self.fluid.spacing:g} (half the depth)")
        return self

    @model_validator(mode="after")
    def _initial_wave_in_a_periodic_flume(self) -> Case:
        if self.initial_wave is None:
            return self
        if self.geometry.periodic != "x":
            raise _fail("needs geometry.periodic: x (the wave runs round the period)",
                        key="initial_wave")
        if self.fluid.depth is None or self.fluid.blocks:
            raise _fail("needs fluid.depth and no fluid.blocks (the wave rides on still "
                        "water)", key="initial_wave")
        if self.fluid.settle is not None:
            raise _fail("a relaxed start would damp the wave's velocities",
                        key="fluid.settle", allowed="no settle with initial_wave")
        return self

    @field_validator("name")
    @classmethod
    def _folder_name(cls, v: str) -> str:
        if not _NAME_RE.fullmatch(v) or v in (".", ".."):
            raise _fail("not usable as a folder name", got=v,
                        allowed="letters, digits, - _ . (not empty, not '.' or '..')")
        return v

    @field_validator("sph", "output", mode="before")
    @classmethod
    def _empty_section(cls, v: object) -> object:
        # A section whose keys are all commented out reads as None: treat it as empty.
        return {} if v is None else v

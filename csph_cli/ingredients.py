"""Every ingredient of the numerical scheme (a key of a case's `sph:`), declared once.

One row per key: what it may be, each preset's value, what it does, and how it reaches the
compiled code. From this table come the case schema's `sph` fields (case/schema.py), the
presets (case/presets.py), the fields of `model.Physics` and the indices and choice codes of
the parameter array (model/params.py), which `Model` fills from it; tests/test_docs.py checks
docs/user/case-file.md's preset table against it. Adding an ingredient is one row here and its
kernel function. Pure Python: every floor may import it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Choice:
    """One of a few words; the compiled code sees its index (params.<PARAM>_<WORD>)."""
    words: tuple[str, ...]


@dataclass(frozen=True)
class Number:
    """A float (or an int, `whole`) from `low` to `high` (None: unbounded); `above` makes the
    lower bound strict."""
    low: float | None = None
    high: float | None = None
    above: bool = False
    whole: bool = False


@dataclass(frozen=True)
class Section:
    """A mapping with keys of its own, a model of case/schema.py; `optional`: it may be none."""
    model: str
    optional: bool = False


@dataclass(frozen=True)
class Pair:
    """[lo, hi]."""


@dataclass(frozen=True)
class Run:
    """What a run adds to the ingredients to fill the parameter array: the spacing, rho0, the
    still water's g (d + H), and whether the scene has a paddle."""
    spacing: float
    rho_ref: float
    g_depth: float
    has_paddle: bool


@dataclass(frozen=True)
class Ingredient:
    name: str
    allowed: Choice | Number | Section | Pair
    paper: object  # the value under `scheme: paper` (Yeganeh-Bakhtiary et al. 2010, exactly)
    modern: object  # the value under `scheme: modern` (presets.py says why)
    doc: str  # one line; docs/user/case-file.md says the rest
    reaches: str  # where the compiled code reads it: parameter indices and the kernel functions
    params: tuple[str, ...] = ()  # the parameter-array indices it fills
    # its values for those indices, from (its value, every ingredient's value, Run); None: a
    # choice's index, or the number itself
    write: Callable[[object, dict, Run], tuple[float, ...]] | None = None
    # the prefix of a choice's codes where it fills no index (params.<PREFIX>_<WORD>)
    codes: str = ""

    def values(self, value: object, sph: dict, run: Run) -> tuple[float, ...]:
        """What it writes to its parameter-array indices."""
        if self.write is not None:
            return self.write(value, sph, run)
        if isinstance(self.allowed, Choice):
            return (float(self.allowed.words.index(value)),)
        return (float(value),)

    @property
    def code_prefix(self) -> str:
        return self.codes or (self.params[0] if self.params else "")


DIFFUSION_TYPES = ("molteni", "antuono", "fourtakas")
SHIFTING_SURFACE_DEFAULT = 1.5  # the threshold of Shifting, written where shifting is off


def _density_diffusion(dd, sph, run):
    return (0.0, 0.0) if dd is None else (1.0 + DIFFUSION_TYPES.index(dd["type"]),
                                          float(dd["delta"]))


def _shifting(sh, sph, run):
    return ((0.0, SHIFTING_SURFACE_DEFAULT) if sh is None
            else (float(sh["coefficient"]), float(sh["surface_threshold"])))


def _lj(lj, sph, run):
    d = lj.get("D")
    return (float(d) if d is not None else run.g_depth, float(lj["n1"]), float(lj["n2"]))


def _paddle_mdbc(sph, run) -> bool:
    return run.has_paddle and sph["paddle_boundary"] == "mdbc"


def _paddle_boundary(value, sph, run):
    # a scene without a paddle pays nothing for the paddle's mDBC
    return (1.0 if _paddle_mdbc(sph, run) else 0.0,)


def _guard(r0, sph, run):
    # mDBC particles' pressure does not rise as water closes on them (it comes from the
    # water's own): closer than mdbc_guard dx, the contact guard stops what would pass
    mdbc = sph["boundary"] == "mdbc" or _paddle_mdbc(sph, run)
    return (r0 * run.spacing if mdbc else 0.0,)


# Dalrymple & Rogers (2006): nu_t = (C_s dx)^2 |S| and the isotropic part (2/3) C_I dx^2 |S|^2
SPS_SMAGORINSKY_CS = 0.12
SPS_BLIN_CI = 0.0066
VISCOSITY_WORDS = ("artificial", "laminar", "laminar_sps")


def _viscosity(v, sph, run):
    sps = v == "laminar_sps"
    return (float(VISCOSITY_WORDS.index(v)),
            (SPS_SMAGORINSKY_CS * run.spacing) ** 2 if sps else 0.0,
            2.0 / 3.0 * SPS_BLIN_CI * run.spacing ** 2 if sps else 0.0)


def _density_range(band, sph, run):
    lo, hi = band
    return (lo * run.rho_ref, hi * run.rho_ref, hi - 1.0)


INGREDIENTS = (
    Ingredient("kernel", Choice(("cubic", "wendland")), "cubic", "wendland",
               "cubic spline, eq. (8), or Wendland C2, both of support 2h",
               "KERNEL (and SIGMA_K, its normalisation): kernel.kernel_w, kernel_grad_factor",
               params=("KERNEL",)),
    Ingredient("h_factor", Number(0.5, 3.0), 1.3, 2.0, "h = h_factor dx",
               "Physics.h = h_factor dx -> H, SIGMA, SIGMA_K, CELL: every kernel"),
    Ingredient("sound_speed_factor", Number(0.0, above=True), 12.0, 12.0,
               "c_s = factor sqrt(g (d + H)), eq. (9)",
               "Physics.c_ref -> C_REF, B_TAIT: eos.equation_of_state, the time step"),
    Ingredient("gamma", Number(0.0, above=True), 7.0, 7.0, "the Tait exponent, eq. (9)",
               "GAMMA: eos.tait_pressure", params=("GAMMA",)),
    Ingredient("viscosity", Choice(VISCOSITY_WORDS), "artificial",
               "laminar", "Monaghan's artificial viscosity, eqs. (5)-(7), the laminar term, or "
               "the laminar term and the sub-particle-scale (Smagorinsky) stress",
               "VISCOSITY, SPS_SMAGORINSKY, SPS_BLIN: viscosity.momentum_pair "
               "(artificial_viscosity_pair or laminar_viscosity), turbulence.sps_stress and "
               "turbulence.sps_pair", params=("VISCOSITY", "SPS_SMAGORINSKY", "SPS_BLIN"),
               write=_viscosity),
    Ingredient("alpha", Number(0.0), 0.01, 0.01, "artificial viscosity alpha, eq. (6)",
               "ALPHA: terms.artificial_viscosity, viscosity.artificial_viscosity_pair",
               params=("ALPHA",)),
    Ingredient("beta", Number(0.0), 0.0, 0.0, "artificial viscosity beta, eq. (6)",
               "BETA: terms.artificial_viscosity, viscosity.artificial_viscosity_pair",
               params=("BETA",)),
    Ingredient("wall_viscosity", Number(0.0, 1.0), 1.0, 1.0,
               "factor on the artificial viscosity between fluid and boundary particles",
               "WALL_VISCOSITY: rates_modern.compute_rates_modern", params=("WALL_VISCOSITY",)),
    Ingredient("nu", Number(0.0), 1.0e-6, 1.0e-6, "kinematic viscosity of the laminar term",
               "NU: viscosity.laminar_viscosity", params=("NU",)),
    Ingredient("xsph", Number(0.0, 1.0), 0.5, 0.0, "XSPH eps, eq. (11)",
               "XSPH: terms.xsph_term", params=("XSPH",)),
    Ingredient("shepard_every", Number(0, whole=True), 30, 0,
               "Shepard filter interval in steps, eq. (18); 0 = off",
               "SHEPARD_EVERY: step.advance, loop_modern.advance_modern",
               params=("SHEPARD_EVERY",)),
    Ingredient("shepard_form", Choice(("plain", "hydrostatic")), "plain", "hydrostatic",
               "eq. (18), or on the density less its hydrostatic part",
               "SHEPARD_FORM: shepard.shepard_filter or shepard_filter_hydrostatic",
               params=("SHEPARD_FORM",)),
    Ingredient("boundary", Choice(("lennard_jones", "dynamic", "mdbc")), "lennard_jones",
               "mdbc", "the walls' boundary model: eq. (10), dynamic (DBC) or modified DBC",
               "BOUNDARY: terms.lennard_jones_factor, boundary_dynamic.boundary_state, "
               "boundary_mdbc.mdbc_density", params=("BOUNDARY",)),
    Ingredient("paddle_boundary", Choice(("same", "mdbc")), "same", "mdbc",
               "the paddle's boundary model: the walls', or mDBC beside dynamic walls",
               "PADDLE_BOUNDARY (set only where there is a paddle): boundary_mdbc.mdbc_density",
               params=("PADDLE_BOUNDARY",), write=_paddle_boundary),
    Ingredient("mdbc_guard", Number(0.0, 1.0), 0.6, 0.6,
               "radius, in spacings, of the contact guard at mDBC particles; 0 = off",
               "GUARD_R0 = mdbc_guard dx where there are mDBC particles: "
               "boundary_mdbc.contact_guard_factor, contact_damping_factor",
               params=("GUARD_R0",), write=_guard),
    Ingredient("mdbc_velocity", Choice(("zero", "no_slip", "free_slip")), "zero", "zero",
               "the velocity mDBC particles show the laminar term: their own, no-slip at "
               "the wall's face (2 v_wall - v_ghost), or free slip (the ghost's, its normal "
               "part mirrored)",
               "MDBC_VELOCITY: boundary_mdbc.mdbc_density (the ghost's velocity, mirrored, into "
               "state.UV, state.WV), rates_modern.compute_rates_modern, loads.boundary_reactions",
               params=("MDBC_VELOCITY",)),
    Ingredient("boundary_layers", Number(1, 8, whole=True), None, None,
               "rows of boundary particles behind a wall; none: 1 for lennard_jones, else "
               "ceil(2 h_factor)",
               "scene/layout.py (the rows laid behind each line), not the compiled code"),
    Ingredient("lj", Section("LennardJones"), {}, {},
               "the Lennard-Jones wall force's exponents n1, n2 and strength D, eq. (10)",
               "LJ_D (D, or g (d + H)), LJ_N1, LJ_N2: terms.lennard_jones_factor",
               params=("LJ_D", "LJ_N1", "LJ_N2"), write=_lj),
    Ingredient("density_diffusion", Section("DensityDiffusion", optional=True), None,
               {"type": "fourtakas", "delta": 0.1},
               "density diffusion in the continuity equation (type, delta), or none",
               "DIFFUSION (0 none, 1 + the type's index), DELTA: diffusion.molteni_diffusion, "
               "antuono_diffusion, fourtakas_diffusion",
               params=("DIFFUSION", "DELTA"), write=_density_diffusion),
    Ingredient("bed_layer", Section("BedLayer", optional=True), None, None,
               "the bed's Stokes-layer streaming imposed on the near-bed band over a free-slip "
               "bed (type, thickness in spacings, relaxation and window in periods), or none",
               "run/bed_layer.py (a callback between steps): bed_streaming.sample_bed_band, "
               "nudge_bed_band; not the parameter array"),
    Ingredient("integrator", Choice(("predictor_corrector", "symplectic", "pec")),
               "predictor_corrector", "pec",
               "eqs. (13)-(17), the symplectic position Verlet, or predict-evaluate-correct",
               "the argument integrator of loop_modern.advance_modern (INTEGRATOR_<WORD>); "
               "the paper's loop is step.advance", codes="INTEGRATOR"),
    Ingredient("shifting", Section("Shifting", optional=True), None, None,
               "Fickian particle shifting (Lind et al. 2012), or none",
               "SHIFT_A (A, 0 off), SHIFT_SURFACE: shifting.apply_shifting",
               params=("SHIFT_A", "SHIFT_SURFACE"), write=_shifting),
    Ingredient("cfl", Number(0.0, 1.0, above=True), 0.3, 0.3, "the Courant number",
               "CFL: step.time_step, rates_modern.compute_rates_modern", params=("CFL",)),
    Ingredient("out_of_range", Choice(("stop", "retire")), "stop", "retire",
               "a particle whose density leaves density_range stops the run or is retired",
               "OUT_OF_RANGE: casualties.retire_out_of_range", params=("OUT_OF_RANGE",)),
    Ingredient("density_range", Pair(), [0.8, 1.2], [0.7, 1.3],
               "the band of rho / rho0 outside which a particle is a casualty",
               "RHO_LO, RHO_HI (x rho0), RHO_TOL (hi - 1): casualties.retire_out_of_range, "
               "step.retire_and_watch", params=("RHO_LO", "RHO_HI", "RHO_TOL"),
               write=_density_range),
)

BY_NAME = {ing.name: ing for ing in INGREDIENTS}
SCHEMES = ("paper", "modern")


def preset(scheme: str) -> dict:
    """Every ingredient's value under a scheme."""
    return {ing.name: _copy(getattr(ing, scheme)) for ing in INGREDIENTS}


def parameter_names() -> tuple[str, ...]:
    """The parameter-array indices that the ingredients fill, in table order."""
    return tuple(name for ing in INGREDIENTS for name in ing.params)


def choice_codes() -> dict[str, int]:
    """params.<PREFIX>_<WORD> -> the word's index, for every choice (e.g. BOUNDARY_MDBC = 2)."""
    out = {}
    for ing in INGREDIENTS:
        if isinstance(ing.allowed, Choice):
            for i, word in enumerate(ing.allowed.words):
                out[f"{ing.code_prefix}_{word.upper()}"] = i
    out.update({f"DIFFUSION_{t.upper()}": 1 + i for i, t in enumerate(DIFFUSION_TYPES)},
               DIFFUSION_NONE=0)
    return out


def parameter_values(sph: dict, run: Run) -> dict[str, float]:
    """Index name -> value for every index the ingredients fill, from resolved values."""
    out = {}
    for ing in INGREDIENTS:
        if ing.params:
            out.update(zip(ing.params, ing.values(sph[ing.name], sph, run), strict=True))
    return out


def shown(value: object) -> str:
    """A value as docs/user/case-file.md's preset table writes it."""
    if value is None:
        return "none"
    if isinstance(value, str):
        return f"`{value}`"
    if isinstance(value, dict):
        return ", ".join(f"{k} {shown(v)}" for k, v in value.items()) if value else "defaults"
    if isinstance(value, list):
        return "[" + ", ".join(shown(v) for v in value) + "]"
    return f"{value:g}"


def preset_table() -> str:
    """The markdown table of docs/user/case-file.md: each key, its two presets' values and
    where it reaches the compiled code."""
    rows = ["| key | `paper` | `modern` | reaches the compiled code as |", "|---|---|---|---|"]
    for ing in INGREDIENTS:
        reaches = ing.reaches.replace("|", "\\|")
        rows.append(f"| `sph.{ing.name}` | {shown(ing.paper)} | {shown(ing.modern)} | "
                    f"{reaches} |")
    return "\n".join(rows)


def _copy(value: object) -> object:
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return list(value)
    return value

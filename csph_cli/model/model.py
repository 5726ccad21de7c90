"""The Model: particle state, parameters and scratch buffers, and the calls into numba."""

import math
from dataclasses import dataclass, field, make_dataclass

import numba
import numpy as np

from .. import ingredients
from . import paddle_state as ps
from . import params as pm
from .casualties import casualty_buffer
from .cells import bin_particles, permute_carried
from .eos import equation_of_state, equation_of_state_all, tait_density
from .kernel import sigma_2d, sigma_wendland_2d
from .loads import boundary_reactions
from .loop_modern import advance_modern, prepare_rates
from .paddle import move_paddle
from .paddle_state import new_paddle_state
from .pairs_once import ACC_ROWS
from .probes import gauge_buffer, runup_level, sample_points, surface_share
from .rates_modern import preset_options
from .state import (
    FIXED,
    FLUID,
    ID,
    KIND,
    MASS,
    NX,
    NXR,
    NZ,
    NZR,
    PADDLE,
    RETIRED,
    RHO,
    WD,
    XR,
    ZR,
    C,
    P,
    U,
    W,
    X,
    Z,
    new_state,
)
from .step import STATUS_TEXT, advance

# a surface gauge read by its column depth (0) or its threshold (4): probes.sample_points
GAUGE_KIND = {"surface": 0, "velocity": 1, "pressure": 2, "overtopping": 3,
              "surface_threshold": 4}


class _PhysicsMethods:
    @property
    def dt_acoustic(self) -> float:
        """The viscous/CFL bound of a fluid at rest: CFL h / c_s."""
        return self.cfl * self.h / self.c_ref

    @property
    def g_depth(self) -> float:
        """g (d + H): the still water's depth and the wave's height (eqs. 9, 10)."""
        return self.gravity * (self.depth + self.wave_height)

    @property
    def lj_d(self) -> float:
        """D of the Lennard-Jones wall force, eq. (10): as given, or g (d + H)."""
        d = self.lj.get("D")
        return d if d is not None else self.g_depth

    @property
    def sph(self) -> dict:
        """Every ingredient's value, by its case key."""
        return {ing.name: getattr(self, ing.name) for ing in ingredients.INGREDIENTS}


# Resolved physical and numerical constants of a run (what `csph check` prints): the run's own
# (spacing, h, c_s, ...), then one field per ingredient of the table, named as its `sph` key and
# holding its resolved value (a section as a mapping, none as None)
Physics = make_dataclass(
    "Physics",
    [("spacing", float), ("h", float), ("rho_ref", float), ("gravity", float), ("depth", float),
     ("wave_height", float), ("c_ref", float), ("b_tait", float),
     ("paper_loop", bool),  # every ingredient the paper's: its own compiled loop runs it
     *((ing.name, object) for ing in ingredients.INGREDIENTS),
     # cells of side 2h / reach; 2 measured faster (docs/developer/performance.md)
     ("cell_reach", int, field(default=2))],
    bases=(_PhysicsMethods,))


@dataclass
class Paddle:
    """Prescribed wavemaker motion (see paddle.py)."""

    kind: str  # "flap" or "piston"
    x: float
    hinge_z: float
    arm: float  # still level - hinge height (flap)
    stroke: float  # full excursion at the still-water level
    omega: float
    ramp: float
    direction: int = 1  # +1: the fluid is at larger x; -1: the mirror image
    absorbing: "Absorber | None" = None


@dataclass
class Absorber:
    """Constants of the active absorption (absorption.py), resolved from linear theory."""

    gain: float  # G = omega / (H/S): paddle velocity per progressive wave elevation (1/s)
    wavenumber: float  # k at the design period
    still_level: float
    scan_from: float  # z where the surface scan starts (mid-depth in front of the paddle)
    limit: float  # the largest correction excursion (m)
    quality: float  # Q of the band-pass; its default is the case's (wavemaker.absorption_q)
    mean_periods: float = 10.0  # the time constant of the slow mean taken out of D, / T


def swept_box(box, paddle: "Paddle | None", top_z: float):
    """The domain box widened behind the paddle by its largest excursion: fluid that follows
    the face back must not leave the box (and be retired) while it is still in front of it.
    The excursion at the still level is S/2 plus the absorber's largest correction; a flap's
    top moves (top - hinge) / arm times as far."""
    if paddle is None:
        return box
    reach = 0.5 * paddle.stroke + (paddle.absorbing.limit if paddle.absorbing else 0.0)
    if paddle.kind == "flap":
        reach *= max(top_z - paddle.hinge_z, 0.0) / paddle.arm
    xmin, xmax, zmin, zmax = box
    if paddle.direction < 0:
        return xmin, xmax + reach, zmin, zmax
    return xmin - reach, xmax, zmin, zmax


@dataclass
class AdvanceResult:
    t: float
    steps: int
    status: int
    bad_index: int
    retired: int
    dt_smallest: float
    work: float = 0.0  # done by the paddle on the fluid over the chunk (J per metre width)
    density_deviation: float = 0.0  # largest |rho / rho0 - 1| seen after a step of the chunk

    @property
    def ok(self) -> bool:
        return self.status == 0

    @property
    def reason(self) -> str:
        return STATUS_TEXT[self.status]


class Model:
    """State arrays plus everything the compiled loop needs; no files, no terminal."""

    def __init__(self, fluid_x, fluid_z, fluid_surface, fixed, paddle_xz, box, physics: Physics,
                 paddle: Paddle | None = None, normals=None, wall_distance=None,
                 period: tuple[float, float] | None = None,
                 forcing: tuple[float, float] | None = None, fluid_velocity=None,
                 pitch: tuple[float, float] | None = None):
        self.physics = ph = physics
        self.paddle = paddle
        nf, nb, npd = fluid_x.size, fixed.shape[0], paddle_xz.shape[0]
        n = nf + nb + npd
        S = new_state(n)
        S[X, :nf], S[Z, :nf] = fluid_x, fluid_z
        S[X, nf:nf + nb], S[Z, nf:nf + nb] = fixed[:, 0], fixed[:, 1]
        S[X, nf + nb:], S[Z, nf + nb:] = paddle_xz[:, 0], paddle_xz[:, 1]
        S[XR], S[ZR] = S[X], S[Z]
        S[KIND, :nf], S[KIND, nf:nf + nb], S[KIND, nf + nb:] = FLUID, FIXED, PADDLE
        S[ID] = np.arange(n)
        if fluid_velocity is not None:  # (u, w) of the fluid at t = 0; else at rest
            S[U, :nf], S[W, :nf] = fluid_velocity
        # hydrostatic start: p = rho0 g (surface - z), rho from eq. (9) inverted
        p0 = ph.rho_ref * ph.gravity * np.maximum(fluid_surface - fluid_z, 0.0)
        S[RHO] = ph.rho_ref
        S[RHO, :nf] = tait_density(p0, ph.rho_ref, ph.b_tait, ph.gamma)
        S[MASS] = S[RHO] * ph.spacing ** 2
        if pitch is not None and pitch != (ph.spacing, ph.spacing):
            # a lattice fitted to the water's extent: each particle stands for its own cell
            S[MASS, :nf] = S[RHO, :nf] * (pitch[0] * pitch[1])
        if ph.boundary != "lennard_jones":
            # dynamic boundaries start at the hydrostatic density of the water above them, so
            # the fluid does not sink into them at t = 0; their mass is rho0 dx^2
            S[RHO, nf:] = tait_density(_boundary_pressure(S[X, nf:], S[Z, nf:], fluid_x, fluid_z,
                                                          fluid_surface, ph), ph.rho_ref,
                                       ph.b_tait, ph.gamma)
            if normals is not None:
                S[NX, nf:], S[NZ, nf:] = normals[:, 0], normals[:, 1]
                S[WD, nf:] = wall_distance
            S[NXR], S[NZR] = S[NX], S[NZ]
        S[C] = ph.c_ref
        self.S, self.S2 = S, np.zeros_like(S)
        self.n_fluid, self.n_boundary = nf, nb + npd
        top_z = float(np.max(paddle_xz[:, 1])) if len(paddle_xz) else 0.0
        xmin, xmax, zmin, zmax = swept_box(box, paddle, top_z)
        cell = 2.0 * ph.h / ph.cell_reach
        ncx = max(1, math.ceil((xmax - xmin) / cell))
        if period is not None:
            # periodic in x from period[0] over period[1]: the grid is the period, in whole
            # cells of at least 2h / reach, and wide enough that no cell is its own neighbour
            xmin, length = period
            ncx = math.floor(length / cell * (1.0 + 1e-12))
            if ncx < 2 * ph.cell_reach + 1:
                raise ValueError(f"a period of {length:g} m holds {ncx} cells of {cell:g} m; "
                                 f"at least {2 * ph.cell_reach + 1} are needed (2 h "
                                 f"= {2 * ph.h:g} m)")
            cell, xmax = length / ncx, xmin + length
        ncz = max(1, math.ceil((zmax - zmin) / cell))
        run = ingredients.Run(spacing=ph.spacing, rho_ref=ph.rho_ref, g_depth=ph.g_depth,
                              has_paddle=paddle is not None)
        self.prm = pm.pack(
            h=ph.h, sigma=sigma_2d(ph.h), rho_ref=ph.rho_ref, b_tait=ph.b_tait, c_ref=ph.c_ref,
            sigma_k=sigma_wendland_2d(ph.h) if ph.kernel == "wendland" else sigma_2d(ph.h),
            r2_softening=0.01 * ph.h ** 2, lj_r0=ph.spacing, gx=0.0, gz=-ph.gravity, cell=cell,
            xmin=xmin, zmin=zmin, ncx=ncx, ncz=ncz, xmax=xmax, zmax=zmax,
            dt_min=1e-3 * ph.dt_acoustic, cell_reach=ph.cell_reach, pad_dir=1.0,
            period=period[1] if period is not None else 0.0,
            # forcing: (amplitude, omega) of the horizontal body force (forcing.py)
            force_amp=forcing[0] if forcing is not None else 0.0,
            force_omega=forcing[1] if forcing is not None else 0.0,
            **ingredients.parameter_values(ph.sph, run))
        if paddle is not None:
            self.prm[pm.PAD_TYPE] = pm.PADDLE_FLAP if paddle.kind == "flap" else pm.PADDLE_PISTON
            self.prm[pm.PAD_X], self.prm[pm.PAD_HZ] = paddle.x, paddle.hinge_z
            self.prm[pm.PAD_ARM], self.prm[pm.PAD_AMP] = paddle.arm, 0.5 * paddle.stroke
            self.prm[pm.PAD_OMEGA], self.prm[pm.PAD_RAMP] = paddle.omega, paddle.ramp
            self.prm[pm.PAD_DIR] = paddle.direction
            if paddle.absorbing is not None:
                self._set_absorber(paddle.absorbing, paddle.omega)
        ncells = ncx * ncz
        # a slot per cell and kind (boundary, fluid) and the retired one (cells.py)
        self.cstart = np.zeros(2 * ncells + 2, dtype=np.int64)
        self._cursor = np.zeros(2 * ncells + 1, dtype=np.int64)
        self._cell_of = np.zeros(n, dtype=np.int64)
        self._order = np.zeros(n, dtype=np.int64)
        self.t = 0.0
        self.step = 0
        self.n_retired = 0
        self.n_casualties = 0  # retired for a density out of range (out_of_range: retire)
        self.dt_smallest = math.inf
        self.paddle_work = 0.0
        self._record, self._count = casualty_buffer()
        # the modern preset's fluid pairs, each taken once (pairs_once.py): their sums; other
        # options gather each pair from both sides and need none
        once = not ph.paper_loop and preset_options(self.prm)
        self._pairs = np.zeros((n if once else 1, ACC_ROWS))
        self.casualties: list[dict] = []
        self.paddle_state = new_paddle_state()  # the absorber's correction (paddle_state.py)
        if ph.paper_loop:
            equation_of_state(self.S, n, self.prm)
        else:
            equation_of_state_all(self.S, n, self.prm)
        if paddle is not None:
            move_paddle(self.S, n, self.prm, self.paddle_state, 0.0)
        self.sort()
        if not ph.paper_loop:
            # the scratch rows that gauges and loads read at t = 0 (mDBC ghosts' wetness and
            # velocity, the sub-particle stress), as the first step will compute them
            self.prm[pm.THREADS] = numba.get_num_threads()
            prepare_rates(self.S, n, self.prm, self.cstart)

    def _set_absorber(self, a: "Absorber", omega: float) -> None:
        offset = 2.5 * self.physics.h  # the middle of the three surface points (absorption.py)
        prm = self.prm
        prm[pm.ABS_GAIN], prm[pm.ABS_OFFSET] = a.gain, offset
        prm[pm.ABS_DELAY] = offset * a.wavenumber / omega
        prm[pm.ABS_COS] = math.cos(a.wavenumber * offset)
        prm[pm.ABS_Q], prm[pm.ABS_TAU] = a.quality, a.mean_periods * 2.0 * math.pi / omega
        prm[pm.ABS_LIMIT], prm[pm.ABS_SWL] = a.limit, a.still_level
        prm[pm.ABS_SCAN_FROM] = a.scan_from

    def settle(self, duration: float, rate: float, chunk_steps: int = 2000) -> AdvanceResult:
        """A relaxed start: run `duration` seconds with the paddle at rest and every fluid
        velocity damped at `rate` (1/s, damping.py over the whole domain), so that the lattice's
        start finds its equilibrium beside sloped faces and corners; then the fluid at rest
        and the clock at t = 0. What it returns says whether it got there."""
        keep = {k: float(self.prm[k]) for k in (pm.PAD_TYPE, pm.DAMP_A, pm.DAMP_B,
                                                 pm.DAMP_RATE)}
        self.prm[pm.PAD_TYPE] = pm.PADDLE_NONE  # the paddle stays where it stands at t = 0
        x0 = float(self.prm[pm.XMIN])
        self.set_damping_zone(x0 - 2.0, x0 - 1.0, rate)  # the full rate everywhere in the box
        result = self.advance(duration, chunk_steps)
        while result.ok and self.t < duration:
            result = self.advance(duration, chunk_steps)
        for k, v in keep.items():
            self.prm[k] = v
        fluid = self.S[KIND] == FLUID
        self.S[U, fluid] = 0.0
        self.S[W, fluid] = 0.0
        self.t, self.step = 0.0, 0
        self.dt_smallest = math.inf
        self.paddle_work = 0.0
        return result

    def set_damping_zone(self, start: float, end: float, rate: float) -> None:
        """Relax fluid velocities between start (nothing) and end (rate, 1/s): damping.py."""
        self.prm[pm.DAMP_A], self.prm[pm.DAMP_B], self.prm[pm.DAMP_RATE] = start, end, rate

    @property
    def paddle_correction(self) -> float:
        """The absorption's correction to the paddle's excursion now (m; 0 without it)."""
        pst = self.paddle_state
        return float(pst[ps.CORRECTION_X] + pst[ps.CORRECTION_U] * (self.t
                                                                    - pst[ps.CORRECTION_T]))

    @property
    def n(self) -> int:
        return self.S.shape[1]

    def sort(self) -> None:
        """Rebuild the cell list and reorder particles by cell (also done every step); here
        every row travels, scratch included, so that what was computed stays with its particle."""
        bin_particles(self.S, self.n, self.prm, self._cell_of, self._cursor, self.cstart,
                      self._order)
        permute_carried(self.S, self.S2, self._order, self.n, self.S.shape[0])
        self.S, self.S2 = self.S2, self.S

    def advance(self, t_stop: float, max_steps: int) -> AdvanceResult:
        """Step until t_stop (landing on it exactly) or max_steps; stops early on trouble."""
        self.prm[pm.THREADS] = numba.get_num_threads()  # how the loops share work (sharing.py)
        if self.physics.paper_loop:
            t, step, taken, status, bad, retired, dt_small, swapped, work, dev = advance(
                self.S, self.S2, self.prm, self.paddle_state, self.cstart, self._cell_of,
                self._cursor, self._order, self.t, t_stop, self.step, max_steps)
        else:
            self._count[0] = 0
            t, step, taken, status, bad, retired, dt_small, swapped, work, dev = advance_modern(
                self.S, self.S2, self.prm, self.paddle_state, self.cstart, self._cell_of,
                self._cursor, self._order, self.t, t_stop, self.step, max_steps,
                self._integrator, self._record, self._count, self._pairs)
            self._collect_casualties()
        if swapped:  # the state ended in the second buffer: swap the Python references back
            self.S, self.S2 = self.S2, self.S
        self.t, self.step = t, step
        self.n_retired += retired
        self.dt_smallest = min(self.dt_smallest, dt_small)
        self.paddle_work += work
        return AdvanceResult(t, taken, status, bad, retired, dt_small, work, dev)

    @property
    def _integrator(self) -> int:
        return getattr(pm, f"INTEGRATOR_{self.physics.integrator.upper()}")

    def _collect_casualties(self) -> None:
        """Move the chunk's out-of-range casualties from the compiled record to the list."""
        count = int(self._count[0])
        for row in self._record[:min(count, self._record.shape[0])]:
            self.casualties.append({"id": int(row[0]), "t": float(row[1]), "x": float(row[2]),
                                    "z": float(row[3]), "density": float(row[4])})
        self.n_casualties += count

    def particles(self, include_retired: bool = False) -> dict[str, np.ndarray]:
        """Particle fields in id order (copies), for frames and analysis."""
        S = self.S
        order = np.argsort(S[ID], kind="stable")
        if not include_retired:
            order = order[S[KIND, order] != RETIRED]
        return {"x": S[X, order], "z": S[Z, order], "u": S[U, order], "w": S[W, order],
                "pressure": S[P, order], "density": S[RHO, order],
                "id": S[ID, order].astype(np.int64), "kind": S[KIND, order].astype(np.int32),
                "mass": S[MASS, order]}

    def particle(self, index: int) -> dict[str, float]:
        """One particle's fields by its current storage index (for diagnoses), as plain Python
        numbers so that a printed diagnosis reads as numbers, not np.float64(...)."""
        S = self.S
        fields = {"x": X, "z": Z, "u": U, "w": W, "density": RHO, "pressure": P}
        return {"id": int(S[ID, index]), **{k: float(S[row, index]) for k, row in fields.items()}}

    def gauge_sampler(self, xs, zs, kinds, z_hi: float, dz: float):
        """A function returning the (n_gauges, 2) raw gauge values now; arrays made once."""
        xs = np.asarray(xs, dtype=np.float64)
        zs = np.asarray(zs, dtype=np.float64)
        codes = np.asarray([GAUGE_KIND[k] for k in kinds], dtype=np.int64)
        out = gauge_buffer(xs.size)

        def sample() -> np.ndarray:
            sample_points(self.S, self.prm, self.cstart, xs, zs, codes, z_hi, dz, out)
            return out

        return sample

    def load_sampler(self, ids):
        """A function returning (6, n_ids) rows Fx, Fz, x, z, u, w of the boundary particles
        with these ids now (model/loads.py); the others' columns are left as they are."""
        S = self.S
        n_ids = int(S[ID].max()) + 1
        wanted = np.zeros(n_ids, dtype=np.bool_)
        wanted[np.asarray(ids, dtype=np.int64)] = True
        out = np.zeros((6, n_ids))

        def sample() -> np.ndarray:
            boundary_reactions(self.S, self.n, self.prm, self.cstart, wanted, out)
            return out

        return sample

    def runup(self, x0, z0, tx, tz, nx, nz, offset, length, ds, bridge, share) -> float:
        """The run-up's height along a face now (probes.runup_level)."""
        return runup_level(self.S, self.prm, self.cstart, x0, z0, tx, tz, nx, nz, offset,
                           length, ds, bridge, share)

    def surface_share(self, nx, nz, offset) -> float:
        """The wet fraction a run-up wire `offset` in front of a face reads the surface at: a
        level surface's there (probes.surface_share); 1/2 beside Lennard-Jones walls, whose wet
        fraction is the fluid's sum alone and whose water stands off the face."""
        if int(self.prm[pm.BOUNDARY]) == pm.BOUNDARY_LENNARD_JONES:
            return 0.5
        return surface_share(nx, nz, offset, float(self.prm[pm.H]), float(self.prm[pm.SIGMA]))

    def fluid_mass(self) -> float:
        """Total mass of the fluid still in play."""
        return float(self.S[MASS][self.S[KIND] == FLUID].sum())


def _boundary_pressure(bx, bz, fx, fz, surface, ph: Physics) -> np.ndarray:
    """rho0 g (surface - z) of the nearest fluid particle's column at each boundary particle
    (0 above the water or far from it)."""
    out = np.zeros(bx.shape)
    if fx.size == 0:
        return out
    chunk = max(1, int(2e6 // fx.size))  # distance blocks of at most 2e6 entries (16 MB)
    for start in range(0, bx.size, chunk):
        sl = slice(start, start + chunk)
        d2 = (bx[sl, None] - fx[None, :]) ** 2 + (bz[sl, None] - fz[None, :]) ** 2
        nearest = np.argmin(d2, axis=1)
        near = d2[np.arange(nearest.size), nearest] < (4.0 * ph.h) ** 2
        depth = np.maximum(surface[nearest] - bz[sl], 0.0)
        out[sl] = np.where(near, ph.rho_ref * ph.gravity * depth, 0.0)
    return out

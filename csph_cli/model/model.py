"""The Model: particle state, parameters and scratch buffers, and the calls into numba."""

import math
from dataclasses import dataclass

import numpy as np

from . import params as pm
from .cells import bin_particles, permute_carried
from .eos import equation_of_state, tait_density
from .kernel import sigma_2d
from .paddle import move_paddle
from .probes import gauge_buffer, sample_points
from .state import (
    FIXED,
    FLUID,
    ID,
    KIND,
    MASS,
    PADDLE,
    RETIRED,
    RHO,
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

GAUGE_KIND = {"surface": 0, "velocity": 1, "pressure": 2, "overtopping": 3}


@dataclass
class Physics:
    """Resolved physical and numerical constants of a run (what `csph check` prints)."""

    spacing: float
    h: float
    rho_ref: float
    gravity: float
    depth: float
    wave_height: float
    c_ref: float
    b_tait: float
    gamma: float
    alpha: float
    beta: float
    xsph: float
    lj_d: float
    lj_n1: int
    lj_n2: int
    cfl: float
    shepard_every: int
    rho_tol: float = 0.2
    cell_reach: int = 2  # cells of side 2h / reach; 2 measured faster (docs/performance.md)
    density_diffusion: float = 0.0  # delta of Molteni & Colagrossi (2009); 0 = the paper

    @property
    def dt_acoustic(self) -> float:
        """The viscous/CFL bound of a fluid at rest: CFL h / c_s."""
        return self.cfl * self.h / self.c_ref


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
                 paddle: Paddle | None = None):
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
        # hydrostatic start: p = rho0 g (surface - z), rho from eq. (9) inverted
        p0 = ph.rho_ref * ph.gravity * np.maximum(fluid_surface - fluid_z, 0.0)
        S[RHO] = ph.rho_ref
        S[RHO, :nf] = tait_density(p0, ph.rho_ref, ph.b_tait, ph.gamma)
        S[MASS] = S[RHO] * ph.spacing ** 2
        S[C] = ph.c_ref
        self.S, self.S2 = S, np.empty_like(S)
        self.n_fluid, self.n_boundary = nf, nb + npd
        xmin, xmax, zmin, zmax = box
        cell = 2.0 * ph.h / ph.cell_reach
        ncx = max(1, math.ceil((xmax - xmin) / cell))
        ncz = max(1, math.ceil((zmax - zmin) / cell))
        self.prm = pm.pack(
            h=ph.h, sigma=sigma_2d(ph.h), rho_ref=ph.rho_ref, b_tait=ph.b_tait, gamma=ph.gamma,
            c_ref=ph.c_ref, alpha=ph.alpha, beta=ph.beta, eta2=0.01 * ph.h ** 2, xsph=ph.xsph,
            lj_d=ph.lj_d, lj_r0=ph.spacing, lj_n1=ph.lj_n1, lj_n2=ph.lj_n2, gx=0.0,
            gz=-ph.gravity, cfl=ph.cfl, cell=cell, xmin=xmin, zmin=zmin, ncx=ncx, ncz=ncz,
            xmax=xmax, zmax=zmax, rho_tol=ph.rho_tol, dt_min=1e-3 * ph.dt_acoustic,
            shepard_every=ph.shepard_every, cell_reach=ph.cell_reach,
            delta=ph.density_diffusion)
        if paddle is not None:
            self.prm[pm.PAD_TYPE] = pm.PADDLE_FLAP if paddle.kind == "flap" else pm.PADDLE_PISTON
            self.prm[pm.PAD_X], self.prm[pm.PAD_HZ] = paddle.x, paddle.hinge_z
            self.prm[pm.PAD_ARM], self.prm[pm.PAD_AMP] = paddle.arm, 0.5 * paddle.stroke
            self.prm[pm.PAD_OMEGA], self.prm[pm.PAD_RAMP] = paddle.omega, paddle.ramp
        ncells = ncx * ncz
        self.cstart = np.zeros(ncells + 2, dtype=np.int64)
        self._cursor = np.zeros(ncells + 1, dtype=np.int64)
        self._cell_of = np.zeros(n, dtype=np.int64)
        self._order = np.zeros(n, dtype=np.int64)
        self.t = 0.0
        self.step = 0
        self.n_retired = 0
        self.dt_smallest = math.inf
        self.paddle_work = 0.0
        equation_of_state(self.S, n, self.prm)
        if paddle is not None:
            move_paddle(self.S, n, self.prm, 0.0)
        self.sort()

    @property
    def n(self) -> int:
        return self.S.shape[1]

    def sort(self) -> None:
        """Rebuild the cell list and reorder particles by cell (also done every step)."""
        bin_particles(self.S, self.n, self.prm, self._cell_of, self._cursor, self.cstart,
                      self._order)
        permute_carried(self.S, self.S2, self._order, self.n)
        self.S, self.S2 = self.S2, self.S

    def advance(self, t_stop: float, max_steps: int) -> AdvanceResult:
        """Step until t_stop (landing on it exactly) or max_steps; stops early on trouble."""
        t, step, taken, status, bad, retired, dt_small, swapped, work, dev = advance(
            self.S, self.S2, self.prm, self.cstart, self._cell_of, self._cursor, self._order,
            self.t, t_stop, self.step, max_steps)
        if swapped:  # the state ended in the second buffer: swap the Python references back
            self.S, self.S2 = self.S2, self.S
        self.t, self.step = t, step
        self.n_retired += retired
        self.dt_smallest = min(self.dt_smallest, dt_small)
        self.paddle_work += work
        return AdvanceResult(t, taken, status, bad, retired, dt_small, work, dev)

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
        """One particle's fields by its current storage index (for diagnoses)."""
        S = self.S
        return {"id": int(S[ID, index]), "x": S[X, index], "z": S[Z, index], "u": S[U, index],
                "w": S[W, index], "density": S[RHO, index], "pressure": S[P, index]}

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

    def fluid_mass(self) -> float:
        """Total mass of the fluid still in play."""
        return float(self.S[MASS][self.S[KIND] == FLUID].sum())

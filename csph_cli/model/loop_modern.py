"""The compiled loop between outputs for every scheme other than the paper's exact one: the
modern gather (rates_modern.py), dynamic or mDBC boundaries, density diffusion, shifting, the
paper's predictor-corrector, the symplectic integrator or the one-evaluation predict-evaluate-
correct (PEC), and numerical casualties retired or stopped."""

import math

from .absorption import absorb_step
from .boundary_dynamic import boundary_state, clamp_boundary_density
from .boundary_mdbc import mdbc_density
from .casualties import retire_out_of_range
from .cells import bin_particles, permute_carried
from .damping import damp_velocity
from .diffusion import renormalised_density_gradient
from .eos import equation_of_state_all
from .forcing import body_force_now
from .jit import serial
from .paddle import move_paddle
from .params import (
    ABS_GAIN,
    BOUNDARY,
    BOUNDARY_LENNARD_JONES,
    BOUNDARY_MDBC,
    DAMP_RATE,
    DIFFUSION,
    DIFFUSION_ANTUONO,
    DT_MIN,
    INTEGRATOR_PEC,
    INTEGRATOR_PREDICTOR_CORRECTOR,
    INTEGRATOR_SYMPLECTIC,
    PAD_TYPE,
    PADDLE_BOUNDARY,
    PADDLE_NONE,
    SHEPARD_EVERY,
    SHEPARD_FORM,
    SHIFT_A,
    VISCOSITY,
    VISCOSITY_LAMINAR_SPS,
)
from .rates_modern import compute_rates_modern_once
from .shepard import shepard_filter, shepard_filter_hydrostatic
from .shifting import apply_shifting
from .state import N_CARRIED, PADDLE_POWER
from .step import DT_COLLAPSE, OK, final_step, half_step, paddle_power, save_start, time_step
from .symplectic import (
    boundary_density_final,
    boundary_density_half_step,
    pec_correct,
    symplectic_correct,
    symplectic_predict,
)
from .turbulence import sps_stress

PREDICTOR_CORRECTOR, SYMPLECTIC, PEC = (INTEGRATOR_PREDICTOR_CORRECTOR, INTEGRATOR_SYMPLECTIC,
                                      INTEGRATOR_PEC)
# rows the one-evaluation scheme keeps from step to step: the carried ones and its last rates
ROWS_PEC = PADDLE_POWER + 1  # through the rates, the dt bound and the paddle power


@serial
def prepare_rates(S, n, prm, cstart):
    """What the gather reads besides the state: mDBC densities, the renormalised gradient,
    the sub-particle-scale stress."""
    if int(prm[BOUNDARY]) == BOUNDARY_MDBC or prm[PADDLE_BOUNDARY] > 0.0:
        mdbc_density(S, n, prm, cstart)
        boundary_state(S, n, prm)
    if int(prm[DIFFUSION]) == DIFFUSION_ANTUONO:
        renormalised_density_gradient(S, n, prm, cstart)
    if int(prm[VISCOSITY]) == VISCOSITY_LAMINAR_SPS:  # after mDBC's ghost velocities
        sps_stress(S, n, prm, cstart)


@serial
def finish_densities(S, n, prm):
    """Boundary densities kept at or above rho0, then pressures and sound speeds of all."""
    if int(prm[BOUNDARY]) != BOUNDARY_LENNARD_JONES:
        clamp_boundary_density(S, n, prm)
    equation_of_state_all(S, n, prm)


@serial
def advance_modern(S, S2, prm, pst, cstart, cell_of, cursor, order, t, t_stop, step, max_steps,
                   integrator, record, count, pairs):
    """Whole steps from t until t_stop or max_steps, as `step.advance` (same return tuple); the
    casualties of `out_of_range: retire` go to record / count (casualties.py); pairs: the
    preset's fluid pairs' sums (rates_modern.compute_rates_modern_once)."""
    n = S.shape[1]
    has_paddle = prm[PAD_TYPE] != PADDLE_NONE
    absorbing = has_paddle and prm[ABS_GAIN] > 0.0  # geometry.wavemaker.absorption: active
    damping = prm[DAMP_RATE] > 0.0  # geometry.damping_zone
    shepard_every = int(prm[SHEPARD_EVERY])
    shifting = prm[SHIFT_A] > 0.0
    taken, retired, swapped = 0, 0, False
    dt_smallest = math.inf
    status, bad = OK, -1
    work, dev_max = 0.0, 0.0
    pec = integrator == PEC
    rows = ROWS_PEC if pec else N_CARRIED
    if pec:  # the rates of the state at the chunk's start, for its first predictor
        bin_particles(S, n, prm, cell_of, cursor, cstart, order)
        permute_carried(S, S2, order, n, rows)
        S, S2 = S2, S
        swapped = not swapped
        prepare_rates(S, n, prm, cstart)
        body_force_now(prm, t)
        compute_rates_modern_once(S, n, prm, cstart, pairs)
    while t < t_stop and taken < max_steps:
        bin_particles(S, n, prm, cell_of, cursor, cstart, order)
        permute_carried(S, S2, order, n, rows)
        S, S2 = S2, S
        swapped = not swapped
        if shepard_every > 0 and step > 0 and step % shepard_every == 0:
            if prm[SHEPARD_FORM] > 0.0:
                shepard_filter_hydrostatic(S, n, prm, cstart)
            else:
                shepard_filter(S, n, prm, cstart)
            finish_densities(S, n, prm)
        if not pec:  # PEC predicts with the rates of the step before
            prepare_rates(S, n, prm, cstart)
            body_force_now(prm, t)
            compute_rates_modern_once(S, n, prm, cstart, pairs)
        dt = time_step(S, n, prm)
        dt_smallest = min(dt_smallest, dt)
        if not dt >= prm[DT_MIN]:
            status, bad = DT_COLLAPSE, -1
            break
        if t + dt > t_stop:
            dt = t_stop - t
        save_start(S, n)
        if integrator == SYMPLECTIC:
            symplectic_predict(S, n, prm, 0.5 * dt)
        else:
            half_step(S, n, 0.5 * dt)
            boundary_density_half_step(S, n, prm, 0.5 * dt)
        if has_paddle:
            move_paddle(S, n, prm, pst, t + 0.5 * dt)
        finish_densities(S, n, prm)
        prepare_rates(S, n, prm, cstart)
        body_force_now(prm, t + 0.5 * dt)
        compute_rates_modern_once(S, n, prm, cstart, pairs)
        if has_paddle:
            work += dt * paddle_power(S, n)
        if integrator == SYMPLECTIC:
            symplectic_correct(S, n, prm, dt)
        elif pec:  # phi^{n+1} = phi^n + dt (rate at n+1/2), r with u^{n+1/2}
            pec_correct(S, n, prm, dt)
        else:
            half_step(S, n, 0.5 * dt)
            boundary_density_half_step(S, n, prm, 0.5 * dt)
            final_step(S, n)
            boundary_density_final(S, n, prm)
        if shifting:
            apply_shifting(S, n, prm, dt)
        t = t_stop if t + dt >= t_stop else t + dt
        step += 1
        taken += 1
        if damping:
            damp_velocity(S, n, prm, dt)
        if absorbing:
            absorb_step(S, prm, pst, cstart, t, dt)
        if has_paddle:
            move_paddle(S, n, prm, pst, t)
        finish_densities(S, n, prm)
        status, bad, now_retired, dev = retire_out_of_range(S, n, prm, t, record, count)
        retired += now_retired
        dev_max = max(dev_max, dev)
        if status != OK:
            break
    return t, step, taken, status, bad, retired, dt_smallest, swapped, work, dev_max

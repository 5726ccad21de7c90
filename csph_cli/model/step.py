"""Predictor-corrector time stepping, eqs. (13)-(17), and the compiled loop between outputs."""

import math

from .absorption import absorb_step
from .cells import bin_particles, permute_carried
from .damping import damp_velocity
from .eos import equation_of_state
from .forcing import body_force_now
from .jit import parallel, prange, serial
from .paddle import move_paddle
from .params import (
    ABS_GAIN,
    CFL,
    DAMP_RATE,
    DT_MIN,
    PAD_TYPE,
    PADDLE_NONE,
    PERIOD,
    RHO_REF,
    RHO_TOL,
    SHEPARD_EVERY,
    XMAX,
    XMIN,
    ZMAX,
    ZMIN,
)
from .rates import compute_rates
from .shepard import shepard_filter
from .state import (
    AX,
    AZ,
    DRHO,
    DT_BOUND,
    FLUID,
    KIND,
    N_CARRIED_PAPER,
    PADDLE_POWER,
    RETIRED,
    RHO,
    RHO0,
    U0,
    VX,
    VZ,
    W0,
    X0,
    Z0,
    U,
    W,
    X,
    Z,
)

# status codes of `advance`
OK, NON_FINITE, DENSITY, DT_COLLAPSE = 0, 1, 2, 3
STATUS_TEXT = {OK: "ok", NON_FINITE: "non-finite value", DENSITY: "density far from rho0",
               DT_COLLAPSE: "time step collapsed"}


@parallel
def save_start(S, n):
    """Keep phi^n of rho, u and r for both half steps."""
    for i in prange(n):
        S[X0, i], S[Z0, i] = S[X, i], S[Z, i]
        S[U0, i], S[W0, i] = S[U, i], S[W, i]
        S[RHO0, i] = S[RHO, i]


@parallel
def half_step(S, n, half_dt):
    """Eqs. (13) and (15): phi^{n+1/2} = phi^n + dt/2 (rate) for rho, u and r of the fluid."""
    for i in prange(n):
        if S[KIND, i] == FLUID:
            S[RHO, i] = S[RHO0, i] + half_dt * S[DRHO, i]
            S[U, i] = S[U0, i] + half_dt * S[AX, i]
            S[W, i] = S[W0, i] + half_dt * S[AZ, i]
            S[X, i] = S[X0, i] + half_dt * S[VX, i]
            S[Z, i] = S[Z0, i] + half_dt * S[VZ, i]


@parallel
def final_step(S, n):
    """Eq. (16): phi^{n+1} = 2 phi^{n+1/2} - phi^n for rho, u and r of the fluid."""
    for i in prange(n):
        if S[KIND, i] == FLUID:
            S[RHO, i] = 2.0 * S[RHO, i] - S[RHO0, i]
            S[U, i] = 2.0 * S[U, i] - S[U0, i]
            S[W, i] = 2.0 * S[W, i] - S[W0, i]
            S[X, i] = 2.0 * S[X, i] - S[X0, i]
            S[Z, i] = 2.0 * S[Z, i] - S[Z0, i]


@serial
def time_step(S, n, prm):
    """The CFL and force conditions: dt = CFL * min over fluid of the per-particle bound."""
    dt = math.inf
    for i in range(n):
        if S[KIND, i] == FLUID and S[DT_BOUND, i] < dt:
            dt = S[DT_BOUND, i]
    return prm[CFL] * dt


@serial
def paddle_power(S, n):
    """Power the paddle puts into the fluid now: sum of the PADDLE_POWER row over the fluid."""
    total = 0.0
    for i in range(n):
        if S[KIND, i] == FLUID:
            total += S[PADDLE_POWER, i]
    return total


@serial
def retire_and_watch(S, n, prm):
    """Retire fluid that left the domain box; report the first non-finite or over-dense particle.

    Returns (status, index of the offending particle or -1, number retired now, the largest
    |rho / rho0 - 1| of the fluid).
    """
    xmin, xmax, zmin, zmax = prm[XMIN], prm[XMAX], prm[ZMIN], prm[ZMAX]
    if prm[PERIOD] > 0.0:  # periodic in x: no end to leave by
        xmin, xmax = -math.inf, math.inf
    rho_ref, tol = prm[RHO_REF], prm[RHO_TOL]
    status, bad, retired = OK, -1, 0
    largest = 0.0
    for i in range(n):
        if S[KIND, i] != FLUID:
            continue
        x, z, rho = S[X, i], S[Z, i], S[RHO, i]
        if not (math.isfinite(x) and math.isfinite(z) and math.isfinite(rho)
                and math.isfinite(S[U, i]) and math.isfinite(S[W, i])):
            if status == OK:
                status, bad = NON_FINITE, i
            continue
        if x < xmin or x > xmax or z < zmin or z > zmax:
            S[KIND, i] = RETIRED
            S[U, i], S[W, i] = 0.0, 0.0
            retired += 1
            continue
        dev = abs(rho / rho_ref - 1.0)
        largest = max(largest, dev)
        if status == OK and dev > tol:
            status, bad = DENSITY, i
    return status, bad, retired, largest


@serial
def advance(S, S2, prm, pst, cstart, cell_of, cursor, order, t, t_stop, step, max_steps):
    """Run whole predictor-corrector steps from t until t_stop or max_steps, in compiled code.

    The last step is shortened to land exactly on t_stop (so outputs are evenly sampled).
    Particles are sorted by cell at the start of every step; the cell list serves both rate
    evaluations of that step (they move far less than a cell in dt / 2). Returns (t, step,
    steps taken, status, offending particle, particles retired, smallest CFL dt, S is in S2,
    work done by the paddle on the fluid, largest |rho / rho0 - 1|). Both buffers are swapped
    each sort; the flag says which one holds the state.
    """
    n = S.shape[1]
    has_paddle = prm[PAD_TYPE] != PADDLE_NONE
    absorbing = has_paddle and prm[ABS_GAIN] > 0.0  # geometry.wavemaker.absorption: active
    damping = prm[DAMP_RATE] > 0.0  # geometry.damping_zone
    shepard_every = int(prm[SHEPARD_EVERY])
    taken, retired, swapped = 0, 0, False
    dt_smallest = math.inf
    status, bad = OK, -1
    work, dev_max = 0.0, 0.0
    while t < t_stop and taken < max_steps:
        bin_particles(S, n, prm, cell_of, cursor, cstart, order)
        permute_carried(S, S2, order, n, N_CARRIED_PAPER)
        S, S2 = S2, S
        swapped = not swapped
        if shepard_every > 0 and step > 0 and step % shepard_every == 0:
            shepard_filter(S, n, prm, cstart)
            equation_of_state(S, n, prm)
        body_force_now(prm, t)
        compute_rates(S, n, prm, cstart)
        dt = time_step(S, n, prm)
        dt_smallest = min(dt_smallest, dt)
        if not dt >= prm[DT_MIN]:
            status, bad = DT_COLLAPSE, -1
            break
        if t + dt > t_stop:
            dt = t_stop - t
        save_start(S, n)
        half_step(S, n, 0.5 * dt)
        if has_paddle:
            move_paddle(S, n, prm, pst, t + 0.5 * dt)
        equation_of_state(S, n, prm)
        body_force_now(prm, t + 0.5 * dt)
        compute_rates(S, n, prm, cstart)
        if has_paddle:  # midpoint rule, like the step itself
            work += dt * paddle_power(S, n)
        half_step(S, n, 0.5 * dt)
        final_step(S, n)
        t = t_stop if t + dt >= t_stop else t + dt
        step += 1
        taken += 1
        if damping:
            damp_velocity(S, n, prm, dt)
        if absorbing:
            absorb_step(S, prm, pst, cstart, t, dt)
        if has_paddle:
            move_paddle(S, n, prm, pst, t)
        equation_of_state(S, n, prm)
        status, bad, now_retired, dev = retire_and_watch(S, n, prm)
        retired += now_retired
        dev_max = max(dev_max, dev)
        if status != OK:
            break
    return t, step, taken, status, bad, retired, dt_smallest, swapped, work, dev_max

"""Tait equation of state, eq. (9), and the sound speed it implies."""

from .jit import kernel, parallel, prange
from .params import B_TAIT, C_REF, GAMMA, RHO_REF
from .state import FLUID, KIND, LAPSE, MASS, PR2, RETIRED, RHO, VOL, C, P


def tait_b(rho_ref: float, c_ref: float, gamma: float) -> float:
    """B = rho0 c_s^2 / gamma of eq. (9)."""
    return rho_ref * c_ref * c_ref / gamma


@kernel
def tait_powers(x, gamma):
    """x^gamma and x^((gamma - 1) / 2) for x = rho / rho0 (eq. 9): by products where gamma is 7,
    as the paper and every preset have it (a pow costs some 25 ns, as much as the rest of a
    particle's equation of state several times over), by pow otherwise."""
    if gamma == 7.0:
        x3 = x * x * x
        return x3 * x3 * x, x3
    return x ** gamma, x ** (0.5 * (gamma - 1.0))


@kernel
def tait_pressure(rho, rho_ref, b, gamma):
    """Eq. (9): p = B [(rho / rho0)^gamma - 1]."""
    return b * (tait_powers(rho / rho_ref, gamma)[0] - 1.0)


@kernel
def tait_sound_speed(rho, rho_ref, c_ref, gamma):
    """c = sqrt(dp/drho) of eq. (9) = c_s (rho / rho0)^((gamma - 1) / 2)."""
    return c_ref * tait_powers(rho / rho_ref, gamma)[1]


@kernel
def tait_state(rho, rho_ref, b, gamma, c_ref):
    """Eq. (9)'s pressure and its sound speed from one density, the powers taken once."""
    x_gamma, x_half = tait_powers(rho / rho_ref, gamma)
    return b * (x_gamma - 1.0), c_ref * x_half


@kernel
def state_from_density(S, i, rho_ref, b, gamma, c_ref):
    """Particle i's pressure (eq. 9), sound speed, p / rho^2, volume m / rho and lapse
    rho / (B + p) from its density: what the modern gather reads per neighbour (divisions per
    particle, not per pair)."""
    rho = S[RHO, i]
    p, S[C, i] = tait_state(rho, rho_ref, b, gamma, c_ref)
    S[P, i] = p
    S[PR2, i] = p / (rho * rho)
    S[VOL, i] = S[MASS, i] / rho
    S[LAPSE, i] = rho / (b + p)


def tait_density(p, rho_ref: float, b: float, gamma: float):
    """Eq. (9) inverted: the density that gives pressure p (hydrostatic start)."""
    return rho_ref * (1.0 + p / b) ** (1.0 / gamma)


@parallel
def equation_of_state(S, n, prm):
    """Eq. (9) and (14), (17): pressure and sound speed of every fluid particle from its density."""
    rho_ref, b, gamma, c_ref = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], prm[C_REF]
    for i in prange(n):
        if S[KIND, i] == FLUID:
            S[P, i], S[C, i] = tait_state(S[RHO, i], rho_ref, b, gamma, c_ref)




@parallel
def equation_of_state_all(S, n, prm):
    """Eq. (9) for fluid and boundary particles alike: dynamic boundaries take their pressure
    from their density too (Crespo et al. 2007); with p / rho^2 and m / rho (state_from_density)."""
    rho_ref, b, gamma, c_ref = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], prm[C_REF]
    for i in prange(n):
        if S[KIND, i] != RETIRED:
            state_from_density(S, i, rho_ref, b, gamma, c_ref)

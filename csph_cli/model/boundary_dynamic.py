"""Dynamic boundary particles (Crespo, Gomez-Gesteira & Dalrymple 2007): several layers of
particles along walls and paddle whose density evolves by continuity from the fluid around them
and whose pressure comes from the equation of state; the fluid sees them as particles in its
continuity and momentum sums (model/rates_modern.py)."""

from .eos import state_from_density
from .jit import parallel, prange
from .params import B_TAIT, C_REF, GAMMA, RHO_REF
from .state import FIXED, KIND, PADDLE, RHO


@parallel
def clamp_boundary_density(S, n, prm):
    """A boundary particle's density never falls below rho0: a boundary under tension would
    pull the fluid into the wall (as DualSPHysics does)."""
    rho_ref = prm[RHO_REF]
    for i in prange(n):
        k = S[KIND, i]
        if (k == FIXED or k == PADDLE) and S[RHO, i] < rho_ref:
            S[RHO, i] = rho_ref


@parallel
def boundary_state(S, n, prm):
    """Boundary particles only: density clamped at rho0 as above, then pressure, sound speed,
    p / rho^2 and volume; after mDBC has set boundary densities, where the fluid's are current
    and a pass over every particle (equation_of_state_all) would redo them."""
    rho_ref, b, gamma, c_ref = prm[RHO_REF], prm[B_TAIT], prm[GAMMA], prm[C_REF]
    for i in prange(n):
        k = S[KIND, i]
        if k == FIXED or k == PADDLE:
            if S[RHO, i] < rho_ref:
                S[RHO, i] = rho_ref
            state_from_density(S, i, rho_ref, b, gamma, c_ref)

"""Particle state: one float64 array of shape (NFIELDS, N), a row per field (structure of arrays).

Rows are addressed by the integer constants below, so a kernel takes one array instead of
thirty; each row is contiguous. Rows up to `N_CARRIED` travel with a particle when the arrays are
reordered by cell; the rest are scratch (rates, the values at the start of a step), rewritten
every step.
"""

import numpy as np

# kinds (stored as float64 in the KIND row, exact small integers)
FLUID = 0
FIXED = 1
PADDLE = 2
RETIRED = 3

# carried rows: the paper's scheme carries the first 12; boundary normals (NX, NZ pointing into
# the fluid; NXR, NZR at rest) and the distance from a boundary particle to the wall face (WD)
# travel too where a boundary model needs them
X, Z, U, W, RHO, P, MASS, KIND, ID, C, XR, ZR = range(12)
N_CARRIED_PAPER = 12
NX, NZ, NXR, NZR, WD = range(12, 17)
# p / rho^2 and m / rho, which the modern gather reads per neighbour instead of dividing per pair,
# and rho / (B + p) = gamma / c^2, g times which is still water's relative density gradient at
# this density (Fourtakas' diffusion, mDBC's ghosts); written with the pressure, so they travel
# with it
PR2, VOL, LAPSE = range(17, 20)
N_CARRIED = 20
# scratch rows: values at time n, rates, per-particle time-step bound, power the paddle
# puts into the particle; the renormalised density gradient (Antuono's diffusion), the
# concentration gradient and the divergence of position (shifting, free-surface detection)
X0, Z0, U0, W0, RHO0 = range(20, 25)
DRHO, AX, AZ, VX, VZ, DT_BOUND, PADDLE_POWER = range(25, 32)
GRX, GRZ, CGX, CGZ, DIVR = range(32, 37)
# the velocity an mDBC particle shows the laminar term under `mdbc_velocity: no_slip` (its
# ghost node's mirrored, so that the water's velocity goes to the wall's at the wall's face) or
# `free_slip` (the ghost's, its normal part mirrored: no shear at the face)
UV, WV = range(37, 39)
# the sub-particle-scale stress over the density, tau / rho (xx, xz, zz), of `laminar_sps`
TXX, TXZ, TZZ = range(39, 42)
# an mDBC particle's wetness: the water's kernel sum at its ghost node (mdbc_density), about
# 1/2 where the ghost stands at the water's surface
WET = 42
NFIELDS = 43


def new_state(n: int) -> np.ndarray:
    """An (NFIELDS, n) state, zeroed."""
    return np.zeros((NFIELDS, n), dtype=np.float64)

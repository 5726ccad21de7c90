"""Scalar parameters of a run, packed into one float64 array that every kernel takes.

Names are the integer indices below; `pack` builds the array from keyword values so that the
numba code never sees a Python object.
"""

import numpy as np

(H, SIGMA, RHO_REF, B_TAIT, GAMMA, C_REF, ALPHA, BETA, ETA2, XSPH, LJ_D, LJ_R0, LJ_N1, LJ_N2,
 GX, GZ, CFL, CELL, XMIN, ZMIN, NCX, NCZ, XMAX, ZMAX, RHO_TOL, DT_MIN, SHEPARD_EVERY,
 PAD_TYPE, PAD_X, PAD_HZ, PAD_ARM, PAD_AMP, PAD_OMEGA, PAD_RAMP, CELL_REACH, DELTA) = range(36)
NPARAMS = 36

PADDLE_NONE, PADDLE_FLAP, PADDLE_PISTON = 0, 1, 2

_NAMES = {name: value for name, value in globals().items()
          if name.isupper() and isinstance(value, int) and not name.startswith(("N", "PADDLE_"))}
_NAMES.update(NCX=NCX, NCZ=NCZ)


def pack(**values: float) -> np.ndarray:
    """A parameter array from keyword values named as the index constants (lower or upper case)."""
    prm = np.zeros(NPARAMS, dtype=np.float64)
    for key, value in values.items():
        name = key.upper()
        if name not in _NAMES:
            raise KeyError(f"unknown model parameter {key!r}")
        prm[_NAMES[name]] = value
    return prm

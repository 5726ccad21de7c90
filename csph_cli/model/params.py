"""Scalar parameters of a run, packed into one float64 array that every kernel takes.

Names are the integer indices below; `pack` builds the array from keyword values so that the
numba code never sees a Python object. They are constants of the run (the relaxed start sets
the damping zone's for its own span); what changes from step to step, the active absorber's
correction and filter, is the paddle's state, an array of its own (paddle_state.py).
"""

import numpy as np

(H, SIGMA, RHO_REF, B_TAIT, GAMMA, C_REF, ALPHA, BETA, R2_SOFTENING, XSPH, LJ_D, LJ_R0, LJ_N1,
 LJ_N2, GX, GZ, CFL, CELL, XMIN, ZMIN, NCX, NCZ, XMAX, ZMAX, RHO_TOL, DT_MIN, SHEPARD_EVERY,
 PAD_TYPE, PAD_X, PAD_HZ, PAD_ARM, PAD_AMP, PAD_OMEGA, PAD_RAMP, CELL_REACH, DELTA,
 PAD_DIR, KERNEL, SIGMA_K, DIFFUSION, VISCOSITY, NU, BOUNDARY, SHIFT_A, SHIFT_SURFACE, RHO_LO,
 RHO_HI, OUT_OF_RANGE, WALL_VISC,
 ABS_GAIN, ABS_OFFSET, ABS_DELAY, ABS_COS, ABS_Q, ABS_TAU, ABS_LIMIT, ABS_SWL, ABS_SCAN_FROM,
 DAMP_A, DAMP_B, DAMP_RATE, SHEPARD_HYDRO, MDBC_PADDLE, GUARD_R0) = range(64)
NPARAMS = 64

PADDLE_NONE, PADDLE_FLAP, PADDLE_PISTON = 0, 1, 2
# codes of the modern scheme's options (model/rates_modern.py, loop_modern.py); the paper's
# scheme ignores them
KERNEL_CUBIC, KERNEL_WENDLAND = 0, 1
DIFFUSION_NONE, DIFFUSION_MOLTENI, DIFFUSION_ANTUONO, DIFFUSION_FOURTAKAS = 0, 1, 2, 3
VISCOSITY_ARTIFICIAL, VISCOSITY_LAMINAR = 0, 1
BOUNDARY_LJ, BOUNDARY_DYNAMIC, BOUNDARY_MDBC = 0, 1, 2
OUT_STOP, OUT_RETIRE = 0, 1

_CODES = ("PADDLE_", "KERNEL_", "DIFFUSION_", "VISCOSITY_", "BOUNDARY_", "OUT_STOP", "OUT_RETIRE")
_NAMES = {name: value for name, value in globals().items()
          if name.isupper() and isinstance(value, int) and not name.startswith(("N", *_CODES))}
_NAMES.update(NCX=NCX, NCZ=NCZ, NU=NU)


def pack(**values: float) -> np.ndarray:
    """A parameter array from keyword values named as the index constants (lower or upper case)."""
    prm = np.zeros(NPARAMS, dtype=np.float64)
    for key, value in values.items():
        name = key.upper()
        if name not in _NAMES:
            raise KeyError(f"unknown model parameter {key!r}")
        prm[_NAMES[name]] = value
    return prm

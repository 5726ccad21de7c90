"""Scalar parameters of a run, packed into one float64 array that every kernel takes.

Names are the integer indices below; `pack` builds the array from keyword values so that the
numba code never sees a Python object. The first indices are the run's own constants (its
spacing, box, gravity, paddle motion, absorber, damping zone and, periodic in x, the period);
the rest, and the codes of every choice (BOUNDARY_MDBC, KERNEL_WENDLAND, ...), come from the
ingredient table (csph_cli/ingredients.py), which says what fills each. All are constants of
the run but three: the relaxed start sets the damping zone's for its own span, under `forcing`
the loop sets GX, the horizontal body force, before each rate evaluation, and THREADS, the
threads the loops share their work among (sharing.py; 0 counts as 1), is set before each
advance; no result depends on it. What
changes from step to step, the active absorber's correction and filter, is the paddle's
state, an array of its own (paddle_state.py).
"""

import numpy as np

from ..ingredients import choice_codes, parameter_names

(H, SIGMA, SIGMA_K, RHO_REF, B_TAIT, C_REF, R2_SOFTENING, LJ_R0, GX, GZ, CELL, CELL_REACH,
 XMIN, ZMIN, NCX, NCZ, XMAX, ZMAX, DT_MIN,
 PAD_TYPE, PAD_X, PAD_HZ, PAD_ARM, PAD_AMP, PAD_OMEGA, PAD_RAMP, PAD_DIR,
 ABS_GAIN, ABS_OFFSET, ABS_DELAY, ABS_COS, ABS_Q, ABS_TAU, ABS_LIMIT, ABS_SWL, ABS_SCAN_FROM,
 DAMP_A, DAMP_B, DAMP_RATE, PERIOD, FORCE_AMP, FORCE_OMEGA, THREADS) = range(43)
RUN_NAMES = tuple(name for name, value in sorted(
    ((k, v) for k, v in globals().items() if k.isupper() and isinstance(v, int)),
    key=lambda kv: kv[1]))
INGREDIENT_NAMES = parameter_names()
NAMES = RUN_NAMES + INGREDIENT_NAMES
# the ingredients' indices (KERNEL, BOUNDARY, GUARD_R0, ...) follow the run's, in table order
globals().update({name: len(RUN_NAMES) + i for i, name in enumerate(INGREDIENT_NAMES)})
NPARAMS = len(NAMES)

PADDLE_NONE, PADDLE_FLAP, PADDLE_PISTON = 0, 1, 2
# a choice's code is its index among the words the table allows (BOUNDARY_LENNARD_JONES = 0,
# BOUNDARY_DYNAMIC = 1, BOUNDARY_MDBC = 2, ...); the paper's loop ignores them
globals().update(choice_codes())

_INDEX = {name: i for i, name in enumerate(NAMES)}


def pack(**values: float) -> np.ndarray:
    """A parameter array from keyword values named as the index constants (lower or upper case)."""
    prm = np.zeros(NPARAMS, dtype=np.float64)
    for key, value in values.items():
        name = key.upper()
        if name not in _INDEX:
            raise KeyError(f"unknown model parameter {key!r}")
        prm[_INDEX[name]] = value
    return prm

"""The paddle's evolving state: one float64 array of NSTATE values beside the parameters, which
the stepping loops carry, the active absorber (absorption.py) writes every step, and the
checkpoint saves.

CORRECTION_X, CORRECTION_U, CORRECTION_T: the absorber's correction to the prescribed excursion,
X_c(t) = CORRECTION_X + CORRECTION_U (t - CORRECTION_T), zero without absorption; BANDPASS_X1,
BANDPASS_X2: its band-pass filter's two states; RETURN_MEAN, RETURN_MEAN_STARTED: the slow mean
of what came back, taken out before the filter, and whether it has started; RETURN_TREND: the
slow mean of what is left after it (the second stage, which takes out a steady creep too).
"""

import numpy as np

(CORRECTION_X, CORRECTION_U, CORRECTION_T, BANDPASS_X1, BANDPASS_X2, RETURN_MEAN,
 RETURN_MEAN_STARTED, RETURN_TREND) = range(8)
NSTATE = 8


def new_paddle_state() -> np.ndarray:
    """A paddle at rest on its prescribed motion: no correction, the filter empty."""
    return np.zeros(NSTATE, dtype=np.float64)

"""Numerical casualties: fluid particles whose density leaves the band [RHO_LO, RHO_HI] (or whose
values are no longer finite). With `out_of_range: retire` they are taken out of the run and
recorded (id, time, place, density) instead of stopping it, as DualSPHysics does with its
700-1300 kg/m3 band; with `stop` the first one stops the run."""

import math

import numpy as np

from .jit import serial
from .params import (
    OUT_OF_RANGE,
    OUT_OF_RANGE_RETIRE,
    PERIOD,
    RHO_HI,
    RHO_LO,
    RHO_REF,
    XMAX,
    XMIN,
    ZMAX,
    ZMIN,
)
from .state import FLUID, ID, KIND, RETIRED, RHO, U, W, X, Z

CAPACITY = 4096  # casualties kept per chunk; the count goes on past it
FIELDS = 5  # id, t, x, z, rho
OK, NON_FINITE, DENSITY = 0, 1, 2


def casualty_buffer() -> tuple[np.ndarray, np.ndarray]:
    """The (CAPACITY, FIELDS) record and its counter, made once per run."""
    return np.zeros((CAPACITY, FIELDS)), np.zeros(1, dtype=np.int64)


@serial
def retire_out_of_range(S, n, prm, t, record, count):
    """Retire fluid that left the domain box, and judge each particle against the density band.

    Returns (status, index of the offending particle or -1, retired for leaving the box, largest
    |rho / rho0 - 1| of the fluid kept). In retire mode casualties are retired and written to
    `record` (count[0] grows), and the status stays OK.
    """
    xmin, xmax, zmin, zmax = prm[XMIN], prm[XMAX], prm[ZMIN], prm[ZMAX]
    if prm[PERIOD] > 0.0:  # periodic in x: no end to leave by
        xmin, xmax = -math.inf, math.inf
    rho_ref, lo, hi = prm[RHO_REF], prm[RHO_LO], prm[RHO_HI]
    retire = int(prm[OUT_OF_RANGE]) == OUT_OF_RANGE_RETIRE
    status, bad, left = OK, -1, 0
    largest = 0.0
    for i in range(n):
        if S[KIND, i] != FLUID:
            continue
        x, z, rho = S[X, i], S[Z, i], S[RHO, i]
        finite = (math.isfinite(x) and math.isfinite(z) and math.isfinite(rho)
                  and math.isfinite(S[U, i]) and math.isfinite(S[W, i]))
        if finite and (x < xmin or x > xmax or z < zmin or z > zmax):
            S[KIND, i] = RETIRED
            S[U, i], S[W, i] = 0.0, 0.0
            left += 1
            continue
        if finite and lo <= rho <= hi:
            largest = max(largest, abs(rho / rho_ref - 1.0))
            continue
        if retire:
            k = count[0]
            if k < record.shape[0]:
                record[k, 0], record[k, 1], record[k, 2] = S[ID, i], t, x
                record[k, 3], record[k, 4] = z, rho
            count[0] = k + 1
            S[KIND, i] = RETIRED
            S[U, i], S[W, i] = 0.0, 0.0
        elif status == OK:
            status, bad = (DENSITY if finite else NON_FINITE), i
    return status, bad, left, largest

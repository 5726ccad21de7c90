"""The one place where numba's compilation flags live."""

import numba

# fastmath is left off: float64 results must match the brute-force oracle to round-off and be
# reproducible between serial and parallel runs.
kernel = numba.njit(cache=True, inline="always")
serial = numba.njit(cache=True)
parallel = numba.njit(cache=True, parallel=True)
prange = numba.prange

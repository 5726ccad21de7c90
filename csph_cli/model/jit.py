"""The one place where numba's compilation flags live.

numba's on-disk cache checks only the source file of each function, not of the functions it
calls: after an edit to `rates.py`, a cached `step.advance` would keep running the old rates.
So the cache lives in a folder keyed by a hash of every source file of this package's model
layer and of the ingredient table (whose choice codes the kernels compile in); any edit there
starts a fresh cache.
"""

import hashlib
import os
from pathlib import Path

import numba


def _model_source_hash() -> str:
    digest = hashlib.sha256()
    here = Path(__file__).parent
    for path in [*sorted(here.glob("*.py")), here.parent / "ingredients.py"]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


_base = os.environ.get("NUMBA_CACHE_DIR") or str(Path.home() / ".cache" / "csph" / "numba")
numba.config.CACHE_DIR = str(Path(_base) / _model_source_hash())

# fastmath is left off: float64 results must match the brute-force oracle to round-off and be
# reproducible between serial and parallel runs. error_model="numpy": a float division by zero
# gives IEEE inf or nan, which the run's stability watch diagnoses as any other blow-up, instead
# of numba's check at every division and an exception from inside the compiled loop; the
# arithmetic is the same.
_flags = {"cache": True, "error_model": "numpy"}
kernel = numba.njit(**_flags, inline="always")
serial = numba.njit(**_flags)
parallel = numba.njit(**_flags, parallel=True)
prange = numba.prange

"""Diagnostic: `csph validate propagation` with the flap's stroke set for another wave height.

A validation fixes its scene, so this is not a `csph validate` option: it runs the same 12 m
flume, windows and report (linear theory of the same windows included) with HEIGHT changed.
Used in docs/fidelity.md (section 1, "Against linear theory of the same windows") to ask
whether the loss is linear in the wave: run from the repository root,

    NUMBA_NUM_THREADS=1 .venv/bin/python docs/scripts/propagation_height.py 0.045 0.03 OUT
"""

import sys
from pathlib import Path

from csph_cli.workflows.validate import propagation


def main() -> None:
    height, spacing, out = float(sys.argv[1]), float(sys.argv[2]), Path(sys.argv[3])
    propagation.HEIGHT = height  # read when the case is built and when it is measured
    propagation.run_propagation(out, spacing=spacing, sph={"scheme": "modern"})


if __name__ == "__main__":
    main()

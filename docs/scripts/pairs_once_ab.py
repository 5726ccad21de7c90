"""The modern preset's gather with its fluid pairs taken once each (model/pairs_once.py)
against the gather that takes each pair from both sides, in one process on the same state,
alternated (docs/developer/performance.md). Usage:
    .venv/bin/python docs/scripts/pairs_once_ab.py THREADS
"""
import sys

import numba
import numpy as np

from csph_cli.model.pairs_once import ACC_ROWS
from csph_cli.model.rates_modern import compute_rates_modern, compute_rates_modern_once
from csph_cli.workflows import bench


def one_size(size: int, reps: int, threads: int) -> None:
    model = bench.settled_model(size)
    S, prm, cstart, n = model.S, model.prm, model.cstart, model.n
    pairs = np.zeros((n, ACC_ROWS))
    both, once = bench.alternated_medians(
        {"both sides": lambda: compute_rates_modern(S, n, prm, cstart),
         "once": lambda: compute_rates_modern_once(S, n, prm, cstart, pairs)}, reps).values()
    print(f"threads {threads}, {n} particles: both sides {both * 1e3:.2f} ms, once "
          f"{once * 1e3:.2f} ms, {both / once:.3f}x")


def main(threads: int) -> None:
    numba.set_num_threads(threads)
    for size, reps in ((20000, 40), (100000, 12)):
        one_size(size, reps, threads)


if __name__ == "__main__":
    main(int(sys.argv[1]))

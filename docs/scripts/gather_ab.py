"""The modern gather with the preset's options compiled in against its general loops, in one
process on the same state, alternated (docs/developer/performance.md). Usage:
    .venv/bin/python docs/scripts/gather_ab.py THREADS
"""
import sys

import numba

from csph_cli.model.rates_modern import compute_rates_modern_paths
from csph_cli.workflows import bench


def one_size(size: int, reps: int, threads: int) -> None:
    model = bench.settled_model(size)
    S, prm, cstart, n = model.S, model.prm, model.cstart, model.n
    fast, general = bench.alternated_medians(
        {specialise: (lambda s=specialise: compute_rates_modern_paths(S, n, prm, cstart, s))
         for specialise in (True, False)}, reps).values()
    print(f"threads {threads}, {n} particles: the preset's loops {fast * 1e3:.2f} ms, "
          f"the general loops {general * 1e3:.2f} ms, {general / fast:.3f}x")


def main(threads: int) -> None:
    numba.set_num_threads(threads)
    for size, reps in ((20000, 40), (100000, 12)):
        one_size(size, reps, threads)


if __name__ == "__main__":
    main(int(sys.argv[1]))

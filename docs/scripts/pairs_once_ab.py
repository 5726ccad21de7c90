"""The modern preset's gather with its fluid pairs taken once each (model/pairs_once.py)
against the gather that takes each pair from both sides, in one process on the same state,
alternated (docs/developer/performance.md). Usage:
    .venv/bin/python docs/scripts/pairs_once_ab.py THREADS
"""
import math
import statistics
import sys
import time

import numba
import numpy as np

from csph_cli.model.loop_modern import prepare_rates
from csph_cli.model.pairs_once import ACC_ROWS
from csph_cli.model.rates_modern import compute_rates_modern, compute_rates_modern_once
from csph_cli.workflows import bench


def one_size(size: int, reps: int, threads: int) -> None:
    model = bench.build(size)
    model.advance(math.inf, 20)
    S, prm, cstart, n = model.S, model.prm, model.cstart, model.n
    prepare_rates(S, n, prm, cstart)
    pairs = np.zeros((n, ACC_ROWS))
    runs = {"both sides": lambda: compute_rates_modern(S, n, prm, cstart),
            "once": lambda: compute_rates_modern_once(S, n, prm, cstart, pairs)}
    for f in runs.values():  # compiled and warm
        f()
    times = {name: [] for name in runs}
    for i in range(reps):
        for name in (list(runs) if i % 2 else list(runs)[::-1]):
            t0 = time.perf_counter()
            runs[name]()
            times[name].append(time.perf_counter() - t0)
    both, once = (statistics.median(times[k]) for k in runs)
    print(f"threads {threads}, {n} particles: both sides {both * 1e3:.2f} ms, once "
          f"{once * 1e3:.2f} ms, {both / once:.3f}x")


def main(threads: int) -> None:
    numba.set_num_threads(threads)
    for size, reps in ((20000, 40), (100000, 12)):
        one_size(size, reps, threads)


if __name__ == "__main__":
    main(int(sys.argv[1]))

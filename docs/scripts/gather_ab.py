"""The modern gather with the preset's options compiled in against its general loops, in one
process on the same state, alternated (docs/developer/performance.md). Usage:
    .venv/bin/python docs/scripts/gather_ab.py THREADS
"""
import math
import statistics
import sys
import time

import numba

from csph_cli.model.loop_modern import prepare_rates
from csph_cli.model.rates_modern import compute_rates_modern_paths
from csph_cli.workflows import bench


def main(threads: int) -> None:
    numba.set_num_threads(threads)
    for size, reps in ((20000, 40), (100000, 12)):
        model = bench.build(size)
        model.advance(math.inf, 20)
        S, prm, cstart = model.S, model.prm, model.cstart
        prepare_rates(S, model.n, prm, cstart)
        times = {True: [], False: []}
        for specialise in (True, False):  # compiled and warm
            compute_rates_modern_paths(S, model.n, prm, cstart, specialise)
        for i in range(reps):
            for specialise in ((True, False) if i % 2 else (False, True)):
                t0 = time.perf_counter()
                compute_rates_modern_paths(S, model.n, prm, cstart, specialise)
                times[specialise].append(time.perf_counter() - t0)
        fast, general = statistics.median(times[True]), statistics.median(times[False])
        print(f"threads {threads}, {model.n} particles: the preset's loops {fast * 1e3:.2f} ms, "
              f"the general loops {general * 1e3:.2f} ms, {general / fast:.3f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]))

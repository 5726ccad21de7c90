"""`csph bench`: particle-steps per second of a scheme on a fixed dam-break scene.

Particle-steps per second = (fluid + boundary particles) x steps / wall second, the figure
DualSPHysics and SPHysics report. A step of the paper's predictor-corrector evaluates the rates
twice. Phase split: the same steps replayed phase by phase (cell sort, rates, integration), each
timed on its own; "other" is what the fused loop spends beyond their sum.
"""

import json
import math
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numba

from ..case import case_from_dict
from ..model.cells import bin_particles, count_pairs, permute_carried
from ..model.eos import equation_of_state
from ..model.loop_modern import finish_densities, prepare_rates
from ..model.rates import compute_rates
from ..model.rates_modern import compute_rates_modern_once
from ..model.state import N_CARRIED, N_CARRIED_PAPER
from ..model.step import final_step, half_step, save_start, time_step
from ..model.symplectic import (
    boundary_density_final,
    boundary_density_half_step,
    symplectic_correct,
    symplectic_predict,
)
from ..run.assemble import build_model
from ..scene import build_scene

TANK_LENGTH, TANK_HEIGHT, COLUMN_WIDTH, COLUMN_HEIGHT = 4.0, 2.5, 1.0, 2.0
PARTICLE_STEPS_PER_SIZE = 2e7
# floating-point operations of one fluid-fluid pair of each scheme's gather, counted from the
# code (a division and a square root count one each; docs/developer/performance.md lists them)
FLOPS_PER_PAIR = {"paper": 62, "modern": 71}


@numba.njit(fastmath=True, cache=True)
def _fma_loop(y, reps):
    a, b = 0.999999, 1e-7
    for _ in range(reps):
        for i in range(y.size):
            y[i] = y[i] * a + b
    return y[0]


@numba.njit(cache=True)
def _copy_loop(src, dst, reps):
    for _ in range(reps):
        for i in range(src.size):
            dst[i] = src[i]
    return dst[0]


def core_peak() -> dict:
    """This core's measured limits, one thread: the flop rate of a multiply-add loop over an
    array in the first-level cache (vectorised; fastmath lets it fuse), and the bandwidth of a
    copy far larger than the caches (bytes read + written)."""
    import numpy as np

    y = np.ones(256)
    _fma_loop(y, 1)
    reps = 200_000
    t0 = time.perf_counter()
    _fma_loop(y, reps)
    flops = 2.0 * y.size * reps / (time.perf_counter() - t0)
    src, dst = np.ones(8_000_000), np.zeros(8_000_000)
    _copy_loop(src, dst, 1)
    t0 = time.perf_counter()
    _copy_loop(src, dst, 5)
    bandwidth = 2 * 8.0 * src.size * 5 / (time.perf_counter() - t0)
    return {"flops_per_s": flops, "copy_bytes_per_s": bandwidth}


def pairs_per_evaluation(model) -> tuple[float, float]:
    """(candidates, pairs within the support) that one rate evaluation's gather visits."""
    import numpy as np

    out = np.zeros((2, model.n))
    count_pairs(model.S, model.n, model.prm, model.cstart, out)
    return float(out[0].sum()), float(out[1].sum())


def dambreak_case(n_particles: int, scheme: str = "modern") -> dict:
    """A 1 x 2 m water column in a 4 x 2.5 m tank, spaced to hold about n_particles."""
    # fluid ~ W H / dx^2, boundary ~ (L + 2 T) / dx: solve the quadratic in 1/dx
    a, b = COLUMN_WIDTH * COLUMN_HEIGHT, TANK_LENGTH + 2 * TANK_HEIGHT
    inv = (-b + math.sqrt(b * b + 4 * a * n_particles)) / (2 * a)
    return {
        "name": f"bench_{n_particles}",
        "fluid": {"spacing": 1.0 / inv,
                  "blocks": [{"x": [0.0, COLUMN_WIDTH], "z": [0.0, COLUMN_HEIGHT]}]},
        "geometry": {"walls": [[[0.0, TANK_HEIGHT], [0.0, 0.0], [TANK_LENGTH, 0.0],
                                [TANK_LENGTH, TANK_HEIGHT]]]},
        "time": {"end": 10.0}, "sph": {"scheme": scheme},
    }


def build(n_particles: int, scheme: str = "modern"):
    case = case_from_dict(dambreak_case(n_particles, scheme), source="bench")
    return build_model(case, build_scene(case))


def settled_model(n_particles: int, steps: int = 20):
    """The bench's dam break after `steps` steps, with what the modern gather reads prepared:
    the state the A/B scripts of docs/scripts time their kernels on."""
    model = build(n_particles)
    model.advance(math.inf, steps)
    prepare_rates(model.S, model.n, model.prm, model.cstart)
    return model


def alternated_medians(runs: dict, reps: int) -> dict:
    """Median seconds of each callable in `runs` (name -> callable), each called once first so
    that it is compiled and warm, then over `reps` rounds in turn, the order reversed every
    other round so that a drift of the machine falls on all alike."""
    for f in runs.values():
        f()
    times = {name: [] for name in runs}
    for i in range(reps):
        for name in (list(runs) if i % 2 else list(runs)[::-1]):
            t0 = time.perf_counter()
            runs[name]()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(t) for name, t in times.items()}


def phase_split(model, steps: int) -> dict:
    """Seconds per step in each phase, replaying the step's kernels one by one."""
    if not model.physics.paper_loop:
        return phase_split_modern(model, steps)
    S, S2, prm, n = model.S, model.S2, model.prm, model.n
    cells = integrate = rates = 0.0
    for _ in range(steps):
        t0 = time.perf_counter()
        bin_particles(S, n, prm, model._cell_of, model._cursor, model.cstart, model._order)
        permute_carried(S, S2, model._order, n, N_CARRIED_PAPER)
        S, S2 = S2, S
        t1 = time.perf_counter()
        compute_rates(S, n, prm, model.cstart)
        t2 = time.perf_counter()
        dt = time_step(S, n, prm)
        save_start(S, n)
        half_step(S, n, 0.5 * dt)
        equation_of_state(S, n, prm)
        t3 = time.perf_counter()
        compute_rates(S, n, prm, model.cstart)
        t4 = time.perf_counter()
        half_step(S, n, 0.5 * dt)
        final_step(S, n)
        equation_of_state(S, n, prm)
        t5 = time.perf_counter()
        cells += t1 - t0
        rates += (t2 - t1) + (t4 - t3)
        integrate += (t3 - t2) + (t5 - t4)
    model.S, model.S2 = S, S2
    return {"cells": cells / steps, "rates": rates / steps, "integration": integrate / steps}


def phase_split_modern(model, steps: int) -> dict:
    """phase_split for the modern loop (loop_modern.advance_modern, step by step)."""
    S, S2, prm, n = model.S, model.S2, model.prm, model.n
    symplectic = model.physics.integrator == "symplectic"
    cells = integrate = rates = 0.0
    for _ in range(steps):
        t0 = time.perf_counter()
        bin_particles(S, n, prm, model._cell_of, model._cursor, model.cstart, model._order)
        permute_carried(S, S2, model._order, n, N_CARRIED)
        S, S2 = S2, S
        t1 = time.perf_counter()
        prepare_rates(S, n, prm, model.cstart)
        compute_rates_modern_once(S, n, prm, model.cstart, model._pairs)
        t2 = time.perf_counter()
        dt = time_step(S, n, prm)
        save_start(S, n)
        if symplectic:
            symplectic_predict(S, n, prm, 0.5 * dt)
        else:
            half_step(S, n, 0.5 * dt)
            boundary_density_half_step(S, n, prm, 0.5 * dt)
        finish_densities(S, n, prm)
        t3 = time.perf_counter()
        prepare_rates(S, n, prm, model.cstart)
        compute_rates_modern_once(S, n, prm, model.cstart, model._pairs)
        t4 = time.perf_counter()
        if symplectic:
            symplectic_correct(S, n, prm, dt)
        else:
            half_step(S, n, 0.5 * dt)
            boundary_density_half_step(S, n, prm, 0.5 * dt)
            final_step(S, n)
            boundary_density_final(S, n, prm)
        finish_densities(S, n, prm)
        t5 = time.perf_counter()
        cells += t1 - t0
        rates += (t2 - t1) + (t4 - t3)
        integrate += (t3 - t2) + (t5 - t4)
    model.S, model.S2 = S, S2
    return {"cells": cells / steps, "rates": rates / steps, "integration": integrate / steps}


def bench_size(n_particles: int, steps: int | None = None, scheme: str = "modern") -> dict:
    tracemalloc.start()
    model = build(n_particles, scheme)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    n = model.n
    steps = steps or max(20, int(PARTICLE_STEPS_PER_SIZE / n))
    model.advance(math.inf, 5)  # warm-up: compiled code loaded, caches warm
    t0 = time.perf_counter()
    result = model.advance(math.inf, steps)
    wall = time.perf_counter() - t0
    if not result.ok:
        raise RuntimeError(f"bench scene went unstable: {result.reason}")
    split = phase_split(model, max(5, steps // 10))
    replay = sum(split.values())
    per_step = wall / steps
    candidates, pairs = pairs_per_evaluation(model)
    evaluations = 1 if model.physics.integrator == "pec" else 2
    pairs_per_s = pairs * evaluations * steps / wall
    return {"particles": n, "n_fluid": model.n_fluid, "spacing": model.physics.spacing,
            "steps": steps, "wall_s": wall, "particle_steps_per_s": n * steps / wall,
            "seconds_per_step": per_step, "evaluations_per_step": evaluations,
            "candidates_per_evaluation": candidates, "pairs_per_evaluation": pairs,
            "pairs_per_s": pairs_per_s,
            "flops_per_s": pairs_per_s * FLOPS_PER_PAIR[scheme],
            # phases as fractions of the replayed step; the fused loop saves the call overheads
            "split_fraction": {k: v / replay for k, v in split.items()},
            "replay_over_fused": replay / per_step,
            "peak_bytes_per_particle": peak / n, "threads": numba.get_num_threads()}


def time_to_first_step(cache_dir: Path) -> float:
    """Seconds from a fresh interpreter to the end of the first step, with this numba cache."""
    code = ("import time; t0 = time.perf_counter(); from csph_cli.workflows.bench import build; "
            "m = build(2000); m.advance(1.0, 1); print(time.perf_counter() - t0)")
    env = {**__import__("os").environ, "NUMBA_CACHE_DIR": str(cache_dir)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True)
    return float(out.stdout.strip().splitlines()[-1])


def run_bench(sizes, threads=None, steps=None, json_file=None, echo=print,
              first_step=False, schemes=("modern",)) -> dict:
    """Bench each scheme and size at each thread count (default: 1 and all cores, plus the
    efficiency)."""
    counts = threads or sorted({1, numba.config.NUMBA_NUM_THREADS})
    echo(f"csph bench: dam break, scheme {', '.join(schemes)} (paper: 2 rate evaluations a "
         "step; modern: 1), float64")
    peak = core_peak()
    echo(f"this core, one thread: {peak['flops_per_s'] / 1e9:.1f} Gflop/s in a multiply-add "
         f"loop, {peak['copy_bytes_per_s'] / 1e9:.1f} GB/s in a copy")
    echo(f"{'scheme':>7} {'threads':>7} {'particles':>10} {'steps':>6} {'wall s':>8} "
         f"{'p-steps/s':>10} "
         f"{'ns/p-step':>9} {'cells':>6} {'rates':>6} {'integr':>6} {'B/part':>7} "
         f"{'pairs/s':>9} {'of peak':>7}")
    rows = []
    for scheme in schemes:
        for nt in counts:
            numba.set_num_threads(nt)
            for size in sizes:
                r = bench_size(size, steps, scheme)
                r["scheme"] = scheme
                rows.append(r)
                f = r["split_fraction"]
                echo(f"{scheme:>7} {nt:>7} {r['particles']:>10} {r['steps']:>6} "
                     f"{r['wall_s']:>8.2f} "
                     f"{r['particle_steps_per_s']:>10.3g} "
                     f"{1e9 / r['particle_steps_per_s']:>9.0f} "
                     f"{f['cells']:>6.1%} {f['rates']:>6.1%} {f['integration']:>6.1%} "
                     f"{r['peak_bytes_per_particle']:>7.0f} {r['pairs_per_s']:>9.3g} "
                     f"{r['flops_per_s'] / (nt * peak['flops_per_s']):>7.1%}")
    report = {"sizes": rows, "core_peak": peak, "flops_per_pair": FLOPS_PER_PAIR}
    if len(counts) > 1:
        report["parallel_efficiency"] = efficiency(rows, counts)
        for e in report["parallel_efficiency"]:
            echo(f"parallel efficiency, {e['scheme']}, {e['particles']} particles, "
                 f"{e['threads']} threads: "
                 f"{e['efficiency']:.0%} (speed-up {e['speedup']:.2f})")
    if first_step:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            cold = time_to_first_step(Path(tmp))
            cached = time_to_first_step(Path(tmp))
        report["first_step_s"] = {"cold": cold, "cached": cached}
        echo(f"time to first step: {cold:.1f} s cold (compiling), {cached:.1f} s cached")
    if json_file:
        Path(json_file).parent.mkdir(parents=True, exist_ok=True)
        Path(json_file).write_text(json.dumps(report, indent=2))
    return report


def efficiency(rows: list[dict], counts: list[int]) -> list[dict]:
    """Speed-up over one thread, divided by the thread count, per size."""
    base = {(r.get("scheme"), r["particles"]): r["particle_steps_per_s"] for r in rows
            if r["threads"] == 1}
    out = []
    for r in rows:
        key = (r.get("scheme"), r["particles"])
        if r["threads"] > 1 and key in base:
            speedup = r["particle_steps_per_s"] / base[key]
            out.append({"scheme": r.get("scheme"), "particles": r["particles"],
                        "threads": r["threads"], "speedup": speedup,
                        "efficiency": speedup / r["threads"]})
    return out

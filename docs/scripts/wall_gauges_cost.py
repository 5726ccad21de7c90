"""What the wall gauges cost a run: the Zhang flume of `csph validate zhang2001` (the preset,
its run-up wire, six wall-pressure transducers and the wall's force gauge), one sample of them
against one step, and the share of a step they take at the validation's sampling interval.

    .venv/bin/python docs/scripts/wall_gauges_cost.py --spacing 0.02 --threads 1

Prints the median seconds of a step and of one sample (alternated, docs/developer/
performance.md), the steps between samples at the run's time step, and the cost as a share
of the run's stepping. docs/verification/loads.md quotes it.
"""

import argparse
import tempfile
from pathlib import Path

import numba

from csph_cli.run.assemble import build_model
from csph_cli.run.wall_loads import WallLoads
from csph_cli.scene import build_scene
from csph_cli.workflows.bench import alternated_medians
from csph_cli.workflows.validate import zhang2001 as zh


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--warm", type=float, default=1.0, help="s of flow before timing")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        case, _ = zh.validation_case(args.spacing, Path(tmp), sph={"scheme": "modern"})
    scene = build_scene(case)
    model = build_model(case, scene)
    model.advance(args.warm, 10**9)
    walls = WallLoads(model, scene.wall_gauges, scene.still_level)
    steps = 20
    t0 = model.t

    def step():
        model.advance(1e9, steps)

    medians = alternated_medians({"step": step, "sample": walls.values}, args.reps)
    per_step = medians["step"] / steps
    dt = (model.t - t0) / (steps * (args.reps + 1))
    between = zh.SAMPLE_EVERY / dt
    print(f"dx {args.spacing:g}, {model.n} particles, {args.threads} thread(s), "
          f"{len(scene.wall_gauges)} wall gauges")
    print(f"a step {1e3 * per_step:.3f} ms; a sample {1e3 * medians['sample']:.3f} ms "
          f"({medians['sample'] / per_step:.3f} of a step)")
    print(f"sampled every {zh.SAMPLE_EVERY:g} s = {between:.0f} steps at dt {dt:.3g} s: "
          f"{100 * medians['sample'] / (between * per_step):.2f} % of the stepping")


if __name__ == "__main__":
    main()

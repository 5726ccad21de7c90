"""One run of a case, end to end: scene, model, outputs, time loop, summary."""

import json
import math
import os
import signal
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from .. import __version__
from ..case import Case, resolved_yaml
from ..case.schema import WALL_GAUGES
from ..model.model import Model
from ..output import FrameWriter, GaugeWriter, write_json, write_text
from ..scene import Scene, build_scene
from ..scene.layers import ROW_OFFSET
from .assemble import bed_layer_of, build_model
from .bed_layer import BedStreaming
from .checkpoint import Checkpoint, load_checkpoint
from .monitors import PaddleTrack, Progress, StreamingAverage
from .outputs import FrameOutput, GaugeOutput, write_frame
from .simulation import Simulation
from .wall_loads import WallLoads
from .watch import StabilityWatch

# exit codes of `csph run` (also in the README)
EXIT_OK, EXIT_BAD_CASE, EXIT_UNSTABLE, EXIT_FLUID_LOST, EXIT_INTERRUPTED = 0, 2, 3, 4, 130
# a run that lost this share of its fluid (through walls, behind the paddle, to its density
# range) ends as "fluid_lost", not "ok"; fluid that left over a wall top is not lost
LOST_LIMIT = 0.01


class SettleError(RuntimeError):
    """The relaxed start (fluid.settle) did not hold; str() is one line."""


@dataclass
class RunResult:
    summary: dict
    out_dir: Path
    model: Model
    scene: Scene

    @property
    def exit_code(self) -> int:
        status = self.summary["status"]
        codes = {"ok": EXIT_OK, "fluid_lost": EXIT_FLUID_LOST, "interrupted": EXIT_INTERRUPTED}
        return codes.get(status, EXIT_UNSTABLE)


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by a signal, its outputs and summary written: `result` is what it left."""

    def __init__(self, result: RunResult):
        super().__init__(f"interrupted at t = {result.summary['t_end']:.4g} s")
        self.result = result


def output_dir(case: Case) -> Path:
    return Path(case.output.dir) if case.output.dir else Path("runs") / case.name


def gauge_specs(case: Case) -> list[dict]:
    """Every gauge of the case, as GaugeWriter takes them."""
    if case.gauges is None:
        return []
    return [{"name": g.name, "kind": g.kind, "x": g.x, "z": g.z, "part": g.part,
             "about": g.about,
             "diameter": g.diameter if g.diameter is not None else case.fluid.spacing,
             **({"method": g.method} if g.kind == "surface" else {})}
            for g in case.gauges.points]


@contextmanager
def stop_on_signals(sim: Simulation):
    """SIGINT (Ctrl-C) and SIGTERM ask the run to stop after the chunk it is in: outputs are
    then closed cleanly, never cut in the middle of a write."""
    def handler(signum, frame):
        sim.stop_requested = True

    try:
        previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    except ValueError:  # not the main thread: leave the signals alone
        yield
        return
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


CHECKPOINT = "checkpoint.npz"


def streaming_grid(cell: float, scene: Scene) -> tuple[float, float]:
    """(cell side, lowest edge) of the steady-streaming grid: a whole number of the lattice's
    row pitch, at least two and the nearest to `cell`, with its edges half a pitch below the
    lowest fluid row and so between rows. A grid finer than two rows, or with edges on them,
    aliases the particle layout: near the bed, where the water barely moves up and down, a row
    on an edge falls into one cell or the next by a fraction of a millimetre, and the cell's
    mean then holds it or not from one run to the next."""
    pitch = float(scene.pitch[1])
    rows = max(2, math.floor(cell / pitch + 0.5))
    return rows * pitch, float(np.min(scene.fluid_z)) - 0.5 * pitch


def run_case(case: Case, out_dir: Path | None = None, progress: bool = True,
             console=None, resume: bool = False, scene: Scene | None = None,
             extra_callbacks: list | None = None) -> RunResult:
    """Build and run a case; writes only the outputs the case asks for, plus summary and case.

    resume: continue from `<out>/checkpoint.npz` (written by `output.checkpoint_every`).
    scene: the case's scene when the caller has already built it.
    A signal (SIGINT, SIGTERM) stops the run cleanly: its outputs and summary are written,
    then RunInterrupted (a KeyboardInterrupt) carries the result out, so that no caller
    measures half a run unawares; `csph run` reports it and exits 130.
    extra_callbacks: factories model -> callback, called once the model is built (a
    validation's own measurement); their callbacks run after the case's own.
    """
    out = Path(out_dir) if out_dir else output_dir(case)
    scene = scene or build_scene(case)
    model = build_model(case, scene)
    if resume and not (out / CHECKPOINT).exists():
        raise FileNotFoundError(f"{out / CHECKPOINT}: no checkpoint to resume from")
    settle = case.fluid.settle
    if settle is not None and not resume:  # a resumed run's state is the checkpoint's
        relaxed = model.settle(settle.time, settle.rate)
        if not relaxed.ok:
            raise SettleError(f"fluid.settle: the relaxed start stopped at t = {relaxed.t:.4g} s "
                              f"of {settle.time:g} ({relaxed.reason}); allowed: a scene that "
                              "holds still")
    out.mkdir(parents=True, exist_ok=True)
    case_text = resolved_yaml(case)
    write_text(out / "case.yaml", case_text)

    callbacks = []
    bed = bed_layer_of(case, scene)
    if bed is not None:  # first at an instant: the outputs see the band as nudged
        callbacks.append(BedStreaming(model, bed, out))
    frames = frame_cb = None
    if case.output.frames_every > 0:
        frames = FrameWriter(out)
        frame_cb = FrameOutput(frames, case.output.frames_every)
        callbacks.append(frame_cb)
    gauges = None
    if case.gauges is not None:
        specs = gauge_specs(case)
        dx = scene.spacing
        writer = GaugeWriter(out / "gauges.nc", specs, case_text,
                             attrs={"csph_version": __version__, "spacing": dx,
                                    "still_level": scene.still_level})
        points = [g for g in specs if g["kind"] not in WALL_GAUGES]
        walls = (WallLoads(model, scene.wall_gauges, scene.still_level) if scene.wall_gauges
                 else None)
        gauges = GaugeOutput(writer, points, model, case.gauges.every, scene.still_level,
                             [scene.bed_level(g["x"]) + dx for g in points], scene.box[3],
                             0.25 * dx, walls=walls)
        callbacks.append(gauges)
        if frame_cb is not None:  # the gauge file is rewritten with every frame
            frame_cb.after_write.append(gauges.flush)
    streaming = None
    if case.analysis is not None and case.analysis.steady_streaming is not None:
        cfg = case.analysis.steady_streaming
        dx = scene.spacing
        cell, z0 = streaming_grid(cfg.cell, scene)
        xmin, xmax, _, ztop = scene.box
        streaming = StreamingAverage(model, cfg.start, cfg.periods,
                                     case.geometry.wavemaker.period, cell,
                                     (xmin - 0.5 * dx, xmax, z0,
                                      scene.still_level + 0.5 * (ztop - scene.still_level)))
        callbacks.append(streaming)
    wm = case.geometry.wavemaker
    track = None
    if wm is not None and wm.absorption == "active":
        track = PaddleTrack(model, out / "paddle.csv", wm.period)
        callbacks.append(track)
    watch = StabilityWatch(model, scene.leak_lines, wm.top_z if wm is not None else None,
                           ROW_OFFSET * scene.spacing)
    callbacks.append(watch)
    stateful = [cb for cb in callbacks if cb.stateful]
    if case.output.checkpoint_every > 0:
        callbacks.append(Checkpoint(out / CHECKPOINT, case.output.checkpoint_every, stateful))
    resumed_from = None
    if resume:
        load_checkpoint(out / CHECKPOINT, model, stateful)
        resumed_from = model.t
    step0 = model.step  # steps taken before this invocation (a resumed run's checkpoint)
    callbacks += [make(model) for make in extra_callbacks or []]
    callbacks.append(Progress(case.time.end, console=console, enabled=progress))

    sim = Simulation(model, case.time.end, callbacks, resumed=resume)
    with stop_on_signals(sim):
        outcome = sim.run()
    if outcome.status == "unstable":
        # a last look at the particles for inspection, beside the frames written so far
        write_frame(FrameWriter(out / "unstable"), model)
    elif outcome.status == "interrupted" and frames is not None:
        write_frame(frames, model)  # the state where it stopped, as the last frame
    streaming_info = None
    if streaming is not None and streaming.samples > 0:
        from .streaming_report import write_streaming

        streaming_info = write_streaming(out, streaming, case, scene.still_level)

    particles = model.n * (model.step - step0)  # this invocation's, as sim.wall_time is
    watched = watch.summary()
    n_casualties = model.n_casualties
    lost = (watched["n_leaked"] + watched["n_escaped"] + n_casualties) / max(model.n_fluid, 1)
    status = outcome.status if outcome.status != "unstable" else outcome.reason
    if status == "ok" and lost >= LOST_LIMIT:
        status = "fluid_lost"
    summary = {
        "case": case.name, "csph_version": __version__, "n_fluid": model.n_fluid,
        "n_boundary": model.n_boundary, "n_retired": model.n_retired, "steps": model.step,
        "steps_run": model.step - step0,  # this invocation's: fewer than steps after a resume
        "t_end": model.t, "wall_time_s": sim.wall_time,
        "particle_steps_per_s": particles / sim.wall_time if sim.wall_time > 0 else 0.0,
        "dt_min_s": model.dt_smallest if model.step else None,
        **watched, "n_casualties": n_casualties,
        "casualties": model.casualties[:100],  # id, t, x, z, density of the first ones
        "fluid_lost_fraction": lost,
        "paddle_work": model.paddle_work,
        "threads": numba.get_num_threads(), "spacing": scene.spacing,
        "scheme": case.sph.scheme,
        "sph_departures": case.sph.departures,  # keys set beside the preset
        "sph": case.sph.model_dump(mode="json"),  # every ingredient, resolved
        "status": status,
        "diagnosis": outcome.diagnosis or None,
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S"), "pid": os.getpid(),
        # None for a run from t = 0; else the checkpoint's time (wall time and particle-steps/s
        # are then this invocation's, from that time on)
        "resumed_from_t": resumed_from,
    }
    if track is not None:
        summary["absorption"] = track.summary()
    if streaming_info is not None:
        summary["streaming"] = {k: streaming_info[k] for k in (
            "n_cells", "n_candidates", "periods_used", "cell_spacing", "secondary_cell_at_toe",
            "secondary_at_toe", "se_u_median", "max_mean_speed")}
    write_json(out / "summary.json", summary)
    result = RunResult(summary, out, model, scene)
    if status == "interrupted":
        raise RunInterrupted(result)
    return result


def read_summary(out_dir: Path) -> dict:
    return json.loads((Path(out_dir) / "summary.json").read_text())

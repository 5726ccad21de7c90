"""Things a Simulation does on schedule: frames, gauges, streaming average, checkpoints,
the stability watch, the energy budget, progress."""

import json
import math
import time

import numba
import numpy as np

from ..model import params as pm
from ..model.averaging import accumulate_velocity
from ..model.energy import energies
from ..model.model import Model
from ..model.paddle import excursion_now, flap_angle, paddle_excursion
from ..model.state import FLUID, ID, KIND, PADDLE, RETIRED, ZR, U, W, X, Z
from ..output import FrameWriter, GaugeWriter
from ..output.atomic import atomic_path
from ..output.summary import write_text
from ..scene.geometry import crosses_segments, outside_convex


class FrameOutput:
    """A VTU frame of all particles every `interval` seconds of simulated time."""

    def __init__(self, writer: FrameWriter, interval: float, after_write=()):
        self.writer = writer
        self.interval = interval
        self.after_write = list(after_write)  # e.g. flush the gauges with every frame

    def __call__(self, sim) -> None:
        write_frame(self.writer, sim.model)
        for hook in self.after_write:
            hook()

    def state(self):
        return self.writer.state()

    def restore(self, state) -> None:
        self.writer.restore(state)

    def finalize(self, sim) -> None:
        self.writer.close()


def write_frame(writer: FrameWriter, model: Model):
    p = model.particles()
    return writer.write(model.t, p["x"], p["z"], p["u"], p["w"], p["pressure"], p["density"],
                        p["id"], p["kind"])


class GaugeOutput:
    """Samples every gauge each `interval`; the file is rewritten every `flush_wall` seconds."""

    def __init__(self, writer: GaugeWriter, gauges: list[dict], model: Model, interval: float,
                 still_level: float, scan_from: list[float], z_top: float, scan_step: float,
                 flush_wall: float = 5.0, walls=None):
        """gauges: the point gauges (model/probes.py); walls: the force and wall-pressure
        gauges' sampler (run/wall_loads.py), or None."""
        self.writer = writer
        self.gauges = gauges
        self.walls = walls
        self.interval = interval
        self.still = still_level
        zs = [scan_from[k] if g["kind"] == "surface" else g["z"] for k, g in enumerate(gauges)]
        self.sample = model.gauge_sampler([g["x"] for g in gauges], zs,
                                          [g["kind"] for g in gauges], z_top, scan_step)
        self.flush_wall = flush_wall
        self._last_flush = time.perf_counter()
        self._volume0 = None  # overtopping: the volume beyond each gauge at the start

    def __call__(self, sim) -> None:
        raw = self.sample()
        if self._volume0 is None:
            self._volume0 = raw[:, 0].copy()
        values = {}
        for k, g in enumerate(self.gauges):
            name, kind = g["name"], g["kind"]
            if kind == "surface":
                values[name] = raw[k, 0] - self.still
            elif kind == "overtopping":
                values[name] = raw[k, 0] - self._volume0[k]
            elif kind == "velocity":
                values[name + "_u"], values[name + "_w"] = raw[k, 0], raw[k, 1]
            else:
                values[name + "_p"] = raw[k, 0]
        if self.walls is not None:
            values.update(self.walls.values())
        self.writer.append(sim.model.t, values)
        if time.perf_counter() - self._last_flush > self.flush_wall:
            self.flush()

    def flush(self) -> None:
        self.writer.flush()
        self._last_flush = time.perf_counter()

    def state(self):
        return {"series": self.writer.state(),
                "volume0": None if self._volume0 is None else self._volume0.tolist()}

    def restore(self, state) -> None:
        self.writer.restore(state["series"])
        self._volume0 = None if state["volume0"] is None else np.asarray(state["volume0"])

    def finalize(self, sim) -> None:
        self.writer.close()


class Progress:
    """A live line: simulated time, dt, steps per second and the time still to go."""

    interval = None

    def __init__(self, stop_time: float, console=None, enabled: bool = True,
                 min_wall: float = 0.5):
        self.stop_time = stop_time
        self.enabled = enabled
        self.min_wall = min_wall
        self._last = -math.inf
        self._bar = None
        if enabled:
            from rich.progress import BarColumn, Progress, TextColumn

            self._bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                                 TextColumn("{task.fields[info]}"), console=console,
                                 transient=False)
            self._task = self._bar.add_task("run", total=stop_time, info="")
            self._bar.start()

    def __call__(self, sim) -> None:
        now = time.perf_counter()
        if not self.enabled or now - self._last < self.min_wall:
            return
        self._last = now
        self._bar.update(self._task, completed=sim.model.t, info=self.info(sim))

    @staticmethod
    def info(sim) -> str:
        m = sim.model
        rate = m.step / sim.wall_time if sim.wall_time > 0 else 0.0
        chunk = sim.last_chunk
        dt = chunk.dt_smallest if chunk is not None else float("nan")
        eta = (sim.stop_time - m.t) * sim.wall_time / m.t if m.t > 0 else float("nan")
        return (f"t {m.t:.3f}/{sim.stop_time:g} s  dt {dt:.2e} s  {rate:,.0f} steps/s  "
                f"ETA {eta:,.0f} s  {numba.get_num_threads()} threads")

    def finalize(self, sim) -> None:
        if self._bar is not None:
            self._bar.update(self._task, completed=sim.model.t, info=self.info(sim))
            self._bar.stop()



class StreamingAverage:
    """Period averages of the fluid velocity on a regular grid over [start, start + periods T),
    sampled `samples_per_period` times a period (the paper's time-and-space average), kept
    period by period: slot k of the (n_slots, nx, nz) sums and counts holds the k-th period from
    `start`, so that the spread of the period means gives the error of their mean.

    Instants are start + i T / samples_per_period for i = 0 .. n_instants - 1: the instant at the
    window's end (the same phase as its start) is left out, so each full period has exactly
    `samples_per_period` evenly spaced phases. A fractional `periods` leaves a last, partial
    slot (slot_samples tells which slots are complete)."""

    samples_per_period = 200

    def __init__(self, model: Model, start: float, periods: float, period: float, cell: float,
                 box: tuple[float, float, float, float]):
        self.model = model
        self.start, self.stop = start, start + periods * period
        self.interval = period / self.samples_per_period
        self.cell = cell
        self.period = period
        self.periods = periods
        self.n_instants = max(1, math.ceil(periods * self.samples_per_period - 1e-6))
        n_slots = max(1, math.ceil(self.n_instants / self.samples_per_period))
        self.x0, x1, self.z0, z1 = box
        nx = max(1, int(math.ceil((x1 - self.x0) / cell)))
        nz = max(1, int(math.ceil((z1 - self.z0) / cell)))
        self.sum_u = np.zeros((n_slots, nx, nz))
        self.sum_w = np.zeros((n_slots, nx, nz))
        self.count = np.zeros((n_slots, nx, nz), dtype=np.int64)
        self.slot_samples = np.zeros(n_slots, dtype=np.int64)
        self.samples = 0

    def __call__(self, sim) -> None:
        i = int(round((sim.model.t - self.start) / self.interval))
        if not 0 <= i < self.n_instants:
            return
        slot = i // self.samples_per_period
        accumulate_velocity(self.model.S, self.x0, self.z0, self.cell, slot, self.sum_u,
                            self.sum_w, self.count)
        self.slot_samples[slot] += 1
        self.samples += 1

    @property
    def n_slots(self) -> int:
        return self.count.shape[0]

    @property
    def complete(self) -> np.ndarray:
        """Which slots hold a whole period (all its instants were sampled)."""
        return self.slot_samples >= self.samples_per_period

    @property
    def centres(self):
        _, nx, nz = self.count.shape
        return (self.x0 + (np.arange(nx) + 0.5) * self.cell,
                self.z0 + (np.arange(nz) + 0.5) * self.cell)

    def state(self):
        return {"sum_u": self.sum_u.tolist(), "sum_w": self.sum_w.tolist(),
                "count": self.count.tolist(), "samples": self.samples,
                "slot_samples": self.slot_samples.tolist()}

    def restore(self, state) -> None:
        sum_u = np.asarray(state["sum_u"], dtype=float)
        sum_w = np.asarray(state["sum_w"], dtype=float)
        count = np.asarray(state["count"], dtype=np.int64)
        if count.ndim == 2 and self.n_slots == 1:  # a checkpoint from before per-period slots
            sum_u, sum_w, count = sum_u[None], sum_w[None], count[None]
            slot_samples = [int(state["samples"])]
        else:
            slot_samples = state.get("slot_samples")
        if count.shape != self.count.shape or slot_samples is None:
            raise CheckpointMismatch(
                f"the checkpoint's streaming grid is {count.shape}, the case's "
                f"{self.count.shape} (periods x nx x nz): it belongs to another streaming window")
        self.sum_u, self.sum_w, self.count = sum_u, sum_w, count
        self.slot_samples = np.asarray(slot_samples, dtype=np.int64)
        self.samples = int(state["samples"])

    def finalize(self, sim) -> None:
        pass


class Checkpoint:
    """The full state every `interval` (model arrays, counters, every callback's state), in one
    file written atomically; `csph run --resume` continues from it. Runs last at an instant, so
    the outputs of that instant are inside the checkpoint."""

    def __init__(self, path, interval: float, callbacks: list):
        self.path = path
        self.interval = interval
        self.callbacks = callbacks  # the stateful ones, in a fixed order

    def __call__(self, sim) -> None:
        save_checkpoint(self.path, sim.model, self.callbacks)

    def finalize(self, sim) -> None:
        pass


def save_checkpoint(path, model: Model, callbacks: list) -> None:
    meta = {"t": model.t, "step": model.step, "n_retired": model.n_retired,
            "dt_smallest": model.dt_smallest, "paddle_work": model.paddle_work,
            "n_casualties": model.n_casualties, "casualties": model.casualties,
            "absorber": [float(model.prm[i]) for i in ABSORBER_STATE],
            "callbacks": [cb.state() for cb in callbacks]}
    with atomic_path(path, path.with_name(path.name + ".tmp.npz")) as tmp:
        np.savez(tmp, S=model.S, meta=np.array(json.dumps(meta)))


class CheckpointMismatch(ValueError):
    """A checkpoint that belongs to another case or spacing."""


# what the active absorber carries from step to step (model/absorption.py)
ABSORBER_STATE = (pm.PAD_CX, pm.PAD_CU, pm.PAD_CT, pm.ABS_X1, pm.ABS_X2, pm.ABS_MEAN,
                  pm.ABS_STARTED)


def load_checkpoint(path, model: Model, callbacks: list) -> None:
    with np.load(path) as data:
        S, meta = data["S"], json.loads(str(data["meta"]))
    if S.shape != model.S.shape:
        raise CheckpointMismatch(f"{path}: the checkpoint holds {S.shape[1]} particles, the case "
                         f"{model.S.shape[1]}: it belongs to another case or spacing")
    model.S[:] = S
    model.t, model.step = meta["t"], meta["step"]
    model.n_retired, model.dt_smallest = meta["n_retired"], meta["dt_smallest"]
    model.paddle_work = meta["paddle_work"]
    model.n_casualties = meta.get("n_casualties", 0)
    model.casualties = list(meta.get("casualties", []))
    for i, value in zip(ABSORBER_STATE, meta.get("absorber", []), strict=False):
        model.prm[i] = value
    for cb, state in zip(callbacks, meta["callbacks"], strict=True):
        cb.restore(state)


class PaddleLine:
    """The paddle's front line (its rest line, moved as model/paddle.py moves it), from the
    prescribed motion: never from the paddle particles, whose rows behind the line would skew
    any line through their extremes."""

    arc_points = 17  # odd: the rest line is a corner of the flap's swept fan

    def __init__(self, prm, top_z: float, back: float = 0.0):
        """back: how far behind the face `behind` draws its line (the first boundary row)."""
        self.back = back
        self.flap = int(prm[pm.PAD_TYPE]) == pm.PADDLE_FLAP
        self.x0, self.low, self.top = prm[pm.PAD_X], prm[pm.PAD_HZ], top_z
        self.facing = -1.0 if prm[pm.PAD_DIR] < 0 else 1.0
        self.prm = prm  # live: the absorption's correction is read from it
        # the reach of the motion: its amplitude plus the largest absorption correction
        self.amp, self.arm = prm[pm.PAD_AMP] + prm[pm.ABS_LIMIT], prm[pm.PAD_ARM]

    def swept(self) -> np.ndarray:
        """Corners of the convex region the face and the line `back` behind it sweep: the
        flap's fan about its hinge, or the piston's stroke by its height."""
        length = self.top - self.low
        back = -self.facing * self.back
        if self.flap:
            reach = math.asin(min(1.0, self.amp / self.arm))
            phi = np.linspace(-reach, reach, self.arc_points)
            c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
            # rest offsets from the hinge: the face's top, the back line's foot and top
            rest = np.array([[0.0, length], [back, 0.0], [back, length]])
            turned = np.column_stack([rest[:, 0] * c + rest[:, 1] * s,
                                      -rest[:, 0] * s + rest[:, 1] * c]).reshape(-1, 2)
            pts = np.vstack([[0.0, 0.0], turned]) + [self.x0, self.low]
            return convex_hull(pts)
        x_lo = self.x0 - self.amp + min(back, 0.0)
        x_hi = self.x0 + self.amp + max(back, 0.0)
        return np.array([[x_lo, self.low], [x_hi, self.low], [x_hi, self.top], [x_lo, self.top]])

    def behind(self, x, z, t: float) -> np.ndarray:
        """Whether each point lies further behind the face than `back` (on the far side from
        the fluid), within the paddle's height: in the paddle's own frame, turned back by the
        flap's angle about its hinge."""
        ex = excursion_now(self.prm, t)[0]
        if self.flap:
            theta, _ = flap_angle(ex, 0.0, self.arm)
            ct, st = math.cos(theta), self.facing * math.sin(theta)
            ox, oz = x - self.x0, z - self.low
            rx, rz = ox * ct - oz * st, ox * st + oz * ct
        else:
            rx, rz = x - (self.x0 + self.facing * ex), z - self.low
        return (rz >= 0.0) & (rz <= self.top - self.low) & (self.facing * rx < -self.back)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """The corners of the convex hull of points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.round(points, 12)))
    if len(pts) < 3:
        return np.asarray(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.asarray(lower[:-1] + upper[:-1])


class PaddleTrack:
    """The absorbing paddle's excursion at the still-water level, target and correction, a
    number of times a period (paddle.csv), and its drift for the summary."""

    samples_per_period = 50

    def __init__(self, model: Model, path, period: float):
        self.model, self.path, self.period = model, path, period
        self.interval = period / self.samples_per_period
        self.rows: list[tuple[float, float, float]] = []

    def __call__(self, sim) -> None:
        m = self.model
        target = paddle_excursion(m.t, m.prm[pm.PAD_AMP], m.prm[pm.PAD_OMEGA],
                                  m.prm[pm.PAD_RAMP])[0]
        self.rows.append((m.t, target, m.paddle_correction))

    def state(self):
        return {"rows": self.rows}

    def restore(self, state) -> None:
        self.rows = [tuple(r) for r in state["rows"]]

    def finalize(self, sim) -> None:
        lines = ["t,target_excursion,correction"]
        lines += [f"{t:.6f},{a:.6e},{c:.6e}" for t, a, c in self.rows]
        write_text(self.path, "\n".join(lines) + "\n")

    def summary(self) -> dict:
        """The correction's mean over the last 10 periods (the drift) and its largest size."""
        if not self.rows:
            return {}
        t, _, corr = np.asarray(self.rows).T
        last = t >= t[-1] - 10.0 * self.period
        return {"stroke": float(2.0 * self.model.prm[pm.PAD_AMP]),
                "correction_mean_last_10_periods": float(corr[last].mean()),
                "correction_rms": float(np.sqrt(np.mean(corr ** 2))),
                "correction_max": float(np.abs(corr).max())}


class StabilityWatch:
    """After every chunk: fluid that crossed a wall line or got behind the paddle is retired and
    counted (a leak), and the time-step and density statistics of the run are kept. Fluid the
    compiled loop retired for leaving the domain is sorted by its path since the last look:
    through a wall line (escaped, lost like a leak), out behind the paddle from below its top
    (a leak: it went through the paddle between two looks), or neither (over a wall top, the
    paddle's top or off an open end: overtopping, which the case allows).

    Wall lines within the paddle's swept region (a tank wall drawn up the paddle's rest line)
    are no walls while the paddle stands there: fluid crossing them follows the paddle."""

    interval = None

    def __init__(self, model: Model, segments, paddle_top: float | None = None,
                 paddle_back: float = 0.0):
        """segments: the lines fluid must not cross (the scene's leak_lines, layer 0);
        paddle_back: how far behind the paddle's face its first row lies."""
        self.model = model
        self.paddle = None
        if model.prm[pm.PAD_TYPE] != pm.PADDLE_NONE:
            if paddle_top is None:  # the rest height of the paddle's top row
                paddle_top = float(model.S[ZR, model.S[KIND] == PADDLE].max())
            self.paddle = PaddleLine(model.prm, paddle_top, paddle_back)
            segments = outside_convex(np.asarray(segments, dtype=np.float64),
                                      self.paddle.swept())
        self.segments = segments
        S = model.S
        n_ids = int(S[ID].max()) + 1
        self.prev_x = np.zeros(n_ids)
        self.prev_z = np.zeros(n_ids)
        fluid = S[KIND] == FLUID
        ids = S[ID, fluid].astype(np.int64)
        self.prev_x[ids], self.prev_z[ids] = S[X, fluid], S[Z, fluid]
        self.in_play = np.zeros(n_ids, dtype=bool)  # fluid at the last look
        self.in_play[ids] = True
        self.leaked_ids: list[int] = []
        self.escaped_ids: list[int] = []
        self.n_overtopped = 0
        self.chunk_dt: list[float] = []
        self.density_deviation = 0.0
        self._t = model.t

    def __call__(self, sim) -> None:
        m, chunk = self.model, sim.last_chunk
        if chunk is not None and chunk.steps:
            self.chunk_dt.append((m.t - self._t) / chunk.steps)
            self.density_deviation = max(self.density_deviation, chunk.density_deviation)
        self._t = m.t
        self._count_exits()
        S = m.S
        idx = np.flatnonzero(S[KIND] == FLUID)
        ids = S[ID, idx].astype(np.int64)
        x, z = S[X, idx], S[Z, idx]
        bad = crosses_segments(self.prev_x[ids], self.prev_z[ids], x, z, self.segments)
        if self.paddle is not None:
            bad |= self.paddle.behind(x, z, m.t)
        if bad.any():
            S[KIND, idx[bad]] = RETIRED
            S[U, idx[bad]] = 0.0
            S[W, idx[bad]] = 0.0
            self.leaked_ids += ids[bad].tolist()
            self.in_play[ids[bad]] = False
        self.prev_x[ids], self.prev_z[ids] = x, z

    def _count_exits(self) -> None:
        """Sort the fluid retired for leaving the domain box since the last look (the rest
        retired inside it are density casualties, counted by the model)."""
        S, prm = self.model.S, self.model.prm
        gone = np.flatnonzero((S[KIND] == RETIRED) & self.in_play[S[ID].astype(np.int64)])
        if not gone.size:
            return
        ids = S[ID, gone].astype(np.int64)
        x, z = S[X, gone], S[Z, gone]
        outside = ((x < prm[pm.XMIN]) | (x > prm[pm.XMAX]) | (z < prm[pm.ZMIN])
                   | (z > prm[pm.ZMAX]))
        through = outside & crosses_segments(self.prev_x[ids], self.prev_z[ids], x, z,
                                             self.segments)
        # through the paddle and out of the box behind it within one chunk: a leak, as if
        # the watch had seen it behind the line; over the paddle's top it is overtopping
        at_paddle = outside & ~through
        if self.paddle is not None:
            at_paddle &= (self.paddle.behind(x, z, self.model.t)
                          & (self.prev_z[ids] <= self.paddle.top))
        else:
            at_paddle[:] = False
        self.escaped_ids += ids[through].tolist()
        self.leaked_ids += ids[at_paddle].tolist()
        self.n_overtopped += int(np.count_nonzero(outside & ~through & ~at_paddle))
        self.in_play[ids] = False

    def finalize(self, sim) -> None:
        # a run that stops on trouble skips the after-chunk callbacks: keep its last chunk
        chunk = sim.last_chunk
        if chunk is not None and not chunk.ok:
            self.density_deviation = max(self.density_deviation, chunk.density_deviation)
        self._count_exits()

    def summary(self) -> dict:
        return {"n_leaked": len(self.leaked_ids), "leaked_ids": self.leaked_ids[:100],
                "n_escaped": len(self.escaped_ids), "escaped_ids": self.escaped_ids[:100],
                "n_overtopped": self.n_overtopped,
                "dt_median_s": float(np.median(self.chunk_dt)) if self.chunk_dt else None,
                "density_deviation_max": self.density_deviation}

    def state(self):
        return {"leaked": self.leaked_ids, "chunk_dt": self.chunk_dt,
                "dev": self.density_deviation, "prev_x": self.prev_x.tolist(),
                "prev_z": self.prev_z.tolist(), "escaped": self.escaped_ids,
                "overtopped": self.n_overtopped,
                "in_play": np.flatnonzero(self.in_play).tolist()}

    def restore(self, state) -> None:
        self.leaked_ids, self.chunk_dt = list(state["leaked"]), list(state["chunk_dt"])
        self.density_deviation = state["dev"]
        self.prev_x, self.prev_z = np.asarray(state["prev_x"]), np.asarray(state["prev_z"])
        self.escaped_ids = list(state.get("escaped", []))
        self.n_overtopped = int(state.get("overtopped", 0))
        self.in_play[:] = False
        if "in_play" in state:
            self.in_play[np.asarray(state["in_play"], dtype=np.int64)] = True
        else:  # a checkpoint from before exits were sorted: the fluid as saved
            self.in_play[self.model.S[ID, self.model.S[KIND] == FLUID].astype(np.int64)] = True
        self._t = self.model.t


class EnergyMonitor:
    """Kinetic, potential, elastic and wall energy of the fluid, and the paddle's work so far,
    every `interval`."""

    def __init__(self, model: Model, interval: float):
        self.model = model
        self.interval = interval
        self.rows: list[list[float]] = []

    def __call__(self, sim) -> None:
        m = self.model
        self.rows.append([m.t, *energies(m.S, m.prm, m.cstart), m.paddle_work])

    def finalize(self, sim) -> None:
        pass

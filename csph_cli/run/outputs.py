"""The output writers a run schedules: VTU frames and the gauges' NetCDF series."""

import time

import numpy as np

from ..model.model import Model
from ..output import FrameWriter, GaugeWriter
from .simulation import Callback, Schedule


class FrameOutput(Callback):
    """A VTU frame of all particles every `interval` seconds of simulated time."""

    stateful = True

    def __init__(self, writer: FrameWriter, interval: float, after_write=()):
        self.writer = writer
        self.schedule = Schedule(interval)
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


FLUSH_SHARE = 0.005  # of the run's wall time, at most, spent rewriting gauges.nc


class GaugeOutput(Callback):
    """Samples every gauge each `interval`; the file is rewritten every `flush_wall` seconds
    of wall time, or less often where a rewrite would take more than FLUSH_SHARE of the time
    between rewrites: each rewrite writes the whole series, and netCDF's cost a variable makes
    it 0.13 s for the Zhang validation's 83 gauges (every 5 s, 2.6 % of that run)."""

    stateful = True

    def __init__(self, writer: GaugeWriter, gauges: list[dict], model: Model, interval: float,
                 still_level: float, scan_from: list[float], z_top: float, scan_step: float,
                 flush_wall: float = 5.0, walls=None):
        """gauges: the point gauges (model/probes.py); walls: the force and wall-pressure
        gauges' sampler (run/wall_loads.py), or None."""
        self.writer = writer
        self.gauges = gauges
        self.walls = walls
        self.schedule = Schedule(interval)
        self.still = still_level
        zs = [scan_from[k] if g["kind"] == "surface" else g["z"] for k, g in enumerate(gauges)]
        codes = ["surface_threshold" if g.get("method") == "threshold" else g["kind"]
                 for g in gauges]
        self.sample = model.gauge_sampler([g["x"] for g in gauges], zs, codes, z_top, scan_step)
        self.flush_wall = flush_wall
        self._flush_gap = flush_wall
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
        if time.perf_counter() - self._last_flush > self._flush_gap:
            self.flush()

    def flush(self) -> None:
        start = time.perf_counter()
        self.writer.flush()
        self._last_flush = time.perf_counter()
        self._flush_gap = max(self.flush_wall, (self._last_flush - start) / FLUSH_SHARE)

    def state(self):
        return {"series": self.writer.state(),
                "volume0": None if self._volume0 is None else self._volume0.tolist()}

    def restore(self, state) -> None:
        self.writer.restore(state["series"])
        self._volume0 = None if state["volume0"] is None else np.asarray(state["volume0"])

    def finalize(self, sim) -> None:
        self.writer.close()

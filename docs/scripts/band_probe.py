"""The bed layer's band over the streaming's window, read several ways: the validation's flume
(`csph validate streaming`'s case, the bed treatment on) run with a probe that samples the band's
stations 256 times a period, and what it read projected on sin 2k x_w as the validation's rows
are: each sample's plain mean (at every instant, between nudges, just after them) and the
particles' mean (their sum of u over their count), beside the band's own reading
(bed_layer_periods.csv) and the grid's edge row (docs/notes/2026-12-25-streaming-grid.md).

    .venv/bin/python docs/scripts/band_probe.py 0.03 runs/probe_dx0.03

The probe's sampling instants enter the time loop's steps, so its run is a realization of its
own, not the validation's run to the bit. The figures of the note were measured on 9ca23e4's
loop, whose band reading was each sample's plain mean before its nudge."""

import sys
from pathlib import Path

import numpy as np
import xarray as xr

from csph_cli.analysis import theory
from csph_cli.case import case_from_dict
from csph_cli.model.bed_streaming import sample_bed_band
from csph_cli.run.assemble import bed_layer_of
from csph_cli.run.bed_layer import BedStreaming
from csph_cli.run.runner import run_case
from csph_cli.run.simulation import Callback, Schedule
from csph_cli.scene import build_scene
from csph_cli.workflows.validate import streaming as vs

PER_PERIOD = 256  # a multiple of the bed layer's 32, so every eighth instant is a nudge's


def probe_factory(spec, out: Path):
    """A callback factory: the band's stations sampled over the streaming's window, each
    instant's plain mean and sums kept apart for the instants of a nudge (after it) and the
    others."""
    period = vs.PERIOD
    t0 = vs.START_PERIODS * period

    class Probe(Callback):
        def __init__(self, model):
            self.model = model
            self.ref = BedStreaming(model, spec)  # its stations and bands only
            self.schedule = Schedule(period / PER_PERIOD, t0,
                                     t0 + vs.PERIODS * period - 0.5 * period / PER_PERIOD)
            n = self.ref.x.size
            self.plain, self.plain_n = np.zeros((2, n)), np.zeros((2, n))
            self.sum_u, self.count = np.zeros((2, n)), np.zeros((2, n))
            self._sum, self._count, self.k = np.zeros(n), np.zeros(n), 0

        def __call__(self, sim):
            r = self.ref
            sample_bed_band(self.model.S, self.model.n, spec.x0, r.width, r.band_top, r.slope,
                            r.tx, r.tz, self._sum, self._count)
            g = 1 if self.k % (PER_PERIOD // BedStreaming.samples_per_period) == 0 else 0
            ok = self._count > 0
            self.plain[g, ok] += self._sum[ok] / self._count[ok]
            self.plain_n[g, ok] += 1
            self.sum_u[g] += self._sum
            self.count[g] += self._count
            self.k += 1

        def finalize(self, sim):
            np.savez(out / "band_probe.npz", x=self.ref.x, plain=self.plain,
                     plain_n=self.plain_n, sum_u=self.sum_u, count=self.count)

    return Probe


def report(run: Path) -> None:
    d = np.load(run / "band_probe.npz")
    k = theory.wavenumber(vs.PERIOD, vs.DEPTH)

    def projected(x, u):
        region = vs.before_wall(x) & np.isfinite(u)
        return vs.fit_row(vs.WALL - x[region], vs.seaward(u[region]), 2 * k)[0]

    x, plain, plain_n, sum_u, count = (d[n] for n in ("x", "plain", "plain_n", "sum_u", "count"))
    with np.errstate(invalid="ignore", divide="ignore"):
        rows = [("each sample's plain mean, every instant", plain.sum(0) / plain_n.sum(0)),
                ("the same, between nudges", plain[0] / plain_n[0]),
                ("the same, just after a nudge", plain[1] / plain_n[1]),
                ("the particles' mean, every instant", sum_u.sum(0) / count.sum(0))]
    for label, u in rows:
        print(f"{label}: A {projected(x, u):.5f} m/s")
    over = vs.band_over_window(run, vs.START_PERIODS * vs.PERIOD,
                               (vs.START_PERIODS + vs.PERIODS) * vs.PERIOD)
    if over is not None:
        own = projected(over[0], over[1])
        print(f"the band's own reading (bed_layer_periods.csv): A {own:.5f}")
    with xr.open_dataset(run / "streaming.nc") as ds:
        grid = projected(ds["x"].values, ds["u_mean"].values[:, 0])
    print(f"the grid's lowest row: A {grid:.5f}")


if __name__ == "__main__":
    dx, out = float(sys.argv[1]), Path(sys.argv[2])
    sph = {"scheme": "modern", "mdbc_velocity": "free_slip",
           "bed_layer": {"type": "longuet_higgins"}}
    case = case_from_dict(vs.case_data(dx, sph, out))
    scene = build_scene(case)
    run_case(case, out, progress=False, scene=scene,
             extra_callbacks=[probe_factory(bed_layer_of(case, scene), out)])
    report(out)

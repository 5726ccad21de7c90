"""Force, moment, power and wall-pressure gauges, read from the boundary particles' reactions
(model/loads.py) over the particles each gauge resolved to (scene/wall_gauges.py), and run-up
wires along faces (model/probes.py)."""

import numpy as np

from ..model.model import Model
from ..scene.wall_gauges import RUNUP_BRIDGE, RUNUP_OFFSET, WallGauge


class WallLoads:
    """The wall gauges' values now, by gauge variable (the names GaugeWriter declares)."""

    def __init__(self, model: Model, gauges: list[WallGauge], still_level: float):
        self.model, self.gauges, self.still = model, gauges, still_level
        first_id = model.n_fluid  # boundary particles' ids follow the fluid's, in scene order
        self.ids = [first_id + g.rows for g in gauges]
        wanted = np.concatenate(self.ids)
        # no load kernel where only run-up wires are asked for
        self.sample = model.load_sampler(wanted) if wanted.size else None
        self.dx = model.physics.spacing
        # each wire's threshold: the wet fraction a level surface gives beside its face
        self.shares = [model.surface_share(*g.normal, RUNUP_OFFSET * self.dx)
                       if g.kind == "runup" else 0.0 for g in gauges]

    def values(self) -> dict[str, float]:
        out = self.sample() if self.sample is not None else None
        values = {}
        for g, ids, share in zip(self.gauges, self.ids, self.shares, strict=True):
            if g.kind == "runup":
                (x0, z0), (tx, tz), (nx, nz) = g.start, g.along, g.normal
                z = self.model.runup(x0, z0, tx, tz, nx, nz, RUNUP_OFFSET * self.dx, g.length,
                                     0.25 * self.dx, RUNUP_BRIDGE * self.dx, share)
                values[g.name] = z - self.still
                continue
            fx, fz, x, z, u, w = (out[row, ids] for row in range(6))
            if g.kind == "force":
                if g.shares is not None:  # a corner's particles: the part's share
                    fx, fz = (g.shares[:, 0, 0] * fx + g.shares[:, 0, 1] * fz,
                              g.shares[:, 1, 0] * fx + g.shares[:, 1, 1] * fz)
                values[g.name + "_fx"] = float(fx.sum())
                values[g.name + "_fz"] = float(fz.sum())
                x0, z0 = g.about
                values[g.name + "_m"] = float(np.sum((x - x0) * fz - (z - z0) * fx))
                if g.paddle:
                    values[g.name + "_power"] = float(-np.sum(fx * u + fz * w))
            else:
                nx, nz = g.normal
                values[g.name + "_p"] = float(-(nx * fx.sum() + nz * fz.sum()) / g.width)
        return values

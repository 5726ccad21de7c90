"""Where a side wall's force comes from: the left wall of `csph validate loads`' still tank, each
boundary particle's reaction (model/loads.py) averaged every 0.05 s from 2 s to the end, summed
row by row against the hydrostatic thrust rho0 g (d - z) over the row's height (a row at z
stands for z +- dx/2 of the wall, clipped to 0..d; rows below the bed are the corner's).

    .venv/bin/python docs/scripts/wall_force_profile.py 0.02 5

Arguments: the spacing and the end time (s). docs/verification/loads.md quotes it.
"""

import sys
from pathlib import Path

import numpy as np

from csph_cli.case import case_from_dict
from csph_cli.model.state import FLUID, ID, KIND, X
from csph_cli.run.runner import run_case
from csph_cli.run.simulation import Callback, Schedule
from csph_cli.workflows.validate import loads


class WallReactions(Callback):
    """The summed x reactions of the boundary particles behind the left wall (x < 0)."""

    def __init__(self, model):
        S, n = model.S, model.n
        self.ids = S[ID, :n][(S[KIND, :n] != FLUID) & (S[X, :n] < 0.0)].astype(np.int64)
        self.sample = model.load_sampler(self.ids)
        self.schedule = Schedule(0.05, 2.0)
        self.fx = np.zeros(self.ids.size)
        self.z = np.zeros(self.ids.size)
        self.count = 0

    def __call__(self, sim) -> None:
        rows = self.sample()[:, self.ids]
        self.fx += rows[0]
        self.z = rows[3]
        self.count += 1

    def finalize(self, sim) -> None:
        pass


def main() -> None:
    dx, end = float(sys.argv[1]), float(sys.argv[2])
    data = loads.scene_case("tank", dx, {}, Path(f"runs/diag/wall_force_profile_{dx}"))
    data["time"]["end"] = end
    made = []
    run_case(case_from_dict(data, source="wall_force_profile"), progress=False,
             extra_callbacks=[lambda model: made.append(WallReactions(model)) or made[0]])
    w = made[0]
    push = -w.fx / w.count  # the water pushes the left wall towards -x
    rho_g, d = 1000.0 * 9.81, loads.DEPTH
    print(f"{w.count} samples: the wall's force {push.sum():.2f} N/m, "
          f"rho0 g d^2 / 2 = {rho_g * d * d / 2:.2f}")
    row = np.round(w.z / dx * 2.0) / 2.0
    excess = 0.0
    for r in np.unique(row):
        z = r * dx
        lo, hi = np.clip([z - 0.5 * dx, z + 0.5 * dx], 0.0, d)
        expected = rho_g * ((d - lo) ** 2 - (d - hi) ** 2) / 2.0
        got = float(push[row == r].sum())
        excess += got - expected
        print(f"z {z:+.3f} m: {got:8.3f} N/m, hydrostatic {expected:8.3f}, "
              f"excess {got - expected:+7.3f}, summed from the bottom {excess:+7.2f}")


if __name__ == "__main__":
    main()

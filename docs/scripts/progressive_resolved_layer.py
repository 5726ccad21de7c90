"""The progressive-wave rung with the bed's Stokes layer resolved: `csph validate
progressive_streaming`'s flume, modern scheme, no-slip mDBC walls, and one laminar viscosity
everywhere set so that delta = sqrt(2 nu / omega) is `layer` spacings thick (the premise of a
bed layer: with the layer resolved, does the edge streaming reach Longuet-Higgins'?). The wave
decays faster under that viscosity; the theory is taken with the window's measured amplitude.
Usage: .venv/bin/python docs/scripts/progressive_resolved_layer.py DX LAYER OUT
"""
import json
import sys
from pathlib import Path

from csph_cli.case import case_from_dict
from csph_cli.run.runner import run_case
from csph_cli.workflows.validate import progressive as pg


def main(dx: float, layer: float, out: Path) -> dict:
    k, omega = pg.wave()
    nu = 0.5 * (layer * dx) ** 2 * omega
    sph = {"mdbc_velocity": "no_slip", "nu": nu}
    run = run_case(case_from_dict(pg.case_data(dx, sph, out), source="script"), progress=False)
    m = pg.measure(run.out_dir, dx)
    keep = ("edge_z", "eulerian_edge", "eulerian_edge_se", "eulerian_ratio", "lagrangian_edge",
            "lagrangian_edge_se", "lagrangian_ratio", "stokes_drift_ratio", "wave")
    return {"dx": dx, "layer_dx": layer, "nu": nu, "delta": layer * dx,
            "wall_time_s": run.summary["wall_time_s"], **{x: m[x] for x in keep}}


if __name__ == "__main__":
    print(json.dumps(main(float(sys.argv[1]), float(sys.argv[2]), Path(sys.argv[3])), indent=1))

"""Time-mean flow in a still tank beside its walls: docs/verification/loads.md's table of the
dynamic boundary against mDBC. Usage (a Python dict of run()'s keywords):
    .venv/bin/python docs/scripts/still_circulation.py "{'dx': 0.03, 'L': 3.99,
        'sph': {'boundary': 'dynamic'}}"
"""
import json
import sys
import time

import numpy as np

from csph_cli.case import case_from_dict
from csph_cli.run.assemble import build_model
from csph_cli.scene import build_scene


def run(dx=0.03, L=4.0, d=0.3, t_end=20.0, t_avg=8.0, sph=None, cell=0.06, slope=None):
    walls = [[[0.0, 2 * d], [0.0, 0.0], [L, 0.0], [L, 2 * d]]]
    data = {"name": "still", "fluid": {"spacing": dx, "depth": d},
            "geometry": {"walls": walls}, "time": {"end": t_end}, "sph": sph or {}}
    if slope:
        data["geometry"]["breakwater"] = {"toe_x": L - 1.5, "slope": slope, "crest_z": 2 * d}
    case = case_from_dict(data, source="diag")
    scene = build_scene(case)
    model = build_model(case, scene)
    nx, nz = int(np.ceil(L / cell)), int(np.ceil(d / cell))
    su = np.zeros((nx, nz))
    sw = np.zeros((nx, nz))
    cnt = np.zeros((nx, nz))
    t0 = time.time()
    t = 0.0
    dt_s = 0.05
    nsamp = 0
    while model.t < t_end - 1e-9:
        t += dt_s
        r = model.advance(t, 100000)
        if not r.ok:
            print("unstable", r.reason)
            break
        if model.t >= t_end - t_avg:
            p = model.particles()
            f = p["kind"] == 0
            ix = np.clip((p["x"][f] / cell).astype(int), 0, nx - 1)
            iz = np.clip((p["z"][f] / cell).astype(int), 0, nz - 1)
            np.add.at(su, (ix, iz), p["u"][f])
            np.add.at(sw, (ix, iz), p["w"][f])
            np.add.at(cnt, (ix, iz), 1)
            nsamp += 1
    ok = cnt > 0
    um = np.where(ok, su / np.maximum(cnt, 1), 0)
    wm = np.where(ok, sw / np.maximum(cnt, 1), 0)
    sp = np.hypot(um, wm)
    xc = (np.arange(nx) + 0.5) * cell
    near_l = xc < 1.0
    near_r = xc > (L - 2.5 if slope else L - 1.0)
    mid = (xc > 1.5) & (xc < L - 1.5)

    def m(sel):
        s = sp[sel][ok[sel]]
        return 1000 * float(s.mean()), 1000 * float(s.max())
    p = model.particles()
    f = p["kind"] == 0
    res = {"sph": sph, "dx": dx, "n_fluid": int(f.sum()), "wall_s": round(time.time() - t0, 1),
           "left_mean_max_mm_s": m(near_l), "right_mean_max_mm_s": m(near_r),
           "mid_mean_max_mm_s": m(mid) if mid.any() else None,
           "zmax_fluid": float(p["z"][f].max()), "zmin_fluid": float(p["z"][f].min())}
    print(json.dumps(res))
    sys.stdout.flush()
    return res

if __name__ == "__main__":
    import ast
    kw = ast.literal_eval(sys.argv[1]) if len(sys.argv) > 1 else {}
    run(**kw)

"""The paddle as a boundary: a tank wall drawn up its rest line, its line from the motion."""

import numpy as np
import pytest
import xarray as xr

from csph_cli.case import CaseError, case_from_dict, resolved_yaml
from csph_cli.model.paddle import move_paddle
from csph_cli.model.state import KIND, PADDLE, XR, X, Z
from csph_cli.run.assemble import build_model
from csph_cli.run.runner import run_case
from csph_cli.run.watch import PaddleLine, StabilityWatch
from csph_cli.scene import build_scene
from csph_cli.scene.geometry import outside_convex

pytestmark = pytest.mark.slow  # whole scenes, seconds each: not in make test-fast


def flap_tank(spacing=0.03, end=4.0):
    """A closed tank whose left wall runs up the flap's rest line (x = 0)."""
    return {"name": "flap_tank", "fluid": {"spacing": spacing, "depth": 0.3},
            "geometry": {"walls": [[[0, 0.6], [0, 0], [6, 0], [6, 0.6]]],
                         "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.8, "period": 1.2,
                                       "height": 0.05}},
            "time": {"end": end}, "sph": {"scheme": "paper"},  # the Lennard-Jones leak watch
            "gauges": {"every": 0.05, "points": [
                {"name": f"eta{k}", "kind": "surface", "x": float(k)} for k in range(1, 6)]}}


def _model(data):
    case = case_from_dict(data, "t")
    scene = build_scene(case)
    return case, scene, build_model(case, scene)


def test_wall_parts_in_the_swept_region_are_no_walls():
    fan = np.array([[0, 0], [-0.1, 0.8], [0, 0.8], [0.1, 0.8]], dtype=float)
    walls = np.array([[0, 0.6, 0, 0], [0, 0, 6, 0], [0, 1.0, 0, -0.2], [-1, 0.4, 1, 0.4]],
                     dtype=float)
    kept = outside_convex(walls, fan)
    # the wall up the rest line goes, the bed through the hinge stays, a longer wall keeps its
    # parts above the fan and below the hinge, a line across the fan is cut
    assert kept == pytest.approx(np.array(
        [[0, 0, 6, 0], [0, 1.0, 0, 0.8], [0, 0, 0, -0.2], [-1, 0.4, -0.05, 0.4],
         [0.05, 0.4, 1, 0.4]]))
    assert outside_convex(walls, fan[::-1]) == pytest.approx(kept)


def test_the_watch_ignores_the_wall_under_the_paddle():
    case, scene, model = _model(flap_tank(end=0.1))
    dx, hinge = scene.spacing, case.geometry.wavemaker.hinge_z
    watch = StabilityWatch(model, scene.leak_lines, case.geometry.wavemaker.top_z, 0.5 * dx)
    # the leak lines are layer 0, half a spacing behind the faces: the left wall's runs up
    # the paddle's first row at rest (x = -dx/2), where the paddle replaces it; only its
    # stub below the hinge, where it meets the bed's row at the corner, may stay
    segs = watch.segments
    on_line = np.isclose(segs[:, 0], -0.5 * dx) & np.isclose(segs[:, 2], -0.5 * dx)
    assert not (on_line & (np.maximum(segs[:, 1], segs[:, 3]) > hinge + 1e-9)).any()
    # the bed and the right wall, whole
    others = segs[~on_line]
    assert len(others) == 2
    assert others == pytest.approx(scene.leak_lines[1:])


@pytest.mark.parametrize("kind", ["flap", "piston"])
def test_the_paddle_line_follows_the_motion(kind):
    data = flap_tank(end=0.1)
    data["geometry"]["wavemaker"]["type"] = kind
    case, _, model = _model(data)
    dx = case.fluid.spacing
    # the paddle's first row lies half a spacing behind its face (the rest line x = 0): the
    # line drawn that far behind the face runs through it as the paddle moves
    line = PaddleLine(model.prm, model.paddle_state, case.geometry.wavemaker.top_z, 0.5 * dx)
    face = PaddleLine(model.prm, model.paddle_state, case.geometry.wavemaker.top_z)
    S = model.S
    on = np.flatnonzero((S[KIND] == PADDLE) & np.isclose(S[XR], -0.5 * dx))  # the first row
    assert on.size > 10
    for t in (0.3, 0.9, 2.7):  # ramping up, leaning back, full stroke
        move_paddle(S, S.shape[1], model.prm, model.paddle_state, t)
        x, z = S[X, on], S[Z, on]
        # the top and bottom particles sit at the line's ends (the hinge's row in the flap's
        # frame): a point moved off them sideways may leave the line's height
        inner = (z < z.max() - 1e-6) & (z > z.min() + 1e-6)
        assert not line.behind(x[inner] + 0.005, z[inner], t).any()
        assert line.behind(x[inner] - 0.005, z[inner], t).all()
        assert face.behind(x[inner] + 0.005, z[inner], t).all()  # the row is behind the face


def test_a_flap_on_the_tank_wall_keeps_its_water(tmp_path):
    """Fluid following the flap back past its rest line is in front of the paddle, no leak."""
    dx = 0.03
    result = run_case(case_from_dict(flap_tank(dx, end=4.0), "t"), out_dir=tmp_path / "f",
                      progress=False)
    s = result.summary
    assert s["status"] == "ok"
    assert s["n_leaked"] == 0 and s["n_retired"] == 0
    with xr.open_dataset(result.out_dir / "gauges.nc") as ds:
        eta = np.array([ds[f"eta{k}"].values for k in range(1, 6)])
        late = ds["time"].values >= 2.8  # the last period
    # the mean level over a period against the start: the water settles onto the wall springs
    # by about 0.3 dx (as much in the same tank without a paddle); 1 % of the water is 0.1 dx
    drop = np.nanmean(eta[:, 0]) - np.nanmean(eta[:, late])
    print(f"mean level drop {drop:.4f} m")
    assert 0 < drop < 0.5 * dx


def small_flume(sign=1.0, kind="flap", end=1.5, **wavemaker):
    """A 3 m flume with the paddle at x = 0; sign -1 draws its mirror image (paddle right)."""
    walls = [[[-0.1 * sign, 0.0], [3.0 * sign, 0.0], [3.0 * sign, 0.6]]]
    return {"name": "mirror", "fluid": {"spacing": 0.04, "depth": 0.3},
            "geometry": {"walls": walls,
                         "wavemaker": {"type": kind, "x": 0.0, "top_z": 0.5, "period": 1.0,
                                       "height": 0.04, "ramp": 1.0, **wavemaker}},
            "time": {"end": end}, "sph": {"scheme": "paper"},
            "gauges": {"every": 0.02, "points": [
                {"name": "eta", "kind": "surface", "x": 1.0 * sign},
                {"name": "near", "kind": "velocity", "x": 0.5 * sign, "z": 0.15}]}}


def test_the_facing_is_inferred_and_resolved(make_case):
    assert make_case(small_flume(1.0)).geometry.wavemaker.facing == "+x"
    case = make_case(small_flume(-1.0))
    assert case.geometry.wavemaker.facing == "-x"
    assert "facing: -x" in resolved_yaml(case)
    explicit = make_case(small_flume(-1.0, facing="-x"))
    assert explicit == case
    scene = build_scene(case)
    # the paddle's rows lie behind its face x = 0, towards +x: the first half a spacing
    dx = case.fluid.spacing
    first = scene.paddle[:, 0] < dx
    assert first.any() and scene.paddle[first, 0] == pytest.approx(0.5 * dx)
    assert scene.fluid_x.max() < 0 and scene.paddle[:, 0].min() == pytest.approx(0.5 * dx)


def test_a_breakwater_needs_a_paddle_facing_plus_x():
    data = small_flume(-1.0)
    data["geometry"]["breakwater"] = {"toe_x": -2.0, "crest_z": 0.4}
    assert case_from_dict(data, "t").geometry.wavemaker.facing == "+x"  # inferred
    data["geometry"]["wavemaker"]["facing"] = "-x"
    with pytest.raises(CaseError, match="wavemaker.facing: a breakwater needs"):
        case_from_dict(data, "t")


@pytest.mark.parametrize("kind", ["flap", "piston"])
def test_a_paddle_at_the_right_hand_end_is_the_mirror_image(tmp_path, kind):
    runs = []
    for sign in (1.0, -1.0):
        out = tmp_path / f"{kind}{sign:+.0f}"
        result = run_case(case_from_dict(small_flume(sign, kind), "t"), out_dir=out,
                          progress=False)
        assert result.summary["status"] == "ok" and result.summary["n_leaked"] == 0
        with xr.open_dataset(out / "gauges.nc") as ds:
            runs.append((ds["eta"].values, ds["near_u"].values, ds["near_w"].values))
    (eta, u, w), (eta_m, u_m, w_m) = runs
    assert np.nanmax(u) - np.nanmin(u) > 0.05  # the paddle moves the water
    # the same run up to round-off in the order of the sums (measured 1e-11 at 2 s)
    assert eta_m == pytest.approx(eta, abs=1e-6, nan_ok=True)
    assert -u_m == pytest.approx(u, abs=1e-6, nan_ok=True)
    assert w_m == pytest.approx(w, abs=1e-6, nan_ok=True)

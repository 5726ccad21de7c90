"""The stability watch: fluid through a wall line or behind the paddle, out of the domain, over
a wall's top; the paddle's swept region it needs."""

import math

import numpy as np

from ..model import params as pm
from ..model.model import Model
from ..model.paddle import excursion_now, flap_angle
from ..model.state import FLUID, ID, KIND, PADDLE, RETIRED, ZR, U, W, X, Z
from ..scene.geometry import crosses_segments, outside_convex
from .simulation import Callback


class PaddleLine:
    """The paddle's front line (its rest line, moved as model/paddle.py moves it), from the
    prescribed motion: never from the paddle particles, whose rows behind the line would skew
    any line through their extremes."""

    arc_points = 17  # odd: the rest line is a corner of the flap's swept fan

    def __init__(self, prm, paddle_state, top_z: float, back: float = 0.0):
        """back: how far behind the face `behind` draws its line (the first boundary row);
        paddle_state: the model's, live (the absorption's correction is read from it)."""
        self.back = back
        self.flap = int(prm[pm.PAD_TYPE]) == pm.PADDLE_FLAP
        self.x0, self.low, self.top = prm[pm.PAD_X], prm[pm.PAD_HZ], top_z
        self.facing = -1.0 if prm[pm.PAD_DIR] < 0 else 1.0
        self.prm, self.paddle_state = prm, paddle_state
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
        ex = excursion_now(self.prm, self.paddle_state, t)[0]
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


class StabilityWatch(Callback):
    """After every chunk: fluid that crossed a wall line or got behind the paddle is retired and
    counted (a leak), and the time-step and density statistics of the run are kept. Fluid the
    compiled loop retired for leaving the domain is sorted by its path since the last look:
    through a wall line (escaped, lost like a leak), out behind the paddle from below its top
    (a leak: it went through the paddle between two looks), or neither (over a wall top, the
    paddle's top or off an open end: overtopping, which the case allows).

    Wall lines within the paddle's swept region (a tank wall drawn up the paddle's rest line)
    are no walls while the paddle stands there: fluid crossing them follows the paddle."""

    stateful = True


    def __init__(self, model: Model, segments, paddle_top: float | None = None,
                 paddle_back: float = 0.0):
        """segments: the lines fluid must not cross (the scene's leak_lines, layer 0);
        paddle_back: how far behind the paddle's face its first row lies."""
        self.model = model
        self.paddle = None
        if model.prm[pm.PAD_TYPE] != pm.PADDLE_NONE:
            if paddle_top is None:  # the rest height of the paddle's top row
                paddle_top = float(model.S[ZR, model.S[KIND] == PADDLE].max())
            self.paddle = PaddleLine(model.prm, model.paddle_state, paddle_top, paddle_back)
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
        prev_x = self.prev_x[ids]
        period = m.prm[pm.PERIOD]
        if period > 0.0:  # periodic in x: the short way round, not back across the period
            prev_x = x - ((x - prev_x + 0.5 * period) % period - 0.5 * period)
        bad = crosses_segments(prev_x, self.prev_z[ids], x, z, self.segments)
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
        self.escaped_ids = list(state["escaped"])
        self.n_overtopped = int(state["overtopped"])
        self.in_play[:] = False
        self.in_play[np.asarray(state["in_play"], dtype=np.int64)] = True
        self._t = self.model.t

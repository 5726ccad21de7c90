"""`sph.bed_layer`: the bed's Stokes-layer streaming imposed on the near-bed band between steps
(model/bed_streaming.py; docs/theory/bed-layer.md)."""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..model.bed_streaming import edge_streaming, local_fit, nudge_bed_band, sample_bed_band
from ..model.model import Model
from .checkpoint import CheckpointMismatch
from .simulation import Callback, Schedule


@dataclass(frozen=True)
class BedLayerSpec:
    """What the callback needs of the case and scene, resolved by the runner."""
    omega: float  # the wave's angular frequency (the paddle's or the initial wave's)
    wavenumber: float  # at the bed's depth: sets the reach of the slope fit
    x0: float  # the stations' span along the bed
    x1: float
    bed_z: float  # the flat bed's level; stations over anything higher are left out
    bed_level: object  # x -> the local bed level (Scene.bed_level)
    spacing: float
    thickness: float  # the band's height above the bed, m
    relaxation: float  # periods
    window: int  # periods of each demodulation
    period_length: float | None  # the flume's period where it is periodic in x
    faces: bool = False  # also along sloped faces, below face_top
    face_top: float = -math.inf  # a face station's bed stays below this (the wave's troughs)


def face_stations(x, width, bed, flat, spec: BedLayerSpec):
    """(face, slope) per station: a station on a sloped face lies wholly on one straight piece
    of it (the bed's slope the same over its two halves, a corner at a toe or a crest taking no
    part), above the flat bed and below face_top, its slope no steeper than MAX_FACE_SLOPE."""
    half = 0.5 * width
    left = np.array([spec.bed_level(float(xi - half)) for xi in x])
    right = np.array([spec.bed_level(float(xi + half)) for xi in x])
    s_left, s_right = (bed - left) / half, (right - bed) / half
    slope = 0.5 * (s_left + s_right)
    face = (~flat & (np.abs(s_left - s_right) <= 1e-6 * np.maximum(1.0, np.abs(slope)))
            & (np.abs(slope) > 1e-6) & (np.abs(slope) <= MAX_FACE_SLOPE)
            & (np.minimum(left, right) > spec.bed_z) & (np.maximum(left, right) < spec.face_top))
    return face, np.where(face, slope, 0.0)


# the steepest face a station takes (1:4 horizontal:vertical, about 76 degrees): steeper ones
# are walls, too few of whose stations, two spacings wide in x, lie along them for the fit
MAX_FACE_SLOPE = 4.0


def harmonic(f: np.ndarray, t: np.ndarray, omega: float) -> np.ndarray:
    """The complex amplitude at omega of each column of f over the samples t (whole periods):
    a sum in a fixed order, not a BLAS product, whose round-off moves with BLAS's thread count
    (a Dask worker's is 1) and, through the loop, the run's bits."""
    return (2.0 / t.size) * (np.exp(-1j * omega * t)[:, None] * f).sum(axis=0)


def band_means(u, impulses, t, omega: float, recent: int):
    """(now, whole) per station from a window of samples (rows, whole periods at times t) of
    the band's mean u and the nudge after each. A sample's mean over the station's particles
    is the velocity field there at that instant (a Shepard mean with a box for its kernel), so
    its time mean is the Eulerian mean the theory gives; weighting the samples by the
    particles they held would give a mean of the band's momentum instead, which carries a
    drift: the band's particles barely leave it up or down, so under a progressive wave more of
    them stand in a station while the flow runs forward (measured: the flume's Eulerian mean
    then 0.65 of the theory). A sample is taken just before its nudge, at the lowest point of
    the saw that the nudges and the band's loss make (between nudges the band falls back by
    about what a nudge gave, near evenly over the interval), so each sample carries half its
    nudge. whole: over the window; now: over the last `recent` samples with the two harmonics
    taken out, so that a loop on it waits an eighth of a period, not half a window."""
    v = u + 0.5 * impulses
    waves = np.real(np.outer(np.exp(1j * omega * t), harmonic(v, t, omega))
                    + np.outer(np.exp(2j * omega * t), harmonic(v, t, 2.0 * omega)))
    return (v[-recent:] - waves[-recent:]).mean(axis=0), v.mean(axis=0)


def _to_json(a: np.ndarray) -> list:
    """A checkpoint's list of a, NaN (no reading) written as 1e300: JSON has no NaN."""
    return np.where(np.isfinite(a), a, 1e300).tolist()


def _from_json(a) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return np.where(a >= 1e299, np.nan, a)


class BedStreaming(Callback):
    """Samples the band's mean u at stations along the bed `samples_per_period` times a period;
    over the last `window` periods it takes each station's first and second harmonics, the
    edge streaming u_s from the first, U, and dU/dx, and the band's mean now, M: the last
    quarter period's with both harmonics taken out, over the interval after each sample
    (`band_means`). Each sample it moves the band's u by
    (u_s - M) dt / tau plus a held acceleration F dt, F += (u_s - M) dt / tau_i^2 (tau =
    relaxation periods, tau_i = INTEGRAL_TIME tau).

    The edge streaming is a velocity condition, not a force: the band's momentum goes on into
    the water above it as fast as the scheme carries it (a closed cell's return flow, its
    viscosity), and a relaxation alone settles short of u_s by that loss. The held part F grows
    until it carries the loss, so the band's mean reaches u_s. Nothing is imposed until a whole
    window is in."""

    # the held part's time over the relaxation's (docs/theory/bed-layer.md: a model of the loop)
    INTEGRAL_TIME = 3.0
    # the largest |dU/ds| / omega at which a face's station takes part (the study's standing
    # wave over the flat bed: U0 k / omega = 0.15); the flat bed's stations are not cut
    MAX_FACE_EXCURSION = 0.3

    stateful = True
    samples_per_period = 32
    stations_per_spacing = 0.5  # a station 2 dx wide: a few particles of each band row

    def __init__(self, model: Model, spec: BedLayerSpec, out: Path | None = None):
        self.model, self.spec, self.out = model, spec, out
        period = 2.0 * math.pi / spec.omega
        self.interval = period / self.samples_per_period
        self.schedule = Schedule(self.interval)
        width = spec.spacing / self.stations_per_spacing
        nst = max(1, int(math.ceil((spec.x1 - spec.x0) / width)))
        self.width = (spec.x1 - spec.x0) / nst
        self.x = spec.x0 + (np.arange(nst) + 0.5) * self.width
        bed = np.array([spec.bed_level(float(x)) for x in self.x])
        flat = np.abs(bed - spec.bed_z) <= 0.5 * spec.spacing
        face, slope = (face_stations(self.x, self.width, bed, flat, spec) if spec.faces
                       else (np.zeros(nst, dtype=bool), np.zeros(nst)))
        secant = np.sqrt(1.0 + slope * slope)
        # stations over anything else (a vertical face, a crest, the corner at a toe) take no
        # part; over a face the band is `thickness` deep across it
        self.band_top = np.where(flat, spec.bed_z + spec.thickness,
                                 np.where(face, bed + spec.thickness * secant, -np.inf))
        self.bed, self.slope, self.face = bed, slope, face
        self.tx, self.tz, self.secant = 1.0 / secant, slope / secant, secant
        # the fits run over each part of the bed alone: U turns with the bed at a toe
        self.parts = [part for part in (flat, face) if part.any()]
        self.n_samples = self.samples_per_period * spec.window
        self.ring = np.full((self.n_samples, nst), np.nan)  # each sample's station mean
        self.impulses = np.zeros((self.n_samples, nst))  # the nudge that followed it
        self.taken = 0
        # half the fit's reach: a sixteenth of a wave length, and four stations at least (the
        # cubic's five stations at a closed flume's ends)
        self.half_width = max(4.0 * self.width, math.pi / (8.0 * spec.wavenumber))
        self._sum = np.zeros(nst)
        self._count = np.zeros(nst)
        self.held = np.zeros(nst)  # F, the held acceleration per station (m/s2)
        self.last = None  # the last window's (U, M, u_s) per station
        self.history = []  # per sample once imposing: t and the stations' mean M, u_s, F
        # per whole period since the first window (t at its end): each station's band mean and
        # u_s over it, so that an analysis over several periods reads the band over its own
        # window, not the last period's alone
        self.periods = []

    def __call__(self, sim) -> None:
        m, spec = self.model, self.spec
        sample_bed_band(m.S, m.n, spec.x0, self.width, self.band_top, self.slope, self.tx,
                        self.tz, self._sum, self._count)
        slot = self.taken % self.n_samples
        with np.errstate(invalid="ignore", divide="ignore"):
            self.ring[slot] = self._sum / self._count
        self.impulses[slot] = 0.0
        self.taken += 1
        if self.taken < self.n_samples:
            return
        # the ring in time order: sample j of it was taken at t0 + j dt
        order = -(self.taken % self.n_samples)
        ring = np.roll(self.ring, order, axis=0)
        impulses = np.roll(self.impulses, order, axis=0)
        t = (self.taken - self.n_samples + np.arange(self.n_samples)) * self.interval
        valid = np.isfinite(ring).all(axis=0)
        u = np.where(valid, ring, 0.0)
        first = harmonic(u, t, spec.omega)
        now, whole = band_means(u, impulses, t, spec.omega, self.samples_per_period // 4)
        # U, the mean now and the window's mean, smoothed by one fit over the valid stations
        fields = np.where(valid[:, None], np.column_stack([first, now, whole]), np.nan)
        value = np.full(fields.shape, np.nan, dtype=complex)
        slope = np.full(fields.shape, np.nan, dtype=complex)
        for part in self.parts:
            v, d = local_fit(self.x, fields, (valid & part).astype(float), self.half_width,
                             spec.period_length)
            value[part], slope[part] = v[part], d[part]
        amp, now, mean = value[:, 0], value[:, 1].real, value[:, 2].real
        slope = slope[:, 0] / self.secant  # d/ds along the bed from d/dx
        target = edge_streaming(amp, slope, spec.omega)
        # the formula is the first term in the orbit's excursion over the length that U changes
        # over, |dU/ds| / omega: where the wave steepens up a face it takes no part
        steep = self.face & (np.abs(slope) / spec.omega > self.MAX_FACE_EXCURSION)
        ok = np.isfinite(target) & np.isfinite(now) & (self.band_top > -np.inf) & ~steep
        tau = spec.relaxation * 2.0 * math.pi / spec.omega
        error = np.where(ok, target - now, 0.0)
        self.held += error * self.interval / (self.INTEGRAL_TIME * tau) ** 2
        du = np.where(ok, error / tau + self.held, 0.0) * self.interval
        self.impulses[slot] = du
        nudge_bed_band(m.S, m.n, spec.x0, self.width, self.band_top, self.slope, self.tx,
                       self.tz, du)
        self.last = (amp, mean, np.where(ok, target, np.nan))
        if self.taken % self.samples_per_period == 0:
            self.periods.append((float(sim.model.t), mean.copy(), self.last[2].copy()))
        if ok.any():
            self.history.append((sim.model.t, float(mean[ok].mean()), float(target[ok].mean()),
                                 float(self.held[ok].mean())))

    def state(self):
        return {"ring": _to_json(self.ring), "impulses": self.impulses.tolist(),
                "taken": self.taken, "held": self.held.tolist(),
                "periods": [[t, _to_json(mu), _to_json(us)] for t, mu, us in self.periods]}

    def restore(self, state) -> None:
        ring = np.asarray(state["ring"], dtype=float)
        if ring.shape != self.ring.shape:
            raise CheckpointMismatch(f"the checkpoint's bed-layer stations are {ring.shape}, the "
                                     f"case's {self.ring.shape}: it belongs to another bed_layer")
        if "impulses" not in state:
            raise CheckpointMismatch("the checkpoint's bed layer keeps no nudges: an older csph "
                                     "wrote it; run the case again without --resume")
        self.ring = _from_json(ring)
        self.impulses = np.asarray(state["impulses"], dtype=float)
        self.taken = int(state["taken"])
        self.held = np.asarray(state["held"], dtype=float)
        self.periods = [(float(t), _from_json(mu), _from_json(us))
                        for t, mu, us in state["periods"]]

    def finalize(self, sim) -> None:
        """bed_layer.csv: each station's near-bed amplitude and phase, its band's mean and the
        edge streaming imposed, over the last window; bed_layer_history.csv: their means over
        the stations at every sample since the first window (how the band came to u_s);
        bed_layer_periods.csv: each station's band mean and edge streaming over each whole
        period since the first window, t at the period's end."""
        if self.out is None or self.last is None:
            return
        amp, mean, target = self.last
        rows = ["x_m,amplitude_m_s,phase_rad,band_mean_m_s,edge_streaming_m_s,held_m_s2,bed_m,"
                "slope"]
        for x, a, mu, us, f, b, s in zip(self.x, amp, mean, target, self.held, self.bed,
                                         self.slope, strict=True):
            rows.append(f"{x:.6g},{abs(a):.6g},{np.angle(a):.6g},{mu:.6g},{us:.6g},{f:.6g},"
                        f"{b:.6g},{s:.6g}")
        (self.out / "bed_layer.csv").write_text("\n".join(rows) + "\n")
        lines = ["t_s,band_mean_m_s,edge_streaming_m_s,held_m_s2"]
        lines += [f"{t:.6g},{mu:.6g},{us:.6g},{f:.6g}" for t, mu, us, f in self.history]
        (self.out / "bed_layer_history.csv").write_text("\n".join(lines) + "\n")
        lines = ["t_s,x_m,band_mean_m_s,edge_streaming_m_s"]
        lines += [f"{t:.6g},{x:.6g},{mu:.6g},{us:.6g}" for t, means, targets in self.periods
                  for x, mu, us in zip(self.x, means, targets, strict=True)]
        (self.out / "bed_layer_periods.csv").write_text("\n".join(lines) + "\n")

"""Linear theory of a flume's start-up: what a ramped paddle's waves look like at a gauge, time
by time, in a flume closed by a reflecting wall, before anything is steady.

A validation window taken a few wave periods after the start is not a steady state: the ramp's
wave train overshoots behind its front, and the paddle's re-reflection of the wall's wave
arrives before the window's end. So a standing amplitude measured there is not H even in exact
linear theory; this module gives the value that linear theory does give for the same flume,
window and measurement, the reference against which a solver's loss is judged.

The paddle's excursion at the still-water level is csph's (model/paddle.py): X(t) = g(t) (S/2)
sin(omega t), g = (1 - cos(pi t / t_ramp)) / 2 up to t_ramp, then 1. Each frequency of it makes
a progressive wave of amplitude (H/S)(omega) times its excursion (Biesel's transfer,
theory.wavemaker_height_to_stroke; the evanescent near field is left out, so use it a depth or
more from the paddle) travelling at its own k(omega). The wall at W reflects everything, and
the paddle, rigid in linear theory, reflects everything that comes back: the field is the
incident wave plus its images at 2nW +- x.
"""

import math
from functools import lru_cache

import numpy as np

from .theory import wavemaker_height_to_stroke, wavenumber


def paddle_ramp(t: np.ndarray, t_ramp: float) -> np.ndarray:
    """csph's start-up ramp g(t): (1 - cos(pi t / t_ramp)) / 2 up to t_ramp, then 1."""
    t = np.asarray(t, dtype=float)
    if t_ramp <= 0.0:
        return np.where(t >= 0.0, 1.0, 0.0)
    return np.where(t < t_ramp, 0.5 * (1.0 - np.cos(np.pi * np.clip(t, 0.0, t_ramp) / t_ramp)),
                    1.0) * (t >= 0.0)


@lru_cache(maxsize=4)  # a report asks for the surface and the velocity of the same flume
def _source(t_end: float, kind: str, height: float, period: float, depth: float, ramp: float,
            hinge_z: float, dt: float | None, g: float):
    """The paddle's waves at the paddle, frequency by frequency: (times, omega, k, spectrum)."""
    omega0 = 2.0 * math.pi / period
    stroke = height / wavemaker_height_to_stroke(kind, period, depth, hinge_z, g)
    dt = dt or period / 50.0
    n = int(math.ceil(8.0 * t_end / dt)) + 1
    tt = np.arange(n) * dt
    off = np.where(tt <= t_end, 1.0, 1.0 - paddle_ramp(tt - t_end, 2.0 * period))
    excursion = paddle_ramp(tt, ramp) * off * 0.5 * stroke * np.sin(omega0 * tt)
    spectrum = np.fft.rfft(excursion)
    omega = 2.0 * math.pi * np.fft.rfftfreq(n, dt)
    k = np.zeros_like(omega)
    transfer = np.zeros_like(omega)
    # the ramp's spectrum lies near omega0; far above it the transfer's sinh overflows and
    # nothing is left to carry
    for i in np.nonzero((omega > 0.0) & (omega < 8.0 * omega0))[0]:
        p = 2.0 * math.pi / omega[i]
        k[i] = wavenumber(p, depth, g)
        transfer[i] = wavemaker_height_to_stroke(kind, p, depth, hinge_z, g)
    return tt, omega, k, spectrum * transfer


def _field(x, t_end: float, wall_x: float | None, images: int, waves, reach: float,
           factor=None, reflected_sign: float = 1.0):
    """Sum the incident wave and its images at each x; `factor` (per frequency) turns the
    surface into another linear quantity, `reflected_sign` its sign for the waves that
    travel -x (-1 for a velocity).

    An image further than `reach` (sqrt(g d) t_end: no linear wave is faster) cannot arrive
    by t_end and is left out: summed, its slow high-frequency tail would wrap round the
    FFT's period into the window (by 2 % of H at 1 m in a 12 m flume)."""
    tt, omega, k, source = waves
    n = tt.size
    if factor is not None:
        source = source * factor

    def travelled(distance: float) -> np.ndarray:
        return np.fft.irfft(source * np.exp(-1j * k * distance), n=n)

    x = np.atleast_1d(np.asarray(x, dtype=float))
    keep = tt <= t_end + 1e-9
    out = np.zeros((int(keep.sum()), x.size))
    for j, xj in enumerate(x):
        if wall_x is None:
            out[:, j] = travelled(xj)[keep]
            continue
        total = travelled(xj)
        for m in range(images):
            reflected, again = 2 * (m + 1) * wall_x - xj, 2 * (m + 1) * wall_x + xj
            if reflected <= reach:
                total += reflected_sign * travelled(reflected)
            if again <= reach and m + 1 < images:
                total += travelled(again)
        out[:, j] = total[keep]
    return tt[keep], out


def flume_surface(x, t_end: float, *, kind: str, height: float, period: float, depth: float,
                  ramp: float, wall_x: float | None = None, hinge_z: float = 0.0,
                  images: int = 6, dt: float | None = None, g: float = 9.81):
    """Linear surface elevation at distances `x` (m) from the paddle's rest position, sampled
    every dt from 0 to t_end: (t, eta[n_t, n_x]).

    wall_x None: an open flume (the incident wave alone). Otherwise the flume is closed by a
    vertical wall at wall_x, and `images` round trips of wall and paddle reflections are summed
    (each round trip is 2 wall_x / c_g later, so 6 is exact up to t_end < 12 wall_x / c_g).
    The paddle runs to t_end and is then switched off smoothly; the signal is padded to 8 t_end
    so that no frequency wraps round within [0, t_end].
    """
    waves = _source(t_end, kind, height, period, depth, ramp, hinge_z, dt, g)
    return _field(x, t_end, wall_x, images, waves, math.sqrt(g * depth) * t_end)


def flume_velocity(x, z: float, t_end: float, *, kind: str, height: float, period: float,
                   depth: float, ramp: float, wall_x: float | None = None,
                   hinge_z: float = 0.0, images: int = 6, dt: float | None = None,
                   g: float = 9.81):
    """Linear horizontal velocity at distances `x` from the paddle, height z above the bed:
    each progressive component u = +- omega cosh(kz) / sinh(kd) eta (Dean & Dalrymple 1991,
    sec. 4.3), the sign that of its direction. Arguments as flume_surface."""
    waves = _source(t_end, kind, height, period, depth, ramp, hinge_z, dt, g)
    _, omega, k, _ = waves
    factor = np.zeros_like(omega)
    ok = k > 0.0
    factor[ok] = omega[ok] * np.cosh(k[ok] * z) / np.sinh(k[ok] * depth)
    return _field(x, t_end, wall_x, images, waves, math.sqrt(g * depth) * t_end, factor,
                  reflected_sign=-1.0)


def flume_pressure_head(x, z: float, t_end: float, *, kind: str, height: float, period: float,
                        depth: float, ramp: float, wall_x: float | None = None,
                        hinge_z: float = 0.0, images: int = 6, dt: float | None = None,
                        g: float = 9.81):
    """Linear dynamic pressure over rho g (m of water) at distances `x` from the paddle, height z
    above the bed: each progressive component eta cosh(kz) / cosh(kd), whichever way it travels
    (Dean & Dalrymple 1991, sec. 4.4). Arguments as flume_surface."""
    waves = _source(t_end, kind, height, period, depth, ramp, hinge_z, dt, g)
    _, omega, k, _ = waves
    factor = np.zeros_like(omega)
    ok = k > 0.0
    factor[ok] = np.cosh(k[ok] * z) / np.cosh(k[ok] * depth)
    return _field(x, t_end, wall_x, images, waves, math.sqrt(g * depth) * t_end, factor)

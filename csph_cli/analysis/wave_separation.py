"""Incident and reflected waves from a row of surface gauges, window by window, and what they
say about a flume's absorption: a damping zone's reflection, a paddle's re-reflection."""

import math

import numpy as np

from .standing import harmonic_fit


def _split(c: np.ndarray, xs: np.ndarray, k: float, damping: float):
    """Least squares c ~ A_I e^{-(ik + a) x} + A_R e^{(ik + a) x}: (A_I, A_R, residual)."""
    basis = np.column_stack([np.exp(-(1j * k + damping) * xs), np.exp((1j * k + damping) * xs)])
    (a_i, a_r), *_ = np.linalg.lstsq(basis, c, rcond=None)
    return complex(a_i), complex(a_r), float(np.sum(np.abs(basis @ [a_i, a_r] - c) ** 2))


def _harmonics(t, eta, x, omega: float, t_lo: float, t_hi: float):
    win = (t >= t_lo) & (t <= t_hi)
    _, amp, phase = harmonic_fit(t[win], eta[win], omega)
    ok = np.isfinite(amp)
    return amp[ok] * np.exp(-1j * phase[ok]), np.asarray(x, dtype=float)[ok]


def separate(t, eta, x, omega: float, k: float, t_lo: float, t_hi: float,
             damping: float = 0.0) -> tuple[complex, complex]:
    """Complex amplitudes (A_I, A_R) at x = 0 of eta = Re[(A_I e^{-(ik+a)x} + A_R e^{(ik+a)x})
    e^{i omega t}] over [t_lo, t_hi]: the period-T harmonic of each gauge, then a least-squares
    split over the row (Mansard & Funke 1980, at one frequency), with the waves' amplitude
    decay a (1/m, `damping`; each wave loses height in the sense it travels). The gauges
    should span L/2 or more."""
    a_i, a_r, _ = split_row(t, eta, x, omega, k, t_lo, t_hi, damping)
    return a_i, a_r


def split_row(t, eta, x, omega: float, k: float, t_lo: float, t_hi: float,
              damping: float = 0.0) -> tuple[complex, complex, float]:
    """`separate`, with the split's misfit: the RMS of (row - the two waves) over the RMS of
    the row's period-T harmonics (0 for a row that is exactly two such waves)."""
    c, xs = _harmonics(t, eta, x, omega, t_lo, t_hi)
    a_i, a_r, misfit = _split(c, xs, k, damping)
    return a_i, a_r, math.sqrt(misfit / float(np.sum(np.abs(c) ** 2)))


def window_starts(t, period: float, t_from: float, periods: int = 1) -> np.ndarray:
    """Starts of the windows of `periods` whole periods, one period apart, from t_from."""
    return np.arange(t_from, t[-1] - periods * period + 1e-9, period)


def by_period(t, eta, x, period: float, k: float, t_from: float, periods: int = 1,
              damping: float = 0.0) -> dict:
    """`separate` over windows of `periods` whole periods, one period apart, from t_from:
    window starts, A_I, A_R (arrays)."""
    omega = 2.0 * math.pi / period
    starts = window_starts(t, period, t_from, periods)
    pairs = [separate(t, eta, x, omega, k, s, s + periods * period, damping) for s in starts]
    return {"start": starts, "incident": np.array([p[0] for p in pairs]),
            "reflected": np.array([p[1] for p in pairs])}


def damping_rate(t, eta, x, period: float, k: float, starts, periods: int = 1,
                 largest: float = 0.3) -> float:
    """The amplitude decay a (1/m) that fits the row best over the given windows (a grid of
    1e-3/m from 0 to `largest`): the flume's own loss, to carry both waves to x = 0."""
    omega = 2.0 * math.pi / period
    rows = [_harmonics(t, eta, x, omega, s, s + periods * period) for s in starts]
    grid = np.arange(0.0, largest + 1e-12, 1e-3)
    cost = [sum(_split(c, xs, k, a)[2] for c, xs in rows) for a in grid]
    return float(grid[int(np.argmin(cost))])


def paddle_re_reflection(incident, reflected, incident_alone) -> np.ndarray:
    """|A_I - A_I0| / |A_R| per window: what the paddle sends back of the wave that reaches it,
    A_I0 being the incident wave of the same paddle in a flume that reflects nothing (same
    windows). Exact for linear waves in a steady state and in the first round trip alike."""
    return np.abs(np.asarray(incident) - np.asarray(incident_alone)) / np.abs(reflected)

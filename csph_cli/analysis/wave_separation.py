"""Incident and reflected waves from a row of surface gauges, period by period, and what they
say about a flume's absorption: a damping zone's reflection, a paddle's re-reflection."""

import math

import numpy as np

from .standing import harmonic_fit


def separate(t, eta, x, omega: float, k: float, t_lo: float, t_hi: float) -> tuple[complex,
                                                                                  complex]:
    """Complex amplitudes (A_I, A_R) of eta = Re[(A_I e^{-ikx} + A_R e^{ikx}) e^{i omega t}]
    over [t_lo, t_hi]: the period-T harmonic of each gauge, then a least-squares split over
    the row (Mansard & Funke 1980, at one frequency). The gauges should span L/2 or more."""
    win = (t >= t_lo) & (t <= t_hi)
    _, amp, phase = harmonic_fit(t[win], eta[win], omega)
    ok = np.isfinite(amp)
    c = amp[ok] * np.exp(-1j * phase[ok])
    xs = np.asarray(x, dtype=float)[ok]
    basis = np.column_stack([np.exp(-1j * k * xs), np.exp(1j * k * xs)])
    (a_i, a_r), *_ = np.linalg.lstsq(basis, c, rcond=None)
    return complex(a_i), complex(a_r)


def by_period(t, eta, x, period: float, k: float, t_from: float) -> dict:
    """`separate` over each whole period from t_from: window starts, A_I, A_R (arrays)."""
    omega = 2.0 * math.pi / period
    starts = np.arange(t_from, t[-1] - period + 1e-9, period)
    pairs = [separate(t, eta, x, omega, k, s, s + period) for s in starts]
    return {"start": starts, "incident": np.array([p[0] for p in pairs]),
            "reflected": np.array([p[1] for p in pairs])}


def paddle_re_reflection(incident, reflected, incident_alone) -> np.ndarray:
    """|A_I - A_I0| / |A_R| per window: what the paddle sends back of the wave that reaches it,
    A_I0 being the incident wave of the same paddle in a flume that reflects nothing (same
    windows). Exact for linear waves in a steady state and in the first round trip alike."""
    return np.abs(np.asarray(incident) - np.asarray(incident_alone)) / np.abs(reflected)


def envelope_spread(heights: np.ndarray) -> float:
    """(max - min) / mean of a series of per-period wave heights: 0 for a settled envelope."""
    h = np.asarray(heights, dtype=float)
    h = h[np.isfinite(h)]
    return float((h.max() - h.min()) / h.mean()) if h.size else math.nan

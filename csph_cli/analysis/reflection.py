"""Reflection from a partial standing wave, and near-bed velocity maxima along the flume."""

import math

import numpy as np

from .standing import harmonic_fit


def envelope_reflection(amplitudes: np.ndarray, x: np.ndarray, k: float) -> dict:
    """Kr = (Hmax - Hmin) / (Hmax + Hmin) of a partial standing wave from its envelope.

    The period-T amplitude along the flume of incident (a_i) plus reflected (a_r) waves obeys
    A(x)^2 = a_i^2 + a_r^2 + 2 a_i a_r cos(2 k x + phi); a least-squares fit of that form gives
    Hmax = 2 (a_i + a_r) and Hmin = 2 |a_i - a_r| even where no gauge sits exactly on a node or
    an antinode. The gauges should span at least half a wave length.
    """
    a, x = np.asarray(amplitudes, dtype=float), np.asarray(x, dtype=float)
    ok = np.isfinite(a)
    nan = {"Kr": math.nan, "H_max": math.nan, "H_min": math.nan, "H_incident": math.nan,
           "Kr_gauges": math.nan}
    if ok.sum() < 4:
        return nan
    basis = np.column_stack([np.ones(ok.sum()), np.cos(2 * k * x[ok]), np.sin(2 * k * x[ok])])
    (c0, c1, c2), *_ = np.linalg.lstsq(basis, a[ok] ** 2, rcond=None)
    r = min(math.hypot(c1, c2), c0)  # at the bound (Kr = 1) when the fit wants more
    hmax, hmin = 2 * math.sqrt(c0 + r), 2 * math.sqrt(c0 - r)
    amax, amin = float(a[ok].max()), float(a[ok].min())
    return {"Kr": (hmax - hmin) / (hmax + hmin), "H_max": hmax, "H_min": hmin,
            "H_incident": 0.5 * (hmax + hmin),
            "Kr_gauges": (amax - amin) / (amax + amin)}  # from the largest and smallest gauge


def reflection_from_gauges(t, eta, x, period: float, k: float, t_lo: float,
                           t_hi: float) -> dict:
    """Envelope reflection coefficient from surface gauge series eta (n_t, n_x) in a window."""
    win = (t >= t_lo) & (t <= t_hi)
    _, amp, _ = harmonic_fit(t[win], eta[win], 2 * math.pi / period)
    out = envelope_reflection(amp, x, k)
    out["amplitudes"] = amp
    return out


def max_abs_in_window(t, series, t_lo: float, t_hi: float) -> np.ndarray:
    """max |series| over the window, per column (n_t, n_x) -> (n_x,)."""
    win = (t >= t_lo) & (t <= t_hi)
    return np.nanmax(np.abs(np.asarray(series)[win]), axis=0)

"""Cubic-spline smoothing kernel of Monaghan & Lattanzio (1985) in 2D."""

import math

from .jit import kernel, serial


def sigma_2d(h: float) -> float:
    """Normalisation 10 / (7 pi h^2) of eq. (8) in two dimensions."""
    return 10.0 / (7.0 * math.pi * h * h)


@kernel
def cubic_w(q, sigma):
    """Eq. (8): W(q) for q = r / h."""
    if q < 1.0:
        return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return 0.25 * sigma * t * t * t
    return 0.0


@kernel
def cubic_grad_factor(q, r, h, sigma):
    """Eq. (8) differentiated: F with grad_a W_ab = F (r_a - r_b); finite as r -> 0."""
    if q < 1.0:
        return sigma * (-3.0 + 2.25 * q) / (h * h)
    if q < 2.0:
        t = 2.0 - q
        return -0.75 * sigma * t * t / (h * r)
    return 0.0


@serial
def w_of_r(r, h):
    """Eq. (8) as a function of distance, for tests and analysis."""
    return cubic_w(r / h, 10.0 / (7.0 * math.pi * h * h))


@serial
def grad_factor_of_r(r, h):
    """Gradient factor of eq. (8) as a function of distance, for tests and analysis."""
    return cubic_grad_factor(r / h, r, h, 10.0 / (7.0 * math.pi * h * h))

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


def sigma_wendland_2d(h: float) -> float:
    """Normalisation 7 / (4 pi h^2) of the 2D Wendland C2 kernel (support 2h)."""
    return 7.0 / (4.0 * math.pi * h * h)


@kernel
def wendland_w(q, sigma):
    """Wendland (1995) C2 in 2D: W(q) = sigma (1 - q/2)^4 (2q + 1), q < 2."""
    if q < 2.0:
        t = 1.0 - 0.5 * q
        t2 = t * t
        return sigma * t2 * t2 * (2.0 * q + 1.0)
    return 0.0


@kernel
def wendland_grad_factor(q, h, sigma):
    """Wendland C2 differentiated: F with grad_a W_ab = F (r_a - r_b) = -5 sigma (1 - q/2)^3 / h^2,
    finite as r -> 0 (dW/dr = -5 sigma q (1 - q/2)^3 / h)."""
    if q < 2.0:
        t = 1.0 - 0.5 * q
        # the constant apart, so that a gather computes it once, not a division per pair
        return (-5.0 * sigma / (h * h)) * (t * t * t)
    return 0.0


@kernel
def kernel_w(q, sigma, code):
    """W(q) of the run's kernel: code 0 cubic spline, 1 Wendland C2 (one predictable branch)."""
    if code == 1:
        return wendland_w(q, sigma)
    return cubic_w(q, sigma)


@kernel
def kernel_grad_factor(q, r, h, sigma, code):
    """F of the run's kernel, grad_a W_ab = F (r_a - r_b)."""
    if code == 1:
        return wendland_grad_factor(q, h, sigma)
    return cubic_grad_factor(q, r, h, sigma)


@serial
def wendland_of_r(r, h):
    """Wendland C2 as a function of distance, for tests."""
    return wendland_w(r / h, 7.0 / (4.0 * math.pi * h * h))


@serial
def wendland_grad_of_r(r, h):
    """Wendland C2 gradient factor as a function of distance, for tests."""
    return wendland_grad_factor(r / h, h, 7.0 / (4.0 * math.pi * h * h))

"""A periodic flume's start from a linear progressive wave (`initial_wave`).

Over a flat bed at z_b with still depth d, the wave eta = a cos(k x') (x' from the period's
start, k = 2 pi n / period) travels towards +x with omega^2 = g k tanh(k d). Each lattice
column is filled to z_b + d + eta, so that its water's mass is the wave's (to a node), and
each particle takes linear theory's velocity and pressure at its place:

    u = a omega cosh(k s) / sinh(k d) cos(k x'),   w = a omega sinh(k s) / sinh(k d) sin(k x'),
    p = rho g (d - s) + rho g eta cosh(k s) / cosh(k d),     s = z - z_b.

The pressure is handed on as the level `z + p / (rho g)` (the scene's `fluid_surface`), from
which the model starts its densities as it does hydrostatic water. A linear start leaves the
second order free: at ka = 0.1 its bound and free second harmonics are some 5 % of a. Filling
to a node rounds each column's depth: at a = 1.25 dx the filled surface's first harmonic is
0.92 a while the velocities carry a.

A standing wave eta = a cos(k x') sin(omega t) starts at its flat phase instead: the still
lattice as it is, hydrostatic, each particle given

    u = -a omega cosh(k s) / sinh(k d) sin(k x'),   w = a omega sinh(k s) / sinh(k d) cos(k x'),

all its energy kinetic, rho g a^2 / 4 per unit area, and no rounding of the surface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.theory import miche_height


@dataclass(frozen=True)
class WaveStart:
    """The initial wave's parameters."""
    height: float
    wavenumber: float
    omega: float
    depth: float
    standing: bool = False


def wave_start(height: float, wave_lengths: int, period_length: float, depth: float,
               gravity: float, standing: bool = False) -> WaveStart:
    """k, omega of the wave that fits `wave_lengths` times in the period; ValueError (one line)
    past Miche's breaking limit."""
    k = 2.0 * math.pi * wave_lengths / period_length
    steepest = miche_height(k, depth)
    if height >= steepest:
        raise ValueError(f"initial_wave.height: {height:g} m is past Miche's breaking limit "
                         f"{steepest:.3g} m for a wave length of {2 * math.pi / k:.3g} m in "
                         f"{depth:g} m of water; allowed: below it")
    return WaveStart(height, k, math.sqrt(gravity * k * math.tanh(k * depth)), depth, standing)


def lay_wave(fx: np.ndarray, fz: np.ndarray, x0: float, bed: float, wave: WaveStart,
             dx: float, dz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The still lattice's nodes refilled to the wave's surface: a column keeps its nodes below
    bed + d + eta and gains those above its top up to there, so that its water's mass is that
    of d + eta, as the wave's (to a node; dx, dz the columns' and rows' spacing). Returns x,
    z and each node's surface height. A standing wave starts flat: the lattice as it is."""
    if wave.standing:
        return fx, fz, np.full(fx.shape, bed + wave.depth)
    a, k, d = 0.5 * wave.height, wave.wavenumber, wave.depth
    _, first, column = np.unique(np.round((fx - x0) / dx, 6), return_index=True,
                                 return_inverse=True)
    tops = np.full(first.size, -np.inf)
    np.maximum.at(tops, column, fz)
    cx = fx[first]
    rise = int(math.ceil(a / dz)) + 1
    add_x = np.repeat(cx, rise)
    add_z = (tops[:, None] + dz * np.arange(1, rise + 1)[None, :]).ravel()
    x = np.concatenate([fx, add_x])
    z = np.concatenate([fz, add_z])
    surface = bed + d + a * np.cos(k * (x - x0))
    keep = z < surface
    return x[keep], z[keep], surface[keep]


def wave_fields(fx: np.ndarray, fz: np.ndarray, x0: float, bed: float,
                wave: WaveStart) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear theory's pressure level, u and w at the particles (module docstring)."""
    a, k, omega, d = 0.5 * wave.height, wave.wavenumber, wave.omega, wave.depth
    phase = k * (fx - x0)
    if wave.standing:
        s = np.maximum(fz - bed, 0.0)
        amp = a * omega / math.sinh(k * d)
        return (np.full(fx.shape, bed + d), -amp * np.cosh(k * s) * np.sin(phase),
                amp * np.sinh(k * s) * np.cos(phase))
    eta = a * np.cos(phase)
    s = np.maximum(fz - bed, 0.0)
    level = bed + d + eta * np.cosh(k * s) / math.cosh(k * d)
    u = a * omega * np.cosh(k * s) / math.sinh(k * d) * np.cos(phase)
    w = a * omega * np.sinh(k * s) / math.sinh(k * d) * np.sin(phase)
    return level, u, w

"""Analysis helpers (linear wave theory for setting up and checking flume cases)."""

from .theory import (
    breaking_steepness_limit,
    height_for_stroke,
    standing_wave_eta,
    standing_wave_potential,
    standing_wave_u_amplitude,
    standing_wave_velocity,
    stroke_for_height,
    wavelength,
    wavemaker_height_to_stroke,
    wavemaker_height_to_stroke_profile,
    wavenumber,
)

__all__ = [
    "breaking_steepness_limit",
    "height_for_stroke",
    "standing_wave_eta",
    "standing_wave_potential",
    "standing_wave_u_amplitude",
    "standing_wave_velocity",
    "stroke_for_height",
    "wavelength",
    "wavemaker_height_to_stroke",
    "wavemaker_height_to_stroke_profile",
    "wavenumber",
]

"""Particle layout of a case: boundary lines, wet lattice, hydrostatic start."""

from .layout import Scene, SceneError, build_scene

__all__ = ["Scene", "SceneError", "build_scene"]

"""Case files: YAML -> validated :class:`Case` (pydantic v2) with one-line :class:`CaseError`."""

from .loader import CaseError, CaseLoader, case_from_dict, load_case, resolved_yaml
from .schema import (
    SPH,
    Block,
    Breakwater,
    Case,
    Fluid,
    Gauge,
    Gauges,
    Geometry,
    LennardJones,
    Output,
    Time,
    Wavemaker,
)

__all__ = [
    "SPH",
    "Block",
    "Breakwater",
    "Case",
    "CaseError",
    "CaseLoader",
    "Fluid",
    "Gauge",
    "Gauges",
    "Geometry",
    "LennardJones",
    "Output",
    "Time",
    "Wavemaker",
    "case_from_dict",
    "load_case",
    "resolved_yaml",
]

"""Atomic JSON / text summaries (run metadata, diagnostics)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import atomic_write_text


def _to_builtin(obj: Any) -> Any:
    """json ``default`` hook: numpy scalars/arrays and paths are not JSON-serialisable as is."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"Object of type {type(obj).__name__} is not JSON serializable")


def write_json(path: Path | str, data: dict) -> None:
    """Write ``data`` as indented JSON (key order kept) atomically."""
    text = json.dumps(data, indent=2, sort_keys=False, default=_to_builtin)
    atomic_write_text(path, text + "\n")


def write_text(path: Path | str, text: str) -> None:
    """Write ``text`` atomically."""
    atomic_write_text(path, text)

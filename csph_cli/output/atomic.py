"""Atomic file replacement shared by all output writers.

A simulation may be killed at any moment (wall-clock limits, Ctrl-C); readers such as
ParaView or a post-processing script must then see either the previous or the new complete
file, never a truncated one. Writing to a temporary name in the *same* folder and then
``os.replace`` gives that guarantee, because a rename within one file system is atomic.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: Path | str, tmp_path: Path | str | None = None) -> Iterator[Path]:
    """Yield a temporary path to write; on success move it onto ``path``, on error delete it.

    ``tmp_path`` lets callers choose the temporary name (e.g. keep a ``.vtu`` ending so meshio
    infers the format); it must be in the same folder as ``path``.
    """
    path = Path(path)
    tmp = Path(tmp_path) if tmp_path is not None else path.with_name(f".{path.name}.tmp")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path | str, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        # fsync so the rename never lands before the data on a crash of the machine.
        os.fsync(fh.fileno())

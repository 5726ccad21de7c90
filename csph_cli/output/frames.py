"""Particle snapshots as VTU files plus a PVD time collection for ParaView."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

from .atomic import atomic_path, atomic_write_text


class FrameWriter:
    """Write ``frames/frame_NNNNN.vtu`` snapshots and keep ``frames.pvd`` up to date.

    The PVD is rewritten after every frame so that a run killed mid-way still leaves a
    collection that ParaView can open with all frames written so far.
    """

    def __init__(self, out_dir: Path | str) -> None:
        self.out_dir = Path(out_dir)
        self.frames_dir = self.out_dir / "frames"
        self.frames_dir.mkdir(parents=True, exist_ok=True)
        self.pvd_path = self.out_dir / "frames.pvd"
        self._entries: list[tuple[float, str]] = []

    @property
    def count(self) -> int:
        """Number of frames written so far."""
        return len(self._entries)

    def state(self) -> list[list]:
        """What a checkpoint keeps: the (time, file) of every frame so far."""
        return [[t, f] for t, f in self._entries]

    def restore(self, entries: list[list]) -> None:
        """Continue a series from a checkpoint; later frames are written over."""
        self._entries = [(float(t), str(f)) for t, f in entries]

    def write(self, time: float, x, z, u, w, pressure, density, ids, kinds) -> Path:
        """Write one frame (2D x-z data embedded at y = 0) and return its path.

        ``kinds``: 0 fluid, 1 fixed boundary, 2 moving paddle.
        """
        x = np.asarray(x, dtype=np.float64)
        z = np.asarray(z, dtype=np.float64)
        n = x.shape[0]
        zeros = np.zeros(n)
        points = np.column_stack([x, zeros, z])
        velocity = np.column_stack([np.asarray(u, np.float64), zeros, np.asarray(w, np.float64)])
        point_data = {
            "id": np.asarray(ids, dtype=np.int64),
            "kind": np.asarray(kinds, dtype=np.int32),
            "velocity": velocity,
            "pressure": np.asarray(pressure, dtype=np.float64),
            "density": np.asarray(density, dtype=np.float64),
        }
        for name, arr in point_data.items():
            if arr.shape[0] != n:
                raise ValueError(f"{name} has {arr.shape[0]} entries, expected {n}")
        mesh = meshio.Mesh(
            points,
            [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
            point_data=point_data,
        )

        name = f"frame_{len(self._entries):05d}.vtu"
        path = self.frames_dir / name
        # The temporary name keeps the .vtu ending so meshio picks the VTU writer.
        tmp = self.frames_dir / f".{name[:-4]}.tmp.vtu"
        with atomic_path(path, tmp) as tmp_path:
            meshio.write(tmp_path, mesh, file_format="vtu", binary=True)

        self._entries.append((float(time), f"frames/{name}"))
        self._write_pvd()
        return path

    def _write_pvd(self) -> None:
        root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
        coll = ET.SubElement(root, "Collection")
        for time, file in self._entries:
            # repr keeps the full float precision so times round-trip exactly.
            ET.SubElement(coll, "DataSet", timestep=repr(time), group="", part="0", file=file)
        ET.indent(root)
        text = '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
        atomic_write_text(self.pvd_path, text)

    def close(self) -> None:
        """Nothing is held open; kept so callers can treat all writers alike."""


def read_pvd_times(path: Path | str) -> list[float]:
    """Return the ``timestep`` values listed in a PVD collection, in file order."""
    root = ET.parse(path).getroot()
    return [float(ds.get("timestep")) for ds in root.iter("DataSet")]


def read_pvd_files(path: Path | str) -> list[str]:
    """Return the ``file`` entries (relative to the PVD) listed in a PVD collection."""
    root = ET.parse(path).getroot()
    return [ds.get("file") for ds in root.iter("DataSet")]

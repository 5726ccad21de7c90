"""Output writers: ParaView frames, NetCDF gauges, JSON/text summaries (all atomic)."""

from .frames import FrameWriter, read_pvd_times
from .gauges import GaugeWriter
from .summary import write_json, write_text

__all__ = ["FrameWriter", "GaugeWriter", "read_pvd_times", "write_json", "write_text"]

"""Gauge time series (surface elevation, velocity, pressure) in one NetCDF file."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from .atomic import atomic_path

_KINDS = ("surface", "velocity", "pressure", "overtopping", "force", "wall_pressure", "runup")


def _where(x: float, z: float | None) -> str:
    return f"x={x:g} m" if z is None else f"x={x:g} m, z={z:g} m"


def _netcdf_attr(value):
    """netCDF attributes accept only strings, numbers and 1-D arrays of them."""
    if isinstance(value, bool | np.bool_):
        return int(value)
    if value is None:
        return ""
    if isinstance(value, str | int | float | np.number):
        return value
    if isinstance(value, Path):
        return str(value)
    return json.dumps(value, default=str)


class GaugeWriter:
    """Buffer gauge samples in memory and (re)write the whole series on ``flush``.

    The series are short (~1e3-1e5 samples x a few gauges), so rewriting the complete file is
    cheap and, done via a temporary file plus ``os.replace``, means a killed run always leaves
    a complete, readable file.
    """

    def __init__(
        self,
        path: Path | str,
        gauges: list[dict],
        case_yaml: str,
        attrs: dict | None = None,
    ) -> None:
        self.path = Path(path)
        self.case_yaml = case_yaml
        self.global_attrs = {k: _netcdf_attr(v) for k, v in (attrs or {}).items()}
        self._var_attrs: dict[str, dict] = {}
        for g in gauges:
            name, kind, x, z = g["name"], g["kind"], g.get("x"), g.get("z")
            x = None if x is None else float(x)
            z = None if z is None else float(z)
            if kind not in _KINDS:
                raise ValueError(f"gauge {name!r}: kind must be one of {_KINDS}, got {kind!r}")
            pos = ({} if x is None else {"gauge_x": x}) | ({} if z is None else {"gauge_z": z})
            if kind == "force":
                part = g["part"]
                x0, z0 = g.get("about") or (0.0, 0.0)
                pos = {"part": part, "about_x": float(x0), "about_z": float(z0)}
                specs = [
                    (f"{name}_fx", "N/m", f"horizontal force of the water on {part}, per metre "
                     "width"),
                    (f"{name}_fz", "N/m", f"vertical force of the water on {part}, per metre "
                     "width"),
                    (f"{name}_m", "N m/m", f"moment of the water's force on {part} about "
                     f"x={x0:g} m, z={z0:g} m, per metre width (counter-clockwise positive, x "
                     "to the right, z up)"),
                ]
                if part == "paddle":
                    specs.append((f"{name}_power", "W/m", "power the paddle puts into the "
                                  "water, per metre width"))
            elif kind == "wall_pressure":
                pos["diameter"] = float(g["diameter"])
                specs = [(f"{name}_p", "Pa", f"pressure on the wall at {_where(x, z)}, the mean "
                          "over the transducer's face")]
            elif kind == "runup":
                specs = [(name, "m", "run-up: height above still water of the highest wetted "
                          f"point up the face from {_where(x, z)}")]
            elif kind == "surface":
                pos["method"] = g.get("method", "depth")
                read = {"depth": "the water's depth in the column",
                        "threshold": "where the wet fraction falls through 1/2"}[pos["method"]]
                specs = [(name, "m", f"free-surface elevation above still water at x={x:g} m "
                          f"({read})")]
            elif kind == "overtopping":
                specs = [(name, "m3/m", f"volume per metre width passed over x={x:g} m")]
            elif kind == "velocity":
                specs = [
                    (f"{name}_u", "m/s", f"horizontal velocity at {_where(x, z)}"),
                    (f"{name}_w", "m/s", f"vertical velocity at {_where(x, z)}"),
                ]
            else:
                specs = [(f"{name}_p", "Pa", f"pressure at {_where(x, z)}")]
            for var, units, long_name in specs:
                if var in self._var_attrs:
                    raise ValueError(f"duplicate gauge variable {var!r}")
                self._var_attrs[var] = {"units": units, "long_name": long_name, **pos, "kind": kind}
        self._times: list[float] = []
        self._values: dict[str, list[float]] = {v: [] for v in self._var_attrs}

    @property
    def variables(self) -> list[str]:
        """Variable names, in gauge order."""
        return list(self._var_attrs)

    def append(self, time: float, values: dict[str, float]) -> None:
        """Buffer one sample; variables missing from ``values`` are stored as NaN."""
        unknown = set(values) - set(self._values)
        if unknown:
            # A typo would otherwise silently produce an all-NaN series.
            raise ValueError(f"unknown gauge variables: {sorted(unknown)}")
        self._times.append(float(time))
        for var, series in self._values.items():
            v = values.get(var)
            series.append(math.nan if v is None else float(v))

    def state(self) -> dict:
        """What a checkpoint keeps: the series so far."""
        return {"time": list(self._times), "values": {k: list(v) for k, v in
                                                      self._values.items()}}

    def restore(self, state: dict) -> None:
        """Continue the series of a checkpoint (samples after it are dropped)."""
        self._times = [float(t) for t in state["time"]]
        self._values = {k: [float(v) for v in state["values"][k]] for k in self._values}

    def to_dataset(self) -> xr.Dataset:
        """The series so far as an xarray Dataset (what ``flush`` writes)."""
        time = np.asarray(self._times, dtype=np.float64)
        data_vars = {
            var: (("time",), np.asarray(self._values[var], dtype=np.float64), attrs)
            for var, attrs in self._var_attrs.items()
        }
        ds = xr.Dataset(data_vars, coords={"time": ("time", time, {"units": "s"})})
        ds.attrs = {"case": self.case_yaml, **self.global_attrs}
        return ds

    def flush(self) -> None:
        """Write the complete series so far to ``path`` atomically."""
        with atomic_path(self.path, self.path.with_suffix(".nc.tmp")) as tmp:
            self.to_dataset().to_netcdf(tmp, engine="netcdf4")

    def close(self) -> None:
        """Final flush; nothing is held open between flushes."""
        self.flush()

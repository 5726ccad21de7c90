"""`csph sweep`'s results: one row per run in sweep.csv and sweep.nc, the sweep's totals in
sweep.json. The summary's scalars are flattened generically (nested keys joined with "."), so a
number the runner adds to summary.json shows up here without a change."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

from ..output import write_json, write_text
from ..output.atomic import atomic_path

SCALAR = (bool, int, float, str)


def flatten(data: dict, prefix: str = "") -> dict:
    """The scalars of a nested mapping, keys joined with "."; lists are left out."""
    out = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        elif value is None or isinstance(value, SCALAR):
            out[name] = value
    return out


def _cell(value: Any) -> Any:
    """A parameter value as one table cell: scalars as they are, lists and mappings as JSON."""
    return value if value is None or isinstance(value, SCALAR) else json.dumps(value)


def table_rows(records: list[dict], parameters: list[str]) -> list[dict]:
    """One flat row per run: its name, case, parameters, status, then the summary's scalars."""
    rows = []
    for rec in records:
        s = rec.get("summary") or {}
        row = {"run": rec["name"], "case": rec["case"], "case_file": rec["case_file"]}
        row.update({k: _cell(rec["parameters"].get(k)) for k in parameters})
        row.update({"status": rec["status"], "reused": rec["reused"],
                    "particles": (s["n_fluid"] + s["n_boundary"]) if s else None,
                    "task_wall_s": rec.get("task_wall_s"), "error": rec.get("error")})
        for key, value in flatten(s).items():
            row.setdefault(key, value)
        rows.append(row)
    return rows


def _columns(rows: list[dict]) -> list[str]:
    cols: dict[str, None] = {}
    for row in rows:
        cols.update(dict.fromkeys(row))
    return list(cols)


def write_csv(path: Path, rows: list[dict]) -> None:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=_columns(rows), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "" if v is None else v for k, v in row.items()})
    write_text(path, buf.getvalue())


def write_netcdf(path: Path, rows: list[dict]) -> None:
    """The same table as a NetCDF dataset on dimension `run`: numbers as float64 (NaN where a
    run has none), everything else as text (booleans as "true" / "false")."""
    import numpy as np
    import xarray as xr

    names = [r["run"] for r in rows]
    data = {}
    for col in _columns(rows):
        if col == "run":
            continue
        values = [r.get(col) for r in rows]
        given = [v for v in values if v is not None]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in given):
            if given and len(given) == len(values) and all(isinstance(v, int) for v in given):
                data[col] = ("run", np.array(values, dtype=np.int64))
            else:  # with NaN for a run without it (a column of none at all is all NaN)
                data[col] = ("run", np.array([math.nan if v is None else float(v)
                                              for v in values]))
        else:
            text = ["" if v is None else ("true" if v is True else "false" if v is False
                                          else str(v)) for v in values]
            data[col] = ("run", np.array(text, dtype=object))
    ds = xr.Dataset(data, coords={"run": np.array(names, dtype=object)})
    with atomic_path(path, path.with_name(f".{path.stem}.tmp.nc")) as tmp:
        ds.to_netcdf(tmp)


def write_results(out: Path, records: list[dict], parameters: list[str], meta: dict) -> None:
    """sweep.csv, sweep.nc and sweep.json in the sweep folder."""
    rows = table_rows(records, parameters)
    write_csv(out / "sweep.csv", rows)
    write_netcdf(out / "sweep.nc", rows)
    runs = [{"name": r["name"], "dir": r["name"], "case": r["case"], "case_file": r["case_file"],
             "parameters": r["parameters"], "case_hash": r["case_hash"], "status": r["status"],
             "reused": r["reused"], "resumed": r.get("resumed", False),
             "task_wall_s": r.get("task_wall_s"),
             "wall_time_s": (r.get("summary") or {}).get("wall_time_s"),
             "error": r.get("error")} for r in records]
    write_json(out / "sweep.json", {**meta, "runs": runs})

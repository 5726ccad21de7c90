"""The preset's fluid pairs taken once (model/pairs_once.fluid_pairs_once) in tiles of other
sizes, and as an earlier commit took them, on the same state in one process, alternated
(docs/developer/performance.md). Usage:
    .venv/bin/python docs/scripts/pairs_tiles_ab.py THREADS [BASE_COMMIT] [SIZES]
SIZES: tiles as COLUMNSxROWS, comma separated (default 4x1000,8x8,16x16,32x32); BASE_COMMIT:
the commit whose pairs_once.py is the baseline (default c94412b, columns in 2 reach + 1
passes). Each variant is the module's source with its imports made absolute and, for the tiles,
TILE_COLUMNS and TILE_ROWS made arguments, compiled from a temporary folder.
"""
import importlib.util
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numba
import numpy as np

from csph_cli.model import params as pm
from csph_cli.model.pairs_once import ACC_ROWS
from csph_cli.workflows import bench

ROOT = Path(__file__).resolve().parents[2]
MODULE = "csph_cli/model/pairs_once.py"


def load(name: str, source: str, folder: Path):
    source = source.replace("from .", "from csph_cli.model.")
    path = folder / f"{name}.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(threads: int, base: str, tiles: list) -> None:
    numba.set_num_threads(threads)
    here = (ROOT / MODULE).read_text()
    sized = re.sub(r"def fluid_pairs_once\(S, n, prm, cstart, acc\):",
                   "def fluid_pairs_once(S, n, prm, cstart, acc, tile_columns, tile_rows):", here)
    sized = sized.replace("max(TILE_COLUMNS,", "max(tile_columns,").replace(
        "max(TILE_ROWS,", "max(tile_rows,")
    old = subprocess.run(["git", "show", f"{base}:{MODULE}"], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    with tempfile.TemporaryDirectory() as folder:
        tiled = load("pairs_once_tiled", sized, Path(folder))
        before = load("pairs_once_before", old, Path(folder))
        for size in (20000, 100000):
            one_size(size, threads, base, tiles, tiled, before)


def one_size(size: int, threads: int, base: str, tiles: list, tiled, before) -> None:
    reps = 20 if size < 50000 else 8
    model = bench.settled_model(size)
    S, prm, cstart, n = model.S, model.prm, model.cstart, model.n
    acc = np.zeros((n, ACC_ROWS))
    runs = {base: lambda: before.fluid_pairs_once(S, n, prm, cstart, acc)}
    for c, r in tiles:
        runs[f"{c}x{r}"] = (lambda c=c, r=r: tiled.fluid_pairs_once(S, n, prm, cstart, acc, c,
                                                                    r))
    medians = bench.alternated_medians(runs, reps)
    ref = medians[base]
    cells = f"{int(prm[pm.NCX])} x {int(prm[pm.NCZ])} cells"
    ratios = "  ".join(f"{k} {ref / medians[k]:.3f}x" for k in runs if k != base)
    print(f"threads {threads}, {n} particles, {cells}: {base} {ref * 1e3:.2f} ms; {ratios}")


if __name__ == "__main__":
    sizes = sys.argv[3] if len(sys.argv) > 3 else "4x1000,8x8,16x16,32x32"
    main(int(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else "c94412b",
         [tuple(int(v) for v in s.split("x")) for s in sizes.split(",")])

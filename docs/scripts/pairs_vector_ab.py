"""The preset's fluid pairs taken once (model/pairs_once.fluid_pairs_once) against a form whose
inner loop LLVM vectorises, on the same state in one process, alternated
(docs/notes/2026-12-speed.md). Usage:
    .venv/bin/python docs/scripts/pairs_vector_ab.py THREADS
The variant cuts each neighbour range into blocks of BLOCK candidates: a branch-free loop
computes every candidate's r^2, kernel gradient factor and 1 / ((r^2 + eta^2)(rho_a + rho_b))
into a per-thread scratch (packed square roots and divisions, 4 doubles a ymm register), then
the candidates within the support take the terms from it in the same order as today, so the
sums are the same to the bit. It is pairs_once.py's source with that loop put in, compiled
from a temporary folder; the script checks the bits and that the variant's loop is packed.
"""
import importlib.util
import re
import sys
import tempfile
from pathlib import Path

import numba
import numpy as np

from csph_cli.model.pairs_once import ACC_ROWS
from csph_cli.workflows import bench


def _sibling(name: str):
    """A script beside this one, by its path (the folder is not a package nor on sys.path)."""
    spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{name}.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


load = _sibling("pairs_tiles_ab").load  # a module's source compiled from a temporary folder
ROOT = Path(__file__).resolve().parents[2]
MODULE = "csph_cli/model/pairs_once.py"
BLOCK = 64

GEOMETRY = '''
@kernel
def block_geometry(S, lo, count, xa_image, za, rho_a, inv_h, grad_scale, eta2, buf):
    """r^2, F and 1 / ((r^2 + eta^2)(rho_a + rho_b)) of candidates lo .. lo + count - 1, all
    of them, without a branch (F is the Wendland factor's polynomial: garbage beyond 2h, where
    the caller does not read it)."""
    for j in range(count):
        b = lo + j
        dx = xa_image - S[X, b]
        dz = za - S[Z, b]
        r2 = dx * dx + dz * dz
        t = 1.0 - 0.5 * (math.sqrt(r2) * inv_h)
        buf[0, j] = r2
        buf[1, j] = grad_scale * (t * t * t)
        buf[2, j] = 1.0 / ((r2 + eta2) * (rho_a + S[RHO, b]))


'''

INNER_OLD = """                for b in range(max(first, a + 1), last):
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    r2 = dx * dx + dz * dz
                    if r2 >= support2:
                        continue
                    r = math.sqrt(r2)
                    grad_f = kernel_grad_factor(r * inv_h, r, h, sigma, 1)
"""
INNER_NEW = f"""                for lo in range(max(first, a + 1), last, {BLOCK}):
                  count = min({BLOCK}, last - lo)
                  block_geometry(S, lo, count, xa_image, za, rho_a, inv_h,
                                 -5.0 * sigma / (h * h), eta2, buf)
                  for j in range(count):
                    r2 = buf[0, j]
                    if r2 >= support2:
                        continue
                    b = lo + j
                    dx = xa_image - S[X, b]
                    dz = za - S[Z, b]
                    grad_f = buf[1, j]
"""


def variant_source(source: str) -> str:
    """pairs_once.py with the blocked inner loop (module docstring)."""
    assert INNER_OLD in source, "pairs_once.cell_pairs_once's inner loop has changed"
    out = source.replace(INNER_OLD, INNER_NEW)
    # inv_both comes from the scratch; the rest of the body is today's, two columns deeper
    # under the block loop (the indent above is two, so the old lines need none moved)
    out = out.replace("                    inv_both = 1.0 / ((r2 + eta2) * rho_sum)\n",
                      "                    inv_both = buf[2, j]\n")
    out = out.replace("def cell_pairs_once(S, prm, cstart, acc, ix, iz, consts):",
                      "def cell_pairs_once(S, prm, cstart, acc, ix, iz, consts, buf):")
    out = out.replace("def fluid_pairs_once(S, n, prm, cstart, acc):",
                      "def fluid_pairs_once(S, n, prm, cstart, acc, scratch):")
    out = out.replace("cell_pairs_once(S, prm, cstart, acc, ix, iz, consts)\n"
                      "                before",
                      "cell_pairs_once(S, prm, cstart, acc, ix, iz, consts, scratch[t])\n"
                      "                before")
    out = re.sub(r"cell_pairs_once\(S, prm, cstart, acc, ix, iz, consts\)\n",
                 "cell_pairs_once(S, prm, cstart, acc, ix, iz, consts, scratch[0])\n", out)
    out = out.replace("@kernel\ndef cell_pairs_once", GEOMETRY.lstrip("\n") + "@kernel\n"
                      "def cell_pairs_once")
    return out


def packed_ops(dispatcher) -> int:
    """Packed double-precision instructions on ymm registers in the compiled code."""
    return sum(len(re.findall(r"\tv\w+pd\s[^\n]*%ymm", asm))
               for asm in dispatcher.inspect_asm().values())


def one_size(size: int, threads: int, today, blocked) -> None:
    reps = 20 if size < 50000 else 8
    model = bench.settled_model(size)
    S, prm, cstart, n = model.S, model.prm, model.cstart, model.n
    acc_today = np.zeros((n, ACC_ROWS))
    acc_blocked = np.zeros((n, ACC_ROWS))
    scratch = np.zeros((numba.get_num_threads(), 3, BLOCK))
    runs = {"today": lambda: today.fluid_pairs_once(S, n, prm, cstart, acc_today),
            "blocked": lambda: blocked.fluid_pairs_once(S, n, prm, cstart, acc_blocked, scratch)}
    medians = bench.alternated_medians(runs, reps)
    same = np.array_equal(acc_today, acc_blocked)
    print(f"threads {threads}, {n} particles: today {medians['today'] * 1e3:.2f} ms, blocked "
          f"{medians['blocked'] * 1e3:.2f} ms, {medians['today'] / medians['blocked']:.3f}x; "
          f"the same bits: {same}; packed ymm instructions: today "
          f"{packed_ops(today.fluid_pairs_once)}, blocked {packed_ops(blocked.fluid_pairs_once)}")


def main(threads: int) -> None:
    numba.set_num_threads(threads)
    source = (ROOT / MODULE).read_text()
    with tempfile.TemporaryDirectory() as folder:
        today = load("pairs_once_today", source, Path(folder))
        blocked = load("pairs_once_blocked", variant_source(source), Path(folder))
        for size in (20000, 100000):
            one_size(size, threads, today, blocked)


if __name__ == "__main__":
    main(int(sys.argv[1]))

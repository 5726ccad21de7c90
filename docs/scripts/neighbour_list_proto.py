"""Issue 27's next roads, measured on a prototype before the model is touched: the modern
gather's fluid-fluid arithmetic (Wendland gradient, continuity, pressure, laminar term, a
density diffusion; about 60 flops a pair) over a jittered lattice, three ways, in one process,
alternated (docs/developer/performance.md):
- cells: each particle searches the 3 x 3 cells of side 2h around it (row-major order, so one
  contiguous range a cell row), every pair computed from both sides, as the model does;
- list: a neighbour list within 2h + skin, built from the cells, every pair from both sides;
- half list: each pair once (j > i), both particles' sums written, into one accumulator per
  thread, summed after.
Usage: .venv/bin/python docs/scripts/neighbour_list_proto.py THREADS [N]
"""
import math
import statistics
import sys
import time

import numba
import numpy as np
from numba import njit, prange

H = 2.0  # h in spacings
SUPPORT = 2.0 * H
SIGMA = 7.0 / (4.0 * math.pi * H * H)  # Wendland C2, 2D
SKIN = 0.2 * H
NU, DELTA, C0, ETA2 = 1e-6, 0.1, 20.0, 0.01 * H * H


@njit(cache=True, inline="always")
def pair_terms(dx, dz, du, dw, rho_a, rho_b, p_a, p_b, m_b):
    """(drho, ax, az) that b gives a, at r^2 = dx^2 + dz^2 within the support."""
    r = math.sqrt(dx * dx + dz * dz)
    q = r / H
    t = 1.0 - 0.5 * q
    f = -5.0 * SIGMA / (H * H) * t * t * t  # dW/dr / r
    gx, gz = f * dx, f * dz
    vdotg = du * gx + dw * gz
    drho = m_b * vdotg
    rdotg = dx * gx + dz * gz
    inv = 1.0 / (dx * dx + dz * dz + ETA2)
    drho += DELTA * H * C0 * 2.0 * (rho_b - rho_a) * rdotg * inv * m_b / rho_b
    pres = -m_b * (p_a + p_b) / (rho_a * rho_b)
    visc = 4.0 * NU * m_b * rdotg * inv / (rho_a + rho_b)
    return drho, pres * gx + visc * du, pres * gz + visc * dw


@njit(cache=True, inline="always")
def pair_terms_both(dx, dz, du, dw, rho_a, rho_b, p_a, p_b, m_a, m_b):
    """pair_terms for a and for b at once, sharing the root, the kernel and the products."""
    r = math.sqrt(dx * dx + dz * dz)
    q = r / H
    t = 1.0 - 0.5 * q
    f = -5.0 * SIGMA / (H * H) * t * t * t
    gx, gz = f * dx, f * dz
    vdotg = du * gx + dw * gz
    rdotg = dx * gx + dz * gz
    inv = 1.0 / (dx * dx + dz * dz + ETA2)
    diff = DELTA * H * C0 * 2.0 * (rho_b - rho_a) * rdotg * inv
    pres = -(p_a + p_b) / (rho_a * rho_b)
    visc = 4.0 * NU * rdotg * inv / (rho_a + rho_b)
    ax, az = pres * gx + visc * du, pres * gz + visc * dw
    return (m_b * (vdotg + diff / rho_b), m_b * ax, m_b * az,
            m_a * (vdotg - diff / rho_a), -m_a * ax, -m_a * az)


@njit(cache=True, parallel=True)
def gather_cells(x, z, u, w, rho, p, m, cstart, ncx, out):
    n = x.size
    s2 = SUPPORT * SUPPORT
    for i in prange(n):
        ix, iz = int(x[i] / SUPPORT), int(z[i] / SUPPORT)
        a0 = a1 = a2 = 0.0
        for jz in range(max(iz - 1, 0), min(iz + 2, cstart.size // ncx)):
            lo = cstart[jz * ncx + max(ix - 1, 0)]
            hi = cstart[jz * ncx + min(ix + 2, ncx)] if ix + 2 < ncx else cstart[(jz + 1) * ncx]
            for j in range(lo, hi):
                dx, dz = x[i] - x[j], z[i] - z[j]
                if dx * dx + dz * dz >= s2 or j == i:
                    continue
                d0, d1, d2 = pair_terms(dx, dz, u[i] - u[j], w[i] - w[j], rho[i], rho[j],
                                        p[i], p[j], m[j])
                a0 += d0
                a1 += d1
                a2 += d2
        out[0, i], out[1, i], out[2, i] = a0, a1, a2


@njit(cache=True, parallel=True)
def build_list(x, z, cstart, ncx, reach, half, nbr, count):
    n = x.size
    r2 = reach * reach
    for i in prange(n):
        ix, iz = int(x[i] / SUPPORT), int(z[i] / SUPPORT)
        c = 0
        for jz in range(max(iz - 1, 0), min(iz + 2, cstart.size // ncx)):
            lo = cstart[jz * ncx + max(ix - 1, 0)]
            hi = cstart[jz * ncx + min(ix + 2, ncx)] if ix + 2 < ncx else cstart[(jz + 1) * ncx]
            for j in range(lo, hi):
                if j == i or (half and j < i):
                    continue
                dx, dz = x[i] - x[j], z[i] - z[j]
                if dx * dx + dz * dz < r2:
                    if c < nbr.shape[1]:
                        nbr[i, c] = j
                    c += 1
        count[i] = c


@njit(cache=True, parallel=True)
def gather_list(x, z, u, w, rho, p, m, nbr, count, out):
    n = x.size
    s2 = SUPPORT * SUPPORT
    for i in prange(n):
        a0 = a1 = a2 = 0.0
        for k in range(count[i]):
            j = nbr[i, k]
            dx, dz = x[i] - x[j], z[i] - z[j]
            if dx * dx + dz * dz >= s2:
                continue
            d0, d1, d2 = pair_terms(dx, dz, u[i] - u[j], w[i] - w[j], rho[i], rho[j],
                                    p[i], p[j], m[j])
            a0 += d0
            a1 += d1
            a2 += d2
        out[0, i], out[1, i], out[2, i] = a0, a1, a2


@njit(cache=True, parallel=True)
def gather_half(x, z, u, w, rho, p, m, nbr, count, acc, out):
    n = x.size
    s2 = SUPPORT * SUPPORT
    threads = acc.shape[0]
    acc[:] = 0.0
    chunk = (n + threads - 1) // threads
    for t in prange(threads):
        tid = numba.get_thread_id()
        for i in range(t * chunk, min((t + 1) * chunk, n)):
            a0 = a1 = a2 = 0.0
            for k in range(count[i]):
                j = nbr[i, k]
                dx, dz = x[i] - x[j], z[i] - z[j]
                if dx * dx + dz * dz >= s2:
                    continue
                d0, d1, d2, e0, e1, e2 = pair_terms_both(dx, dz, u[i] - u[j], w[i] - w[j],
                                                         rho[i], rho[j], p[i], p[j], m[i],
                                                         m[j])
                a0 += d0
                a1 += d1
                a2 += d2
                acc[tid, 0, j] += e0
                acc[tid, 1, j] += e1
                acc[tid, 2, j] += e2
            acc[tid, 0, i] += a0
            acc[tid, 1, i] += a1
            acc[tid, 2, i] += a2
    for i in prange(n):
        s0 = s1 = s2_ = 0.0
        for t in range(acc.shape[0]):
            s0 += acc[t, 0, i]
            s1 += acc[t, 1, i]
            s2_ += acc[t, 2, i]
        out[0, i], out[1, i], out[2, i] = s0, s1, s2_


def lattice(n: int, seed: int = 7):
    side = int(math.sqrt(n))
    g = np.arange(side) + 0.5
    x, z = np.meshgrid(g, g)
    rng = np.random.default_rng(seed)
    x = x.ravel() + rng.uniform(-0.2, 0.2, side * side)
    z = z.ravel() + rng.uniform(-0.2, 0.2, side * side)
    ncx = int(math.ceil(side / SUPPORT))
    cell = (z / SUPPORT).astype(np.int64) * ncx + (x / SUPPORT).astype(np.int64)
    order = np.argsort(cell, kind="stable")
    x, z, cell = x[order], z[order], cell[order]
    ncz = int(math.ceil(side / SUPPORT))
    cstart = np.searchsorted(cell, np.arange(ncx * ncz + 1)).astype(np.int64)
    k = x.size
    u, w = rng.normal(0, 0.1, k), rng.normal(0, 0.1, k)
    rho = 1000.0 + rng.normal(0, 1.0, k)
    p = 1000.0 * (1.0 + z)
    m = np.full(k, 1000.0)
    return x, z, u, w, rho, p, m, cstart, ncx


def main(threads: int, n: int) -> None:
    numba.set_num_threads(threads)
    x, z, u, w, rho, p, m, cstart, ncx = lattice(n)
    k = x.size
    cap = 100
    nbr_full = np.zeros((k, cap), dtype=np.int64)
    cnt_full = np.zeros(k, dtype=np.int64)
    nbr_half = np.zeros((k, cap), dtype=np.int64)
    cnt_half = np.zeros(k, dtype=np.int64)
    outs = [np.zeros((3, k)) for _ in range(3)]
    acc = np.zeros((numba.get_num_threads(), 3, k))
    runs = {
        "cells": lambda: gather_cells(x, z, u, w, rho, p, m, cstart, ncx, outs[0]),
        "list": lambda: gather_list(x, z, u, w, rho, p, m, nbr_full, cnt_full, outs[1]),
        "half list": lambda: gather_half(x, z, u, w, rho, p, m, nbr_half, cnt_half, acc,
                                         outs[2]),
        "build list": lambda: build_list(x, z, cstart, ncx, SUPPORT + SKIN, False, nbr_full,
                                         cnt_full),
        "build half": lambda: build_list(x, z, cstart, ncx, SUPPORT + SKIN, True, nbr_half,
                                         cnt_half),
    }
    for f in runs.values():  # compiled, warm, lists built
        f()
    for f in runs.values():
        f()
    assert cnt_full.max() < cap
    for o in outs[1:]:
        err = np.max(np.abs(o - outs[0]), axis=1) / np.max(np.abs(outs[0]), axis=1)
        assert np.all(err < 1e-9), err
    times = {name: [] for name in runs}
    for rep in range(20):
        names = list(runs) if rep % 2 else list(runs)[::-1]
        for name in names:
            t0 = time.perf_counter()
            runs[name]()
            times[name].append(time.perf_counter() - t0)
    med = {name: statistics.median(v) for name, v in times.items()}
    print(f"threads {threads}, {k} particles, pairs within 2h {cnt_half.sum()} (half), list "
          f"{cnt_full.mean():.1f} a particle within 2h + {SKIN / H:g} h:")
    for name, t in med.items():
        print(f"  {name:10s} {t * 1e3:7.2f} ms   cells / this {med['cells'] / t:5.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 24000)

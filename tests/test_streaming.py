"""Steady streaming and reflection measurement on analytic fields with known answers."""

import math

import numpy as np
import pytest

from csph_cli.analysis import streaming as sa
from csph_cli.analysis.reflection import envelope_reflection, reflection_from_gauges


def cellular_flow(a=1.0, depth=0.3, n_cells=4, cell=0.01, amp=1e-3):
    """psi = amp sin(pi x / a) sin(pi z / d): cells of width a, alternating sense."""
    x = (np.arange(int(n_cells * a / cell)) + 0.5) * cell
    z = (np.arange(int(depth / cell)) + 0.5) * cell
    X, Z = np.meshgrid(x, z, indexing="ij")
    kx, kz = math.pi / a, math.pi / depth
    u = amp * kz * np.sin(kx * X) * np.cos(kz * Z)       # dpsi/dz
    w = -amp * kx * np.cos(kx * X) * np.sin(kz * Z)      # -dpsi/dx
    return x, z, u, w


def test_cells_of_a_cellular_flow_found_with_centres_and_senses():
    a, depth = 1.0, 0.3
    x, z, u, w = cellular_flow(a, depth)
    psi = sa.stream_function(u, z[1] - z[0])
    cells = sa.find_cells(x, z, psi, radius=a / 4)
    assert len(cells) == 4
    for m, c in enumerate(cells):
        assert c["x"] == pytest.approx((m + 0.5) * a, abs=0.02)
        assert c["z"] == pytest.approx(depth / 2, abs=0.02)
        # psi > 0 in even cells: a maximum, counterclockwise (u > 0 below the centre)
        assert c["sense"] == (1 if m % 2 == 0 else -1)
    assert sa.cell_spacing(cells) == pytest.approx(a, abs=0.02)


def test_sense_matches_vorticity():
    x, z, u, w = cellular_flow(n_cells=1)
    i, j = len(x) // 2, len(z) // 2
    vort = (w[i + 1, j] - w[i - 1, j]) / (x[2] - x[0]) - (u[i, j + 1] - u[i, j - 1]) / (z[2] - z[0])
    cells = sa.find_cells(x, z, sa.stream_function(u, z[1] - z[0]), radius=0.25)
    assert len(cells) == 1 and np.sign(vort) == cells[0]["sense"] == 1


def test_noise_is_not_a_cell():
    rng = np.random.default_rng(3)
    x, z, u, w = cellular_flow()
    u = u + 2e-4 * rng.standard_normal(u.shape)
    psi = sa.stream_function(sa.smooth(u), z[1] - z[0])
    assert len(sa.find_cells(x, z, psi, radius=0.25)) == 4


def test_secondary_cell_inside_the_toe_cell():
    a, depth = 1.0, 0.3
    x, z, u, w = cellular_flow(a, depth, n_cells=2)
    # a weak opposite cell near the toe (x = 2.0), inside the last main cell
    X, Z = np.meshgrid(x, z, indexing="ij")
    small = -0.4e-3 * np.exp(-((X - 1.8) ** 2 + (Z - 0.08) ** 2) / (2 * 0.04 ** 2))
    psi = sa.stream_function(u, z[1] - z[0]) + small
    cells = sa.find_cells(x, z, psi, radius=0.08, threshold=0.1)
    toe = sa.secondary_at_toe(cells, toe_x=2.0, quarter=a)
    assert toe["has_secondary"]
    assert toe["main"]["x"] == pytest.approx(1.5, abs=0.03)
    assert toe["secondary"]["x"] == pytest.approx(1.8, abs=0.03)
    plain = sa.find_cells(x, z, sa.stream_function(u, z[1] - z[0]), radius=0.08)
    assert not sa.secondary_at_toe(plain, toe_x=2.0, quarter=a)["has_secondary"]


def test_mean_field_from_sums():
    su, sw, n = np.array([[2.0, 0.0]]), np.array([[4.0, 0.0]]), np.array([[2, 0]])
    u, w, s = sa.mean_field(su, sw, n)
    assert u[0, 0] == 1.0 and w[0, 0] == 2.0 and math.isnan(u[0, 1])
    assert s[0, 0] == pytest.approx(math.sqrt(5))


@pytest.mark.parametrize("kr", [1.0, 0.6, 0.2])
def test_reflection_of_a_partial_standing_wave(kr):
    period, length, a_inc = 2.41, 3.99, 0.03
    k, omega = 2 * math.pi / length, 2 * math.pi / period
    x = np.arange(0.05, 3.0, 0.1)  # distance from the reflector
    t = np.arange(0, 10, 0.02)
    T, Xg = np.meshgrid(t, x, indexing="ij")
    eta = a_inc * np.cos(k * Xg + omega * T) + kr * a_inc * np.cos(k * Xg - omega * T)
    r = reflection_from_gauges(t, eta, x, period, k, 2.0, 9.0)
    assert r["Kr"] == pytest.approx(kr, abs=0.02)
    assert r["H_max"] == pytest.approx(2 * a_inc * (1 + kr), rel=1e-6)
    assert r["H_min"] == pytest.approx(2 * a_inc * (1 - kr), abs=1e-4)


def test_envelope_needs_gauges():
    assert math.isnan(envelope_reflection(np.array([0.1]), np.array([0.0]), 1.0)["Kr"])


def test_noise_ratio_tells_a_cellular_flow_from_noise():
    x, z, u, w = cellular_flow()
    assert sa.noise_ratio(u) < 0.1
    rng = np.random.default_rng(5)
    assert sa.noise_ratio(rng.standard_normal(u.shape)) > 1.0

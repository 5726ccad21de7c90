"""The sub-particle-scale stress of `viscosity: laminar_sps` (model/turbulence.py): the
tensor of Dalrymple & Rogers (2006) for a simple shear, the gather against a brute-force
reference, the divergence of a known stress field, and the load it puts on the walls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_modern import jitter, tank

from csph_cli.case import case_from_dict
from csph_cli.ingredients import SPS_BLIN_CI, SPS_SMAGORINSKY_CS
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.eos import equation_of_state_all
from csph_cli.model.rates_modern import compute_rates_modern
from csph_cli.model.turbulence import sps_stress, sps_stress_tensor
from csph_cli.run.assemble import build_model
from csph_cli.scene import build_scene


def test_the_stress_of_a_simple_shear():
    """u = gamma z: |S| = gamma, nu_t = (C_s dx)^2 gamma, tau_xz / rho = nu_t gamma, and the
    isotropic part -(2/3) C_I dx^2 gamma^2 on the diagonal."""
    dx, gamma = 0.01, 3.0
    smag, blin = (SPS_SMAGORINSKY_CS * dx) ** 2, 2 / 3 * SPS_BLIN_CI * dx ** 2
    txx, txz, tzz = sps_stress_tensor(0.0, gamma, 0.0, 0.0, smag, blin)
    assert txz == pytest.approx(smag * gamma * gamma)
    assert txx == pytest.approx(-blin * gamma ** 2) and tzz == pytest.approx(txx)
    # a pure strain u = e x, w = -e z: |S| = 2 e, tau_xx = -tau_zz = 2 nu_t e less the same
    e = 2.0
    txx, txz, tzz = sps_stress_tensor(e, 0.0, 0.0, -e, smag, blin)
    nu_t = smag * 2 * e
    assert txz == 0.0
    assert txx - tzz == pytest.approx(4 * nu_t * e)
    assert txx + tzz == pytest.approx(-2 * blin * 4 * e * e)


def brute_force_sps(S, prm):
    """tau / rho per fluid particle and the SPS acceleration, O(N^2) from the formulas."""
    h, sig = prm[pm.H], prm[pm.SIGMA_K]
    smag, blin = prm[pm.SPS_SMAGORINSKY], prm[pm.SPS_BLIN]
    kind, x, z, u, w = (S[r] for r in (st.KIND, st.X, st.Z, st.U, st.W))
    rho, m = S[st.RHO], S[st.MASS]
    live = kind != st.RETIRED
    fluid = kind == st.FLUID

    def F(r):  # Wendland C2's (1/r) dW/dr
        return -5 * sig * np.clip(1 - r / h / 2, 0, None) ** 3 / h ** 2

    tau = np.zeros((3, S.shape[1]))
    for a in np.flatnonzero(fluid):
        rx, rz = x[a] - x, z[a] - z
        r = np.hypot(rx, rz)
        nb = live & (r < 2 * h) & (np.arange(r.size) != a)
        f = F(r[nb]) * m[nb] / rho[nb]
        g = [np.sum((v[nb] - v[a]) * f * c[nb]) for v in (u, w) for c in (rx, rz)]
        tau[:, a] = sps_stress_tensor(g[0], g[1], g[2], g[3], smag, blin)
    acc = np.full((2, S.shape[1]), np.nan)
    for a in np.flatnonzero(fluid):
        rx, rz = x[a] - x, z[a] - z
        r = np.hypot(rx, rz)
        nb = live & (r < 2 * h) & (np.arange(r.size) != a)
        f = F(r[nb]) * m[nb]
        t = tau[:, a, None] / rho[a] + tau[:, nb] / rho[nb]  # tau / rho^2, summed
        acc[0, a] = np.sum(f * (t[0] * rx[nb] + t[1] * rz[nb]))
        acc[1, a] = np.sum(f * (t[1] * rx[nb] + t[2] * rz[nb]))
    return tau, acc


def _rates(m, viscosity):
    m.prm[pm.VISCOSITY] = viscosity
    sps_stress(m.S, m.n, m.prm, m.cstart)
    compute_rates_modern(m.S, m.n, m.prm, m.cstart)
    return m.S[st.AX].copy(), m.S[st.AZ].copy()


def test_the_sps_gather_matches_brute_force():
    """A stirred tank beside dynamic walls: the stress rows and the SPS part of the momentum
    rate (laminar_sps less laminar, on the same state) against the reference, to round-off."""
    _, m = tank(boundary="dynamic", viscosity="laminar_sps", nu=1e-3)
    jitter(m)
    S = m.S
    ax_sps, az_sps = _rates(m, pm.VISCOSITY_LAMINAR_SPS)
    tau, acc = brute_force_sps(S, m.prm)
    fl = S[st.KIND] == st.FLUID
    for row, i in ((st.TXX, 0), (st.TXZ, 1), (st.TZZ, 2)):
        scale = np.max(np.abs(tau[i, fl]))
        assert scale > 0
        assert np.max(np.abs(S[row, fl] - tau[i, fl])) < 1e-9 * scale
    assert np.all(S[st.TXX, ~fl] == 0.0)
    ax_lam, az_lam = _rates(m, pm.VISCOSITY_LAMINAR)
    for got, want in ((ax_sps - ax_lam, acc[0]), (az_sps - az_lam, acc[1])):
        scale = np.max(np.abs(want[fl]))
        assert scale > 1e-3  # the stirred water's eddy stress is felt
        assert np.max(np.abs(got[fl] - want[fl])) < 1e-9 * np.max(np.abs(ax_sps[fl])) + 1e-9


def test_the_divergence_of_the_stress_of_a_parabolic_shear():
    """u = c z^2 in a periodic flume: tau_xz / rho = (C_s dx)^2 (2 c z)^2, so the SPS
    acceleration is 8 (C_s dx)^2 c^2 z along x and -8 (2/3 C_I dx^2) c^2 z along z, within 5 %
    well inside the water."""
    dx, c = 0.02, 10.0
    case = case_from_dict({
        "name": "s", "fluid": {"spacing": dx, "depth": 0.4},
        "geometry": {"walls": [[[0.0, 0.0], [0.4, 0.0]]], "periodic": "x"},
        "time": {"end": 0.1}, "sph": {"scheme": "modern", "viscosity": "laminar_sps"}})
    m = build_model(case, build_scene(case))
    fl = m.S[st.KIND] == st.FLUID
    m.S[st.U, fl] = c * m.S[st.Z, fl] ** 2
    equation_of_state_all(m.S, m.n, m.prm)
    ax_sps, az_sps = _rates(m, pm.VISCOSITY_LAMINAR_SPS)
    ax_lam, az_lam = _rates(m, pm.VISCOSITY_LAMINAR)
    z = m.S[st.Z]
    inside = fl & (z > 0.1) & (z < 0.3)
    smag, blin = (SPS_SMAGORINSKY_CS * dx) ** 2, 2 / 3 * SPS_BLIN_CI * dx ** 2
    np.testing.assert_allclose((ax_sps - ax_lam)[inside], 8 * smag * c * c * z[inside],
                               rtol=0.05)
    np.testing.assert_allclose((az_sps - az_lam)[inside], -8 * blin * c * c * z[inside],
                               rtol=0.05)


def test_sps_is_refused_where_no_word_allows_it():
    with pytest.raises(Exception, match="viscosity"):
        case_from_dict({"name": "s", "fluid": {"spacing": 0.05, "depth": 0.3},
                        "geometry": {"walls": [[[0.0, 0.0], [1.0, 0.0]]]},
                        "time": {"end": 0.1}, "sph": {"viscosity": "smagorinsky"}})


def test_no_slip_walls_take_the_sps_closure_too():
    case, m = tank(viscosity="laminar_sps", mdbc_velocity="no_slip")
    assert int(m.prm[pm.VISCOSITY]) == pm.VISCOSITY_LAMINAR_SPS
    assert m.prm[pm.SPS_SMAGORINSKY] == pytest.approx((0.12 * 0.05) ** 2)
    assert math.isclose(m.prm[pm.SPS_BLIN], 2 / 3 * 0.0066 * 0.05 ** 2)

"""Tests of the numba core (csph_cli.model) against the paper's equations, written independently.

Every reference below is re-derived from docs/paper.md (eqs. 3-18), not copied from the package:
kernel (8), Tait EOS (9), continuity (3), momentum (4) with viscosity (5)-(7) and gravity,
Lennard-Jones walls (10), XSPH (11), predictor-corrector (13)-(17) and the Shepard filter (18).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from csph_cli.case import case_from_dict
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.cells import sort_by_cell
from csph_cli.model.eos import (
    equation_of_state,
    tait_b,
    tait_density,
    tait_powers,
    tait_pressure,
    tait_sound_speed,
)
from csph_cli.model.kernel import grad_factor_of_r, sigma_2d, w_of_r
from csph_cli.model.model import Model
from csph_cli.model.paddle import move_paddle
from csph_cli.model.paddle_state import new_paddle_state
from csph_cli.model.rates import compute_rates
from csph_cli.model.shepard import shepard_filter
from csph_cli.run.assemble import build_model, physics_of
from csph_cli.scene import build_scene

G = 9.81


# --------------------------------------------------------------------------- references
def ref_sigma(h):
    return 10.0 / (7.0 * math.pi * h * h)


def ref_w(r, h):
    """Eq. (8)."""
    q = np.asarray(r, dtype=float) / h
    s = ref_sigma(h)
    inner = s * (1.0 - 1.5 * q**2 + 0.75 * q**3)
    outer = 0.25 * s * np.clip(2.0 - q, 0.0, None) ** 3
    return np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))


def ref_dwdr(r, h):
    """Eq. (8) differentiated by hand in r."""
    q = np.asarray(r, dtype=float) / h
    s = ref_sigma(h)
    inner = s * (-3.0 * q + 2.25 * q**2) / h
    outer = -0.75 * s * np.clip(2.0 - q, 0.0, None) ** 2 / h
    return np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))


def ref_tait(rho, rho0, c0, gamma):
    b = rho0 * c0 * c0 / gamma
    p = b * ((rho / rho0) ** gamma - 1.0)
    c = np.sqrt(c0 * c0 * (rho / rho0) ** (gamma - 1.0))  # c^2 = dp/drho
    return p, c


def tank_case(spacing=0.04, depth=0.5, **extra):
    d = {"name": "t", "fluid": {"spacing": spacing, "depth": depth},
         "geometry": {"walls": [[[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]]},
         "time": {"end": 1.0}, "sph": {"scheme": "paper"}}
    d.update(extra)
    return case_from_dict(d)


def tank_model(spacing=0.04, depth=0.5):
    case = tank_case(spacing, depth)
    return build_model(case, build_scene(case))


def simpson(f, a, b, n=2000):
    x = np.linspace(a, b, 2 * n + 1)
    y = f(x)
    dx = (b - a) / (2 * n)
    return dx / 3.0 * (y[0] + y[-1] + 4.0 * y[1:-1:2].sum() + 2.0 * y[2:-1:2].sum())


def vec(fn):
    return np.vectorize(fn, otypes=[float])


# --------------------------------------------------------------------------- 1. kernel
H = 0.013


def test_sigma_2d():
    assert sigma_2d(H) == pytest.approx(ref_sigma(H), rel=1e-15)


def test_kernel_matches_eq8():
    r = np.linspace(0.0, 2.5 * H, 301)
    assert np.allclose(vec(lambda x: w_of_r(x, H))(r), ref_w(r, H), rtol=1e-13, atol=0.0)


def test_kernel_normalised_in_2d():
    w = vec(lambda x: w_of_r(x, H))
    total = simpson(lambda r: 2 * np.pi * r * w(r), 0.0, H) + \
        simpson(lambda r: 2 * np.pi * r * w(r), H, 2 * H)
    assert abs(total - 1.0) < 1e-4
    assert abs(total - 1.0) < 1e-10  # Simpson on each polynomial piece is nearly exact


def test_kernel_continuity_and_compact_support():
    eps = 1e-9 * H
    w_lo, w_hi = w_of_r(H - eps, H), w_of_r(H + eps, H)
    assert w_lo == pytest.approx(w_hi, rel=1e-7)
    assert w_of_r(H, H) == pytest.approx(ref_sigma(H) / 4.0, rel=1e-14)
    d_lo = grad_factor_of_r(H - eps, H) * (H - eps)
    d_hi = grad_factor_of_r(H + eps, H) * (H + eps)
    assert d_lo == pytest.approx(d_hi, rel=1e-6)
    assert d_lo == pytest.approx(-0.75 * ref_sigma(H) / H, rel=1e-6)
    assert w_of_r(2 * H, H) == 0.0
    assert grad_factor_of_r(2 * H, H) == 0.0
    assert w_of_r(3 * H, H) == 0.0
    assert abs(w_of_r(2 * H - 1e-6 * H, H)) < 1e-15 * ref_sigma(H)
    # centre: W(0) = sigma, finite gradient factor -3 sigma / h^2
    assert w_of_r(0.0, H) == pytest.approx(ref_sigma(H), rel=1e-15)
    assert grad_factor_of_r(0.0, H) == pytest.approx(-3 * ref_sigma(H) / H**2, rel=1e-15)


@pytest.mark.parametrize("q", [0.05, 0.3, 0.7, 0.99, 1.01, 1.4, 1.8, 1.97])
def test_gradient_factor_is_dwdr_over_r(q):
    r = q * H
    e = 1e-6 * H
    fd = (w_of_r(r + e, H) - w_of_r(r - e, H)) / (2 * e)
    assert grad_factor_of_r(r, H) == pytest.approx(fd / r, rel=1e-6)
    assert grad_factor_of_r(r, H) == pytest.approx(float(ref_dwdr(r, H)) / r, rel=1e-13)


def test_lattice_partition_of_unity_and_zero_gradient():
    dx = 0.02
    h = 1.3 * dx
    k = np.arange(-4, 5)
    gx, gz = np.meshgrid(k * dx, k * dx, indexing="ij")
    rx, rz = -gx.ravel(), -gz.ravel()  # r_a - r_b with a at the origin
    r = np.hypot(rx, rz)
    w = vec(lambda x: w_of_r(x, h))(r)
    f = vec(lambda x: grad_factor_of_r(x, h))(r)
    vol = dx * dx
    assert abs(np.sum(vol * w) - 1.0) < 1e-2
    assert abs(np.sum(vol * f * rx)) < 1e-10 / dx
    assert abs(np.sum(vol * f * rz)) < 1e-10 / dx
    # and the gradient of f = x is reproduced: sum_b V_b (x_b - x_a) grad_a W = e_x to ~1e-2
    assert np.sum(vol * (-rx) * f * rx) == pytest.approx(1.0, abs=2e-2)
    assert abs(np.sum(vol * (-rx) * f * rz)) < 1e-10 / dx


# --------------------------------------------------------------------------- 2. EOS
RHO0, C0, GAMMA = 1000.0, 25.0, 7.0
B0 = tait_b(RHO0, C0, GAMMA)


def test_tait_b():
    assert B0 == pytest.approx(RHO0 * C0**2 / GAMMA, rel=1e-15)


@pytest.mark.parametrize("p", [-2000.0, -1.0, 0.0, 3.5, 4905.0, 2e4])
def test_tait_round_trip(p):
    rho = tait_density(p, RHO0, B0, GAMMA)
    assert tait_pressure(rho, RHO0, B0, GAMMA) == pytest.approx(p, rel=1e-11, abs=1e-9)
    assert float(ref_tait(rho, RHO0, C0, GAMMA)[0]) == pytest.approx(p, rel=1e-11, abs=1e-9)


def test_tait_zero_at_reference_density():
    assert tait_pressure(RHO0, RHO0, B0, GAMMA) == 0.0
    assert tait_density(0.0, RHO0, B0, GAMMA) == RHO0
    assert tait_sound_speed(RHO0, RHO0, C0, GAMMA) == C0


@pytest.mark.parametrize("gamma", [7.0, 1.4, 7.15])
def test_tait_powers_by_products_match_pow(gamma):
    """gamma 7 takes products, others pow: both give pow's x^gamma, x^((gamma-1)/2) to 2 ulp."""
    for x in np.linspace(0.97, 1.05, 33):
        x_gamma, x_half = tait_powers(x, gamma)
        assert x_gamma == pytest.approx(x**gamma, rel=5e-16)
        assert x_half == pytest.approx(x ** (0.5 * (gamma - 1.0)), rel=5e-16)


@pytest.mark.parametrize("rho", [985.0, 1000.0, 1003.0, 1020.0])
def test_sound_speed_is_dp_drho(rho):
    e = 1e-4
    dp = (tait_pressure(rho + e, RHO0, B0, GAMMA) - tait_pressure(rho - e, RHO0, B0, GAMMA))
    c = tait_sound_speed(rho, RHO0, C0, GAMMA)
    assert c * c == pytest.approx(dp / (2 * e), rel=1e-7)


def test_equation_of_state_kernel_only_touches_fluid():
    S = st.new_state(4)
    S[st.KIND] = [st.FLUID, st.FIXED, st.FLUID, st.PADDLE]
    S[st.RHO] = [995.0, 1010.0, 1004.0, 1000.0]
    S[st.P] = -7.0
    S[st.C] = -7.0
    prm = pm.pack(rho_ref=RHO0, b_tait=B0, gamma=GAMMA, c_ref=C0)
    equation_of_state(S, 4, prm)
    p, c = ref_tait(S[st.RHO], RHO0, C0, GAMMA)
    fl = S[st.KIND] == st.FLUID
    assert np.allclose(S[st.P, fl], p[fl], rtol=1e-12)
    assert np.allclose(S[st.C, fl], c[fl], rtol=1e-12)
    assert np.all(S[st.P, ~fl] == -7.0) and np.all(S[st.C, ~fl] == -7.0)


# --------------------------------------------------------------------------- 3. rates
def perturbed_tank(seed=7, alpha=0.2, beta=0.8):
    """A 1 m x 0.5 m tank (dx 0.04, 300 fluid particles), jittered, with random u and rho."""
    m = tank_model(0.04, 0.5)
    S, prm = m.S, m.prm
    dx = m.physics.spacing
    prm[pm.ALPHA], prm[pm.BETA] = alpha, beta  # exercise both viscosity terms
    rng = np.random.default_rng(seed)
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    S[st.X, fl] += rng.uniform(-0.3, 0.3, fl.size) * dx
    S[st.Z, fl] += rng.uniform(-0.3, 0.3, fl.size) * dx
    S[st.U, fl] = rng.normal(0.0, 0.3, fl.size)
    S[st.W, fl] = rng.normal(0.0, 0.3, fl.size)
    S[st.RHO, fl] = RHO0 * (1.0 + rng.uniform(-0.01, 0.01, fl.size))
    S[st.MASS, fl] *= 1.0 + rng.uniform(-0.01, 0.01, fl.size)
    bd = np.flatnonzero(S[st.KIND] == st.FIXED)
    # boundary velocities must not matter; a few wall particles play the paddle
    S[st.U, bd] = rng.normal(0.0, 1.0, bd.size)
    S[st.KIND, bd[S[st.X, bd] < 1e-9][:6]] = st.PADDLE
    S[st.KIND, fl[:3]] = st.RETIRED  # retired fluid takes no part
    low = fl[3 + np.argmin(S[st.Z, fl[3:]])]
    # one deep inside the LJ range, 0.55 dx above the bed's row (which lies dx / 2 below the
    # bed line, z = -dx / 2): the force bound on dt governs
    assert np.isclose(S[st.Z, bd].min(), -0.5 * dx)
    S[st.Z, low] = S[st.Z, bd].min() + 0.55 * dx
    equation_of_state(S, m.n, prm)
    m.sort()
    return m


def reference_rates(S, prm):
    """O(N^2) eqs. (3), (4)-(7) + g, (10), (11) and the dt bound, from the paper."""
    h = prm[pm.H]
    rho0, c0, gamma = prm[pm.RHO_REF], prm[pm.C_REF], prm[pm.GAMMA]
    alpha, beta, eps = prm[pm.ALPHA], prm[pm.BETA], prm[pm.XSPH]
    eta2 = (0.1 * h) ** 2
    d_lj, r0, n1, n2 = prm[pm.LJ_D], prm[pm.LJ_R0], prm[pm.LJ_N1], prm[pm.LJ_N2]
    kind = S[st.KIND]
    x, z, u, w, rho, m = (S[r] for r in (st.X, st.Z, st.U, st.W, st.RHO, st.MASS))
    p, c = ref_tait(rho, rho0, c0, gamma)
    fluid = kind == st.FLUID
    wall = (kind == st.FIXED) | (kind == st.PADDLE)
    out = {k: np.full(S.shape[1], np.nan) for k in ("drho", "ax", "az", "vx", "vz", "dtb")}
    for a in np.flatnonzero(fluid):
        rx, rz = x[a] - x, z[a] - z
        r = np.hypot(rx, rz)
        nb = fluid & (r < 2 * h) & (np.arange(r.size) != a)
        rxb, rzb, rb = rx[nb], rz[nb], r[nb]
        uab, wab = u[a] - u[nb], w[a] - w[nb]
        grad = ref_dwdr(rb, h) / rb
        gx, gz = grad * rxb, grad * rzb  # grad_a W_ab
        drho = np.sum(m[nb] * (uab * gx + wab * gz))  # eq. (3)
        vdotr = uab * rxb + wab * rzb
        hab = h  # equal smoothing lengths
        phi = hab * vdotr / (rb**2 + eta2)  # eq. (6)
        rho_ab = 0.5 * (rho[a] + rho[nb])
        c_ab = 0.5 * (c[a] + c[nb])
        pi = np.where(vdotr < 0, (-alpha * c_ab * phi + beta * phi**2) / rho_ab, 0.0)  # (5)
        coef = m[nb] * (p[a] / rho[a] ** 2 + p[nb] / rho[nb] ** 2 + pi)
        ax = -np.sum(coef * gx) + prm[pm.GX]  # eq. (4)
        az = -np.sum(coef * gz) + prm[pm.GZ]
        lw = wall & (r < r0)
        rl = r[lw]
        flj = d_lj * ((r0 / rl) ** n1 - (r0 / rl) ** n2) / rl**2  # eq. (10)
        ax += np.sum(flj * rx[lw])
        az += np.sum(flj * rz[lw])
        wk = ref_w(rb, h)
        vx = u[a] + eps * np.sum(m[nb] / rho_ab * (u[nb] - u[a]) * wk)  # eq. (11)
        vz = w[a] + eps * np.sum(m[nb] / rho_ab * (w[nb] - w[a]) * wk)
        vsig = np.max(np.abs(phi), initial=0.0)
        fmag = math.hypot(ax, az)
        dtb = min(math.sqrt(h / fmag), h / (c[a] + vsig))
        for k, v in zip(("drho", "ax", "az", "vx", "vz", "dtb"),
                        (drho, ax, az, vx, vz, dtb), strict=True):
            out[k][a] = v
    return out


def test_rates_parameters_follow_the_paper():
    m = tank_model()
    prm, ph = m.prm, m.physics
    h = prm[pm.H]
    assert h == pytest.approx(1.3 * 0.04, rel=1e-15)
    assert prm[pm.SIGMA] == pytest.approx(ref_sigma(h), rel=1e-15)
    assert prm[pm.R2_SOFTENING] == pytest.approx((0.1 * h) ** 2, rel=1e-14)
    assert prm[pm.LJ_R0] == 0.04 and prm[pm.LJ_N1] == 12 and prm[pm.LJ_N2] == 4
    assert prm[pm.LJ_D] == pytest.approx(G * 0.5, rel=1e-15)  # D = g (d + H), H = 0
    assert prm[pm.C_REF] == pytest.approx(12 * math.sqrt(G * 0.5), rel=1e-15)
    assert prm[pm.B_TAIT] == pytest.approx(1000 * prm[pm.C_REF] ** 2 / 7, rel=1e-14)
    assert prm[pm.GZ] == -G and prm[pm.GX] == 0.0
    assert prm[pm.CELL] * prm[pm.CELL_REACH] >= 2 * h * (1 - 1e-12)
    assert ph.alpha == 0.01 and ph.beta == 0.0 and ph.xsph == 0.5


def test_rates_match_brute_force():
    m = perturbed_tank()
    S, prm = m.S, m.prm
    # the layout really exercises every term
    kind = S[st.KIND]
    fl, wall = kind == st.FLUID, (kind == st.FIXED) | (kind == st.PADDLE)
    dmin = np.min(np.hypot(S[st.X, fl][:, None] - S[st.X, wall][None, :],
                           S[st.Z, fl][:, None] - S[st.Z, wall][None, :]), axis=1)
    assert np.sum(dmin < prm[pm.LJ_R0]) > 10
    assert np.sum(kind == st.PADDLE) == 6 and np.sum(kind == st.RETIRED) == 3
    compute_rates(S, m.n, prm, m.cstart)
    ref = reference_rates(S, prm)
    rows = {"drho": st.DRHO, "ax": st.AX, "az": st.AZ, "vx": st.VX, "vz": st.VZ, "dtb": st.DT_BOUND}
    for key, row in rows.items():
        want, got = ref[key][fl], S[row, fl]
        scale = np.max(np.abs(want))
        assert scale > 0
        err = np.max(np.abs(got - want)) / scale
        assert err < 1e-9, (key, err)
    # both branches of the dt bound occur
    force_bound = np.sqrt(prm[pm.H] / np.hypot(ref["ax"], ref["az"]))[fl]
    assert np.sum(force_bound <= ref["dtb"][fl]) >= 1
    assert np.sum(force_bound > ref["dtb"][fl]) > 100


def test_rates_still_water_lattice_feels_gravity_balance():
    """Hydrostatic lattice at rest: interior accelerations are small compared with g."""
    m = tank_model(0.04, 0.5)
    S = m.S
    compute_rates(S, m.n, m.prm, m.cstart)
    fl = S[st.KIND] == st.FLUID
    x, z = S[st.X, fl], S[st.Z, fl]
    interior = (x > 0.2) & (x < 0.8) & (z > 0.15) & (z < 0.35)
    assert interior.sum() > 20
    assert np.max(np.abs(S[st.AZ, fl][interior])) < 0.2 * G
    assert np.max(np.abs(S[st.DRHO, fl])) == 0.0  # at rest: no compression
    assert np.allclose(S[st.VX, fl], 0.0) and np.allclose(S[st.VZ, fl], 0.0)
    # bound at rest is h / c, the force bound being larger here
    c = S[st.C, fl]
    h = m.prm[pm.H]
    assert np.all(S[st.DT_BOUND, fl] <= h / c * (1 + 1e-14))


# --------------------------------------------------------------------------- 4. threads
def test_parallel_equals_serial():
    nmax = numba.config.NUMBA_NUM_THREADS
    if nmax < 2:
        pytest.skip("one thread only")
    m = perturbed_tank(seed=11)
    old = numba.get_num_threads()
    try:
        S1 = m.S.copy()
        numba.set_num_threads(1)
        compute_rates(S1, m.n, m.prm, m.cstart)
        S2 = m.S.copy()
        numba.set_num_threads(2)
        compute_rates(S2, m.n, m.prm, m.cstart)
    finally:
        numba.set_num_threads(old)
    fl = S1[st.KIND] == st.FLUID
    for row in (st.DRHO, st.AX, st.AZ, st.VX, st.VZ, st.DT_BOUND):
        assert np.array_equal(S1[row, fl], S2[row, fl])


# --------------------------------------------------------------------------- 5. Shepard
def reference_shepard(S, prm):
    h = prm[pm.H]
    fl = S[st.KIND] == st.FLUID
    x, z, m, rho = S[st.X], S[st.Z], S[st.MASS], S[st.RHO]
    out = rho.copy()
    for a in np.flatnonzero(fl):
        r = np.hypot(x[a] - x[fl], z[a] - z[fl])
        wk = ref_w(r, h)
        out[a] = np.sum(m[fl] * wk) / np.sum(m[fl] / rho[fl] * wk)  # eq. (18)
    return out


def test_shepard_keeps_uniform_density():
    m = tank_model(0.04, 0.5)
    S = m.S
    fl = S[st.KIND] == st.FLUID
    S[st.RHO] = 1003.0
    S[st.MASS] = 1003.0 * 0.04**2
    shepard_filter(S, m.n, m.prm, m.cstart)
    assert np.allclose(S[st.RHO, fl], 1003.0, rtol=1e-13, atol=0.0)
    assert np.all(S[st.RHO, ~fl] == 1003.0)


def test_shepard_matches_brute_force():
    m = perturbed_tank(seed=3)
    S = m.S
    fl = S[st.KIND] == st.FLUID
    before = S[st.RHO].copy()
    want = reference_shepard(S, m.prm)
    shepard_filter(S, m.n, m.prm, m.cstart)
    assert np.allclose(S[st.RHO, fl], want[fl], rtol=1e-12, atol=0.0)
    assert np.array_equal(S[st.RHO, ~fl], before[~fl])
    # smoothing: the spread of densities drops
    assert np.std(S[st.RHO, fl]) < 0.7 * np.std(before[fl])


# --------------------------------------------------------------------------- 6. paddle
PAD = {"pad_x": 0.3, "pad_hz": 0.1, "pad_arm": 0.4, "pad_amp": 0.06,
       "pad_omega": 2 * math.pi / 1.3, "pad_ramp": 2.0}


def ref_excursion(t, amp=PAD["pad_amp"], om=PAD["pad_omega"], tr=PAD["pad_ramp"]):
    g = 0.5 * (1 - math.cos(math.pi * t / tr)) if t < tr else 1.0
    return g * amp * math.sin(om * t)


def paddle_state(kind):
    zs = np.linspace(0.1, 0.9, 17)  # 0.5 = hinge + arm: the still-water level
    n = zs.size + 1
    S = st.new_state(n)
    S[st.KIND, :-1] = st.PADDLE
    S[st.X, :-1] = S[st.XR, :-1] = 0.3
    S[st.Z, :-1] = S[st.ZR, :-1] = zs
    S[st.KIND, -1] = st.FLUID
    S[st.X, -1], S[st.Z, -1], S[st.XR, -1], S[st.ZR, -1] = 0.7, 0.2, 0.7, 0.2
    prm = pm.pack(pad_type=kind, **PAD)
    return S, prm


def moved(S, prm, t):
    S = S.copy()
    move_paddle(S, S.shape[1], prm, new_paddle_state(), t)
    return S


@pytest.mark.parametrize("t", [0.37, 1.1, 1.999, 2.0, 2.6, 3.3])
def test_flap_positions_and_velocities(t):
    S0, prm = paddle_state(pm.PADDLE_FLAP)
    S = moved(S0, prm, t)
    hx, hz, arm = PAD["pad_x"], PAD["pad_hz"], PAD["pad_arm"]
    ex = ref_excursion(t)
    theta = math.asin(ex / arm)
    rz = S0[st.ZR, :-1] - hz
    # on the line through the hinge turned by theta (top towards +x)
    assert np.allclose(S[st.X, :-1], hx + rz * math.sin(theta), rtol=0, atol=1e-14)
    assert np.allclose(S[st.Z, :-1], hz + rz * math.cos(theta), rtol=0, atol=1e-14)
    k = int(np.argmin(np.abs(S0[st.ZR, :-1] - 0.5)))
    assert S[st.X, k] - hx == pytest.approx(ex, abs=1e-14)
    # velocity = dtheta/dt x r, and equal to the time derivative of the positions
    e = 1e-6
    Sp, Sm = moved(S0, prm, t + e), moved(S0, prm, t - e)
    fd_u = (Sp[st.X, :-1] - Sm[st.X, :-1]) / (2 * e)
    fd_w = (Sp[st.Z, :-1] - Sm[st.Z, :-1]) / (2 * e)
    scale = max(np.max(np.abs(fd_u)), 1e-3)
    assert np.max(np.abs(S[st.U, :-1] - fd_u)) < 1e-6 * scale
    assert np.max(np.abs(S[st.W, :-1] - fd_w)) < 1e-6 * scale
    e2 = 1e-6
    dtheta = (math.asin(ref_excursion(t + e2) / arm)
              - math.asin(ref_excursion(t - e2) / arm)) / (2 * e2)
    ox, oz = S[st.X, :-1] - hx, S[st.Z, :-1] - hz
    assert np.allclose(S[st.U, :-1], dtheta * oz, rtol=1e-6, atol=1e-9)
    assert np.allclose(S[st.W, :-1], -dtheta * ox, rtol=1e-6, atol=1e-9)
    # the fluid particle is not moved
    assert np.array_equal(S[:, -1], S0[:, -1])


@pytest.mark.parametrize("t", [0.0, 0.4, 1.5, 2.0, 2.77])
def test_piston_translates_rigidly(t):
    S0, prm = paddle_state(pm.PADDLE_PISTON)
    S = moved(S0, prm, t)
    ex = ref_excursion(t)
    assert np.allclose(S[st.X, :-1] - S0[st.XR, :-1], ex, rtol=0, atol=1e-15)
    assert np.array_equal(S[st.Z, :-1], S0[st.ZR, :-1])
    e = 1e-6
    fd = (ref_excursion(t + e) - ref_excursion(max(t - e, 0.0))) / (e + min(t, e))
    assert np.allclose(S[st.U, :-1], fd, rtol=1e-6, atol=1e-9)
    assert np.all(S[st.W, :-1] == 0.0)
    assert np.array_equal(S[:, -1], S0[:, -1])


def test_ramp_smooth_and_zero_at_start():
    S0, prm = paddle_state(pm.PADDLE_PISTON)
    tr = PAD["pad_ramp"]
    s0 = moved(S0, prm, 0.0)
    assert np.all(s0[st.X, :-1] == 0.3) and np.all(s0[st.U, :-1] == 0.0)
    e = 1e-9
    lo, hi = moved(S0, prm, tr - e), moved(S0, prm, tr + e)
    assert lo[st.X, 0] == pytest.approx(hi[st.X, 0], abs=1e-9)
    assert lo[st.U, 0] == pytest.approx(hi[st.U, 0], abs=1e-7)
    # after the ramp: full amplitude and speed amp omega cos(omega t)
    t = tr + 0.3
    s = moved(S0, prm, t)
    amp, om = PAD["pad_amp"], PAD["pad_omega"]
    assert s[st.X, 0] - 0.3 == pytest.approx(amp * math.sin(om * t), abs=1e-15)
    assert s[st.U, 0] == pytest.approx(amp * om * math.cos(om * t), rel=1e-13)


# --------------------------------------------------------------------------- 7. cell list
def test_cells_hold_exactly_their_particles():
    m = perturbed_tank(seed=5)
    S, prm = m.S, m.prm
    rng = np.random.default_rng(0)
    S[:] = S[:, rng.permutation(m.n)]  # scramble the storage order
    S[st.X, 0] = prm[pm.XMIN] - 0.05  # one below the grid: clamped into the first column
    before = {int(i): S[: st.N_CARRIED, k].copy() for k, i in enumerate(S[st.ID])}
    m.sort()
    S = m.S
    ncx, ncz, cell = int(prm[pm.NCX]), int(prm[pm.NCZ]), prm[pm.CELL]
    ncells = ncx * ncz
    cs = m.cstart
    assert cs[0] == 0 and cs[-1] == m.n and np.all(np.diff(cs) >= 0)
    ix = np.clip(np.floor((S[st.X] - prm[pm.XMIN]) / cell).astype(int), 0, ncx - 1)
    iz = np.clip(np.floor((S[st.Z] - prm[pm.ZMIN]) / cell).astype(int), 0, ncz - 1)
    # boundary particles in slots 0 .. ncells - 1, the fluid in ncells .. 2 ncells - 1
    slot = iz * ncx + ix + np.where(S[st.KIND] == st.FLUID, ncells, 0)
    want = np.where(S[st.KIND] == st.RETIRED, 2 * ncells, slot)
    for c in range(2 * ncells + 1):
        assert np.all(want[cs[c]:cs[c + 1]] == c), c
    assert cs[2 * ncells + 1] - cs[2 * ncells] == 3  # the retired ones, in the virtual slot
    # ids are a permutation, and every carried field moved with its id
    assert sorted(S[st.ID].astype(int)) == list(range(m.n))
    for k, i in enumerate(S[st.ID]):
        assert np.array_equal(S[: st.N_CARRIED, k], before[int(i)])


def test_sort_by_cell_wrapper_permutes_carried_rows():
    m = perturbed_tank(seed=9)
    S = m.S.copy()
    S[:] = S[:, ::-1]
    S2 = np.zeros_like(S)
    cs = np.zeros_like(m.cstart)
    n = m.n
    order = np.zeros(n, dtype=np.int64)
    sort_by_cell(S, S2, m.prm, np.zeros(n, dtype=np.int64), np.zeros(cs.size - 1, np.int64),
                 cs, order)
    assert sorted(order) == list(range(n))
    assert np.array_equal(S2[: st.N_CARRIED], S[: st.N_CARRIED, order])
    assert np.array_equal(cs, m.cstart)


# --------------------------------------------------------------------------- 8. stepping
def free_particle_model(x0=0.5, z0=0.3, u0=0.1, w0=0.2):
    case = tank_case(0.04, 0.5)
    scene = build_scene(case)
    ph = physics_of(case, scene)
    m = Model(np.array([x0]), np.array([z0]), np.array([z0]), np.zeros((0, 2)),
              np.zeros((0, 2)), scene.box, ph)
    m.S[st.U, 0], m.S[st.W, 0] = u0, w0
    return m


def test_free_fall_one_step_is_exact():
    x0, z0, u0, w0 = 0.5, 0.3, 0.1, 0.2
    m = free_particle_model(x0, z0, u0, w0)
    ph = m.physics
    res = m.advance(10.0, 1)
    assert res.ok and res.steps == 1
    dt = res.t
    # dt = CFL min(sqrt(h / g), h / c0) for a lone particle at rho0
    assert dt == pytest.approx(ph.cfl * min(math.sqrt(ph.h / G), ph.h / ph.c_ref), rel=1e-14)
    S = m.S
    assert S[st.Z, 0] == pytest.approx(z0 + w0 * dt - 0.5 * G * dt * dt, rel=1e-14)
    assert S[st.X, 0] == pytest.approx(x0 + u0 * dt, rel=1e-14)
    assert S[st.W, 0] == pytest.approx(w0 - G * dt, rel=1e-13)
    assert S[st.U, 0] == u0
    assert S[st.RHO, 0] == ph.rho_ref and S[st.P, 0] == 0.0


def test_free_fall_lands_on_t_stop_and_stays_exact():
    z0, w0 = 0.3, 0.0
    m = free_particle_model(0.5, z0, 0.0, w0)
    ph = m.physics
    dt = ph.cfl * min(math.sqrt(ph.h / G), ph.h / ph.c_ref)
    t_stop = 7.5 * dt
    res = m.advance(t_stop, 100)
    assert res.ok and res.steps == 8 and m.t == t_stop
    assert m.S[st.Z, 0] == pytest.approx(z0 - 0.5 * G * t_stop**2, rel=1e-12)
    assert m.S[st.W, 0] == pytest.approx(-G * t_stop, rel=1e-12)

"""Tests of the modern scheme's terms, each against an independent reference or an exact case:
Wendland C2 (normalisation, gradient), the modern gather against an O(N^2) reference for every
option, delta-SPH / Fourtakas diffusion on a hydrostatic column, mDBC's exact extrapolation of a
linear field, dynamic-boundary layers, and out-of-range casualties."""

from __future__ import annotations

import math

import numpy as np
import pytest

from csph_cli.case import case_from_dict
from csph_cli.model import params as pm
from csph_cli.model import state as st
from csph_cli.model.boundary_mdbc import WET_MIN, mdbc_density
from csph_cli.model.casualties import casualty_buffer, retire_out_of_range
from csph_cli.model.diffusion import renormalised_density_gradient
from csph_cli.model.energy import energies
from csph_cli.model.eos import equation_of_state_all
from csph_cli.model.kernel import wendland_grad_of_r, wendland_of_r
from csph_cli.model.rates_modern import compute_rates_modern
from csph_cli.model.shepard import shepard_filter, shepard_filter_hydrostatic
from csph_cli.run.assemble import build_model
from csph_cli.scene import build_scene

G = 9.81


def tank(spacing=0.05, depth=0.4, **sph):
    top = depth + 0.3
    case = case_from_dict({
        "name": "t", "fluid": {"spacing": spacing, "depth": depth},
        "geometry": {"walls": [[[0.0, top], [0.0, 0.0], [1.0, 0.0], [1.0, top]]]},
        "time": {"end": 1.0}, "sph": {"scheme": "modern", **sph}})
    return case, build_model(case, build_scene(case))


# --------------------------------------------------------------------------- kernel
def ref_wendland(r, h):
    q = np.asarray(r, dtype=float) / h
    return 7.0 / (4.0 * math.pi * h * h) * np.clip(1 - q / 2, 0, None) ** 4 * (2 * q + 1)


@pytest.mark.parametrize("h", [0.01, 0.05])
def test_wendland_normalised_and_matches_formula(h):
    r = np.linspace(0.0, 2.2 * h, 4001)
    w = np.array([wendland_of_r(v, h) for v in r])
    assert np.allclose(w, ref_wendland(r, h), rtol=1e-13, atol=0)
    # int_0^2h W 2 pi r dr = 1
    integral = np.trapezoid(w * 2 * math.pi * r, r)
    assert integral == pytest.approx(1.0, abs=1e-6)
    assert wendland_of_r(2.0 * h, h) == 0.0


@pytest.mark.parametrize("q", [0.1, 0.7, 1.3, 1.9])
def test_wendland_gradient_is_dwdr_over_r(q):
    h = 0.03
    r = q * h
    eps = 1e-7 * h
    dwdr = (wendland_of_r(r + eps, h) - wendland_of_r(r - eps, h)) / (2 * eps)
    assert wendland_grad_of_r(r, h) * r == pytest.approx(dwdr, rel=1e-6)


# --------------------------------------------------------------------------- the gather
def jitter(model, seed=3):
    S = model.S
    rng = np.random.default_rng(seed)
    dx = model.physics.spacing
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    S[st.X, fl] += rng.uniform(-0.2, 0.2, fl.size) * dx
    S[st.Z, fl] += rng.uniform(-0.2, 0.2, fl.size) * dx
    S[st.U, fl] = rng.normal(0, 0.2, fl.size)
    S[st.W, fl] = rng.normal(0, 0.2, fl.size)
    S[st.RHO] *= 1.0 + rng.uniform(-0.005, 0.005, S.shape[1])
    bd = np.flatnonzero(S[st.KIND] == st.FIXED)
    S[st.KIND, bd[S[st.X, bd] < 1e-9][:5]] = st.PADDLE
    pd = S[st.KIND] == st.PADDLE
    S[st.U, pd] = 0.3
    S[st.KIND, fl[:2]] = st.RETIRED
    equation_of_state_all(S, model.n, model.prm)
    model.sort()


def reference(S, prm):
    """O(N^2) modern rates written from the formulas in the docstrings' papers."""
    h, sig = prm[pm.H], prm[pm.SIGMA_K]
    wend = int(prm[pm.KERNEL]) == pm.KERNEL_WENDLAND
    eta2 = prm[pm.R2_SOFTENING]
    alpha, c0, rho0 = prm[pm.ALPHA], prm[pm.C_REF], prm[pm.RHO_REF]
    b, gamma = prm[pm.B_TAIT], prm[pm.GAMMA]
    delta = prm[pm.DELTA]
    dd = int(prm[pm.DIFFUSION])
    laminar = int(prm[pm.VISCOSITY]) == pm.VISCOSITY_LAMINAR
    kind = S[st.KIND]
    x, z, u, w, rho, m, p, c = (S[r] for r in (st.X, st.Z, st.U, st.W, st.RHO, st.MASS, st.P,
                                               st.C))
    live = kind != st.RETIRED
    fluid = kind == st.FLUID
    out = {k: np.full(S.shape[1], np.nan) for k in ("drho", "ax", "az")}

    def F(r):
        q = r / h
        if wend:
            return -5 * sig * np.clip(1 - q / 2, 0, None) ** 3 / h ** 2
        raise NotImplementedError

    period = prm[pm.PERIOD]
    for a in np.flatnonzero(live):
        rx, rz = x[a] - x, z[a] - z
        if period > 0.0:  # periodic in x: the nearest image of each particle
            rx = rx - period * np.round(rx / period)
        r = np.hypot(rx, rz)
        nb = live & (r < 2 * h) & (np.arange(r.size) != a)
        if kind[a] != st.FLUID:
            nb &= fluid
            f = F(r[nb])
            out["drho"][a] = np.sum(m[nb] * f * ((u[a] - u[nb]) * rx[nb] + (w[a] - w[nb]) * rz[nb]))
            continue
        f = F(r[nb])
        du, dw = u[a] - u[nb], w[a] - w[nb]
        rdot = f * r[nb] ** 2  # r_ab . grad W
        drho = np.sum(m[nb] * f * (du * rx[nb] + dw * rz[nb]))
        ff = fluid[nb]
        vb = m[nb] / rho[nb]
        dif = 2 * (rho[a] - rho[nb]) * rdot / (r[nb] ** 2 + eta2)
        if dd == pm.DIFFUSION_FOURTAKAS:
            # still water's density step through a (dp = rho g dz), from eq. (9) directly
            p_a = b * ((rho[a] / rho0) ** gamma - 1)
            xh = rho[a] * G * rz[nb] / (b + p_a)
            hyd = rho[a] * (np.expm1(xh) if gamma == 1 else
                            (1 + (1 - 1 / gamma) * xh) ** (1 / (gamma - 1)) - 1)
            dif = 2 * (rho[a] - rho[nb] + hyd) * rdot / (r[nb] ** 2 + eta2)
        elif dd == pm.DIFFUSION_ANTUONO:
            gs = (S[st.GRX, a] + S[st.GRX, nb]) * rx[nb] + (S[st.GRZ, a] + S[st.GRZ, nb]) * rz[nb]
            dif = dif - f * gs * r[nb] ** 2 / (r[nb] ** 2 + eta2)
        if dd != pm.DIFFUSION_NONE:
            drho += delta * h * c0 * np.sum((vb * dif)[ff])
        vdotr = du * rx[nb] + dw * rz[nb]
        if laminar:
            pi = 0.0
        else:
            phi = h * vdotr / (r[nb] ** 2 + eta2)
            pi = np.where(vdotr < 0, -alpha * 0.5 * (c[a] + c[nb]) * phi
                          / (0.5 * (rho[a] + rho[nb])), 0.0)
        coef = -m[nb] * (p[a] / rho[a] ** 2 + p[nb] / rho[nb] ** 2 + pi) * f
        ax, az = np.sum(coef * rx[nb]), np.sum(coef * rz[nb]) - G
        if laminar:
            sv = m[nb] * 4 * prm[pm.NU] * rdot / ((rho[a] + rho[nb]) * (r[nb] ** 2 + eta2))
            ax += np.sum(sv * du)
            az += np.sum(sv * dw)
        out["drho"][a], out["ax"][a], out["az"][a] = drho, ax, az
    return out


@pytest.mark.parametrize("sph", [
    {}, {"density_diffusion": {"type": "molteni", "delta": 0.1}},
    {"density_diffusion": {"type": "antuono", "delta": 0.1}},
    {"viscosity": "laminar", "nu": 1e-3}, {"alpha": 0.3}])
def test_modern_rates_match_brute_force(sph):
    # the dynamic boundary: its particles' continuity rate is the reference's (mDBC's have none)
    _, m = tank(boundary="dynamic", **sph)
    jitter(m)
    assert_gather_matches_reference(m)


def assert_gather_matches_reference(m):
    """The modern gather's rates of a (jittered) model against `reference`, to round-off: the
    fluid's continuity and momentum, the dynamic boundary particles' continuity."""
    S, prm = m.S, m.prm
    renormalised_density_gradient(S, m.n, prm, m.cstart)
    compute_rates_modern(S, m.n, prm, m.cstart)
    ref = reference(S, prm)
    fl = S[st.KIND] == st.FLUID
    bd = (S[st.KIND] == st.FIXED) | (S[st.KIND] == st.PADDLE)
    for key, row, sel in (("drho", st.DRHO, fl), ("ax", st.AX, fl), ("az", st.AZ, fl),
                          ("drho", st.DRHO, bd)):
        want, got = ref[key][sel], S[row, sel]
        scale = np.max(np.abs(want))
        assert scale > 0, key
        assert np.max(np.abs(got - want)) / scale < 1e-9, key


def test_renormalised_gradient_is_exact_for_a_linear_field():
    _, m = tank()
    S = m.S
    fl = S[st.KIND] == st.FLUID
    S[st.RHO, fl] = 1000.0 + 3.0 * S[st.X, fl] - 7.0 * S[st.Z, fl]
    S[st.MASS, fl] = 1000.0 * m.physics.spacing ** 2  # volumes vary; exactness must not care
    renormalised_density_gradient(S, m.n, m.prm, m.cstart)
    assert np.allclose(S[st.GRX, fl], 3.0, atol=1e-9)
    assert np.allclose(S[st.GRZ, fl], -7.0, atol=1e-9)


def rest_density(depth, rho0, g, b, gamma):
    """Still water's density at a depth below its surface, at rest under dp = rho g dz with
    eq. (9): (1 + p / B)^(1 - 1/gamma) = 1 + (1 - 1/gamma) rho0 g depth / B."""
    k = 1.0 - 1.0 / gamma
    return rho0 * (1.0 + k * rho0 * g * depth / b) ** (1.0 / (gamma * k))


@pytest.mark.parametrize("kind", ["antuono", "fourtakas"])
def test_diffusion_leaves_a_hydrostatic_column_hydrostatic(kind):
    """At rest in still water's density field (dp = rho g dz), delta-SPH and Fourtakas add
    (almost) nothing to the continuity rate inside the fluid, where Molteni's term is of order
    delta h c0 grad rho."""
    rates = {}
    for form in ("molteni", kind):
        _, m = tank(depth=1.0, density_diffusion={"type": form, "delta": 0.1})
        S, ph = m.S, m.physics
        fl = S[st.KIND] == st.FLUID
        S[st.RHO, fl] = rest_density(1.0 - S[st.Z, fl], ph.rho_ref, ph.gravity, ph.b_tait,
                                     ph.gamma)
        equation_of_state_all(S, m.n, m.prm)
        renormalised_density_gradient(S, m.n, m.prm, m.cstart)
        compute_rates_modern(S, m.n, m.prm, m.cstart)
        # two supports (2h = 0.17 m) from the bed, the surface and the walls
        inner = fl & (S[st.Z] > 0.35) & (S[st.Z] < 0.65) & (S[st.X] > 0.35) & (S[st.X] < 0.65)
        rates[form] = np.abs(S[st.DRHO, inner])
    assert rates["molteni"].max() > 1e-2
    # Antuono's term vanishes for any field its renormalised gradient is exact for (a linear
    # one; this one is curved a little); Fourtakas' hydrostatic part is this field's pair by
    # pair, to round-off
    limit = (1e-3 if kind == "antuono" else 1e-8) * rates["molteni"].max()
    assert rates[kind].max() < limit


def test_hydrostatic_difference_series_matches_the_power():
    from csph_cli.model.diffusion import hydrostatic_density_difference

    b = 1000 * 30.0 ** 2 / 7
    for dz in (-0.2, -0.05, 0.0, 0.01, 0.2):
        exact = 1000 * ((1 + 1000 * G * dz / b) ** (1 / 7) - 1)
        got = hydrostatic_density_difference(1000.0, G, b, 7.0, dz)
        assert got == pytest.approx(exact, rel=1e-9, abs=1e-12)


def test_the_hydrostatic_step_follows_still_water_at_any_depth():
    """Fourtakas' hydrostatic part, taken along the profile through a's own density, is the
    density difference of water at rest (dp = rho g dz) to round-off at any depth; taken from
    the surface (hydrostatic_density_difference) its slope at depth is 5 p / (rho0 c^2) too
    steep (gamma 7)."""
    from csph_cli.model.diffusion import hydrostatic_density_difference, hydrostatic_density_step

    rho0, gamma, c0 = 1000.0, 7.0, 12.0 * math.sqrt(G * 0.4)
    b = rho0 * c0 ** 2 / gamma
    for depth in (0.0, 0.1, 0.4, 3.0):
        rho_a = rest_density(depth, rho0, G, b, gamma)
        p_a = b * ((rho_a / rho0) ** gamma - 1.0)
        for dz in (-0.04, -0.01, 0.01, 0.04):  # dz = z_a - z_b: b lies dz below a
            want = rest_density(depth + dz, rho0, G, b, gamma) - rho_a
            got = hydrostatic_density_step(rho_a, G * rho_a / (b + p_a), gamma, dz)
            assert got == pytest.approx(want, rel=1e-10)
        # gamma 1: rho = rho0 (1 + p / B), B = rho0 c^2, at rest rho0 exp(g depth / c^2)
        got = hydrostatic_density_step(rho0 * math.exp(G * depth / c0 ** 2), G / c0 ** 2, 1.0,
                                       0.04)
        want = rho0 * (math.exp(G * (depth + 0.04) / c0 ** 2) - math.exp(G * depth / c0 ** 2))
        assert got == pytest.approx(want, rel=1e-10)
        if depth > 0.4:  # the first-order slope below applies where p << rho0 c^2
            continue
        surface = hydrostatic_density_difference(rho0, G, b, gamma, 1e-3)
        step = hydrostatic_density_step(rho_a, G * rho_a / (b + p_a), gamma, 1e-3)
        assert surface / step - 1.0 == pytest.approx(5.0 * p_a / (rho0 * c0 ** 2), rel=0.02,
                                                     abs=1e-5)


# --------------------------------------------------------------------------- mDBC
def test_mdbc_extrapolates_a_linear_field_exactly():
    """With a linear fluid density (gamma = 1: linear pressure too), every wall particle whose
    ghost node has a full enough support gets exactly the field's value at its own position;
    below rho0 (suction) a wall particle stays at rho0: a wall does not pull on the water."""
    _, m = tank(boundary="mdbc", gamma=1.0)
    S = m.S
    fl = S[st.KIND] == st.FLUID
    bd = S[st.KIND] == st.FIXED

    def field(x, z):
        return 1005.0 + 5.0 * x + 11.0 * z

    S[st.RHO, fl] = field(S[st.X, fl], S[st.Z, fl])
    mdbc_density(S, m.n, m.prm, m.cstart)
    # ghost nodes well inside the water (not near its surface or the corners)
    xg = S[st.X] + 2 * S[st.WD] * S[st.NX]
    zg = S[st.Z] + 2 * S[st.WD] * S[st.NZ]
    ok = bd & (zg < 0.25) & (zg > 0.05) & (xg > 0.15) & (xg < 0.85)
    assert ok.sum() > 20
    assert np.allclose(S[st.RHO, ok], field(S[st.X, ok], S[st.Z, ok]), rtol=0, atol=1e-8)
    equation_of_state_all(S, m.n, m.prm)
    b = m.prm[pm.B_TAIT]
    assert np.allclose(S[st.P, ok], b * (field(S[st.X, ok], S[st.Z, ok]) / 1000.0 - 1), atol=1e-4)
    S[st.RHO, fl] = field(S[st.X, fl], S[st.Z, fl]) - 10.0  # below rho0 near the bed
    mdbc_density(S, m.n, m.prm, m.cstart)
    want = np.maximum(field(S[st.X, ok], S[st.Z, ok]) - 10.0, 1000.0)
    assert np.allclose(S[st.RHO, ok], want, rtol=0, atol=1e-8)
    assert np.any(want == 1000.0) and np.any(want > 1000.0)


def test_no_slip_mdbc_walls_continue_a_linear_velocity_through_the_face():
    """Under mdbc_velocity: no_slip a wall particle shows the viscous term 2 v_wall - v_ghost:
    with a linear velocity field in the water the ghost's value is exact (the corrected
    interpolation), so the velocity between particle and ghost passes through the wall's (zero)
    at the face, halfway; its own velocity stays the wall's; the gather's viscous force near
    the walls uses it, and nowhere else changes."""
    _, m = tank(boundary="mdbc", viscosity="laminar", nu=1e-3, mdbc_velocity="no_slip")
    S = m.S
    fl = S[st.KIND] == st.FLUID
    bd = S[st.KIND] == st.FIXED
    S[st.U, fl] = 0.3 + 2.0 * S[st.Z, fl] - 0.5 * S[st.X, fl]
    S[st.W, fl] = 0.7 * S[st.X, fl]
    mdbc_density(S, m.n, m.prm, m.cstart)
    xg = S[st.X] + 2 * S[st.WD] * S[st.NX]
    zg = S[st.Z] + 2 * S[st.WD] * S[st.NZ]
    ok = bd & (zg < 0.25) & (zg > 0.05) & (xg > 0.15) & (xg < 0.85)
    assert ok.sum() > 20
    x, z = xg[ok], zg[ok]
    assert np.allclose(S[st.UV, ok], -(0.3 + 2.0 * z - 0.5 * x), rtol=0, atol=1e-9)
    assert np.allclose(S[st.WV, ok], -0.7 * x, rtol=0, atol=1e-9)
    assert np.all(S[st.U, bd] == 0.0) and np.all(S[st.W, bd] == 0.0)
    compute_rates_modern(S, m.n, m.prm, m.cstart)
    slip = S[st.AX, fl].copy()
    _, still = tank(boundary="mdbc", viscosity="laminar", nu=1e-3)
    still.S[st.U, fl], still.S[st.W, fl] = S[st.U, fl], S[st.W, fl]
    mdbc_density(still.S, still.n, still.prm, still.cstart)
    compute_rates_modern(still.S, still.n, still.prm, still.cstart)
    xf, zf = S[st.X, fl], S[st.Z, fl]
    mid = (xf > 0.2) & (xf < 0.8)  # 2h = 0.2 m from the side walls
    near_bed, inner = mid & (zf < 0.1), mid & (zf > 0.2)
    assert not np.allclose(slip[near_bed], still.S[st.AX, fl][near_bed])
    assert np.allclose(slip[inner], still.S[st.AX, fl][inner], rtol=0, atol=1e-12)


def test_no_slip_needs_mdbc_particles_and_the_laminar_term():
    from csph_cli.case import CaseError

    for sph in ({"boundary": "dynamic", "paddle_boundary": "same", "viscosity": "laminar"},
                {"boundary": "mdbc", "viscosity": "artificial"}):
        with pytest.raises(CaseError, match="mdbc_velocity"):
            tank(mdbc_velocity="no_slip", **sph)


def test_mdbc_walls_above_the_water_stay_at_the_atmospheres_pressure():
    """A still tank's side wall: particles above the water, whose ghosts reach only the water
    below them, stay at p = 0 (a plain Shepard average gave them 0.3-0.4 kPa, which pushed the
    water off the wall); those below it read rho g (d - z) within 0.5 %."""
    _, m = tank(boundary="mdbc")
    S, dx, d = m.S, m.physics.spacing, 0.4
    mdbc_density(S, m.n, m.prm, m.cstart)
    equation_of_state_all(S, m.n, m.prm)
    wall = (S[st.KIND] == st.FIXED) & (S[st.X] < 0) & (S[st.X] > -dx)
    dry = wall & (S[st.Z] > d)
    wet = wall & (S[st.Z] > 0) & (S[st.Z] < d - dx)
    assert dry.sum() >= 3 and wet.sum() >= 5
    assert np.all(S[st.P, dry] == 0.0)
    hydro = 1000.0 * 9.81 * (d - S[st.Z, wet])
    assert np.allclose(S[st.P, wet], hydro, rtol=5e-3)


@pytest.mark.parametrize("behind", [False, True])
def test_water_in_tension_behind_an_mdbc_wall_is_not_pulled_onto_it(behind):
    """A lone particle in tension below an mDBC bed (behind its particles: overtopped water,
    -4 to -17 kPa, stuck to the underside of a flume's bed and slid along it at 3.5 m/s) feels
    the bed as if its own pressure were zero; on the bed, in front of it, its tension counts
    (a run-up jet stays on its wall); compressed, its pressure counts in full either way."""
    _, m = tank(boundary="mdbc")
    S, rho0, dx = m.S, m.physics.rho_ref, m.physics.spacing
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    lone = fl[np.argmin(np.hypot(S[st.X, fl] - 0.5, S[st.Z, fl]))]  # on the bed, mid-tank
    S[st.KIND, fl[fl != lone]] = st.RETIRED
    if behind:  # half a spacing below the bed's lowest row
        lowest = S[st.Z, S[st.KIND] == st.FIXED].min()
        S[st.Z, lone] = lowest - 0.5 * dx
    m.sort()  # the retired to the slot that no search visits, as every step bins them
    S = m.S
    lone = int(np.flatnonzero(S[st.KIND] == st.FLUID)[0])

    def accel(rho):
        S[st.RHO, lone] = rho
        equation_of_state_all(S, m.n, m.prm)
        compute_rates_modern(S, m.n, m.prm, m.cstart)
        return S[st.AX, lone], S[st.AZ, lone], S[st.P, lone]

    ax0, az0, p0 = accel(rho0)
    ax1, az1, p1 = accel(0.99 * rho0)
    assert p0 == 0.0 and p1 < -1e3
    if behind:
        assert (ax1, az1) == (ax0, az0)
    else:
        assert az1 < az0  # pulled towards the bed
    _, az2, p2 = accel(1.01 * rho0)
    assert p2 > 1e3 and (az2 < az0 if behind else az2 > az0)  # pushed off the bed


@pytest.mark.parametrize("rows", [1, 3])
def test_a_sheet_in_tension_is_held_to_an_mdbc_bed_as_far_as_it_wets_it(rows):
    """A sheet of water in tension on an mDBC bed (the bed's particles at rho0): one row thick,
    the bed's ghosts see less than WET_MIN of water, and the bed takes a part in the sheet's
    pressure term between a dry and a fully wet bed's, as far as they are wet; three rows
    thick, the ghosts are in the water and the bed pulls on the sheet in full, as the water
    beyond it would (a run-up jet stays on its wall). A fully dry bed takes no part: the
    one-row sheet falls at g."""
    _, m = tank(boundary="mdbc")
    S, rho0, dx = m.S, m.physics.rho_ref, m.physics.spacing
    fl = S[st.KIND] == st.FLUID
    sheet = fl & (S[st.Z] < rows * dx) & (S[st.X] > 0.2) & (S[st.X] < 0.8)
    S[st.KIND, fl & ~sheet] = st.RETIRED
    m.sort()
    S = m.S
    S[st.RHO, S[st.KIND] == st.FLUID] = 0.99 * rho0
    mdbc_density(S, m.n, m.prm, m.cstart)
    equation_of_state_all(S, m.n, m.prm)
    mid = (S[st.X] > 0.4) & (S[st.X] < 0.6)
    bottom = (S[st.KIND] == st.FLUID) & (S[st.Z] < dx) & mid
    bed = (S[st.KIND] == st.FIXED) & (S[st.Z] < 0) & (S[st.Z] > -dx) & mid
    walls = S[st.KIND] == st.FIXED
    wet = S[st.WET, bed].copy()
    assert np.all(S[st.P, bed] == 0.0)

    def az_bottom(wetness=None):
        if wetness is not None:
            S[st.WET, walls] = wetness
        compute_rates_modern(S, m.n, m.prm, m.cstart)
        return S[st.AZ, bottom].copy()

    held = az_bottom()
    full, dry = az_bottom(1.0), az_bottom(0.0)
    # its own tension pulls the sheet's bottom row up; the bed's part pulls it back down
    assert np.all(full < dry - 1.0)
    if rows == 1:
        assert np.all(wet < WET_MIN)
        assert np.allclose(dry, -9.81, rtol=1e-12)  # the row's own pairs are level
        assert np.all((full < held - 1.0) & (held < dry - 1.0)), (full, held, dry)
    else:
        assert np.all(wet > WET_MIN)
        assert np.allclose(held, full, rtol=1e-3), (held, full)


def test_mdbc_does_not_amplify_noise_under_a_thin_film():
    """Over a film 2.5 particles thick the ghost nodes' corrected systems are ill-conditioned:
    extrapolating their gradient turned 0.1 % noise in the water into 5 % in the wall (50x,
    which at a dam break's impact stalled the time step and sent particles through the wall).
    With the condition-number fallback no wall particle strays beyond 10x the noise (3.7x)."""
    _, m = tank(boundary="mdbc", gamma=1.0, spacing=0.02, depth=0.4)
    S = m.S
    fl = S[st.KIND] == st.FLUID
    film = fl & (S[st.Z] < 2.5 * 0.02)
    S[st.KIND, fl & ~film] = st.RETIRED
    noise = 1e-3
    S[st.RHO, film] = 1000.0 * (1 + noise * np.random.default_rng(1).standard_normal(film.sum()))
    mdbc_density(S, m.n, m.prm, m.cstart)
    wall = S[st.KIND] == st.FIXED
    assert np.abs(S[st.RHO, wall] / 1000.0 - 1).max() < 10 * noise


def test_hydrostatic_shepard_leaves_a_hydrostatic_column_as_it_is():
    """Eq. (18) averages one-sided supports at the bed and the surface: in an exactly hydrostatic
    column it lightens the bed's row by 0.17 kg/m3 and weighs down the surface's by as much each
    pass (a still tank's bed pressure +4.0 % with the filter every 30 steps). The hydrostatic
    form leaves the column as it is, to round-off, and still smooths noise."""
    _, m = tank(spacing=0.02, depth=0.4, shepard_every=30)
    S, prm = m.S, m.prm
    fl = S[st.KIND] == st.FLUID
    rho0, b, gamma, g = prm[pm.RHO_REF], prm[pm.B_TAIT], prm[pm.GAMMA], -prm[pm.GZ]
    top = S[st.Z, fl].max()
    S[st.RHO, fl] = rho0 * (1 + rho0 * g * (top - S[st.Z, fl]) / b) ** (1 / gamma)
    want = S[st.RHO].copy()
    plain = S.copy()
    shepard_filter(plain, m.n, prm, m.cstart)
    bed = fl & (S[st.Z] < 0.03)
    assert (plain[st.RHO, bed] - want[bed]).mean() < -0.1
    shepard_filter_hydrostatic(S, m.n, prm, m.cstart)
    assert np.abs(S[st.RHO, fl] - want[fl]).max() < 1e-9
    noisy = want.copy()
    noisy[fl] += np.random.default_rng(2).normal(0.0, 1.0, fl.sum())
    S[st.RHO] = noisy
    shepard_filter_hydrostatic(S, m.n, prm, m.cstart)
    assert np.std(S[st.RHO, fl] - want[fl]) < 0.5 * np.std(noisy[fl] - want[fl])


def test_paddle_mdbc_beside_dynamic_walls():
    """paddle_boundary: mdbc gives the paddle the densities that boundary: mdbc gives it and
    no continuity rate, and leaves the walls dynamic: their rates those of boundary: dynamic."""
    def flume(**sph):
        case = case_from_dict({
            "name": "p", "fluid": {"spacing": 0.04, "depth": 0.3},
            "geometry": {"walls": [[[-0.1, 0.0], [3.0, 0.0], [3.0, 0.6]]],
                         "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.6, "period": 1.5,
                                       "height": 0.03}},
            "time": {"end": 1.0}, "sph": {"scheme": "modern", **sph}})
        m = build_model(case, build_scene(case))
        S = m.S
        fl = S[st.KIND] == st.FLUID
        S[st.RHO, fl] *= 1 + 1e-3 * np.random.default_rng(4).standard_normal(fl.sum())
        S[st.U, fl] = 0.01
        return m

    hybrid, walls, full = (flume(boundary="dynamic", paddle_boundary="mdbc"),
                           flume(boundary="dynamic", paddle_boundary="same"),
                           flume(boundary="mdbc"))
    for m in (hybrid, walls, full):
        mdbc_density(m.S, m.n, m.prm, m.cstart)
        compute_rates_modern(m.S, m.n, m.prm, m.cstart)
    kind = hybrid.S[st.KIND]
    pad, fix = kind == st.PADDLE, kind == st.FIXED
    assert pad.sum() > 10
    assert np.array_equal(hybrid.S[st.RHO, pad], full.S[st.RHO, pad])
    assert not np.array_equal(hybrid.S[st.RHO, pad], walls.S[st.RHO, pad])
    assert np.all(hybrid.S[st.DRHO, pad] == 0.0)
    assert np.array_equal(hybrid.S[st.RHO, fix], walls.S[st.RHO, fix])
    assert np.array_equal(hybrid.S[st.DRHO, fix], walls.S[st.DRHO, fix])
    assert np.any(hybrid.S[st.DRHO, fix] != 0.0)
    # paddle mDBC costs a scene without a paddle nothing: it is not switched on
    assert hybrid.prm[pm.PADDLE_BOUNDARY] == 1.0
    assert tank(boundary="dynamic", paddle_boundary="mdbc")[1].prm[pm.PADDLE_BOUNDARY] == 0.0


def test_paddle_mdbc_needs_dynamic_walls():
    from csph_cli.case import CaseError

    with pytest.raises(CaseError, match="paddle_boundary"):
        tank(boundary="mdbc", paddle_boundary="mdbc")


# --------------------------------------------------------------------------- layers
def test_dynamic_boundary_layers_fill_the_support_with_normals_into_the_fluid():
    case, m = tank(boundary="dynamic")
    scene = build_scene(case)
    dx = scene.spacing
    assert case.sph.boundary_layers == 4  # ceil(2 x 1.7)
    fixed = scene.fixed
    # under the bed (the line z = 0) at x = 0.5 + dx/2: 4 rows, z = -(k + 1/2) dx
    col = np.sort(fixed[np.abs(fixed[:, 0] - (0.5 + 0.5 * dx)) < 0.5 * dx, 1])
    assert np.allclose(col, [-3.5 * dx, -2.5 * dx, -1.5 * dx, -0.5 * dx], atol=1e-9)
    bed = np.abs(fixed[:, 1] + 1.5 * dx) < 1e-9
    assert np.allclose(scene.fixed_normals[bed & (fixed[:, 0] > 0.1) & (fixed[:, 0] < 0.9)],
                       [0.0, 1.0])
    # corners are filled: the point diagonally behind the corner (-3.5 dx, -3.5 dx) is there,
    # its normal points at the corner, and its wall distance is its distance to the corner
    corner = np.argmin(np.hypot(fixed[:, 0] + 3.5 * dx, fixed[:, 1] + 3.5 * dx))
    assert np.hypot(*(fixed[corner] + 3.5 * dx)) < 1e-9
    assert np.allclose(scene.fixed_normals[corner], [2 ** -0.5, 2 ** -0.5])
    assert scene.fixed_wall_distance[corner] == pytest.approx(3.5 * 2 ** 0.5 * dx)
    # no boundary particle in the water (all behind the lines), none closer than 0.5 dx to
    # another
    assert fixed[:, 0].min() > -4 * dx and fixed[:, 1].min() > -4 * dx
    inside = (fixed[:, 0] > 0.0) & (fixed[:, 0] < 1.0) & (fixed[:, 1] > 0.0)
    assert not inside.any()
    d = np.hypot(fixed[:, None, 0] - fixed[None, :, 0], fixed[:, None, 1] - fixed[None, :, 1])
    assert np.min(d + np.eye(d.shape[0])) > 0.5 * dx
    # starting hydrostatic: the bed particle's pressure is rho0 g (depth - z) of its column
    S = m.S
    pb = ((S[st.KIND] == st.FIXED) & (np.abs(S[st.X] - (0.5 + 0.5 * dx)) < 0.5 * dx)
          & (np.abs(S[st.Z] + 0.5 * dx) < 1e-9))
    assert pb.sum() == 1
    depth = scene.fluid_surface.max()
    assert S[st.P, pb][0] == pytest.approx(1000 * G * (depth - S[st.Z, pb][0]), rel=0.02)


def test_dynamic_boundary_still_tank_stays_still():
    """Coarse (8 rows of water): the paper's scheme has a top row sunk by 0.3 dx on its wall
    springs and an rms speed of 0.037 sqrt(g d) after 1 s; the dynamic boundary keeps the surface
    where it started and the rms speed at about 0.01 sqrt(g d)."""
    case, m = tank(spacing=0.05, depth=0.4, boundary="dynamic")
    top0 = m.S[st.Z, m.S[st.KIND] == st.FLUID].max()
    res = m.advance(1.0, 100_000)
    assert res.ok and m.t == pytest.approx(1.0)
    S = m.S
    fl = S[st.KIND] == st.FLUID
    speed = np.hypot(S[st.U, fl], S[st.W, fl])
    assert speed.max() < 0.03 * math.sqrt(G * 0.4)
    assert np.sqrt(np.mean(speed ** 2)) < 0.012 * math.sqrt(G * 0.4)
    assert abs(S[st.Z, fl].max() - top0) < 0.1 * 0.05
    assert S[st.Z, fl].min() > 0.0  # nobody in the bed
    assert m.n_casualties == 0


# --------------------------------------------------------------------------- casualties
def test_out_of_range_particles_are_retired_and_recorded():
    _, m = tank()
    S = m.S
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    S[st.RHO, fl[5]] = 650.0  # below 0.7 rho0
    S[st.RHO, fl[9]] = 1400.0
    record, count = casualty_buffer()
    status, bad, left, dev = retire_out_of_range(S, m.n, m.prm, 0.25, record, count)
    assert status == 0 and bad == -1 and left == 0
    assert count[0] == 2
    assert set(record[:2, 0].astype(int)) == {int(S[st.ID, fl[5]]), int(S[st.ID, fl[9]])}
    assert np.all(record[:2, 1] == 0.25)
    assert S[st.KIND, fl[5]] == st.RETIRED and S[st.KIND, fl[9]] == st.RETIRED
    # stop mode: the first one stops the run
    _, m2 = tank(out_of_range="stop")
    S2 = m2.S
    f2 = np.flatnonzero(S2[st.KIND] == st.FLUID)
    S2[st.RHO, f2[3]] = 1400.0
    status, bad, _, _ = retire_out_of_range(S2, m2.n, m2.prm, 0.0, *casualty_buffer())
    assert status == 2 and bad == f2[3]


@pytest.mark.parametrize("integrator", ["symplectic", "pec", "predictor_corrector"])
def test_free_fall_is_exact_with_every_integrator(integrator):
    """A lone particle falls as z0 - g t^2 / 2: all three integrators are exact for a constant
    force (second order), and land on t_stop."""
    case = case_from_dict({
        "name": "f",
        "fluid": {"spacing": 0.05, "blocks": [{"x": [0.4, 0.45], "z": [0.5, 0.55]}]},
        "geometry": {"walls": [[[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]]},
        "time": {"end": 0.2}, "sph": {"scheme": "modern", "integrator": integrator}})
    m = build_model(case, build_scene(case))
    fl = m.S[st.KIND] == st.FLUID
    assert fl.sum() == 1
    z0 = m.S[st.Z, fl][0]
    res = m.advance(0.2, 10_000)
    assert res.ok and m.t == 0.2
    fl = m.S[st.KIND] == st.FLUID
    assert m.S[st.Z, fl][0] == pytest.approx(z0 - 0.5 * G * 0.2 ** 2, abs=1e-12)
    assert m.S[st.W, fl][0] == pytest.approx(-G * 0.2, abs=1e-12)


@pytest.mark.parametrize("slope", ["vertical", "2:1"])
def test_breakwater_layers_lie_in_the_solid_with_normals_out_of_it(slope):
    from csph_cli.scene import geometry as geo

    case = case_from_dict({
        "name": "b", "fluid": {"spacing": 0.04, "depth": 0.3},
        "geometry": {"walls": [[[-0.1, 0.0], [3.0, 0.0]]],
                     "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.6, "period": 1.5,
                                   "height": 0.03},
                     "breakwater": {"toe_x": 2.0, "slope": slope, "crest_z": 0.4}},
        "time": {"end": 1.0}, "sph": {"scheme": "modern"}})
    scene = build_scene(case)
    dx = scene.spacing
    px, pz = scene.pitch
    fixed, normals, wd = scene.fixed, scene.fixed_normals, scene.fixed_wall_distance
    poly = scene.breakwater
    lines = np.array([[*poly[0], *poly[1]], [*poly[1], *poly[2]]])  # the face and the crest
    solid = geo.inside_polygon(fixed[:, 0], fixed[:, 1], poly)
    # one lattice: the breakwater's particles are the fluid lattice's nodes (x0 = the paddle)
    i, j = fixed[solid, 0] / px - 0.5, fixed[solid, 1] / pz - 0.5
    assert np.allclose(i, np.round(i), atol=1e-9) and np.allclose(j, np.round(j), atol=1e-9)
    # nothing in the water and no crowding: every fluid particle a whole pitch or more from
    # every boundary one
    d = np.min(np.hypot(scene.fluid_x[:, None] - fixed[None, :, 0],
                        scene.fluid_z[:, None] - fixed[None, :, 1]), axis=1)
    assert d.min() > 0.99 * min(px, pz)
    # as deep as the walls' rows: every node of the solid within boundary_layers spacings of
    # the face or crest is a particle, each with its distance to them as its wall distance and
    # a unit normal out of the solid (its mirror image about the face is water)
    depth = geo.distance_to_segments(fixed[:, 0], fixed[:, 1], lines)
    assert np.allclose(wd[solid], depth[solid], atol=1e-12)
    assert depth[solid].max() < case.sph.boundary_layers * dx
    xs = px * (np.arange(-5, round(3.2 / px)) + 0.5)
    zs = pz * (np.arange(0, round(0.5 / pz)) + 0.5)
    gx, gz = (g.ravel() for g in np.meshgrid(xs, zs, indexing="ij"))
    want = (geo.inside_polygon(gx, gz, poly)
            & (geo.distance_to_segments(gx, gz, lines) < case.sph.boundary_layers * dx))
    assert solid.sum() == want.sum() > 20
    assert np.allclose(np.hypot(normals[solid, 0], normals[solid, 1]), 1.0)
    mirror = fixed[solid] + 2.0 * wd[solid, None] * normals[solid]
    assert not geo.inside_polygon(mirror[:, 0], mirror[:, 1], poly).any()


@pytest.mark.parametrize("rise", [0.5, 2.0])
def test_a_sloped_wall_line_is_the_lattice_s_nodes_behind_it(rise):
    """A beach drawn as a wall line (1:2 and 2:1 rise over run), beside the preset's walls: the
    particles behind its sloped line are the fluid lattice's nodes, every node there within
    boundary_layers spacings of it is one, each with the distance to the line as its wall
    distance and a unit normal whose mirror image is in the water; the water a whole pitch from
    every boundary particle, and no two boundary particles closer than a spacing."""
    from csph_cli.scene import geometry as geo

    toe, dx = 2.011, 0.04  # the toe off the lattice's columns
    top = [toe + 0.6 / rise, 0.6]
    case = case_from_dict({
        "name": "beach", "fluid": {"spacing": dx, "depth": 0.3},
        "geometry": {"walls": [[[-0.1, 0.0], [toe, 0.0], top]],
                     "wavemaker": {"type": "flap", "x": 0.0, "top_z": 0.6, "period": 1.5,
                                   "height": 0.03}},
        "time": {"end": 1.0}, "sph": {"scheme": "modern"}})
    scene = build_scene(case)
    px, pz = scene.pitch
    fixed, normals, wd = scene.fixed, scene.fixed_normals, scene.fixed_wall_distance
    line = np.array([[toe, 0.0, *top]])
    n = np.array([-rise, 1.0]) / np.hypot(rise, 1.0)  # into the water
    side = (fixed[:, 0] - toe) * n[0] + fixed[:, 1] * n[1]
    foot = ((fixed[:, 0] - toe) * (top[0] - toe) + fixed[:, 1] * top[1]) / (
        (top[0] - toe) ** 2 + top[1] ** 2)
    # behind the slope, clear of the bed's rows (z > 0) and of the line's ends
    band = (side < 0) & (fixed[:, 1] > 0.5 * dx) & (foot > 0.1) & (foot < 0.9)
    i, j = fixed[band, 0] / px - 0.5, fixed[band, 1] / pz - 0.5
    assert np.allclose(i, np.round(i), atol=1e-9) and np.allclose(j, np.round(j), atol=1e-9)
    depth = geo.distance_to_segments(fixed[:, 0], fixed[:, 1], line)
    assert np.allclose(wd[band], depth[band], atol=1e-12)
    assert depth[band].max() < case.sph.boundary_layers * dx
    assert np.allclose(normals[band], n, atol=1e-12)
    mirror = fixed[band] + 2.0 * wd[band, None] * normals[band]
    assert np.all((mirror[:, 0] - toe) * n[0] + mirror[:, 1] * n[1] > 0)
    xs = px * (np.arange(0, round(4.0 / px)) + 0.5)
    zs = pz * (np.arange(0, round(0.6 / pz)) + 0.5)
    gx, gz = (g.ravel() for g in np.meshgrid(xs, zs, indexing="ij"))
    gside = (gx - toe) * n[0] + gz * n[1]
    gfoot = ((gx - toe) * (top[0] - toe) + gz * top[1]) / ((top[0] - toe) ** 2 + top[1] ** 2)
    want = ((gside < 0) & (gz > 0.5 * dx) & (gfoot > 0.1) & (gfoot < 0.9)
            & (geo.distance_to_segments(gx, gz, line) < case.sph.boundary_layers * dx))
    assert band.sum() == want.sum() > 20
    d = np.min(np.hypot(scene.fluid_x[:, None] - fixed[None, :, 0],
                        scene.fluid_z[:, None] - fixed[None, :, 1]), axis=1)
    assert d.min() > 0.99 * min(px, pz)
    nn = np.hypot(fixed[:, None, 0] - fixed[None, :, 0], fixed[:, None, 1] - fixed[None, :, 1])
    np.fill_diagonal(nn, np.inf)
    assert nn.min() > 0.99 * min(px, pz)


def near_a_bed_particle(m):
    """The fluid particle nearest a bed particle mid-tank, moved to 0.1 dx across and 0.28 dx
    above it (within the contact guard's 0.6 dx), the state sorted again: the moved particle
    (now the lowest fluid particle) and its offsets (x, z) from every wall particle."""
    S, dx = m.S, m.physics.spacing
    fl = np.flatnonzero(S[st.KIND] == st.FLUID)
    bed = np.flatnonzero((S[st.KIND] == st.FIXED) & (S[st.Z] < 0) & (S[st.Z] > -dx))
    b = bed[np.argmin(np.abs(S[st.X, bed] - 0.5))]
    a = fl[np.argmin(np.hypot(S[st.X, fl] - S[st.X, b], S[st.Z, fl] - S[st.Z, b]))]
    S[st.X, a], S[st.Z, a] = S[st.X, b] + 0.1 * dx, S[st.Z, b] + 0.28 * dx
    m.sort()
    S = m.S
    moved = np.flatnonzero(S[st.KIND] == st.FLUID)
    moved = moved[np.argmin(S[st.Z, moved])]
    walls = np.flatnonzero(S[st.KIND] == st.FIXED)
    return moved, S[st.X, moved] - S[st.X, walls], S[st.Z, moved] - S[st.Z, walls]


def test_contact_guard_acts_only_on_a_particle_about_to_pass_an_mdbc_wall():
    """The guard is eq. (10) with r0 = 0.6 dx between fluid and mDBC particles: in a still tank
    no pair is that close and the rates are those without it; a particle moved to 0.3 dx from a
    bed particle gets exactly the Lennard-Jones push from it, and nobody else changes."""
    from csph_cli.model.terms import lennard_jones_factor

    _, m = tank(boundary="mdbc")
    S, prm, dx = m.S, m.prm, m.physics.spacing
    assert prm[pm.GUARD_R0] == pytest.approx(0.6 * dx)
    assert tank(boundary="dynamic")[1].prm[pm.GUARD_R0] == 0.0

    def rates(guard):
        p = prm.copy()
        p[pm.GUARD_R0] = guard
        mdbc_density(S, m.n, p, m.cstart)
        equation_of_state_all(S, m.n, p)
        compute_rates_modern(S, m.n, p, m.cstart)
        return S[[st.DRHO, st.AX, st.AZ]].copy()

    assert np.array_equal(rates(prm[pm.GUARD_R0]), rates(0.0))
    moved, ex, ez = near_a_bed_particle(m)
    S = m.S
    with_guard, without = rates(prm[pm.GUARD_R0]), rates(0.0)
    f = np.array([lennard_jones_factor(r2, 0.6 * dx, prm[pm.LJ_D], prm[pm.LJ_N1], prm[pm.LJ_N2])
                  for r2 in ex ** 2 + ez ** 2])
    assert np.count_nonzero(f) == 1 and f.max() > 0
    diff = with_guard - without
    assert diff[1, moved] == pytest.approx(np.sum(f * ex), rel=1e-12)
    assert diff[2, moved] == pytest.approx(np.sum(f * ez), rel=1e-12)
    diff[1:, moved] = 0.0
    assert not np.any(diff)
    # the energy budget holds the guard's spring: U(r) of eq. (10) for that one pair
    r = float(np.min(np.hypot(ex, ez)))
    q = 0.6 * dx / r
    n1, n2 = prm[pm.LJ_N1], prm[pm.LJ_N2]
    spring = prm[pm.LJ_D] * ((q ** n1 - 1.0) / n1 - (q ** n2 - 1.0) / n2)
    wall = energies(S, prm, m.cstart)[3]
    assert wall == pytest.approx(S[st.MASS, moved] * spring, rel=1e-12) and wall > 0
    p = prm.copy()
    p[pm.GUARD_R0] = 0.0
    assert energies(S, p, m.cstart)[3] == 0.0


def test_contact_guard_takes_out_the_closing_speed_of_a_particle_near_an_mdbc_wall():
    """The guard's dissipative half: a particle 0.3 dx above a bed particle and closing on it at
    2 m/s gets, beside the spring, (c0 / r0) v_n (1 - r / r0) along r_ab from that one pair (the
    water-hammer rate over the guard's reach); moving away at the same speed, the spring only.
    c0 / r0 times the largest step the scheme takes stays below 1: no overshoot."""
    from csph_cli.model.terms import lennard_jones_factor

    _, m = tank(boundary="mdbc")
    prm = m.prm
    r0, c0 = prm[pm.GUARD_R0], prm[pm.C_REF]
    moved, ex, ez = near_a_bed_particle(m)
    S = m.S
    near = int(np.argmin(ex ** 2 + ez ** 2))
    r = math.hypot(ex[near], ez[near])
    spring = lennard_jones_factor(r * r, r0, prm[pm.LJ_D], prm[pm.LJ_N1], prm[pm.LJ_N2])

    def rates(w, guard):
        S[st.U, moved], S[st.W, moved] = 0.0, w
        p = prm.copy()
        p[pm.GUARD_R0] = guard
        mdbc_density(S, m.n, p, m.cstart)
        equation_of_state_all(S, m.n, p)
        compute_rates_modern(S, m.n, p, m.cstart)
        return S[st.AX, moved], S[st.AZ, moved]

    for w, closing in ((-2.0, True), (2.0, False)):
        ax, az = rates(w, r0)
        ax0, az0 = rates(w, 0.0)
        v_n = -w * ez[near] / r  # the closing speed along r_ab
        damping = (c0 / r0) * max(v_n, 0.0) * (1.0 - r / r0) / r
        assert (damping > 0) == closing
        assert ax - ax0 == pytest.approx((spring + damping) * ex[near], rel=1e-9)
        assert az - az0 == pytest.approx((spring + damping) * ez[near], rel=1e-9)
    dt_largest = prm[pm.CFL] * m.physics.h / c0
    assert c0 / r0 * dt_largest < 1.0


def test_the_bench_counts_the_pairs_a_gather_evaluates():
    """`csph bench`'s pair count (cells.count_pairs) is the brute-force count of neighbours
    within 2h of each fluid particle, and the search visits more candidates than that."""
    from csph_cli.model.cells import count_pairs

    _, m = tank(boundary="dynamic")
    jitter(m)
    S = m.S
    out = np.zeros((2, m.n))
    count_pairs(S, m.n, m.prm, m.cstart, out)
    h = m.prm[pm.H]
    live = S[st.KIND] != st.RETIRED
    for a in np.flatnonzero(S[st.KIND] == st.FLUID):
        r2 = (S[st.X] - S[st.X, a]) ** 2 + (S[st.Z] - S[st.Z, a]) ** 2
        want = np.sum(live & (r2 < 4 * h * h)) - 1
        assert out[1, a] == want
        assert out[0, a] >= want
    assert np.all(out[:, S[st.KIND] != st.FLUID] == 0)


@pytest.mark.parametrize("sph", [{}, {"mdbc_velocity": "free_slip"},
                                 {"mdbc_velocity": "no_slip"}])
def test_preset_gather_is_the_general_gather_to_the_bit(sph):
    """The preset's options compiled in as constants (rates_modern.fluid_pairs, wall_pairs) give
    the same sums in the same order as the general loops: equal to the last bit."""
    from csph_cli.model.rates_modern import compute_rates_modern_paths
    _, m = tank(**sph)
    jitter(m)
    S, prm = m.S, m.prm
    general = S.copy()
    compute_rates_modern_paths(S, m.n, prm, m.cstart, True)
    compute_rates_modern_paths(general, m.n, prm, m.cstart, False)
    fluid = S[st.KIND] == st.FLUID
    rows = [st.DRHO, st.AX, st.AZ, st.DT_BOUND, st.PADDLE_POWER, st.VX, st.VZ]
    assert np.array_equal(S[rows], general[rows])
    assert np.abs(S[st.AX, fluid]).max() > 0.1  # the jitter's velocities drive real forces

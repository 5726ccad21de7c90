"""The paper's pairwise terms, one inlined function each; `rates.py` fuses them in one pass."""

from .jit import kernel


@kernel
def continuity_term(m_b, grad_f, du, dw, dx, dz):
    """Eq. (3): m_b (u_a - u_b) . grad_a W_ab."""
    return m_b * grad_f * (du * dx + dw * dz)


@kernel
def artificial_viscosity(vdotr, inv_r2e, h, rho_bar, c_bar, alpha, beta):
    """Eqs. (5)-(7): Monaghan's Pi_ab, zero for separating pairs; inv_r2e = 1 / (r^2 + eta^2)."""
    if vdotr >= 0.0:
        return 0.0
    phi = h * vdotr * inv_r2e
    return (-alpha * c_bar * phi + beta * phi * phi) / rho_bar


@kernel
def momentum_factor(m_b, pr2_a, pr2_b, pi_ab, grad_f):
    """Eq. (4): the scalar s with (Du/Dt)_a += s (r_a - r_b), pressure plus viscosity, with
    pr2 = P / rho^2 of each particle."""
    return -m_b * (pr2_a + pr2_b + pi_ab) * grad_f


@kernel
def lennard_jones_factor(r2, r0, d_coef, n1, n2):
    """Eq. (10): f with force per unit mass f (r_a - r_b), repulsive for r < r0, else 0."""
    r02 = r0 * r0
    if r2 >= r02:
        return 0.0
    s = r02 / r2
    return d_coef * (s ** (0.5 * n1) - s ** (0.5 * n2)) / r2


@kernel
def xsph_term(m_b, rho_bar, dv, w_ab):
    """Eq. (11): m_b / rho_ab (v_b - v_a) W_ab, one velocity component."""
    return m_b / rho_bar * dv * w_ab


@kernel
def viscous_signal(vdotr, inv_r2e, h):
    """|h u_ab . r_ab / (r_ab^2 + eta^2)|: the viscous term of the time-step rule."""
    return abs(h * vdotr * inv_r2e)


@kernel
def density_diffusion_term(delta, h, c_ref, v_b, rho_a, rho_b, grad_f, r2, eta2):
    """Molteni & Colagrossi (2009): 2 delta h c0 V_b (rho_a - rho_b) r_ab . grad_a W / (r^2 +
    eta^2), the remedy for the pressure noise of eq. (3); not in the paper (off by default)."""
    return 2.0 * delta * h * c_ref * v_b * (rho_a - rho_b) * grad_f * r2 / (r2 + eta2)

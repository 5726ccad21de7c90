"""Viscosity and momentum terms of the modern gather: the laminar term (not in the paper) and
the paper's artificial viscosity (5)-(7) and momentum (4) written for per-particle p / rho^2
and a per-pair 1 / (r^2 + eta^2), since divisions dominate a pair's cost."""

from .jit import kernel


@kernel
def laminar_viscosity(m_b, nu, rho_a, rho_b, grad_f, r2, inv_r2e):
    """Morris et al. (1997) in the form of Lo & Shao (2002): the factor s with (Du/Dt)_a +=
    s (u_a - u_b), s = m_b 4 nu r_ab . grad_a W / ((rho_a + rho_b)(r^2 + eta^2)) (s < 0);
    inv_r2e = 1 / (r^2 + eta^2)."""
    return m_b * 4.0 * nu * grad_f * r2 * inv_r2e / (rho_a + rho_b)


@kernel
def laminar_viscosity_reciprocal(m_b, nu, grad_f, r2, inv_both):
    """laminar_viscosity with inv_both = 1 / ((r^2 + eta^2)(rho_a + rho_b)) given: the same s to
    round-off, with the pair's two divisions made one."""
    return m_b * 4.0 * nu * grad_f * r2 * inv_both


@kernel
def artificial_viscosity_pair(vdotr, inv_r2e, h, rho_a, rho_b, c_a, c_b, alpha, beta):
    """Eqs. (5)-(7) with 1 / (r^2 + eta^2) given: Pi_ab = (-alpha c_ab phi + beta phi^2) /
    rho_ab, phi = h u_ab . r_ab / (r^2 + eta^2), zero for separating pairs (terms.
    artificial_viscosity with the pair's sums in place of its means)."""
    if vdotr >= 0.0:
        return 0.0
    phi = h * vdotr * inv_r2e
    return (-alpha * (c_a + c_b) * phi + 2.0 * beta * phi * phi) / (rho_a + rho_b)


@kernel
def momentum_pair(m_b, pr2_a, pr2_b, pi_ab, grad_f):
    """Eq. (4) with p / rho^2 given per particle: s with (Du/Dt)_a += s r_ab."""
    return -m_b * (pr2_a + pr2_b + pi_ab) * grad_f

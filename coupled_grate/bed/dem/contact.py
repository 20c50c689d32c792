"""Soft-sphere contact laws of the dissertation (section 4.1), one pair at a time.

Normal: linear spring-dashpot, F^n = k^n delta n - gamma^n v^n (Eq. 4-4 to 4-6), with the damping of
each pair computed from the restitution coefficient e_n and the pair's effective mass (Eq. 4-12),
so e_n is the same for every pair; contact time t_n from Eq. 4-13. Tangential: Cundall-Strack spring
with history plus an optional dashpot, capped by Coulomb friction (Eq. 4-7 to 4-9).

2-D conventions: n points from j to i; the tangent is t = z x n = (-n_y, n_x); the tangential
spring is a scalar xi along t, so it turns with the contact by construction (in the plane the
tangent space of a contact is one-dimensional). Walls are pairs with infinite mass (m_eff = m_i).
"""
import math

from numba import njit


def contact_time(k_n, e_n, m_eff):
    """t_n [s] of Eq. 4-13, pi / sqrt(k_n / m_eff - (gamma_n / 2 m_eff)^2), with the damping of
    Eq. 4-12 (gamma_n = C sqrt(m_eff), `damping_coefficient`): pi sqrt(m_eff (1 + c^2) / k_n),
    c = -ln(e_n) / pi."""
    c = -math.log(e_n) / math.pi
    return math.pi * math.sqrt(m_eff * (1.0 + c * c) / k_n)


@njit(cache=True)
def damping_coefficient(e_n, k_n):
    """C [kg^0.5 / s] with gamma^n = C sqrt(m_eff) for restitution e_n: Eq. 4-12 solved once per
    material pair, so that each contact needs only a square root."""
    c = -math.log(e_n) / math.pi
    return 2.0 * math.sqrt(k_n) * c / math.sqrt(1.0 + c * c)


@njit(cache=True, inline="always")
def pair_force(nx, ny, delta, dvx, dvy, spin, gamma_n, xi, k_n, k_t, gamma_t_ratio, mu, dt):
    """Force on i from one contact, and its new tangential spring.

    nx, ny: unit normal from j to i; delta [m] > 0: overlap (Eq. 4-4); dvx, dvy: v_i - v_j [m/s] at
    the centres (for a wall, minus the wall's velocity at the contact point); spin = a_i w_i + a_j w_j
    [m/s] (a: lever arms); gamma_n [kg/s]: the pair's normal damping, C sqrt(m_eff) from
    `damping_coefficient` (Eq. 4-12); xi [m]: tangential spring before the step; k_n, k_t [N/m];
    gamma_t_ratio: the tangential dashpot as a fraction of the normal one; mu: Coulomb coefficient.
    Returns (F_n, F_t, xi_new): F_n along n, F_t along t = (-n_y, n_x) [N]; the torque on i is
    -a_i F_t (and on j, -a_j F_t: the same sense)."""
    v_n = dvx * nx + dvy * ny                       # > 0: separating (Eq. 4-5)
    f_n = k_n * delta - gamma_n * v_n               # Eq. 4-6
    v_t = dvx * -ny + dvy * nx - spin               # contact-point slip along t (Eq. 4-7, 4-8)
    xi_new = xi + v_t * dt
    f_t = -k_t * xi_new - gamma_t_ratio * gamma_n * v_t
    cap = mu * abs(f_n)                             # Eq. 4-9: Coulomb limit
    if abs(f_t) > cap:
        f_t = math.copysign(cap, f_t)
        xi_new = -f_t / k_t if k_t > 0.0 else 0.0   # the spring truncated to what friction holds
    return f_n, f_t, xi_new


@njit(cache=True, inline="always")
def rolling_torque(m_r, w_rel, radius, f_n, k_n, mu_r, dt):
    """Rolling resistance, elastic-plastic spring model (Ai et al. 2011, 'EPSD' without its dashpot):
    M_r += -k_r w_rel dt with k_r = 2.25 k_n mu_r^2 R*^2, capped at mu_r R* |F_n|. w_rel [rad/s]:
    w_i - w_j (or the wall's); R* [m]: the pair's r_i r_j / (r_i + r_j) (a wall: r_i). Returns the
    new torque on i [N m] (on j it is exactly the opposite)."""
    k_r = 2.25 * k_n * mu_r * mu_r * radius * radius
    m_new = m_r - k_r * w_rel * dt
    cap = mu_r * radius * abs(f_n)
    if abs(m_new) > cap:
        m_new = math.copysign(cap, m_new)
    return m_new


def tangential_stiffness(ratio, k_n, t_n, m_eff):
    """Eq. 4-10: k^t = kappa m_eff pi^2 / t_n^2 [N/m] with kappa the tangential-to-normal ratio."""
    return ratio * m_eff * math.pi ** 2 / t_n ** 2


def stiffness_ratio(nu_i, G_i, nu_j, G_j):
    """Eq. 4-11 (Di Maio & Di Renzo): [(1-nu_i)/G_i + (1-nu_j)/G_j] / [(1-nu_i/2)/G_i + (1-nu_j/2)/G_j]."""
    return ((1 - nu_i) / G_i + (1 - nu_j) / G_j) / ((1 - 0.5 * nu_i) / G_i + (1 - 0.5 * nu_j) / G_j)

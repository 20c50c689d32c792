"""Overbed feeding of Sousa & Azevedo: particles in flight (Eq. 2a, 2b) and sliding on the bed (Eq. 3).

Frames: world (X horizontal towards the grate's exit, Z up) with its origin at the grate's upper
end; grate frame (x along the grate, downhill; y normal to it, up). theta is the grate angle:
x = X cos(theta) - Z sin(theta), y = X sin(theta) + Z cos(theta).

A particle in flight follows Eq. 2a, 2b exactly for a drag rate A constant over the step; it hits
the bed surface y = h(x) (h from the column masses, linear between column centres), keeps
restitution e times its normal velocity (the paper: e = 0), then slides along the surface with
Eq. 3 until it stops and is deposited into the column where it stopped, or until it leaves the grate
at its exit (x > L: outflow). The back wall of the feeder end (x = 0) stops it.
"""
import math

from numba import njit

FREE, FLYING, SLIDING = 0, 1, 2


@njit(cache=True)
def drag_rate(diameter, mass, rho_gas, c_drag, du, dv):
    """A [1/s] of Eq. 2a/2b: (pi D^2 / 8) rho_G C_D |U_G - U| / m.

    The paper prints A without the 1/m; it is needed for A dt to be dimensionless (its Eq. 1 divided
    by m)."""
    return math.pi * diameter * diameter / 8.0 * rho_gas * c_drag * math.sqrt(du * du + dv * dv) / mass


@njit(cache=True)
def _phi1(x):
    """(1 - e^-x) / x, stable down to x = 0."""
    return -math.expm1(-x) / x if x > 1e-8 else 1.0 - 0.5 * x


@njit(cache=True)
def _phi2(x):
    """(x - 1 + e^-x) / x^2, stable down to x = 0 (-> 1/2)."""
    return (x + math.expm1(-x)) / (x * x) if x > 1e-3 else 0.5 - x / 6.0 + x * x / 24.0 - x ** 3 / 120.0


@njit(cache=True)
def flight(u, v, X, Z, u_gas, v_gas, A, g, dt):
    """One step of Eq. 2a, 2b (exact for constant A) and the positions they integrate to:

        u' = u e^{-A dt} + u_G (1 - e^{-A dt}),   v' = v e^{-A dt} + (v_G - g / A)(1 - e^{-A dt})

    written with phi1 = (1 - e^{-x}) / x and phi2 = (x - 1 + e^{-x}) / x^2 (x = A dt) so that small
    A loses no digits and A = 0 is free fall exactly. Returns (u, v, X, Z) at t + dt."""
    x = A * dt
    e = math.exp(-x)
    p1, p2 = _phi1(x), _phi2(x)
    X_new = X + u * dt * p1 + u_gas * dt * (1.0 - p1)
    Z_new = Z + v * dt * p1 + v_gas * dt * (1.0 - p1) - g * dt * dt * p2
    return u * e + u_gas * (1.0 - e), v * e + v_gas * (1.0 - e) - g * dt * p1, X_new, Z_new


@njit(cache=True)
def surface(x, h, dx):
    """Bed surface height h(x) [m] normal to the grate and its slope dh/dx, linear between the
    column centres (x_j = (j + 1/2) dx), extrapolated flat... by the end slopes beyond them."""
    nx = h.shape[0]
    s = x / dx - 0.5
    k = int(math.floor(s))
    if k < 0:
        k = 0
    elif k > nx - 2:
        k = nx - 2
    w = s - k
    slope = (h[k + 1] - h[k]) / dx
    return max(0.0, h[k] + w * (h[k + 1] - h[k])), slope


@njit(cache=True)
def slide(s, alpha, mu_d, g, dt):
    """One step of Eq. 3 for the speed s [m/s] along a surface at angle alpha to the horizontal
    (positive: descending towards the exit): ds/dt = g (sin(alpha) - mu_d cos(alpha) sign(s)).

    Friction is a reaction: it decelerates, never reverses. A particle at rest stays at rest if and
    only if |tan(alpha)| <= mu_d (then it is deposited). Returns (s, stopped)."""
    sa = math.sin(alpha)
    ca = math.cos(alpha)
    if s == 0.0:
        if abs(sa) <= mu_d * ca:
            return 0.0, True
        return g * (sa - mu_d * ca * math.copysign(1.0, sa)) * dt, False
    new = s + g * (sa - mu_d * ca * math.copysign(1.0, s)) * dt
    if new * s <= 0.0:
        return 0.0, abs(sa) <= mu_d * ca
    return new, False


@njit(cache=True)
def to_grate(X, Z, ct, st):
    return X * ct - Z * st, X * st + Z * ct


@njit(cache=True)
def to_world(x, y, ct, st):
    return x * ct + y * st, -x * st + y * ct

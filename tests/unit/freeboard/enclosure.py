"""The exact wall flux of a rectangular enclosure (infinite in z) full of an isothermal gray gas
with cold black walls: from a point (x0, 0) of the bottom wall every direction s = (cos b cos a,
cos b sin a, sin b) sees I_b (1 - exp(-kappa d(a) / cos b)), d(a) the in-plane distance to the
opposite boundary, so
    q(x0) = I_b int_0^pi sin a int_-pi/2^pi/2 cos^2 b (1 - exp(-kappa d(a) / cos b)) db da,
(Crosbie & Schrenker 1982 tabulate it), here by Gauss-Legendre quadrature split at the corners
(converged to 1e-9). kappa -> inf gives sigma T^4."""
import numpy as np

SIGMA = 5.670374419e-8


def exact_bottom_flux(x0, kappa, W=1.0, H=1.0, T=1000.0, n=400):
    Ib = SIGMA * T ** 4 / np.pi
    b, wb = np.polynomial.legendre.leggauss(n // 2)
    beta, wbeta = 0.5 * np.pi * b, 0.5 * np.pi * wb
    a, wa = np.polynomial.legendre.leggauss(n)
    cuts = [0.0, np.arctan2(H, W - x0), np.pi - np.arctan2(H, x0), np.pi]
    total = 0.0
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        al, wal = 0.5 * (hi - lo) * a + 0.5 * (hi + lo), 0.5 * (hi - lo) * wa
        c, s = np.cos(al), np.sin(al)
        right = np.where(c > 0, (W - x0) / np.where(c > 0, c, 1.0), np.inf)
        left = np.where(c < 0, x0 / np.where(c < 0, -c, 1.0), np.inf)
        d = np.minimum(np.minimum(right, left), H / s)
        inner = (np.cos(beta)[None, :] ** 2 * (1.0 - np.exp(-kappa * d[:, None] / np.cos(beta)[None, :]))) @ wbeta
        total += (s * inner) @ wal
    return Ib * total


def exact_mean_bottom_flux(kappa, W=1.0, H=1.0, T=1000.0):
    x, w = np.polynomial.legendre.leggauss(40)
    return sum(0.5 * wi * exact_bottom_flux(0.5 * W * (xi + 1.0), kappa, W, H, T, n=200) for xi, wi in zip(x, w))

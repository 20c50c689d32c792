"""Mixture properties of many cells at once: cp, h (thermo.py) and the mixture-averaged
viscosity, conductivity and diffusion coefficients, from the same species fits Cantera uses, so
the values are Cantera's to round-off (tests), at a compiled loop's cost.

Cantera's mixture-averaged model (its MixTransport), with lT = ln T and p(lT) a quartic:
    mu_k = (T^1/4 p_mu,k(lT))^2,   lambda_k = T^1/2 p_lambda,k(lT),   D_kj = T^3/2 p_D,kj(lT) / P
    mu = sum_k X_k mu_k / sum_j X_j Phi_kj,  Phi_kj = (1 + (mu_k/mu_j)^1/2 (W_j/W_k)^1/4)^2 / (8 (1 + W_k/W_j))^1/2
(Wilke 1950), lambda = (sum_k X_k lambda_k + 1 / sum_k X_k / lambda_k) / 2 (Mathur et al. 1967),
    D_k = (Wbar - X_k W_k) / (Wbar sum_{j != k} X_j / D_jk)
with mole fractions floored at 1e-20 as Cantera does. Units: Pa s, W/(m K), m2/s.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

TINY = 1e-20


class Transport:
    """The species fits of a Cantera Solution with mixture-averaged transport."""

    def __init__(self, gas):
        if gas.transport_model != "mixture-averaged":
            raise ValueError(f"transport model {gas.transport_model!r}: the compiled path reproduces "
                             "'mixture-averaged' only")
        K = gas.n_species
        self.W = np.asarray(gas.molecular_weights, float)
        self.visc = np.array([gas.get_viscosity_polynomial(k) for k in range(K)])
        self.cond = np.array([gas.get_thermal_conductivity_polynomial(k) for k in range(K)])
        self.diff = np.array([[gas.get_binary_diff_coeffs_polynomial(i, j) for j in range(K)] for i in range(K)])
        if self.visc.shape[1] != 5:
            raise ValueError("transport fits of degree other than 4 (Cantera's CK mode) are not reproduced")

    def mixture(self, T, P, X):
        """(mu [Pa s], lambda [W/(m K)], D (n, K) [m2/s]) of cells T (n,), P (n,), mole fractions X (n, K)."""
        X = np.ascontiguousarray(np.atleast_2d(X), float)
        n = X.shape[0]
        T = np.ascontiguousarray(np.broadcast_to(np.asarray(T, float), (n,)))
        P = np.ascontiguousarray(np.broadcast_to(np.asarray(P, float), (n,)))
        mu, lam, D = np.empty(n), np.empty(n), np.empty_like(X)
        mixture_transport(T, P, X, self.W, self.visc, self.cond, self.diff, mu, lam, D)
        return mu, lam, D


@njit(cache=True, inline="always")
def _quartic(c, lt):
    return c[0] + lt * (c[1] + lt * (c[2] + lt * (c[3] + lt * c[4])))


@njit(cache=True, parallel=True)
def mixture_transport(T, P, X, W, visc, cond, diff, mu, lam, D):
    n, K = X.shape
    for i in prange(n):
        t = T[i]
        lt = math.log(t)
        sq, t14 = math.sqrt(t), math.sqrt(math.sqrt(t))
        x = np.empty(K)
        smu = np.empty(K)
        muk = np.empty(K)
        wbar = 0.0
        for k in range(K):
            x[k] = max(X[i, k], TINY)
            smu[k] = t14 * _quartic(visc[k], lt)
            muk[k] = smu[k] * smu[k]
            wbar += X[i, k] * W[k]
        m = 0.0
        s1 = 0.0
        s2 = 0.0
        for k in range(K):
            den = 0.0
            for j in range(K):
                phi = ((1.0 + smu[k] / smu[j] * math.sqrt(math.sqrt(W[j] / W[k]))) ** 2
                       / math.sqrt(8.0 * (1.0 + W[k] / W[j])))
                den += x[j] * phi
            m += x[k] * muk[k] / den
            lk = sq * _quartic(cond[k], lt)
            s1 += x[k] * lk
            s2 += x[k] / lk
        mu[i] = m
        lam[i] = 0.5 * (s1 + 1.0 / s2)
        tp = t * sq / P[i]
        for k in range(K):
            s = 0.0
            for j in range(K):
                if j != k:
                    s += x[j] / (tp * _quartic(diff[j, k], lt))
            if s <= 0.0:
                D[i, k] = tp * _quartic(diff[k, k], lt)
            else:
                D[i, k] = (wbar - X[i, k] * W[k]) / (wbar * s)

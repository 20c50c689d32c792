"""Net production rates of a mechanism of global reactions and their exact Jacobian, compiled and
vectorised over cells, built from Cantera's parsed reactions (no constant typed in twice).

Reaction r of a mechanism (Arrhenius or PLOG, no third bodies or falloff):
    q_r = k_f(T, P) prod_j F(C_j, o_rj) - [reversible] k_f / K_c prod_j C_j^(nu''_rj)
    wdot_k = sum_r (nu''_rk - nu'_rk) q_r                                     [kmol/(m3 s)]
with k_f = A T^b exp(-Ea / R T), for PLOG ln k_f interpolated linearly in ln P between the given
pressures and held at the nearest outside them (Cantera's PlogRate); K_c = exp(-dG0 / R T)
(P0 / R T)^(sum nu) from the NASA7 data (thermo.py). Concentrations C [kmol/m3], T [K], P [Pa].

F(C, o), the factor of one species: C itself for o = 1; C^o for C > 0 and 0 for C <= 0 otherwise
(Cantera's rule for orders other than mass action). Orders below one give a rate, or a derivative,
without bound as C -> 0 (the Westbrook-Dryer CH4^-0.3; any C^0.5 has an infinite slope at 0), and
a stiff integrator fails as the species runs out. With `eps` > 0 such orders are regularised:
    F(C, o) = C (C + eps)^(o - 1)        for o < 1,
equal to C^o to a relative (1 + eps / C)^(o - 1) - 1 for C >> eps, first order below eps (the
species decays exponentially instead of vanishing in finite time), F(0) = 0 with a finite slope
eps^(o - 1), continued as C eps^(o - 1) below zero (a round-off deficit is restored, not fed). eps = 0 is Cantera's law exactly (the tests hold it to Cantera to 1e-10).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .thermo import GAS_CONSTANT, nasa_table, species_thermo

ARRHENIUS, PLOG = 0, 1
LOG_P0 = math.log(101325.0)


class UnsupportedMechanism(ValueError):
    """A mechanism the compiled path cannot evaluate (third bodies, falloff, ...): use Cantera."""


def _arrhenius(rate):
    """ln A, b, Ea/R [K] of a Cantera Arrhenius rate (A > 0: the compiled path works in ln k)."""
    if rate.pre_exponential_factor <= 0.0:
        raise UnsupportedMechanism(f"a rate with A = {rate.pre_exponential_factor}: the compiled path needs A > 0")
    return math.log(rate.pre_exponential_factor), rate.temperature_exponent, rate.activation_energy / GAS_CONSTANT


def _sparse(table):
    """(count (R,), columns (R, m), values (R, m)) of the nonzero entries of each row."""
    nz = [np.flatnonzero(row) for row in table]
    m = max([len(c) for c in nz], default=0) or 1
    count = np.array([len(c) for c in nz], np.int64)
    cols, vals = np.zeros((len(nz), m), np.int64), np.zeros((len(nz), m))
    for i, c in enumerate(nz):
        cols[i, :len(c)], vals[i, :len(c)] = c, table[i, c]
    return count, cols, vals


class CompiledMechanism:
    """The arrays of a Cantera Solution's reactions for the compiled kernels (`arrays`)."""

    def __init__(self, gas):
        K, R = gas.n_species, gas.n_reactions
        self.gas, self.species = gas, list(gas.species_names)
        self.W = np.asarray(gas.molecular_weights, float)
        self.nasa = nasa_table(gas)
        if any(abs(sp.thermo.reference_pressure - 101325.0) > 1e-6 for sp in gas.species()):
            raise UnsupportedMechanism("species thermo with a reference pressure other than 1 atm")
        kind = np.zeros(R, np.int64)
        arr = np.zeros((R, 3))                          # ln A, b, Ea/R
        points = max([len(r.rate.rates) for r in gas.reactions() if type(r.rate).__name__ == "PlogRate"],
                     default=1)
        plog = np.zeros((R, points, 4))                 # ln P, ln A, b, Ea/R
        npl = np.zeros(R, np.int64)
        order, rorder, nu = np.zeros((R, K)), np.zeros((R, K)), np.zeros((R, K))
        rev = np.zeros(R, np.int64)
        index = {s: k for k, s in enumerate(self.species)}
        for i, r in enumerate(gas.reactions()):
            name = type(r.rate).__name__
            if r.third_body is not None or name not in ("ArrheniusRate", "PlogRate"):
                raise UnsupportedMechanism(f"reaction {i} ({r.equation}): {name}"
                                           f"{' with a third body' if r.third_body is not None else ''}; "
                                           "the compiled path takes Arrhenius and PLOG reactions only")
            if name == "ArrheniusRate":
                arr[i] = _arrhenius(r.rate)
            else:
                kind[i] = PLOG
                pts = r.rate.rates
                if len({p for p, _ in pts}) != len(pts):
                    raise UnsupportedMechanism(f"reaction {i} ({r.equation}): PLOG with several rates at "
                                               "one pressure")
                npl[i] = len(pts)
                for j, (p, k) in enumerate(pts):
                    plog[i, j] = (math.log(p), *_arrhenius(k))
            for s, v in r.reactants.items():
                nu[i, index[s]] -= v
                order[i, index[s]] = r.orders.get(s, v)
            for s, v in r.products.items():
                nu[i, index[s]] += v
            for s, o in r.orders.items():
                order[i, index[s]] = o
            if r.reversible:
                rev[i] = 1
                for s, v in r.products.items():
                    rorder[i, index[s]] = v
        self.order, self.nu = order, nu
        self.arrays = (self.W, self.nasa, kind, arr, plog, npl, *_sparse(order), *_sparse(rorder), rev,
                       *_sparse(nu))

    def concentrations(self, T, P, Y):
        """C [kmol/m3] of mass fractions Y (n, K) at T [K], P [Pa] (ideal gas)."""
        T, P, Y = np.atleast_1d(T), np.atleast_1d(P), np.atleast_2d(Y)
        rho = P / (GAS_CONSTANT * T * (Y / self.W).sum(axis=1))
        return rho[:, None] * Y / self.W

    def production_rates(self, T, P, C, eps=0.0, parallel=True):
        """wdot (n, K) [kmol/(m3 s)] of the cells' T (n,), P (n,), C (n, K)."""
        T, P, C = _cells(T, P, C)
        wdot = np.empty_like(C)
        (rates_parallel if parallel else rates_serial)(T, P, C, self.arrays, eps, wdot)
        return wdot

    def jacobian(self, T, P, C, eps=0.0, parallel=True):
        """(wdot (n, K), dwdot/dC (n, K, K) [1/s] at constant T, dwdot/dT (n, K) at constant C)."""
        T, P, C = _cells(T, P, C)
        n, K = C.shape
        wdot, dC, dT = np.empty((n, K)), np.empty((n, K, K)), np.empty((n, K))
        (jacobian_parallel if parallel else jacobian_serial)(T, P, C, self.arrays, eps, wdot, dC, dT)
        return wdot, dC, dT


def _cells(T, P, C):
    C = np.ascontiguousarray(np.atleast_2d(C), float)
    n = C.shape[0]
    return (np.ascontiguousarray(np.broadcast_to(np.asarray(T, float), (n,))),
            np.ascontiguousarray(np.broadcast_to(np.asarray(P, float), (n,))), C)


@njit(cache=True, inline="always")
def _factor(c, o, eps):
    """F(C, o) and dF/dC (module docstring)."""
    if o == 1.0:
        return c, 1.0
    if eps > 0.0 and o < 1.0:
        if c <= 0.0:                          # continued linearly: F and dF/dC continuous at 0
            g = math.exp((o - 1.0) * math.log(eps))
            return c * g, g
        g = math.exp((o - 1.0) * math.log(c + eps))
        return c * g, g * (1.0 + (o - 1.0) * c / (c + eps))
    if c <= 0.0:
        return 0.0, 0.0
    if o == 0.5:
        f = math.sqrt(c)
    elif o == 2.0:
        f = c * c
    else:
        f = math.exp(o * math.log(c))
    return f, o * f / c


@njit(cache=True, inline="always")
def _rate_constant(r, lnT, T, lnP, kind, arr, plog, npl):
    """k_f and d ln k_f / dT of reaction r."""
    if kind[r] == ARRHENIUS:
        return math.exp(arr[r, 0] + arr[r, 1] * lnT - arr[r, 2] / T), arr[r, 1] / T + arr[r, 2] / (T * T)
    m = npl[r]
    j = 0
    while j < m - 1 and lnP > plog[r, j + 1, 0]:
        j += 1
    lk0 = plog[r, j, 1] + plog[r, j, 2] * lnT - plog[r, j, 3] / T
    d0 = plog[r, j, 2] / T + plog[r, j, 3] / (T * T)
    if j == m - 1 or lnP <= plog[r, j, 0]:
        return math.exp(lk0), d0
    w = (lnP - plog[r, j, 0]) / (plog[r, j + 1, 0] - plog[r, j, 0])
    lk1 = plog[r, j + 1, 1] + plog[r, j + 1, 2] * lnT - plog[r, j + 1, 3] / T
    d1 = plog[r, j + 1, 2] / T + plog[r, j + 1, 3] / (T * T)
    return math.exp(lk0 + w * (lk1 - lk0)), d0 + w * (d1 - d0)


@njit(cache=True, inline="always")
def cell_rates(T, P, c, arrays, eps, wdot, dC, dT, jac, cp, h, s, dcp, f, df):
    """One cell: wdot [kmol/(m3 s)] into `wdot`; with `jac`, dwdot/dC into dC (K, K) and dwdot/dT
    into dT (K,). cp, h, s, dcp, f, df: work arrays of K or more."""
    (W, nasa, kind, arr, plog, npl, fo_n, fo_i, fo_v, ro_n, ro_i, ro_v, rev, nu_n, nu_i, nu_v) = arrays
    K = c.shape[0]
    lnP = math.log(P)
    lnT = math.log(T)
    have_thermo = False
    for k in range(K):
        wdot[k] = 0.0
        if jac:
            dT[k] = 0.0
            for j in range(K):
                dC[k, j] = 0.0
    for r in range(kind.shape[0]):
        kf, dlnkf = _rate_constant(r, lnT, T, lnP, kind, arr, plog, npl)
        forward = kf
        for a in range(fo_n[r]):
            f[a], df[a] = _factor(c[fo_i[r, a]], fo_v[r, a], eps)
            forward *= f[a]
        q = forward
        reverse = 0.0
        kr = 0.0
        dlnkr = 0.0
        if rev[r]:
            if not have_thermo:
                species_thermo(nasa, T, cp, h, s, dcp)
                have_thermo = True
            dg = 0.0
            dh = 0.0
            dn = 0.0
            for a in range(nu_n[r]):
                j, v = nu_i[r, a], nu_v[r, a]
                dg += v * (h[j] - s[j])
                dh += v * h[j]
                dn += v
            # K_c = exp(-dG0/RT) (P0/RT)^dn; k_r = k_f / K_c
            kr = kf * math.exp(dg - dn * (LOG_P0 - math.log(GAS_CONSTANT * T)))
            dlnkr = dlnkf - (dh - dn) / T
            reverse = kr
            for a in range(ro_n[r]):
                reverse *= c[ro_i[r, a]] ** ro_v[r, a]
            q -= reverse
        for a in range(nu_n[r]):
            wdot[nu_i[r, a]] += nu_v[r, a] * q
        if not jac:
            continue
        dqdT = forward * dlnkf - reverse * dlnkr
        for a in range(nu_n[r]):
            dT[nu_i[r, a]] += nu_v[r, a] * dqdT
        for a in range(fo_n[r]):
            if df[a] == 0.0:
                continue
            dq = kf * df[a]
            for b in range(fo_n[r]):
                if b != a:
                    dq *= f[b]
            j = fo_i[r, a]
            for e in range(nu_n[r]):
                dC[nu_i[r, e], j] += nu_v[r, e] * dq
        for a in range(ro_n[r]):
            j = ro_i[r, a]
            dq = kr * ro_v[r, a] * c[j] ** (ro_v[r, a] - 1.0)
            for b in range(ro_n[r]):
                if b != a:
                    dq *= c[ro_i[r, b]] ** ro_v[r, b]
            for e in range(nu_n[r]):
                dC[nu_i[r, e], j] -= nu_v[r, e] * dq


@njit(cache=True, parallel=True)
def rates_parallel(T, P, C, arrays, eps, wdot):
    n, K = C.shape
    for i in prange(n):
        w = np.empty((6, K))
        cell_rates(T[i], P[i], C[i], arrays, eps, wdot[i], w[:1], w[0], False, w[1], w[2], w[3], w[4], w[5], w[0])
        

@njit(cache=True)
def rates_serial(T, P, C, arrays, eps, wdot):
    n, K = C.shape
    w = np.empty((6, K))
    for i in range(n):
        cell_rates(T[i], P[i], C[i], arrays, eps, wdot[i], w[:1], w[0], False, w[1], w[2], w[3], w[4], w[5], w[0])


@njit(cache=True, parallel=True)
def jacobian_parallel(T, P, C, arrays, eps, wdot, dC, dT):
    n, K = C.shape
    for i in prange(n):
        w = np.empty((6, K))
        cell_rates(T[i], P[i], C[i], arrays, eps, wdot[i], dC[i], dT[i], True, w[0], w[1], w[2], w[3], w[4], w[5])


@njit(cache=True)
def jacobian_serial(T, P, C, arrays, eps, wdot, dC, dT):
    n, K = C.shape
    w = np.empty((6, K))
    for i in range(n):
        cell_rates(T[i], P[i], C[i], arrays, eps, wdot[i], dC[i], dT[i], True, w[0], w[1], w[2], w[3], w[4], w[5])

"""A stiff constant-pressure reactor per cell, for operator splitting: the gas of each cell reacts
for dt at its pressure, adiabatically, with error control (compiled, cells in parallel).

State per cell y = (Y_1..Y_K, T) at constant P [Pa]; with rho = P Wbar / R T and C_k = rho Y_k / W_k,
    dY_k/dt = W_k wdot_k / rho,        dT/dt = -sum_k h_k W_k wdot_k / (rho cp)        (1)
(h_k mass-specific enthalpy, cp the mixture's, wdot from rates.py): the equations of Cantera's
IdealGasConstPressureReactor without walls. The Jacobian of (1) is analytic, from dwdot/dC,
dwdot/dT and the NASA7 cp and dcp/dT: with X the mole fractions and Wbar the mean molar mass,
    d(dY_k/dt)/dY_j = (W_k / W_j) (J_kj - sum_l J_kl X_l + wdot_k Wbar / rho)
    d(dY_k/dt)/dT   = (W_k / rho) (dwdot_k/dT - sum_l J_kl C_l / T + wdot_k / T)
and the energy row by the chain rule (see `_system`).

Integrator: Rosenbrock methods in the form of Sandu et al. (1997), Atmos. Environ. 31:3459, with
their coefficients: RODAS4 (default; Hairer & Wanner 1996's RODAS: 6 stages, order 4, stiffly
accurate, L-stable), RODAS3 (4 stages, order 3) and ROS2 (2 stages, order 2, L-stable), each with
an embedded error estimate (the system is autonomous: no stage times). A step is accepted when the
weighted RMS error over the reacting components, scale atol + rtol |y| (atol_T for T), is at most 1
and no mass fraction falls below -atol; otherwise it is repeated shorter (nothing is clipped). The
first step is Hairer & Wanner's 0.01 |y| / |f| in that norm, later ones by Gustafsson's predictive
control. Species in no reaction have zero rows in f and J: they stay out of the linear algebra.
Rosenbrock stages are linear in f and J, so sum_k Y_k and each element's mass stay as they were to
round-off (the rows of J that sum them vanish exactly); at the end of dt T is set by Newton so that
the mixture's enthalpy is the initial one (a correction within the tolerance), so energy is kept to
round-off too.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .rates import cell_rates
from .thermo import GAS_CONSTANT, cell_enthalpy, cell_temperature, species_thermo


def _tableau(stages, gamma, A, C, M, E, new_f, order):
    """A method as one array: stages, gamma, order, A (15, lower triangle by rows), C (15), M (6),
    E (6), new_f (6) (up to 6 stages)."""
    t = np.zeros(51)
    t[0], t[1], t[2] = stages, gamma, order
    t[3:3 + len(A)], t[18:18 + len(C)] = A, C
    t[33:33 + stages], t[39:39 + stages], t[45:45 + stages] = M, E, new_f
    return t


RODAS3 = _tableau(4, 0.5, (0.0, 2.0, 0.0, 2.0, 0.0, 1.0), (4.0, 1.0, -1.0, 1.0, -1.0, -8.0 / 3.0),
                  (2.0, 0.0, 1.0, 1.0), (0.0, 0.0, 0.0, 1.0), (1, 0, 1, 1), 3.0)
_R4A = (1.544, 0.9466785280815826, 0.2557011698983284, 3.314825187068521, 2.896124015972201,
        0.9986419139977817, 1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950)
RODAS4 = _tableau(6, 0.25, _R4A + _R4A[6:10] + (1.0,),
                  (-5.6688, -2.430093356833875, -0.2063599157091915, -0.1073529058151375, -9.594562251023355,
                   -20.47028614809616, 7.496443313967647, -10.24680431464352, -33.99990352819905,
                   11.70890893206160, 8.083246795921522, -7.981132988064893, -31.52159432874371,
                   16.31930543123136, -6.058818238834054),
                  _R4A[6:10] + (1.0, 1.0), (0.0, 0.0, 0.0, 0.0, 0.0, 1.0), (1, 1, 1, 1, 1, 1), 4.0)
_G2 = 1.0 + 1.0 / math.sqrt(2.0)
ROS2 = _tableau(2, _G2, (1.0 / _G2,), (-2.0 / _G2,), (1.5 / _G2, 0.5 / _G2), (0.5 / _G2, 0.5 / _G2), (1, 1), 2.0)
METHODS = {"rodas3": RODAS3, "rodas4": RODAS4, "ros2": ROS2}

OK, TOO_MANY_STEPS, STEP_TOO_SMALL, NOT_FINITE = 0, 1, 2, 3
FAILURES = {TOO_MANY_STEPS: "too many steps", STEP_TOO_SMALL: "the step fell below 1e-14 of dt",
            NOT_FINITE: "a non-finite state"}


@njit(cache=True, error_model="numpy", inline="always")
def _system(y, P, mech, active, eps, f, J, jac, w, C, wdot, dC, dT):
    """f = dy/dt of (1) and, with `jac`, J = df/dy in the rows and columns of the `active`
    components (the others' rows vanish, their columns are not used); w: work (6, K), rows 0-3 the
    species thermo (cp/R, h/RT, s/R, d(cp/R)/dT)."""
    W, nasa = mech[0], mech[1]
    K = W.shape[0]
    T = y[K]
    species_thermo(nasa, T, w)
    inv_wbar = 0.0
    for k in range(K):
        C[k] = y[k] / W[k]                    # moles per kg, then concentrations
        inv_wbar += C[k]
    rho = P / (GAS_CONSTANT * T * inv_wbar)
    inv_rho = 1.0 / rho
    cp = 0.0
    for k in range(K):
        cp += w[0, k] * C[k]
        C[k] *= rho
    cp *= GAS_CONSTANT
    cell_rates(T, P, C, mech, eps, wdot, dC, dT, jac, True, w)
    q = 0.0                                   # sum_k e_k f_k, e_k = h_k / W_k [J/kg]
    for k in range(K):
        f[k] = W[k] * wdot[k] * inv_rho
        q += w[1, k] * wdot[k]
    q *= GAS_CONSTANT * T * inv_rho
    f[K] = -q / cp
    if not jac:
        return
    wbar = 1.0 / inv_wbar
    dcp_dT = 0.0
    X, iW, e = w[2], w[4], w[5]               # s/R (row 2) is not needed past the rates
    for k in range(K):
        iW[k] = 1.0 / W[k]
        X[k] = y[k] * wbar * iW[k]
        e[k] = GAS_CONSTANT * T * w[1, k] * iW[k]          # h_k / W_k [J/kg]
        dcp_dT += GAS_CONSTANT * w[3, k] * y[k] * iW[k]
    m = active.shape[0] - 1                   # active species; T is active[m] = K
    for a in range(m):
        k = active[a]
        jx = 0.0                              # sum_l J_kl X_l
        jc = 0.0                              # sum_l J_kl C_l
        for l in range(K):
            jx += dC[k, l] * X[l]
            jc += dC[k, l] * C[l]
        base = wdot[k] * wbar * inv_rho - jx
        for b in range(m):
            j = active[b]
            J[k, j] = W[k] * iW[j] * (dC[k, j] + base)
        J[k, K] = W[k] * inv_rho * (dT[k] - jc / T + wdot[k] / T)
    inv_cp = 1.0 / cp
    for b in range(m + 1):
        j = active[b]
        s = 0.0
        for a in range(m):
            s += e[active[a]] * J[active[a], j]
        if j < K:
            J[K, j] = (-s + q * GAS_CONSTANT * w[0, j] * iW[j] * inv_cp) * inv_cp
        else:
            for k in range(K):
                s += GAS_CONSTANT * w[0, k] * iW[k] * f[k]
            J[K, K] = (-s + q * dcp_dT * inv_cp) * inv_cp


@njit(cache=True, error_model="numpy", inline="always")
def _lu(a, piv, dinv):
    """In-place LU with partial pivoting of the square matrix a, the reciprocal pivots into dinv;
    False if singular."""
    n = a.shape[0]
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big, p = abs(a[i, k]), i
        if big == 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
        inv = 1.0 / a[k, k]
        dinv[k] = inv
        for i in range(k + 1, n):
            a[i, k] *= inv
            m = a[i, k]
            if m != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= m * a[k, j]
    return True


@njit(cache=True, error_model="numpy", inline="always")
def _solve(a, piv, dinv, b):
    n = a.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(n):
        for j in range(i):
            b[i] -= a[i, j] * b[j]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            b[i] -= a[i, j] * b[j]
        b[i] *= dinv[i]


@njit(cache=True, error_model="numpy")
def integrate_cell(y, P, dt, h, arrays, active, eps, rtol, atol, atol_T, method, max_steps):
    """Advance y (K + 1: Y, T) by dt [s] at pressure P; h: first step to try [s] (0: estimated from
    the initial rates); active: the components that react (species in some reaction, and T last):
    an inert species has a zero row in f and J, so its stage increments vanish and the linear
    algebra leaves it out. Returns (status, the step the error control asks for next, steps taken,
    steps rejected)."""
    stages, gamma, order = int(method[0]), method[1], method[2]
    A, Cc, M, E, new_f = method[3:18], method[18:33], method[33:39], method[39:45], method[45:51]
    n = y.shape[0]
    K = n - 1
    m = active.shape[0]
    f0, fs = np.empty(n), np.empty(n)
    Jm, G = np.empty((n, n)), np.empty((m, m))
    piv = np.empty(m, np.int64)
    dinv = np.empty(m)
    ks = np.empty((stages, m))
    ynew, ys = np.empty(n), np.empty(n)
    w = np.empty((6, K))
    C, wdot, dTk = np.empty(K), np.empty(K), np.empty(K)
    dC = np.empty((K, K))
    h0 = cell_enthalpy(arrays[1], arrays[0], y[K], y[:K], w)[0]
    t = 0.0
    steps = rejected = 0
    h_free = h                                # the step the error control asks for
    h_acc = err_acc = 0.0                     # the last accepted step and its error
    while t < dt:
        if steps + rejected >= max_steps:
            return TOO_MANY_STEPS, h_free, steps, rejected
        _system(y, P, arrays, active, eps, f0, Jm, True, w, C, wdot, dC, dTk)
        if h_free <= 0.0:                     # no step known: Hairer & Wanner's 0.01 |y| / |f|
            d0 = d1 = 0.0
            for a in range(m):
                i = active[a]
                sc = (atol_T if i == K else atol) + rtol * abs(y[i])
                d0 += (y[i] / sc) ** 2
                d1 += (f0[i] / sc) ** 2
            h_free = dt if d1 <= 1e-10 * d0 / (dt * dt) else min(dt, 0.01 * math.sqrt(d0 / d1))
        last = h_free >= dt - t               # this step ends the interval: land on dt exactly
        h = dt - t if last else h_free
        truncated = h < h_free
        while True:
            if h < 1e-14 * dt:
                return STEP_TOO_SMALL, h, steps, rejected
            for a in range(m):
                for b in range(m):
                    G[a, b] = -Jm[active[a], active[b]]
                G[a, a] += 1.0 / (h * gamma)
            if not _lu(G, piv, dinv):
                h *= 0.25
                rejected += 1
                continue
            o = 0
            stage_failed = False              # a stage state with T <= 0 or not finite
            for s in range(stages):
                if s == 0:
                    for i in range(n):
                        fs[i] = f0[i]
                elif new_f[s] != 0.0:
                    for i in range(n):
                        ys[i] = y[i]
                    for j in range(s):
                        for a in range(m):
                            ys[active[a]] += A[o + j] * ks[j, a]
                    if ys[K] <= 0.0 or not math.isfinite(ys[K]):
                        stage_failed = True
                        break
                    _system(ys, P, arrays, active, eps, fs, Jm, False, w, C, wdot, dC, dTk)
                for a in range(m):
                    ks[s, a] = fs[active[a]]
                for j in range(s):
                    c = Cc[o + j] / h
                    for a in range(m):
                        ks[s, a] += c * ks[j, a]
                o += s
                _solve(G, piv, dinv, ks[s])
            err = 0.0
            bad = stage_failed                # then the stages after it are stale: reject the step
            for i in range(n):
                ynew[i] = y[i]
            for a in range(m):
                i = active[a]
                e = 0.0
                for s in range(stages):
                    ynew[i] += M[s] * ks[s, a]
                    e += E[s] * ks[s, a]
                if not math.isfinite(ynew[i]):
                    bad = True
                big = max(abs(y[i]), abs(ynew[i]))
                sc = (atol_T if i == K else atol) + rtol * big
                err += (e / sc) ** 2
                if i < K and ynew[i] < -atol:
                    bad = True
            err = math.sqrt(err / m)
            if bad or not math.isfinite(err):
                err = 1e10
            if err <= 1.0:
                t = dt if last else t + h
                for i in range(n):
                    y[i] = ynew[i]
                steps += 1
                e = max(err, 1e-10)
                fac = max(0.2, min(5.0, 0.9 * e ** (-1.0 / order)))
                if h_acc > 0.0:                   # Gustafsson's predictive control (Hairer & Wanner IV.8)
                    fac = min(fac, max(0.2, min(5.0, 0.9 * (h / h_acc) * (err_acc / (e * e)) ** (1.0 / order))))
                h_acc, err_acc = h, e
                grown = h * fac
                h_free = max(grown, h_free) if truncated else grown
                break
            rejected += 1
            h *= max(0.1, 0.9 * err ** (-1.0 / order))
            truncated = last = False
    # T so that the enthalpy is h0 again: the adiabatic reactor keeps it to round-off, not only
    # to the integration tolerance (NaN if Newton cannot settle it)
    y[K] = cell_temperature(arrays[1], arrays[0], h0, y[:K], y[K], w)
    for i in range(n):
        if not math.isfinite(y[i]):
            return NOT_FINITE, h_free, steps, rejected
    return OK, h_free, steps, rejected


@njit(cache=True, error_model="numpy", parallel=True)
def integrate_cells(Yt, P, dt, h, arrays, active, eps, rtol, atol, atol_T, method, max_steps, status, steps):
    """Every cell (rows of Yt: Y, T) by dt; h (n,): first steps in, the next ones asked for out."""
    for i in prange(Yt.shape[0]):
        st, hl, ns, nr = integrate_cell(Yt[i], P[i], dt, h[i], arrays, active, eps, rtol, atol, atol_T, method,
                                        max_steps)
        status[i], h[i], steps[i, 0], steps[i, 1] = st, hl, ns, nr


RETRY_SPLITS = (4, 16)          # a failed cell is tried again over dt in this many equal sub-steps


class StiffReactor:
    """Constant-pressure adiabatic reactors, one per cell, of a CompiledMechanism.

    rtol, atol: tolerances on the mass fractions (atol_T [K] on T); eps [kmol/m3]: regularisation
    of orders below one (rates.py); method: 'rodas4' | 'rodas3' | 'ros2'; max_steps: the steps
    (accepted and rejected) one cell may take over one interval. A cell that fails over dt (too
    many steps, a step that collapses, a non-finite state) is integrated again from its start over
    RETRY_SPLITS sub-steps of dt (each its own interval with its own max_steps, the first from a
    fresh step estimate) before the call stops naming it: a transient march does not stop where a
    shorter interval passes (Westbrook-Dryer's CH4^-0.3 near the methane's depletion, where the
    error control can stall on one long interval)."""

    def __init__(self, mechanism, *, rtol=1e-6, atol=1e-12, atol_T=1e-6, eps=1e-12, method="rodas4",
                 max_steps=100_000):
        if method not in METHODS:
            raise ValueError(f"reactor method {method!r}: allowed {', '.join(METHODS)}")
        self.mechanism, self.method = mechanism, METHODS[method]
        K = len(mechanism.species)
        self.active = np.append(np.flatnonzero(np.any(mechanism.nu != 0.0, axis=0)), K).astype(np.int64)
        self.rtol, self.atol, self.atol_T, self.eps, self.max_steps = rtol, atol, atol_T, eps, max_steps
        self.steps, self.retried, self.retried_total = None, 0, 0      # cells retried: this call, all calls

    def advance(self, T, P, Y, dt, h=None):
        """(T (n,), Y (n, K)) after dt [s] of reaction at P [Pa] (scalar or (n,)); h: first steps
        (n,) to try, e.g. the last call's `self.h` (default: estimated per cell from its initial
        rates). RuntimeError naming the cells that failed."""
        Y = np.atleast_2d(np.asarray(Y, float))
        n, K = Y.shape
        T = np.broadcast_to(np.asarray(T, float), (n,))
        _check_state(T, Y, K, self.mechanism.species, self.atol)
        Yt = np.empty((n, K + 1))
        Yt[:, :K], Yt[:, K] = Y, T
        P = np.ascontiguousarray(np.broadcast_to(np.asarray(P, float), (n,)))
        self.h = np.zeros(n) if h is None else np.array(h, float)
        status, self.steps = np.zeros(n, np.int64), np.zeros((n, 2), np.int64)
        start = Yt.copy()
        integrate_cells(Yt, P, float(dt), self.h, self.mechanism.arrays, self.active, self.eps, self.rtol, self.atol,
                        self.atol_T, self.method, self.max_steps, status, self.steps)
        failed = np.flatnonzero(status)
        self.retried = len(failed)                          # cells that needed sub-steps in this call
        self.retried_total += self.retried
        for splits in RETRY_SPLITS if len(failed) else ():
            failed = self._retry(start, P, float(dt), failed, splits, Yt, status)
            if not len(failed):
                break
        if len(failed):
            i = failed[0]
            raise RuntimeError(f"stiff reactor: {len(failed)} cell(s) failed, first cell {i} (T = {T[i]:.6g} K): "
                               f"{FAILURES[int(status[i])]}, over dt = {dt:.3g} s and over {RETRY_SPLITS[-1]} "
                               "sub-steps of it; loosen rtol/atol or shorten dt")
        return Yt[:, K].copy(), Yt[:, :K].copy()

    def _retry(self, start, P, dt, cells, splits, Yt, status):
        """Integrate `cells` again from their `start` over `splits` sub-steps of dt; write those that
        pass into Yt (status 0, their steps added); returns the cells that failed again."""
        y = start[cells].copy()
        Pc = np.ascontiguousarray(P[cells])
        st, steps, h = np.zeros(len(cells), np.int64), np.zeros((len(cells), 2), np.int64), np.zeros(len(cells))
        alive = np.ones(len(cells), bool)
        for _ in range(splits):
            idx = np.flatnonzero(alive)
            yk, hk, sk, nk = y[idx].copy(), h[idx].copy(), np.zeros(len(idx), np.int64), np.zeros((len(idx), 2), np.int64)
            integrate_cells(yk, Pc[idx], dt / splits, hk, self.mechanism.arrays, self.active, self.eps, self.rtol,
                            self.atol, self.atol_T, self.method, self.max_steps, sk, nk)
            y[idx], h[idx], steps[idx] = yk, hk, steps[idx] + nk
            st[idx] = sk
            alive[idx[sk != 0]] = False
            if not alive.any():
                break
        done = cells[alive]
        Yt[done], status[done], self.h[done] = y[alive], 0, h[alive]
        self.steps[cells] += steps
        status[cells[~alive]] = st[~alive]
        return cells[~alive]


def _check_state(T, Y, K, species, atol):
    """ValueError naming the first cell whose state no reactor can start from."""
    if len(species) != K:
        raise ValueError(f"stiff reactor: Y has {K} species, the mechanism {len(species)}")
    bad = np.flatnonzero(~np.isfinite(T) | (T <= 0.0))
    if len(bad):
        raise ValueError(f"stiff reactor: cell {bad[0]} has T = {T[bad[0]]} K (allowed: finite, > 0)")
    bad = np.flatnonzero(~np.isfinite(Y).all(axis=1) | (Y.min(axis=1) < -atol) | (np.abs(Y.sum(axis=1) - 1.0) > 1e-8))
    if len(bad):
        i = bad[0]
        raise ValueError(f"stiff reactor: cell {i} has mass fractions {dict(zip(species, Y[i].round(12)))} "
                         f"(allowed: finite, >= -atol = {-atol:g}, summing to 1 within 1e-8)")

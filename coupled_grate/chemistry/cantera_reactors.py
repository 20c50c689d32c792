"""The same split step by Cantera: one IdealGasConstPressureReactor (CVODE), reused cell after
cell. The path for any mechanism Cantera reads (GRI-Mech 3.0 and other detailed ones), and the
reference the compiled reactor is held to."""
from __future__ import annotations

import numpy as np


class CanteraReactors:
    """Adiabatic constant-pressure reactors of a Cantera Solution `gas`, integrated by CVODE at
    rtol, atol."""

    def __init__(self, gas, *, rtol=1e-9, atol=1e-15):
        import cantera as ct
        self.ct, self.gas, self.rtol, self.atol = ct, gas, rtol, atol

    def advance(self, T, P, Y, dt):
        """(T (n,), Y (n, K)) after dt [s] of reaction at P [Pa] (scalar or (n,))."""
        ct, gas = self.ct, self.gas
        Y = np.atleast_2d(np.asarray(Y, float))
        n = Y.shape[0]
        T = np.broadcast_to(np.asarray(T, float), (n,))
        P = np.broadcast_to(np.asarray(P, float), (n,))
        T_out, Y_out = np.empty(n), np.empty_like(Y)
        gas.TPY = T[0], P[0], Y[0]
        reactor = ct.IdealGasConstPressureReactor(gas, clone=False)
        net = ct.ReactorNet([reactor])
        net.rtol, net.atol = self.rtol, self.atol
        for i in range(n):
            gas.TPY = T[i], P[i], Y[i]
            reactor.syncState()
            net.initial_time = 0.0
            net.reinitialize()
            net.advance(dt)
            T_out[i], Y_out[i] = reactor.T, reactor.phase.Y
        return T_out, Y_out

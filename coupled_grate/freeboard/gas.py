"""Species and energy of the freeboard gas on a FiPy mesh: carried by a steady mass-flux field,
diffusing (one diffusivity for all species and for enthalpy: unit Lewis number), reacting by the
chemistry split step, marched in pseudo-time to a steady state.

    d(rho Y_k)/dt + div(m Y_k) = div(rho D grad Y_k) + W_k wdot_k
    d(rho h)/dt   + div(m h)   = div(rho D grad h) - div q_rad
with m [kg/(m2 s)] divergence-free (flow.py carrying the inflow mass fluxes), so the steady state
satisfies continuity, and div q_rad from a radiation solver (gray, kappa given) taken explicitly at
the start of each step. Strang splitting: half a step of chemistry (chemistry/reactor.py, adiabatic
at constant pressure: h kept), a step of transport (implicit; FiPy's exponential scheme; inlet
faces held at the inflow's Y and h, outlet faces carrying m . n Y out of their cell), half a step
of chemistry; T from h and Y by Newton on the NASA7 enthalpy. The steady state is reached when no
Y, nor T relative to its largest value, changes by more than `tolerance` in a step.
"""
from __future__ import annotations

import numpy as np

from ..chemistry.thermo import GAS_CONSTANT, mixture_thermo
from .arrays import array


class ReactingGas:
    """mesh, flow (PotentialFlow built on the inflow mass fluxes, so its `velocity` is m), inlet
    face mask with the inflow's Y (K,) and T [K], outlet face mask, P [Pa], reactor (StiffReactor
    of `mechanism`), D [m2/s]; radiation: a solver with solve(kappa, T) -> (G, wall fluxes, div q)
    (radiation.P1 on the same mesh), kappa [1/m] its gray absorption coefficient (scalar or per
    cell); the initial state is the inflow everywhere."""

    def __init__(self, mesh, flow, inlet, outlet, Y_in, T_in, P, mechanism, reactor, D, radiation=None, kappa=0.0):
        self.mesh, self.P, self.mech, self.reactor, self.D = mesh, float(P), mechanism, reactor, D
        self.inlet, outlet = array(inlet).astype(bool), array(outlet).astype(bool)
        n = mesh.numberOfCells
        self.Y = np.tile(np.asarray(Y_in, float), (n, 1))
        self.T = np.full(n, float(T_in))
        self.h_in = self._enthalpy(np.array([T_in]), self.Y[:1])[0]
        self.h = np.full(n, self.h_in)
        self.Y_in = np.asarray(Y_in, float)
        self.radiation, self.kappa, self.wall_flux = radiation, kappa, {}
        self.mass_flux = flow.velocity                      # a face vector [kg/(m2 s)]
        outflow = np.zeros(mesh.numberOfFaces)
        outflow[outlet] = (flow.face_flux() / flow.area)[outlet]        # m . n [kg/(m2 s)]
        self._build(outflow)

    def _build(self, outflow):
        """The transport equations, once: one variable per species and one for h, each with its
        inlet value; density and diffusion coefficient are variables updated in place."""
        from fipy import (CellVariable, DiffusionTerm, ExponentialConvectionTerm, FaceVariable, ImplicitSourceTerm,
                          TransientTerm)
        mesh = self.mesh
        self.rho = CellVariable(mesh=mesh, value=self.density())
        self.div_q = CellVariable(mesh=mesh, value=0.0)            # radiative source of h [W/m3]
        out = FaceVariable(mesh=mesh, value=outflow * array(mesh.faceNormals), rank=1)
        sink = ImplicitSourceTerm(coeff=out.divergence)
        self.vars, self.eqs = [], []
        for k, inlet_value in enumerate((*self.Y_in, self.h_in)):
            var = CellVariable(mesh=mesh)
            var.constrain(inlet_value, where=self.inlet)
            self.vars.append(var)
            eq = (TransientTerm(coeff=self.rho) + ExponentialConvectionTerm(coeff=self.mass_flux) + sink
                  == DiffusionTerm(coeff=self.rho.harmonicFaceValue * self.D))
            if k == len(self.Y_in):
                eq = eq + self.div_q                 # (transient - diffusion) + div q = 0
            self.eqs.append(eq)

    def _enthalpy(self, T, Y):
        cp, h = np.empty(len(T)), np.empty(len(T))
        mixture_thermo(self.mech.nasa, self.mech.W, T, Y, cp, h)
        return h

    def _temperature(self):
        """T from h and Y (Newton; T of the last state as the start)."""
        for _ in range(20):
            cp, h = np.empty(len(self.T)), np.empty(len(self.T))
            mixture_thermo(self.mech.nasa, self.mech.W, self.T, self.Y, cp, h)
            dT = (self.h - h) / cp
            self.T += dT
            if np.abs(dT).max() < 1e-10 * self.T.max():
                return
        raise RuntimeError("freeboard gas: temperature from enthalpy did not converge")

    def density(self):
        return self.P / (GAS_CONSTANT * self.T * (self.Y / self.mech.W).sum(axis=1))

    def step(self, dt):
        """One Strang-split step of dt [s] (radiation evaluated at its start); returns the largest
        change of any Y or of T / max T."""
        before, T_before = self.Y.copy(), self.T.copy()
        self.T, self.Y = self.reactor.advance(self.T, self.P, self.Y, 0.5 * dt)
        if self.radiation is not None:
            _, self.wall_flux, div_q = self.radiation.solve(self.kappa, self.T)
            self.div_q.setValue(div_q)
        self.rho.setValue(self.density())
        for var, eq, values in zip(self.vars, self.eqs, (*self.Y.T, self.h)):
            var.setValue(values)
            eq.solve(var=var, dt=dt)
        K = self.Y.shape[1]
        self.Y = np.column_stack([np.asarray(v.value) for v in self.vars[:K]])
        self.h = np.asarray(self.vars[K].value).copy()
        self._temperature()
        self.T, self.Y = self.reactor.advance(self.T, self.P, self.Y, 0.5 * dt)
        return max(np.abs(self.Y - before).max(), np.abs(self.T - T_before).max() / self.T.max())

    def steady(self, dt, tolerance=1e-9, max_steps=10_000):
        """March to the steady state; returns the steps taken. RuntimeError if it is not reached."""
        for k in range(1, max_steps + 1):
            if self.step(dt) < tolerance:
                return k
        raise RuntimeError(f"freeboard gas: no steady state within {max_steps} steps of {dt} s")

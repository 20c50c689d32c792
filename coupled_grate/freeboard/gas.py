"""Species and energy of the freeboard gas on a FiPy mesh: carried by a steady mass-flux field,
diffusing (one coefficient for all species and for enthalpy: unit Lewis number), reacting by the
chemistry split step, heated or cooled by a given source (radiation, wall losses).

    d(rho Y_k)/dt + div(m Y_k) = div(Gamma grad Y_k) + W_k wdot_k
    d(rho h)/dt   + div(m h)   = div(Gamma grad h) + S_h
with m [kg/(m2 s)] the flow's face mass flux (divergence-free, so the steady state keeps
continuity), Gamma [kg/(m s)] and S_h [W/m3] from callables evaluated after each step's first
chemistry half step (the state the transport starts from).
The heat source comes linearised, S_h = S_0 - beta (h - h_0) (beta >= 0 [kg/(m3 s)], e.g. a gas's
emission 16 kappa sigma T^3 / cp), its sink part implicit: radiative cooling faster than the step
(kappa 1000 /m at 2000 K: 0.05 s) is then stable, and the steady state is S_h = S_0 exactly.

Boundaries, so that every flux through them is known exactly: an inflow face f of cell P brings
m_f A_f phi_in,f into P (the inflow's own Y and h, no diffusion across it: Danckwerts' condition),
an outlet face takes m_f A_f phi_P out (upwind, implicit), an outlet face the flow enters through
(backflow) brings m_f A_f phi_back in (the state the caller names: the gas leaving, or a given one),
every other face carries nothing. The matrix (transient, exponential-scheme convection on the
interior faces, the outlet sink, diffusion) is FiPy's discretisation assembled by finite_volume.py;
it is the same for every species (and for h unless the heat source has an
implicit part, which h's matrix adds, or h diffuses apart, Pr_t != Sc_t), so it is factorised once
per step and solved for all of them
together.

Strang splitting: half a step of chemistry (chemistry/reactor.py, adiabatic at constant pressure:
h kept), a backward-Euler step of transport, half a step of chemistry; T from h and Y by Newton on
the NASA7 enthalpy. Its steady state depends on dt (the splitting error does not vanish at a
steady state; on the lab scene the exit T converges at an order near 1.5): `docs/validation.md`
gives the size of that dependence.
"""
from __future__ import annotations

import numpy as np

from ..chemistry.thermo import GAS_CONSTANT, mixture_temperature, mixture_thermo
from .arrays import array, face_cells


def heat_capacity_and_enthalpy(mech, T, Y):
    """Mass-specific cp [J/(kg K)] and h [J/kg] of mixtures Y (n, K) at T (n,) [K] (NASA7,
    chemistry/thermo.py)."""
    T, Y = np.ascontiguousarray(T, float), np.ascontiguousarray(Y, float)
    cp, h = np.empty(len(T)), np.empty(len(T))
    mixture_thermo(mech.nasa, mech.W, T, Y, cp, h)
    return cp, h


def enthalpy(mech, T, Y):
    """Mass-specific h [J/kg] of mixtures Y (n, K) at T (n,) [K]."""
    return heat_capacity_and_enthalpy(mech, T, Y)[1]


def temperature(mech, h, Y, T_guess):
    """T [K] of mixtures Y (n, K) with enthalpies h (n,) [J/kg], Newton from T_guess; ValueError
    if some do not settle."""
    T = np.array(T_guess, float)
    if mixture_temperature(mech.nasa, mech.W, np.ascontiguousarray(h, float), np.ascontiguousarray(Y, float), T):
        raise ValueError(f"no temperature for the enthalpy of {int(np.sum(~np.isfinite(T)))} mixtures")
    return T


class ReactingGas:
    """mesh; flow (its `velocity` the face mass flux [kg/(m2 s)], `face_flux()` per face); inflow
    (n_faces,) mass flux into the gas [kg/(m2 s)] (0 elsewhere), with the inflow's Y_in (n_faces, K)
    or (K,) and T_in (n_faces,) or scalar [K]; outlet face mask; P [Pa]; mechanism
    (CompiledMechanism) and reactor (its StiffReactor); diffusion: D [m2/s] (Gamma = rho D) or a
    callable (T, Y, rho) -> Gamma per cell [kg/(m s)]; heat_source: None or a callable (T, Y) ->
    (S_0 [W/m3], beta [kg/(m3 s)]) per cell; a diffusion callable may return (Gamma of the species,
    Gamma of h) where they differ (Sc_t != Pr_t). backflow: what re-enters through the outlet
    (`set_inflow`). The initial state is the mass-flux-weighted mean inflow everywhere."""

    def __init__(self, mesh, flow, inflow, Y_in, T_in, outlet, P, mechanism, reactor, diffusion,
                 heat_source=None, backflow=None):
        self.mesh, self.P, self.mech, self.reactor = mesh, float(P), mechanism, reactor
        self.volume = array(mesh.cellVolumes)
        self.area = array(mesh._faceAreas)
        self.cell_of_face = face_cells(mesh)[0]
        self.diffusion = diffusion if callable(diffusion) else (lambda T, Y, rho, D=float(diffusion): rho * D)
        self.heat_source = heat_source
        n, K = mesh.numberOfCells, len(mechanism.W)
        self.S_h, self.beta = np.zeros(n), np.zeros(n)
        self._chemistry_steps = np.zeros(0)
        self._build()
        self.set_inflow(flow, inflow, Y_in, T_in, outlet, backflow)
        mean = (self.rate_in[:, None] * self.phi_in).sum(axis=0) / self.rate_in.sum()
        self.Y = np.tile(mean[:K], (n, 1))
        self.h = np.full(n, mean[K])
        self.T = np.full(n, float((self.rate_in * self.T_in).sum() / self.rate_in.sum()))
        self._set_temperature()
        self._set_backflow()

    def set_inflow(self, flow, inflow, Y_in, T_in, outlet, backflow=None):
        """Take a new flow with its inflows (the arguments as the constructor's); the gas's state
        stays (the next steps carry it to the new steady state). Outlet faces the flow enters
        through (backflow) bring in gas of the state `backflow`: 'outflow' (the mixed gas leaving
        through the rest of the outlet, as of the step's start), or (Y (K,), T [K]) a given state;
        None refuses a flow with backflow (ValueError naming its amount)."""
        nf, K = self.mesh.numberOfFaces, len(self.mech.W)
        inflow = np.asarray(inflow, float)
        outlet = array(outlet).astype(bool)
        if not np.any(inflow > 0.0):
            raise ValueError("freeboard gas: no inflow (every face's mass flux into the gas is 0)")
        self.faces_in = np.flatnonzero(inflow > 0.0)
        Y_in = np.broadcast_to(np.asarray(Y_in, float), (nf, K))[self.faces_in]
        self.T_in = np.broadcast_to(np.asarray(T_in, float), (nf,))[self.faces_in]
        self.cell_in = self.cell_of_face[self.faces_in]
        self.rate_in = inflow[self.faces_in] * self.area[self.faces_in]           # kg/s per m depth
        flux = flow.face_flux()                                                    # m . n A, n out of the cell
        openings = np.flatnonzero(outlet)
        self.faces_out, self.faces_back = openings[flux[openings] >= 0.0], openings[flux[openings] < 0.0]
        self.cell_out, self.cell_back = self.cell_of_face[self.faces_out], self.cell_of_face[self.faces_back]
        self.rate_out, self.rate_back = flux[self.faces_out], -flux[self.faces_back]
        if self.faces_back.size and backflow is None:
            raise ValueError(f"freeboard gas: the flow enters through the outlet ({self.rate_back.sum():.3g} kg/s per m "
                             f"of depth over {self.faces_back.size} of its {openings.size} faces): give the outlet "
                             "a backflow state")
        if not isinstance(backflow, (str, type(None))):
            Y_b = np.asarray(backflow[0], float)
            backflow = np.concatenate([Y_b, self._enthalpy(np.array([float(backflow[1])]), Y_b[None, :])])
        self.backflow = backflow
        self.phi_in = np.column_stack([Y_in, self._enthalpy(self.T_in, Y_in)])    # (faces, K + 1)
        self._fresh_source = np.zeros((self.mesh.numberOfCells, K + 1))           # per volume
        np.add.at(self._fresh_source, self.cell_in, self.rate_in[:, None] * self.phi_in)
        self._fresh_source /= self.volume[:, None]
        if hasattr(self, "Y"):                 # the constructor sets it once the state is there
            self._set_backflow()
        normals = array(self.mesh.faceNormals)
        self.mass_flux[:] = array(flow.velocity)
        leaving = np.zeros(nf, bool)
        leaving[self.faces_out] = True
        self.out_flux[:] = np.where(leaving, flux / self.area, 0.0) * normals

    def _set_backflow(self):
        """phi_back (K + 1,), the state re-entering through the outlet, and source_in, the inflows'
        source per volume, fresh and re-entering (the state of the gas leaving, for 'outflow')."""
        K = len(self.mech.W)
        self.source_in = self._fresh_source
        self.phi_back = np.zeros(K + 1)
        if not self.faces_back.size:
            return
        if isinstance(self.backflow, str):
            u = np.column_stack([self.Y[self.cell_out], self.h[self.cell_out]])
            self.phi_back = self.rate_out @ u / self.rate_out.sum()
        else:
            self.phi_back = self.backflow
        self.source_in = self._fresh_source.copy()
        np.add.at(self.source_in, self.cell_back, (self.rate_back / self.volume[self.cell_back])[:, None] * self.phi_back)

    def _build(self):
        """The transport operator's geometry (finite_volume.py) and the face fluxes it takes."""
        from .finite_volume import FiniteVolume
        self.fv = FiniteVolume(self.mesh)
        self.mass_flux = np.zeros((2, self.mesh.numberOfFaces))          # [kg/(m2 s)]
        self.out_flux = np.zeros((2, self.mesh.numberOfFaces))           # its outlet faces only

    def matrix(self, dt, rho, gamma):
        """The matrix (scipy CSR) of one backward-Euler transport step of a cell field phi:
        rho V / dt phi + sum_f G_f phi_f - sum_f Gamma_f A_f (phi_2 - phi_1) / d_f + (outflow) phi,
        the face value by the exponential scheme (which keeps the M-matrix signs: no negative mass
        fraction from transport) and Gamma_f the harmonic mean of the cells' Gamma [kg/(m s)] (FiPy's
        TransientTerm(rho) + ExponentialConvectionTerm(m) + ImplicitSourceTerm(outflow) ==
        DiffusionTerm(Gamma.harmonicFaceValue), assembled as FiPy assembles it:
        test_finite_volume.py). The inflows are sources of the right side, not boundary values."""
        from scipy.sparse import diags
        fv = self.fv
        L, _ = fv.equation(fv.harmonic_face_value(gamma), self.mass_flux, fv.divergence(self.out_flux),
                           scheme="exponential")
        return (diags(rho * self.volume / dt) - L).tocsr()

    def _enthalpy(self, T, Y):
        return enthalpy(self.mech, T, Y)

    def _set_temperature(self):
        """T from h and Y (Newton from the last T); RuntimeError naming the cells that fail."""
        if mixture_temperature(self.mech.nasa, self.mech.W, self.h, self.Y, self.T):
            bad = np.flatnonzero(~np.isfinite(self.T))
            raise RuntimeError(f"freeboard gas: no temperature for the enthalpy of {bad.size} cells "
                               f"(first cell {bad[0]}, h = {self.h[bad[0]]:.6g} J/kg)")

    def density(self):
        """[kg/m3] of every cell (ideal gas at P)."""
        return self.P / (GAS_CONSTANT * self.T * (self.Y / self.mech.W).sum(axis=1))

    def mass(self):
        """Gas in the domain [kg per m of depth]."""
        return float((self.density() * self.volume).sum())

    def residence_time(self):
        """Mean residence time [s]: the gas in the domain over its inflow."""
        return self.mass() / self.rate_in.sum()

    def _transport(self, dt):
        """One backward-Euler transport step of every species and h together (h on its own matrix
        where its diffusion coefficient or its heat source's implicit part differ)."""
        from scipy.sparse import diags
        from scipy.sparse.linalg import splu
        if isinstance(self.backflow, str):
            self._set_backflow()
        rho = self.density()
        gamma = self.diffusion(self.T, self.Y, rho)
        gamma_Y, gamma_h = gamma if isinstance(gamma, tuple) else (gamma, None)
        A = self.matrix(dt, rho, gamma_Y).tocsc()
        transient = rho * self.volume / dt
        b = transient[:, None] * np.column_stack([self.Y, self.h]) + self.volume[:, None] * self.source_in
        b[:, -1] += self.volume * (self.S_h + self.beta * self.h)
        if gamma_h is not None or np.any(self.beta > 0.0):
            self.Y = np.ascontiguousarray(splu(A).solve(b[:, :-1]))
            if gamma_h is not None:
                A = self.matrix(dt, rho, gamma_h).tocsc()
            self.h = splu((A + diags(self.volume * self.beta)).tocsc()).solve(b[:, -1])
        else:
            new = splu(A).solve(b)
            self.Y, self.h = np.ascontiguousarray(new[:, :-1]), np.ascontiguousarray(new[:, -1])

    def _react(self, dt):
        """Every cell's chemistry for dt, each cell's first step the last one its previous call
        asked for (half the cost of estimating it afresh, measured)."""
        first = self._chemistry_steps if self._chemistry_steps.shape == self.T.shape else None
        self.T, self.Y = self.reactor.advance(self.T, self.P, self.Y, dt, h=first)
        self._chemistry_steps = self.reactor.h.copy()
        self.h = self._enthalpy(self.T, self.Y)

    def step(self, dt):
        """One Strang-split step of dt [s] (the heat source evaluated after the first half step);
        returns the largest change of any Y or of T / max T in it."""
        before, T_before = self.Y.copy(), self.T.copy()
        self._react(0.5 * dt)
        if self.heat_source is not None:
            S_0, beta = self.heat_source(self.T, self.Y)
            self.S_h, self.beta = np.asarray(S_0, float), np.asarray(beta, float)
        self._transport(dt)
        self._set_temperature()
        self._react(0.5 * dt)
        return max(np.abs(self.Y - before).max(), np.abs(self.T - T_before).max() / self.T.max())

    def outflow(self):
        """(kg/s, Y-weighted (K,) kg/s, enthalpy W) leaving through the outlet, per m of depth."""
        Y, h = self.Y[self.cell_out], self.h[self.cell_out]
        return self.rate_out.sum(), self.rate_out @ Y, float(self.rate_out @ h)

    def inflow(self):
        """(kg/s, Y-weighted (K,) kg/s, enthalpy W) entering, per m of depth: the inflows and what
        re-enters through the outlet (`backflow`)."""
        K = self.Y.shape[1]
        back = self.rate_back.sum()
        return (self.rate_in.sum() + back, self.rate_in @ self.phi_in[:, :K] + back * self.phi_back[:K],
                float(self.rate_in @ self.phi_in[:, K] + back * self.phi_back[K]))

    def backflow_faces(self):
        """(face ids, kg/s per m of depth entering through each) of the outlet's backflow faces."""
        return self.faces_back, self.rate_back

    def steady(self, dt, tolerance=1e-6, max_steps=10_000, progress=None, stop_requested=None):
        """March in pseudo-time steps of dt [s] to the steady state: until the residual, the largest
        change in a step of any Y or of T / max T scaled to one residence time (change x t_res / dt),
        is below `tolerance`. Returns (steps, residual); `progress(step, residual)` after each step;
        `stop_requested()` True ends the march early (an interrupted run). RuntimeError if
        max_steps do not reach it."""
        residual = np.inf
        for k in range(1, max_steps + 1):
            scale = self.residence_time() / dt              # of the step's start: a restart continues alike
            residual = self.step(dt) * scale
            if progress is not None:
                progress(k, residual)
            if residual < tolerance or (stop_requested is not None and stop_requested()):
                return k, residual
        raise RuntimeError(f"freeboard gas: not steady after {max_steps} steps of {dt:g} s (residual {residual:.3g}, "
                           f"tolerance {tolerance:g}); take more steps or a longer step")

"""The freeboard model: the furnace above the bed, built once from its scene sections.

It takes the bed's gas per grate segment (`apply(BedToGas)`), marches the gas (gas.py: transport,
chemistry, radiation as its heat source) to a steady state (`solve_steady`) or in time
(`advance(t_target)`), and returns the radiation onto each segment (`flux_to_bed() -> GasToBed`).

Mesh (mesh.py): the rectangle (Grid2D) or a furnace outline in gmsh triangles (P1 and the
potential or imported flow only). Boundaries (mesh.py maps each onto faces by overlap, conserving
its integral):
- the bed (bottom): each segment's gas enters at its mass flux, composition and temperature;
  for radiation a gray wall at the bed's surface temperature (T^4 averaged over overlaps);
- secondary air nozzles in the walls: mass flux rho v cos(angle) over the opening;
- the outlet: an opening in a wall, outflow only;
- walls: gray, at their temperature, with an optional convective loss h (T_cell - T_wall).
Flow (the face mass fluxes, balanced to round-off in every cell): `potential`, `imported` (samples
from a file) or `navier_stokes` (SIMPLE), flow.py and navier_stokes.py.
Radiation: gray, kappa from a WSGG fit (wsgg.py) per cell from its CO2, H2O and T over the mean
beam length, or constant; P1 (radiation.py) or S4/S6/S8 (ordinates.py). Diffusion: Gamma =
lambda / cp (Cantera's mixture-averaged conductivity, unit Lewis number) + rho nu_t / Sc_t.
"""
from __future__ import annotations

import numpy as np

from ..chemistry.thermo import GAS_CONSTANT
from ..coupling.exchange import BedToGas, GasToBed
from .arrays import array
from .gas import enthalpy, heat_capacity_and_enthalpy, temperature
from .inputs import FreeboardInputs
from .mesh import SIDES
from .radiation import SIGMA
from .wsgg import gray_absorption, mean_beam_length

GRAVITY = 9.81                       # [m/s2], down the furnace's height (-y)


class FreeboardModel:
    """From the scene's [freeboard] sections (scene/freeboard_schema.py)."""
    name = "freeboard"

    def __init__(self, *, furnace, segments, walls, outlet, nozzles, gas, radiation, march, inputs=None,
                 flow_progress=None, bed_gas=None):
        """The scene's sections; SceneValueError (key, message) for a value the mechanism or the
        mesh cannot take (inputs.py: the same checks as `coupled-grate check`, whose
        FreeboardInputs of these sections `inputs` may pass on). flow_progress(iteration, change):
        called by the flow solver (navier_stokes) after each iteration. bed_gas: the BedToGas to
        start from in place of the segments' (a coupled scene's bed's)."""
        from ..chemistry.properties import Transport
        from ..chemistry.reactor import StiffReactor
        if inputs is None:
            inputs = FreeboardInputs(furnace=furnace, segments=segments, outlet=outlet, nozzles=nozzles, gas=gas,
                                     radiation=radiation)
        self.grid, self.solution, self.mech, self.species = inputs.grid, inputs.solution, inputs.mech, inputs.species
        self.outlet_faces, self.nozzles, self.samples = inputs.outlet_faces, inputs.nozzles, inputs.samples
        self.backflow, self.outlet_side = inputs.backflow, outlet.side
        self.P, self.depth = furnace.pressure, furnace.depth
        self.reactor = StiffReactor(self.mech, rtol=gas.rtol, atol=gas.atol)
        self.transport = Transport(self.solution)
        self.nu_t, self.sc_t, self.pr_t = gas.turbulent_viscosity, gas.turbulent_schmidt, gas.turbulent_prandtl
        self.turbulence_model, self.gas_settings = gas.turbulence, gas
        if self.samples is not None and self.samples.nu_t:
            from .flow import cell_samples
            self.nu_t = cell_samples(self.samples, self.grid.mesh, "nu_t")          # (cells,) [m2/s]
        self.flow_model = gas.flow
        self.flow_tolerance, self.flow_relaxation = gas.flow_tolerance, gas.flow_relaxation
        self.flow_max_iterations, self.flow_progress = gas.flow_max_iterations, flow_progress
        self.flow_batch, self.march_batch = gas.flow_iterations_per_update, gas.march_steps_per_update
        self.simple_change = np.inf          # SIMPLE's last relative velocity change
        self.walls, self.bed_emissivity = walls, walls.bed_emissivity
        self.march = march
        self.radiation_settings = radiation
        self.beam_length = mean_beam_length(self.grid.gas_area, self.grid.perimeter)
        self.nozzle_sections = nozzles
        self._openings = np.concatenate([self.outlet_faces] + [f for f, _, _, _ in self.nozzles])
        self.time, self.step = 0.0, 0
        self.residual = np.inf
        self.flow_seconds, self.flow_iterations = 0.0, 0     # wall time and iterations in SIMPLE so far
        self.bed = bed_gas if bed_gas is not None else inputs.bed
        if self.bed is None:
            raise ValueError("a freeboard needs the bed's gas: [[freeboard.segments]] or, coupled, the bed's")
        self._solver = None
        self.G = np.zeros(self.grid.n_cells)
        self.kappa = np.zeros(self.grid.n_cells)
        self.wall_flux = {side: np.zeros(len(self.grid.faces[side])) for side in SIDES}
        self.wall_loss = {side: 0.0 for side in SIDES}
        self.gas = None
        self.apply(self.bed)

    # -- boundaries ------------------------------------------------------------------------

    def _inflow(self):
        """(mass flux into the gas per face [kg/(m2 s)], Y per face (n_faces, K), T per face [K])
        of the bed's segments and the nozzles."""
        g, bed, K = self.grid, self.bed, len(self.species)
        nf = g.mesh.numberOfFaces
        m, Y, T = np.zeros(nf), np.zeros((nf, K)), np.full(nf, 300.0)
        bottom = g.faces["bottom"]
        share = g.overlap("bottom", bed.x_edges)                         # (segments, faces) [m]
        rate = bed.mass_flux @ share                                      # kg/s per m depth per face
        h_seg = enthalpy(self.mech, bed.T_gas, bed.Y)
        with np.errstate(invalid="ignore", divide="ignore"):
            Yf = (bed.mass_flux[:, None] * bed.Y).T @ share / rate        # (K, faces): flux-weighted
            hf = (bed.mass_flux * h_seg) @ share / rate
        blowing = rate > 0.0
        m[bottom] = rate / g.area[bottom]
        Y[bottom[blowing]] = Yf.T[blowing]
        T_guess = (bed.mass_flux * bed.T_gas) @ share
        T[bottom[blowing]] = T_guess[blowing] / rate[blowing]
        T[bottom[blowing]] = temperature(self.mech, hf[blowing], Y[bottom[blowing]], T[bottom[blowing]])
        nozzle_faces = np.zeros(nf, bool)
        H = np.zeros(nf)                                   # nozzles' enthalpy flux per face
        for faces, flux, Yn, Tn in self.nozzles:         # openings sharing a face mix by mass
            Y[faces] = (m[faces, None] * Y[faces] + flux[:, None] * Yn) / (m[faces] + flux)[:, None]
            H[faces] += flux * enthalpy(self.mech, [Tn], Yn[None, :])[0]
            m[faces] += flux
            nozzle_faces[faces] = True
        if nozzle_faces.any():
            ids = np.flatnonzero(nozzle_faces)
            T[ids] = temperature(self.mech, H[ids] / m[ids], Y[ids], np.full(ids.size, 300.0))
        return m, Y, T

    def apply(self, bed: BedToGas):
        """Take the bed's gas (BedToGas on the model's species); the flow is rebuilt for it."""
        from .flow import PotentialFlow
        from .gas import ReactingGas
        if list(bed.species) != self.species:
            raise ValueError(f"bed gas species {list(bed.species)} are not the mechanism's {self.species}")
        if abs(bed.x_edges[0]) > 1e-12 or abs(bed.x_edges[-1] - self.grid.length) > 1e-9 * self.grid.length:
            raise ValueError(f"bed gas segments span {bed.x_edges[0]:g}..{bed.x_edges[-1]:g} m, the furnace "
                             f"0..{self.grid.length:g} m")
        self.bed = bed
        self.solve_from = self.step          # march.max_steps count from the last change of the bed's gas
        self.flow_change = np.inf            # the last update's change of a flow that follows the density
        m, Y, T = self._inflow()
        outlet = self.grid.face_mask(self.outlet_faces)
        self._inflow_state = (m, Y, T, outlet)
        if self.flow_model == "potential":
            self.flow = PotentialFlow(self.grid.mesh, m, outlet)
        else:
            blowing = m > 0.0
            rho = self.P / (GAS_CONSTANT * T[blowing] * (Y[blowing] / self.mech.W).sum(axis=1))
            rate = m[blowing] * self.grid.area[blowing]
            density = rate.sum() / (rate / rho).sum()              # the inflows' mean [kg/m3]
            if self.flow_model == "imported":
                self._rho_face = np.full(len(m), density)
                self.flow = self._imported(m, outlet, self._rho_face)
            else:
                self.flow = self._navier_stokes(m, blowing, outlet, density)
        if self.gas is None:
            self.gas = ReactingGas(self.grid.mesh, self.flow, m, Y, T, outlet, self.P, self.mech, self.reactor,
                                   diffusion=self._diffusion, heat_source=self._heat_source, backflow=self.backflow)
        else:
            self.gas.set_inflow(self.flow, m, Y, T, outlet, self.backflow)
        self._build_radiation()
        self.gas.heat_source(self.gas.T, self.gas.Y)       # G, kappa, wall fluxes of the state as it is

    def _imported(self, m, outlet, rho_face):
        """The imported samples' flux, projected (flow.imported_flow); velocities times rho_face."""
        from .flow import imported_flow
        return imported_flow(self.grid.mesh, m, outlet, self.samples, rho_face)

    def _follow_density(self, batch=0):
        """The flow from the gas's density, under-relaxed: imported velocities take face fluxes
        rho_f u . n with rho_f moved by flow_relaxation of the way to the gas's face density as it
        is now (the plain substitution swings between two states on the lab scene, flux changes
        0.32 <-> 0.37), projected again (flow.py: mass exact at every projection, and a projection
        of a blend is the blend of the projections); SIMPLE takes the cells' density and
        viscosity moved likewise and iterates on from its field (to flow_tolerance, or `batch`
        iterations). Returns the largest change of a face flux relative to the largest flux."""
        from .arrays import face_mean
        m, Y, T, outlet = self._inflow_state
        before = self.flow.face_flux()
        if self.flow_model == "imported":
            target = face_mean(self.grid.mesh, self.gas.density())
            self._rho_face = self._rho_face + self.flow_relaxation * (target - self._rho_face)
            self.flow = self._imported(m, outlet, self._rho_face)
        else:
            ns, w = self.navier_stokes, self.flow_relaxation
            X = self.gas.Y / self.mech.W
            X /= X.sum(axis=1, keepdims=True)
            rho = self.gas.density()
            mu = self.transport.mixture(self.gas.T, self.P, X)[0] + rho * self.gas_settings.turbulent_viscosity
            ns.set_density(ns.rho + w * (rho - ns.rho), ns.mu + w * (mu - ns.mu))
            self.flow = self._solve_navier_stokes(batch)
        self.gas.set_inflow(self.flow, m, Y, T, outlet, self.backflow)
        after = self.flow.face_flux()
        return float(np.abs(after - before).max() / np.abs(after).max())

    def _navier_stokes(self, m, blowing, outlet, density):
        """SIMPLE (navier_stokes.py) with the variable density of the gas (low Mach: rho from T, Y
        at the furnace's pressure): every inflow face blows m / rho_own along its normal at its
        own density (a nozzle's jet also m / rho_own tan(angle) along the wall), so that it carries
        its mass and its momentum m^2 / rho_own exactly; the cells start at the inflows' mean
        density rho_in (there is no gas yet) and take the gas's density after each steady march
        (`_follow_density`); nu = the bed gas's laminar mu / rho_in + nu_t. The fluxes are then
        projected (ProjectedFlow) so that they balance to round-off. With gas.buoyancy the
        buoyancy (rho - rho_mean) g, g down the furnace's height. A new bed gas blowing through
        the same faces (the coupled loop's next interval) starts warm: the flow, its density and
        the turbulence as they are, the inflows' velocities, densities and turbulence new (nu
        stays the first bed gas's)."""
        from .navier_stokes import NavierStokesFlow
        g = self.grid
        _, Y, T, _ = self._inflow_state
        rho_own = np.zeros(len(m))
        rho_own[blowing] = self.P / (GAS_CONSTANT * T[blowing] * (Y[blowing] / self.mech.W).sum(axis=1))
        into_gas = -array(g.mesh.faceNormals)                # on exterior faces
        given = np.zeros((2, g.mesh.numberOfFaces))
        given[:, blowing] = (m[blowing] / rho_own[blowing]) * into_gas[:, blowing]
        for (faces, flux, _, _), n in zip(self.nozzles, self.nozzle_sections):
            along = np.array([0.0, 1.0]) if n.side in ("left", "right") else np.array([1.0, 0.0])
            given[:, faces] += (flux / rho_own[faces]) * np.tan(np.radians(n.angle_deg)) * along[:, None]
        from .turbulence import C_MU
        speed = np.hypot(*given)
        k_in = np.where(blowing, 1.5 * (self.gas_settings.inflow_turbulence_intensity * speed) ** 2, 1.0)
        eps_in = C_MU ** 0.75 * k_in ** 1.5 / self.gas_settings.inflow_length_scale
        second_in = eps_in if self.turbulence_model == "k_epsilon" else eps_in / (C_MU * k_in)   # eps or omega
        ns = getattr(self, "navier_stokes", None)
        if ns is not None and np.array_equal(ns.moving, blowing):
            ns.set_walls(given, rho_own)
            if ns.turbulence is not None:
                ns.turbulence.set_inflow(k_in, second_in)
            return self._solve_navier_stokes(self.flow_batch)
        X = self.bed.Y / self.mech.W
        X /= X.sum(axis=1, keepdims=True)
        mu, _, _ = self.transport.mixture(self.bed.T_gas, self.P, X)
        mu_in = float(np.mean(mu))
        nu = mu_in / density + self.gas_settings.turbulent_viscosity
        turbulence = None
        if self.turbulence_model != "none":
            from .turbulence import KEpsilon, KOmegaSST
            walls = array(g.mesh.exteriorFaces).astype(bool) & ~blowing & ~array(outlet).astype(bool)
            model = KEpsilon if self.turbulence_model == "k_epsilon" else KOmegaSST
            turbulence = model(g.mesh, nu, blowing, k_in, second_in, walls, self.gas_settings.turbulence_relaxation)
        self.navier_stokes = NavierStokesFlow(g.mesh, nu, given, blowing, outlet, turbulence=turbulence,
                                              density=density, viscosity=density * nu, boundary_density=rho_own,
                                              gravity=(0.0, -GRAVITY) if self.gas_settings.buoyancy else None)
        return self._solve_navier_stokes(self.flow_batch)

    def _solve_navier_stokes(self, batch=0):
        """SIMPLE from the field as it is, to flow_tolerance, or (batch > 0) at most `batch`
        iterations of it; the projected flow of its mass flux."""
        from .flow import ProjectedFlow
        import time
        m, _, _, outlet = self._inflow_state
        ns = self.navier_stokes
        start = time.perf_counter()
        try:
            if batch > 0:
                iterations, self.simple_change = ns.solve(tolerance=self.flow_tolerance, max_iterations=batch,
                                                          progress=self.flow_progress, strict=False)
            else:
                iterations, self.simple_change = ns.solve(tolerance=self.flow_tolerance,
                                                          max_iterations=self.flow_max_iterations,
                                                          progress=self.flow_progress)
        except RuntimeError as e:
            raise RuntimeError(f"freeboard flow: {e}") from None
        finally:
            self.flow_seconds += time.perf_counter() - start
        self.flow_iterations += iterations
        if ns.turbulence is not None:
            self.nu_t = ns.turbulence.nu_t()                  # the species' and enthalpy's diffusion, cell by cell
        normals = array(self.grid.mesh.faceNormals)
        return ProjectedFlow(self.grid.mesh, m, outlet, (array(ns.flux) * normals).sum(axis=0))

    # -- physics callbacks of the gas --------------------------------------------------------

    def _diffusion(self, T, Y, rho):
        """Gamma [kg/(m s)]: lambda / cp (unit Lewis number) + rho nu_t / Sc_t for the species, and
        lambda / cp + rho nu_t / Pr_t for h where Pr_t differs (then the pair); nu_t the constant
        key or the imported field cell by cell."""
        X = (Y / self.mech.W)
        X /= X.sum(axis=1, keepdims=True)
        _, lam, _ = self.transport.mixture(T, self.P, X)
        cp, _ = heat_capacity_and_enthalpy(self.mech, T, Y)
        species = lam / cp + rho * self.nu_t / self.sc_t
        if self.pr_t == self.sc_t or not np.any(self.nu_t):
            return species
        return species, lam / cp + rho * self.nu_t / self.pr_t

    def _absorption(self, T, Y):
        r = self.radiation_settings
        if r.absorption == "constant":
            return np.full(len(T), r.kappa)
        X = Y / self.mech.W
        X /= X.sum(axis=1, keepdims=True)
        iw, ic = self.species.index("H2O"), self.species.index("CO2")
        return gray_absorption(r.absorption, T, X[:, iw], X[:, ic], self.beam_length, self.P)

    def _heat_source(self, T, Y):
        """(S_0 [W/m3], beta [kg/(m3 s)]) of S_h = S_0 - beta (h - h_0): -div q of the radiation
        with the gas's net emission linearised, beta = 16 kappa sigma T^3 (1 - f) / cp with f the
        share of a cell's emission it absorbs itself (the solver's `self_absorbed`: in a thick gas
        emission and absorption cancel, and a slope without f would stall the march), less the
        walls' convective loss (beta = h_c A / (V cp))."""
        g = self.grid
        cp, _ = heat_capacity_and_enthalpy(self.mech, T, Y)
        source, beta = np.zeros(g.n_cells), np.zeros(g.n_cells)
        if self._solver is not None:
            self.kappa = self._absorption(T, Y)
            self.G, self.wall_flux, div_q = self._radiate(self.kappa, T)
            source -= div_q
            beta += 16.0 * self.kappa * SIGMA * T ** 3 * (1.0 - self._self_absorbed()) / cp
        for side in ("left", "right", "top"):
            w = getattr(self.walls, side)
            if w.heat_transfer == "adiabatic":
                continue
            faces, cells, h = self._wall_coefficient(side, w, T, Y)
            loss = h * g.area[faces] * (T[cells] - w.T)                          # W per m depth
            np.add.at(source, cells, -loss / g.volume[cells])
            np.add.at(beta, cells, h * g.area[faces] / (g.volume[cells] * cp[cells]))
            self.wall_loss[side] = float(loss.sum())
        return source, beta

    def _wall_coefficient(self, side, wall, T, Y):
        """(faces, their cells, h [W/(m2 K)] per face) of a wall's convection, the outlet's and the
        nozzles' faces left out: the given coefficient, or the wall functions (wall_heat.py) of
        each wall cell's tangential speed, its centre's distance from the face and its gas."""
        faces, cells, normal, y = self._wall_geometry(side)
        if wall.heat_transfer == "coefficient":
            return faces, cells, np.full(len(faces), wall.heat_transfer_coefficient)
        from .wall_heat import heat_transfer_coefficient
        rho = (self.P / (GAS_CONSTANT * T * (Y / self.mech.W).sum(axis=1)))[cells]
        flux = self._cell_mass_flux()[:, cells]                     # kg/(m2 s)
        along = flux - (flux * normal).sum(axis=0) * normal
        U = np.hypot(*along) / rho
        X = Y[cells] / self.mech.W
        X /= X.sum(axis=1, keepdims=True)
        mu, lam, _ = self.transport.mixture(T[cells], self.P, X)
        cp, _ = heat_capacity_and_enthalpy(self.mech, T[cells], Y[cells])
        return faces, cells, heat_transfer_coefficient(U, y, rho, mu, cp, lam, self.pr_t)

    def _wall_geometry(self, side):
        """(faces, cells, normals (2, n), centre-to-face distances [m]) of a wall without its
        openings; computed once."""
        cache = self.__dict__.setdefault("_walls_geometry", {})
        if side not in cache:
            from .arrays import face_distance
            g = self.grid
            keep = ~np.isin(g.faces[side], self._openings)
            faces = g.faces[side][keep]
            cache[side] = (faces, g.cells_along(side)[keep], array(g.mesh.faceNormals)[:, faces],
                           face_distance(g.mesh, faces))
        return cache[side]

    def _radiated(self):
        """{side: net radiation into it [W per m of depth]}; {} with radiation off."""
        g = self.grid
        return {s: float(self.wall_flux[s] @ g.area[g.faces[s]]) for s in SIDES} if self._solver is not None else {}

    def _self_absorbed(self):
        return np.asarray(self._solver.self_absorbed).ravel()

    def _build_radiation(self):
        """The radiation solver for the walls' and the bed's surface temperatures (the bed's: sigma
        T^4 averaged over each face's overlaps with the segments); rebuilt when the bed changes."""
        method, g = self.radiation_settings.method, self.grid
        if method == "none":
            self._solver = None
            return
        eps = {side: getattr(self.walls, side).emissivity for side in ("left", "right", "top")}
        eps["bottom"] = self.bed_emissivity
        T_w = {side: np.full(len(g.faces[side]), getattr(self.walls, side).T) for side in ("left", "right", "top")}
        share = g.overlap("bottom", self.bed.x_edges)
        T_w["bottom"] = ((self.bed.T_surface ** 4) @ share / share.sum(axis=0)) ** 0.25
        self._wall_T = T_w
        if method == "P1":
            from .radiation import P1
            self._solver = P1(g.mesh, {s: (g.face_mask(g.faces[s]), T_w[s][np.argsort(g.faces[s])], eps[s])
                                       for s in SIDES})
        else:
            from .ordinates import DiscreteOrdinates
            self._solver = DiscreteOrdinates(g.nx, g.ny, g.dx, g.dy, {s: (T_w[s], eps[s]) for s in SIDES},
                                             order=int(method[1:]))

    def _radiate(self, kappa, T):
        """(G, {side: net flux into the wall per face, along the side}, div q) [W/m2, W/m2, W/m3].
        P1 needs kappa > 0: it gets at least 1e-3 / L_m (optical thickness 1e-3 over the beam
        length, where the gas's emission is negligible anyway)."""
        g = self.grid
        if self.radiation_settings.method == "P1":
            G, flux, div_q = self._solver.solve(np.maximum(kappa, 1e-3 / self.beam_length), T)
            ranks = {s: np.argsort(np.argsort(g.faces[s])) for s in SIDES}   # P1 lists faces by id
            return G, {s: np.asarray(flux[s])[ranks[s]] for s in SIDES}, div_q
        G, flux, div_q, _ = self._solver.solve(kappa.reshape(g.ny, g.nx), T.reshape(g.ny, g.nx))
        return G.ravel(), flux, div_q.ravel()

    # -- marching ----------------------------------------------------------------------------

    @property
    def dt(self):
        return self.march.dt

    @property
    def follows_density(self):
        """Whether the flow follows the gas's density (imported velocities, SIMPLE)."""
        return self.flow_model == "navier_stokes" or (self.flow_model == "imported" and self.samples.kind == "velocity")

    def solve_steady(self, progress=None, stop_requested=None):
        """March with the scene's dt to the steady state (gas.py's criterion, the scene's tolerance);
        (steps, residual). Imported velocities: after each march the fluxes are projected again
        from the gas's density and the march goes on, until no face flux changes by more than
        flow_tolerance of the largest (`flow_change`). `stop_requested()` True ends the march
        early. RuntimeError if march.max_steps (all marches since the bed's gas was last applied,
        restarts included) do not reach it."""
        def report(k, residual):
            self.step += 1
            self.time += self.dt
            self.residual = residual
            if progress is not None:
                progress(k, residual)
        first = self.step
        if self.flow_model == "navier_stokes" and self.flow_batch > 0:
            self._solve_together(report, stop_requested)
            return self.step - first, self.residual
        while True:
            left = self.march.max_steps - (self.step - self.solve_from)
            if left <= 0:
                raise RuntimeError(f"freeboard gas: the imported flow's fluxes still change by {self.flow_change:.3g} "
                                   f"of the largest (flow_tolerance {self.flow_tolerance:g}) after {self.step} steps: "
                                   "take more steps or a looser flow_tolerance")
            self.gas.steady(self.dt, self.march.tolerance, left, report, stop_requested)
            stopped = stop_requested is not None and stop_requested()
            if not self.follows_density or stopped or self.flow_change < self.flow_tolerance:
                return self.step - first, self.residual
            self.flow_change = self._follow_density()

    def _solve_together(self, report, stop_requested):
        """The SIMPLE flow, its density and the gas converged together: cycles of march_steps_per_update
        march steps, then the density moved flow_relaxation of the way to the gas's and
        flow_iterations_per_update SIMPLE iterations on it, until at a cycle's end the march's
        residual is below its tolerance and the flow's change (the larger of SIMPLE's last
        relative velocity change and the fluxes' change over the update) below flow_tolerance.
        Neither sub-problem is solved to its tolerance before the other moves (each such solve
        is undone by the next update; the nested scheme does that, flow_iterations_per_update =
        0). The cycle's place follows from the step count, so a run stopped anywhere continues
        bit for bit. RuntimeError when march.max_steps or flow_max_iterations run out."""
        dt, tolerance = self.dt, self.march.tolerance
        while True:
            done = self.step - self.solve_from
            if done > 0 and done % self.march_batch == 0:
                if self.residual < tolerance and self.flow_change < self.flow_tolerance:
                    return
                if self.flow_iterations >= self.flow_max_iterations:
                    raise RuntimeError(f"freeboard flow: not steady together with the gas after {self.flow_iterations} "
                                       f"SIMPLE iterations (flow_max_iterations): the flow still changes by "
                                       f"{self.flow_change:.3g} (flow_tolerance {self.flow_tolerance:g}), the march's "
                                       f"residual {self.residual:.3g} (tolerance {tolerance:g})")
                flux_change = self._follow_density(self.flow_batch)
                self.flow_change = max(flux_change, self.simple_change)
            if done >= self.march.max_steps:
                raise RuntimeError(f"freeboard gas: not steady together with the flow after {done} steps "
                                   f"(march.max_steps; residual {self.residual:.3g}, tolerance {tolerance:g}, the "
                                   f"flow's change {self.flow_change:.3g}, flow_tolerance {self.flow_tolerance:g})")
            scale = self.gas.residence_time() / dt          # of the step's start, as gas.steady
            report(self.step - self.solve_from + 1, self.gas.step(dt) * scale)
            if stop_requested is not None and stop_requested():
                return

    def advance(self, t_target):
        """March in time to t_target [s] (steps of dt, the last one shortened to land on it);
        imported velocities take the gas's density before each step."""
        while self.time < t_target - 1e-12 * max(1.0, t_target):
            dt = min(self.dt, t_target - self.time)
            if self.follows_density:
                self.flow_change = self._follow_density()
            change = self.gas.step(dt)
            self.residual = change * self.gas.residence_time() / dt
            self.time += dt
            self.step += 1
        return self

    # -- checkpoints ---------------------------------------------------------------------------

    def state(self) -> dict:
        """Everything the march needs to continue bit for bit (output/checkpoint.py): the gas's Y,
        h, T, each cell's last chemistry step, the step count and time, and for imported
        velocities the face density the flow was projected with."""
        g = self.gas
        out = {"Y": g.Y, "h": g.h, "T": g.T, "chemistry_steps": g._chemistry_steps,
               "counters": np.array([self.time, self.step, self.residual, self.flow_change, self.solve_from], float)}
        if self.flow_model == "imported" and self.follows_density:
            out["rho_face"] = self._rho_face
        if self.flow_model == "navier_stokes":
            ns = self.navier_stokes
            out["flow_cells"] = np.vstack([array(ns.u), array(ns.v), array(ns.p), array(ns.p_corr), ns.rho, ns.mu])
            out["flow_faces"] = np.vstack([array(ns.velocity), array(ns.out_flux)])
            if ns.turbulence is not None:
                t = ns.turbulence
                out["turbulence"] = np.vstack([array(t.k), array(getattr(t, t.second))])
        return out

    def restore(self, st: dict) -> None:
        """Continue from `state()`; ValueError if it does not fit this model (mesh, species)."""
        g = self.gas
        if np.shape(st["Y"]) != g.Y.shape:
            raise ValueError(f"the checkpoint's gas has shape {np.shape(st['Y'])} (cells, species), this scene's "
                             f"{g.Y.shape}")
        g.Y, g.h, g.T = (np.ascontiguousarray(st[k], float) for k in ("Y", "h", "T"))
        g._chemistry_steps = np.array(st["chemistry_steps"], float)
        if len(st["counters"]) != 5:
            raise ValueError("the checkpoint's freeboard counters were written by another version: start afresh")
        time, step, self.residual, self.flow_change, solve_from = (float(v) for v in st["counters"])
        self.time, self.step, self.solve_from = time, int(step), int(solve_from)
        m, Y, T, outlet = self._inflow_state
        if self.flow_model == "imported" and self.follows_density:
            if "rho_face" not in st:
                raise ValueError("the checkpoint lacks the imported flow's face density (rho_face)")
            self._rho_face = np.array(st["rho_face"], float)
            self.flow = self._imported(m, outlet, self._rho_face)
            g.set_inflow(self.flow, m, Y, T, outlet, self.backflow)
        if self.flow_model == "navier_stokes":
            self._restore_navier_stokes(st)
            g.set_inflow(self.flow, m, Y, T, outlet, self.backflow)
        g._set_backflow()
        g.heat_source(g.T, g.Y)                       # the radiation and wall fields of the state

    def _restore_navier_stokes(self, st):
        """SIMPLE's fields (cells' u, v, p, p', density, viscosity; face velocities and outflow;
        k and the second turbulence variable) from `state()`, and the projected flow of their
        mass flux."""
        from .flow import ProjectedFlow
        ns = self.navier_stokes
        missing = [k for k in ("flow_cells", "flow_faces") + (("turbulence",) if ns.turbulence else ()) if k not in st]
        if missing:
            raise ValueError(f"the checkpoint lacks the SIMPLE flow's {', '.join(missing)}")
        cells = np.asarray(st["flow_cells"], float)
        if cells.shape != (6, self.grid.n_cells):
            raise ValueError(f"the checkpoint's flow has shape {cells.shape}, this scene's (6, {self.grid.n_cells})")
        ns.u, ns.v, ns.p, ns.p_corr = (np.array(c) for c in cells[:4])
        faces = np.asarray(st["flow_faces"], float)
        ns.velocity[:] = faces[:2]
        ns.set_density(cells[4], cells[5])
        ns.out_flux[:] = faces[2:]
        ns.out_mass[:] = ns.rho_f * faces[2:]
        if ns.turbulence is not None:
            t = ns.turbulence
            t.k = np.array(st["turbulence"][0], float)
            setattr(t, t.second, np.array(st["turbulence"][1], float))
            t.restored(ns.velocity_gradients())
            self.nu_t = t.nu_t()
        m, _, _, outlet = self._inflow_state
        normals = array(self.grid.mesh.faceNormals)
        self.flow = ProjectedFlow(self.grid.mesh, m, outlet, (array(ns.flux) * normals).sum(axis=0))

    # -- results -------------------------------------------------------------------------------

    def flux_to_bed(self) -> GasToBed:
        """Radiation onto each bed segment: incident and net (absorbed less emitted, eps (q_in -
        sigma T_s^4) with the segment's own T_s) [W/m2], and the gas temperature next to it [K],
        averaged over the segment (overlap-weighted)."""
        g, bed = self.grid, self.bed
        share = g.overlap("bottom", bed.x_edges)
        length = share.sum(axis=1)
        T_above = (share @ self.gas.T[g.cells_along("bottom")]) / length
        if self._solver is None:
            zero = np.zeros(len(length))
            return GasToBed(bed.x_edges, zero, zero, T_above)
        net = self.wall_flux["bottom"]                                   # into the bed, eps (q_in - sigma T^4)
        q_in = share @ (net / self.bed_emissivity + SIGMA * self._wall_T["bottom"] ** 4) / length
        return GasToBed(bed.x_edges, q_in, self.bed_emissivity * (q_in - SIGMA * bed.T_surface ** 4), T_above)

    def exit_state(self) -> dict:
        """The gas leaving through the outlet (all its outflowing faces): `mass_flow` [kg/s per m
        of depth], `T` [K] flow-weighted (the mean of the leaving cells' T by mass), `T_mixing_cup`
        [K] (the T of the leaving gas mixed: from its mean enthalpy and composition), and per
        species {name: value} `Y` (mass fractions), `X` (mole fractions, wet) and `X_dry` (mole
        fractions without the water; {} if the mechanism has none)."""
        gas, W = self.gas, self.mech.W
        m, Ym, H = gas.outflow()
        Y = Ym / m
        T = float(gas.rate_out @ gas.T[gas.cell_out]) / m
        T_cup = float(temperature(self.mech, np.array([H / m]), Y[None, :], np.array([T]))[0])
        X = (Y / W) / (Y / W).sum()
        out = {"mass_flow": m, "T": T, "T_mixing_cup": T_cup, "Y": dict(zip(self.species, map(float, Y))),
               "X": dict(zip(self.species, map(float, X))), "X_dry": {}}
        if "H2O" in self.species:
            dry = np.array([s != "H2O" for s in self.species])
            out["X_dry"] = {s: float(x / X[dry].sum()) for s, x, d in zip(self.species, X, dry) if d}
        return out

    def heat_released(self) -> float:
        """Heat the reactions release in the furnace [W per m of depth]: the formation enthalpy
        (at 298.15 K) of the species entering less that of the species leaving."""
        (_, Ym_in, _), (_, Ym_out, _) = self.gas.inflow(), self.gas.outflow()
        K = len(self.species)
        h_formation = enthalpy(self.mech, np.full(K, 298.15), np.eye(K))          # [J/kg] of each species
        return float((Ym_in - Ym_out) @ h_formation)

    def openings(self) -> dict:
        """Mass flows through the openings [kg/s per m of depth], each > 0 into the furnace: 'bed'
        (every segment), 'nozzles' (a list, in the scene's order, with each one's T [K]),
        'outlet_out' (leaving), 'backflow' (re-entering through the outlet), and their T [K]."""
        gas = self.gas
        nozzles = [(float(flux @ self.grid.area[faces]), float(T)) for faces, flux, _, T in self.nozzles]
        bed = float(self.bed.mass_flux @ np.diff(self.bed.x_edges))
        T_bed = float(self.bed.mass_flux * np.diff(self.bed.x_edges) @ self.bed.T_gas / bed) if bed > 0 else float("nan")
        return {"bed": bed, "T_bed": T_bed, "nozzles": nozzles, "outlet_out": float(gas.rate_out.sum()),
                "backflow": float(gas.rate_back.sum())}

    def wall_losses(self) -> dict:
        """{side: (radiation into the wall, convection into it)} [W per m of depth] for the left,
        right and top walls (radiation None when it is off; the bed's is `heat_to_bed`)."""
        radiated = self._radiated()
        return {side: (radiated.get(side), self.wall_loss[side]) for side in ("left", "right", "top")}

    def heat_to_bed(self) -> float:
        """Net radiation absorbed by the bed [W] (the furnace's depth times the segments' net flux
        times their widths); 0 without radiation."""
        f = self.flux_to_bed()
        return float((f.q_rad_net * np.diff(f.x_edges)).sum()) * self.depth

    def outputs(self) -> dict:
        """Fields ((ny, nx) on the rectangle, (cells,) on an outline) and profiles along the grate
        for the run file."""
        g, gas = self.grid, self.gas
        shape = (g.ny, g.nx) if g.structured else (g.n_cells,)
        u, v = self.cell_velocity()
        out = {"T": gas.T.reshape(shape), "u": u.reshape(shape), "v": v.reshape(shape),
               "G": self.G.reshape(shape), "kappa": self.kappa.reshape(shape)}
        for k, name in enumerate(self.species):
            out[f"Y_{name}"] = gas.Y[:, k].reshape(shape)
        exchange = self.flux_to_bed()
        out["q_rad_in"], out["q_rad_net"], out["T_gas_above"] = exchange.q_rad_in, exchange.q_rad_net, exchange.T_gas_above
        out["outlet_mass_flux"] = self.outlet_mass_flux()
        exit_ = self.exit_state()
        out["exit_T"] = np.array([exit_["T"], exit_["T_mixing_cup"]])
        out["exit_Y"], out["exit_X"] = np.array(list(exit_["Y"].values())), np.array(list(exit_["X"].values()))
        out["heat_released"] = np.array([self.heat_released() * self.depth])
        out["residual"] = np.array([self.residual if np.isfinite(self.residual) else -1.0])
        return out

    def write_flow(self, path):
        """The flow's face mass fluxes as a flow file (flow.write_flow_file) for `flow = 'imported'`."""
        from .flow import write_flow_file
        write_flow_file(path, self.grid.mesh, self.flow.face_flux())

    def outlet_mass_flux(self):
        """Mass flux through each outlet face [kg/(m2 s)], in the order of the faces along its wall
        (`grid_description`'s outlet_along): > 0 leaving, < 0 re-entering (backflow)."""
        flux = self.flow.face_flux()
        return flux[self.outlet_faces] / self.grid.area[self.outlet_faces]

    def cell_velocity(self):
        """(u, v) [m/s] per cell: the velocity whose normal components best fit the normal mass
        fluxes of the cell's faces (least squares, area-weighted: exact for a uniform flow on any
        cell; on the rectangle the mean of the two faces across each direction), over rho."""
        velocity = self._cell_mass_flux() / self.gas.density()[None, :]
        return velocity[0], velocity[1]

    def _cell_mass_flux(self):
        """(2, cells) mass flux vector [kg/(m2 s)] per cell (flow.cell_mass_flux), kept per flow."""
        if getattr(self, "_cell_flux_of", None) is not self.flow:
            from .flow import cell_mass_flux
            self._cell_flux = cell_mass_flux(self.grid, self.flow.face_flux())
            self._cell_flux_of = self.flow
        return self._cell_flux

    def grid_description(self) -> dict:
        """/grid of the run file: cell centres x, y (the rectangle's rows and columns, an outline's
        cells), the grate's segment edges; an outline adds its triangles and vertices."""
        g = self.grid
        attrs = {"kind": "freeboard", "length": g.length, "height": g.height, "depth": self.depth,
                 "species": ",".join(self.species), "radiation": self.radiation_settings.method,
                 "outlet_side": self.outlet_side}
        along = g.centres_along(self.outlet_side)[np.isin(g.faces[self.outlet_side], self.outlet_faces)]
        if g.structured:
            attrs.update(nx=g.nx, ny=g.ny)
            return {"x": (np.arange(g.nx) + 0.5) * g.dx, "y": (np.arange(g.ny) + 0.5) * g.dy,
                    "x_edges": self.bed.x_edges, "outlet_along": along, "attrs": attrs}
        triangles, vertices = g.triangles()
        x, y = array(g.mesh.cellCenters)
        attrs.update(mesh="triangles", cells=g.n_cells)
        return {"x": x, "y": y, "x_edges": self.bed.x_edges, "triangles": triangles, "vertices": vertices,
                "outline": g.points, "outlet_along": along, "attrs": attrs}

    def balance(self) -> dict:
        """Mass, element and energy flows [per m of depth] in and out (in: the inflows and what
        re-enters through the outlet, `backflow` [kg/s per m]; out: all that leaves through it), and their relative residuals
        (steady state: in = out; energy: enthalpy in - out = radiation and convection to the walls,
        the residual relative to the largest of the heat lost, the enthalpy flux's drop and the
        sensible heat the inflows bring above 298.15 K)."""
        gas = self.gas
        (m_in, Ym_in, H_in), (m_out, Ym_out, H_out) = gas.inflow(), gas.outflow()
        atoms = np.array([[self.solution.n_atoms(k, e) for e in range(self.solution.n_elements)]
                          for k in range(self.solution.n_species)])
        E_in = (Ym_in / self.mech.W) @ atoms * self.solution.atomic_weights
        E_out = (Ym_out / self.mech.W) @ atoms * self.solution.atomic_weights
        radiated = self._radiated()
        losses = sum(radiated.values()) + sum(self.wall_loss.values())
        elements = {e: (E_in[i], E_out[i]) for i, e in enumerate(self.solution.element_names) if E_in[i] > 0.0}
        faces, back = gas.backflow_faces()
        return {"mass_in": m_in, "mass_out": m_out, "mass_residual": (m_in - m_out) / m_in,
                "backflow": float(back.sum()),
                "elements": elements,
                "element_residual": max(abs(a - b) / a for a, b in elements.values()),
                "enthalpy_in": H_in, "enthalpy_out": H_out, "radiated": radiated, "convected": dict(self.wall_loss),
                "energy_residual": (H_in - H_out - losses) / max(self._sensible_inflow(), abs(losses), abs(H_in - H_out)),
                "heat_loss": losses}


    def _sensible_inflow(self):
        """W per m of depth the inflows carry above 298.15 K (their own composition)."""
        gas, K = self.gas, len(self.species)
        Y = gas.phi_in[:, :K]
        return float(gas.rate_in @ (gas.phi_in[:, K] - enthalpy(self.mech, np.full(len(Y), 298.15), Y)))


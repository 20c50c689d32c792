"""Steady flow by SIMPLE on a FiPy mesh: the freeboard's `navier_stokes` flow, so that
secondary-air jets penetrate and recirculate.

    div(u u) = div(nu grad u) - grad p,    div u = 0           (p kinematic [m2/s2], nu [m2/s])
or with a density per cell (low Mach: the freeboard's, from the gas's T and Y)
    div(rho u u) = div(mu grad u) - grad p + (rho - rho_ref) g,    div(rho u) = 0     (p [Pa])
Collocated variables with Rhie-Chow face velocities, as FiPy's Stokes-cavity example builds them
(FiPy examples/flow/stokesCavity.py), with the convection term added (power-law scheme): per
iteration the momentum equations (under-relaxed) give u*, v*; the face velocity is their average
plus the Rhie-Chow pressure term; a pressure correction p' solves div((V/a_P) grad p') = div u_f;
p += alpha_p p'; the cells' velocities and the interior face velocities are corrected by
-(V/a_P) grad p' (the faces too, so that the next iteration convects with fluxes that conserve
mass: without it the iteration diverged at cell Reynolds numbers of 50 with an outlet).
Boundaries: velocity given on inlet faces and moving walls, zero on other walls; the outlet takes
Patankar's outflow condition (the adjacent cells' velocity, scaled so the outflow equals the
inflow) with the momentum it carries out as an implicit sink; p' = 0 on one wall face (the
pressure's level). Verified on the lid-driven cavity against Ghia, Ghia & Shin (1982). The
iterations stop when the largest change of a cell velocity over an iteration, relative to the
largest boundary speed, falls below `tolerance`; the freeboard then projects the field
(flow.ProjectedFlow) so that its fluxes balance to round-off. With a turbulence model
(turbulence.KEpsilon, turbulence.KOmegaSST) the momentum equations take nu + nu_t per face (the wall faces the wall
functions' viscosity), made anew each iteration, and the model is swept once per iteration.
"""
from __future__ import annotations

import numpy as np

from .arrays import array, face_cells


DIVERGED = 1e3     # a cell velocity changing by this x the largest speed in one iteration: diverged (observed
                   # at the first iterations from rest: up to about 3; a diverging field ran on to 1e202 m/s)


class NavierStokesFlow:
    """mesh (a FiPy mesh); nu [m2/s]; wall_velocity (2, n_faces) [m/s] on the `moving` faces
    (inlets, moving walls; 0 on other walls); outlet: face mask or None (a closed cavity);
    under-relaxation of the velocities and of the pressure; turbulence: None, a KEpsilon or a KOmegaSST;
    density (cells) [kg/m3]: a variable-density flow (the mass flux rho_f u convects and is
    conserved, p in Pa) with the dynamic viscosity `viscosity` (cells) [Pa s] (default nu times the
    mean density), and boundary_density (faces) [kg/m3] where given (> 0) the density on those
    exterior faces (an inflow's own: a cold jet blows m / rho_jet with momentum m^2 / rho_jet);
    None: constant density, p kinematic [m2/s2]. gravity (2,) [m/s2] with a density: the buoyancy
    (rho - rho_ref) g, balanced face by face (`_buoyancy`); p is then the pressure less the
    hydrostatic rho_ref g . x of the mean density rho_ref. The fields are arrays: u, v, p, p_corr
    (cells), velocity, flux (the mass flux rho_f u), out_flux, out_mass (2, n_faces); the
    operators are FiPy's discretisation assembled in numpy (finite_volume.py)."""

    def __init__(self, mesh, nu, wall_velocity, moving, outlet=None, velocity_relaxation=0.7, pressure_relaxation=0.3,
                 turbulence=None, density=None, viscosity=None, boundary_density=None, gravity=None):
        from .finite_volume import FiniteVolume
        self.mesh, self.nu = mesh, float(nu)
        self.fv = fv = FiniteVolume(mesh)
        self.rho = self.mu = None                      # density [kg/m3], dynamic viscosity [Pa s] per cell
        self.boundary_density = boundary_density
        self.gravity = None if gravity is None or density is None else np.asarray(gravity, float)
        self.turbulence = turbulence                 # None (laminar nu), a KEpsilon or a KOmegaSST
        self.alpha_u, self.alpha_p = velocity_relaxation, pressure_relaxation
        exterior = fv.exterior
        moving = array(moving).astype(bool)
        outlet = np.zeros(mesh.numberOfFaces, bool) if outlet is None else array(outlet).astype(bool)
        self.exterior, self.outlet = exterior, outlet
        self.closed = exterior & ~outlet
        self.moving = moving
        self.wall_velocity = np.where(moving, np.asarray(wall_velocity, float), 0.0)
        n = mesh.numberOfCells
        self.u, self.v, self.p, self.p_corr = (np.zeros(n) for _ in range(4))
        self.fixed_corr = np.zeros(mesh.numberOfFaces, bool)      # p' = 0 on one wall face: the pressure's level
        self.fixed_corr[np.flatnonzero(self.closed)[0]] = True
        self.out_flux = np.zeros((2, mesh.numberOfFaces))
        self.velocity = self.wall_velocity.copy()
        self.ap = np.ones(n)
        self.nu_face = np.full(mesh.numberOfFaces, self.nu)
        if density is None:                            # constant density: kinematic p, the velocity convects
            self.flux, self.out_mass = self.velocity, self.out_flux
        else:                                          # variable density: p [Pa], the mass flux convects
            self.flux = np.zeros((2, mesh.numberOfFaces))
            self.out_mass = np.zeros((2, mesh.numberOfFaces))
            self.set_density(density, viscosity)

    def fixed(self, d):
        """The velocity component d's boundary values (faces fixed, values): the walls' and the inflows'."""
        return self.closed, self.wall_velocity[d]

    def velocity_gradients(self):
        """(grad u, grad v) per cell (2, n_cells each) [1/s], the walls' and inflows' velocities on their faces."""
        return self.fv.gradient(self.u, self.fixed(0)), self.fv.gradient(self.v, self.fixed(1))

    def set_walls(self, wall_velocity, boundary_density=None):
        """New velocities [m/s] on the same moving faces (inflows whose rate changed) and, with a
        density, the inflows' own densities [kg/m3]; the next iterations start from the field as
        it is (a warm start: a coupled loop's new bed gas)."""
        self.wall_velocity = np.where(self.moving, np.asarray(wall_velocity, float), 0.0)
        if self.rho is not None:
            self.boundary_density = boundary_density
            self.set_density(self.rho, self.mu)

    def set_density(self, density, viscosity=None):
        """A new density (cells) [kg/m3] and dynamic viscosity (cells) [Pa s] (default nu times the
        mean density) for a variable-density flow; the next iterations start from the field as it
        is (a warm start)."""
        from .arrays import face_mean
        n = self.mesh.numberOfCells
        self.rho = np.broadcast_to(np.asarray(density, float), (n,)).copy()
        mean = float(np.average(self.rho, weights=self.fv.volume))
        self.mu = np.broadcast_to(np.asarray(self.nu * mean if viscosity is None else viscosity, float), (n,)).copy()
        self.rho_f = face_mean(self.mesh, self.rho)
        if self.boundary_density is not None:
            given = np.asarray(self.boundary_density, float) > 0.0
            self.rho_f = np.where(given & self.exterior, self.boundary_density, self.rho_f)
        self.flux[:] = self.rho_f * self.velocity
        if self.gravity is not None:
            self._buoyancy()

    def _buoyancy(self):
        """The body force (rho - rho_ref) g, balanced face by face. On each interior face the
        hydrostatic pressure step between its cells' centres, dp_f = (rho_f - rho_ref) g . (x_2 -
        x_1), over their distance d_f, is beta_f: what the face gradient (p_2 - p_1) / d_f along
        the normal n_f reads of a hydrostatic pressure; b_f = beta_f n_f, 0 on the boundary (where p
        has no normal gradient). In each cell, the reconstruction the Gauss gradient makes of
        those face steps (its face value p_1 + a_f (p_2 - p_1), a_f the face-to-cell distance
        ratio): B_c = (1 / V) sum_f w_f dp_f n_f A_f, w_f = a_f for the first cell, 1 - a_f for the
        second. A pressure with these face steps (a stratified gas at rest) then has cell gradients
        B_c exactly, so the momentum equations and the Rhie-Chow face velocities (which take grad p
        - B at the cells and at the faces alike) leave it at rest: exactly on the rectangular grid;
        on triangles up to the steps' failure to sum to zero around a loop (second order); without
        it a stratified box ran to 2 m/s (observed)."""
        fv = self.fv
        first, second, inner = fv.first, fv.second, fv.interior
        centres = array(self.mesh.cellCenters)
        rho_ref = float(np.average(self.rho, weights=fv.volume))
        step = np.zeros(self.mesh.numberOfFaces)
        step[inner] = (self.rho_f[inner] - rho_ref) * (self.gravity @ (centres[:, second[inner]] - centres[:, first[inner]]))
        self.body_face = np.where(inner, step / fv.distance, 0.0) * fv.normal
        cell = np.zeros((2, self.mesh.numberOfCells))
        for d in range(2):
            np.add.at(cell[d], first, fv.ratio * step * fv.projection[d])
            np.add.at(cell[d], second[inner], ((1.0 - fv.ratio) * step * fv.projection[d])[inner])
        self.body_cell = cell / fv.volume

    def _momentum_viscosity(self):
        """The momentum equations' face coefficient: nu [m2/s] (constant density) or mu [Pa s],
        with the turbulence model's nu_t (the walls': the wall functions')."""
        if self.rho is None:
            return self.nu if self.turbulence is None else self.nu_face
        from .arrays import face_mean
        mu = face_mean(self.mesh, self.mu)
        if self.turbulence is not None:                # nu_face: nu + nu_t (the walls': the wall functions')
            mu = mu + self.rho_f * (self.nu_face - self.nu)
        return mu

    def iterate(self):
        """One SIMPLE iteration (and one sweep of the turbulence model, if any); returns the
        largest change of a cell velocity over it [m/s]."""
        fv = self.fv
        before = np.vstack([self.u, self.v])
        if self.turbulence is not None:
            self.nu_face = self.turbulence.face_viscosity(self.u, self.v)
        rho_f = 1.0 if self.rho is None else self.rho_f
        grad = fv.gradient(self.p)
        force = grad if self.gravity is None else grad - self.body_cell
        gamma, sink = self._momentum_viscosity(), fv.divergence(self.out_mass)
        L, b_u = fv.equation(gamma, self.flux, sink, -force[0], self.fixed(0))
        _, b_v = fv.equation(gamma, self.flux, sink, -force[1], self.fixed(1))
        (self.u, self.v), diag = fv.solve(L, np.vstack([b_u, b_v]), before, self.alpha_u)
        self.ap = -diag
        ap_f = fv.face_value(self.ap)
        weight = fv.face_value(fv.volume) / ap_f                         # V / a_P on the faces
        face_grad = fv.face_gradient(self.p, gradient=grad)
        face = np.empty((2, self.mesh.numberOfFaces))
        for d, var in enumerate((self.u, self.v)):
            face[d] = fv.face_value(var, self.fixed(d)) + weight * (fv.face_value(grad[d]) - face_grad[d])
            if self.gravity is not None:               # grad p - B at the cells and at the faces alike
                face[d] -= weight * (fv.face_value(self.body_cell[d]) - self.body_face[d])
        face[:, self.closed] = self.wall_velocity[:, self.closed]
        normals, area = array(self.mesh.faceNormals), fv.area
        if self.outlet.any():              # Patankar's outflow: the cells' velocity, scaled to the inflow
            cell = face_cells(self.mesh)[0][self.outlet]
            uc = np.vstack([self.u[cell], self.v[cell]])
            out_n = np.maximum((uc * normals[:, self.outlet]).sum(axis=0), 1e-12)
            inflow = -(np.where(self.closed, rho_f * (face * normals).sum(axis=0), 0.0) * area).sum()
            scale = inflow / (np.where(self.outlet, rho_f, 0.0)[self.outlet] * out_n * area[self.outlet]).sum()
            face[:, self.outlet] = out_n * scale * normals[:, self.outlet]
        self._set_velocity(face, rho_f)
        outflow = np.where(self.outlet, np.maximum((face * normals).sum(axis=0), 0.0), 0.0)
        self.out_flux[:] = outflow * normals
        if self.rho is not None:
            self.out_mass[:] = rho_f * outflow * normals
        fixed_corr = (self.fixed_corr, 0.0)
        L, b = fv.equation(rho_f / ap_f * area * fv.distance, source=-fv.divergence(self.flux),
                           fixed=fixed_corr)
        self.p_corr = fv.solve(L, b, self.p_corr)[0]
        corr = fv.face_gradient(self.p_corr, fixed_corr)
        new = self.velocity - weight * corr
        new[:, self.exterior] = self.velocity[:, self.exterior]
        self._set_velocity(new, rho_f)
        self.p = self.p + self.alpha_p * self.p_corr
        g = fv.gradient(self.p_corr, fixed_corr)
        self.u = self.u - g[0] / self.ap * fv.volume
        self.v = self.v - g[1] / self.ap * fv.volume
        if self.turbulence is not None:
            self.turbulence.update(self.u, self.v, self.velocity_gradients(), self.velocity, fv.divergence(self.out_flux))
        return float(np.abs(np.vstack([self.u, self.v]) - before).max())

    def _set_velocity(self, face, rho_f):
        """The face velocity and, with a density, the mass flux rho_f u that convects."""
        self.velocity[:] = face
        if self.rho is not None:
            self.flux[:] = rho_f * face

    def solve(self, tolerance=1e-6, max_iterations=5000, progress=None, window=1000, strict=True):
        """Iterate until the velocity change per iteration is below tolerance x the largest speed
        (of the boundaries; of the cells where no boundary moves: a buoyant flow in a closed box);
        (iterations, last relative change). progress(iteration, change) after each. RuntimeError,
        naming the change reached, if max_iterations do not reach it or if it stalls: no fall of
        the change by half over `window` iterations (a steady solution the iteration does not
        approach: an unsteady flow at this Reynolds number and mesh, for example). strict False:
        max_iterations is a batch (the freeboard's flow updates between marches), returned from
        with the change it reached; a diverging field is still an error."""
        change = np.inf
        history = []
        given = np.abs(self.wall_velocity).max()
        for k in range(1, max_iterations + 1):
            try:
                change = self.iterate()
            except RuntimeError as e:                  # SuperLU on a matrix the diverging field made singular
                if "singular" not in str(e):
                    raise
                change = np.nan
            scale = given if given > 0.0 else np.abs(np.vstack([self.u, self.v])).max()
            change /= max(scale, 1e-300)                # relative to the boundary's speed, or the flow's own
            if not change < DIVERGED:
                raise RuntimeError(f"navier_stokes: SIMPLE diverged at iteration {k} (the velocity is not finite, "
                                   f"changed by more than {DIVERGED:g} times the largest speed, or a linear system "
                                   "became singular): more under-relaxation (velocity, pressure), more viscosity, or a "
                                   "finer mesh")

            history.append(change)
            if progress is not None:
                progress(k, change)
            if change < tolerance:
                return k, change
            if k >= 2 * window and min(history[-window:]) > 0.5 * min(history[-2 * window:-window]):
                raise RuntimeError(f"navier_stokes: SIMPLE stalls after {k} iterations: the relative velocity change "
                                   f"stays at {min(history[-window:]):.3g} to {max(history[-window:]):.3g} over the last "
                                   f"{window} (tolerance {tolerance:g}); the steady flow it seeks may not exist on this "
                                   "mesh at this viscosity (an unsteady jet), or may need more turbulent viscosity; "
                                   "a looser flow_tolerance takes the field as it is")
        if not strict:
            return max_iterations, change
        raise RuntimeError(f"navier_stokes: not converged after {max_iterations} SIMPLE iterations (relative "
                           f"velocity change {change:.3g}, tolerance {tolerance:g})")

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
    hydrostatic rho_ref g . x of the mean density rho_ref."""

    def __init__(self, mesh, nu, wall_velocity, moving, outlet=None, velocity_relaxation=0.7, pressure_relaxation=0.3,
                 turbulence=None, density=None, viscosity=None, boundary_density=None, gravity=None):
        from fipy import CellVariable, DiffusionTerm, FaceVariable
        self.mesh, self.nu = mesh, float(nu)
        self.rho = self.mu = None                      # density [kg/m3], dynamic viscosity [Pa s] per cell
        self.boundary_density = boundary_density
        self.gravity = None if gravity is None or density is None else np.asarray(gravity, float)
        self.turbulence = turbulence                 # None (laminar nu), a KEpsilon or a KOmegaSST
        self.alpha_u, self.alpha_p = velocity_relaxation, pressure_relaxation
        exterior = array(mesh.exteriorFaces).astype(bool)
        moving = array(moving).astype(bool)
        outlet = np.zeros(mesh.numberOfFaces, bool) if outlet is None else array(outlet).astype(bool)
        self.exterior, self.outlet = exterior, outlet
        self.closed = exterior & ~outlet
        self.moving = moving
        self.wall_velocity = np.where(moving, np.asarray(wall_velocity, float), 0.0)
        self.u = CellVariable(mesh=mesh, value=0.0)
        self.v = CellVariable(mesh=mesh, value=0.0)
        self.p = CellVariable(mesh=mesh, value=0.0)
        self.p_corr = CellVariable(mesh=mesh, value=0.0)
        self._wall_u = FaceVariable(mesh=mesh, value=self.wall_velocity[0])    # variables: set_walls changes them
        self._wall_v = FaceVariable(mesh=mesh, value=self.wall_velocity[1])
        self.u.constrain(self._wall_u, where=self.closed)
        self.v.constrain(self._wall_v, where=self.closed)
        one = np.zeros(mesh.numberOfFaces, bool)       # p' = 0 on one wall face: the pressure's level
        one[np.flatnonzero(self.closed)[0]] = True
        self.p_corr.constrain(0.0, where=one)
        self.out_flux = FaceVariable(mesh=mesh, rank=1, value=0.0)
        self.velocity = FaceVariable(mesh=mesh, rank=1, value=self.wall_velocity.copy())
        self.ap = CellVariable(mesh=mesh, value=1.0)
        self.volume = CellVariable(mesh=mesh, value=array(mesh.cellVolumes))
        self.nu_face = FaceVariable(mesh=mesh, value=self.nu)
        if density is None:                            # constant density: kinematic p, the velocity convects
            self.flux, self.out_mass = self.velocity, self.out_flux
            coeff = 1.0 / self.ap.arithmeticFaceValue * mesh._faceAreas * mesh._cellDistances
        else:                                          # variable density: p [Pa], the mass flux convects
            self.rho_face = FaceVariable(mesh=mesh, value=1.0)
            self.flux = FaceVariable(mesh=mesh, rank=1, value=0.0)
            self.out_mass = FaceVariable(mesh=mesh, rank=1, value=0.0)
            self.mu_face = FaceVariable(mesh=mesh, value=0.0)
            self.body_face = FaceVariable(mesh=mesh, rank=1, value=0.0)      # the buoyancy on the faces [N/m3]
            self.body_cell = CellVariable(mesh=mesh, rank=1, value=0.0)      # and in the cells
            coeff = self.rho_face / self.ap.arithmeticFaceValue * mesh._faceAreas * mesh._cellDistances
            self.set_density(density, viscosity)
        self._momentum_equations()
        self.eq_p = DiffusionTerm(coeff=coeff) - self.flux.divergence

    def set_walls(self, wall_velocity, boundary_density=None):
        """New velocities [m/s] on the same moving faces (inflows whose rate changed) and, with a
        density, the inflows' own densities [kg/m3]; the next iterations start from the field as
        it is (a warm start: a coupled loop's new bed gas)."""
        self.wall_velocity = np.where(self.moving, np.asarray(wall_velocity, float), 0.0)
        self._wall_u.setValue(self.wall_velocity[0])
        self._wall_v.setValue(self.wall_velocity[1])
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
        mean = float(np.average(self.rho, weights=array(self.mesh.cellVolumes)))
        self.mu = np.broadcast_to(np.asarray(self.nu * mean if viscosity is None else viscosity, float), (n,)).copy()
        self.rho_f = face_mean(self.mesh, self.rho)
        if self.boundary_density is not None:
            given = np.asarray(self.boundary_density, float) > 0.0
            self.rho_f = np.where(given & self.exterior, self.boundary_density, self.rho_f)
        self.rho_face.setValue(self.rho_f)
        self.flux.setValue(self.rho_f * array(self.velocity))
        if self.gravity is not None:
            self._buoyancy()

    def _buoyancy(self):
        """The body force (rho - rho_ref) g, balanced face by face. On each interior face the
        hydrostatic pressure step between its cells' centres, dp_f = (rho_f - rho_ref) g . (x_2 -
        x_1), over their distance d_f, is beta_f: what FiPy's face gradient (p_2 - p_1) / d_f along
        the normal n_f reads of a hydrostatic pressure; b_f = beta_f n_f, 0 on the boundary (where p
        has no normal gradient). In each cell, the reconstruction FiPy's Gauss gradient makes of
        those face steps (its face value p_1 + a_f (p_2 - p_1), a_f the face-to-cell distance
        ratio): B_c = (1 / V) sum_f w_f dp_f n_f A_f, w_f = a_f for the first cell, 1 - a_f for the
        second. A pressure with these face steps (a stratified gas at rest) then has cell gradients
        B_c exactly, so the momentum equations and the Rhie-Chow face velocities (which take grad p
        - B at the cells and at the faces alike) leave it at rest: exactly on the rectangular grid;
        on triangles up to the steps' failure to sum to zero around a loop (second order); without
        it a stratified box ran to 2 m/s (observed)."""
        from .arrays import face_cells
        mesh = self.mesh
        normals, area = array(mesh.faceNormals), array(mesh._faceAreas)
        first, second = face_cells(mesh)
        inner = second >= 0
        centres = array(mesh.cellCenters)
        rho_ref = float(np.average(self.rho, weights=array(mesh.cellVolumes)))
        step = np.zeros(mesh.numberOfFaces)
        step[inner] = (self.rho_f[inner] - rho_ref) * (self.gravity @ (centres[:, second[inner]] - centres[:, first[inner]]))
        distance = array(mesh._cellDistances)
        self.body_face.setValue(np.where(inner, step / np.where(inner, distance, 1.0), 0.0) * normals)
        ratio = array(mesh._faceToCellDistanceRatio)
        cell = np.zeros((2, mesh.numberOfCells))
        for d in range(2):
            np.add.at(cell[d], first, ratio * step * area * normals[d])
            np.add.at(cell[d], second[inner], ((1.0 - ratio) * step * area * normals[d])[inner])
        self.body_cell.setValue(cell / array(mesh.cellVolumes))

    def _momentum_equations(self):
        """The u and v equations with the current viscosity (made anew where it changes: FiPy's
        power-law weights keep the Peclet numbers of their first build otherwise)."""
        from fipy import DiffusionTerm, ImplicitSourceTerm, PowerLawConvectionTerm
        grad_p = self.p.grad
        sink = ImplicitSourceTerm(coeff=self.out_mass.divergence)
        if self.rho is None:
            nu = self.nu if self.turbulence is None else self.nu_face
            self.eq_u = DiffusionTerm(coeff=nu) - PowerLawConvectionTerm(coeff=self.velocity) - sink - grad_p.dot([1.0, 0.0])
            self.eq_v = DiffusionTerm(coeff=nu) - PowerLawConvectionTerm(coeff=self.velocity) - sink - grad_p.dot([0.0, 1.0])
            return
        from .arrays import face_mean
        mu = face_mean(self.mesh, self.mu)
        if self.turbulence is not None:                # nu_face: nu + nu_t (the walls': the wall functions')
            mu = mu + self.rho_f * (array(self.nu_face) - self.nu)
        self.mu_face.setValue(mu)
        force = grad_p if self.gravity is None else grad_p - self.body_cell
        self.eq_u = DiffusionTerm(coeff=self.mu_face) - PowerLawConvectionTerm(coeff=self.flux) - sink - force.dot([1.0, 0.0])
        self.eq_v = DiffusionTerm(coeff=self.mu_face) - PowerLawConvectionTerm(coeff=self.flux) - sink - force.dot([0.0, 1.0])

    def iterate(self):
        """One SIMPLE iteration (and one sweep of the turbulence model, if any); returns the
        largest change of a cell velocity over it [m/s]."""
        from fipy.variables.faceGradVariable import _FaceGradVariable
        mesh = self.mesh
        before = np.vstack([array(self.u), array(self.v)]).copy()
        if self.turbulence is not None:
            self.nu_face.setValue(self.turbulence.face_viscosity(self.u, self.v))
        if self.turbulence is not None or self.rho is not None:
            self._momentum_equations()
        rho_f = 1.0 if self.rho is None else self.rho_f
        self.eq_u.cacheMatrix()
        self.eq_u.sweep(var=self.u, underRelaxation=self.alpha_u)
        self.eq_v.sweep(var=self.v, underRelaxation=self.alpha_u)
        self.ap.setValue(-np.asarray(self.eq_u.matrix.takeDiagonal()))
        volume_f = self.volume.arithmeticFaceValue
        ap_f = self.ap.arithmeticFaceValue
        grad = self.p.grad
        face_grad = _FaceGradVariable(self.p)
        face = np.empty((2, mesh.numberOfFaces))
        for d, var in enumerate((self.u, self.v)):
            face[d] = array(var.arithmeticFaceValue + volume_f / ap_f * (grad[d].arithmeticFaceValue - face_grad[d]))
            if self.gravity is not None:               # grad p - B at the cells and at the faces alike
                face[d] -= array(volume_f / ap_f * (self.body_cell[d].arithmeticFaceValue - self.body_face[d]))
        face[:, self.closed] = self.wall_velocity[:, self.closed]
        normals, area = array(mesh.faceNormals), array(mesh._faceAreas)
        if self.outlet.any():              # Patankar's outflow: the cells' velocity, scaled to the inflow
            cell = face_cells(mesh)[0][self.outlet]
            uc = np.vstack([array(self.u)[cell], array(self.v)[cell]])
            out_n = np.maximum((uc * normals[:, self.outlet]).sum(axis=0), 1e-12)
            inflow = -(np.where(self.closed, rho_f * (face * normals).sum(axis=0), 0.0) * area).sum()
            scale = inflow / (np.where(self.outlet, rho_f, 0.0)[self.outlet] * out_n * area[self.outlet]).sum()
            face[:, self.outlet] = out_n * scale * normals[:, self.outlet]
        self._set_velocity(face, rho_f)
        outflow = np.where(self.outlet, np.maximum((face * normals).sum(axis=0), 0.0), 0.0)
        self.out_flux.setValue(outflow * normals)
        if self.rho is not None:
            self.out_mass.setValue(rho_f * outflow * normals)
        self.eq_p.sweep(var=self.p_corr)
        corr = _FaceGradVariable(self.p_corr)
        fixed = array(self.velocity).copy()
        new = fixed - array(volume_f / ap_f) * array(corr)
        new[:, self.exterior] = fixed[:, self.exterior]
        self._set_velocity(new, rho_f)
        self.p.setValue(self.p.value + self.alpha_p * self.p_corr.value)
        g = self.p_corr.grad
        self.u.setValue(self.u.value - array(g[0]) / array(self.ap) * array(mesh.cellVolumes))
        self.v.setValue(self.v.value - array(g[1]) / array(self.ap) * array(mesh.cellVolumes))
        if self.turbulence is not None:
            self.turbulence.update(self.u, self.v, self.velocity, self.out_flux.divergence)
        return float(np.abs(np.vstack([array(self.u), array(self.v)]) - before).max())

    def _set_velocity(self, face, rho_f):
        """The face velocity and, with a density, the mass flux rho_f u that convects."""
        self.velocity.setValue(face)
        if self.rho is not None:
            self.flux.setValue(rho_f * face)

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
            scale = given if given > 0.0 else np.abs(np.vstack([array(self.u), array(self.v)])).max()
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

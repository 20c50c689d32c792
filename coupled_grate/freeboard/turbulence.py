"""Two-equation turbulence models with wall functions for the SIMPLE flow (navier_stokes.py):
the standard k-epsilon model and Menter's k-omega SST.

k-epsilon, Launder & Spalding (1974), Comput. Methods Appl. Mech. Eng. 3:269:

    div(u k)   = div((nu + nu_t / sigma_k) grad k)   + P_k - eps
    div(u eps) = div((nu + nu_t / sigma_e) grad eps) + (C1 P_k - C2 eps) eps / k
    nu_t = C_mu k^2 / eps,   P_k = nu_t S^2,   S^2 = 2 u_x^2 + 2 v_y^2 + (u_y + v_x)^2
    C_mu 0.09, C1 1.44, C2 1.92, sigma_k 1.0, sigma_e 1.3.

k-omega SST, Menter, Kuntz & Langtry (2003), "Ten years of industrial experience with the SST
turbulence model", Turbulence, Heat and Mass Transfer 4:625 (their eqs. 1-4 and constants):

    div(u k)     = div((nu + sigma_k nu_t) grad k) + min(P_k, 10 beta* k omega) - beta* k omega
    div(u omega) = div((nu + sigma_w nu_t) grad omega) + alpha S^2 - beta omega^2
                   + 2 (1 - F1) sigma_w2 grad k . grad omega / omega
    nu_t = a1 k / max(a1 omega, S F2),   P_k = nu_t S^2,
    F1 = tanh(arg1^4), arg1 = min(max(sqrt(k) / (beta* omega d), 500 nu / (d^2 omega)), 4 sigma_w2 k / (CD d^2)),
    CD = max(2 sigma_w2 grad k . grad omega / omega, 1e-10),
    F2 = tanh(arg2^2), arg2 = max(2 sqrt(k) / (beta* omega d), 500 nu / (d^2 omega)),
    phi = F1 phi1 + (1 - F1) phi2 for alpha, beta, sigma_k, sigma_w:
    alpha 5/9, 0.44; beta 3/40, 0.0828; sigma_k 0.85, 1; sigma_w 0.5, 0.856; beta* 0.09, a1 0.31;
d is the distance to the nearest wall. Where SST departs from k-epsilon in separated flow is its
limiter of nu_t (Bradshaw's assumption: shear stress a1 k in a boundary layer), which keeps the
shear layer behind a step from over-mixing and lets it reattach later (the backward-facing step,
benchmarks/backward_step.py).

Why both: k-epsilon is the industry's furnace model and the one most furnace studies report;
SST predicts separation and reattachment better. Neither resolves the viscous sublayer here: a
furnace mesh has centimetre cells, so both take the same wall functions (below); for SST the
wall cell's omega blends the sublayer's and the log layer's values, Menter's automatic wall
treatment (same paper), so that it holds at any y+ of the wall cell.

Walls (the standard wall functions, Launder & Spalding): in each wall cell, at distance y_p from
the wall with tangential speed U_p, y* = C_mu^0.25 k^0.5 y_p / nu and
    tau_w / rho = kappa C_mu^0.25 k^0.5 U_p / ln(E y*)      (y* >= 11.225; nu U_p / y_p below)
enters the momentum equations as the wall face's viscosity tau_w y_p / (rho U_p); the production
in the wall cell is tau_w / rho times the log law's gradient C_mu^0.25 k^0.5 / (kappa y_p), and
the second variable there is held at its log-law value: eps = C_mu^0.75 k^1.5 / (kappa y_p), omega
= sqrt(omega_log^2 + omega_vis^2) with omega_log = k^0.5 / (C_mu^0.25 kappa y_p), omega_vis =
6 nu / (beta1 y_p^2); k has no flux through the wall. Inflow faces bring their given values;
outlets carry them out (an implicit sink, as the momentum). The k-epsilon production is limited to
10 eps, the SST's to 10 beta* k omega (Menter's limiter: without it the stagnation and start-up
shear make k grow by orders of magnitude in one iteration, observed). The sources are split so
that the variables stay positive (gains explicit, sinks implicit with an M-matrix convection
scheme); a non-positive value is an error, not clipped.
"""
from __future__ import annotations

import numpy as np

from .arrays import array, face_cells, face_distance, face_mean
from .wall_heat import E_LOG, KAPPA, Y_PLUS_SUBLAYER as Y_STAR_SUBLAYER

C_MU, C1, C2, SIGMA_K, SIGMA_E = 0.09, 1.44, 1.92, 1.0, 1.3
BIG = 1e30                                  # holds the second variable in the wall cells
LIMIT = 10.0                                # production limiter: P_k <= 10 x the dissipation (Menter 1994)
SST_1 = dict(alpha=5.0 / 9.0, beta=0.075, sigma_k=0.85, sigma_w=0.5)     # the inner (k-omega) set
SST_2 = dict(alpha=0.44, beta=0.0828, sigma_k=1.0, sigma_w=0.856)        # the outer (k-epsilon) set
A1 = 0.31


def strain_rate_squared(gradients):
    """S^2 = 2 S_ij S_ij = 2 u_x^2 + 2 v_y^2 + (u_y + v_x)^2 per cell [1/s2] of the velocity
    gradients (grad u, grad v), (2, n_cells) each [1/s]."""
    gu, gv = gradients
    return 2.0 * gu[0] ** 2 + 2.0 * gv[1] ** 2 + (gu[1] + gv[0]) ** 2


def wall_distance(mesh, faces):
    """Distance [m] from every cell centre to the nearest of the wall `faces` (2-D: segments)."""
    centres = array(mesh.cellCenters)
    d = np.full(mesh.numberOfCells, np.inf)
    if not len(faces):
        return d
    mid, normal = array(mesh.faceCenters)[:, faces], array(mesh.faceNormals)[:, faces]
    half = 0.5 * array(mesh._faceAreas)[faces]
    tangent = np.array([-normal[1], normal[0]])
    for f in range(len(faces)):                     # a loop over the wall faces, vectorised over the cells
        gap = centres - mid[:, f:f + 1]
        along = np.clip((gap * tangent[:, f:f + 1]).sum(axis=0), -half[f], half[f])
        d = np.minimum(d, np.hypot(gap[0] - along * tangent[0, f], gap[1] - along * tangent[1, f]))
    return d


class _WallFunctionModel:
    """What both models share: k [m2/s2] and a second variable on `mesh` with laminar nu [m2/s];
    inlet: face mask with their inflow values (arrays over the faces or scalars); walls: face mask
    of the no-slip walls (wall functions); relaxation of both per iteration. k and the second
    variable are arrays over the cells."""

    second = ""                                     # the second variable's name

    def __init__(self, mesh, nu, inlet, k_in, second_in, walls, relaxation=0.6):
        from .finite_volume import FiniteVolume
        self.mesh, self.nu, self.alpha = mesh, float(nu), float(relaxation)
        self.fv = FiniteVolume(mesh)
        self.inlet = inlet = array(inlet).astype(bool)
        self.set_inflow(k_in, second_in)
        self.k = np.full(mesh.numberOfCells, self._k_in[inlet].mean())
        setattr(self, self.second, np.full(mesh.numberOfCells, self._second_in[inlet].mean()))
        self.wall_faces = np.flatnonzero(array(walls).astype(bool))
        self.wall_cells = face_cells(mesh)[0][self.wall_faces]
        self.y_p = face_distance(mesh, self.wall_faces)
        self.wall_normals = array(mesh.faceNormals)[:, self.wall_faces]
        self.wall_mask = np.zeros(mesh.numberOfFaces, bool)
        self.wall_mask[self.wall_faces] = True
        count = np.bincount(self.wall_cells, minlength=mesh.numberOfCells).astype(float)
        self.walled, self.wall_count = count > 0, np.maximum(count, 1.0)

    def set_inflow(self, k_in, second_in):
        """The inflow values of k and the second variable on the inlet faces (set anew: a warm start)."""
        nf = self.mesh.numberOfFaces
        k_in = np.broadcast_to(np.asarray(k_in, float), (nf,))
        second_in = np.broadcast_to(np.asarray(second_in, float), (nf,))
        if np.any(k_in[self.inlet] <= 0.0) or np.any(second_in[self.inlet] <= 0.0):
            raise ValueError(f"{self.name}: the inflow's k and {self.second} must be > 0")
        self._k_in, self._second_in = k_in.copy(), second_in.copy()

    def fixed(self, name):
        """The inflow's values of k or the second variable (faces fixed, values)."""
        return self.inlet, self._k_in if name == "k" else self._second_in

    def _wall(self, u, v):
        """Per wall face: (tau_w / rho [m2/s2], tangential speed U_p [m/s], k^0.5 C_mu^0.25 [m/s])."""
        c = self.wall_cells
        vel = np.vstack([u[c], v[c]])
        normal = vel - (vel * self.wall_normals).sum(axis=0) * self.wall_normals
        U = np.hypot(*normal)
        u_k = C_MU ** 0.25 * np.sqrt(self.k[c])
        y_star = u_k * self.y_p / self.nu
        log = np.log(np.maximum(E_LOG * y_star, 1.0 + 1e-12))
        tau = np.where(y_star >= Y_STAR_SUBLAYER, KAPPA * u_k * U / log, self.nu * U / self.y_p)
        return tau, U, u_k

    def _per_wall_cell(self, per_face):
        """A wall-face quantity on the cells: the mean over each cell's wall faces (a corner cell
        has two), 0 elsewhere."""
        out = np.zeros(self.mesh.numberOfCells)
        np.add.at(out, self.wall_cells, per_face)
        return out / self.wall_count

    def _production(self, S2, nu_t, u, v, limit):
        """P_k [m2/s3]: min(nu_t S^2, limit) in the flow, the wall function's in the wall cells."""
        tau, _, u_k = self._wall(u, v)
        P = np.minimum(nu_t * S2, limit)
        return np.where(self.walled, self._per_wall_cell(tau * u_k / (KAPPA * self.y_p)), P)

    def restored(self, gradients):
        """After k and the second variable were set from a checkpoint: what the last sweep left
        besides them, from the velocity gradients (the SST's strain rate; nothing for k-epsilon)."""

    def face_viscosity(self, u, v):
        """nu + nu_t on every face (the mean of its cells'), the wall faces' by the wall function
        tau_w y_p / (rho U_p) (nu where U_p = 0): the momentum equations' coefficient [m2/s]."""
        face = face_mean(self.mesh, self.nu + self.nu_t())
        tau, U, _ = self._wall(u, v)
        with np.errstate(divide="ignore", invalid="ignore"):
            face[self.wall_faces] = np.where(U > 0.0, tau * self.y_p / U, self.nu)
        return face

    def _diffusivity(self, per_cell):
        """nu + per_cell (a cell field, averaged to the faces) on the faces; 0 on the walls."""
        return np.where(self.wall_mask, 0.0, self.nu + face_mean(self.mesh, per_cell))

    def _split_divergence(self, velocity):
        """(div u)- per cell, an implicit gain, and (div u)+, the explicit loss: convection less phi
        div u, bounded while the flow is not yet conservative."""
        div = self.fv.divergence(velocity)
        return np.minimum(div, 0.0), np.maximum(div, 0.0)

    def _sweep(self, name, gamma, source, sink, velocity, outflow_sink, div_in):
        """One relaxed sweep of div(u var) - var div u = div(gamma grad var) + source - sink var
        for the variable `name`, carried out through the outlet (the implicit outflow_sink), with
        the implicit gain div_in <= 0 of `_split_divergence`; RuntimeError if it is not positive
        afterwards."""
        fv = self.fv
        L, b = fv.equation(gamma, velocity, sink + outflow_sink - div_in, source, self.fixed(name))
        value = fv.solve(L, b, getattr(self, name), self.alpha)[0]
        if not np.all(value > 0.0) or not np.all(np.isfinite(value)):
            raise RuntimeError(f"{self.name}: {name} not positive in {int(np.sum(~(value > 0.0)))} cells")
        setattr(self, name, value)


class KEpsilon(_WallFunctionModel):
    """The standard k-epsilon model: k [m2/s2], eps [m2/s3] (see the module docstring)."""

    name, second = "k-epsilon", "eps"

    def __init__(self, mesh, nu, inlet, k_in, eps_in, walls, relaxation=0.6):
        super().__init__(mesh, nu, inlet, k_in, eps_in, walls, relaxation)

    def nu_t(self):
        """C_mu k^2 / eps per cell [m2/s]."""
        return C_MU * self.k ** 2 / self.eps

    def update(self, u, v, gradients, velocity, outflow_sink):
        """One relaxed sweep of k, then eps, on the flow's cell velocities u, v, their gradients
        (grad u, grad v) and the face velocity (2, n_faces); outflow_sink: the outlet's implicit
        sink coefficient per cell [1/s]."""
        k, eps = self.k, self.eps
        nu_t = self.nu_t()
        P = self._production(strain_rate_squared(gradients), nu_t, u, v, LIMIT * eps)
        eps_wall = self._per_wall_cell(C_MU ** 0.75 * k[self.wall_cells] ** 1.5 / (KAPPA * self.y_p))
        div_in, div_out = self._split_divergence(velocity)
        self._sweep("k", self._diffusivity(nu_t / SIGMA_K), P + div_out * k, eps / k, velocity, outflow_sink, div_in)
        k = self.k
        self._sweep("eps", self._diffusivity(nu_t / SIGMA_E),
                    np.where(self.walled, BIG * eps_wall, C1 * P * eps / k + div_out * eps),
                    np.where(self.walled, BIG, C2 * eps / k), velocity, outflow_sink, div_in)


class KOmegaSST(_WallFunctionModel):
    """Menter's k-omega SST model (2003): k [m2/s2], omega [1/s] (see the module docstring); the
    blending functions' wall distance is to the `walls` faces."""

    name, second = "k-omega SST", "omega"

    def __init__(self, mesh, nu, inlet, k_in, omega_in, walls, relaxation=0.6):
        super().__init__(mesh, nu, inlet, k_in, omega_in, walls, relaxation)
        self.d = np.maximum(wall_distance(mesh, self.wall_faces), 1e-300)
        self.S2 = np.zeros(mesh.numberOfCells)           # the last sweep's strain rate, for nu_t
        self._blended = (None, None, None)                 # (k, omega, blending()) of the last call

    def restored(self, gradients):
        self.S2 = strain_rate_squared(gradients)

    def blending(self):
        """(F1, F2, CD_raw) per cell from k, omega and the wall distance, CD_raw = 2 sigma_w2 grad
        k . grad omega / omega; computed once for each k and omega (the sweeps replace the arrays)."""
        k, w, d, nu = self.k, self.omega, self.d, self.nu
        if self._blended[0] is k and self._blended[1] is w:
            return self._blended[2]
        fv = self.fv
        root = np.sqrt(k) / (C_MU * w * d)
        viscous = 500.0 * nu / (d ** 2 * w)
        grads = fv.gradient(k, self.fixed("k")) * fv.gradient(w, self.fixed("omega"))
        cross = 2.0 * SST_2["sigma_w"] * grads.sum(axis=0) / w
        arg1 = np.minimum(np.maximum(root, viscous), 4.0 * SST_2["sigma_w"] * k / (np.maximum(cross, 1e-10) * d ** 2))
        arg2 = np.maximum(2.0 * root, viscous)
        self._blended = (k, w, (np.tanh(arg1 ** 4), np.tanh(arg2 ** 2), cross))
        return self._blended[2]

    def nu_t(self):
        """a1 k / max(a1 omega, S F2) per cell [m2/s] (S of the last sweep; 0 before the first)."""
        F2 = self.blending()[1]
        return A1 * self.k / np.maximum(A1 * self.omega, np.sqrt(self.S2) * F2)

    def update(self, u, v, gradients, velocity, outflow_sink):
        """One relaxed sweep of k, then omega (arguments as KEpsilon.update)."""
        self.S2 = strain_rate_squared(gradients)
        k, w = self.k, self.omega
        F1, F2, cross = self.blending()
        phi = {key: F1 * SST_1[key] + (1.0 - F1) * SST_2[key] for key in SST_1}
        nu_t = A1 * k / np.maximum(A1 * w, np.sqrt(self.S2) * F2)
        P = self._production(self.S2, nu_t, u, v, LIMIT * C_MU * k * w)
        c = self.wall_cells
        y = self.y_p
        w_wall = self._per_wall_cell(np.hypot(np.sqrt(k[c]) / (C_MU ** 0.25 * KAPPA * y),
                                              6.0 * self.nu / (SST_1["beta"] * y ** 2)))
        div_in, div_out = self._split_divergence(velocity)
        self._sweep("k", self._diffusivity(phi["sigma_k"] * nu_t), P + div_out * k, C_MU * w, velocity, outflow_sink,
                    div_in)
        cross = (1.0 - F1) * cross                        # 2 (1 - F1) sigma_w2 grad k . grad omega / omega
        self._sweep("omega", self._diffusivity(phi["sigma_w"] * nu_t),
                    np.where(self.walled, BIG * w_wall, phi["alpha"] * self.S2 + np.maximum(cross, 0.0) + div_out * w),
                    np.where(self.walled, BIG, phi["beta"] * w + np.maximum(-cross, 0.0) / w), velocity, outflow_sink,
                    div_in)

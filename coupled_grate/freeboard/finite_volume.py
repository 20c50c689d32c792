"""The finite-volume operators of the SIMPLE flow and its turbulence models (navier_stokes.py,
turbulence.py), assembled with numpy and scipy on a FiPy mesh's geometry.

They are FiPy's own discretisation, reproduced term by term so that a SIMPLE iteration gives
FiPy's numbers to round-off (tests/unit/freeboard/test_finite_volume.py compares every operator
and every matrix with FiPy's): FiPy builds each term through its lazy variable graph, some 98 %
of a SIMPLE iteration's time on the lab freeboard (validation.md), where these take a few
milliseconds. What is reproduced, for a cell field phi on faces f between cells 1 and 2 (the
face's normal n from 1 to 2, outward on the boundary; area A_f, centre-to-centre distance d_f,
centre-to-face on the boundary):

- face value: phi_f = phi_1 + a_f (phi_2 - phi_1) (a_f: FiPy's face-to-cell distance ratio),
  phi_1 on a free boundary face, the fixed value on a fixed one;
- gradient (Gauss): grad phi = (1 / V) sum_f phi_f n_f A_f (the sign of n_f per side);
- face gradient: (phi_2 - phi_1) / d_f along n_f plus the mean of the two cells' gradients along
  the face (FiPy's _FaceGradVariable);
- divergence of a face vector F: (1 / V) sum_f F_f . n_f A_f;
- the steady transport equation, FiPy's DiffusionTerm(gamma) - PowerLawConvectionTerm(F) +
  ImplicitSourceTerm(-sink) + source (no non-orthogonal correction, as FiPy's DiffusionTerm):
  sum_f gamma_f A_f (phi_2 - phi_1) / d_f - sum_f G_f phi_f^pl - sink V phi + source V = 0, with
  G_f = F_f . n_f A_f and the power-law face value phi_f^pl = alpha_f phi_1 + (1 - alpha_f)
  phi_2 of Patankar (1980, eq. 5.64 as FiPy writes it; or the exponential scheme's, eq. 5.43)
  at the Peclet number G_f / (gamma_f A_f / d_f); a fixed boundary value enters the diffusion over the centre-to-face distance and
  the convection at the same weight; a free boundary face carries nothing.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .arrays import array

LARGE = 1e20                        # FiPy's Peclet number on a face with no diffusion (pure upwind)
SMALL_PECLET = 1e-3                 # FiPy's power law: |P| below this is taken as this


def exponential_weight(P):
    """alpha(P) of the exponential scheme, the exact face value of steady 1-D convection-diffusion
    (Patankar 1980, eq. 5.43; FiPy's _ExponentialConvectionTermAlpha)."""
    P = np.where(np.abs(P) < SMALL_PECLET, SMALL_PECLET, P)
    alpha = np.where(P > 101.0, (P - 1.0) / P, 0.5)
    Pmin = np.minimum(P, 102.0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        e = np.exp(Pmin)
        return np.where((np.abs(Pmin) > SMALL_PECLET) & (Pmin <= 101.0), ((Pmin - 1.0) * e + 1.0) / (Pmin * (e - 1.0)),
                        alpha)


def power_law_weight(P):
    """alpha(P): the weight of the first cell in the power-law face value (FiPy's
    _PowerLawConvectionTermAlpha)."""
    P = np.where(np.abs(P) < SMALL_PECLET, SMALL_PECLET, P)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(P > 10.0, (P - 1.0) / P, 0.5)
        t = 1.0 - P / 10.0
        alpha = np.where((P <= 10.0) & (P > SMALL_PECLET), ((P - 1.0) + t ** 5) / P, alpha)
        t = 1.0 + P / 10.0
        alpha = np.where((P < -SMALL_PECLET) & (P >= -10.0), (t ** 5 - 1.0) / P, alpha)
        alpha = np.where(P < -10.0, -1.0 / P, alpha)
    return alpha


class FiniteVolume:
    """The geometry of a FiPy mesh (a grid or gmsh triangles) as arrays, and the operators above
    on it. A fixed boundary is a pair (mask over the faces, values over the faces) or None."""

    def __init__(self, mesh):
        first, second = (np.asarray(array(i), dtype=np.intp) for i in mesh._adjacentCellIDs)
        self.n = n = mesh.numberOfCells
        self.exterior = array(mesh.exteriorFaces).astype(bool)
        self.interior = ~self.exterior
        self.first, self.second = first, second                 # second = first on the boundary
        self.normal = np.asarray(array(mesh._orientedFaceNormals), float)
        self.tangent = np.asarray(array(mesh._faceTangents1), float)
        self.area = np.asarray(array(mesh._faceAreas), float)
        self.distance = np.asarray(array(mesh._cellDistances), float)
        self.ratio = np.asarray(array(mesh._faceToCellDistanceRatio), float)
        self.volume = np.asarray(array(mesh.cellVolumes), float)
        self.projection = self.normal * self.area                # n_f A_f
        i = np.flatnonzero(self.interior)
        self._inner, self._i1, self._i2 = i, first[i], second[i]
        cells = np.arange(n)
        rows = np.concatenate([self._i1, self._i1, self._i2, self._i2, cells])
        cols = np.concatenate([self._i1, self._i2, self._i1, self._i2, cells])
        keys, self._slot = np.unique(rows * n + cols, return_inverse=True)   # CSR order: by row, then column
        self._indices = (keys % n).astype(np.int32)
        self._indptr = np.concatenate([[0], np.cumsum(np.bincount(keys // n, minlength=n))]).astype(np.int32)
        self._nnz = len(keys)

    # --- fields -------------------------------------------------------------------------------------

    def face_value(self, phi, fixed=None):
        """phi on every face [its unit]: the arithmetic mean by the distance ratio, the cell's on a
        free boundary face, the fixed value on a fixed one."""
        phi = np.asarray(phi, float)
        value = (phi[self.second] - phi[self.first]) * self.ratio + phi[self.first]
        if fixed is not None:
            value = np.where(fixed[0], fixed[1], value)
        return value

    def harmonic_face_value(self, phi):
        """The harmonic mean of a positive cell field on every face, weighted as face_value (FiPy's
        harmonicFaceValue): phi_1 phi_2 / (phi_1 + a_f (phi_2 - phi_1)), the cell's on the boundary,
        0 where the two cells' values differ in sign."""
        phi = np.broadcast_to(np.asarray(phi, float), (self.n,))
        p1, p2 = phi[self.first], phi[self.second]
        mean = (p2 - p1) * self.ratio + p1
        with np.errstate(divide="ignore", invalid="ignore"):
            value = np.where(np.abs(mean) > 1e-20, p1 * p2 / np.where(mean == 0.0, 1e-20, mean), 0.0)
        return np.where(p1 * p2 >= 0.0, value, 0.0)

    def _sum_over_faces(self, per_face):
        """sum_f per_face (+ for the first cell, - for the second) per cell, over every face."""
        out = np.bincount(self.first, per_face, self.n)
        return out - np.bincount(self._i2, per_face[self._inner], self.n)

    def divergence(self, face_vector):
        """(1 / V) sum_f F_f . n_f A_f per cell [F's unit / m] of a face vector (2, n_faces)."""
        return self._sum_over_faces((np.asarray(face_vector) * self.projection).sum(axis=0)) / self.volume

    def gradient(self, phi, fixed=None):
        """Gauss's gradient (2, n_cells) [phi's unit / m] from the face values."""
        f = self.face_value(phi, fixed)
        return np.vstack([self._sum_over_faces(f * self.projection[d]) for d in range(2)]) / self.volume

    def face_gradient(self, phi, fixed=None, gradient=None):
        """The gradient on every face (2, n_faces): the normal part from the two cells (a fixed
        value's on the boundary, zero on a free boundary face), the tangential part the mean of the
        cells' gradients (given, or computed)."""
        phi = np.asarray(phi, float)
        g = self.gradient(phi, fixed) if gradient is None else gradient
        other = np.where(self.exterior, self.face_value(phi, fixed), phi[self.second])
        normal = (other - phi[self.first]) / self.distance
        t = self.tangent
        along = 0.5 * ((t * g[:, self.first]).sum(axis=0) + (t * g[:, self.second]).sum(axis=0))
        return self.normal * normal + t * along

    # --- the transport equation ---------------------------------------------------------------------

    def equation(self, gamma, flux=None, sink=None, source=None, fixed=None, scheme="power_law"):
        """The matrix L (CSR, n x n) and right side b of L phi = b for
        div(gamma grad phi) - div(F phi) - sink phi + source = 0 as FiPy assembles it (the module
        docstring): gamma (faces) [m2/s or kg/(m s)], F (2, n_faces) the convecting velocity or
        mass flux, sink >= 0 and source per cell, fixed the boundary values; scheme 'power_law' or
        'exponential'."""
        gamma = np.broadcast_to(np.asarray(gamma, float), self.area.shape)
        D = gamma * self.area / self.distance                    # FiPy's diffusion coefficient per face
        diag = np.zeros(self.n)
        b = np.zeros(self.n)
        i = self._inner
        entries = [-D[i], D[i], D[i], -D[i]]                     # (1,1), (1,2), (2,1), (2,2)
        if fixed is not None:
            mask, value = fixed[0] & self.exterior, np.where(fixed[0], fixed[1], 0.0)
            diag -= np.bincount(self.first, np.where(mask, D, 0.0), self.n)
            b -= np.bincount(self.first, np.where(mask, D * value, 0.0), self.n)
        if flux is not None:
            G = (np.asarray(flux, float) * self.projection).sum(axis=0)
            with np.errstate(divide="ignore", invalid="ignore"):
                large = np.where(G > 0.0, LARGE, -LARGE)         # a face without diffusion: upwind
                P = np.where(D == 0.0, large, G / np.where(D == 0.0, 1.0, D))
            alpha = (power_law_weight if scheme == "power_law" else exponential_weight)(P)
            entries[0] = entries[0] - G[i] * alpha[i]
            entries[1] = entries[1] - G[i] * (1.0 - alpha[i])
            entries[2] = entries[2] + G[i] * alpha[i]
            entries[3] = entries[3] + G[i] * (1.0 - alpha[i])
            if fixed is not None:
                diag -= np.bincount(self.first, np.where(mask, G * alpha, 0.0), self.n)
                b += np.bincount(self.first, np.where(mask, (1.0 - alpha) * G * value, 0.0), self.n)
        if sink is not None:
            diag -= np.asarray(sink, float) * self.volume
        if source is not None:
            b -= np.asarray(source, float) * self.volume
        data = np.bincount(self._slot, np.concatenate(entries + [diag]), self._nnz)
        return sp.csr_matrix((data, self._indices, self._indptr), shape=(self.n, self.n)), b

    @staticmethod
    def solve(L, b, phi, relaxation=None):
        """phi from L phi = b, under-relaxed as FiPy relaxes: the diagonal over relaxation and
        (1 - relaxation) diag / relaxation phi_old added to b. b and phi (n,) or, for several
        right sides with one matrix (u and v), (k, n). Returns (phi, the diagonal solved with).
        A direct solve (SuperLU) of the system scaled by its largest diagonal, as FiPy's
        LinearLUSolver, with one step of iterative refinement; the columns ordered by minimum
        degree on A^T + A (the matrices are structurally symmetric: 0.58 of COLAMD's fill-in,
        0.66-0.7 of its time at 5,000 and 20,000 cells, measured)."""
        diag = L.diagonal()
        b = np.asarray(b, float)
        if relaxation is not None:
            diag = diag / relaxation
            L = L.copy()
            L.setdiag(diag)
            b = b + (1.0 - relaxation) * diag * np.asarray(phi, float)
        scale = 1.0 / np.abs(diag).max()
        A = (L * scale).tocsc()
        lu = splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=1.0, relax=1, panel_size=10)
        rhs = (b * scale).T
        x = lu.solve(rhs)
        x = x - lu.solve(A @ x - rhs)
        return x.T, diag

"""Radiation in the freeboard: the P1 approximation for a gray, absorbing-emitting, non-scattering
gas on a FiPy mesh (Modest, Radiative Heat Transfer, 3rd ed., section 16.5), its diffusion
equation assembled and solved by finite_volume.py.

    -div( grad G / (3 kappa) ) + kappa G = 4 kappa sigma T^4          (incident radiation G [W/m2])
    q = -grad G / (3 kappa),   div q = kappa (4 sigma T^4 - G)         (flux [W/m2], source [W/m3])
Walls (Marshak's condition): n . q = eps / (2 (2 - eps)) (G - 4 sigma T_w^4) on the wall, n out of
the gas. Faces on no wall are symmetry planes (n . q = 0). A boundary cell P with wall face f at
distance d from its centre exchanges, exactly for the finite volume (the face value eliminated),
    A_f n . q_f = A_f (G_P - 4 sigma T_w^4) / (1 / a + 3 kappa_P d),  a = eps / (2 (2 - eps)),
written as an implicit sink and an explicit source of cell P. kappa [1/m], T [K].
"""
from __future__ import annotations

import numpy as np

from .arrays import array, face_cells, face_distance
from .finite_volume import FiniteVolume

SIGMA = 5.670374419e-8                    # W/(m2 K4)


class P1:
    """P1 radiation on a FiPy mesh; walls: {name: (face mask (n_faces,), T_w [K], emissivity)}."""

    def __init__(self, mesh, walls: dict):
        self.mesh = mesh
        exterior = array(mesh.exteriorFaces).astype(bool)
        self.walls = {}
        for name, (mask, T_w, eps) in walls.items():
            mask = array(mask).astype(bool)
            if np.any(mask & ~exterior):
                raise ValueError(f"radiation wall {name!r}: faces that are not on the boundary")
            if not 0.0 < eps <= 1.0:
                raise ValueError(f"radiation wall {name!r}: emissivity {eps}, allowed 0 < eps <= 1")
            self.walls[name] = (np.flatnonzero(mask), np.broadcast_to(np.asarray(T_w, float), mask.sum()).copy(),
                                float(eps))
        self.cell_of_face = face_cells(mesh)[0]
        self.distance = face_distance(mesh)                            # cell centre to face, along n
        self.area = array(mesh._faceAreas)
        self.volume = array(mesh.cellVolumes)
        self.fv = FiniteVolume(mesh)

    def solve(self, kappa, T):
        """(G (cells) [W/m2], {wall: n . q on its faces [W/m2], out of the gas}, div q (cells) [W/m3])
        for kappa (cells) [1/m] and T (cells) [K]. ValueError for kappa <= 0. Also sets
        `self_absorbed` (cells): the share of a cell's own emission its G takes back with its
        neighbours held, kappa V / (the matrix's diagonal) (0 thin, -> 1 thick)."""
        kappa = np.broadcast_to(np.asarray(kappa, float), self.volume.shape)
        T = np.broadcast_to(np.asarray(T, float), self.volume.shape)
        if np.any(kappa <= 0.0) or not np.all(np.isfinite(kappa)):
            raise ValueError("P1 radiation: the absorption coefficient must be finite and > 0 in every cell")
        fv = self.fv
        # 1 / (3 kappa) of two half cells in series: the harmonic mean of 1 / (3 kappa), i.e. 1 / (3
        # times the arithmetic mean of kappa) (second order where kappa jumps); 0 on the boundary,
        # where the walls enter as sources below
        gamma = np.where(fv.exterior, 0.0, 1.0 / (3.0 * fv.face_value(kappa)))
        sink, source = np.zeros_like(self.volume), np.zeros_like(self.volume)
        conductance = {}
        for name, (faces, T_w, eps) in self.walls.items():
            a = eps / (2.0 * (2.0 - eps))
            cells = self.cell_of_face[faces]
            c = 1.0 / (1.0 / a + 3.0 * kappa[cells] * self.distance[faces])       # W/m2 per W/m2 of G
            np.add.at(sink, cells, c * self.area[faces] / self.volume[cells])
            np.add.at(source, cells, c * self.area[faces] / self.volume[cells] * 4.0 * SIGMA * T_w ** 4)
            conductance[name] = c
        L, b = fv.equation(gamma, sink=kappa + sink, source=4.0 * kappa * SIGMA * T ** 4 + source)
        g, diag = fv.solve(L, b, 4.0 * SIGMA * T ** 4)
        self.self_absorbed = kappa * self.volume / np.abs(diag)
        flux = {name: conductance[name] * (g[self.cell_of_face[faces]] - 4.0 * SIGMA * T_w ** 4)
                for name, (faces, T_w, eps) in self.walls.items()}
        return g, flux, kappa * (4.0 * SIGMA * T ** 4 - g)

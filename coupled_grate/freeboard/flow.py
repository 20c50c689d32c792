"""The `potential` flow of the freeboard: a velocity u = grad(phi) whose face fluxes carry exactly
the prescribed inflows (bed segments, nozzles) to the outlet.

    div grad phi = 0,   n . grad phi = -v_in on inlet faces (v_in [m/s] into the gas),
    phi = 0 on the outlet, n . grad phi = 0 on every other exterior face.
Solved by a direct sparse LU, so the discrete Laplacian's residual, the net face flux of every
cell, is round-off: the flux field is discretely divergence-free and the outlet takes exactly the
sum of the inflows. The face velocity (FiPy's face gradient of phi) is what the transport's
convection terms take; on orthogonal meshes its normal component is the flux the Laplacian used.
Irrotational: no jets' penetration or recirculation (the `navier_stokes` option is for that).
"""
from __future__ import annotations

import numpy as np

from .arrays import array, face_cells


class PotentialFlow:
    """inflow: (n_faces,) normal speed into the gas [m/s] (0 off the inlets); outlet: face mask."""

    def __init__(self, mesh, inflow, outlet):
        from fipy import CellVariable, DiffusionTerm
        from fipy.solvers.scipy import LinearLUSolver
        inflow = np.asarray(inflow, float)
        outlet = array(outlet).astype(bool)
        exterior = array(mesh.exteriorFaces).astype(bool)
        if inflow.shape != (mesh.numberOfFaces,):
            raise ValueError(f"potential flow: inflow has shape {inflow.shape}, the mesh {mesh.numberOfFaces} faces")
        if np.any((inflow != 0.0) & ~exterior) or np.any(outlet & ~exterior):
            raise ValueError("potential flow: inlets and outlet must be exterior faces")
        if np.any((inflow != 0.0) & outlet):
            raise ValueError("potential flow: a face cannot be both an inlet and the outlet")
        if not outlet.any():
            raise ValueError("potential flow: no outlet face (the gas would have nowhere to go)")
        self.mesh = mesh
        phi = CellVariable(mesh=mesh, value=0.0)
        normals = array(mesh.faceNormals)
        inlet = inflow != 0.0
        phi.faceGrad.constrain(-inflow * normals, where=inlet)
        phi.constrain(0.0, where=outlet)
        DiffusionTerm(coeff=1.0).solve(var=phi, solver=LinearLUSolver(tolerance=1e-15, iterations=1))
        self.phi = phi
        self.velocity = phi.faceGrad                   # a FiPy face vector [m/s]
        self.area = array(mesh._faceAreas)
        self.normals = normals

    def face_flux(self):
        """u . n A on every face [m2/s per m of depth], n FiPy's face normal."""
        return (array(self.velocity) * self.normals).sum(axis=0) * self.area

    def cell_net_outflow(self):
        """Net volume outflow of every cell [m2/s]: zero to round-off."""
        m = self.mesh
        flux = self.face_flux()
        first, second = face_cells(m)
        net = np.zeros(m.numberOfCells)
        np.add.at(net, first, flux)                    # the normal points from the first cell out
        inner = second >= 0
        np.add.at(net, second[inner], -flux[inner])
        return net

"""One transport equation of a SIMPLE iteration (a momentum equation: diffusion, power-law
convection, a sink, a source, fixed boundary values, under-relaxation 0.7) built and solved by
FiPy's terms, as navier_stokes.py did until 2026-12-22, and by finite_volume.py, which SIMPLE and
the turbulence models use now, on the same random fields, in the same sitting: milliseconds per
equation and their ratio, per mesh, and the largest difference of the solutions (FiPy told to solve
exactly: by default it stops at a residual of 1e-5 of the right side).

    python benchmarks/finite_volume.py [--meshes 10x20 20x40 50x100 100x200] [--repeat 5]
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def best_of(repeat, f):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    import fipy

    from coupled_grate.freeboard.arrays import array
    from coupled_grate.freeboard.finite_volume import FiniteVolume
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--meshes", nargs="+", default=["10x20", "20x40", "50x100", "100x200"])
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    print(f"{'mesh':>8s} {'cells':>6s} {'FiPy [ms]':>10s} {'numpy [ms]':>10s} {'ratio':>6s} {'difference':>10s}")
    for mesh_name in a.meshes:
        nx, ny = map(int, mesh_name.split("x"))
        mesh = fipy.Grid2D(nx=nx, ny=ny, dx=0.5 / nx, dy=1.0 / ny)
        rng = np.random.default_rng(0)
        nf, n = mesh.numberOfFaces, mesh.numberOfCells
        fixed = (array(mesh.exteriorFaces).astype(bool) & (rng.random(nf) < 0.8), rng.normal(size=nf))
        gamma, flux = np.abs(rng.normal(size=nf)) * 1e-3, rng.normal(size=(2, nf))
        sink, source, phi0 = np.abs(rng.normal(size=n)), rng.normal(size=n), rng.normal(size=n)
        var = fipy.CellVariable(mesh=mesh, value=phi0)
        var.constrain(fipy.FaceVariable(mesh=mesh, value=fixed[1]), where=fixed[0])
        coefficients = (fipy.FaceVariable(mesh=mesh, value=gamma), fipy.FaceVariable(mesh=mesh, rank=1, value=flux),
                        fipy.CellVariable(mesh=mesh, value=sink), fipy.CellVariable(mesh=mesh, value=source))
        solver = fipy.LinearLUSolver(tolerance=1e-14)

        def by_fipy():                 # the terms made anew, as each SIMPLE iteration made them
            var.setValue(phi0)
            g, f, s, q = coefficients
            eq = fipy.DiffusionTerm(coeff=g) - fipy.PowerLawConvectionTerm(coeff=f) - fipy.ImplicitSourceTerm(coeff=s) + q
            eq.sweep(var=var, underRelaxation=0.7, solver=solver)
            return np.array(var.value)

        fv = FiniteVolume(mesh)

        def by_numpy():
            L, b = fv.equation(gamma, flux, sink, source, fixed)
            return fv.solve(L, b, phi0, 0.7)[0]

        t_fipy, x_fipy = best_of(a.repeat, by_fipy)
        t_numpy, x_numpy = best_of(a.repeat, by_numpy)
        diff = np.abs(x_numpy - x_fipy).max() / np.abs(x_fipy).max()
        print(f"{mesh_name:>8s} {n:6d} {1e3 * t_fipy:10.2f} {1e3 * t_numpy:10.2f} {t_fipy / t_numpy:6.1f} {diff:10.1e}",
              flush=True)


if __name__ == "__main__":
    main()

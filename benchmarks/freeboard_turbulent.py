"""The lab freeboard (freeboard_lab_pellets) on the potential flow and on the SIMPLE flow with a
turbulence model (k-epsilon, k-omega SST), side by side: exit T, CO, hydrocarbons and O2 per mesh
(the mesh convergence of each), the wall time split between the flow solve and the march
(species, enthalpy, radiation; with SIMPLE the flow follows the gas's density, iterated with
it), and a figure of T and CO with the velocity on the finest mesh
(the potential flow and the first turbulence model).

    python benchmarks/freeboard_turbulent.py [--meshes 10x20 20x40] [--models k_epsilon k_omega_sst]
                                             [--nested] [--per-update 10 30] [--figure PATH]

The flow and the gas are iterated together (the default: gas.flow_iterations_per_update SIMPLE
iterations every gas.march_steps_per_update march steps); --nested runs each turbulent case a
second time by the nested scheme (the march to its steady state and SIMPLE to flow_tolerance at
every update, flow_iterations_per_update = 0), the old path, for the ratio in the same sitting.
"""
import argparse
import dataclasses
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def run(section, model, nested=False, per_update=None):
    """The steady freeboard on the potential flow (model 'potential') or on SIMPLE with `model`,
    the flow and the gas iterated together (per_update SIMPLE iterations per update, default
    the scene's) or (nested) each solved at every update."""
    from coupled_grate.freeboard.model import FreeboardModel
    s = section
    gas = s.gas
    if model != "potential":
        gas = dataclasses.replace(gas, flow="navier_stokes", turbulence=model, turbulent_viscosity=0.0,
                                  flow_tolerance=1e-4)
        if nested or per_update is not None:
            gas = dataclasses.replace(gas, flow_iterations_per_update=0 if nested else per_update)
    t0 = time.perf_counter()
    m = FreeboardModel(furnace=s.furnace, segments=s.segments, walls=s.walls, outlet=s.outlet, nozzles=s.nozzles,
                       gas=gas, radiation=s.radiation, march=s.march)
    steps, _ = m.solve_steady()
    return m, m.flow_seconds, time.perf_counter() - t0 - m.flow_seconds, m.flow_iterations, steps


def figure(pair, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(12, 6), constrained_layout=True)
    for col, (name, m) in enumerate(pair):
        g = m.grid
        x, y = (np.arange(g.nx) + 0.5) * g.dx, (np.arange(g.ny) + 0.5) * g.dy
        u, v = (c.reshape(g.ny, g.nx) for c in m.cell_velocity())
        for row, (field, label, cmap) in enumerate(((m.gas.T, "T [K]", "inferno"),
                                                    (m.gas.Y[:, m.species.index("CO")], "Y_CO", "viridis"))):
            ax = axes[2 * col + row]
            im = ax.pcolormesh(x, y, field.reshape(g.ny, g.nx), cmap=cmap, shading="auto")
            step = max(1, g.nx // 10)
            ax.quiver(x[::step], y[::step], u[::step, ::step], v[::step, ::step], color="w", scale=40)
            ax.set_title(f"{name}: {label}")
            ax.set_aspect("equal")
            fig.colorbar(im, ax=ax, shrink=0.6)
    fig.savefig(path, dpi=110)


def main():
    warnings.simplefilter("ignore", RuntimeWarning)
    p = argparse.ArgumentParser()
    p.add_argument("--meshes", nargs="+", default=["10x20", "20x40"])
    p.add_argument("--models", nargs="+", default=["k_epsilon"], choices=("k_epsilon", "k_omega_sst"))
    p.add_argument("--nested", action="store_true", help="each turbulent case by the nested scheme too (the old path)")
    p.add_argument("--per-update", nargs="+", type=int, default=[None],
                   help="SIMPLE iterations per update of the flow (gas.flow_iterations_per_update), each a case")
    p.add_argument("--figure", default=str(ROOT / "docs" / "figures" / "freeboard_turbulent_vs_potential.png"))
    a = p.parse_args()
    from tests.unit.freeboard.scenes import lab_scene
    last = None
    print(f"{'mesh':>7s} {'flow':>11s} {'exit T [K]':>10s} {'Y_CO':>9s} {'Y_CmHn':>9s} {'Y_O2':>7s} "
          f"{'flow [s]':>9s} {'(its)':>6s} {'march [s]':>9s} {'(steps)':>7s}")
    for mesh in a.meshes:
        nx, ny = map(int, mesh.split("x"))
        s = lab_scene(nx, ny, dt=0.1)
        pair = []
        cases = ([("potential", False, None)] + [(n, False, k) for n in a.models for k in a.per_update]
                 + [(n, True, None) for n in a.models if a.nested])
        for name, nested, per_update in cases:
            label = f"{name} (nested)" if nested else name if per_update is None else f"{name} {per_update}/update"
            t0 = time.perf_counter()
            try:
                m, t_flow, t_march, its, steps = run(s, name, nested, per_update)
            except RuntimeError as e:                  # a flow that does not converge: said, and the next mesh
                print(f"{mesh:>7s} {label:>11s} stopped after {time.perf_counter() - t0:.0f} s: {e}", flush=True)
                continue
            ex = m.exit_state()
            print(f"{mesh:>7s} {label:>11s} {ex['T']:10.1f} {ex['Y']['CO']:9.2e} {ex['Y']['CmHn']:9.2e} "
                  f"{ex['Y']['O2']:7.4f} {t_flow:9.1f} {its:6d} {t_march:9.1f} {steps:7d}", flush=True)
            if not nested and not any(n == name for n, _ in pair):
                pair.append((name, m))
        if len(pair) >= 2:
            last = pair[:2]
    if last is not None:
        figure(last, a.figure)
        print(f"figure: {a.figure}")


if __name__ == "__main__":
    main()

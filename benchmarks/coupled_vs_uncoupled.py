"""The coupled lab rig against its parts run alone: what the furnace's radiation does to the bed,
and what the bed's gas does to the furnace.

    python benchmarks/coupled_vs_uncoupled.py COUPLED.h5 BED.h5 FREEBOARD.h5 [FIGURE]

COUPLED.h5: `coupled-grate run` (lab_pellet_grate_coupled); BED.h5: the burning lab grate alone
under its uniform 100 kW/m2 (`coupled-grate run lab_pellet_grate_burning --set bed.model=continuum
--set time.end=3000`, records every 2 s); FREEBOARD.h5: the lab freeboard alone on its
prescribed bed-gas profile at the coupled scene's mesh and march (`coupled-grate run
freeboard_lab_pellets --set freeboard.furnace.nx=10 --set freeboard.furnace.ny=20 --set
freeboard.march.dt=0.05 --set freeboard.march.tolerance=1e-3`). Prints the bed's fronts, its
holding, the radiation it takes and the gas it gives, and the furnace's exit, each as the mean of
the last 600 s of the bed runs (the coupled run's last five records); the figure draws them along
the grate and the two furnaces' temperature fields.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _last(run, name, seconds=600.0):
    keep = run.time >= run.time[-1] - seconds - 1e-9
    return run.tasks[name][keep].mean(axis=0)


def main(coupled, bed, freeboard, figure=None):
    from coupled_grate.output.read import read_run
    c, b, f = read_run(coupled), read_run(bed), read_run(freeboard)
    cb = c.part("bed")
    xe_bed = cb.grid["x_edges"]
    w = np.diff(xe_bed) * float(cb.grid_attrs["width"])
    xe_ex = c.grid["exchange/x_edges"]
    depth = float(c.grid_attrs["freeboard/depth"])
    rows = []
    for label, run in (("coupled", cb), ("bed alone, 100 kW/m2", b)):
        held = sum(_last(run, f"{k}_mass") for k in ("moisture", "organic", "char", "ash"))
        if run is cb:                                   # the exchange's interval means (per m of depth x depth)
            gas = _last(c, "exchange/mass_flux") @ np.diff(xe_ex) * depth * 1e3
        else:                                           # the records' mean (every 2 s: many per vibration cycle)
            gas = _last(run, "gas_mass_flux") @ w * 1e3
        rows.append((label, _last(run, "x_dried"), _last(run, "x_pyrolysed"), _last(run, "x_burnt"), held, gas))
    q_c = _last(c, "exchange/q_rad_in") @ np.diff(xe_ex) * depth / 1e3
    print(f"{'bed':>22s} {'x_dried [m]':>12s} {'x_pyrolysed':>12s} {'x_burnt':>9s} {'held [kg]':>10s} {'gas [g/s]':>10s}")
    for label, *v in rows:
        print(f"{label:>22s} " + " ".join(f"{x:12.4g}" for x in v))
    print(f"radiation onto the bed: coupled {q_c:.4g} kW incident (mean of its profile "
          f"{q_c * 1e3 / (0.5 * depth) / 1e3:.3g} kW/m2), alone 100 kW/m2 ({100.0 * 0.5 * depth:.4g} kW)")
    fb_c = c.part("freeboard")
    for label, run in (("coupled", fb_c), ("freeboard alone", f)):
        T = run.tasks["exit_T"][-1]
        species = str(run.grid_attrs["species"]).split(",")
        X = run.tasks["exit_X"][-1]
        print(f"{label:>22s}: exit T {T[1]:.1f} K mixing-cup, X_O2 {100 * X[species.index('O2')]:.2f} %, "
              f"X_CO {100 * X[species.index('CO')]:.3f} %, X_CmHn {100 * X[species.index('CmHn')]:.3f} % (wet); "
              f"heat released {float(run.tasks['heat_released'][-1][0]) / 1e3:.4g} kW")
    if figure:
        _figure(c, cb, b, f, figure)


def _figure(c, cb, b, f, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(13, 7.5), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    a0, a1 = fig.add_subplot(grid[0, 0:2]), fig.add_subplot(grid[1, 0:2])
    xe = cb.grid["x_edges"]
    xe_ex = c.grid["exchange/x_edges"]
    a0.stairs(_last(c, "exchange/q_rad_in") / 1e3, xe_ex, label="coupled: incident from the furnace", lw=1.6)
    a0.axhline(100.0, color="C1", lw=1.6, label="alone: the uniform 100 kW/m2")
    a0.stairs(_last(c, "exchange/mass_flux") * 200, xe_ex, ls="--", color="C2", label="coupled: gas leaving (x 200 kg/(m2 s))")
    a0.stairs(_last(b, "gas_mass_flux") * 200, xe, ls=":", color="C3", label="alone: gas leaving (x 200)")
    a0.set_ylabel("kW/m2")
    a0.legend(fontsize=8)
    a0.set_title("what the bed takes and gives, along the grate (means of the last 600 s)")
    for run, style, label in ((cb, "-", "coupled"), (b, "--", "alone")):
        a1.plot(0.5 * (xe[1:] + xe[:-1]), _last(run, "along_T"), style, color="C3", label=f"{label}: bed T")
        for name, col in (("x_dried", "C0"), ("x_pyrolysed", "C1"), ("x_burnt", "C2")):
            a1.axvline(_last(run, name), color=col, ls=style, lw=1.0, label=f"{label}: {name}")
    a1.set_xlabel("along the grate x [m]")
    a1.set_ylabel("bed T [K] (mass mean over the depth)")
    a1.legend(fontsize=7, ncol=2)
    for k, (run, title) in enumerate(((c.part("freeboard"), "furnace, coupled"), (f, "furnace alone, prescribed bed gas"))):
        ax = fig.add_subplot(grid[k, 2])
        a = run.grid_attrs
        T = run.tasks["T"][-1]
        m = ax.pcolormesh(np.linspace(0, float(a["length"]), int(a["nx"]) + 1),
                          np.linspace(0, float(a["height"]), int(a["ny"]) + 1), T, cmap="inferno", vmin=300, vmax=2000)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        fig.colorbar(m, ax=ax, label="T [K]", shrink=0.8)
    fig.savefig(path, dpi=120)
    print(f"figure: {path}")


if __name__ == "__main__":
    main(*sys.argv[1:5])

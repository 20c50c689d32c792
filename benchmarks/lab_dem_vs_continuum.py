"""Sousa & Azevedo's vibrating lab grate on the DEM and on the continuum model, same parameters,
side by side: bed surface profiles over time, and the inlet-minus-outlet mass per vibration cycle.

The DEM run is `lab_vibrating_grate_dem` (one particle thick: 1/16 of the 0.15 m grate; its masses
are scaled by 16); the continuum run is `sousa_continuous` with the DEM scene's initial bed (a
layer 28 mm thick normal to the plate, 0.45 m long) and end time. Profiles: the DEM's highest
particle top normal to the plate in 10 mm bins along it, the continuum model's surface height.

    python benchmarks/lab_dem_vs_continuum.py [--end 130] [--dem-run RUN.h5]
writes docs/figures/lab_dem_vs_continuum.png and prints the per-cycle table.
"""
import argparse
import math
import sys
import tomllib
from pathlib import Path

import numpy as np

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
SLICES = 0.15 / 0.0093        # the DEM slice is one pellet of the 0.15 m wide grate


def dem_profiles(run, grate, records):
    """(x along the plate, [h normal to it per record]) of a DEM run [m]."""
    th = math.radians(grate["inclination_deg"])
    x0, y0 = grate["origin"]
    edges = np.arange(0.0, grate["length"] + 1e-9, 0.01)
    out = []
    for k in records:
        p = run.particles(k)
        dx, dy = p["position"][:, 0] - x0, p["position"][:, 1] - y0
        s = dx * math.cos(th) - dy * math.sin(th)
        n = dx * math.sin(th) + dy * math.cos(th) + p["radius"]
        h = np.zeros(len(edges) - 1)
        idx = np.searchsorted(edges, s, side="right") - 1
        ok = (idx >= 0) & (idx < len(h))
        np.maximum.at(h, idx[ok], n[ok])
        out.append(h)
    return 0.5 * (edges[1:] + edges[:-1]), out


def per_cycle(time, fed, out, period, end):
    edges = np.arange(0.0, end + 1e-9, period)
    f = np.interp(edges, time, fed)
    o = np.interp(edges, time, out)
    return edges, np.diff(f), np.diff(o)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end", type=float, default=130.0)
    p.add_argument("--dem-run", help="an existing DEM run file (default: run the scene to --end)")
    args = p.parse_args()
    from coupled_grate.output.read import read_run
    from coupled_grate.run import run_scene
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.conftest import scene_text      # embedded scenes with keys changed
    import tempfile
    tmp = Path(tempfile.mkdtemp())
    if args.dem_run:
        dem_path = Path(args.dem_run)
    else:
        (tmp / "dem.toml").write_text(scene_text("lab_vibrating_grate_dem", time__end=args.end, output__interval=1.0))
        dem_path = tmp / "dem.h5"
        run_scene(str(tmp / "dem.toml"), out=dem_path, progress=False)
    (tmp / "con.toml").write_text(scene_text("sousa_continuous", time__end=args.end, output__interval=1.0,
                                             bed__initial__shape='"layer"', bed__initial__length=0.45,
                                             bed__initial__thickness=0.028))
    run_scene(str(tmp / "con.toml"), out=tmp / "con.h5", progress=False)
    dem, con = read_run(dem_path), read_run(tmp / "con.h5")
    grate = tomllib.loads(dem.attrs["scene"])["bed"]["grate"]
    times = [0.0, 30.0, 59.0, 61.0, 120.0, min(args.end, dem.time[-1])]
    rec_d = [int(np.argmin(abs(dem.time - t))) for t in times]
    rec_c = [int(np.argmin(abs(con.time - t))) for t in times]
    xd, hd = dem_profiles(dem, grate, rec_d)
    period = float(grate.get("period", 60.0))
    end = min(float(dem.time[-1]), float(con.time[-1]))
    _, fd, od = per_cycle(dem.time, SLICES * dem.tasks["fed_mass"], SLICES * dem.tasks["out_mass"], period, end)
    _, fc, oc = per_cycle(con.time, con.tasks["fed_mass"], con.tasks["out_bed_mass"] + con.tasks["out_particles_mass"],
                          period, end)
    print("cycle  DEM fed  DEM out  DEM in-out   continuum fed  out  in-out   [kg, the 0.15 m grate]")
    for k in range(len(fd)):
        print(f"{k + 1:5d}  {fd[k]:.4f}  {od[k]:.4f}  {fd[k] - od[k]:+.4f}      {fc[k]:.4f}  {oc[k]:.4f}  {fc[k] - oc[k]:+.4f}")
    from coupled_grate.plots.common import new_figure, save
    fig, axes = new_figure(len(times), 1, figsize=(8, 1.6 * len(times)), sharex=True, squeeze=False)
    for ax, t, h, kc in zip(axes[:, 0], times, hd, rec_c):
        ax.plot(xd, 1000 * h, label="DEM")
        ax.plot(con.grid["x"], 1000 * con.tasks["surface_height"][kc], label="continuum")
        ax.set_ylabel("h [mm]")
        ax.set_title(f"t = {t:g} s", fontsize=9)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("x along the grate [m]")
    FIGURES.mkdir(parents=True, exist_ok=True)
    print(save(fig, FIGURES, "lab_dem_vs_continuum.png"))


if __name__ == "__main__":
    main()

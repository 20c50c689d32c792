"""The burning lab grate on both bed models, side by side: two run files of lab_pellet_grate_burning
(bed.model = dem and continuum, the same initial bed mass and feed), compared along the grate.

    coupled-grate run lab_pellet_grate_burning --out dem.h5
    coupled-grate run lab_pellet_grate_burning --set bed.model=continuum --out continuum.h5
    python benchmarks/lab_burning_side_by_side.py dem.h5 continuum.h5 [FIGURE.png]

Both on the grate's own coordinate s along the plate from its upper end (the DEM's bins along the
horizontal x become s = (x - x_plate) / cos(20 deg)), the DEM's slice scaled to the grate's width
(W / D: the 0.15 m grate over a slice one pellet, 9.3 mm, deep). Means over the last quarter of the
runs. Printed per model: the ignition position (the upstream edge of the first bin whose mean
particle T passes the front temperature), the fronts x_dried, x_pyrolysed, x_burnt, the bed's
mass, its equivalent thickness (mass per bin over rho_b W ds: the DEM's highest particle top per
bin jumps by a diameter, this does not), and the gas leaving per 0.1 m segment (mass flux, T).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

WIDTH, BULK, PLATE_X, ANGLE = 0.15, 650.0, 0.02, math.radians(20.0)
SEGMENTS = np.linspace(0.0, 0.5, 6)


def along(run):
    """(s_edges [m], masses per bin (4, nbin) [kg] over the grate's width, mean T per bin [K], scale,
    times of the last quarter) of a run."""
    tk = run.tasks
    last = slice(3 * len(run.time) // 4, None)
    dem = run.grid_attrs.get("model") == "dem"
    if dem:
        edges = np.asarray(run.grid["x_edges"], float) if "x_edges" in run.grid else None
        if edges is None:
            n = tk["along_moisture"].shape[1]
            edges = np.linspace(0.0, float(run.grid_attrs["box"][2]), n + 1)
        s_edges = (edges - PLATE_X) / math.cos(ANGLE)
        scale = WIDTH / float(run.grid_attrs["depth"])
    else:
        s_edges = np.asarray(run.grid["x_edges"], float)
        scale = 1.0
    parts = np.array([tk[f"along_{n}"][last].mean(axis=0) for n in ("moisture", "organic", "char", "ash")]) * scale
    held = sum(tk[f"along_{n}"][last] for n in ("moisture", "organic", "char", "ash"))
    T = np.where(held.sum(axis=0) > 0.0, (tk["along_T"][last] * held).sum(axis=0) / np.maximum(held.sum(axis=0), 1e-300),
                 np.nan)
    return s_edges, parts, T, scale, last


def gas(run, last):
    """The gas leaving per segment of SEGMENTS: area-weighted mass flux [kg/(m2 s)] and flow-weighted T [K]."""
    xe = np.asarray(run.grid["gas_x_edges"], float)
    if run.grid_attrs.get("model") == "dem":
        xe = (xe - PLATE_X) / math.cos(ANGLE)
    G = run.tasks["gas_mass_flux"][last].mean(axis=0)
    T = run.tasks["gas_T_out"][last].mean(axis=0)
    xc = 0.5 * (xe[1:] + xe[:-1])
    w = np.diff(xe)
    flux, temp = [], []
    for a, b in zip(SEGMENTS[:-1], SEGMENTS[1:]):
        k = (xc >= a) & (xc < b)
        flux.append(float((G[k] * w[k]).sum() / w[k].sum()))
        temp.append(float((G[k] * T[k] * w[k]).sum() / (G[k] * w[k]).sum()))
    return np.array(flux), np.array(temp)


def summary(run):
    s_edges, parts, T, scale, last = along(run)
    tk = run.tasks
    front = float(run.grid_attrs["front_temperature"])
    crest = int(np.argmax(parts.sum(axis=0)))               # the feed's heap: ignition is downstream of it
    hot = np.flatnonzero((np.nan_to_num(T) >= front) & (np.arange(T.size) >= crest))
    ignition = float(s_edges[hot[0]]) if hot.size else float("nan")
    fronts = {}
    for name in ("x_dried", "x_pyrolysed", "x_burnt"):
        at = np.asarray(tk[name][last], float)
        x = float(np.mean(at[at >= 0.0])) if np.any(at >= 0.0) else float("nan")
        fronts[name] = (x - PLATE_X) / math.cos(ANGLE) if run.grid_attrs.get("model") == "dem" and x == x else x
    mass = float(parts.sum())
    thickness = parts.sum(axis=0) / (BULK * WIDTH * np.diff(s_edges))
    flux, temp = gas(run, last)
    t = np.asarray(run.time, float)
    k = int(np.searchsorted(t, t[-1] - 100.0))
    fed, out = (float(tk[n][-1] - tk[n][k]) for n in ("fed_mass", "out_mass"))
    return dict(ignition=ignition, mass=mass, fed=fed, out=out, s_edges=s_edges, thickness=thickness, parts=parts, T=T, flux=flux,
                temp=temp, t0=float(run.time[last][0]), t1=float(run.time[-1]), **fronts)


def main(dem_path, continuum_path, figure=None):
    from coupled_grate.output.read import read_run
    runs = {"DEM": read_run(dem_path), "continuum": read_run(continuum_path)}
    rows = {k: summary(r) for k, r in runs.items()}
    print(f"means over the last quarter ({rows['DEM']['t0']:.0f}-{rows['DEM']['t1']:.0f} s); s along the plate [m]")
    print(f"{'model':>10s} {'ignition':>8s} {'dried':>6s} {'pyrol.':>6s} {'burnt':>6s} {'bed [kg]':>8s} "
          f"{'thickness mean/max [mm]':>23s} {'fed / out, last 100 s [kg]':>27s}")
    for k, r in rows.items():
        scale = WIDTH / float(runs[k].grid_attrs["depth"]) if runs[k].grid_attrs.get("model") == "dem" else 1.0
        print(f"{k:>10s} {r['ignition']:8.3f} {r['x_dried']:6.3f} {r['x_pyrolysed']:6.3f} {r['x_burnt']:6.3f} "
              f"{r['mass']:8.3f} {1e3 * np.mean(r['thickness'][r['thickness'] > 0]):11.1f} / "
              f"{1e3 * r['thickness'].max():9.1f} {scale * r['fed']:12.3f} / {scale * r['out']:.3f} "
              f"({100.0 * (r['out'] / r['fed'] - 1.0):+.1f} %)")
    print("gas leaving per segment: mass flux [kg/(m2 s)] / T [K]")
    print(f"{'model':>10s} " + " ".join(f"{f'{a:.1f}-{b:.1f} m':>16s}" for a, b in zip(SEGMENTS[:-1], SEGMENTS[1:])))
    for k, r in rows.items():
        print(f"{k:>10s} " + " ".join(f"{g:7.3f} / {t:6.0f}" for g, t in zip(r["flux"], r["temp"])))
    if figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
        ax2 = axes[2].twinx()
        for (k, r), style in zip(rows.items(), ("-", "--")):
            sc = 0.5 * (r["s_edges"][1:] + r["s_edges"][:-1])
            axes[0].plot(sc, 1e3 * r["thickness"], style, label=k)
            total = np.maximum(r["parts"].sum(axis=0), 1e-300)
            for part, name, color in zip(r["parts"], ("moisture", "organic", "char", "ash"), ("C0", "C1", "C2", "C3")):
                axes[1].plot(sc, np.where(r["parts"].sum(axis=0) > 0, part / total, np.nan), style, color=color,
                             label=f"{name} ({k})")
            axes[2].plot(sc, r["T"], style, color="k", label=f"bed T ({k})")
            segc = 0.5 * (SEGMENTS[1:] + SEGMENTS[:-1])
            ax2.plot(segc, r["temp"], style + "o", color="C3", label=f"gas T ({k})")
        axes[0].set_ylabel("equivalent thickness [mm]")
        axes[0].legend(fontsize=8)
        axes[1].set_ylabel("share of the solid")
        axes[1].legend(fontsize=7, ncol=2)
        axes[2].set_ylabel("mean particle T [K]")
        ax2.set_ylabel("gas leaving T [K]", color="C3")
        axes[2].legend(fontsize=8, loc="upper left")
        axes[2].set_xlabel("s along the plate [m]")
        fig.suptitle("The burning lab grate: DEM (solid) and continuum (dashed)")
        fig.savefig(figure, dpi=110)
        print(figure)


if __name__ == "__main__":
    main(*sys.argv[1:4])

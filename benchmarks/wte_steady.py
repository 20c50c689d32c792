"""The burning WtE grates at their steady state, from their run files: is the bed steady (issue 14's
criterion: fed = out over the last 100 s within 5 %, out being the solid's mass leaving as gas
and as solid), where the waste dries, pyrolyses and burns out along the grate, the gas it
releases per segment, and the grates' mixing against their burnout.

    coupled-grate run reverse_acting_grate_burning --out ra.h5      # (about 1 h each, one thread)
    coupled-grate run roller_grate_burning --out roller.h5
    python benchmarks/wte_steady.py ra.h5 roller.h5 [FIGURE.png]

Everything is averaged over the last WINDOW seconds of each run. Burnout along the grate: the
bed's moisture, organic fuel, char and ash per bin as shares of its solid; the zones' order is that
of the fronts x_dried <= x_pyrolysed <= x_burnt (packed.along_fronts: the last bin still holding 1 %
of each). Mixing: the dissertation's total mixing parameter p (Eq. 4-19, RMS over the records, Eq.
4-21 to 4-23) over the bed, and the vertical one (the class depths' spread, Eq. 4-27).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

WINDOW = 1000.0                        # s: the averaging window at the end of each run (the beds are steady by then)
PARTS = ("moisture", "organic", "char", "ash")


def scene_of(run):
    """(name, the bed gas's species in the run file's order) of the scene the run file keeps."""
    from coupled_grate.bed.conversion.model import fuel_mechanism
    from coupled_grate.scene.load import load_scene_text
    sc = load_scene_text(str(run.attrs["scene"]), run.path).scene
    return sc.scene.name, list(fuel_mechanism(sc.fuel, sc.bed.conversion.mechanism)[0].species_names)


def parcel_mixing(run, t1):
    """The mixing measures over t1..end (analysis.mixing.run_mixing) with r_V and the bins' width at
    their defaults for the DEM particles' size (1.5 and 2 largest diameters: the parcels'), not
    the scene's [bed.mixing], which were sized for the waste particles themselves."""
    from coupled_grate.analysis.mixing import run_mixing
    d_max = float(np.max(run.grid["classes"]))
    x1, x2 = (float(v) for v in run.grid_attrs["mixing"][2:])
    return run_mixing(run, t1, None, (1.5 * d_max, 2.0 * d_max, x1, x2))


def residence(run, t1):
    """exit - birth [s] of the fed parcels (born after t = 0) that left from t1 on (/logs/outflow)."""
    o = run.logs.get("outflow", np.zeros((0, 5)))
    mine = (o[:, 1] > 0.0) & (o[:, 2] >= t1)
    return o[mine, 2] - o[mine, 1]


def summary(path):
    from coupled_grate.analysis.balance import steady_throughput_since, throughput_ratio
    from coupled_grate.output.read import read_run
    run = read_run(path)
    tk, t = run.tasks, run.time
    name, sp = scene_of(run)
    if Path(path).stem != name:                             # (a run of the scene with changed keys)
        name = f"{name} ({Path(path).stem})"
    last = t >= t[-1] - WINDOW
    ratio = throughput_ratio(t, tk["fed_mass"], tk["out_mass"], 100.0)
    since = steady_throughput_since(t, tk["fed_mass"], tk["out_mass"], 100.0, 0.05)
    mass = np.array([tk[f"along_{p}"][last].mean(axis=0) for p in PARTS])
    held = mass.sum(axis=0)
    share = np.where(held > 0.0, mass / np.where(held > 0.0, held, 1.0), np.nan)
    fronts = {f: float(np.mean(tk[f][last][tk[f][last] >= 0.0])) if np.any(tk[f][last] >= 0.0) else -1.0
              for f in ("x_dried", "x_pyrolysed", "x_burnt")}
    window = t[last][-1] - t[last][0]
    k0 = np.flatnonzero(last)[0]
    rate = lambda key: float(tk[key][-1] - tk[key][k0]) / window            # noqa: E731  (per s over the window)
    G = tk["gas_mass_flux"][last].mean(axis=0)
    Y = tk["gas_Y_out"][last].mean(axis=0)
    mx = parcel_mixing(run, t[-1] - WINDOW)
    return dict(name=name, run=run, t=t, ratio=ratio, since=since, share=share, x=np.asarray(run.grid["x"], float),
                fronts=fronts, fed=rate("fed_mass"), out=rate("out_mass"), unburnt=rate("unburnt_out"),
                heat=rate("heat_released"), bed=float(tk["bed_mass"][last].mean()), n=int(tk["particles"][-1]),
                G=G, Y=Y, species=sp, T_out=tk["gas_T_out"][last].mean(axis=0),
                xe=np.asarray(run.grid["gas_x_edges"], float), p=mx["P"], P=float(np.nanmean(mx["P"])),
                M=float(np.nanmean(mx["M"])), mx=mx, residence=residence(run, t[-1] - WINDOW),
                balance=(float(tk["balance_mass"][-1]), float(tk["balance_energy"][-1]),
                                                          float(np.abs(tk["balance_elements"][-1]).max())),
                T_max=float(tk["T_max"][last].max()))


def report(s):
    r = s["ratio"]
    print(f"## {s['name']}: {s['t'][-1]:.0f} s, {s['n']} DEM particles at the end, bed {s['bed']:.1f} kg")
    since = "not steady" if np.isnan(s["since"]) else f"from {s['since']:.0f} s"
    print(f"  throughput out / fed over the last 100 s: {r[-1]:.3f} ({since}, criterion 5 %); over the last "
          f"{WINDOW:.0f} s fed {s['fed'] * 1e3:.1f} g/s, out {s['out'] * 1e3:.1f} g/s, not burnt out "
          f"{s['unburnt'] * 1e3:.2f} g/s ({100 * s['unburnt'] / max(s['fed'], 1e-300):.2f} % of the feed)")
    print(f"  heat released in the bed {s['heat'] / 1e3:.1f} kW (the slice); T_max {s['T_max']:.0f} K; balances mass "
          f"{s['balance'][0]:.1e}, energy {s['balance'][1]:.1e}, elements {s['balance'][2]:.1e}")
    f = s["fronts"]
    order = f["x_dried"] <= f["x_pyrolysed"] <= f["x_burnt"]
    print(f"  fronts [m]: dried {f['x_dried']:.2f}, pyrolysed {f['x_pyrolysed']:.2f}, burnt out {f['x_burnt']:.2f} "
          f"({'in the order drying, pyrolysis, char' if order else 'NOT in the order drying, pyrolysis, char'})")
    sh, x = s["share"], s["x"]
    full = np.flatnonzero(np.isfinite(sh[0]))
    half = {}
    for j, part in ((0, "moisture"), (1, "organic")):
        below = full[sh[j, full] <= 0.5 * sh[j, full[0]]]
        half[part] = float(x[below[0]]) if below.size else float("nan")
    peak = float(x[full[np.nanargmax(sh[2, full])]])
    print(f"  the zones along the grate: moisture halved by x = {half['moisture']:.2f} m, organic fuel halved by "
          f"{half['organic']:.2f} m, char at its largest share at {peak:.2f} m"
          + (" (drying, pyrolysis, char in that order)" if half["moisture"] <= half["organic"] <= peak else
             " (NOT in the order drying, pyrolysis, char)"))
    print(f"  {'x [m]':>6s} " + " ".join(f"{p:>9s}" for p in PARTS))
    step = max(1, len(s["x"]) // 10)
    for k in range(0, len(s["x"]), step):
        print(f"  {s['x'][k]:6.2f} " + " ".join(f"{v:9.3f}" for v in s["share"][:, k]))
    if s["species"]:
        sp = s["species"]
        xc = 0.5 * (s["xe"][1:] + s["xe"][:-1])
        print(f"  gas leaving the bed, per segment: {'x [m]':>6s} {'G [kg/(m2 s)]':>14s} {'T [K]':>6s} "
              + " ".join(f"{n:>6s}" for n in ("O2", "CO", "CO2", "H2O", "CH4") if n in sp))
        for k in range(0, len(xc), max(1, len(xc) // 8)):
            print(f"  {'':>34s}{xc[k]:6.2f} {s['G'][k]:14.3f} {s['T_out'][k]:6.0f} "
                  + " ".join(f"{s['Y'][k, sp.index(n)]:6.3f}" for n in ("O2", "CO", "CO2", "H2O", "CH4") if n in sp))
    print(f"  mixing: total mixing parameter P {s['P'] * 1e3:.1f} mm/s and vertical mixing M {s['M']:.3f} (means over "
          "the bins)")
    q = np.percentile(s["residence"], (10, 50, 90)) if len(s["residence"]) else (np.nan,) * 3
    print(f"  residence of the fed parcels that left in the window ({len(s['residence'])}): mean "
          f"{np.mean(s['residence']) if len(s['residence']) else np.nan:.0f} s, 10 / 50 / 90 % "
          + " / ".join(f"{v:.0f}" for v in q) + " s")


def figure(runs, path):
    from coupled_grate.plots.common import new_figure, save
    fig, axes = new_figure(3, len(runs), figsize=(6.5 * len(runs), 10), squeeze=False, sharex="col")
    for c, s in enumerate(runs):
        a = axes[0, c]
        a.stackplot(s["x"], np.nan_to_num(s["share"]), labels=["moisture", "organic fuel", "char", "ash"], alpha=0.8)
        for key, style in (("x_dried", ":"), ("x_pyrolysed", "--"), ("x_burnt", "-.")):
            if s["fronts"][key] >= 0.0:
                a.axvline(s["fronts"][key], color="0.2", ls=style, lw=1.0, label=key[2:])
        a.set_ylim(0.0, 1.0)
        a.set_ylabel("share of the solid")
        a.set_title(f"{s['name']}: last {WINDOW:.0f} s of {s['t'][-1]:.0f} s", fontsize=10)
        a.legend(fontsize=7, loc="lower left")
        b = axes[1, c]
        xc = 0.5 * (s["xe"][1:] + s["xe"][:-1])
        b.step(xc, s["T_out"], where="mid", color="C3", label="gas T leaving [K]")
        b.set_ylabel("gas T leaving the bed [K]")
        if s["species"]:
            b2 = b.twinx()
            for n, col in (("O2", "C0"), ("CO", "C1"), ("CH4", "C2")):
                if n in s["species"]:
                    b2.step(xc, s["Y"][:, s["species"].index(n)], where="mid", color=col, label=f"Y {n}")
            b2.set_ylabel("mass fraction")
            b2.legend(fontsize=7, loc="upper right")
        m = axes[2, c]
        m.plot(s["x"], s["p"] * 1e3, "k.-", label="P")
        m.set_ylabel("mixing parameter P [mm/s]")
        m2 = m.twinx()
        m2.plot(s["x"], s["mx"]["M"], "s-", color="C4", ms=3, label="M")
        m2.set_ylabel("vertical mixing M [-]", color="C4")
        m.set_xlabel("x along the grate [m]")
        for a in axes[:, c]:
            a.grid(True, alpha=0.3)
    return save(fig, Path(path).parent, Path(path).name)


def maps(runs, path):
    """Each run's particles at its last record, coloured by their hotter of surface and centre
    temperature, with the grate where it was: where the bed burns, and where the grate mixes it."""
    from coupled_grate.plots.common import draw_particles, new_figure, save
    fig, axes = new_figure(len(runs), 1, figsize=(13, 3.6 * len(runs)), squeeze=False, constrained_layout=True)
    for ax, s in zip(axes[:, 0], runs):
        run = s["run"]
        k = len(run.time) - 1
        p = run.particles(k)
        T = np.maximum(p["T_surface"], p["T_centre"])
        coll = draw_particles(ax, run, k, p, T, "inferno", (290.0, 1500.0))
        y = p["position"][:, 1]
        ax.set_xlim(0.0, float(run.grid_attrs["box"][2]))
        ax.set_ylim(max(0.0, float((y - p["radius"]).min()) - 0.6), float((y + p["radius"]).max()) + 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"{s['name']}: t = {run.time[k]:.0f} s, {len(T)} parcels", fontsize=10)
        ax.set_ylabel("height [m]")
    axes[-1, 0].set_xlabel("x [m]")
    fig.colorbar(coll, ax=axes[:, 0].tolist(), label="particle T (hotter of surface, centre) [K]", shrink=0.8)
    return save(fig, Path(path).parent, Path(path).name.replace(".png", "_map.png"))


def main(paths, fig=None):
    runs = [summary(p) for p in paths]
    for s in runs:
        report(s)
    print(f"## mixing against burnout, over the last {WINDOW:.0f} s")
    print(f"  {'run':>40s} {'bed [kg]':>8s} {'bed / feed [s]':>14s} {'parcels [s]':>11s} {'P [mm/s]':>8s} {'M':>6s} {'not burnt out [% of feed]':>25s}")
    for p, s in zip(paths, runs):
        print(f"  {Path(p).name:>40s} {s['bed']:8.1f} {s['bed'] / s['fed']:14.0f} {np.mean(s['residence']):11.0f} {s['P'] * 1e3:8.1f} {s['M']:6.3f} "
              f"{100 * s['unburnt'] / max(s['fed'], 1e-300):25.1f}")
    if fig:
        print(figure(runs, fig))
        print(maps(runs, fig))


if __name__ == "__main__":
    args = sys.argv[1:]
    figs = [a for a in args if a.endswith(".png")]
    main([a for a in args if not a.endswith(".png")], figs[0] if figs else None)

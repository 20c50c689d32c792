"""Figures of a burning bed (a bed with [bed.conversion]: the fixed-bed pot, a burning grate, on
the DEM or the continuum): the particles' (the elements') temperature map at four times, the ignition front and the bed's contents over
time, the gas through the bed (temperature and O2 against height), and the bed and its gas along
the grate."""
from __future__ import annotations

import numpy as np

from .common import draw_particles, new_figure, save


def _hottest(p):
    """Each particle's hotter of its surface and centre temperature [K]."""
    return np.maximum(p["T_surface"], p["T_centre"])


def plot_temperature_map(run, out_dir):
    """The particles at four times (evenly spaced over the run), as circles of their true size
    coloured by their temperature, on one scale."""
    n = len(run.time)
    records = sorted({int(round(k)) for k in np.linspace(n / 4.0, n - 1, 4)})
    x0, y0, x1, y1 = np.asarray(run.grid_attrs["box"], float)
    parts = [run.particles(k) for k in records]
    top = max((float((p["position"][:, 1] + p["radius"]).max()) for p in parts if len(p["radius"])), default=y1)
    top = min(y1, 1.1 * top)
    hi = max((float(_hottest(p).max()) for p in parts if len(p["radius"])), default=400.0)
    fig, axes = new_figure(1, len(records), figsize=(3.2 * len(records) + 1.5, 4.2), squeeze=False,
                           sharey=True, constrained_layout=True)
    for ax, k, p in zip(axes[0], records, parts):
        coll = draw_particles(ax, run, k, p, _hottest(p), "inferno", (290.0, max(hi, 300.0)))
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, top)
        ax.set_aspect("equal")
        ax.set_title(f"t = {run.time[k]:.0f} s, {len(p['radius'])} particles", fontsize=9)
        ax.set_xlabel("x [m]")
    axes[0, 0].set_ylabel("height [m]")
    fig.colorbar(coll, ax=axes[0].tolist(), label="particle temperature (hotter of surface, centre) [K]", shrink=0.9)
    return save(fig, out_dir, "temperature_map.png")


def plot_element_temperature_map(run, out_dir):
    """The continuum bed's elements at four times (evenly spaced over the run) in the grate's frame
    (x along it, y normal to it), coloured by their mean particle temperature, on one scale."""
    n = len(run.time)
    records = sorted({int(round(k)) for k in np.linspace(n / 4.0, n - 1, 4)})
    T = np.asarray(run.tasks["element_T"][records], float)
    T = np.where(T > 0.0, T, np.nan)
    L, H = float(run.grid_attrs["length"]), float(run.grid_attrs["height"])
    top = float(np.nanmax(run.tasks["surface_height"][records])) if n else H
    fig, axes = new_figure(len(records), 1, figsize=(8, 1.6 * len(records) + 1.2), squeeze=False, sharex=True,
                           constrained_layout=True)
    hi = float(np.nanmax(T)) if np.isfinite(T).any() else 400.0
    for ax, k, Tk in zip(axes[:, 0], records, T):
        im = ax.imshow(Tk, origin="lower", extent=(0.0, L, 0.0, H), aspect="auto", cmap="inferno",
                       vmin=290.0, vmax=max(hi, 300.0), interpolation="nearest")
        ax.plot(np.asarray(run.grid["x"], float), run.tasks["surface_height"][k], "c-", lw=0.8)
        ax.set_ylim(0.0, min(H, 1.3 * top))
        ax.set_ylabel("y [m]")
        ax.set_title(f"t = {run.time[k]:.0f} s", fontsize=9)
    axes[-1, 0].set_xlabel("x along the grate [m]")
    fig.colorbar(im, ax=axes[:, 0].tolist(), label="element's mean particle T [K]", shrink=0.9)
    return save(fig, out_dir, "temperature_map.png")


def plot_front(run, out_dir):
    """The ignition front's height (the lowest particle at the front temperature) and the bed's top;
    the bed's moisture, organic fuel, char and ash; the hottest particle and the gas leaving, and
    the heat the bed's reactions release (net of drying and pyrolysis)."""
    t, tk = run.time, run.tasks
    fig, (a, b, c) = new_figure(3, 1, figsize=(7, 8), sharex=True)
    front = np.where(tk["front_height"] >= 0.0, tk["front_height"], np.nan)
    a.plot(t, front, label=f"ignition front ({run.grid_attrs['front_temperature']:.0f} K)")
    a.plot(t, tk["surface_height"].max(axis=1), "--", label="bed top")
    a.set_ylabel("height [m]")
    a.legend(fontsize=8)
    for name, label in (("moisture_mass", "moisture"), ("organic_mass", "organic fuel"), ("char_mass", "char"),
                        ("ash_mass", "ash in the bed")):
        b.plot(t, tk[name], label=label)
    b.set_ylabel("mass in the bed [kg]")
    b.legend(fontsize=8)
    c.plot(t, tk["T_max"], label="hottest particle")
    c.plot(t, tk["gas_T_out"].mean(axis=1), label="gas leaving the bed")
    c.set_ylabel("T [K]")
    c.set_xlabel("t [s]")
    c.legend(fontsize=8, loc="upper left")
    if "heat_released" in tk and len(t) > 1:              # the reactions' net heat, per record interval
        c2 = c.twinx()
        c2.plot(0.5 * (t[1:] + t[:-1]), np.diff(tk["heat_released"]) / np.diff(t) / 1e3, "C3-", lw=0.8,
                label="heat released in the bed")
        c2.set_ylabel("heat released in the bed [kW]", color="C3")
    return save(fig, out_dir, "front.png")


def plot_bed_gas(run, out_dir):
    """The gas in the bed (mean over its columns) against height at six times: temperature and O2."""
    y = np.asarray(run.grid["gas_y_edges"], float)
    yc = 0.5 * (y[1:] + y[:-1])
    records = sorted({int(round(k)) for k in np.linspace(0, len(run.time) - 1, 6)})
    fig, (a, b) = new_figure(1, 2, figsize=(9, 4.5), sharey=True)
    for k in records:
        a.plot(run.tasks["gas_T"][k].mean(axis=0), yc, label=f"{run.time[k]:.0f} s")
        b.plot(run.tasks["gas_O2"][k].mean(axis=0), yc)
    a.set_xlabel("gas T [K]")
    b.set_xlabel("O2 mass fraction")
    a.set_ylabel("height [m]")
    a.legend(fontsize=8)
    top = float(np.nanmax(run.tasks["surface_height"])) if "surface_height" in run.tasks else y[-1]
    a.set_ylim(y[0], min(y[-1], 1.3 * top))
    return save(fig, out_dir, "bed_gas.png")


def plot_along_grate(run, out_dir):
    """Where the fuel dries, pyrolyses and burns out along x, averaged over the last quarter of the
    run: the bed's moisture, organic fuel, char and ash per bin as shares of the solid there, the
    fronts (x_dried, x_pyrolysed, x_burnt) and the bed's mean temperature; below, the gas leaving
    the bed per segment (mass flux, T)."""
    tk = run.tasks
    last = slice(3 * len(run.time) // 4, None)
    x = np.asarray(run.grid["x"], float)
    parts = [("moisture", "moisture"), ("organic", "organic fuel"), ("char", "char"), ("ash", "ash")]
    mass = np.array([tk[f"along_{n}"][last].mean(axis=0) for n, _ in parts])
    total = mass.sum(axis=0)
    share = np.where(total > 0.0, mass / np.where(total > 0.0, total, 1.0), np.nan)
    fig, (a, b) = new_figure(2, 1, figsize=(8, 7), sharex=True)
    a.stackplot(x, np.nan_to_num(share), labels=[label for _, label in parts], alpha=0.8)
    a.set_ylabel("share of the solid")
    a.set_ylim(0.0, 1.0)
    for name, style in (("x_dried", ":"), ("x_pyrolysed", "--"), ("x_burnt", "-.")):
        if name in tk:
            at = np.asarray(tk[name][last], float)
            if np.any(at >= 0.0):
                a.axvline(float(np.mean(at[at >= 0.0])), color="0.3", ls=style, lw=1.0, label=name[2:])
    a.legend(fontsize=8, loc="upper left")
    held = sum(tk[f"along_{n}"][last] for n, _ in parts)                  # per record: empty bins weigh nothing
    T = np.where(total > 0.0, (tk["along_T"][last] * held).sum(axis=0) / np.where(total > 0.0, held.sum(axis=0), 1.0),
                 np.nan)
    a2 = a.twinx()
    a2.plot(x, T, "k-", lw=1.2, label="bed T")
    a2.set_ylabel("mean particle T [K]")
    xe = np.asarray(run.grid["gas_x_edges"], float)
    xc = 0.5 * (xe[1:] + xe[:-1])
    b.step(xc, tk["gas_mass_flux"][last].mean(axis=0), where="mid", label="mass flux [kg/(m2 s)]")
    b.set_ylabel("gas leaving [kg/(m2 s)]")
    b2 = b.twinx()
    b2.step(xc, tk["gas_T_out"][last].mean(axis=0), where="mid", color="C3", label="T")
    b2.set_ylabel("gas T [K]", color="C3")
    b.set_xlabel("x along the grate [m]")
    t0, t1 = run.time[last][0], run.time[-1]
    fig.suptitle(f"The bed along the grate, mean over {t0:.0f}-{t1:.0f} s")
    return save(fig, out_dir, "along_grate.png")

"""The figures and numbers of docs/validation.md for the continuum bed (Sousa & Azevedo's three tests).

Runs the embedded scenes (and two variants), prints the numbers quoted in docs/validation.md and
writes the figures to docs/figures/. About two minutes on a 2-core workstation:

    python benchmarks/validation_figures.py
"""
from __future__ import annotations

import math
import re
import time
from importlib import resources
from pathlib import Path

import numpy as np

from coupled_grate.bed.continuum.measures import centre_of_mass, flank_angle
from coupled_grate.scene.build import build_bed
from coupled_grate.scene.load import load_scene_text

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"


def scene(name, **changes):
    """Embedded scene `name` with `key = value` lines replaced (each key must be unique in the file)."""
    text = (resources.files("coupled_grate") / "scenes" / f"{name}.toml").read_text()
    for key, value in changes.items():
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)
        assert n == 1, key
    return load_scene_text(text, name).scene


def world(m, h):
    """World coordinates (X, Z) of the surface h at the column centres."""
    x = (np.arange(m.nx) + 0.5) * m.dx
    return x * math.cos(m.theta) + h * math.sin(m.theta), -x * math.sin(m.theta) + h * math.cos(m.theta)


def profiles(s, times):
    """Run scene s, returning the model and its surface at `times`."""
    m = build_bed(s)
    out = {}
    for t in times:
        m.advance(t)
        out[t] = m.surface_height().copy()
    return m, out


def plot_profiles(ax, m, prof, title):
    ax.plot([0, m.length * math.cos(m.theta)], [0, -m.length * math.sin(m.theta)], "k", lw=2.5)
    for t, h in prof.items():
        ax.plot(*world(m, h), label=f"t = {t:g} s")
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Z [m]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)


def still_grate(plt):
    s = scene("sousa_still_grate_feed", end="600.0")
    th = s.grate.inclination
    predicted = min(math.degrees(math.atan(s.pellets.surface_friction)),
                    math.degrees(th + math.atan((s.bed.friction - math.tan(th)) / s.bed.earth_pressure)))
    times = [30.0 * k for k in range(1, 21)]
    m, prof = profiles(s, times)
    x = (np.arange(m.nx) + 0.5) * m.dx
    angles = [flank_angle(prof[t], x, th) for t in times]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4))
    plot_profiles(a, m, {t: prof[t] for t in (60.0, 150.0, 300.0, 450.0, 600.0)},
                  "Still grate, fed 0.0037 kg/s (S&A test i, Fig. 3)")
    b.plot(times, angles, "o-", label="fitted flank angle")
    b.axhline(predicted, color="k", ls="--", label=f"alpha_eq = {predicted:.2f} deg")
    b.axhspan(predicted - 2, predicted + 2, color="0.9", label="+- 2 deg")
    b.set_xlabel("t [s]")
    b.set_ylabel("surface angle [deg]")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGURES / "still_grate.png", dpi=110)
    print(f"still grate: alpha_eq = {predicted:.2f} deg; flank angle at 300 s {angles[9]:.2f}, "
          f"at 600 s {angles[-1]:.2f} deg; mean over 300-600 s {np.mean(angles[9:]):.2f} deg")


def vibration_only(plt):
    cases = [("K = 0.5, 6 rps (embedded scene)", scene("sousa_vibration_only")),
             ("K = 0 (Eq. 5 as printed), 6 rps", scene("sousa_vibration_only", earth_pressure="0.0")),
             ("K = 0.5, 16 rps", scene("sousa_vibration_only_16rps"))]
    fig, axes = plt.subplots(1, 3, figsize=(16, 3.3))
    for ax, (label, s) in zip(axes, cases):
        m, prof = profiles(s, [0.0, 3.0, 5.0, 8.0, 10.0])
        x = (np.arange(m.nx) + 0.5) * m.dx
        com = [centre_of_mass(prof[t], x) for t in prof]
        plot_profiles(ax, m, prof, f"Vibration only (S&A test ii, Fig. 4): {label}")
        ang = [math.degrees(m.theta - math.atan(np.polyfit(x[-10:], prof[t][-10:], 1)[0])) for t in prof]
        print(f"vibration only, {label}: centre of mass {', '.join(f'{c:.3f}' for c in com)} m at "
              f"t = 0, 3, 5, 8, 10 s; surface angle over the last 0.1 m {ang[0]:.1f} -> {ang[-1]:.1f} deg; "
              f"crest at x = {x[np.argmax(prof[10.0])]:.3f} m; out {m.balance()['out_bed']:.3f} kg")
    fig.tight_layout()
    fig.savefig(FIGURES / "vibration_only.png", dpi=110)


def continuous(plt):
    s = scene("sousa_continuous", end="3600.0")
    m = build_bed(s)
    edges = np.arange(0.0, 3600.0 + 1e-9, 60.0)
    fed, out, prof = [], [], {}
    for t in edges:
        m.advance(t)
        b = m.balance()
        fed.append(b["fed"])
        out.append(b["out_bed"] + b["out_particles"])
        if t in (0.0, 60.0, 300.0, 600.0, 1800.0, 3600.0):
            prof[t] = m.surface_height().copy()
    net, per = np.diff(fed) - np.diff(out), np.diff(fed)
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4))
    n = np.arange(1, len(net) + 1)
    b.bar(n, net / per.mean(), width=0.7, label="(fed - out) / fed, per cycle")
    b.axvline(6, color="C3", ls="--", label="S&A Fig. 8: balanced from cycle 6")
    b.axhline(0.1, color="k", ls=":", label="10 % of the feed")
    b.axhline(0, color="k", lw=0.8)
    b.set_xlabel("vibration cycle (60 s)")
    b.set_ylabel("net gain / mass fed in the cycle")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    plot_profiles(a, m, prof, "Continuous operation (S&A test iii, Fig. 7)")
    fig.tight_layout()
    fig.savefig(FIGURES / "continuous.png", dpi=110)
    first = int(np.argmax(net / per < 0.1)) + 1
    print(f"continuous: net gain per cycle / feed per cycle: cycles 1-5 {np.mean(net[:5] / per[:5]):.3f}, "
          f"6-10 {np.mean(net[5:10] / per[5:10]):.3f}, 51-60 {np.mean(net[50:] / per[50:]):.3f}; "
          f"first below 10 %: cycle {first}; sign changes: {int(np.sum(np.diff(np.sign(net)) != 0))}; "
          f"bed mass {m.balance()['bed']:.3f} kg at 3600 s")


def main():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIGURES.mkdir(parents=True, exist_ok=True)
    for part in (still_grate, vibration_only, continuous):
        t0 = time.perf_counter()
        part(plt)
        print(f"  ({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()

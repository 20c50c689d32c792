"""S&A's continuous case against its unknown pellet and bed data: the figure of the Latin
hypercube over their ranges and of the calibrated set.

    coupled-grate sweep sweep_sousa_balance && coupled-grate sweep calibrate_sousa_continuous
    python benchmarks/sousa_calibration.py sweep_sousa_balance calibrate_sousa_continuous [FIGURE]

Left: inlet minus outlet over cycles 6-10 (of the feed) against the bed's friction mu for every
case of the hypercube, the cases whose fed pellets mostly slide off the grate (fed_lost_fraction
> 0.05) apart. Right: inlet minus outlet per cycle of the scene as embedded (mu = 0.47) and of the
calibrated set; prints both series and the solid that leaves in each cycle from 1 s after its
vibration (which lasts 1 s) to the next.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def per_cycle(path):
    from coupled_grate.analysis.balance import cycle_balance
    from coupled_grate.output.read import read_run
    run = read_run(path)
    edges, fed, out = cycle_balance(run)
    o, t = run.tasks["out_mass"], run.time
    at_rest = [float(np.interp(b, t, o) - np.interp(a + 2.0, t, o)) for a, b in zip(edges[:-1], edges[1:])]
    return (fed - out) / fed, np.array(at_rest)


def main(lhs, cal, figure=None):
    from coupled_grate.plots.common import new_figure
    from coupled_grate.sweep.results import read_table
    t = read_table(Path(lhs) / "results.h5")
    c = read_table(Path(cal) / "results.h5")
    fit = c.analysis["calibration"]["values"]
    best = int(np.argmin([np.sum((np.array([float(c.values[k][i]) for k in c.keys]) - fit) ** 2)
                          for i in range(len(c.index))]))
    mu = np.asarray(t.values["bed.friction"], float)
    y, lost = t.outputs["cycle_imbalance(6)"], t.outputs["fed_lost_fraction"]
    series = {"as embedded (mu 0.47)": per_cycle(Path(cal) / c.run[0]),
              f"calibrated (mu {fit[0]:.3f})": per_cycle(Path(cal) / c.run[best])}
    for name, (imb, rest) in series.items():
        print(f"{name}: (in - out) / in per cycle {np.round(imb, 3)}; out from 1 s after each vibration to the "
              f"next [kg] {np.round(rest, 3)}")
    fig, (a, b) = new_figure(1, 2, figsize=(10, 4))
    kept = lost <= 0.05
    a.plot(mu[kept], y[kept], "o", label="fed pellets join the bed")
    a.plot(mu[~kept], y[~kept], "x", label="fed pellets slide off (> 5 %)")
    a.axhline(0.0, color="k", lw=0.5)
    a.axvline(0.452, color="C3", ls=":", lw=1, label="mu holding the 30 deg bed at rest")
    a.set_xlabel("bed friction mu")
    a.set_ylabel("(in - out) / in, cycles 6-10")
    a.legend(fontsize=7)
    for name, (imb, _) in series.items():
        b.plot(np.arange(1, len(imb) + 1), imb, "o-", label=name)
    b.axhline(0.0, color="k", lw=0.5)
    b.set_xlabel("vibration cycle")
    b.set_ylabel("(in - out) / in per cycle")
    b.legend(fontsize=7)
    fig.tight_layout()
    if figure:
        fig.savefig(figure, dpi=120)
        print(figure)


if __name__ == "__main__":
    main(*sys.argv[1:4])

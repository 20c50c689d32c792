"""Chemistry cost and error against run time: the compiled rates and the stiff reactor against
Cantera, on freeboard-like cells of the dissertation's global scheme.

    python benchmarks/chemistry.py [--cells 20000] [--mechanism dissertation_global] [--no-figure]

Prints (all in one run, so the ratios are fair):
1. rates + exact Jacobian for all cells: compiled (serial, threads) against a Python loop over
   Cantera's net_production_rates and net_production_rates_ddCi;
2. one split step of 10 ms for all cells: the compiled reactor over its tolerance against
   Cantera's IdealGasConstPressureReactor reused cell after cell (timed on a sample, scaled), with
   the error of each in Y and T against CVODE at rtol 1e-12 on that sample;
3. writes docs/figures/reactor_error_vs_cost.png (error against cost per cell).
"""
import argparse
import time
from pathlib import Path

import numpy as np

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"


def cells(gas, n, seed=0):
    """T 900-1600 K, 1 atm, mole fractions: CmHn or CH4 0-3 %, CO 0-5 %, O2 2-15 %, H2O 5-20 %,
    CO2 0-15 %, N2 the rest."""
    rng = np.random.default_rng(seed)
    X = np.zeros((n, gas.n_species))
    names = gas.species_names
    fuel = "CmHn" if "CmHn" in names else "CH4"
    for s, lo, hi in ((fuel, 0, 0.03), ("CO", 0, 0.05), ("O2", 0.02, 0.15), ("H2O", 0.05, 0.2), ("CO2", 0, 0.15)):
        X[:, names.index(s)] = rng.uniform(lo, hi, n)
    X[:, names.index("N2")] = 1.0 - X.sum(axis=1)
    Y = X * gas.molecular_weights
    return rng.uniform(900.0, 1600.0, n), np.full(n, 101325.0), Y / Y.sum(axis=1)[:, None]


def best(f, repeats=5):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cells", type=int, default=20000)
    p.add_argument("--mechanism", default="dissertation_global")
    p.add_argument("--sample", type=int, default=400, help="cells the Cantera reactors are timed on")
    p.add_argument("--no-figure", action="store_true")
    args = p.parse_args()
    import numba

    from coupled_grate.chemistry.cantera_reactors import CanteraReactors
    from coupled_grate.chemistry.gas import solution
    from coupled_grate.chemistry.rates import CompiledMechanism
    from coupled_grate.chemistry.reactor import StiffReactor

    gas = solution(args.mechanism)
    mech = CompiledMechanism(gas)
    n = args.cells
    T, P, Y = cells(gas, n)
    C = mech.concentrations(T, P, Y)
    print(f"{args.mechanism}: {gas.n_species} species, {gas.n_reactions} reactions, {n} cells, "
          f"{numba.get_num_threads()} threads")

    mech.jacobian(T[:10], P[:10], C[:10], parallel=False)
    mech.jacobian(T[:10], P[:10], C[:10], parallel=True)
    serial = best(lambda: mech.jacobian(T, P, C, parallel=False))
    threads = best(lambda: mech.jacobian(T, P, C, parallel=True))
    rates_only = best(lambda: mech.production_rates(T, P, C, parallel=True))
    m = min(n, 2000)

    def cantera_loop():
        for i in range(m):
            gas.TPY = T[i], P[i], Y[i]
            gas.net_production_rates
            gas.net_production_rates_ddCi
    loop = best(cantera_loop, 2) * n / m
    print(f"1. rates + Jacobian, {n} cells: compiled {serial * 1e3:.2f} ms serial, {threads * 1e3:.2f} ms on "
          f"threads (rates alone {rates_only * 1e3:.2f} ms); Cantera loop {loop * 1e3:.0f} ms "
          f"({loop / threads:.0f} x slower)")

    dt, k = 0.01, args.sample
    ref_T, ref_Y = CanteraReactors(gas, rtol=1e-12, atol=1e-20).advance(T[:k], P[:k], Y[:k], dt)
    rows = []
    for rtol in (1e-4, 1e-6, 1e-8):                  # atol = 1e-4 rtol for both solvers
        reactors = CanteraReactors(gas, rtol=rtol, atol=1e-4 * rtol)
        t = best(lambda: reactors.advance(T[:k], P[:k], Y[:k], dt), 3)
        cT, cY = reactors.advance(T[:k], P[:k], Y[:k], dt)
        rows.append(("cantera", rtol, t / k, np.abs(cY - ref_Y).max(), np.abs(cT - ref_T).max()))
    for method, tolerances in (("rodas3", (3e-3, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)),
                               ("rodas4", (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7))):
        for rtol in tolerances:
            reactor = StiffReactor(mech, rtol=rtol, atol=1e-4 * rtol, method=method)
            reactor.advance(T[:4], P[:4], Y[:4], dt)
            t = best(lambda: reactor.advance(T, P, Y, dt), 3)
            oT, oY = reactor.advance(T[:k], P[:k], Y[:k], dt)
            rows.append((method, rtol, t / n, np.abs(oY - ref_Y).max(), np.abs(oT - ref_T).max(),
                         reactor.steps[:, 0].mean()))
    print(f"2. one {dt * 1e3:g} ms split step, atol = 1e-4 rtol (errors against CVODE rtol 1e-12 on {k} cells):")
    print("   solver     rtol   us/cell  s/{n} cells  max |dY|   max |dT| K  steps/cell".replace("{n}", str(n)))
    for r in rows:
        steps = f"{r[5]:9.1f}" if len(r) > 5 else ""
        print(f"   {r[0]:9s} {r[1]:6.0e} {r[2] * 1e6:8.1f} {r[2] * n:11.3f}  {r[3]:9.2e}  {r[4]:9.2e} {steps}")
    for method in ("rodas3", "rodas4"):
        ours = sorted((o[3], o[2]) for o in rows if o[0] == method)
        for c in (r for r in rows if r[0] == "cantera"):
            if ours[0][0] <= c[3] <= ours[-1][0]:          # our cost at Cantera's error, log-log interpolated
                cost = np.exp(np.interp(np.log(c[3]), np.log([e for e, _ in ours]), np.log([t for _, t in ours])))
                print(f"   {method} at Cantera rtol {c[1]:.0e}'s error {c[3]:.1e}: {cost * 1e6:.1f} us/cell, "
                      f"{c[2] / cost:.1f} x faster ({cost * n:.2f} s for {n} cells)")
    if not args.no_figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for name, mark in (("rodas3", "o-"), ("rodas4", "^-"), ("cantera", "s--")):
            rs = [r for r in rows if r[0] == name]
            ax.loglog([r[2] * 1e6 for r in rs], [r[3] for r in rs], mark,
                      label="Cantera (CVODE)" if name == "cantera" else f"compiled {name.upper()}")
            for r in rs:
                ax.annotate(f"{r[1]:.0e}", (r[2] * 1e6, r[3]), fontsize=7)
        ax.set_xlabel("cost per cell for a 10 ms step [us]")
        ax.set_ylabel("max |Y - Y_ref|")
        ax.set_title(f"{args.mechanism}: error against cost ({numba.get_num_threads()} threads)")
        ax.legend()
        FIGURES.mkdir(parents=True, exist_ok=True)
        fig.tight_layout()
        fig.savefig(FIGURES / "reactor_error_vs_cost.png", dpi=120)
        print(FIGURES / "reactor_error_vs_cost.png")


if __name__ == "__main__":
    main()

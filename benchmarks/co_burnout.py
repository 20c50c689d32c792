"""CO burnout time of the global schemes against GRI-Mech 3.0 (reported, not tuned).

    python benchmarks/co_burnout.py

A flue gas of CO 3 %, O2 6 %, H2O 12 %, CO2 10 %, N2 the rest (mole) at 1 atm, adiabatic at
constant pressure, from T0 = 1000 ... 1600 K; the burnout time is when CO has fallen to 10 % of
its initial mole fraction (t_90). Each scheme in Cantera's IdealGasConstPressureReactor (CVODE,
rtol 1e-10) for GRI-Mech 3.0 (its radical pool from nothing: the induction time is part of its
burnout time), and in the compiled stiff reactor (rtol 1e-8) for the global schemes: the
dissertation's Howard et al. (1973) rate (Eq. 3-12), Westbrook & Dryer's CO step, Jones &
Lindstedt's water-gas shift plus H2 oxidation. (CVODE fails on Jones-Lindstedt as H2 runs out:
its H2^0.25 order; the compiled reactor regularises it.) Prints a table and writes
docs/figures/co_burnout.png.
"""
from pathlib import Path

import numpy as np

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
SCHEMES = ("dissertation_global", "westbrook_dryer", "jones_lindstedt", "gri30")
FLUE = {"CO": 0.03, "O2": 0.06, "H2O": 0.12, "CO2": 0.10, "N2": 0.69}


def _t90(times, x, x0):
    i = np.flatnonzero(x <= 0.1 * x0)
    if len(i) == 0:
        return np.inf
    i = i[0]
    return times[i - 1] + (0.1 * x0 - x[i - 1]) * (times[i] - times[i - 1]) / (x[i] - x[i - 1])


def burnout_time_compiled(gas, T0, horizon=20.0):
    """t_90 [s] of CO in the compiled reactor, sampled at 3000 log-spaced times."""
    import cantera as ct

    from coupled_grate.chemistry.rates import CompiledMechanism
    from coupled_grate.chemistry.reactor import StiffReactor
    gas.TPX = T0, ct.one_atm, {s: x for s, x in FLUE.items() if s in gas.species_names}
    k = gas.species_index("CO")
    W = gas.molecular_weights
    reactor = StiffReactor(CompiledMechanism(gas), rtol=1e-8, atol=1e-14)
    times = np.concatenate([[0.0], np.geomspace(1e-7, horizon, 3000)])
    T, Y, h = np.array([T0]), gas.Y[None].copy(), None
    x = [gas["CO"].X[0]]
    for t0, t1 in zip(times[:-1], times[1:]):
        T, Y = reactor.advance(T, ct.one_atm, Y, t1 - t0, h=h)
        h = reactor.h
        x.append(Y[0, k] / W[k] / (Y[0] / W).sum())
        if x[-1] <= 0.1 * x[0]:
            break
    return _t90(times[:len(x)], np.array(x), x[0]), x[-1] / x[0]


def burnout_time(gas, T0, horizon=20.0):
    """t_90 [s] of CO by Cantera (inf if CO has not fallen to 10 % within `horizon`)."""
    import cantera as ct
    gas.TPX = T0, ct.one_atm, {s: x for s, x in FLUE.items() if s in gas.species_names}
    x0 = gas["CO"].X[0]
    r = ct.IdealGasConstPressureReactor(gas, clone=True)
    net = ct.ReactorNet([r])
    net.rtol, net.atol = 1e-10, 1e-20
    t_prev, x_prev = 0.0, x0
    while net.time < horizon:
        net.step()
        x = r.phase["CO"].X[0]
        if x <= 0.1 * x0:
            return t_prev + (0.1 * x0 - x_prev) * (net.time - t_prev) / (x - x_prev), x / x0
        t_prev, x_prev = net.time, x
    return np.inf, x_prev / x0


def main():
    from coupled_grate.chemistry.gas import solution
    temps = np.arange(1000.0, 1601.0, 100.0)
    runs = {name: [(burnout_time if name == "gri30" else burnout_time_compiled)(solution(name), T)
                   for T in temps] for name in SCHEMES}
    table = {name: np.array([r[0] for r in rs]) for name, rs in runs.items()}
    print("CO t_90 [ms] (in brackets the ratio to GRI-Mech 3.0; '-' = CO still above 10 % after 20 s,")
    print("with the fraction of its initial value left then)")
    print("   T0 K  " + "".join(f"{n:>24s}" for n in SCHEMES))
    for i, T in enumerate(temps):
        cells = ""
        for n in SCHEMES:
            t, left = runs[n][i]
            cells += (f"{t * 1e3:14.3g} ({t / table['gri30'][i]:6.2f})" if np.isfinite(t)
                      else f"{'- (left ' + format(left, '.0%') + ')':>23s} ")
        print(f"  {T:5.0f}  {cells}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for n in SCHEMES:
        ax.semilogy(temps, table[n] * 1e3, "o-", label=n)
    ax.set_xlabel("initial temperature [K]")
    ax.set_ylabel("CO burnout time t_90 [ms]")
    ax.set_title("CO 3 %, O2 6 %, H2O 12 %, CO2 10 %, N2; 1 atm, adiabatic")
    ax.legend()
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURES / "co_burnout.png", dpi=120)
    print(FIGURES / "co_burnout.png")


if __name__ == "__main__":
    main()

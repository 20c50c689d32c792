"""Figures of a coupled run's loop: what crossed between bed and furnace along the grate, and how
the exchange converged and balanced."""
from __future__ import annotations

import numpy as np

from .common import new_figure, save


def plot_exchange(run, out_dir):
    """coupled_exchange.png: along the grate at the last record, the radiation the furnace sent
    the bed (incident, net), the bed's gas (mass flux, its T) and the surface's radiating T."""
    i = len(run.time) - 1
    xe = run.grid["exchange/x_edges"]
    t = run.tasks
    fig, (a, b) = new_figure(2, 1, figsize=(7.5, 6.2), sharex=True, layout="constrained")
    a.stairs(t["exchange/q_rad_in"][i] / 1e3, xe, label="incident", lw=1.6)
    a.stairs(t["exchange/q_rad_net"][i] / 1e3, xe, label="net (absorbed - emitted)", lw=1.6)
    a.axhline(0.0, color="0.5", lw=0.6)
    a.set_ylabel("radiation onto the bed [kW/m2]")
    a.legend(fontsize=8, loc="upper left")
    a2 = a.twinx()
    a2.stairs(t["exchange/T_gas_above"][i], xe, baseline=None, color="C3", ls="--")
    a2.set_ylabel("furnace gas T above [K]", color="C3")
    b.stairs(t["exchange/mass_flux"][i], xe, label="gas leaving the bed", lw=1.6, color="C2")
    b.set_ylabel("mass flux [kg/(m2 s)]")
    b.set_xlabel("along the furnace's bed x [m]")
    b2 = b.twinx()
    b2.stairs(t["exchange/T_gas"][i], xe, baseline=None, color="C1", label="its T")
    b2.stairs(t["exchange/T_surface"][i], xe, baseline=None, color="C3", ls=":", label="surface (radiating)")
    b2.set_ylabel("T [K]")
    b2.legend(fontsize=8, loc="upper right")
    fig.suptitle(f"What the bed and the furnace exchanged at t = {run.time[i]:g} s, per exchange segment")
    return save(fig, out_dir, "coupled_exchange.png")


def plot_coupling(run, out_dir):
    """coupled_loop.png: each exchanged field's change per exchange; the exit T, O2 and CO of the
    furnace against time; the coupled system's balances against time."""
    from ..coupling.loop import RESIDUALS
    t = run.tasks
    coupled = t["coupling/coupled"] > 0.5
    fig, (a, b, c) = new_figure(3, 1, figsize=(7.5, 8.5), layout="constrained")
    history = (run.logs or {}).get("coupling_history", np.zeros((0, 3 + len(RESIDUALS))))
    for k, name in enumerate(RESIDUALS):
        a.semilogy(history[:, 2], np.maximum(history[:, 3 + k], 1e-16), ".-", lw=0.8, ms=3, label=name)
    a.set_xlabel("time [s] (an iterated interval's exchanges at its end)")
    a.set_ylabel("relative change per exchange")
    a.legend(fontsize=7, ncol=3)
    tt = run.time[coupled]
    if tt.size:
        b.plot(tt, t["freeboard/exit_T"][coupled][:, 1], "o-", ms=3, color="C3", label="exit T (mixing-cup)")
        b.set_ylabel("exit T [K]")
        b2 = b.twinx()
        species = str(run.grid_attrs.get("freeboard/species", "")).split(",")
        X = t["freeboard/exit_X"][coupled]
        for s_, col in (("O2", "C0"), ("CO", "C1")):
            if s_ in species:
                b2.plot(tt, X[:, species.index(s_)] * 100, "s--", ms=3, color=col, label=f"X_{s_} wet")
        b2.set_ylabel("exit mole fraction [%]")
        b2.legend(fontsize=8, loc="lower right")
        bal = t["coupling/balance"][coupled]
        for k, name in enumerate(("mass", "energy", "elements (max)", "gas (bed - furnace)", "radiation (bed - furnace)")):
            c.semilogy(tt, np.maximum(np.abs(bal[:, k]), 1e-16), ".-", label=name)
    b.set_xlabel("time [s]")
    c.set_xlabel("time [s]")
    c.set_ylabel("|relative residual| since the coupling began")
    c.legend(fontsize=7, ncol=2)
    fig.suptitle("The coupling loop: convergence, the furnace's exit, the balances")
    return save(fig, out_dir, "coupled_loop.png")

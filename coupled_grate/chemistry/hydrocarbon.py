"""The representative volatile hydrocarbon CmHn of the dissertation's scheme (Eq. 3-10) with
thermo data consistent with a fuel's volatile heating value.

Given m, n and the lower heating value LHV [J/kg] of CmHn (the fuel's volatile hydrocarbons: from
the volatile heating value less that of the CO, H2 and tar the fuel releases, by the user's
analysis), the species' standard enthalpy of formation follows from CmHn + (m + n/4) O2 ->
m CO2 + n/2 H2O(g) at 298.15 K:
    h_f(CmHn) = LHV W + m h_f(CO2) + (n/2) h_f(H2O) - (m + n/4) h_f(O2)         [J/kmol]
with the other species' h from the mechanism (GRI-Mech 3.0 thermo). Its heat capacity is that
of C2H4 (NASA7 of GRI-Mech 3.0) per atom, scaled by (m + n)/6; the entropy too (the scheme's
reactions are irreversible: s enters no rate). The NASA7 a6 of both ranges are shifted by the
same amount, so h stays continuous at T_mid and h(298.15) = h_f.
"""
from __future__ import annotations

import numpy as np

from .thermo import GAS_CONSTANT

C2H4_LOW = (3.95920148, -7.57052247e-03, 5.70990292e-05, -6.91588753e-08, 2.69884373e-11, 5089.77593, 4.09733096)
C2H4_HIGH = (2.03611116, 0.0146454151, -6.71077915e-06, 1.47222923e-09, -1.25706061e-13, 4939.88614, 10.3053693)
T_REF = 298.15


def _h_RT(a, T):
    return a[0] + a[1] * T / 2 + a[2] * T ** 2 / 3 + a[3] * T ** 3 / 4 + a[4] * T ** 4 / 5 + a[5] / T


def cmhn_nasa(m: int, n: int, lhv: float, h_co2: float, h_h2o: float, h_o2: float):
    """(low, high) NASA7 rows of CmHn; h_*: molar enthalpies [J/kmol] at 298.15 K of CO2, H2O(g),
    O2; lhv [J/kg]. ValueError for impossible input."""
    if m < 1 or n < 0 or lhv <= 0.0:
        raise ValueError(f"CmHn with m = {m}, n = {n}, LHV = {lhv} J/kg: need m >= 1, n >= 0, LHV > 0")
    W = 12.011 * m + 1.008 * n
    h_f = lhv * W + m * h_co2 + 0.5 * n * h_h2o - (m + 0.25 * n) * h_o2
    scale = (m + n) / 6.0
    low, high = np.array(C2H4_LOW) * scale, np.array(C2H4_HIGH) * scale
    shift = h_f / GAS_CONSTANT - _h_RT(low, T_REF) * T_REF
    low[5] += shift
    high[5] += shift
    return low, high


def with_hydrocarbon(base, m: int, n: int, lhv: float):
    """A Cantera Solution: the dissertation_global Solution `base` with CmHn of composition CmHn
    and lower heating value lhv [J/kg]; its CmHn reaction rebalanced, rate and orders kept."""
    import cantera as ct

    ref = ct.Solution("gri30.yaml")
    ref.TP = T_REF, ct.one_atm
    h = dict(zip(ref.species_names, ref.partial_molar_enthalpies))
    low, high = cmhn_nasa(m, n, lhv, h["CO2"], h["H2O"], h["O2"])
    old = base.species("CmHn")
    sp = ct.Species("CmHn", {"C": m, "H": n})
    t = old.thermo
    sp.thermo = ct.NasaPoly2(t.min_temp, t.max_temp, t.reference_pressure, np.concatenate([[t.coeffs[0]], high, low]))
    sp.transport = old.transport
    species = [sp if s.name == "CmHn" else s for s in base.species()]
    reactions = []
    for r in base.reactions():
        if "CmHn" in r.reactants:
            new = ct.Reaction(equation=f"CmHn + {0.5 * m + 0.25 * n:g} O2 => {m} CO + {0.5 * n:g} H2O", rate=r.rate)
            new.orders = r.orders
            r = new
        reactions.append(r)
    return ct.Solution(thermo="ideal-gas", kinetics="gas", transport_model="mixture-averaged",
                       species=species, reactions=reactions)

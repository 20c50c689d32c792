# Jones & Lindstedt (1988), "Global reaction schemes for hydrocarbon combustion", Combust. Flame
# 73:233-249: the four-step methane scheme, constants in the units of the paper (mol, cm,
# cal/mol). Step 3 (water-gas shift, mass action) is reversible through the equilibrium constant
# of the thermo data; Cantera allows reaction orders only on irreversible reactions, so step 4
# (H2 oxidation, orders 0.25 and 1.5) is written irreversible: near equilibrium at flame
# temperatures (above about 2200 K) it overshoots H2O dissociation. Step 4 is also the H2 oxidation
# the bed-volatile schemes use.
description: Jones-Lindstedt 1988 four-step methane (step 4 irreversible).
units: {length: cm, quantity: mol, activation-energy: cal/mol}

phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, C, N, Ar]
  species:
  - gri30.yaml/species: [CH4, O2, H2O, CO, CO2, H2, N2, AR]
  kinetics: gas
  reactions: all
  transport: mixture-averaged
  state: {T: 300.0, P: 1 atm}

reactions:
- equation: CH4 + 0.5 O2 => CO + 2 H2
  rate-constant: {A: 4.4e+11, b: 0.0, Ea: 3.0e+04}
  orders: {CH4: 0.5, O2: 1.25}
- equation: CH4 + H2O => CO + 3 H2
  rate-constant: {A: 3.0e+08, b: 0.0, Ea: 3.0e+04}
- equation: CO + H2O <=> CO2 + H2
  rate-constant: {A: 2.75e+09, b: 0.0, Ea: 2.0e+04}
- equation: H2 + 0.5 O2 => H2O
  rate-constant: {A: 6.8e+15, b: -1.0, Ea: 4.0e+04}
  orders: {H2: 0.25, O2: 1.5}

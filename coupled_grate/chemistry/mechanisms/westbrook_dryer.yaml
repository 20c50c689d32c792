# Westbrook & Dryer (1981), "Simplified reaction mechanisms for the oxidation of hydrocarbon
# fuels in flames", Combust. Sci. Technol. 27:31-43: the two-step methane scheme (CH4 to CO and
# H2O, CO to CO2 with its reverse), constants in the units of the paper (mol, cm, kcal/mol).
# The CH4^-0.3 order makes the rate grow without bound as CH4 runs out: the fast path and the
# reactor regularise orders below one (chemistry/rates.py); Cantera uses the bare power law.
description: Westbrook-Dryer 1981 two-step methane.
units: {length: cm, quantity: mol, activation-energy: kcal/mol}

phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, C, N, Ar]
  species:
  - gri30.yaml/species: [CH4, O2, H2O, CO, CO2, N2, AR]
  kinetics: gas
  reactions: all
  transport: mixture-averaged
  state: {T: 300.0, P: 1 atm}

reactions:
- equation: CH4 + 1.5 O2 => CO + 2 H2O
  rate-constant: {A: 2.8e+09, b: 0.0, Ea: 48.4}
  orders: {CH4: -0.3, O2: 1.3}
  negative-orders: true
# k_CO = 10^14.6 exp(-40 kcal/mol / RT) [CO][H2O]^0.5[O2]^0.25, reverse 5e8 exp(-40/RT) [CO2]
- equation: CO + 0.5 O2 => CO2
  rate-constant: {A: 3.981071705534972e+14, b: 0.0, Ea: 40.0}
  orders: {CO: 1.0, H2O: 0.5, O2: 0.25}
  nonreactant-orders: true
- equation: CO2 => CO + 0.5 O2
  rate-constant: {A: 5.0e+08, b: 0.0, Ea: 40.0}

# The dissertation's global gas-phase scheme (seeds/001..., section 3-3-3, Eq. 3-10 to 3-13):
# a representative hydrocarbon CmHn burnt to CO and H2O, and CO burnt to CO2. Every constant is
# written in the units of its source; Cantera converts them (kmol, m, J/kmol inside).
description: >-
  Dissertation global scheme, Eq. 3-10 to 3-13, with the published rate forms restored
  (seeds/README: Eq. 3-12 is Howard et al. 1973, Eq. 3-13 the hydrocarbon rate of Yang et al.'s
  FLIC bed model). CmHn: composition C2H4, its thermo that of C2H4 (GRI-Mech 3.0) until a fuel's
  volatile heating value replaces it (coupled_grate/chemistry/hydrocarbon.py).
units: {length: m, quantity: kmol, activation-energy: K}

phases:
- name: gas
  thermo: ideal-gas
  elements: [O, H, C, N, Ar]
  species:
  - gri30.yaml/species: [O2, H2O, CO, CO2, N2, AR]
  - species: [CmHn]
  kinetics: gas
  reactions: all
  transport: mixture-averaged
  state: {T: 300.0, P: 1 atm}

species:
- name: CmHn
  composition: {C: 2, H: 4}
  note: representative volatile hydrocarbon, Eq. 3-10; thermo replaced by hydrocarbon.py per fuel
  thermo:
    model: NASA7
    temperature-ranges: [200.0, 1000.0, 3500.0]
    data:
    - [3.95920148, -7.57052247e-03, 5.70990292e-05, -6.91588753e-08, 2.69884373e-11,
       5089.77593, 4.09733096]
    - [2.03611116, 0.0146454151, -6.71077915e-06, 1.47222923e-09, -1.25706061e-13,
       4939.88614, 10.3053693]
  transport:
    model: gas
    geometry: nonlinear
    well-depth: 280.8
    diameter: 3.971
    rotational-relaxation: 1.5

reactions:
# Eq. 3-10 with the rate of Eq. 3-13 as Yang et al. (FLIC) use it:
#   R = 59.8 T P^0.3 [CmHn]^0.5 [O2] exp(-12200 / T),  [.] in kmol/m3, P in Pa, R in kmol/m3/s.
# The dissertation prints [H2O]^0.5 for [CmHn]^0.5: a rate that does not fall as the fuel runs out
# cannot be right; we take the FLIC form. The units are not printed; we read them as SI (kmol/m3,
# Pa), as the same table's CO rate is (Eq. 3-12, A = 1.3e11 m3/kmol/s): at 1200 K with 5 % CmHn and
# 10 % O2 the fuel lasts about 0.3 s (the cgs reading gives minutes, not a flame).
# P^0.3 is written as a PLOG whose two Arrhenius rates are 59.8 P_i^0.3: ln k is linear in ln P,
# so k = 59.8 T P^0.3 exp(-12200/T) exactly for 0.1 atm <= P <= 10 atm (clamped outside).
- equation: CmHn + 2 O2 => 2 CO + 2 H2O
  type: pressure-dependent-Arrhenius
  rate-constants:
  - {P: 10132.5 Pa, A: 951.5161582924193 m^1.5/kmol^0.5/s, b: 1.0, Ea: 12200.0 K}
  - {P: 1013250.0 Pa, A: 3788.0540551372865 m^1.5/kmol^0.5/s, b: 1.0, Ea: 12200.0 K}
  orders: {CmHn: 0.5, O2: 1.0}
# Eq. 3-11 with the rate of Eq. 3-12: Howard, Williams & Fine (1973), 14th Symp. (Int.) Combust.,
#   R = 1.3e14 [CO] [H2O]^0.5 [O2]^0.5 exp(-30 kcal/mol / R T),  [.] in mol/cm3, R in mol/cm3/s.
- equation: CO + 0.5 O2 => CO2
  rate-constant: {A: 1.3e+14 cm^3/mol/s, b: 0.0, Ea: 30.0 kcal/mol}
  orders: {CO: 1.0, H2O: 0.5, O2: 0.5}
  nonreactant-orders: true

"""Gas-phase chemistry: Cantera mechanisms (mechanisms/*.yaml, the registry of every rate constant
with its units and source), a compiled rate path checked against Cantera (rates.py, thermo.py),
and a stiff constant-pressure reactor for operator splitting (reactor.py). Imported only by scenes
that burn gas."""

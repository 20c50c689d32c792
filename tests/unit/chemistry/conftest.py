"""States for the chemistry tests: random points of 300-2500 K, 0.5-2 atm and the whole
composition simplex, a third of the species set to exactly zero."""
import numpy as np
import pytest

ct = pytest.importorskip("cantera")


def random_states(gas, count, seed=0):
    """[(T, P, X)] with X on the simplex, zeros included."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(count):
        T = rng.uniform(300.0, 2500.0)
        P = rng.uniform(0.5, 2.0) * ct.one_atm
        X = rng.dirichlet(np.full(gas.n_species, 0.5))
        X[rng.random(gas.n_species) < 0.3] = 0.0
        if X.sum() == 0.0:
            X[rng.integers(gas.n_species)] = 1.0
        states.append((T, P, X / X.sum()))
    return states

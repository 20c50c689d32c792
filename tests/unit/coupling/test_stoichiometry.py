"""The air ratio and the O2 of complete burnout from element flows (by hand: methane in air)."""
from __future__ import annotations

import pytest

from coupled_grate.coupling.stoichiometry import flue_of_atoms


@pytest.mark.parametrize("lam", [1.0, 1.2, 2.0])
def test_methane_in_air(lam):
    """CH4 + 2 lam (O2 + 3.76 N2) -> CO2 + 2 H2O + 2 (lam - 1) O2 + 7.52 lam N2."""
    o2, n2 = 2.0 * lam, 7.52 * lam
    f = flue_of_atoms([1.0, 4.0, 2.0 * o2, 2.0 * n2], ["C", "H", "O", "N"])
    dry = 1.0 + 2.0 * (lam - 1.0) + n2
    assert f["lambda"] == pytest.approx(lam, rel=1e-14)
    assert f["X_O2_dry"] == pytest.approx(2.0 * (lam - 1.0) / dry, abs=1e-15)
    assert f["X_O2_wet"] == pytest.approx(2.0 * (lam - 1.0) / (dry + 2.0), abs=1e-15)

"""The coupled loop on the DEM beds (slow): the lab rig switched to the DEM (bed.model = "dem")
and the dissertation's reverse-acting and roller grates under the WtE freeboard, each for a few
short coupling intervals after the DEM's settling, the WtE furnace coarsened to 10 x 15 cells:
- the coupled system's mass and the exchange's gas close to round-off: each interval ends on a
  whole conversion step (loop._bed_end), so its mean gas is exactly what the bed released in it;
- the elements to the freeboard's march tolerance (1e-3 relative change per residence time), the
  energy to the radiation the lagged bed takes from the interval before;
- the loop's intervals are the bed's to half a conversion step (the lab's DEM step, 3.3e-6 s, does
  not divide its 0.1 s conversion step: the bed ends 4.4e-5 s past the loop)."""
from __future__ import annotations

import pytest

from coupled_grate.scene.build import build_coupled
from tests.conftest import scene

WTE = dict(time__end=6.0, coupling__ignition=4.0, coupling__interval=1.0, freeboard__furnace__nx=10,
           freeboard__furnace__ny=15)
CASES = {"lab_dem": ("lab_pellet_grate_coupled", dict(bed__model='"dem"', time__end=12.0, coupling__ignition=4.0,
                                                     coupling__interval=2.0)),
         "reverse_acting": ("reverse_acting_grate_coupled", WTE),
         "roller": ("roller_grate_coupled", WTE)}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_a_dem_bed_couples_balanced(case):
    name, changes = CASES[case]
    s = scene(name, **changes)
    model = build_coupled(s)
    model.advance(s.time.end)
    b = model.coupled_balance()
    assert model.coupled and model.exchanges == 1 + round((s.time.end - s.coupling.ignition) / s.coupling.interval)
    assert abs(model.bed.time - s.time.end) <= 0.5 * model.bed.conversion_dt
    assert abs(b["mass"]) < 1e-12 and abs(b["gas"]) < 1e-12 and abs(b["gas_enthalpy"]) < 1e-12   # measured 2e-14
    assert max(abs(v) for v in b["elements"].values()) < 1e-3
    assert abs(b["energy"] + b["radiation"]) < 2e-3

"""Every model follows core/model.py's contract (what Simulation, the run file, the checkpoints
and the coupled loop call), and the exchanging ones their side of the exchange."""
from __future__ import annotations

import pytest

from coupled_grate.core.model import BED_EXCHANGE, CONTRACT, FREEBOARD_EXCHANGE, Model, missing
from tests.conftest import bed, scene


@pytest.mark.parametrize("name, changes, exchange", [
    ("sousa_continuous", {}, ()),
    ("lab_pellet_grate_burning", {"bed__model": '"continuum"'}, BED_EXCHANGE),
    ("lab_pellet_grate_burning", {}, BED_EXCHANGE),
    ("single_particle_pellet", {}, ()),
])
def test_beds_follow_the_contract(name, changes, exchange):
    m = bed(name, **changes)
    assert isinstance(m, Model) and missing(m, CONTRACT + exchange) == []


def test_the_freeboard_and_the_coupled_model_follow_it():
    from coupled_grate.scene.build import build_coupled
    c = build_coupled(scene("lab_pellet_grate_coupled", freeboard__furnace__nx=4, freeboard__furnace__ny=8))
    assert missing(c) == [] and isinstance(c, Model)
    assert missing(c.freeboard, CONTRACT + FREEBOARD_EXCHANGE) == []
    grid = c.grid_description()
    assert set(grid) == {"bed", "freeboard", "exchange", "attrs"}

"""The grate scenes on the DEM, short: each builds, prepares its bed, runs, keeps its mass balance
and moves its grate as its kinematics say."""
import numpy as np
import pytest

from tests.conftest import bed



@pytest.mark.parametrize("name, region", [("roller_grate", "[0.15, 1.3]"),
                                          ("reverse_acting_grate", "[0.31, 1.3]"),
                                          ("forward_acting_grate", "[0.31, 1.3]"),
                                          ("lab_vibrating_grate_dem", "[0.03, 0.3]")])
def test_grate_scene_runs_a_short_while_with_its_bed_on_the_grate(name, region):
    m = bed(name, bed__initial__settle=0.2, bed__initial__region=region)
    s = m.system
    n0 = s.n
    assert n0 > 30
    m.advance(0.3)
    b = m.balance()
    assert abs(b["residual"]) < 1e-12 * (b["initial"] + b["fed"])
    assert np.isfinite(s.vx).all() and s.n >= 0.95 * n0           # the bed stays on its grate
    assert m.max_overlap() < 1.0


def test_the_reverse_acting_bars_stroke_upstream_and_the_forward_acting_ones_downstream():
    from coupled_grate.bed.dem.walls import VX
    for name, sign in (("reverse_acting_grate", -1.0), ("forward_acting_grate", 1.0)):
        m = bed(name, bed__initial__shape='"empty"', bed__feeder__rate=0.0)
        moving = m.system.wall_law == 3                           # the stroke law
        assert moving.sum() == 2 * 7                              # face and nose of bars 2, 4, ..., 14
        m.advance(1.0)
        assert np.all(np.sign(m.system.walls[moving, VX]) == sign)

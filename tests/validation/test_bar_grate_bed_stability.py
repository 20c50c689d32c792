"""On the reverse-acting grate (26 deg line, faces at 13 deg), a bed of smooth spheres with the
dissertation's friction (mu = 0.5, no rolling resistance) does not stay: it avalanches; rolling
resistance mu_r = 0.3 holds it. The evidence for the choice in scenes/reverse_acting_grate.toml."""
import numpy as np
import pytest

from tests.conftest import bed


def downstream_speed(mu_r):
    m = bed("reverse_acting_grate", bed__particle_particle__rolling_friction=mu_r,
            bed__particle_wall__rolling_friction=mu_r, bed__initial__region="[0.31, 3.0]",
            bed__initial__settle=0.5, bed__feeder__rate=0.0, bed__parallel="false")
    m.advance(1.5)
    s = m.system
    along = np.array([np.cos(np.radians(26.0)), -np.sin(np.radians(26.0))])
    return float(np.mean(s.vx * along[0] + s.vy * along[1]))


@pytest.mark.slow
def test_smooth_spheres_avalanche_down_the_reverse_acting_grate_and_rolling_resistance_holds_them():
    smooth, rough = downstream_speed(0.0), downstream_speed(0.3)
    assert smooth > 0.2                   # m/s: the bed flows down the grate (bars move at 0.01 m/s)
    assert abs(rough) < 0.02              # at rest but for the strokes

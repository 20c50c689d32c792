"""The continuum bed on whole scenes: conservation, the still-grate heap angle, vibration, stability."""
import math

import numpy as np
import pytest

from coupled_grate.bed.continuum import measures
from coupled_grate.bed.continuum.measures import flank_angle
from coupled_grate.core.diagnostics import NumericalFailure

from ..conftest import bed, scene


def centre_of_mass(m):
    return measures.centre_of_mass(m.col_mass, (np.arange(m.nx) + 0.5) * m.dx)


def test_mass_is_conserved_over_a_whole_run():
    """fed = in bed + out + airborne, to 1e-12 relative, over two vibration cycles with feeding."""
    m = bed("sousa_continuous", time__end=125.0)
    m.advance(125.0)
    b = m.balance()
    assert b["fed"] > 0.4 and b["out_bed"] > 0.0
    assert abs(b["residual"]) / (b["initial"] + b["fed"]) < 1e-12
    assert np.all(m.col_mass >= -1e-15)


def test_still_grate_heap_reaches_the_equilibrium_angle():
    """Fed particles stop only where tan(alpha) < mu_d (Eq. 3); the bed itself rests while
    tan(theta) + K tan(alpha - theta) <= mu (Eq. 5-6 with the pressure of Eq. 4). The heap's surface
    therefore ends at alpha_eq = min(atan(mu_d), theta + atan((mu - tan(theta)) / K)).
    The heap grows in stick-slip cycles (built up to alpha_bed, an avalanche, built up again), as
    real heaps swing between their angle of repose and of maximum stability; the test takes the
    mean of the fitted flank angle over the second half of the run."""
    s = scene("sousa_still_grate_feed")
    m = bed("sousa_still_grate_feed")
    th, mu, k = s.grate.inclination, s.bed.friction, s.bed.earth_pressure
    predicted = min(math.degrees(math.atan(s.pellets.surface_friction)),
                    math.degrees(th + math.atan((mu - math.tan(th)) / k)))
    angles = []
    for t in np.arange(150.0, s.time.end + 1e-9, 10.0):
        m.advance(t)
        angles.append(flank_angle(m.surface_height(), (np.arange(m.nx) + 0.5) * m.dx, th))
    assert abs(np.mean(angles) - predicted) < 2.0, (angles, predicted)
    assert max(angles) < math.degrees(th + math.atan((mu - math.tan(th)) / k)) + 0.5
    assert m.balance()["bed"] > 0.9 * m.balance()["fed"]   # the heap keeps what it is fed


def test_initial_bed_below_its_yield_stays_at_rest():
    """No vibration: the paper's 30 deg initial bed on its 20 deg grate must not move (static yield)."""
    m = bed("sousa_continuous", grate__vibration__law='"none"', feed__rate=0.0, time__end=5.0)
    before = m.col_mass.copy()
    m.advance(5.0)
    assert np.array_equal(m.col_mass, before) and not m.u.any()


def test_vibration_moves_the_bed_down_the_grate_into_a_pile():
    """The paper's test ii (Fig. 4): the centre of mass moves down the grate, the surface turns from
    a plane into a pile (its crest leaves the inlet wall), most in the first vibration period."""
    m = bed("sousa_vibration_only")
    h0 = m.surface_height()
    com = [centre_of_mass(m)]
    for t in (5.0, 10.0):
        m.advance(t)
        com.append(centre_of_mass(m))
    h = m.surface_height()
    assert np.argmax(h0) == 0 and np.argmax(h) > m.nx // 4
    assert com[1] > com[0] + 0.02 and com[2] > com[1]
    assert com[1] - com[0] > com[2] - com[1]            # "the larger variation in the first period"
    assert m.balance()["out_bed"] > 0.0


@pytest.mark.parametrize("changes, may_stop", [
    (dict(grate__vibration__frequency=20.0), False),          # a_v = 79 m/s2, eight times g
    (dict(bed__friction=0.0, pellets__surface_friction=0.0), False),
    (dict(feed__rate=0.037), True),                           # ten times the feed: may fill the grid
    (dict(grate__inclination_deg=0.0, bed__initial__surface_angle_deg=10.0), False),
    (dict(grate__inclination_deg=45.0, bed__initial__shape='"layer"', bed__initial__thickness=0.03), False),
    (dict(time__dt=0.1, grate__vibration__law='"none"', feed__rate=0.0, bed__friction=0.0,
          grate__inclination_deg=45.0, bed__initial__shape='"layer"', bed__initial__thickness=0.03,
          bed__initial__length=0.25), False),                 # a coarse step on a free-sliding bed
], ids=["20rps", "mu0", "feed_x10", "flat_grate", "grate_45deg", "coarse_dt_mu0"])
def test_extreme_cases_stay_finite_or_stop_clearly(changes, may_stop):
    m = bed("sousa_continuous", time__end=70.0, **changes)
    try:
        m.advance(70.0)
    except NumericalFailure as e:
        assert may_stop, str(e)
        assert "raise bed.height" in str(e)                   # the one way such a run may stop
        return
    b = m.balance()
    assert np.isfinite(m.u).all() and np.isfinite(m.v).all() and np.all(m.col_mass >= 0.0)
    assert abs(b["residual"]) / (b["initial"] + b["fed"]) < 1e-12

"""A heap poured from a point source onto a flat floor: its repose angle grows with friction."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from dem_repose import MU_R, pour  # noqa: E402

from coupled_grate.bed.dem.measures import heap_angle  # noqa: E402


@pytest.mark.slow
def test_repose_angle_grows_with_friction():
    """mu = 0.05, 0.3, 1.0 (rolling resistance 0.1): the fitted angle rises each time (the
    benchmark measures 1.8, 13.8, 18.1, 23.1 deg at mu = 0.05, 0.2, 0.5, 1.0)."""
    angles = []
    for mu in (0.05, 0.3, 1.0):
        s = pour(mu, mu_r=MU_R, n=300)
        angles.append(heap_angle(s.x, s.y, s.r, 0.007))
    assert angles[0] < angles[1] < angles[2], angles
    assert angles[0] < 8.0 and angles[2] > 15.0, angles

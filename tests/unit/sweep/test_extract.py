"""The sweep's named outputs on records whose answers are known by hand: means over the run's
last fifth, a front with nothing left counted at the grate's head, mole fractions on a dry
basis, Little's law on a bed in steady throughput, residence times from an outflow log; and a
name the run file cannot give is an error naming it."""
from __future__ import annotations

import numpy as np
import pytest

from coupled_grate.output.read import Run
from coupled_grate.sweep.extract import check_output, extract

T = np.linspace(0.0, 100.0, 11)                 # records every 10 s: the last fifth is t >= 80 s


def run(tasks, grid=None, attrs=None, logs=None):
    return Run("r.h5", T, np.arange(len(T)), tasks, grid or {}, attrs or {}, {}, None, logs or {})


def test_fluctuating_outputs_are_means_of_the_last_fifth_and_a_missing_front_counts_at_zero():
    x = np.array([0.1] * 8 + [0.3, -1.0, 0.2])
    r = run({"bed/x_burnt": x, "bed/T_max": np.linspace(300, 1300, 11)})
    out = extract(["x_burnt", "T_max"], r)
    assert out["x_burnt"] == pytest.approx((0.3 + 0.0 + 0.2) / 3, abs=1e-15)
    assert out["T_max"] == 1300.0


def test_exit_mole_fractions_wet_and_dry():
    X = np.tile([0.10, 0.20, 0.70], (11, 1))                            # O2, H2O, N2
    r = run({"freeboard/exit_X": X}, attrs={"freeboard/species": "O2,H2O,N2"})
    out = extract(["exit_X(O2)", "exit_X_dry(O2)", "exit_X_dry(N2)"], r)
    assert out["exit_X(O2)"] == pytest.approx(0.10) and out["exit_X_dry(O2)"] == pytest.approx(0.125)
    assert out["exit_X_dry(N2)"] == pytest.approx(0.875)
    with pytest.raises(KeyError, match="has no 'CO'"):
        extract(["exit_X(CO)"], r)


def test_littles_law_on_a_bed_in_steady_throughput():
    """2 kg on the grate, 0.01 kg/s through it: a mean residence time of 200 s."""
    r = run({"bed_mass": np.full(11, 2.0), "out_mass": 0.01 * T})
    out = extract(["outflow_rate", "holdup_time"], r)
    assert out["outflow_rate"] == pytest.approx(0.01) and out["holdup_time"] == pytest.approx(200.0)


def test_residence_times_per_class_from_the_outflow_log():
    log = np.array([[1, 0.0, 50.0, 1e-3, 0.005], [2, 10.0, 70.0, 1e-3, 0.005], [3, 0.0, 90.0, 1e-3, 0.01]])
    r = run({}, grid={"classes": np.array([0.01, 0.02])}, logs={"outflow": log})
    out = extract(["residence_time(0)", "residence_time(1)", "residence_time"], r)
    assert (out["residence_time(0)"], out["residence_time(1)"], out["residence_time"]) == (55.0, 90.0, 200.0 / 3)


def test_outputs_are_checked_by_name():
    assert check_output("exit_X_dry(O2)") is None and check_output("wall_time") is None
    assert "did you mean 'x_burnt'" in check_output("x_burn")
    assert "give the species" in check_output("exit_X")

"""The steady-throughput criterion of a fed bed (analysis/balance.py) on a bed whose outflow lags
its feed as a first-order system: fed = R t, out rate R (1 - exp(-t / tau))."""
import math

import numpy as np
import pytest

from coupled_grate.analysis.balance import steady_throughput_since, throughput_ratio

R, TAU, W = 0.1, 300.0, 100.0


def lagged(t):
    return R * t, R * (t - TAU * (1.0 - np.exp(-t / TAU)))


def test_the_throughput_ratio_of_a_lagged_outflow_is_the_analytic_window_mean():
    """out / fed over the trailing window: 1 - tau exp(-t / tau) (exp(W / tau) - 1) / W, exactly
    (the cumulative series are interpolated linearly between records; here records every 1 s of
    smooth series: error below 1e-5); nan before the window fits."""
    t = np.arange(0.0, 2000.0 + 0.5, 1.0)
    ratio = throughput_ratio(t, *lagged(t), window=W)
    assert np.isnan(ratio[t < W - 1e-9]).all()
    k = t >= W
    exact = 1.0 - TAU * np.exp(-t[k] / TAU) * math.expm1(W / TAU) / W
    assert np.allclose(ratio[k], exact, atol=1e-12)


def test_steady_from_where_the_window_mean_passes_the_tolerance():
    """It stays within 5 % from t* = -tau ln(0.05 W / (tau (exp(W / tau) - 1))) = 950 s on: found
    to within one record (5 s); not steady at all when the run ends before it."""
    t = np.arange(0.0, 2000.0 + 0.5, 5.0)
    t_star = -TAU * math.log(0.05 * W / (TAU * math.expm1(W / TAU)))
    assert steady_throughput_since(t, *lagged(t), window=W, tolerance=0.05) == pytest.approx(t_star, abs=5.0)
    short = t[t <= 900.0]
    assert math.isnan(steady_throughput_since(short, *lagged(short), window=W, tolerance=0.05))

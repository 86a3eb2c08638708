"""The shared path metrics (Sec. 3.4, 4.3.3, eq. 4.21) on signals with known answers."""

import math

import numpy as np
import pytest

from tools.metrics import convergence_time, path_metrics


def test_convergence_time_overshoot_and_rudder_statistics():
    t = np.linspace(0.0, 100.0, 1001)
    e = 100.0 * np.exp(-t / 10.0) - 5.0 * np.exp(-((t - 50.0) / 5.0) ** 2)  # dips to -5 m
    delta = np.radians(10.0) * np.sin(2 * math.pi * t / 20.0)
    m = path_metrics(t, e, delta)
    # 100 exp(-t/10) = 10 at t = 23.03 s (the dip stays inside 10 m)
    assert m["t_con_s"] == pytest.approx(23.1, abs=0.1)
    assert m["e_overshoot_m"] == pytest.approx(5.0 - 100 * math.exp(-5.0), abs=0.01)
    assert m["rudder_max_deg"] == pytest.approx(10.0, abs=1e-3)
    assert m["rudder_rms_deg"] == pytest.approx(10.0 / math.sqrt(2), rel=2e-3)
    # d/dt 10 sin(2 pi t / 20) has RMS 10 (2 pi / 20) / sqrt 2 deg/s
    assert m["rudder_rate_rms_degps"] == pytest.approx(10 * math.pi / 10 / math.sqrt(2),
                                                       rel=2e-3)
    assert m["roll_max_deg"] is None and m["converged"]


def test_roll_rms_is_4_21_and_non_convergence_is_none():
    t = np.linspace(0.0, 10.0, 10001)
    phi = np.radians(4.0) * np.ones_like(t)
    m = path_metrics(t, np.full_like(t, 50.0), np.zeros_like(t), phi)
    assert m["roll_rms_deg"] == pytest.approx(4.0, rel=1e-9)
    assert m["roll_max_deg"] == pytest.approx(4.0)
    assert m["t_con_s"] is None and not m["converged"]
    assert math.isnan(convergence_time(t, np.full_like(t, 50.0), 10.0))
    assert convergence_time(t, np.zeros_like(t), 10.0) == 0.0


def test_non_finite_e_counts_as_above_the_threshold():
    t = np.linspace(0.0, 100.0, 101)
    e = 100.0 * np.exp(-t / 10.0)  # below 10 m from t = 24 s
    assert convergence_time(t, e, 10.0) == pytest.approx(24.0)
    blown = e.copy()
    blown[-1] = math.nan  # the run ends in NaN: not converged
    assert math.isnan(convergence_time(t, blown, 10.0))
    m = path_metrics(t, blown, np.zeros_like(t))
    assert m["t_con_s"] is None and m["converged"] is False
    gap = e.copy()
    gap[60] = math.inf  # a non-finite sample mid-run: converged only after it (t = 61 s)
    assert convergence_time(t, gap, 10.0) == pytest.approx(61.0)
    gap[60] = math.nan
    assert path_metrics(t, gap, np.zeros_like(t))["t_con_s"] == pytest.approx(61.0)

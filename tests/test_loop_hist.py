"""The wake-up lateness histogram behind the SIL summary and the real-time benchmark."""

import pytest

from firmware_py.tasks import LatenessHistogram


def test_percentiles_never_exceed_the_maximum():
    h = LatenessHistogram()
    for _ in range(100):
        h.add(0.0)  # lock-step: every tick exactly on time
    s = h.summary()
    assert s["p50_us"] == s["p99_us"] == s["max_us"] == 0.0


def test_percentiles_of_a_known_distribution():
    h = LatenessHistogram(max_us=1000)
    for k in range(1000):
        h.add(k * 1e-6 + 0.5e-6)  # 0.5, 1.5, ..., 999.5 us: one per 1 us bin
    assert h.percentile_us(50.0) == pytest.approx(500.0)   # upper edge of bin 499
    assert h.percentile_us(99.0) == pytest.approx(990.0)
    assert h.summary()["max_us"] == pytest.approx(999.5)
    h.add(5.0)  # a 5 s stall: clipped into the last bin, but the maximum is kept
    assert h.summary()["max_us"] == pytest.approx(5e6)
    assert h.count == 1001

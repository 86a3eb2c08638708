"""Irregular seas for the S175 test-bed (Sections 2.2-2.3): JONSWAP, spreading, RAO loads, drift.

See docs/waves.md. ``WaveField`` is the ``loads(t, x)`` callable of ``S175Simulator``.
"""

from sim_bridge.waves.drift import DriftLoads, mean_drift_loads
from sim_bridge.waves.field import WaveField, sea_state_5
from sim_bridge.waves.free_roll import FreeRollResult, free_roll, shaft_rpm_for_speed
from sim_bridge.waves.params import (
    DriftParams,
    SeaStateParams,
    WaveLoadParams,
    WaveParams,
    load_wave_params,
)

__all__ = ["DriftLoads", "DriftParams", "FreeRollResult", "SeaStateParams", "WaveField",
           "WaveLoadParams", "WaveParams", "free_roll", "load_wave_params", "mean_drift_loads",
           "sea_state_5", "shaft_rpm_for_speed"]

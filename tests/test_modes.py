"""Mode manager rules (firmware_py/modes.py) and the failsafe monitor's thresholds."""

import math

import pytest

from firmware_py.config import load_onboard_params
from firmware_py.failsafes import (
    CONTROLLER,
    ENC_PORT,
    FIX_LOST,
    FIX_STALE,
    OPERATOR,
    RF_STALE,
    TACH_STBD,
    WATCHDOG,
    FailsafeMonitor,
)
from firmware_py.modes import ModeManager

M, A, H = 0, 1, 2
FS = load_onboard_params().failsafe


def test_starts_in_manual_and_a_switch_left_in_auto_does_nothing():
    mm = ModeManager()
    assert mm.mode == M
    assert mm.update(0.0, A, 0, True, False) == M  # not armed at power-up
    assert mm.refusals[0].reason.startswith("AUTO refused: move the switch")
    assert mm.update(0.1, A, 0, True, False) == M and len(mm.refusals) == 1  # logged once
    mm.update(0.2, M, 0, True, False)
    assert mm.update(0.3, A, 0, True, False) == A
    assert [(t.from_mode, t.to_mode, t.reason) for t in mm.transitions] == [
        ("MANUAL", "AUTO", "operator switch")]


def test_auto_needs_a_path_and_no_failsafe_and_one_attempt_per_edge():
    mm = ModeManager()
    mm.update(0.0, M, 0, True, False)
    assert mm.update(0.1, A, FIX_STALE, True, False) == M
    assert "fix_stale" in mm.refusals[-1].reason
    assert mm.update(0.2, A, 0, True, False) == M  # the attempt was used: cycle the switch
    mm.update(0.3, H, 0, True, False)
    assert mm.update(0.4, A, 0, False, False) == H
    assert mm.refusals[-1].reason.startswith("AUTO refused: no valid path")


def test_switch_always_wins_over_failsafes():
    mm = ModeManager()
    assert mm.update(0.0, M, ENC_PORT | FIX_LOST, True, False) == M
    assert mm.update(0.1, H, CONTROLLER, True, False) == H
    assert mm.update(0.2, M, WATCHDOG, True, False) == M


def test_recoverable_failsafe_suspends_auto_and_resumes():
    mm = ModeManager()
    mm.update(0.0, M, 0, True, False)
    mm.update(0.1, A, 0, True, False)
    assert mm.update(1.0, A, FIX_STALE, True, False) == H
    assert mm.suspended
    assert mm.update(1.5, A, FIX_STALE | RF_STALE, True, False) == H
    assert mm.update(2.0, A, 0, True, False) == A
    assert mm.transitions[-1].reason == "resumed: failsafe cleared"


def test_outage_disarms_and_needs_the_operator():
    mm = ModeManager()
    mm.update(0.0, M, 0, True, False)
    mm.update(0.1, A, 0, True, False)
    mm.update(1.0, A, FIX_STALE, True, False)
    assert mm.update(4.0, A, FIX_STALE | FIX_LOST, True, False) == H and not mm.suspended
    assert mm.update(9.0, A, 0, True, False) == H  # cleared, but no automatic resume
    mm.update(9.5, H, 0, True, False)
    assert mm.update(10.0, A, 0, True, False) == A


def test_operator_link_loss_holds_from_any_mode_and_disarms():
    mm = ModeManager()
    mm.update(0.0, M, 0, True, False)
    assert mm.update(0.1, M, OPERATOR, True, False) == H
    assert mm.update(0.2, A, 0, True, False) == H  # back, switch in AUTO: not armed
    assert mm.update(0.3, M, 0, True, False) == M


def test_path_end_holds_and_disarms():
    mm = ModeManager()
    mm.update(0.0, M, 0, True, False)
    mm.update(0.1, A, 0, True, False)
    assert mm.update(5.0, A, 0, True, True) == H
    assert mm.transitions[-1].reason == "path finished"
    assert mm.update(5.1, A, 0, True, False) == H


def _monitor_run(mon, t_end, dt=0.001, **kw):
    args = dict(fix_age=0.05, rf_age=0.05, rf_ok=True, op_age=0.01, op_ok=True,
                enc_port=0.0, enc_stbd=0.0, v_port=0.0, v_stbd=0.0, tach_port=1000.0,
                tach_stbd=1000.0, lateness_s=0.0)
    t = kw.pop("t0", 0.0)
    trips = {}
    while t < t_end:
        vals = {k: (v(t) if callable(v) else v) for k, v in {**args, **kw}.items()}
        before = mon.active
        mon.update(t, **vals)
        for bit in (FIX_STALE, FIX_LOST, ENC_PORT, TACH_STBD, WATCHDOG):
            if mon.active & bit and not before & bit:
                trips[bit] = t
        t += dt
    return trips


def test_fix_stale_lost_and_recovery_thresholds():
    mon = FailsafeMonitor(FS)
    outage = (10.0, 20.0)

    def age(t):
        return t - outage[0] + 0.05 if outage[0] <= t < outage[1] else 0.05
    trips = _monitor_run(mon, 25.0, fix_age=age)
    # trips when the age passes 0.25 s (0.2 s into the outage) and 3 s (2.95 s in)
    assert trips[FIX_STALE] == pytest.approx(10.2, abs=0.002)
    assert trips[FIX_LOST] == pytest.approx(12.95, abs=0.002)
    assert not mon.active & (FIX_STALE | FIX_LOST)  # cleared 1 s after the fixes came back


def test_encoder_frozen_range_and_tach_thresholds():
    mon = FailsafeMonitor(FS)
    # driven at 5 V with a reading stuck at 3 deg: fault after encoder_frozen_s = 0.25 s
    trips = _monitor_run(mon, 1.0, enc_port=math.radians(3.0), v_port=5.0)
    assert trips[ENC_PORT] == pytest.approx(0.25, abs=0.0015)
    assert "frozen at 3.00 deg" in mon.detail[ENC_PORT]
    mon = FailsafeMonitor(FS)  # against the stop (>= 29 deg) a still reading is fine
    assert ENC_PORT not in _monitor_run(mon, 1.0, enc_port=math.radians(30.0), v_port=5.0)
    mon = FailsafeMonitor(FS)  # out of range: after encoder_bad_ticks = 3 readings
    trips = _monitor_run(mon, 0.01, enc_port=math.radians(200.0))
    assert trips[ENC_PORT] == pytest.approx(0.002, abs=1e-9)
    mon = FailsafeMonitor(FS)
    trips = _monitor_run(mon, 0.01, tach_stbd=math.nan)
    assert trips[TACH_STBD] == pytest.approx(0.002, abs=1e-9)
    mon.rearm()
    assert mon.active & TACH_STBD  # hardware faults stay latched until reset_hardware
    mon.reset_hardware()
    assert not mon.active & TACH_STBD


def test_watchdog_trips_on_a_late_tick_and_clears_on_rearm():
    mon = FailsafeMonitor(FS)
    trips = _monitor_run(mon, 0.005, lateness_s=lambda t: 0.03 if t > 0.0025 else 0.0)
    assert trips[WATCHDOG] == pytest.approx(0.003, abs=1e-9)
    mon.rearm()
    assert not mon.active & WATCHDOG


def test_watchdog_trips_when_the_loop_cannot_keep_up():
    mon = FailsafeMonitor(FS)
    missed = {"n": 0}

    def count(t):  # 150 missed ticks per second from t = 1 s on
        missed["n"] = int(max(0.0, t - 1.0) * 150)
        return missed["n"]
    trips = _monitor_run(mon, 3.0, missed_ticks=count)
    assert 2.0 <= trips[WATCHDOG] <= 3.0  # the first full 1 s window above 100/s
    assert "ticks missed in 1 s" in mon.detail[WATCHDOG]

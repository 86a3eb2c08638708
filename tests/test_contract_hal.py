"""The HAL contract (hal/base.py), one suite for every backend (DESIGN.md #10).

Each backend registers a factory below. ``sim`` runs here; ``hw`` runs on the rig (marked
``hardware``, skipped without it) and ``replay`` once it exists. Behaviour the suite checks
that needs a physical response (a positive rudder command turns the rudder to positive
angles) holds on the real boat as well.
"""

import math

import pytest

from hal.base import Hal, HalClosedError, HalError
from hal.registry import BACKENDS, backend_class, open_hal
from hal.types import ActuatorCmd, ActuatorLimits, SensorFrame

FACTORIES = {
    "sim": lambda: open_hal("sim"),                         # lock-step simulated clock
    "sim-realtime": lambda: open_hal("sim", realtime=True),  # wall clock
}
# "hw" joins on the rig (pytest -m hardware), "replay" once it exists (later issues)


@pytest.fixture(params=sorted(FACTORIES))
def hal(request):
    h = FACTORIES[request.param]()
    yield h
    h.close()


@pytest.mark.hardware
def test_hardware_backend_runs_this_suite_on_the_rig():
    pytest.skip("needs the model boat's onboard computer and drivers (later issue)")


def _tick(h: Hal, k: int, dt: float = 0.001) -> SensorFrame:
    h.clock.sleep_until(k * dt) if not h.clock.realtime else h.clock.sleep_until(
        h.clock.now() + dt)
    return h.read_sensors()


def test_frame_is_typed_timestamped_and_reused(hal):
    f1 = _tick(hal, 1)
    assert isinstance(f1, SensorFrame)
    assert f1.t_s == pytest.approx(hal.clock.now(), abs=1e-3)
    f2 = _tick(hal, 2)
    assert f2 is f1  # the backend's preallocated frame, refilled in place
    snapshot = f2.copy()
    _tick(hal, 3)
    assert snapshot is not f2 and snapshot.t_s < f2.t_s
    for name in ("fix_x_m", "fix_age_s", "carriage_u_mps", "rudder_port_rad",
                 "prop_stbd_rpm", "op_rudder", "op_age_s"):
        assert isinstance(getattr(f2, name), float), name
    for name in ("fix_valid", "rudder_port_valid", "op_valid", "rf_link_ok", "op_link_ok"):
        assert isinstance(getattr(f2, name), bool), name
    assert f2.op_switch in (0, 1, 2)


def test_clock_is_monotonic_and_sleep_until_returns_after_the_deadline(hal):
    clock = hal.clock
    last = clock.now()
    for _ in range(1, 50):
        target = last + 0.001
        woke = clock.sleep_until(target)
        assert woke >= target
        assert clock.now() >= woke >= last
        last = woke


def test_ages_are_non_negative_and_sources_arrive(hal):
    seen_fix = seen_speed = False
    for k in range(1, 400):
        f = _tick(hal, k)
        assert f.fix_age_s >= 0.0 and f.carriage_age_s >= 0.0 and f.op_age_s >= 0.0
        seen_fix |= f.fix_valid
        seen_speed |= f.carriage_valid
    assert seen_fix and seen_speed  # within 0.4 s: a camera fix and a carriage speed


def test_limits_and_timeout_are_declared(hal):
    assert isinstance(hal.limits, ActuatorLimits)
    assert hal.limits.rudder_v_max > 0 and hal.limits.prop_v_max > hal.limits.prop_v_min
    assert 0.0 < hal.command_timeout_s <= 1.0


def test_bad_commands_never_raise(hal):
    for v in (math.nan, math.inf, -math.inf, 1e12, -1e12):
        hal.write_actuators(ActuatorCmd(0.0, v, v, v, v))
        _tick(hal, 1)


def test_write_copies_the_command(hal):
    cmd = ActuatorCmd(0.0, 6.0, 6.0, 0.0, 0.0)
    hal.write_actuators(cmd)
    cmd.rudder_port_v = cmd.rudder_stbd_v = -6.0  # mutating after the write changes nothing
    start = _tick(hal, 1).rudder_port_rad
    for k in range(2, 40):
        f = _tick(hal, k)
        if k % 20 == 0:
            hal.write_actuators(ActuatorCmd(0.0, 6.0, 6.0, 0.0, 0.0))
    assert f.rudder_port_rad > start  # +6 V turned the rudder to positive angles


def test_closed_backend_raises_and_close_is_idempotent(hal):
    hal.close()
    hal.close()
    with pytest.raises(HalClosedError):
        hal.read_sensors()
    with pytest.raises(HalClosedError):
        hal.write_actuators(ActuatorCmd())


def test_registry_names_backends_and_fails_clearly():
    assert set(BACKENDS) >= {"sim", "hw", "replay"}
    assert issubclass(backend_class("sim"), Hal)
    with pytest.raises(HalError, match=r"unknown HAL backend 'can0'.*known: hw, replay, sim"):
        open_hal("can0")
    for name in ("hw", "replay"):
        with pytest.raises(HalError, match=f"'{name}'.*not implemented yet"):
            open_hal(name)

"""The S175 model: domain errors, no silent NaN, external loads, integrators."""

import math

import numpy as np
import pytest

from sim_bridge.s175.model import ModelDomainError, f
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state

P = S175Params()
N7 = 66.85232196942084


def test_straight_run_is_an_equilibrium():
    xdot = f(0.0, initial_state(7.0, N7), (0.0, N7), P)
    assert np.abs(xdot[[0, 1, 2, 6, 7, 8, 9]]).max() < 1e-12
    assert xdot[3] == pytest.approx(7.0)


@pytest.mark.parametrize("bad", [
    {"i": 0, "v": 0.0},          # zero speed
    {"i": 0, "v": -3.0},         # astern
    {"i": 1, "v": math.nan},
    {"i": 7, "v": math.radians(60)},  # roll beyond the model's range
    {"i": 9, "v": 0.0},          # stopped shaft: J undefined
    {"i": 2, "v": math.inf},
])
def test_bad_states_raise(bad):
    x = initial_state(7.0, N7)
    x[bad["i"]] = bad["v"]
    with pytest.raises(ModelDomainError):
        f(0.0, x, (0.0, N7), P)


@pytest.mark.parametrize("cmd", [(math.nan, N7), (0.0, -1.0), (2.0, N7), (0.0, math.inf)])
def test_bad_commands_raise(cmd):
    with pytest.raises(ModelDomainError):
        f(0.0, initial_state(7.0, N7), cmd, P)


@pytest.mark.parametrize(("i", "value", "message"), [
    # roll and rudder are separate messages, each stating its limit
    (7, math.radians(50.0), r"roll 50\.00 deg exceeds the model's limit phi_limit = 45 deg"),
    (8, math.radians(40.0), r"rudder angle 40\.00 deg exceeds the steering gear's "
                            r"delta_max = 35 deg"),
    # upper bounds: U above speed_max_mps = 15 m/s, |r'| = |r| L / U above 1.5
    (0, 15.5, r"0\.5 <= U <= 15 m/s"),
    (2, 0.061, r"\|r'\| = \|r\| L / U = 1\.52 exceeds the model's limit "
               r"yaw_rate_nondim_max = 1\.5"),
])
def test_domain_limits_name_the_limit(i, value, message):
    x = initial_state(7.0, N7)
    x[i] = value
    with pytest.raises(ModelDomainError, match=message):
        f(0.0, x, (0.0, N7), P)


def test_domain_upper_bounds_are_parameters():
    x = initial_state(7.0, N7)
    x[2] = 0.055  # r' = 0.055 * 175 / 7 = 1.375: inside the default limit
    assert np.isfinite(f(0.0, x, (0.0, N7), P)).all()
    with pytest.raises(ModelDomainError, match=r"yaw_rate_nondim_max = 1\.2"):
        f(0.0, x, (0.0, N7), S175Params(yaw_rate_nondim_max=1.2))
    fast = initial_state(14.9, 140.0)
    assert np.isfinite(f(0.0, fast, (0.0, 140.0), P)).all()
    with pytest.raises(ModelDomainError, match=r"U <= 12 m/s"):
        f(0.0, fast, (0.0, 140.0), S175Params(speed_max_mps=12.0))


def test_bad_loads_and_shapes_raise():
    with pytest.raises(ModelDomainError):
        f(0.0, initial_state(7.0, N7), (0.0, N7), P, (0.0, math.nan, 0.0, 0.0))
    with pytest.raises(ModelDomainError):
        f(0.0, initial_state(7.0, N7)[:9], (0.0, N7), P)


def test_rudder_command_saturates_and_rate_limits():
    x = initial_state(7.0, N7)
    ddot = f(0.0, x, (math.radians(80), N7), P)[8]
    assert ddot == pytest.approx(math.radians(5.0))  # 5 deg/s rate limit
    sim = S175Simulator(P, x, 0.1)
    for _ in range(300):
        sim.step(math.radians(80), N7)
    assert sim.x[8] == pytest.approx(P.delta_max_rad, abs=1e-6)  # 35 deg stop


def test_external_sway_force_pushes_to_port_or_starboard():
    x = initial_state(7.0, N7)
    push = f(0.0, x, (0.0, N7), P, (0.0, 1e6, 0.0, 0.0))
    assert push[1] > 0  # +Y (starboard) accelerates v
    assert push[6] != 0  # sway force couples into roll (m32 != 0)


def test_rk4_matches_solve_ivp():
    x0 = initial_state(7.0, N7)
    a = S175Simulator(P, x0, 0.1)
    b = S175Simulator(P, x0, 0.1, method="solve_ivp")
    for _ in range(200):
        a.step(math.radians(20), N7)
    for _ in range(20):
        b.dt = 1.0
        b.step(math.radians(20), N7)
    np.testing.assert_allclose(a.x, b.x, rtol=1e-5, atol=1e-6)


def test_loads_callable_is_used():
    calls = []

    def loads(t, x):
        calls.append(t)
        return (0.0, 0.0, 0.0, 1e7)

    sim = S175Simulator(P, initial_state(7.0, N7), 0.1, loads=loads)
    sim.step(0.0, N7)
    assert calls == pytest.approx([0.0, 0.05, 0.1])
    assert sim.x[2] > 0  # +N turns to starboard

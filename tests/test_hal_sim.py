"""The simulated boat's hardware: motors, servo loops with the seed's PI gains, sensors."""

import math
import random
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from firmware_py.config import load_onboard_params
from firmware_py.control.pi import PiLoop
from hal.params import ConfigError
from hal.types import ActuatorCmd
from sim_bridge.boat.hal import SimHal
from sim_bridge.boat.motors import DcMotor, PropDrive, RudderServo, discretise_motor
from sim_bridge.boat.params import load_sim_params
from sim_bridge.boat.world import (
    FaultParams,
    OperatorStepParams,
    StartParams,
    WorldScript,
    world_from_mapping,
)

ROOT = Path(__file__).resolve().parents[1]
SIM = load_sim_params()
ONBOARD = load_onboard_params()
DT = SIM.timing.motor_dt_s


def _rudder_step(step_deg: float, t_end: float = 1.0) -> np.ndarray:
    r = ONBOARD.rudder
    servo = RudderServo(SIM.rudder, DT)
    pi = PiLoop(r.kp_v_per_rad, r.ki_v_per_rad_s, DT, -r.v_max, r.v_max, r.integral_limit_v)
    out = []
    for _ in range(round(t_end / DT)):
        servo.step(pi.step(math.radians(step_deg), servo.angle_rad))
        out.append(math.degrees(servo.angle_rad))
    return np.array(out)


@pytest.mark.parametrize("step_deg, overshoot_max, rise_max_s", [(1.0, 0.12, 0.12),
                                                                 (10.0, 0.05, 0.20)])
def test_rudder_pi_with_seed_gains_is_well_damped(step_deg, overshoot_max, rise_max_s):
    # Sec. 2.4 K_rudder = (3, 5) at 1 ms on the servo of config/hal_sim.toml. Measured:
    # 1 deg: overshoot 9.5 %, 90 % rise 0.093 s; 10 deg: 2.7 %, 0.156 s (the PI zero at
    # -Ki/Kp = -1.67 1/s gives the small overshoot; no oscillation).
    y = _rudder_step(step_deg)
    t = np.arange(1, len(y) + 1) * DT
    assert y.max() <= step_deg * (1 + overshoot_max)
    assert t[np.argmax(y >= 0.9 * step_deg)] <= rise_max_s
    assert abs(y[-1] - step_deg) <= 0.02 * step_deg  # within 2 % after 1 s
    assert np.sum(np.diff(np.sign(np.diff(y[y > 0.5 * step_deg]))) != 0) <= 2  # no ringing


def _closed_loop_poles(Phi, Gam, kp, ki, C, dt):
    """Discrete closed loop of (Phi, Gam[:,0]) with u = kp (r - Cx) + I, I+ = I + ki dt e."""
    n = Phi.shape[0]
    A = np.zeros((n + 1, n + 1))
    b = Gam[:, 0]
    A[:n, :n] = Phi - kp * np.outer(b, C)
    A[:n, n] = b
    A[n, :n] = -ki * dt * C
    A[n, n] = 1.0
    return np.linalg.eigvals(A)


def _damping(poles, dt):
    s = np.log(poles.astype(complex)) / dt
    return min(-z.real / abs(z) for z in s if abs(z) > 1e-9)


def test_inner_loop_closed_loop_poles_are_stable_and_damped():
    # Linear discrete closed loops at 1 ms (exact ZOH motor + Euler PI): all |z| < 1 and
    # every mode with zeta >= 0.7 (rudder: 0.84 for the -24 +/- 16j pair; prop: 0.88)
    r, p = ONBOARD.rudder, ONBOARD.prop
    Phi, Gam = discretise_motor(SIM.rudder.motor, DT)
    C = np.array([0.0, 0.0, 1.0 / SIM.rudder.gear_ratio])  # rudder angle [rad]
    poles = _closed_loop_poles(Phi, Gam, r.kp_v_per_rad, r.ki_v_per_rad_s, C, DT)
    assert np.all(np.abs(poles) < 1.0)
    assert _damping(poles, DT) >= 0.7
    m = SIM.prop.motor
    kq = SIM.prop.torque_coefficient * 1000.0 * SIM.prop.diameter_m**5 / (2 * math.pi) ** 2
    w0 = 1047.0 * 2 * math.pi / 60
    lin = replace(m, viscous_nm_s_per_rad=m.viscous_nm_s_per_rad + 2 * kq * w0)  # dQ/dw
    Phi, Gam = discretise_motor(lin, DT)
    poles = _closed_loop_poles(Phi[:2, :2], Gam[:2], p.kp_v_per_rpm, p.ki_v_per_rpm_s,
                               np.array([0.0, 60 / (2 * math.pi)]), DT)
    assert np.all(np.abs(poles) < 1.0)
    assert _damping(poles, DT) >= 0.7


def test_prop_pi_step_with_seed_gains():
    # Sec. 2.4 K_prop = (0.05, 1.0): 800 -> 1000 rpm, overshoot <= 2 % (measured ~0),
    # 90 % rise <= 0.05 s (measured 5 ms), within 1 % after 0.5 s
    p = ONBOARD.prop
    drive = PropDrive(SIM.prop, DT, random.Random(0))
    drive.set_rpm(800.0)
    pi = PiLoop(p.kp_v_per_rpm, p.ki_v_per_rpm_s, DT, p.v_min, p.v_max, p.integral_limit_v)
    for _ in range(500):
        drive.step(pi.step(800.0, drive.rpm))
    y = []
    for _ in range(500):
        drive.step(pi.step(1000.0, drive.rpm))
        y.append(drive.rpm)
    y = np.array(y)
    assert y.max() <= 1020.0
    assert np.argmax(y >= 980.0) * DT <= 0.05
    assert abs(y[-1] - 1000.0) <= 10.0


def test_motor_discretisation_matches_the_steady_state():
    m = SIM.rudder.motor
    motor = DcMotor(m, DT)
    for _ in range(2000):
        motor.step(6.0, 0.0)
    R, K, b = m.resistance_ohm, m.back_emf_vs_per_rad, m.viscous_nm_s_per_rad
    w_ss = K * 6.0 / (R * b + K * K)  # steady state of the motor equations
    assert motor.omega_radps == pytest.approx(w_ss, rel=1e-9)
    assert motor.current_a == pytest.approx(b * w_ss / K, rel=1e-6)


def test_stops_hold_the_rudder_at_30_deg_and_the_encoder_quantises():
    servo = RudderServo(SIM.rudder, DT)
    for _ in range(2000):
        servo.step(12.0)
        assert servo.angle_rad <= math.radians(30.0) + 1e-12
    assert servo.angle_rad == pytest.approx(math.radians(30.0), abs=1e-12)
    lsb = 2 * math.pi / SIM.rudder.encoder_counts_per_rev
    assert abs(servo.encoder_rad() - servo.angle_rad) <= lsb / 2 + 1e-12
    servo.freeze()
    for _ in range(500):
        servo.step(-12.0)
    assert servo.angle_rad < 0.0 and servo.encoder_rad() == pytest.approx(math.radians(30.0),
                                                                        abs=lsb)


def _run(hal: SimHal, seconds: float, cmd: ActuatorCmd | None = None):
    frames = []
    for k in range(1, round(seconds / DT) + 1):
        hal.clock.sleep_until(k * DT)
        frames.append(hal.read_sensors().copy())
        if cmd is not None:
            hal.write_actuators(cmd)
    return frames


def test_camera_rate_latency_noise_and_outage():
    world = WorldScript(7, StartParams(u_mps=0.5, prop_rpm=0.0), faults=(
        FaultParams("camera_outage", 10.0, 2.0),))
    hal = SimHal.open(world=world)
    frames = _run(hal, 20.0)
    seqs = np.array([f.fix_seq for f in frames])
    # 25 Hz for 18 s (2 s outage), 2 % random dropouts: 441 expected, +/- 4 sigma
    assert abs(seqs[-1] - 441) <= 4 * math.sqrt(450 * 0.02)
    t = np.array([f.t_s for f in frames])
    during = (t > 10.06) & (t < 12.0)
    assert seqs[during].min() == seqs[during].max()  # no fix during the outage
    new = np.flatnonzero(np.diff(seqs) > 0) + 1
    ages = np.array([frames[k].fix_age_s for k in new])
    assert np.all((ages >= 0.04 - 1e-9) & (ages <= 0.046))  # latency 40 ms + [0, 5] ms jitter
    truth = hal.truth_trace()
    xs = np.array([frames[k].fix_y_m for k in new])
    y_true = np.interp(t[new] - 0.04, truth.t_s, truth.y_m)
    assert np.std(xs - y_true) == pytest.approx(0.005, rel=0.2)  # 5 mm noise


def test_driver_watchdog_and_clamping():
    hal = SimHal.open(world=WorldScript(0, StartParams(prop_rpm=0.0)))
    hal.write_actuators(ActuatorCmd(0.0, 100.0, math.nan, -3.0, math.inf))
    assert list(hal.applied_volts()) == [12.0, 0.0, -3.0, 0.0]  # clamp to supply, NaN -> 0
    hal.clock.sleep_until(0.04)
    hal.read_sensors()
    assert hal.applied_volts()[0] == 12.0
    hal.clock.sleep_until(0.06)  # 50 ms without a command: the drivers drop to 0 V
    hal.read_sensors()
    assert list(hal.applied_volts()) == [0.0, 0.0, 0.0, 0.0]


def test_same_seed_same_frames_other_seed_differs():
    def run(seed):
        hal = SimHal.open(world=WorldScript(seed))
        return [(f.fix_x_m, f.prop_port_rpm) for f in _run(hal, 1.0, ActuatorCmd(
            0.0, 1.0, 1.0, 6.0, 6.0))]
    a, b, c = run(3), run(3), run(4)
    assert a == b
    assert a != c


def test_operator_script_and_link_outage():
    world = WorldScript(0, StartParams(), (OperatorStepParams(0.0, "MANUAL", 0.5, 0.2),
                                           OperatorStepParams(1.0, "AUTO", 0.0, 0.7)),
                        (FaultParams("operator_outage", 2.0, 0.5),))
    frames = _run(SimHal.open(world=world), 3.0)
    by_t = {round(f.t_s, 3): f for f in frames}
    assert (by_t[0.5].op_switch, by_t[0.5].op_rudder, by_t[0.5].op_throttle) == (0, 0.5, 0.2)
    assert (by_t[1.5].op_switch, by_t[1.5].op_throttle) == (1, 0.7)
    assert not by_t[2.2].op_link_ok and by_t[2.2].op_age_s == pytest.approx(0.2, abs=0.021)
    assert by_t[2.6].op_link_ok and by_t[2.6].op_age_s <= 0.02


def test_carriage_follows_the_boat_with_its_lag():
    hal = SimHal.open(world=WorldScript(0, StartParams(u_mps=1.0, prop_rpm=1047.0)))
    frames = _run(hal, 3.0, ActuatorCmd(0.0, 0.0, 0.0, 6.2, 6.2))
    f = frames[-1]
    assert f.carriage_valid and abs(f.carriage_u_mps - hal.truth().u_mps) < 0.05
    assert 0.05 <= f.carriage_age_s <= 0.151  # 10 Hz messages, 50 ms latency


def test_sim_config_and_world_are_strict(tmp_path):
    bad = tmp_path / "hal_sim.toml"
    text = (ROOT / "config" / "hal_sim.toml").read_text()
    text = text.replace("rate_hz = 25.0", "rate_hz = 25.0\nfps = 3")
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"hal_sim.toml: key 'sim.camera.fps'"):
        load_sim_params(bad)
    start = {"x_m": 0.0, "y_m": 0.0, "psi_deg": 0.0, "u_mps": 1.0, "prop_rpm": 0.0}
    with pytest.raises(ConfigError, match="encoder faults need channel"):
        world_from_mapping({"start": start, "faults": [{"kind": "encoder_freeze", "t_s": 1.0}]},
                           "s.toml")
    with pytest.raises(ConfigError, match=r"operator\[1\].t_s"):
        world_from_mapping({"start": start, "operator": [{"t_s": 0.0, "switch": "AUTO"},
                                                      {"switch": "HOLD"}]}, "s.toml")

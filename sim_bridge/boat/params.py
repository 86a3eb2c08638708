"""Parameters of the simulated hardware around the hull plant (values in config/hal_sim.toml).

The seed (Sec. 2.4) says only: two DC servo motors with encoders drive the rudders, two DC
motors with tachometers drive the propellers, PI inner loops Kprop = (0.05, 1.0) and
Krudder = (3, 5) at 1 ms, four infra-red cameras on the towing carriage, RF modems for the
camera data and the carriage speed. Every number below is an assumption for a 1.6 m model,
chosen so that those gains give a well-damped inner loop (docs/onboard.md, "Motor models").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hal.params import load_toml, param

__all__ = ["DEFAULT_SIM_CONFIG", "CameraParams", "CarriageParams", "DcMotorParams",
           "OperatorLinkParams", "PropDriveParams", "RudderServoParams", "SimBoatParams",
           "SimTimingParams", "load_sim_params"]

DEFAULT_SIM_CONFIG = Path(__file__).resolve().parents[2] / "config" / "hal_sim.toml"


@dataclass(frozen=True, slots=True)
class DcMotorParams:
    """Permanent-magnet DC motor: L di/dt = V - R i - Ke w, J dw/dt = Kt i - b w - T_load."""

    resistance_ohm: float = param(2.0, "ohm", (0.01, 100.0), "armature resistance R")
    inductance_h: float = param(5e-4, "H", (1e-6, 0.1), "armature inductance L")
    back_emf_vs_per_rad: float = param(0.0191, "V s/rad", (1e-4, 1.0),
                                       "back-EMF constant Ke (= torque constant Kt in SI)")
    inertia_kgm2: float = param(3.65e-6, "kg m^2", (1e-8, 1e-2),
                                "rotor + gear + load inertia seen at the motor shaft")
    viscous_nm_s_per_rad: float = param(1e-7, "N m s/rad", (0.0, 1e-2),
                                        "viscous friction b at the motor shaft")


@dataclass(frozen=True, slots=True)
class RudderServoParams:
    """Rudder DC servo: motor, gearbox, mechanical stops, stock encoder."""

    motor: DcMotorParams = DcMotorParams()
    gear_ratio: float = param(500.0, "-", (1.0, 5000.0), "motor turns per rudder-stock turn")
    stop_rad: float = param(math.radians(30.0), "rad", (math.radians(5.0), math.radians(60.0)),
                            "mechanical stops at +/- stop (inelastic)", edge="deg")
    encoder_counts_per_rev: int = param(4096, "counts/rev", (16, 1 << 24),
                                        "absolute encoder on the rudder stock (resolution)")
    encoder_bias_rad: float = param(0.0, "rad", (math.radians(-5.0), math.radians(5.0)),
                                    "encoder zero offset (the seed's rudder sensor bias)",
                                    edge="deg")


@dataclass(frozen=True, slots=True)
class PropDriveParams:
    """Propeller DC motor (direct drive) with an analogue tachometer."""

    motor: DcMotorParams = DcMotorParams(1.5, 5e-4, 0.055, 4e-5, 1e-5)
    torque_coefficient: float = param(0.05, "-", (0.0, 0.2),
                                      "propeller K_Q: load torque Q = K_Q rho n^2 D^5")
    diameter_m: float = param(0.07, "m", (0.01, 0.5), "propeller diameter D (for the load)")
    water_density_kgpm3: float = param(1000.0, "kg/m^3", (990.0, 1030.0), "rho for the load")
    tach_noise_rpm: float = param(3.0, "rpm", (0.0, 100.0), "tachometer noise, 1 sigma")


@dataclass(frozen=True, slots=True)
class CameraParams:
    """Infra-red camera tracking system on the carriage, delivered over an RF modem."""

    rate_hz: float = param(25.0, "Hz", (1.0, 500.0), "fix rate delivered to the boat")
    latency_s: float = param(0.04, "s", (0.0, 0.5), "nominal capture-to-delivery latency")
    jitter_s: float = param(0.005, "s", (0.0, 0.1), "extra latency, uniform in [0, jitter]")
    position_noise_m: float = param(0.005, "m", (0.0, 0.5), "position noise per axis, 1 sigma")
    heading_noise_rad: float = param(math.radians(0.3), "rad", (0.0, 0.2),
                                     "heading noise, 1 sigma", edge="deg")
    dropout_probability: float = param(0.02, "-", (0.0, 0.5),
                                       "probability that one fix is lost (random dropouts)")


@dataclass(frozen=True, slots=True)
class CarriageParams:
    """Towing carriage following the boat; its speed comes over the second RF modem."""

    follow_time_constant_s: float = param(0.5, "s", (0.01, 10.0),
                                          "carriage speed lag behind the boat's x velocity")
    rate_hz: float = param(10.0, "Hz", (1.0, 200.0), "speed message rate")
    latency_s: float = param(0.05, "s", (0.0, 0.5), "message latency")
    speed_noise_mps: float = param(0.005, "m/s", (0.0, 0.5), "speed noise, 1 sigma")


@dataclass(frozen=True, slots=True)
class OperatorLinkParams:
    """Operator input (mode switch, sticks) from the host/RC link."""

    rate_hz: float = param(50.0, "Hz", (1.0, 1000.0), "operator frame rate")


@dataclass(frozen=True, slots=True)
class SimTimingParams:
    """Integration steps, drivers' command timeout, truth recording."""

    motor_dt_s: float = param(0.001, "s", (1e-4, 0.01),
                              "motor/servo step (exact zero-order-hold discretisation)")
    hull_steps_per_motor: int = param(10, "-", (1, 100),
                                      "hull RK4 step = this many motor steps")
    supply_v: float = param(12.0, "V", (1.0, 48.0), "motor supply: drivers clamp to +/-supply")
    command_timeout_s: float = param(0.05, "s", (0.002, 1.0),
                                     "drivers drop to 0 V if no command arrives for this long")
    truth_rate_hz: float = param(50.0, "Hz", (1.0, 1000.0), "ground-truth recording rate")


@dataclass(frozen=True, slots=True)
class SimBoatParams:
    """Everything the simulated boat needs besides the hull (config/model_boat.toml)."""

    timing: SimTimingParams = SimTimingParams()
    rudder: RudderServoParams = RudderServoParams()
    prop: PropDriveParams = PropDriveParams()
    camera: CameraParams = CameraParams()
    carriage: CarriageParams = CarriageParams()
    operator: OperatorLinkParams = OperatorLinkParams()


def load_sim_params(path: str | Path = DEFAULT_SIM_CONFIG) -> SimBoatParams:
    """Read ``[sim]`` from ``path`` strictly (errors name file, key and value)."""
    return load_toml(SimBoatParams, path, "sim")

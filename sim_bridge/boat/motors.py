"""DC motor, rudder servo (gearbox, stops, encoder) and propeller drive (load, tachometer).

The motor is linear between commands: state ``(i, w, theta)`` with
``L di/dt = V - R i - Ke w``, ``J dw/dt = Kt i - b w - T_load``, ``dtheta/dt = w``, Kt = Ke (SI).
It is discretised exactly for a zero-order-hold voltage and load over one step (matrix
exponential of the augmented system, computed once), so the 0.25 ms electrical time constant
costs nothing at a 1 ms step. Nonlinear parts are applied at the step boundaries: supply
clamp, propeller load ``Q = K_Q rho n|n| D^5`` evaluated at the step start, and inelastic
mechanical stops (position clamped, outward speed zeroed).
"""

from __future__ import annotations

import math
import random

import numpy as np
from scipy.linalg import expm

from sim_bridge.boat.params import DcMotorParams, PropDriveParams, RudderServoParams

__all__ = ["DcMotor", "PropDrive", "RudderServo", "discretise_motor"]

_RPM_PER_RADPS = 60.0 / (2.0 * math.pi)


def discretise_motor(p: DcMotorParams, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact ZOH discretisation: x+ = Phi x + Gamma [V, T_load], x = (i, w, theta)."""
    R, L, K, J, b = (p.resistance_ohm, p.inductance_h, p.back_emf_vs_per_rad, p.inertia_kgm2,
                     p.viscous_nm_s_per_rad)
    A = np.array([[-R / L, -K / L, 0.0], [K / J, -b / J, 0.0], [0.0, 1.0, 0.0]])
    B = np.array([[1.0 / L, 0.0], [0.0, -1.0 / J], [0.0, 0.0]])
    M = np.zeros((5, 5))
    M[:3, :3], M[:3, 3:] = A, B
    E = expm(M * dt_s)
    return E[:3, :3], E[:3, 3:]


class DcMotor:
    """One motor; ``step(V, T_load)`` advances by the fixed ``dt_s``."""

    __slots__ = ("_g", "_p", "current_a", "omega_radps", "theta_rad")

    def __init__(self, params: DcMotorParams, dt_s: float) -> None:
        Phi, Gam = discretise_motor(params, dt_s)
        self._p = tuple(float(v) for v in Phi.ravel())
        self._g = tuple(float(v) for v in Gam.ravel())
        self.current_a = 0.0
        self.omega_radps = 0.0
        self.theta_rad = 0.0

    def step(self, volts: float, load_nm: float) -> None:
        p00, p01, _p02, p10, p11, _p12, p20, p21, _p22 = self._p
        g00, g01, g10, g11, g20, g21 = self._g
        i, w = self.current_a, self.omega_radps
        self.current_a = p00 * i + p01 * w + g00 * volts + g01 * load_nm
        self.omega_radps = p10 * i + p11 * w + g10 * volts + g11 * load_nm
        self.theta_rad += p20 * i + p21 * w + g20 * volts + g21 * load_nm


class RudderServo:
    """Rudder stock driven through a gearbox, stops at +/- ``stop_rad``, absolute encoder.

    Encoder faults for scenarios: ``freeze()`` holds the last reading, ``force(value)``
    reports a fixed (e.g. out-of-range or NaN) value, ``heal()`` clears both.
    """

    __slots__ = ("_fault", "_forced", "_frozen", "_lsb", "bias_rad", "gear", "motor", "stop_rad")

    def __init__(self, params: RudderServoParams, dt_s: float) -> None:
        self.motor = DcMotor(params.motor, dt_s)
        self.gear = params.gear_ratio
        self.stop_rad = params.stop_rad
        self.bias_rad = params.encoder_bias_rad
        self._lsb = 2.0 * math.pi / params.encoder_counts_per_rev
        self._fault = 0  # 0 ok, 1 frozen, 2 forced value
        self._frozen = 0.0
        self._forced = math.nan

    @property
    def angle_rad(self) -> float:
        return self.motor.theta_rad / self.gear

    def set_angle(self, delta_rad: float) -> None:
        self.motor.theta_rad = delta_rad * self.gear

    def step(self, volts: float) -> None:
        m = self.motor
        m.step(volts, 0.0)  # hydrodynamic hinge moment neglected (small model rudder)
        limit = self.stop_rad * self.gear
        if m.theta_rad > limit:
            m.theta_rad = limit
            if m.omega_radps > 0.0:
                m.omega_radps = 0.0
        elif m.theta_rad < -limit:
            m.theta_rad = -limit
            if m.omega_radps < 0.0:
                m.omega_radps = 0.0

    def encoder_rad(self) -> float:
        """The encoder's reading: quantised true angle + bias, or the injected fault value."""
        if self._fault == 1:
            return self._frozen
        if self._fault == 2:
            return self._forced
        lsb = self._lsb
        return round((self.angle_rad + self.bias_rad) / lsb) * lsb

    def freeze(self) -> None:
        self._frozen = self.encoder_rad()
        self._fault = 1

    def force(self, value_rad: float) -> None:
        self._forced = float(value_rad)
        self._fault = 2

    def heal(self) -> None:
        self._fault = 0


class PropDrive:
    """Propeller on a direct-drive DC motor; quadratic load; noisy tachometer in rpm."""

    __slots__ = ("_kq", "_kt", "_noise", "_rng", "motor")

    def __init__(self, params: PropDriveParams, dt_s: float, rng: random.Random) -> None:
        self.motor = DcMotor(params.motor, dt_s)
        # Q = K_Q rho n^2 D^5 with n in rev/s = w / 2 pi
        self._kq = (params.torque_coefficient * params.water_density_kgpm3
                    * params.diameter_m**5 / (2.0 * math.pi) ** 2)
        self._kt = params.motor.back_emf_vs_per_rad
        self._noise = params.tach_noise_rpm
        self._rng = rng

    @property
    def rpm(self) -> float:
        return self.motor.omega_radps * _RPM_PER_RADPS

    def set_rpm(self, n_rpm: float) -> None:
        """Start spinning steadily at ``n_rpm`` (current balancing the propeller load)."""
        self.motor.omega_radps = n_rpm / _RPM_PER_RADPS
        self.motor.current_a = self.load_nm() / self._kt

    def load_nm(self) -> float:
        w = self.motor.omega_radps
        return self._kq * w * abs(w)

    def step(self, volts: float) -> None:
        w = self.motor.omega_radps
        self.motor.step(volts, self._kq * w * abs(w))

    def tach_rpm(self) -> float:
        n = self.motor.omega_radps * _RPM_PER_RADPS
        return n + self._rng.gauss(0.0, self._noise) if self._noise > 0.0 else n

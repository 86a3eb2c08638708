"""FDBS (3.17)-(3.21), linearised FDBS, back-stepping (3.22)-(3.27), LQR, the limiter."""

import dataclasses
import math

import numpy as np
import pytest

from firmware_py.control.backstepping import BackSteppingFollower, BackSteppingParams
from firmware_py.control.base import FollowerInput, PathFollower
from firmware_py.control.fdbs import FdbsFollower, FdbsParams
from firmware_py.control.laws import (
    BackSteppingGainParams,
    DesignModelParams,
    FdbsGainParams,
    backstepping_delta,
    fdbs_delta,
    fdbs_gains,
)
from firmware_py.control.limiter import RudderLimiter, RudderLimitParams
from firmware_py.control.lqr import LqrFollower, LqrParams, lqr_gain

A22, B2 = -0.10676, 0.0028385  # Sec. 3.4
GAIN2 = FdbsGainParams(0.001, 0.2, 0.006, 1e11)  # Table 3.1
WIDE = RudderLimitParams(math.radians(45), math.radians(500))


def _inp(e=0.0, psi=0.0, r=0.0, u=7.0, delta=0.0, t=0.0):
    return FollowerInput(t, e, psi, u, r, delta_rad=delta)


def test_gains_3_18_to_3_21_for_table_3_1_gain2():
    # by hand: c1c2c3 = 1.2e-6, 1/(c1 p2) = 1e-8, c2c3 = 1.2e-3, 1/(c1^2 p2) = 1e-5
    c1b, c2b, c3b, c4b = fdbs_gains(GAIN2, A22, B2)
    assert c1b == pytest.approx(1.21e-6 / B2, rel=1e-12)
    assert c2b == pytest.approx(1.21e-3 / B2, rel=1e-12)
    assert c3b == pytest.approx((A22 + 0.206) / B2, rel=1e-12)
    assert c4b == pytest.approx(2e-4 / B2, rel=1e-12)
    assert GAIN2.p1_m2 == pytest.approx(1e6)  # p1 = 1/c1^2 (3.10)


def test_gain_set_2_meets_3_61_and_3_62():
    g = FdbsGainParams(0.0023, 0.05, 0.05676, 1e11)  # Sec. 3.6
    assert fdbs_gains(g, A22, B2)[2] == pytest.approx(0.0, abs=1e-9)  # (3.62): no r term
    lhs = (g.c2_1ps * g.c3_1ps + 1 / (g.c1_1pm**2 * g.p2_m2s2)) + 9.9893 * g.c1_1pm * g.c2_1ps
    assert lhs == pytest.approx(0.0039, rel=0.03)  # (3.61) as printed, 4 digits: 2.3 % off


@pytest.mark.parametrize("seed", range(5))
def test_expanded_law_equals_the_backstepping_form_3_15(seed):
    rng = np.random.default_rng(seed)
    e, psi, r, u = rng.normal(0, 300), rng.uniform(-3, 3), rng.normal(0, 0.02), 7.0
    c1, c2, c3, p2 = GAIN2.c1_1pm, GAIN2.c2_1ps, GAIN2.c3_1ps, GAIN2.p2_m2s2
    z2 = psi + c1 * e                                   # z2 = psi_tilde - alpha1
    z3 = r + c2 * z2                                    # z3 = r - alpha2
    alpha2_dot = -c2 * (r + c1 * u * math.sin(psi))     # (3.8)
    delta_315 = (-c3 * z3 - z2 / (c1**2 * p2) - A22 * r + alpha2_dot) / B2
    assert fdbs_delta(fdbs_gains(GAIN2, A22, B2), e, psi, r, u) == \
        pytest.approx(delta_315, rel=1e-9, abs=1e-12)


def _design_model_run(law, e0, psi0, T=600.0, h=0.05, u=7.0):
    """RK4 of (3.1)-(3.3) with the law evaluated continuously; returns (t, states)."""
    def f(z):
        e, psi, r = z
        return np.array([u * math.sin(psi), r, A22 * r + B2 * law(e, psi, r)])
    z, out = np.array([e0, psi0, 0.0]), []
    for _ in range(round(T / h)):
        out.append(z)
        k1 = f(z)
        k2 = f(z + h / 2 * k1)
        k3 = f(z + h / 2 * k2)
        z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + f(z + h * k3))
    return np.array(out)


def test_fdbs_lyapunov_function_decreases_on_the_design_model():
    g, cbar = GAIN2, fdbs_gains(GAIN2, A22, B2)
    z = _design_model_run(lambda e, p, r: fdbs_delta(cbar, e, p, r, 7.0), 100.0, 0.3, 3000.0)
    e, psi, r = z.T
    z2 = psi + g.c1_1pm * e
    z3 = r + g.c2_1ps * z2
    V3 = 0.5 * e**2 + 0.5 * g.p1_m2 * z2**2 + 0.5 * g.p2_m2s2 * z3**2  # V3 of (3.14)
    assert np.all(np.diff(V3) <= 1e-9 * V3[0])  # (3.16): V3_dot <= 0
    assert V3[-1] < 1e-3 * V3[0] and abs(e[-1]) < 2.0


def test_standard_backstepping_law_and_its_lyapunov_function():
    g = BackSteppingGainParams(0.05, 0.5, 1.0)
    u = 1.0
    # from (0.5 m, 0.1 rad): sqrt(2 V0) + k1 |e| < 1 keeps |sin psi_tilde| < 1 throughout,
    # so the arcsin-based design stays in its domain |psi_tilde| < 90 deg
    z = _design_model_run(lambda e, p, r: backstepping_delta(g, A22, B2, e, p, r, u), 0.5,
                          0.1, 40.0, h=0.005, u=u)
    e, psi, r = z.T
    z2 = np.sin(psi) + g.k1_1pm * e
    beta2 = (-u * e - g.k2_1ps * z2 - g.k1_1pm * u * np.sin(psi)) / np.cos(psi)
    V = 0.5 * (e**2 + z2**2 + (r - beta2) ** 2)
    assert np.all(np.diff(V) <= 1e-9 * V[0])  # V3_dot = -k1 u e^2 - k2 z2^2 - k3 z3^2
    assert V[-1] < 1e-3 * V[0]


def _printed_3_27(g, e, psi, r, u):
    k1, k2, k3 = g.k1_1pm, g.k2_1ps, g.k3_1ps
    sec, tan = 1 / math.cos(psi), math.tan(psi)
    return -((A22 + k1 * u + k2 + k3) * r + (k1 * u + k2) * r * tan**2
             + (k3 * u + k1 * k2 * k3) * e * sec + (u + k1 * k2) * e * r * math.sin(psi) * sec
             + (u**2 + k1 * k2 * u + k2 * k3 - k1 * k3 * u) * tan
             + math.sin(psi) * math.cos(psi) + k1 * e * math.cos(psi)) / B2


def test_printed_expansion_3_27_differs_only_by_its_two_misprints():
    g = BackSteppingGainParams(0.01, 0.5, 1.0)
    e, psi, r, u = 30.0, 0.3, 0.01, 7.0
    k1, k3 = g.k1_1pm, g.k3_1ps
    corrected = _printed_3_27(g, e, psi, r, u) - (
        (u + k1 * g.k2_1ps) * e * r * math.sin(psi) / math.cos(psi) ** 2
        - (u + k1 * g.k2_1ps) * e * r * math.tan(psi)
        + 2 * k1 * k3 * u * math.tan(psi)) / B2
    ours = backstepping_delta(g, A22, B2, e, psi, r, u)
    assert ours == pytest.approx(corrected, rel=1e-12)
    assert abs(ours - _printed_3_27(g, e, psi, r, u)) > 1.0  # the misprints matter


def test_linearised_fdbs_replaces_sin_by_psi():
    cbar = fdbs_gains(GAIN2, A22, B2)
    psi = math.radians(40)
    diff = fdbs_delta(cbar, 0, psi, 0, 7.0, linearised=True) - fdbs_delta(cbar, 0, psi, 0, 7.0)
    assert diff == pytest.approx(-cbar[3] * 7.0 * (psi - math.sin(psi)), rel=1e-12)


def test_speed_condition_is_checked_with_a_clear_error():
    boat = FdbsGainParams(0.35, 0.5, 10.0, 1e4)  # Sec. 3.4 model-boat gains
    with pytest.raises(ValueError, match=r"c2 > c1 u .*u < 1\.429 m/s"):
        FdbsParams(gains=boat, model=DesignModelParams(1.5, -10.0, 5.0))
    f = FdbsFollower(FdbsParams(gains=boat, model=DesignModelParams(1.0, -10.0, 5.0),
                                rudder=RudderLimitParams(math.radians(30), math.radians(60))))
    f.step(_inp(u=1.0))
    assert f.status().speed_condition_ok
    f.step(_inp(u=1.6))  # measured speed above c2/c1: flagged, never raised in the loop
    assert not f.status().speed_condition_ok


def test_limiter_saturation_rate_and_sanitising():
    lim = RudderLimiter(RudderLimitParams(), 0.1)  # 20 deg, 5 deg/s: 0.5 deg per step
    step = math.radians(0.5)
    first = lim.limit(math.radians(30), measured_rad=math.radians(2))
    assert first.delta_c_rad == pytest.approx(math.radians(2) + step)  # bumpless from 2 deg
    assert first.saturated and first.rate_limited
    for _ in range(100):
        out = lim.limit(math.radians(30))
    assert out.delta_c_rad == pytest.approx(math.radians(20))
    held = lim.limit(math.nan)
    assert held.sanitised and held.delta_c_rad == pytest.approx(math.radians(20))


def _constant_disturbance_run(follower, steps=20000, h=0.1, bias=2e-4):
    """(3.1)-(3.3) at 7 m/s with a yaw-acceleration bias (a steady current-like push)."""
    e, psi, r, t = 20.0, 0.0, 0.0, 0.0
    for _ in range(steps):
        d = follower.step(_inp(e, psi, r, t=t)).delta_c_rad
        e += h * 7.0 * math.sin(psi)
        psi += h * r
        r += h * (A22 * r + B2 * d + bias)
        t += h
    return e


def test_integral_term_removes_the_steady_offset_and_its_clamp_bounds_it():
    base = FdbsParams(gains=GAIN2, rudder=WIDE)
    offset = _constant_disturbance_run(FdbsFollower(base))
    # b2 delta = -bias, delta = -c1_bar e: e = bias / (b2 c1_bar) = 2e-4 / 1.21e-6 = 165 m
    assert offset == pytest.approx(2e-4 / 1.21e-6, rel=0.05)

    def with_integral(gain, limit):
        return FdbsFollower(dataclasses.replace(base, integral=dataclasses.replace(
            base.integral, enabled=True, gain_radpms=gain, limit_ms=limit)))

    assert abs(_constant_disturbance_run(with_integral(1e-6, 1e5), steps=40000)) < 1.0
    # clamp |e_I| <= 1e5 m s at c_I = 5e-7 caps the integral at 0.05 rad of rudder: the
    # offset left is (2e-4 - b2 * 0.05) / (b2 c1_bar) = 48.0 m
    clamped = _constant_disturbance_run(with_integral(5e-7, 1e5), steps=40000)
    assert clamped == pytest.approx((2e-4 - B2 * 0.05) / 1.21e-6, rel=0.01)


def test_integral_anti_windup_stops_at_saturation():
    p = FdbsParams(gains=GAIN2, integral=dataclasses.replace(
        FdbsParams().integral, enabled=True, gain_radpms=1e-3, limit_ms=1e9))
    f = FdbsFollower(p)
    for k in range(200):  # huge e: the rudder saturates at -20 deg at once
        f.step(_inp(e=5000.0, t=0.1 * k))
    stuck = f.status().e_int_ms
    for k in range(200):
        f.step(_inp(e=5000.0, t=20 + 0.1 * k))
    assert f.status().saturated and f.status().e_int_ms == stuck  # no wind-up
    assert stuck < 5000.0 * 0.1 * 40  # it stopped within the first steps


def test_lqr_gain_from_scipy_solves_the_riccati_equation():
    p = LqrParams()
    K = lqr_gain(p)
    A = np.array([[0, 7.0, 0], [0, 0, 1], [0, 0, A22]])
    B = np.array([[0], [0], [B2]])
    assert K[0] == pytest.approx(0.018, rel=1e-9)  # K_e = sqrt(q_e / R) for this chain
    poles = np.linalg.eigvals(A - B @ K[None, :])
    assert np.all(poles.real < 0)
    f = LqrFollower(p)
    assert f.step(_inp(e=10.0)).delta_c_rad < 0  # e > 0 (starboard) -> port rudder


def test_every_follower_meets_the_protocol_and_resets():
    followers = [FdbsFollower(FdbsParams()), FdbsFollower(FdbsParams(linearised=True)),
                 LqrFollower(LqrParams()), BackSteppingFollower(BackSteppingParams())]
    for f in followers:
        assert isinstance(f, PathFollower)
        first = f.step(_inp(e=50.0, psi=0.1, delta=0.01)).delta_c_rad
        f.step(_inp(e=50.0, psi=0.1))
        f.reset()
        assert f.step(_inp(e=50.0, psi=0.1, delta=0.01)).delta_c_rad == first
        st = f.status()
        assert dataclasses.is_dataclass(st) and st.steps == 1
        with pytest.raises(dataclasses.FrozenInstanceError):
            st.steps = 5

"""Second-order mean drift (2.33)-(2.39): Table 2.2, folding, sign, the seed's magnitudes."""

import math

import numpy as np
import pytest

from sim_bridge.waves import DriftParams, SeaStateParams, mean_drift_loads
from sim_bridge.waves.drift import DriftModel, surge_polynomial
from sim_bridge.waves.rao import RAO_PATH
from sim_bridge.waves.spectrum import make_spectrum

RHO, G, L = 1025.0, 9.81, 175.0


def _c_y(q):  # (2.36)
    return 0.46 + 6.83 * q - 11.65 * q**2 + 8.44 * q**3


def _c_n(q):  # (2.37)
    return 0.11 + 0.68 * q - 0.79 * q**2 + 0.21 * q**3


def test_surge_polynomial_is_table_2_2():
    assert surge_polynomial(0.0, 0.0) == pytest.approx(84.988, abs=1e-12)  # C0
    assert surge_polynomial(10.0, 0.0) == pytest.approx(84.988 + 320.40 - 243.6)  # C10, C20
    # u = 1, beta = 1: the sum of all 15 coefficients of Table 2.2
    total = (84.988 + 32.040 - 487.122 - 2.436 + 40.734 + 1076.446 - 0.348 - 135.610
             - 577.089 + 5.582 + 77.390 + 91.061 - 3.558 - 12.646 + 0.606)
    assert surge_polynomial(1.0, 1.0) == pytest.approx(total, rel=1e-12)
    model = DriftModel(SeaStateParams(), DriftParams())
    for u, b in ((0.0, 0.3), (7.0, 2.0), (10.0, math.pi), (5.0, -2.5)):  # beta_p = pi - |beta|
        assert model.loads(u, b)[0] == pytest.approx(
            -1000.0 * surge_polynomial(u, math.pi - abs(b)))


def test_surge_drift_is_a_resistance_folded_over_both_sides():
    model = DriftModel(SeaStateParams(), DriftParams())
    betas = np.linspace(0.0, math.pi, 73)
    for u in (0.0, 2.5, 5.0, 7.7, 10.289):
        f1 = [model.loads(u, b)[0] for b in betas]
        assert max(f1) < -2.0e4  # N: (2.33) is positive over its whole fit range
        for b in betas:  # port/starboard symmetric; periodic
            assert model.loads(u, -b)[0] == pytest.approx(model.loads(u, b)[0], rel=1e-12)
            assert model.loads(u, 2 * math.pi - b)[0] == pytest.approx(model.loads(u, b)[0],
                                                                       rel=1e-12)
    # continuous where the fold meets itself (0 and pi), u clamped beyond the fit
    for b in (0.0, math.pi):
        assert model.loads(10.0, b + 1e-9)[0] == pytest.approx(model.loads(10.0, b - 1e-9)[0])
    assert model.loads(12.0, 1.0) == model.loads(10.28889, 1.0)
    # sea state 5, 10 m/s (Table 2.2): 206.3 kN in beam seas (either heading convention),
    # 161.8 kN in head seas (beta = pi here, beta_p = 0 in the fit), 76.1 kN following
    assert model.loads(10.0, math.pi / 2)[0] == pytest.approx(-206.306e3, rel=1e-5)
    assert model.loads(10.0, 1.5 * math.pi)[0] == pytest.approx(-206.306e3, rel=1e-5)
    assert model.loads(10.0, math.pi)[0] == pytest.approx(-161.788e3, rel=1e-5)
    assert model.loads(10.0, 0.0)[0] == pytest.approx(-76.07e3, rel=1e-3)


def _shipx_head_sea_resistance_n() -> np.ndarray:
    """Head-sea added resistance -2 int S(w) D_1(w, 180 deg, U) dw [N] on the RAO speed grid."""
    with np.load(RAO_PATH) as data:
        assert data["heading_deg"][18] == 180.0
        w, d1 = data["drift_w_rad_s"], data["drift_coeff"][0, :, 18, :]  # N/m^2 per A^2
    sea = SeaStateParams(band_low_factor=0.1, band_high_factor=40.0)  # the whole RAO band
    spec = make_spectrum(sea, (float(w[0]), float(w[-1])))
    wf = np.linspace(spec.omega_lo, spec.omega_hi, 4001)
    s = spec(wf)
    return np.array([-2.0 * np.trapezoid(s * np.interp(wf, w, d1[:, k]), wf)
                     for k in range(d1.shape[1])])


def test_surge_drift_heading_convention_is_head_sea_zero():
    # (2.33) is fitted with beta = 0 in head seas (the seed's ref. [18]); ShipX integrated over
    # the sea-state-5 spectrum gives 75.2, 88.6, 124.6, 142.2 kN at 0, 2.57, 5.14, 7.72 m/s
    model = DriftModel(SeaStateParams(), DriftParams())
    speeds = np.array([0.0, 2.572222, 5.144444, 7.716667])
    shipx = _shipx_head_sea_resistance_n()[:4]
    assert shipx / 1e3 == pytest.approx([75.2, 88.6, 124.6, 142.2], abs=1.5)
    head = np.array([-model.loads(u, math.pi)[0] for u in speeds])  # 85.0, 151.3, 185.3, 187.2
    assert head / 1e3 == pytest.approx([85.0, 151.3, 185.3, 187.2], abs=0.5)
    assert np.all(np.diff(head) > 0.0) and np.all(np.diff(shipx) > 0.0)  # both rise with speed
    # within ~30 % at the ends (+13 % at 0 m/s, +32 % at 7.72 m/s), +71 % / +49 % between
    assert head[[0, 3]] == pytest.approx(shipx[[0, 3]], rel=0.35)
    assert np.all(head < 1.75 * shipx)
    # the other convention (beta = 0 following) falls with speed: 155.5 -> 89.4 kN
    following = np.array([-model.loads(u, 0.0)[0] for u in speeds])
    assert np.all(np.diff(following) < 0.0)
    assert following[3] < 0.65 * shipx[3]


def test_sway_and_yaw_drift_are_2_34_to_2_39_as_printed():
    zeta2 = 3.25**2 / 8.0  # rms amplitude: E[A^2] = 2 m0 = Hs^2 / 8
    lam = G * 9.53**2 / (2 * math.pi)  # peak wave length, 141.8 m
    q = lam / L
    f2 = 0.2535 * 0.5 * RHO * G * L * zeta2 * _c_y(q)  # (2.34), (2.38)
    f6 = 0.5211 * 0.5 * RHO * G * L**2 * zeta2 * _c_n(q)  # (2.35), (2.39)
    for beta in (0.3, math.pi / 2, 2.5, 4.0):
        d = mean_drift_loads(10.0, beta)
        assert d.f2_n == pytest.approx(f2 * math.sin(beta), rel=1e-12)
        assert d.f6_nm == pytest.approx(f6 * math.sin(beta), rel=1e-12)
    assert mean_drift_loads(10.0, 0.0).f2_n == 0.0  # no side force in following seas


def test_drift_magnitude_matches_the_seeds_steady_state():
    # Back-computed from Section 3.6: with v0 = -0.64 m/s, psi0 = 4.6 deg, (3.61)'s 0.0039
    # and Table 4.2 M1 (a11 -0.02276, a21 -0.0009168, b1 -0.05699, b2 0.0028385),
    # (3.54)-(3.55) need (m66 f2 - m62 f6)/det = -0.02085 m/s^2 and
    # (m22 f6 - m62 f2)/det = -2.74e-4 rad/s^2, i.e. |f2| = 9.0e5 N, |f6| = 2.37e7 N m
    # (m22 = 4.11e7 kg, m62 = 1.69e8 kg m, m66 = 7.36e10 kg m^2). The default choices
    # (rms amplitude, peak wave length) land within 10 % and 15 %; the seed's negative sign
    # is its beam sea coming from starboard (beta = 270 deg here).
    d = mean_drift_loads(10.0, 1.5 * math.pi)
    assert d.f2_n == pytest.approx(-9.04e5, rel=0.10)
    assert d.f6_nm == pytest.approx(-2.37e7, rel=0.15)


@pytest.mark.parametrize(("amplitude", "zeta"), [
    ("rms", 3.25 / (2 * math.sqrt(2))),
    ("rayleigh-mean", math.sqrt(math.pi / 2) * 3.25 / 4),
    ("significant", 3.25 / 2),
])
def test_mean_amplitude_choices(amplitude, zeta):
    model = DriftModel(SeaStateParams(), DriftParams(mean_amplitude=amplitude))
    assert model.zeta_m == pytest.approx(zeta, rel=1e-12)


@pytest.mark.parametrize(("choice", "period"), [
    ("peak", 9.53), ("mean-period", 0.8348 * 9.53), ("zero-crossing", 0.7777 * 9.53),
])
def test_mean_wavelength_choices(choice, period):  # T1, Tz: DNV fits for gamma 3.3
    model = DriftModel(SeaStateParams(), DriftParams(mean_wavelength=choice))
    assert model.wavelength_m == pytest.approx(G * period**2 / (2 * math.pi), rel=2e-3)


def test_drift_scales_with_the_sea_state_and_switches_off():
    base = DriftModel(SeaStateParams(), DriftParams())
    double = DriftModel(SeaStateParams(hs_m=6.5), DriftParams())
    for a, b in zip(base.loads(8.0, 1.0), double.loads(8.0, 1.0), strict=True):
        assert b == pytest.approx(4.0 * a, rel=1e-12)  # second order: ~ Hs^2
    assert DriftModel(SeaStateParams(), DriftParams(enabled=False)).loads(8.0, 1.0) == (0, 0, 0)

"""Sea state: JONSWAP moments (Hs, Tp), spreading, components, seeding, bad input."""

import math

import numpy as np
import pytest

from hal.params import ConfigError, from_mapping, load_toml, replace_checked, to_mapping
from sim_bridge.waves.components import G_MPS2, make_components
from sim_bridge.waves.params import DEFAULT_CONFIG, SeaStateParams, WaveParams, load_wave_params
from sim_bridge.waves.spectrum import direction_offsets, make_spectrum, spreading_density

RAO_BAND = (0.1047198, 3.141593)  # the ShipX frequencies, rad/s
SS5 = SeaStateParams()  # Hs 3.25 m, Tp 9.53 s, gamma 3.3 (Section 2.3)


def _trapz(y, x):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def test_band_spectrum_has_hs_and_peak_at_tp():
    spec = make_spectrum(SS5, RAO_BAND)
    w = np.linspace(spec.omega_lo, spec.omega_hi, 200_001)  # independent, finer quadrature
    m0 = _trapz(spec(w), w)
    assert 4.0 * math.sqrt(m0) == pytest.approx(3.25, rel=1e-6)  # Hs = 4 sqrt(m0), SS5
    w_peak = w[np.argmax(spec(w))]
    assert 2.0 * math.pi / w_peak == pytest.approx(9.53, abs=1e-3)  # Tp 9.53 s
    assert spec(np.array([0.5 * spec.omega_lo, 1.5 * spec.omega_hi])).tolist() == [0.0, 0.0]
    # [0.5, 3.5] omega_p keeps 99.5 % of the energy of the unbounded JONSWAP
    assert spec.captured_fraction == pytest.approx(0.9946, abs=5e-4)


@pytest.mark.parametrize(("gamma", "t1_tp", "tz_tp"), [
    (1.0, 0.7718, 0.7104),  # Pierson-Moskowitz: T1 = 0.772 Tp, Tz = 0.710 Tp (exact)
    (3.3, 0.8348, 0.7777),  # DNV-RP-C205 (3.5.5) fits, gamma = 3.3
])
def test_mean_periods_match_dnv(gamma, t1_tp, tz_tp):
    sea = SeaStateParams(gamma=gamma, band_low_factor=0.1, band_high_factor=40.0)
    spec = make_spectrum(sea, (0.01, 30.0))  # wide band: the moments of the full spectrum
    assert spec.mean_period_s() / 9.53 == pytest.approx(t1_tp, rel=1.5e-3)
    assert spec.zero_crossing_period_s() / 9.53 == pytest.approx(tz_tp, rel=1.5e-3)


def test_components_carry_the_spectrum():
    comps = make_components(SS5, RAO_BAND)
    assert comps.count == 200
    # random frequency inside each equal bin
    edges = comps.spectrum.omega_lo + np.arange(201) * comps.d_omega_radps
    assert np.all((comps.omega_radps >= edges[:-1]) & (comps.omega_radps < edges[1:]))
    # single summation: sum A_i^2 / 2 is the Riemann sum of m0 = Hs^2/16 (within 0.5 %)
    assert 4.0 * math.sqrt(np.sum(comps.amplitude_m**2) / 2.0) == pytest.approx(3.25, rel=5e-3)
    np.testing.assert_allclose(comps.k_radpm, comps.omega_radps**2 / G_MPS2)  # deep water
    assert np.all(comps.theta_rad == pytest.approx(math.pi / 2))  # long-crested: all at theta


def test_same_seed_same_waves_other_seed_other_waves():
    a, b = make_components(SS5, RAO_BAND), make_components(SeaStateParams(), RAO_BAND)
    for name in ("omega_radps", "theta_rad", "amplitude_m", "eps_rad"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert a.elevation(37.0, 120.0, -40.0) == b.elevation(37.0, 120.0, -40.0)
    c = make_components(SeaStateParams(seed=2), RAO_BAND)
    assert not np.allclose(a.eps_rad, c.eps_rad)
    assert a.elevation(37.0, 120.0, -40.0) != pytest.approx(c.elevation(37.0, 120.0, -40.0))


def test_elevation_is_the_sum_with_earth_fixed_phases():
    sea = replace_checked(SS5, spreading="cos-n", components=5)
    comps = make_components(sea, RAO_BAND)
    t, x, y = 12.5, 300.0, -70.0
    ref = sum(a * math.cos(w * t - k * (x * math.cos(th) + y * math.sin(th)) + e)
              for a, w, k, th, e in zip(comps.amplitude_m, comps.omega_radps, comps.k_radpm,
                                         comps.theta_rad, comps.eps_rad, strict=True))
    assert comps.elevation(t, x, y) == pytest.approx(ref, rel=1e-12)  # (2.31)


@pytest.mark.parametrize(("kind", "extra", "std_deg"), [
    ("cos-n", {"spreading_n": 2.0}, math.degrees(math.sqrt(math.pi**2 / 12 - 0.5))),  # 32.5
    ("cos-2s", {"spreading_s": 10.0}, None),
])
def test_spreading_density_and_sampled_directions(kind, extra, std_deg):
    sea = replace_checked(SS5, spreading=kind, **extra)
    grid = np.linspace(-math.pi, math.pi, 40_001)
    dens = spreading_density(sea, grid)
    assert _trapz(dens, grid) == pytest.approx(1.0, abs=1e-6)  # D integrates to 1
    exact_std = math.sqrt(_trapz(grid**2 * dens, grid))
    if std_deg is not None:
        assert math.degrees(exact_std) == pytest.approx(std_deg, rel=1e-4)
    offsets = direction_offsets(sea, (np.arange(2000) + 0.5) / 2000)  # stratified
    assert np.mean(offsets) == pytest.approx(0.0, abs=1e-3)
    assert np.std(offsets) == pytest.approx(exact_std, rel=5e-3)
    comps = make_components(replace_checked(sea, components=400), RAO_BAND)
    dtheta = np.angle(np.exp(1j * (comps.theta_rad - sea.heading_rad)))
    assert np.std(dtheta) == pytest.approx(exact_std, rel=0.03)  # 400 strata, shuffled
    if kind == "cos-n":
        assert np.max(np.abs(dtheta)) <= 0.5 * math.pi


def test_config_file_loads_and_round_trips():
    params = load_wave_params()
    assert params == WaveParams()  # config/waves.toml holds the declared defaults
    assert math.degrees(params.sea.heading_rad) == pytest.approx(90.0)
    assert from_mapping(WaveParams, to_mapping(params)) == params
    assert load_toml(WaveParams, DEFAULT_CONFIG, "waves") == params


@pytest.mark.parametrize(("key", "value", "match"), [
    ("hs_m", -1.0, r"'hs_m' = -1.0: out of range"),
    ("tp_s", 70.0, r"'tp_s' = 70.0: out of range \[2, 60\] s"),
    ("components", 0, r"'components' = 0: out of range"),
    ("components", 2.5, r"'components' = 2.5: expected an integer"),
    ("spreading", "cos-3", r"'spreading' = 'cos-3': expected one of"),
    ("heading_deg", "north", r"'heading_deg' = 'north': expected a number"),
])
def test_bad_sea_state_is_a_clear_error(key, value, match):
    with pytest.raises(ConfigError, match=match):
        replace_checked(SS5, "cli", **{key: value})


def test_bad_file_names_file_and_key(tmp_path):
    text = DEFAULT_CONFIG.read_text().replace("seed = 1", "seed = 1\nswell = 2")
    bad = tmp_path / "waves.toml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"waves.toml: key 'waves.sea.swell' = 2: unknown"):
        load_wave_params(bad)


def test_direct_construction_is_checked_too():
    with pytest.raises(ValueError, match="spreading = 'foo' is unknown"):
        SeaStateParams(spreading="foo")
    with pytest.raises(ValueError, match="components = 0"):
        SeaStateParams(components=0)
    with pytest.raises(ValueError, match="hs_m = -2"):
        SeaStateParams(hs_m=-2.0)


@pytest.mark.parametrize("tp", [2.5, 3.0, 60.0])
def test_tp_outside_the_rao_band_is_a_clear_error(tp):
    # e.g. Tp 3 s: omega_p = 2.09 rad/s is inside the RAOs but 14 % of the energy lies above
    # their 3.14 rad/s; Tp 60 s puts half the spectrum below 0.105 rad/s
    with pytest.raises(ValueError, match=rf"tp_s = {tp:g} s.*RAOs cover"):
        make_spectrum(SeaStateParams(tp_s=tp), RAO_BAND)
    with pytest.raises(ValueError, match=r"tp_s = 1.5 s puts the peak frequency 4.189 rad/s "
                                         r"outside the RAO band"):
        make_spectrum(SeaStateParams(tp_s=1.5), RAO_BAND)  # below the file range [2, 60] s

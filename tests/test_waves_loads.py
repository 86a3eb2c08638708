"""First-order loads (2.32) and the Figure 2.4 characteristics; RAO transfer to the model."""

import dataclasses
import math

import numpy as np
import pytest

from sim_bridge.waves import WaveField, WaveLoadParams, WaveParams, sea_state_5
from sim_bridge.waves.naive import naive_first_order
from sim_bridge.waves.params import SeaStateParams
from sim_bridge.waves.rao import RAO_PATH, load_force_raos
from sim_bridge.waves.series import expected_statistics, load_series, load_statistics

NO_RAMP = WaveLoadParams(ramp_s=0.0)
HEADINGS = (0, 45, 90, 180)  # following, stern quartering, beam, head (Figure 2.4)


def _field(beta_deg: float, spreading: str = "long-crested", seed: int = 1) -> WaveField:
    return sea_state_5(math.radians(beta_deg), seed=seed, spreading=spreading, loads=NO_RAMP)


@pytest.fixture(scope="module")
def fig24():
    """Ensemble statistics at 10 m/s, heading 0, sea state 5, short-crested cos^2 (Sec. 2.3)."""
    return {b: expected_statistics(_field(b, "cos-n"), 10.0, 0.0) for b in HEADINGS}


def test_rao_moments_are_moved_to_the_model_reference_point():
    raw = np.load(RAO_PATH)["force_rao"]
    raos = load_force_raos(1.54, -2.547)
    y, k, n = raw[1], raw[3], raw[5]
    np.testing.assert_allclose(raos.H[2, :, :36], k - 1.54 * y, rtol=1e-12)  # K - 1.54 Y
    np.testing.assert_allclose(raos.H[3, :, :36], n - 2.547 * y, rtol=1e-12)  # N - 2.547 Y
    np.testing.assert_array_equal(raos.H[:, :, 36], raos.H[:, :, 0])  # 360 deg == 0 deg
    assert raos.band == pytest.approx((0.1047198, 3.141593))


@pytest.mark.parametrize("spreading", ["long-crested", "cos-n", "cos-2s"])
def test_fast_loads_equal_the_naive_loop(spreading):
    field = _field(60.0, spreading)
    states = [(10.0, 0.3, 0.01, 812.0, -95.0, 0.42, 0.0, 0.0, 0.0, 95.5),
              (3.1, 0.0, 0.0, -40.0, 2500.0, -7.9, 0.0, 0.0, 0.0, 40.0),  # psi < -2 pi
              (10.289, 0.0, 0.0, 0.0, 0.0, 2 * math.pi - 1e-12, 0.0, 0.0, 0.0, 95.5),
              (11.5, 0.0, 0.0, 1.0, 1.0, 3.0, 0.0, 0.0, 0.0, 95.5)]  # u clamped to 10.289
    for t, x in zip((0.0, 77.7, 401.3, 1000.0), states, strict=True):
        fast = field.first_order(t, x)
        ref = naive_first_order(field.components, field.raos, t, x)
        scale = np.abs(field.component_loads(x)).sum(axis=0)  # sum_i |A_i H_ij|
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-11 * scale.max())


def test_loads_are_continuous_in_heading_through_every_cell_and_the_wrap():
    field = _field(30.0, "cos-n")
    psi = np.linspace(-0.3, 2 * math.pi + 0.3, 40_001)  # steps of 1.7e-4 rad, wraps twice
    f = np.array([field.first_order(50.0, (10.0, 0, 0, 100.0, 50.0, p, 0, 0, 0, 95.5))
                  for p in psi])
    scale = np.abs(field.component_loads((10.0, 0, 0, 0, 0, 0.0, 0, 0, 0, 0))).sum(axis=0)
    steps = np.max(np.abs(np.diff(f, axis=0)), axis=0) / scale
    # |dH/dbeta| <= ~5 |H| per rad here, so a 1.7e-4 rad step moves a load < 1e-3 of
    # sum |A H|; a wrong cell or wrap would jump by O(1) of it
    assert np.all(steps < 1e-3), steps
    np.testing.assert_allclose(f[0], field.first_order(50.0, (10.0, 0, 0, 100.0, 50.0,
                                                             -0.3 + 2 * math.pi, 0, 0, 0, 0)),
                               rtol=1e-9)  # periodic in psi


def test_ramp_scales_all_loads_in():
    params = WaveParams(loads=WaveLoadParams(ramp_s=60.0))
    field, free = WaveField(params), WaveField(dataclasses.replace(params, loads=NO_RAMP))
    x = (10.0, 0, 0, 0, 0, 0.0, 0, 0, 0, 95.5)
    assert field(0.0, x) == (0.0, 0.0, 0.0, 0.0)
    assert np.allclose(field(30.0, x), 0.5 * np.array(free(30.0, x)))  # half-cosine midpoint
    assert field(60.0, x) == free(60.0, x)


def test_only_first_order_or_only_drift():
    x = (10.0, 0, 0, 0, 0, 0.0, 0, 0, 0, 95.5)
    loads_off = dataclasses.replace(NO_RAMP, first_order=False)
    drift_only = WaveField(WaveParams(loads=loads_off))
    d = drift_only.drift(x)
    assert drift_only(5.0, x) == (d.f1_n, d.f2_n, 0.0, d.f6_nm)  # no 2nd-order roll (2.42)
    assert d.f1_n < 0 and d.f2_n > 0 and d.f6_nm > 0  # beam sea from port, see test_waves_drift


def test_figure_2_4_encounter_frequency_head_highest_following_lowest(fig24):
    for dof in ("surge", "sway", "roll", "yaw"):
        we = {b: fig24[b][dof].encounter_freq_radps for b in HEADINGS}
        assert we[180] > max(we[0], we[45], we[90]), (dof, we)
        assert we[0] < min(we[45], we[90], we[180]), (dof, we)
    # omega_e = omega - k U cos(beta), U = 10 m/s: around the peak 0.66 rad/s, 0.44 following,
    # 0.66 beam, 1.10 head (cos^2 spreading pulls the extremes towards beam)
    assert fig24[0]["surge"].encounter_freq_radps == pytest.approx(0.29, abs=0.03)
    assert fig24[180]["surge"].encounter_freq_radps == pytest.approx(0.99, abs=0.03)


def test_figure_2_4_beam_sea_largest_sway_and_roll(fig24):
    for dof in ("sway", "roll"):
        std = {b: fig24[b][dof].std for b in HEADINGS}
        assert std[90] == max(std.values()), (dof, std)
        # "relatively small in the following sea and head sea": < 35 % of beam here
        assert max(std[0], std[180]) < 0.35 * std[90], (dof, std)
    assert fig24[90]["sway"].std == pytest.approx(9.0e6, rel=0.02)  # N, measured value
    assert fig24[90]["roll"].std == pytest.approx(1.74e7, rel=0.02)  # N m at the model CG


def test_figure_2_4_following_and_head_seas_small_sway():
    beam = expected_statistics(_field(90), 10.0, 0.0)["sway"].std
    for b in (0, 180):  # long-crested: symmetric hull, the ShipX sway RAO is ~0 there
        assert expected_statistics(_field(b), 10.0, 0.0)["sway"].std < 1e-6 * beam


def test_figure_2_4_head_sea_largest_surge(fig24):
    # In the short-crested sea the surge std is the same at all four headings (ShipX surge
    # RAO symmetric about beam, and 1.69e6 N within 1 %), so the head sea's larger surge
    # peaks come from its higher encounter frequency: the expected maximum of a 600 s
    # record, sigma sqrt(2 ln n_cycles), is largest in head seas (Figure 2.4's time histories).
    std = [fig24[b]["surge"].std for b in HEADINGS]
    assert max(std) < 1.01 * min(std)
    peak = {b: fig24[b]["surge"].max for b in HEADINGS}
    assert peak[180] == max(peak.values()), peak
    assert peak[180] > 1.02 * peak[90] and peak[180] > 1.1 * peak[45], peak
    # long-crested, the ShipX data put the stern-quartering surge above head seas (see docs)
    long = {b: expected_statistics(_field(b), 10.0, 0.0)["surge"].std for b in (0, 45, 180)}
    assert long[180] == pytest.approx(long[0], rel=1e-3) and long[45] > long[180]


def test_time_series_statistics_match_the_ensemble_in_beam_sea():
    field = _field(90, "cos-n")
    series = load_series(field, 10.0, 0.0, 600.0, 0.1, first_order_only=True)
    sampled, expected = load_statistics(series), expected_statistics(field, 10.0, 0.0)
    for dof in ("sway", "roll", "yaw"):  # 600 s = ~75 encounters: within 10 % (seed 1)
        assert sampled[dof].std == pytest.approx(expected[dof].std, rel=0.10), dof
        assert sampled[dof].encounter_freq_radps == pytest.approx(
            expected[dof].encounter_freq_radps, rel=0.10), dof
        assert abs(sampled[dof].mean) < 0.05 * sampled[dof].std  # first order: zero mean
    # the wave elevation at the moving ship has Hs = 4 std: 3.25 m within 10 %
    assert 4.0 * np.std(series.elevation_m) == pytest.approx(3.25, rel=0.10)


def test_speed_outside_the_grid_clamps_or_raises():
    field = _field(90)
    x_hi = (12.0, 0, 0, 10.0, 10.0, 0.1, 0, 0, 0, 95.5)
    x_edge = (10.28889, 0, 0, 10.0, 10.0, 0.1, 0, 0, 0, 95.5)
    assert field.first_order(3.0, x_hi) == pytest.approx(field.first_order(3.0, x_edge))
    strict = sea_state_5(math.pi / 2, loads=dataclasses.replace(
        NO_RAMP, speed_outside_grid="error"))
    with pytest.raises(ValueError, match=r"surge speed u = 12.0 m/s outside the RAO grid"):
        strict.first_order(3.0, x_hi)
    with pytest.raises(ValueError, match="non-finite ship state"):
        field(3.0, (10.0, 0, 0, 10.0, 10.0, math.nan, 0, 0, 0, 95.5))


def test_encounter_frequency_comes_from_the_earth_fixed_phases():
    # one component, head sea at 10 m/s: the load oscillates at omega + k U (Doppler)
    sea = SeaStateParams(heading_rad=math.pi, components=1, seed=3)
    field = WaveField(WaveParams(sea=sea, loads=NO_RAMP))
    w, k = float(field.components.omega_radps[0]), float(field.components.k_radpm[0])
    series = load_series(field, 10.0, 0.0, 400.0, 0.05, first_order_only=True)
    ups = load_statistics(series)["surge"].encounter_freq_radps
    period = 2 * math.pi / (w + k * 10.0)
    assert ups == pytest.approx(w + k * 10.0, abs=2 * math.pi / 400.0)  # +-1 crossing
    assert period < 2 * math.pi / w

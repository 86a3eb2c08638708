"""Calm-water manoeuvres: the seed's steady yaw rates and the Figure 2.1 trends."""

import itertools
import math

import pytest

from sim_bridge.s175.model import ModelDomainError
from sim_bridge.s175.params import S175Params
from tools.maneuvers import turning_circle, zigzag

P = S175Params(delta_max_rad=math.radians(35.0))
N7 = 66.85


@pytest.fixture(scope="module")
def turns():
    return {d: turning_circle(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(d),
                              duration_s=1200.0, dt=0.2, steady_window_s=100.0)
            for d in (5, 10, 15, 20, 25, 30, 35)}


@pytest.mark.parametrize(("deg", "r_seed"), [(5, 0.0058), (10, 0.0078), (15, 0.0089)])
def test_steady_yaw_rates(turns, deg, r_seed):
    # Section 4.3.2: 0.0058 / 0.0078 / 0.0089 rad/s; printed to 2 significant figures
    assert turns[deg].steady_r_radps == pytest.approx(r_seed, abs=5e-5)


def test_figure_2_1_trends(turns):
    degs = sorted(turns)
    diam = [turns[d].tactical_diameter_m for d in degs]
    speed = [turns[d].steady_u_mps for d in degs]
    yaw = [turns[d].steady_r_radps for d in degs]
    heel = [abs(turns[d].max_phi_deg) for d in degs]
    assert all(a > b for a, b in itertools.pairwise(diam))    # (a) smaller turning diameter
    assert all(a > b for a, b in itertools.pairwise(speed))  # (b) larger speed loss
    assert all(a < b for a, b in itertools.pairwise(yaw))      # (d) larger yaw rate
    assert all(a < b for a, b in itertools.pairwise(heel))    # (e) larger transient roll
    sway = {d: abs(turns[d].steady_v_mps) for d in degs}
    assert sway[5] < sway[10] < sway[15] < sway[20]      # (c) larger sway ...
    assert sway[35] < sway[30] < sway[25]                # ... reversed near 35 deg
    steady_heel = {d: abs(turns[d].steady_phi_deg) for d in degs}
    assert steady_heel[35] < steady_heel[30] < steady_heel[20]  # (e) steady heel reverses


def test_turning_circle_geometry(turns):
    t20 = turns[20]
    # 20 deg from 7 m/s: tactical diameter about 5.8 L, advance about 4.1 L (this model)
    assert 900 < t20.tactical_diameter_m < 1100 and 650 < t20.advance_m < 800
    assert t20.steady_phi_deg < 0  # starboard turn heels to port (outward)


def test_zigzag_10_10():
    z = zigzag(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(10),
               heading_rad=math.radians(10), duration_s=400.0)
    assert len(z.switch_times_s) >= 3 and len(z.overshoot_deg) >= 2
    assert 2.0 < z.overshoot_deg[0] < 6.0 and 2.0 < z.overshoot_deg[1] < 7.0
    assert z.switch_times_s[0] == pytest.approx(39.2, abs=0.5)


def test_turn_reports_whether_it_is_steady(turns):
    # 1200 s: every rudder angle has turned > 360 deg (5 deg: 391 deg) with r constant to < 0.1 %
    assert all(turns[d].steady for d in turns)
    assert turns[20].metrics()["steady"] is True
    # 600 s at 20 deg: r varies 0.1 % but the heading turned only 338 deg -> not steady
    t600 = turning_circle(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(20),
                          duration_s=600.0, dt=0.2)
    assert math.degrees(t600.trajectory.x[-1, 5]) == pytest.approx(337.7, abs=1.0)
    assert t600.steady is False
    # 300 s: r still varies 2.1 % over the last 100 s (heading 171 deg) -> not steady
    t300 = turning_circle(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(20),
                          duration_s=300.0, dt=0.2)
    r = t300.trajectory.x[t300.trajectory.t >= 200.0, 2]
    assert (r.max() - r.min()) / abs(r.mean()) == pytest.approx(0.0215, abs=0.001)
    assert t300.steady is False


@pytest.mark.parametrize("deg", [36.0, -40.0])
def test_rudder_beyond_delta_max_is_rejected(deg):
    with pytest.raises(ModelDomainError, match=r"exceeds delta_max 35 deg"):
        turning_circle(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(deg), duration_s=10.0)
    with pytest.raises(ModelDomainError, match=r"exceeds delta_max 35 deg"):
        zigzag(P, u0_mps=7.0, n_rpm=N7, rudder_rad=math.radians(deg),
               heading_rad=math.radians(10), duration_s=10.0)

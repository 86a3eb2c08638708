"""The model-boat hull plant: particulars, empirical coefficients, signs, trim, design model."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from hal.params import ConfigError, replace_checked
from sim_bridge.model_boat.coefficients import derive
from sim_bridge.model_boat.model import (
    ModelBoatDomainError,
    _crossflow_integrals,
    derivatives,
    make_core,
)
from sim_bridge.model_boat.params import DEFAULT_CONFIG, ModelBoatParams, load_model_boat_params
from sim_bridge.model_boat.simulator import (
    ModelBoatSimulator,
    design_model,
    initial_state,
    trim_propeller_rpm,
)

P = ModelBoatParams()


def test_config_is_table_2_3_and_loads_strictly(tmp_path):
    p = load_model_boat_params(DEFAULT_CONFIG)
    assert p == P
    h = p.hull  # Table 2.3
    assert (h.length_m, h.beam_m, h.draft_m, h.mass_kg, h.inertia_z_kgm2) == \
        (1.60, 0.38, 0.17, 38.0, 2.7)
    bad = tmp_path / "b.toml"
    bad.write_text(DEFAULT_CONFIG.read_text().replace("span_m = 0.10", "span_m = -0.1"))
    with pytest.raises(ConfigError, match=r"b\.toml.*model_boat\.rudder\.span_m.*-0\.1"):
        load_model_boat_params(bad)
    with pytest.raises(ConfigError, match="outside the hull"):
        replace_checked(P, rudder={**_rudder_mapping(), "x_m": -0.9})


def _rudder_mapping():
    from hal.params import to_mapping
    return to_mapping(P)["rudder"]


def test_clarke_derivatives_match_hand_calculation():
    # by hand: CB = 38/(1000*1.6*0.38*0.17) = 0.3676, pi (T/L)^2 = 0.035466
    c = derive(P)
    assert c.block_coefficient == pytest.approx(0.3676, abs=1e-4)
    hand = {"Yv": -0.04713, "Yr": 0.005544, "Nv": -0.02678, "Nr": -0.007242,
            "Yvdot": -0.02993, "Yrdot": -0.005058, "Nvdot": -0.006017, "Nrdot": -0.000672}
    for name, value in hand.items():
        assert getattr(c.clarke, name) == pytest.approx(value, rel=2e-3), name
    assert c.wetted_surface_m2 == pytest.approx(0.686, abs=1e-3)  # Denny-Mumford


@pytest.mark.parametrize("v, r", [(0.3, 0.1), (0.1, 0.5), (-0.05, 0.4), (0.0, -0.2),
                                  (-0.2, 0.0), (0.0, 0.0)])
def test_crossflow_integrals_are_exact(v, r):
    L = 1.6
    i1 = quad(lambda x: abs(v + r * x) * (v + r * x), -L / 2, L / 2, points=[-v / r] if r else
              None)[0]
    i2 = quad(lambda x: x * abs(v + r * x) * (v + r * x), -L / 2, L / 2)[0]
    got = _crossflow_integrals(v, r, L)
    assert got == pytest.approx((i1, i2), abs=1e-12)


def test_signs_rudder_and_differential_thrust():
    n = trim_propeller_rpm(P, 1.0)
    x0 = initial_state(1.0)
    right = derivatives(x0, (0.1, 0.1), (n, n), P)
    assert right[2] > 0.0  # positive rudder -> r > 0 (starboard turn)
    assert right[0] < 0.0  # rudder drag slows the boat
    diff = derivatives(x0, (0.0, 0.0), (n - 200, n + 200), P)
    assert diff[2] < 0.0   # starboard propeller faster -> bow to port
    mirror = derivatives([1.0, 0.0, 0.0, 0, 0, 0], (-0.1, -0.1), (n, n), P)
    assert mirror[1:3] == pytest.approx(-right[1:3], rel=1e-12)  # port/starboard symmetry


def test_trim_and_straight_run_at_towing_speed():
    n = trim_propeller_rpm(P, 1.0)
    assert n == pytest.approx(1046.84, abs=0.05)  # documented in docs/model_boat.md
    sim = ModelBoatSimulator(P, initial_state(1.0), 0.05)
    for _ in range(400):  # 20 s straight
        sim.step(0.0, 0.0, n, n)
    u, v, r, x, y, psi = sim.x
    assert u == pytest.approx(1.0, abs=1e-6)
    assert (v, r, y, psi) == (0.0, 0.0, 0.0, 0.0)
    assert x == pytest.approx(20.0, abs=1e-4)


def test_rk4_matches_solve_ivp():
    n = trim_propeller_rpm(P, 1.0)
    core = make_core(P)
    sim = ModelBoatSimulator(P, initial_state(1.0), 0.02)
    for _ in range(500):
        sim.step(0.3, 0.2, n, n + 100)
    ref = solve_ivp(lambda t, z: core(*z, 0.3, 0.2, n, n + 100), (0, 10), initial_state(1.0),
                    rtol=1e-10, atol=1e-12).y[:, -1]
    assert sim.x == pytest.approx(ref, abs=1e-6)


def test_design_model_at_one_metre_per_second():
    dm = design_model(P, 1.0)
    # regression values, docs/model_boat.md
    assert dm.a22 == pytest.approx(-10.762, abs=1e-3)
    assert dm.b2 == pytest.approx(5.8932, abs=1e-3)
    A = np.array([[dm.a11, dm.a12], [dm.a21, dm.a22]])
    poles = np.sort(np.linalg.eigvals(A).real)
    assert poles == pytest.approx([-8.854, -0.685], abs=2e-3)
    assert 0.35 * dm.u_mps < 0.5  # seed gains c2 > c1 u hold at the tank speed
    # a11 > 0 (sway alone unstable: L/B = 4.2 may be outside Clarke et al.'s fitted ships)
    # while the coupled system is stable; the config and docs state these very numbers
    assert dm.a11 == pytest.approx(1.2232, abs=1e-3)
    for path in (DEFAULT_CONFIG, DEFAULT_CONFIG.parents[1] / "docs" / "model_boat.md"):
        text = " ".join(path.read_text().replace("#", " ").split())
        assert "L/B = 4.2" in text and f"+{dm.a11:.2f} 1/s" in text, path
        assert f"{poles[0]:.2f} and {poles[1]:.2f} 1/s" in text, path


def test_linear_design_model_predicts_small_rudder_response():
    dm = design_model(P, 1.0)
    A = np.array([[dm.a11, dm.a12], [dm.a21, dm.a22]])
    ratios = []
    for deg in (0.25, 2.0):
        d = math.radians(deg)
        sim = ModelBoatSimulator(P, initial_state(1.0), 0.02)
        for _ in range(750):  # 15 s: steady turn
            sim.step(d, d, dm.n_rpm, dm.n_rpm)
        steady = -np.linalg.solve(A, [dm.b1 * d, dm.b2 * d])
        ratios.append(sim.x[2] / steady[1])
    # nonlinear / linear steady yaw rate: 0.991 at 0.25 deg (-> 1 as delta -> 0), 0.934 at
    # 2 deg (speed loss from rudder drag, cross-flow drag)
    assert ratios[0] == pytest.approx(1.0, abs=0.015)
    assert 0.9 < ratios[1] < ratios[0]


@pytest.mark.parametrize("state, deltas, ns, match", [
    ([math.nan, 0, 0, 0, 0, 0], (0, 0), (0, 0), "state outside"),
    ([1, 0, 20.0, 0, 0, 0], (0, 0), (0, 0), "state outside"),
    ([1, 0, 0, 0, 0, 0], (2.0, 0), (0, 0), "inputs outside"),
    ([1, 0, 0, 0, 0, 0], (0, 0), (0, 1e5), "inputs outside"),
    ([1, 0, 0, 0, 0], (0, 0), (0, 0), "need 6 states"),
])
def test_domain_errors_are_clear(state, deltas, ns, match):
    with pytest.raises(ModelBoatDomainError, match=match):
        derivatives(state, deltas, ns, P)


def test_bollard_and_stopped_cases_are_finite():
    still = derivatives([0, 0, 0, 0, 0, 0], (0.0, 0.0), (0.0, 0.0), P)
    assert np.all(still == 0.0)
    bollard = derivatives([0, 0, 0, 0, 0, 0], (0.3, 0.3), (1000, 1000), P)
    assert bollard[0] > 0 and bollard[2] > 0  # slipstream steers at zero speed

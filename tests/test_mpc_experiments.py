"""The seed's Chapter 4 findings on the nonlinear S175 (calm water, 7 m/s, e0 = 200 m, 300 s).

Each experiment runs once per module (about 15 s in all on this machine). Tolerances are stated
beside each assertion with the seed's figure.
"""

import pytest

from tools.experiments.exp_mpc_calm import mpc_horizon, mpc_roll, mpc_ts, mpc_weights
from tools.experiments.exp_mpc_two_input import mpc_two_input


@pytest.fixture(scope="module")
def ts():
    return mpc_ts()


@pytest.fixture(scope="module")
def horizon():
    return mpc_horizon()


@pytest.fixture(scope="module")
def weights():
    return mpc_weights()


@pytest.fixture(scope="module")
def roll():
    return mpc_roll()


@pytest.fixture(scope="module")
def two_input():
    return mpc_two_input()


def test_mpc_ts_1s_and_2s_almost_the_same(ts):
    diff = {r.name: r.metrics["e_rms_diff_to_ts1_m"] for r in ts.runs}
    # Fig. 4.1: 1 s and 2 s "almost indistinguishable": within 1 m RMS of e (e0 = 200 m)
    assert diff["ts2"] < 1.0
    # 3 s and 4 s "start to deviate": the difference grows with T_s
    assert diff["ts2"] < diff["ts3"] < diff["ts4"]
    assert all(r.metrics["converged"] for r in ts.runs)
    assert ts.run("ts2").metrics["t_con_s"] == pytest.approx(188.0, rel=0.1)  # Table 4.3


def test_mpc_horizon_longer_converges_faster_with_diminishing_returns(horizon):
    t = {r.name: r.metrics["t_con_s"] for r in horizon.runs}
    # Fig. 4.2: short horizons do not reach the path within 300 s
    assert t["np10"] is None and t["np20"] is None
    assert t["np40"] > t["np60"] >= t["np80"] - 0.5
    # diminishing returns past 40: 40 -> 160 gains less than 10 % (here 8 %)
    assert (t["np40"] - t["np160"]) / t["np40"] < 0.10
    assert t["np160"] <= t["np80"] + 0.5


def test_mpc_weights_convergence_set_by_c1_not_c2(weights):
    t = {r.name: r.metrics["t_con_s"] for r in weights.runs}
    # Fig. 4.3: G4, G5 (c2 = 0.1, 10, same c1 as G1) converge within 5 % of G1 (here 2-3 %)
    assert t["G4"] == pytest.approx(t["G1"], rel=0.05)
    assert t["G5"] == pytest.approx(t["G1"], rel=0.05)
    # c1 sets it: G2 (c1 = 1.6) > 20 % faster than G1 (8); G3 (40) far slower (> 300 s here)
    assert t["G2"] < 0.8 * t["G1"]
    assert t["G3"] is None or t["G3"] > 1.2 * t["G1"]
    # c2 shapes the rudder and roll: G5 (c2 = 10) rolls > 1 deg less than G1
    roll = {r.name: r.metrics["roll_max_deg"] for r in weights.runs}
    assert roll["G5"] < roll["G1"] - 1.0
    assert weights.run("G5").metrics["rudder_max_deg"] < 30.0


def test_mpc_roll_limits_met_and_tighter_is_slower(roll):
    free = roll.run("no-limit").metrics
    assert free["roll_max_deg"] == pytest.approx(7.78, abs=0.5)  # Table 4.3: 7.78 deg
    for limit in (2.0, 4.0, 6.0, 8.0):
        rec = roll.run(f"roll{limit:g}")
        assert rec.params["roll_max_deg"] == limit
        # met on the nonlinear S175 within 0.2 deg (model mismatch; 2 deg: 2.14 here)
        assert rec.metrics["roll_max_deg"] <= limit + 0.2, rec.metrics
        assert rec.metrics["converged"]
    t = {r.name: r.metrics["t_con_s"] for r in roll.runs}
    # Fig. 4.4: tighter limits slow convergence; 8 deg is as fast as no limit (within 2 %)
    assert t["roll2"] > t["roll4"] >= t["roll8"] - 1.0
    assert t["roll2"] > t["no-limit"] + 10.0
    assert t["roll8"] == pytest.approx(t["no-limit"], rel=0.02)
    # Remark 5.1 was needed at the 2 deg limit, and every infeasible step is counted
    m2 = roll.run("roll2").metrics
    assert m2["infeasible_steps"] >= 1
    assert m2["infeasible_steps"] == m2["relaxed_steps"] + m2["fallback_shifted"] \
        + m2["fallback_fdbs"] + m2["fallback_centred"]


def test_roll5_matches_table_4_4(two_input):
    one = two_input.run("one-input-roll5").metrics
    assert one["roll_max_deg"] == pytest.approx(4.99, abs=0.05)  # Table 4.4: 4.99 deg
    assert one["infeasible_steps"] == 0


def test_two_input_printed_rule_slows_the_shaft_like_the_seed(two_input):
    """Fig. 4.9: the shaft is slowed in turns and max roll drops (Table 4.3: -15.2 %). Only
    the printed pairing of (4.15) does this (here -11.7 %); RMS roll and t_con do not improve
    (docs/mpc.md). OSQP and DAQP give the same runs (checked in the docs' table)."""
    m = two_input.run("two-input-printed-no-limit").metrics
    assert m["roll_max_deg_change_pct"] < -5.0, m
    assert m["n_min_rpm"] < 40.0 and m["n_max_rpm"] < 70.0  # slowed, never sped up
    assert m["t_con_s_change_pct"] < 15.0                 # seed -8.5 %; here +8.6 %
    assert abs(m["roll_rms_deg_change_pct"]) < 5.0         # seed -9.7 %; here +0.4 %


def test_two_input_consistent_rule_speeds_up_instead(two_input):
    """With each turn predicted by the model of its own sign, b_i2 say that more shaft speed
    turns faster: the MPC runs the shaft to its 160 rpm limit, converges faster and rolls more
    (the opposite of Tables 4.3-4.5; documented)."""
    m = two_input.run("two-input-no-limit").metrics
    assert m["n_max_rpm"] > 150.0
    assert m["t_con_s_change_pct"] < -20.0
    assert m["roll_max_deg_change_pct"] > 20.0


def test_two_input_models_do_not_hold_the_roll_bound(two_input):
    """Table 4.4 has 4.99 deg for both; here the speed change the models cannot predict (u is
    fixed in (4.12)) breaks the 5 deg bound with two inputs, with infeasible steps counted."""
    for variant in ("two-input", "two-input-printed"):
        m = two_input.run(f"{variant}-roll5").metrics
        assert m["roll_max_deg"] > 5.2 and m["infeasible_steps"] > 0, (variant, m)


@pytest.mark.xfail(strict=True, reason="Tables 4.3-4.5 not reproduced: with u fixed in the "
                   "linear models (4.12) the two-input MPC cannot see that speed raises roll "
                   "(docs/mpc.md); XPASS would mean the seed's finding now holds")
def test_seed_claim_two_input_lowers_roll_without_slower_convergence(two_input):
    m = two_input.run("two-input-no-limit").metrics  # the consistent (4.15) pairing
    assert m["roll_max_deg_change_pct"] < -5.0       # Table 4.3: -15.17 %
    assert m["roll_rms_deg_change_pct"] < -5.0       # Table 4.3: -9.72 %
    assert m["t_con_s_change_pct"] < 5.0             # Table 4.3: -8.51 %

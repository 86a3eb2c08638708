"""Chapter 5 findings in sea state 5 (10 m/s, beam sea for the path, seed 1): hard limits
with Remark 5.1, gain re-tuning, soft and tightened limits (about 10 s in all)."""

import pytest

from tools.experiments.exp_mpc_waves import mpc_soft, mpc_waves


@pytest.fixture(scope="module")
def waves():
    return mpc_waves()


@pytest.fixture(scope="module")
def soft():
    return mpc_soft()


def test_hard_limits_in_waves(waves):
    free = waves.run("no-limit").metrics
    hard20, hard15 = waves.run("hard20").metrics, waves.run("hard15").metrics
    # Fig. 5.1: seed 26 -> 19 deg with the 20 deg limit. This sea rolls the ship less (18.9
    # deg unconstrained), so 20 deg never binds here: only "no worse" is asserted for it ...
    assert hard20["roll_max_deg"] <= free["roll_max_deg"] + 0.1
    # ... and the 15 deg limit is the binding case (below the free 18.9 deg by > 3 deg)
    assert free["roll_max_deg"] > 15.0 + 3.0
    # Fig. 5.2 / Remark 5.1: at 15 deg the hard QP becomes infeasible; every such step is
    # counted and handled (near-term roll rows dropped), the run goes on
    assert hard15["infeasible_steps"] >= 1
    assert hard15["infeasible_steps"] == hard15["relaxed_steps"] + hard15["fallback_shifted"] \
        + hard15["fallback_fdbs"] + hard15["fallback_centred"]
    assert hard15["roll_max_deg"] <= 15.0 + 0.5   # here 14.9 deg
    assert all(r.metrics["t_settle_s"] is not None for r in waves.runs)


def test_free_roll_estimate_for_tightening(soft):
    # Fig. 5.4: about 5 deg with the rudder at zero in the beam sea (here 4.7 deg)
    assert 3.0 <= soft.notes["free_roll_max_deg"] <= 7.0


def test_retuning_meets_both_goals_at_higher_c2(soft):
    rolls = [r.metrics["roll_max_deg"] for r in soft.runs if r.name.startswith("retuned")]
    assert rolls == sorted(rolls, reverse=True)  # more rudder penalty, less roll
    smallest = soft.notes["smallest_retuned_c2_meeting_goal"]
    # Fig. 5.3: goals met by re-tuning (seed: c2 = 5 for 15 deg and 20 for 10 deg; this
    # test-bed needs c2 = 10 and 30)
    assert smallest["15"] is not None and smallest["10"] is not None
    assert smallest["10"] > smallest["15"]
    settle = [r.metrics["t_settle_s"] for r in soft.runs if r.name.startswith("retuned")]
    assert settle[-1] > settle[0]  # at the expense of slower convergence


def test_soft_tightened_limits_keep_the_goals(soft):
    goal15, goal10 = soft.run("soft-goal15").metrics, soft.run("soft-goal10").metrics
    # Fig. 5.5: nominal soft bounds (goal - free roll) keep the actual roll within the goals
    assert goal15["roll_goal_met"] and goal10["roll_goal_met"]
    assert goal15["infeasible_steps"] == goal10["infeasible_steps"] == 0  # never infeasible
    assert soft.run("soft-goal10").params["nominal_bound_deg"] == pytest.approx(
        10.0 - soft.notes["free_roll_max_deg"])
    # the tighter nominal bound converges slower
    assert goal10["t_settle_s"] > goal15["t_settle_s"]

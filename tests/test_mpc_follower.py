"""The MPC follower: interface, config errors, the counted fallback chain, Remark 5.1."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from firmware_py.control.base import FollowerInput, FollowerOutput, PathFollower
from firmware_py.control.mpc.backends import QpSolution
from firmware_py.control.mpc.follower import MpcPathFollower
from firmware_py.control.mpc.params import load_mpc_config
from hal.params import ConfigError, replace_checked

CONFIG = Path(__file__).resolve().parents[1] / "config" / "mpc.toml"


def _follower(fallback=None, **overrides) -> MpcPathFollower:
    base = load_mpc_config(CONFIG)
    cfg = load_mpc_config(CONFIG, replace_checked(base.params, **overrides))
    return MpcPathFollower(cfg, fallback)


def _inp(t=0.0, e=200.0, psi=0.0, phi=0.0, delta=0.0, r=0.0) -> FollowerInput:
    return FollowerInput(t_s=t, e_m=e, psi_tilde_rad=psi, u_mps=7.0, r_radps=r,
                         phi_rad=phi, delta_rad=delta, n_rpm=66.85)


class ConstantRudder:
    """A stand-in fallback follower (the FDBS role) with a fixed command."""

    name, period_s = "constant", 2.0

    def __init__(self, delta: float) -> None:
        self.delta, self.resets, self.steps = delta, 0, 0

    def reset(self) -> None:
        self.resets += 1

    def step(self, inp: FollowerInput) -> FollowerOutput:
        self.steps += 1
        return FollowerOutput(self.delta)

    def status(self) -> object:
        return None


class FailingBackend:
    name = "failing"

    def solve(self, q, l, u, z0, y0) -> QpSolution:
        return QpSolution(False, "maximum iterations reached", np.zeros(q.size), None, 7, 0.0)


def test_is_a_path_follower_with_the_configured_period():
    f = _follower()
    assert isinstance(f, PathFollower)
    assert f.period_s == 2.0 and f.name == "mpc-1in"


def test_first_move_turns_towards_the_path_within_rate_limit():
    f = _follower()
    out = f.step(_inp(e=200.0))  # starboard of the path: turn to port
    assert out.n_c_rpm is None
    # (4.10): at most 5 deg/s * 2 s = 10 deg from the rudder now (0)
    assert -math.radians(10.0) - 1e-9 <= out.delta_c_rad < -math.radians(1.0)
    st = f.status()
    assert st.source == "mpc" and st.solved == 1 and st.solver_status == "solved"


def test_config_errors_name_file_key_and_value(tmp_path):
    bad = tmp_path / "mpc.toml"
    text = CONFIG.read_text().replace('"s175_linear_models.toml"',
                                      f'"{CONFIG.with_name("s175_linear_models.toml")}"')
    bad.write_text(text.replace("horizon = 60", "horizon = 0"))
    with pytest.raises(ConfigError, match=r"mpc\.toml: key 'mpc\.horizon' = 0: out of range"):
        load_mpc_config(bad)
    bad.write_text(text.replace('model_set = "speed_7mps"', 'model_set = "speed_8mps"'))
    with pytest.raises(ConfigError, match=r"speed_8mps.*missing table"):
        load_mpc_config(bad)


def test_fallback_chain_shifted_plan_then_fdbs_then_centred():
    fdbs = ConstantRudder(math.radians(3.0))
    f = _follower(fdbs, shifted_plan_max_steps=2)
    f.step(_inp(0.0))
    plan = f._plan.copy()
    f.backends["m1"] = FailingBackend()
    cmds = [f.step(_inp(2.0 * k)).delta_c_rad for k in range(1, 5)]
    st = f.status()
    # steps 1-2 from the shifted plan, then FDBS (reset once when it took over)
    # (the plan meets (4.10) to the solver's tolerance; the output limiter makes it exact)
    assert cmds[0] == pytest.approx(plan[1, 0], abs=1e-5)
    assert cmds[1] == pytest.approx(plan[2, 0], abs=1e-5)
    assert st.fallback_shifted == 2 and st.fallback_fdbs == 2 and fdbs.resets == 2
    assert st.source == "fdbs" and st.infeasible == 4 and st.solved == 1
    # the FDBS command still leaves rate-limited: <= 10 deg per 2 s step
    assert abs(cmds[2] - cmds[1]) <= math.radians(10.0) + 1e-12
    f_none = _follower(None, shifted_plan_max_steps=0)
    f_none.backends["m1"] = FailingBackend()
    out = f_none.step(_inp(0.0, delta=math.radians(4.0)))
    assert out.delta_c_rad == 0.0 and f_none.status().fallback_centred == 1


def test_non_finite_measurement_falls_back():
    f = _follower()
    out = f.step(_inp(e=math.nan))
    assert out.delta_c_rad == 0.0 and f.status().source == "centred"


def test_fallback_period_must_match():
    fdbs = ConstantRudder(0.0)
    fdbs.period_s = 0.1
    with pytest.raises(ValueError, match=r"must run at the MPC period 2\.0 s"):
        _follower(fdbs)


def test_remark_5_1_infeasible_hard_roll_is_relaxed_and_counted():
    # already heeled 6 deg with a 5 deg hard bound: the first rows cannot hold (Remark 5.1)
    f = _follower(roll_constraint="hard", roll_max_deg=5.0)
    f.step(_inp(phi=math.radians(6.0), r=0.0))
    st = f.status()
    assert st.infeasible == 1 and st.relaxed == 1 and st.source == "mpc-relaxed"
    f_hard = _follower(roll_constraint="hard", roll_max_deg=5.0, relax_infeasible=False,
                       shifted_plan_max_steps=0)
    out = f_hard.step(_inp(phi=math.radians(6.0)))
    assert out.delta_c_rad == 0.0 and f_hard.status().fallback_centred == 1


def test_soft_roll_bound_never_infeasible_and_reports_slack():
    f = _follower(roll_constraint="soft", roll_max_deg=5.0)
    f.step(_inp(phi=math.radians(6.0)))
    st = f.status()
    assert st.source == "mpc" and st.infeasible == 0
    assert st.slack_rad > math.radians(0.5)  # the violation shows in the slack


def test_reset_clears_counters_and_plan():
    f = _follower()
    f.step(_inp())
    f.reset()
    assert f.status().steps == 0 and f._plan is None


def test_two_input_commands_the_shaft():
    two = CONFIG.with_name("mpc_two_input.toml")
    cfg = load_mpc_config(two)
    f = MpcPathFollower(cfg)
    out = f.step(_inp(e=200.0))
    assert f.name == "mpc-2in" and out.n_c_rpm is not None
    assert cfg.params.n_min_rpm <= out.n_c_rpm <= cfg.params.n_max_rpm
    f.step(replace(_inp(t=2.0), r_radps=0.01))
    assert f.status().model == "m2" and f.status().model_switches == 1


def test_unmeasured_rudder_angle_is_estimated_from_the_commands():
    f = _follower()
    first = f.step(replace(_inp(0.0), delta_rad=math.nan)).delta_c_rad
    f.step(replace(_inp(2.0), delta_rad=math.nan))
    st = f.status()
    assert st.source == "mpc" and st.solved == 2
    # (2.17) with T_delta = 1 s over T_s = 2 s: 1 - e^-2 of the first command
    assert f.last_theta[6] == pytest.approx((1.0 - math.exp(-2.0)) * first, rel=1e-9)


class FailsAfter:
    """A backend that stops solving after ``n`` solves (a solver fault mid-run)."""

    def __init__(self, inner, n: int) -> None:
        self.inner, self.n, self.name = inner, n, inner.name

    def solve(self, q, l, u, z0, y0) -> QpSolution:
        self.n -= 1
        if self.n < 0:
            return QpSolution(False, "run time limit reached", np.zeros(q.size), None, 0, 0.05)
        return self.inner.solve(q, l, u, z0, y0)


def test_fdbs_takes_over_a_failed_mpc_and_the_ship_still_converges():
    """The real FDBS (issue 4's FdbsFollower, gain2) composed as the fallback stage."""
    from firmware_py.control.fdbs import FdbsFollower
    from firmware_py.control.profiles import load_profile
    from firmware_py.guidance.straight import StraightLine
    from sim_bridge.s175.params import S175Params
    from tools.closed_loop import run_s175, s175_start_state

    profile = load_profile(CONFIG.with_name("fdbs_s175.toml"))
    fdbs = FdbsFollower(replace(profile.fdbs("gain2"), period_s=2.0))
    f = _follower(fdbs)
    f.backends["m1"] = FailsAfter(f.backends["m1"], 20)  # the solver dies at t = 40 s
    run = run_s175(f, StraightLine(), s175_start_state(7.0, 66.8523, 200.0, 0.0),
                   duration_s=600.0, params=S175Params(), n_rpm=66.8523)
    st = f.status()
    assert st.solved == 20 and st.fallback_shifted == 3 and st.source == "fdbs"
    assert st.fallback_fdbs == st.steps - 23
    assert abs(run.e[-1]) < 10.0  # FDBS brings it onto the path (t_con threshold)


class RaisingBackend:
    """A solver that throws (e.g. a failed vector update in generated code)."""

    def solve(self, q, lo, hi, z0, y0):
        raise RuntimeError("update_data_vec failed")


class RaisingFollower(ConstantRudder):
    def step(self, inp):
        raise ZeroDivisionError("fallback broke too")


def test_a_raising_solver_goes_down_the_fallback_chain_not_up_the_stack():
    fdbs = ConstantRudder(math.radians(3.0))
    f = _follower(fdbs, shifted_plan_max_steps=0)
    f.backends["m1"] = RaisingBackend()
    out = f.step(_inp(0.0))
    st = f.status()
    assert st.source == "fdbs" and st.fallback_fdbs == 1 and st.fallback_level == 3
    assert st.solver_status.startswith("error: RuntimeError")
    assert out.delta_c_rad == pytest.approx(math.radians(3.0))
    g = _follower(RaisingFollower(0.0), shifted_plan_max_steps=0)
    g.backends["m1"] = RaisingBackend()
    assert g.step(_inp(0.0)).delta_c_rad == 0.0  # fallback raises too: rudder centred
    assert g.status().source == "centred" and g.status().fallback_level == 4

"""The MPC's QP: discretisation, both forms, and OSQP's accuracy against DAQP (the issue's
accuracy section: first move within 0.1 deg, roll bound held on the linear model within
0.01 deg)."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import cont2discrete

from firmware_py.control.base import FollowerInput
from firmware_py.control.mpc.backends import DaqpBackend, OsqpBackend
from firmware_py.control.mpc.follower import MpcPathFollower
from firmware_py.control.mpc.linear_models import discretise, select_model
from firmware_py.control.mpc.params import SolverParams, load_mpc_config
from firmware_py.control.mpc.problem import build_problems
from firmware_py.control.mpc.qp_condensed import build_condensed
from firmware_py.control.mpc.qp_sparse import build_sparse
from hal.params import replace_checked, to_mapping

CONFIG = Path(__file__).resolve().parents[1] / "config" / "mpc.toml"
TWO = CONFIG.with_name("mpc_two_input.toml")


def _config(path=CONFIG, **overrides):
    base = load_mpc_config(path)
    return load_mpc_config(path, replace_checked(base.params, **overrides))


def test_zoh_matches_scipy_for_m1():
    cfg = load_mpc_config(CONFIG)
    m1 = cfg.models.m1
    model = discretise("m1", m1, 2.0, 1, rudder_lag_s=0.0)
    A, B = np.array(m1.a6), np.array(m1.b6)[:, :1]
    Ad, Bd, *_ = cont2discrete((A, B, np.eye(6), np.zeros((6, 1))), 2.0, method="zoh")
    np.testing.assert_allclose(model.Ad, Ad, atol=1e-12)
    np.testing.assert_allclose(model.Bd, Bd, atol=1e-12)
    assert np.max(np.abs(model.cd)) < 1e-6  # M1: straight-run equilibrium, no offset


@pytest.mark.parametrize("name", ["m2", "m3"])
def test_turn_models_hold_their_equilibrium(name):
    # Table 4.2 M2/M3 are linearisations in a steady turn: there (v, r, p, phi, delta) stays
    cfg = load_mpc_config(TWO)
    lin = getattr(cfg.models, name)
    model = discretise(name, lin, 2.0, 2, rudder_lag_s=1.0)
    x = np.array([0.0, 0.0, lin.v_mps, lin.r_radps, 0.0, lin.phi_rad, lin.delta_rad])
    nxt = model.Ad @ x + model.Bd @ np.array([lin.delta_rad, lin.n_rpm]) + model.cd
    np.testing.assert_allclose(nxt[2:], x[2:], atol=1e-10)
    assert nxt[1] == pytest.approx(lin.r_radps * 2.0, rel=1e-9)  # psi_tilde_dot = r (1.3)


def test_yaw_rate_rule_4_15():
    models = load_mpc_config(TWO).models
    r_c = models.r_c_radps
    assert r_c == pytest.approx(0.00782, abs=1e-5)  # |r| at -10 deg; 0.0078 in Sec. 4.3.2
    assert select_model(0.0, models) == "m1"
    assert select_model(0.99 * r_c, models) == "m1"
    assert select_model(r_c, models) == "m2"        # +15 deg model for r > 0
    assert select_model(-r_c, models) == "m3"
    assert select_model(r_c, models, "printed") == "m3"


def _random_states(rng, count, nx):
    scale = np.array([300.0, 0.3, 0.3, 0.005, 0.002, 0.03, 0.2])[:nx]
    return rng.uniform(-1.0, 1.0, (count, nx)) * scale


@pytest.mark.parametrize("roll", ["none", "hard", "soft"])
def test_condensed_and_sparse_agree_with_daqp(roll):
    cfg = _config(horizon=40, roll_constraint=roll, roll_max_deg=5.0)
    pb = build_problems(cfg)["m1"]
    dense, sparse = build_condensed(pb), build_sparse(pb)
    ref = DaqpBackend(dense, cfg.params.solver)
    osqp_c, osqp_s = OsqpBackend(dense, cfg.params.solver), OsqpBackend(sparse,
                                                                          cfg.params.solver)
    rng = np.random.default_rng(3)
    worst = 0.0
    for x0 in _random_states(rng, 12, pb.nx):
        x0[5] = np.clip(x0[5], -0.05, 0.05)  # start inside the roll bound
        theta = dense.layout.pack(x0, np.array([x0[-1]]), np.zeros(1))
        r = ref.solve(*dense.vectors(theta), None, None)
        assert r.ok, r.status
        for qp, be in ((dense, osqp_c), (sparse, osqp_s)):
            s = be.solve(*qp.vectors(theta), None, None)
            assert s.ok, s.status
            worst = max(worst, abs(qp.first_input(s.z)[0] - dense.first_input(r.z)[0]))
    assert math.degrees(worst) < 0.1  # the 0.1 deg on the first move


@pytest.mark.parametrize(("horizon", "form"), [(60, "condensed"), (160, "sparse")])
def test_osqp_first_move_within_0p1_deg_of_daqp_in_closed_loop(horizon, form):
    """The follower (shifted warm starts) on a plant that is its own linear model, hard 5 deg
    roll bound: N_p = 60 in the default condensed form, N_p = 160 in the sparse form (the
    condensed one is too ill-conditioned there for eps = 1e-5, docs/mpc.md)."""
    # iteration limit only: a time limit would make the test depend on the machine's load
    cfg = _config(horizon=horizon, roll_constraint="hard", roll_max_deg=5.0,
                  solver={**to_mapping(SolverParams()), "formulation": form,
                          "time_limit_s": 0.0})
    follower = MpcPathFollower(cfg)
    model = follower.qps["m1"]
    ref_qp = build_condensed(build_problems(cfg)["m1"])
    ref = DaqpBackend(ref_qp, cfg.params.solver)
    m = build_problems(cfg)["m1"].model
    x = np.array([200.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    worst_move = worst_roll = 0.0
    for k in range(100):  # 200 s
        out = follower.step(FollowerInput(t_s=2.0 * k, e_m=x[0], psi_tilde_rad=x[1],
                                          u_mps=7.0, v_mps=x[2], r_radps=x[3], p_radps=x[4],
                                          phi_rad=x[5], delta_rad=x[6]))
        assert follower.status().source == "mpc", follower.status()
        r = ref.solve(*ref_qp.vectors(follower.last_theta), None, None)
        assert r.ok, r.status
        worst_move = max(worst_move, abs(out.delta_c_rad - ref_qp.first_input(r.z)[0]))
        pred = model.predicted_states(follower.last_solution.z, follower.last_theta)
        worst_roll = max(worst_roll, np.max(np.abs(pred[:, 5])))
        x = m.Ad @ x + m.Bd @ np.array([out.delta_c_rad]) + m.cd
        worst_roll = max(worst_roll, abs(x[5]))
    assert math.degrees(worst_move) < 0.1            # issue: 0.1 deg
    assert math.degrees(worst_roll) < 5.0 + 0.01     # issue: roll bound within 0.01 deg
    assert abs(x[0]) < 20.0                          # and the path is being followed


def test_two_input_qp_agrees_with_daqp():
    cfg = _config(TWO, horizon=30)
    for name, pb in build_problems(cfg).items():
        qp = build_condensed(pb)
        s_osqp = OsqpBackend(qp, cfg.params.solver)
        s_daqp = DaqpBackend(qp, SolverParams(backend="daqp"))
        x0 = np.array([150.0, -0.2, 0.1, 0.004, 0.0, 0.02, 0.1])
        theta = qp.layout.pack(x0, np.array([0.1, 66.85]), np.array([0.0, 66.85]))
        a = s_osqp.solve(*qp.vectors(theta), None, None)
        b = s_daqp.solve(*qp.vectors(theta), None, None)
        assert a.ok and b.ok, name
        da, db = qp.first_input(a.z), qp.first_input(b.z)
        assert math.degrees(abs(da[0] - db[0])) < 0.1, name
        assert abs(da[1] - db[1]) < 1.0, name  # rpm

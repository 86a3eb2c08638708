"""The MPC on the onboard loop: the same controller the test-bed runs, on the simulated boat.

The seed evaluates the MPC only on the S175 (Ch. 4-6) and plans it for the model boat (Sec.
2.4: "MPC ... will be tested in the future"); the bounds here are ours, the same as FDBS's on
the `line` scenario (|e| < 0.1 m within 10 s of AUTO from a 1 m offset, rudders within 30 deg).
"""

import math
import pickle
import shutil
from pathlib import Path

import numpy as np
import pytest

from firmware_py.control.base import FollowerInput
from firmware_py.main import FOLLOWERS, build_follower
from firmware_py.telemetry.logfile import read_log
from hal.params import read_toml
from sim_bridge.model_boat.params import load_model_boat_params
from tools.boat_linear import boat_model_set
from tools.telemetry.scenarios import load_scenario
from tools.telemetry.sil import run_sil
from tools.telemetry.summary import summarize

ROOT = Path(__file__).resolve().parents[1]
ONBOARD = ROOT / "config" / "onboard.toml"


def test_followers_registry_knows_fdbs_and_mpc():
    assert {"fdbs", "mpc"} <= set(FOLLOWERS)
    with pytest.raises(ValueError, match=r"unknown follower 'lqr-x'.*fdbs"):
        build_follower("lqr-x", ONBOARD)


def test_boat_model_file_matches_a_fresh_linearisation():
    fresh = boat_model_set(load_model_boat_params(), 1.0)
    stored = read_toml(ROOT / "config" / "model_boat_linear_models.toml")["speed_1mps"]["m1"]
    np.testing.assert_allclose(np.array(stored["a6"]), np.array(fresh.m1.a6), rtol=1e-9)
    np.testing.assert_allclose(np.array(stored["b6"]), np.array(fresh.m1.b6), rtol=1e-9)
    assert fresh.m1.a6[3][3] == pytest.approx(-10.762, abs=5e-4)  # docs/model_boat.md a22
    assert fresh.m1.b6[3][0] == pytest.approx(5.8932, abs=5e-4)   # b2


def test_mpc_survives_the_trip_to_the_worker_process():
    mpc = build_follower("mpc", ONBOARD)
    copy = pickle.loads(pickle.dumps(mpc))  # how ProcessRunner hands it over
    assert copy.fallback is not None and copy.period_s == mpc.period_s == 0.1
    for k in range(20):
        inp = FollowerInput(t_s=0.1 * k, e_m=1.0 - 0.03 * k, psi_tilde_rad=-0.1,
                            u_mps=1.0, r_radps=-0.05, v_mps=0.01, delta_rad=0.0)
        assert copy.step(inp).delta_c_rad == pytest.approx(mpc.step(inp).delta_c_rad,
                                                           abs=1e-9)


def test_mpc_follows_the_line_on_the_simulated_boat(tmp_path):
    log_path = tmp_path / "mpc.wplog"
    res = run_sil(load_scenario("line"), follower="mpc", log_path=log_path)
    s = res.summary
    assert s["t_con_s"] is not None and s["t_con_s"] <= 10.0  # measured 5.6 s (FDBS 5.5 s)
    assert abs(s["xte_final_m"]) < 0.02                       # measured 0.002 m
    assert s["rudder_max_deg"] <= 30.0 + 1e-6                 # Sec. 2.4 +/-30 deg
    assert [m["to"] for m in s["modes"]] == ["AUTO"]          # no failsafe, no fallback HOLD
    log = read_log(log_path)
    assert log.header["follower"]["name"] == "mpc-1in"
    assert len(log.samples) == s["ticks"] == 40_000           # every tick logged
    assert math.isfinite(float(np.abs(log.samples["v_rudder_port"]).max()))
    levels = summarize(log)["follower_fallbacks"]["time_in_level_s"]
    assert levels["nominal"] == pytest.approx(38.0, abs=0.01)  # every AUTO command from the QP
    assert sum(levels.values()) == pytest.approx(levels["nominal"])


def test_mpc_fallbacks_reach_the_log(tmp_path):
    """A solver that can never finish (max_iter = 1): FDBS takes over, logged tick by tick."""
    for name in ("onboard.toml", "model_boat_linear_models.toml"):
        shutil.copy(ROOT / "config" / name, tmp_path / name)
    text = (ROOT / "config" / "mpc_model_boat.toml").read_text()
    (tmp_path / "mpc_model_boat.toml").write_text(text.replace("max_iter = 4000",
                                                               "max_iter = 1"))
    log_path = tmp_path / "fallback.wplog"
    res = run_sil(load_scenario("line"), follower="mpc", log_path=log_path, duration_s=15.0,
                  onboard_config=tmp_path / "onboard.toml")
    fb = summarize(read_log(log_path))["follower_fallbacks"]
    # the first failures are served from the shifted plan (none yet: straight to FDBS), then
    # FDBS keeps the boat on the path: the controller failsafe never trips
    assert fb["time_in_level_s"]["fallback-follower"] > 12.0
    assert fb["time_in_level_s"]["nominal"] < 0.2
    assert [m["to"] for m in res.summary["modes"]] == ["AUTO"]
    assert res.summary["t_con_s"] is not None and res.summary["t_con_s"] <= 10.0

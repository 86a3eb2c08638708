"""SIL acceptance: every scenario of config/scenarios.toml on the onboard loop + sim boat.

Bounds (docs/onboard.md, "SIL acceptance"): convergence within the stated time and bound
(seed Figure 3.6: the model boat converges to the path; the seed prints no numbers, so the
bounds are ours: |e| < 0.1 m within 10 s of AUTO from a 1 m offset); no rudder setpoint step
larger than 60 deg/s x 1 ms and no rudder motor voltage step above 0.5 V per tick within 50 ms
of a mode switch (bumpless; 12 V would be a bump); failsafes entered within their config
thresholds and left only as specified; commands always finite and within limits; the log holds
every tick.
"""

import math

import numpy as np
import pytest

from firmware_py.config import load_onboard_params
from firmware_py.telemetry.logfile import read_log
from tools.telemetry.scenarios import load_scenario, scenario_names
from tools.telemetry.sil import run_sil

P = load_onboard_params()
FS = P.failsafe
SCENARIOS = ("line", "waypoints", "manual-auto", "dropout", "link-loss", "encoder-fault")
_cache: dict = {}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sil")

    def get(name):
        if name not in _cache:
            res = run_sil(load_scenario(name), log_path=folder / f"{name}.wplog")
            _cache[name] = (res, read_log(folder / f"{name}.wplog"))
        return _cache[name]
    return get


def _modes(summary):
    return [(m["from"], m["to"], m["t_s"]) for m in summary["modes"]]


def _fs(summary, kind, cleared=False):
    """Times of the failsafe ``kind`` tripping (or clearing)."""
    return [f["t_s"] for f in summary["failsafes"]
            if f["kind"] == kind and (f["action"] == "cleared") == cleared]


def test_all_scenarios_are_defined():
    assert set(SCENARIOS) <= set(scenario_names())


@pytest.mark.parametrize("name", SCENARIOS)
def test_log_commands_and_bumpless_switches(runs, name):
    res, log = runs(name)
    s, summary = log.samples, res.summary
    ticks = round(load_scenario(name).duration_s / P.loop.tick_s)
    assert summary["ticks"] == ticks and len(s) == ticks  # the log holds every tick
    np.testing.assert_array_equal(log.sample_ticks, np.arange(ticks))
    assert log.corrupt_records == 0 and summary["log_overflow"] == 0
    assert summary["overruns"] == 0 and summary["missed_ticks"] == 0
    volts = np.column_stack([s["v_rudder_port"], s["v_rudder_stbd"], s["v_prop_port"],
                             s["v_prop_stbd"]])
    assert np.all(np.isfinite(volts))
    assert np.all(np.abs(volts[:, :2]) <= P.output.rudder_v_max)
    assert np.all((volts[:, 2:] >= P.output.prop_v_min) & (volts[:, 2:] <= P.output.prop_v_max))
    sp = s["rudder_sp_rad"]
    assert np.all(np.abs(sp) <= P.setpoint.rudder_limit_rad + 1e-12)
    step = P.setpoint.rudder_slew_radps * P.loop.tick_s  # 0.06 deg per tick
    assert np.abs(np.diff(sp)).max() <= step + 1e-12
    assert summary["rudder_max_deg"] <= 30.0 + 1e-9  # true rudders within the stops
    switches = np.flatnonzero(np.diff(s["mode"].astype(int)) != 0) + 1
    assert len(switches) == len(summary["modes"])
    dis = (s["failsafes"] & (32 | 64)) != 0  # a de-energised rudder may drop to 0 V at once
    for k in switches:
        w = slice(max(k - 50, 1), k + 50)
        for col in (0, 1):
            dv = np.abs(np.diff(volts[w, col]))[~dis[w][1:]]
            assert dv.size == 0 or dv.max() <= 0.5, (name, s["t_s"][k], col)


def test_line_converges_like_figure_3_6(runs):
    summary = runs("line")[0].summary
    assert _modes(summary) == [("MANUAL", "AUTO", 2.0)]
    # 1 m offset, 1.0 m/s, FDBS (0.35, 0.5, 10, 1e4): measured t_con 5.5 s, rms 0.026 m
    assert summary["t_con_s"] is not None and summary["t_con_s"] <= 10.0
    assert summary["xte_rms_m"] <= 0.05 and abs(summary["xte_final_m"]) <= 0.02
    assert summary["failsafes"] == [] or all(f["action"] == "cleared"
                                             for f in summary["failsafes"])


def test_waypoints_follow_the_legs_and_hold_at_the_end(runs):
    res = runs("waypoints")[0]
    summary = res.summary
    modes = _modes(summary)
    assert modes[0] == ("MANUAL", "AUTO", 2.0)
    assert modes[1][:2] == ("AUTO", "HOLD") and 85.0 <= modes[1][2] <= 92.0  # 88 m of path
    assert summary["modes"][1]["reason"] == "path finished"
    # a leg switch steps e by ~0.2-0.35 m (2 m circle, 4-10 deg turns); between switches the
    # boat settles: rms over the run after the approach <= 0.1 m (measured 0.057)
    assert summary["t_con_s"] is not None and summary["t_con_s"] <= 15.0
    assert summary["xte_rms_m"] <= 0.1
    t = res.truth.t_s
    auto = (t > 2.0 + summary["t_con_s"]) & (t < modes[1][2])
    assert np.abs(res.e_true[auto]).max() <= 0.5


def test_manual_auto_switches_exactly_when_the_operator_says(runs):
    res, log = runs("manual-auto")
    summary = res.summary
    assert _modes(summary) == [("MANUAL", "AUTO", 10.0), ("AUTO", "MANUAL", 40.0)]
    assert summary["t_con_s"] is not None and summary["t_con_s"] <= 15.0
    s = log.samples
    k = np.searchsorted(s["t_s"], 41.0)  # MANUAL: stick 0.2 -> 6 deg, reached within 1 s
    assert math.degrees(s["rudder_sp_rad"][k]) == pytest.approx(6.0, abs=1e-9)
    assert math.degrees(s["rudder_port_rad"][k]) == pytest.approx(6.0, abs=0.2)
    assert s["prop_sp_rpm"][k] == pytest.approx(0.6 * P.manual.prop_max_rpm)


def test_dropout_short_resumes_long_needs_the_operator(runs):
    res, log = runs("dropout")
    summary = res.summary
    modes = _modes(summary)
    assert [m[:2] for m in modes] == [("MANUAL", "AUTO"), ("AUTO", "HOLD"), ("HOLD", "AUTO"),
                                      ("AUTO", "HOLD"), ("HOLD", "AUTO")]
    # HOLD once the last fix (captured <= the outage start) is fix_stale_s old (+5 ms jitter)
    assert 20.0 < modes[1][2] <= 20.0 + FS.fix_stale_s + 0.006
    # fixes back at 22.0 (+40 ms latency): AUTO resumes fix_recover_s later
    assert 22.0 + FS.fix_recover_s <= modes[2][2] <= 22.0 + FS.fix_recover_s + 0.1
    assert 40.0 < modes[3][2] <= 40.0 + FS.fix_stale_s + 0.006
    lost = _fs(summary, "fix_lost")
    assert len(lost) == 1 and 40.0 + FS.fix_lost_s - 0.1 <= lost[0] <= 40.0 + FS.fix_lost_s
    assert modes[4] == ("HOLD", "AUTO", 54.0)  # only the operator's re-arm (53 s HOLD, 54 s)
    s = log.samples
    hold = (s["t_s"] > 42.0) & (s["t_s"] < 54.0)  # props slewed to 0 at 1000 rpm/s
    assert np.all(s["prop_sp_rpm"][hold] == 0.0) and np.all(s["mode"][hold] == 2)
    assert abs(summary["xte_final_m"]) <= 0.05


def test_link_loss_carriage_and_operator(runs):
    summary = runs("link-loss")[0].summary
    modes = _modes(summary)
    assert [m[:2] for m in modes] == [
        ("MANUAL", "AUTO"), ("AUTO", "HOLD"), ("HOLD", "AUTO"), ("AUTO", "HOLD"),
        ("HOLD", "AUTO"), ("AUTO", "HOLD"), ("HOLD", "MANUAL"), ("MANUAL", "AUTO")]
    assert 20.0 <= modes[1][2] <= 20.0 + FS.rf_stale_s  # the modem reports the link down
    # back at 21.5; first message <= 0.1 s later (+50 ms latency), then rf_recover_s
    assert 21.5 + FS.rf_recover_s <= modes[2][2] <= 21.5 + FS.rf_recover_s + 0.2
    assert 35.0 <= modes[3][2] <= 35.0 + FS.rf_stale_s
    lost = _fs(summary, "rf_lost")
    assert len(lost) == 1 and 35.0 + FS.rf_lost_s - 0.2 <= lost[0] <= 35.0 + FS.rf_lost_s
    assert modes[4] == ("HOLD", "AUTO", 53.0)
    assert 62.0 <= modes[5][2] <= 62.0 + FS.operator_stale_s
    assert summary["modes"][5]["reason"] == "failsafe: operator_lost"
    assert modes[6] == ("HOLD", "MANUAL", 68.0) and modes[7] == ("MANUAL", "AUTO", 69.0)


def test_encoder_fault_de_energises_the_rudder_and_blocks_auto(runs):
    res, log = runs("encoder-fault")
    summary = res.summary
    t_port = _fs(summary, "encoder_port")
    t_stbd = _fs(summary, "encoder_stbd")
    assert len(t_port) == 1 and 2.1 < t_port[0] <= 2.1 + 1.0
    assert "frozen" in next(f["detail"] for f in summary["failsafes"]
                            if f["kind"] == "encoder_port")
    assert _modes(summary) == [("MANUAL", "AUTO", 2.0), ("AUTO", "HOLD", t_port[0]),
                               ("HOLD", "MANUAL", 8.0)]
    assert any(r["t_s"] == 15.0 and "encoder_port" in r["reason"] for r in summary["refusals"])
    # out of range at 20.0: fault at the encoder_bad_ticks-th reading; MANUAL is kept
    assert len(t_stbd) == 1 and 20.0 < t_stbd[0] <= 20.0 + FS.encoder_bad_ticks * 0.001 + 1e-9
    s = log.samples
    assert np.all(s["v_rudder_port"][s["t_s"] >= t_port[0]] == 0.0)
    assert np.all(s["v_rudder_stbd"][s["t_s"] >= t_stbd[0]] == 0.0)
    assert summary["final_mode"] == "MANUAL"


def test_realtime_sil_runs_on_the_wall_clock(tmp_path):
    res = run_sil(load_scenario("line"), duration_s=3.0, log_path=tmp_path / "rt.wplog",
                  realtime=True, rt_setup=False)
    summary = res.summary
    # 3 s of wall clock on a shared 2-core machine: every tick run or counted as missed
    # (the last skip may step a few ticks past the end)
    assert 3000 <= summary["ticks"] + summary["missed_ticks"] <= 3050
    assert 0.9 <= summary["speed_x_realtime"] <= 1.05
    assert [m[:2] for m in _modes(summary)] == [("MANUAL", "AUTO")]
    assert 2.0 <= _modes(summary)[0][2] <= 2.2  # the first tick after the switch (VM stalls)
    log = read_log(tmp_path / "rt.wplog")
    assert len(log.samples) == summary["ticks"] and log.corrupt_records == 0


def test_cli_sil_json_has_the_issue_keys(tmp_path, capsys):
    import json

    from tools.cli.main import main as cli

    log = tmp_path / "ef.wplog"
    assert cli(["sil", "--scenario", "encoder-fault", "--duration", "3", "--json",
                "--log", str(log)]) == 0
    out = json.loads(capsys.readouterr().out)
    keys = {"scenario", "duration_s", "xte_rms_m", "xte_final_m", "t_con_s", "rudder_max_deg",
            "modes", "failsafes", "ticks", "overruns", "log"}
    assert keys <= set(out)
    assert out["scenario"] == "encoder-fault" and out["ticks"] == 3000
    from firmware_py.telemetry.record import SLOT_SIZE

    assert out["log"] == str(log) and log.stat().st_size > 3000 * SLOT_SIZE
    assert set(out["modes"][0]) == {"t_s", "from", "to", "reason"}
    assert {"t_s", "kind", "action"} <= set(out["failsafes"][-1])


def test_cli_sil_bad_input_is_one_clear_error(tmp_path, capsys):
    from tools.cli.main import main as cli

    assert cli(["sil", "--scenario", "tsunami"]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario" in err and "waypoints" in err
    bad = tmp_path / "s.toml"
    bad.write_text('[x]\nduration_s = 5.0\n[x.mission]\npath = "spiral"\n'
                   '[x.world.start]\nx_m = 0.0\ny_m = 0.0\npsi_deg = 0.0\nu_mps = 1.0\n'
                   'prop_rpm = 0.0\n')
    assert cli(["sil", "--scenario", "x", "--scenarios", str(bad)]) == 2
    assert "x.mission.path" in capsys.readouterr().err
    assert cli(["sil", "--scenario", "line", "--duration", "-1"]) == 2

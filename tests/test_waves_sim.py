"""The S175 in waves: free roll (Figure 5.4), a turn through the waves, calm water, CLI."""

import json
import math

import numpy as np
import pytest

from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state
from sim_bridge.waves import DriftParams, SeaStateParams, WaveField, WaveLoadParams, WaveParams
from sim_bridge.waves.free_roll import free_roll, shaft_rpm_for_speed
from sim_bridge.waves.naive import naive_first_order
from sim_bridge.waves.rao import interp_omega
from tools.cli.main import main


def test_shaft_speed_for_10_mps():
    assert shaft_rpm_for_speed(S175Params(), 10.0) == pytest.approx(95.50, abs=0.01)  # notes
    # against the sea state 5 beam-sea added resistance (206 kN) the shaft must turn faster
    assert shaft_rpm_for_speed(S175Params(), 10.0, -206.3e3) > 100.0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_free_roll_beam_sea_sea_state_5(seed):
    # Figure 5.4: rudder 0, 10 m/s, beam sea, sea state 5: "maximum roll angle about 5 deg".
    # Long-crested, 200 components, first-order loads, 60 s ramp-in; measured 4.7-4.8 deg.
    res = free_roll(WaveParams(sea=SeaStateParams(seed=seed)))
    assert 3.0 <= math.degrees(res.roll_max_rad) <= 7.0  # issue 3: between 3 and 7 deg
    assert math.degrees(res.roll_std_rad) == pytest.approx(1.1, abs=0.3)
    assert math.degrees(res.heading_change_rad) < 15.0  # stays a beam sea without steering
    assert np.mean(res.u_mps) == pytest.approx(10.0, abs=0.15)  # speed maintained
    assert res.t_s[-1] == pytest.approx(1000.0)


def test_free_roll_with_drift_turns_out_of_the_beam_sea():
    res = free_roll(duration_s=600.0, include_drift=True)
    assert math.degrees(res.heading_change_rad) > 45.0  # the drift yaw moment, unopposed
    assert res.n_rpm > 100.0  # shaft trimmed against the added resistance


class _Recorder:
    """Wraps a field: records (t, x, first-order loads) at every evaluation the RK4 makes."""

    def __init__(self, field):
        self.field, self.t, self.x, self.f = field, [], [], []

    def __call__(self, t, x):
        self.t.append(t)
        self.x.append(tuple(x))
        self.f.append(self.field.first_order(t, x))
        return self.field(t, x)


def _rate_bound(field, traj):
    """max |d f_j / dt| along traj: sum_i |c_ij| |phase rate| + |dc/dbeta| |r| + |dc/du| |u'|."""
    c = field.components
    h = interp_omega(field.raos, c.omega_radps) * c.amplitude_m[:, None, None, None]
    d_beta, d_u = field.raos.beta_step_rad, np.diff(field.raos.speed_mps)
    c_max = np.abs(h).max(axis=(1, 2))
    dc_beta = (np.abs(np.diff(h, axis=1)) / d_beta).max(axis=(1, 2))
    dc_u = (np.abs(np.diff(h, axis=2)) / d_u[None, None, :, None]).max(axis=(1, 2))
    speed = np.hypot(traj.x[:, 0], traj.x[:, 1]).max()
    r_max = np.abs(traj.x[:, 2]).max()
    udot_max = np.abs(np.diff(traj.x[:, 0]) / np.diff(traj.t)).max()
    phase_rate = (c.omega_radps + c.k_radpm * speed)[:, None]
    return (c_max * phase_rate + dc_beta * r_max + dc_u * udot_max).sum(axis=0)


def test_loads_stay_continuous_through_a_heading_change():
    params = WaveParams(sea=SeaStateParams(spreading="cos-n"),
                        loads=WaveLoadParams(ramp_s=0.0))
    rec = _Recorder(WaveField(params))
    sim = S175Simulator(S175Params(), initial_state(10.0, 95.5), 0.1, loads=rec)
    traj = sim.run(300.0, lambda t, x: (0.0 if t < 60.0 else math.radians(20.0), 95.5))
    turned = math.degrees(traj.x[-1, 5] - traj.x[0, 5])
    assert abs(turned) > 90.0  # from beam sea through head/following seas
    t, f = np.array(rec.t), np.array(rec.f)
    order = np.argsort(t, kind="stable")
    t, f = t[order], f[order]
    dt = np.diff(t)
    keep = dt > 1e-9  # the RK4 evaluates t + h/2 twice (same t, different x)
    rate = np.abs(np.diff(f, axis=0))[keep] / dt[keep, None]
    bound = _rate_bound(rec.field, traj)
    assert np.all(rate.max(axis=0) <= bound), (rate.max(axis=0), bound)
    # and the loads along the turn are (2.32) exactly: the independent loop agrees
    for k in range(0, len(rec.t), 997):
        ref = naive_first_order(rec.field.components, rec.field.raos, rec.t[k], rec.x[k])
        np.testing.assert_allclose(rec.f[k], ref, rtol=1e-9, atol=1e-3)


def test_calm_water_is_the_same_code_without_a_field():
    quiet = WaveParams(loads=WaveLoadParams(first_order=False), drift=DriftParams(enabled=False))
    runs = []
    for loads in (None, WaveField(quiet)):
        sim = S175Simulator(S175Params(), initial_state(7.0, 66.8523), 0.1, loads=loads)
        runs.append(sim.run(60.0, lambda t, x: (math.radians(10.0), 66.8523)).x)
    np.testing.assert_array_equal(runs[0], runs[1])


def _cli_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_cli_waves_loads_json_and_plot(capsys, tmp_path):
    png = tmp_path / "loads.png"
    out = _cli_json(capsys, ["waves", "loads", "--heading-deg", "90", "--speed", "10",
                             "--duration", "600", "--json", "--plot", str(png)])
    assert set(out) == {"surge", "sway", "roll", "yaw", "speed_mps", "rao_speed_mps"}
    assert out["speed_mps"] == out["rao_speed_mps"] == 10.0
    for stats in (out[k] for k in ("surge", "sway", "roll", "yaw")):
        assert set(stats) == {"std", "max", "mean", "encounter_freq_radps"}
    assert out["sway"]["std"] == pytest.approx(1.43e7, rel=0.1)  # long-crested beam sea
    # mean = drift 8.35e5 N + what the first order leaves over 600 s, ~ std / (omega_e T)
    assert out["sway"]["mean"] == pytest.approx(8.35e5, rel=0.06)
    assert out["surge"]["mean"] == pytest.approx(-2.063e5, rel=1e-3)  # added resistance
    assert out["roll"]["encounter_freq_radps"] == pytest.approx(0.75, abs=0.08)
    assert png.stat().st_size > 10_000


def test_cli_waves_loads_reports_the_clamped_rao_speed(capsys):
    # --speed 15 used to be silently clamped to the RAO grid's 20 kn = 10.289 m/s
    assert main(["waves", "loads", "--speed", "15", "--duration", "20", "--components", "20",
                 "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["speed_mps"] == 15.0
    assert out["rao_speed_mps"] == pytest.approx(10.28889, abs=1e-5)
    assert "warning: --speed 15 m/s is outside the RAO speed grid" in cap.err
    assert "10.289 m/s" in cap.err
    assert main(["waves", "loads", "--speed", "8", "--duration", "20", "--components", "20",
                 "--json"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["rao_speed_mps"] == 8.0 and "warning" not in cap.err


def test_cli_waves_roll_json(capsys):
    out = _cli_json(capsys, ["waves", "roll", "--heading-deg", "90", "--speed", "10",
                             "--duration", "300", "--spreading", "long-crested",
                             "--components", "150", "--seed", "4", "--hs", "3.25",
                             "--tp", "9.53", "--gamma", "3.3", "--json"])
    assert 1.0 < out["roll_max_deg"] < 7.0 and 0.3 < out["roll_std_deg"] < 2.0
    assert out["roll_max_deg"] > 2.0 * out["roll_std_deg"]
    assert out["n_rpm"] == pytest.approx(95.50, abs=0.01)


@pytest.mark.parametrize(("argv", "needle"), [
    (["--hs", "-1"], "'hs_m' = -1.0: out of range"),
    (["--tp", "3"], "tp_s = 3 s"),
    (["--components", "0"], "'components' = 0: out of range"),
    (["--spreading", "cos-4"], "'spreading' = 'cos-4': expected one of"),
    (["--speed", "-2"], "--speed must be positive"),
])
def test_cli_bad_input_is_one_clear_line(capsys, argv, needle):
    assert main(["waves", "loads", "--duration", "20", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("wavepilot waves: error:") and needle in err and "\n" not in err


def test_cli_config_file_errors_name_the_file(capsys, tmp_path):
    bad = tmp_path / "w.toml"
    bad.write_text("[waves.sea]\nhs_m = 3.0\n")  # the other tables and keys are missing
    assert main(["waves", "roll", "--config", str(bad), "--duration", "10"]) == 2
    assert "w.toml" in capsys.readouterr().err

"""Sec. 3.6 in the wave field: offsets, rudder oscillation, gain scheduling, (3.53)-(3.55)."""

import json
import math
import re
import subprocess
import sys

import pytest

from firmware_py.control.laws import FdbsGainParams
from tools.cli.main import main as cli_main
from tools.experiments.exp_fdbs_waves import (
    SEED_OFFSET,
    WAVE_BETA_RAD,
    fdbs_waves,
    steady_state_offset,
)

SET1 = FdbsGainParams(0.0033, 0.1, 0.1, 1e11)


@pytest.fixture(scope="module")
def waves():
    return fdbs_waves()


def test_gain_set_1_leaves_an_offset_and_rudder_oscillation(waves):
    calm = waves.run("gain set 1, calm water").metrics
    wave = waves.run("gain set 1, waves").metrics
    assert abs(calm["e_mean_steady_m"]) < 0.01
    # Fig. 3.8: pushed off the path to port (seed -16.67 m; here -12.3 m, 1000-2000 s mean)
    assert -20.0 < wave["e_mean_steady_m"] < -8.0
    assert wave["psi_tilde_mean_steady_deg"] > 1.0 and wave["v_mean_steady_mps"] < -0.2
    # Fig. 3.9: the rudder oscillates with the yaw rate (2.8 deg std, 1.9 deg/s here)
    assert wave["rudder_std_steady_deg"] > 1.0 and wave["rudder_rate_rms_steady_degps"] > 1.0
    assert calm["rudder_rate_rms_steady_degps"] < 1e-3


def test_gain_scheduling_reduces_offset_and_oscillation_without_slowing(waves):
    set1 = waves.run("gain set 1, waves").metrics
    set2 = waves.run("gain set 2, waves").metrics
    sched = waves.run("gain scheduled, waves").metrics
    assert set2["t_con_s"] > 1.4 * set1["t_con_s"]  # Fig. 3.10: gain set 2 is sluggish
    assert sched["t_con_s"] <= 1.05 * set1["t_con_s"]  # ... scheduling is not
    assert abs(sched["e_mean_steady_m"]) < abs(set1["e_mean_steady_m"]) - 1.0
    assert sched["rudder_std_steady_deg"] < 0.3 * set1["rudder_std_steady_deg"]
    assert sched["rudder_rate_rms_steady_degps"] < 0.1 * set1["rudder_rate_rms_steady_degps"]
    # the seed's pure switch chatters at the 20 m boundary (|e| < 20 m for good only after
    # 192.7 s vs 119.2 s for gain set 1); a 5 m band removes it: 119.2 s, no later than set 1
    hyst = waves.run("gain scheduled 5 m hysteresis, waves").metrics
    assert hyst["t_within_20m_s"] < 0.7 * sched["t_within_20m_s"]
    assert hyst["t_within_20m_s"] <= 1.1 * set1["t_within_20m_s"]
    assert sched["t_within_20m_s"] > 1.4 * set1["t_within_20m_s"]
    assert abs(hyst["e_mean_steady_m"]) < abs(set1["e_mean_steady_m"]) - 1.0
    note = waves.notes["deviations"]
    assert "after 192.7 s vs 119.2 s for gain set 1" in note and "hysteresis') 119.2 s" in note


def test_analysis_matches_the_simulation_within_20_percent(waves):
    sim = waves.run("gain set 1, waves").metrics
    ana = waves.notes["steady_state_analysis_gain_set_1"]
    assert ana["e0_m"] == pytest.approx(sim["e_mean_steady_m"], rel=0.20)
    assert ana["psi_tilde0_deg"] == pytest.approx(sim["psi_tilde_mean_steady_deg"], rel=0.20)
    assert ana["v0_mps"] == pytest.approx(sim["v_mean_steady_mps"], rel=0.20)


def test_seed_method_reproduces_the_seed_offset():
    # (3.53)-(3.55) with the 7 m/s coefficients, as the seed did: -18.2 m, 4.0 deg, -0.70 m/s
    seed_like = steady_state_offset(SET1, WAVE_BETA_RAD, model="seed-2dof").as_dict()
    for key in ("e0_m", "psi_tilde0_deg", "v0_mps"):
        assert seed_like[key] == pytest.approx(SEED_OFFSET[key], rel=0.15)


def test_beam_sea_from_port_mirrors_the_offset():
    a = steady_state_offset(SET1, math.radians(90.0))
    b = steady_state_offset(SET1, math.radians(270.0))
    assert (a.e0_m, a.psi_tilde0_rad, a.v0_mps) == pytest.approx(
        (-b.e0_m, -b.psi_tilde0_rad, -b.v0_mps), rel=1e-9)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "tools.cli.main", "analyze", "steady-state",
                           *args], capture_output=True, text=True)


def test_cli_steady_state_json_with_simulation():
    out = _cli("--gains", "0.0033,0.1,0.1,1e11", "--heading-deg", "90", "--json")
    assert out.returncode == 0, out.stderr
    p = json.loads(out.stdout)
    assert set(p["simulated"]) >= {"e0_m", "psi_tilde0_deg", "v0_mps"}
    assert p["e0_m"] > 0  # beta = 90 deg pushes to starboard (the seed's case mirrored)
    assert all(v < 0.20 for v in p["relative_error_vs_simulated"].values())
    assert p["seed"]["e0_m"] == -16.67


def test_cli_text_names_the_seeds_heading(capsys):
    # text output at beta = 90 deg prints the seed's row (-16.67 m, 4.6 deg, -0.64 m/s) beside
    # mirrored results (+12.07 m): it must say the seed's case is beta = 270 deg here
    assert cli_main(["analyze", "steady-state", "--gains", "0.0033,0.1,0.1,1e11",
                     "--heading-deg", "90", "--duration", "0"]) == 0
    out = capsys.readouterr().out
    assert "-16.67" in out and "12.07" in out
    assert "the seed's beam sea drifts to port: beta = 270 deg here" in out
    assert "beta = 90 deg: compare magnitudes, not signs" in out


@pytest.mark.parametrize("args, match", [
    (("--gains", "1,2,3"), "four positive numbers"),
    (("--gains", "0.35,0.1,0.1,1e4"), r"c2 > c1 u"),
    (("--gains", "0.0033,0.1,0.1,1e11", "--speed", "30"), "outside"),
])
def test_cli_bad_input_is_one_clear_line(args, match):
    out = _cli(*args, "--duration", "0")
    assert out.returncode == 2
    assert len(out.stderr.strip().splitlines()) == 1
    assert re.search(match, out.stderr), out.stderr

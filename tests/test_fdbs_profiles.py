"""Follower profiles (config/fdbs_*.toml), gain scheduling (Sec. 3.6), model-boat design data."""

import math

import pytest

from firmware_py.control.base import FollowerInput
from firmware_py.control.fdbs import GainScheduledFdbs, GainScheduleParams
from firmware_py.control.laws import fdbs_gains
from firmware_py.control.profiles import load_profile
from hal.params import ConfigError
from sim_bridge.model_boat.params import ModelBoatParams
from sim_bridge.model_boat.simulator import design_model
from tools.experiments.exp_fdbs_common import CONFIG


def test_shipped_profiles_hold_the_seed_values():
    s175 = load_profile(CONFIG / "fdbs_s175.toml")
    assert (s175.design.u_mps, s175.design.a22_1ps, s175.design.b2_1ps2) == \
        (7.0, -0.10676, 0.0028385)  # Sec. 3.4
    assert math.degrees(s175.rudder.delta_max_rad) == pytest.approx(20.0)
    assert math.degrees(s175.rudder.delta_rate_max_radps) == pytest.approx(5.0)
    g3 = s175.gain_set("gain3")  # Table 3.1
    assert (g3.c1_1pm, g3.c2_1ps, g3.c3_1ps, g3.p2_m2s2) == (0.006, 0.2, 0.008, 1e11)
    waves = load_profile(CONFIG / "fdbs_waves.toml")
    assert math.degrees(waves.rudder.delta_max_rad) == pytest.approx(35.0)  # Sec. 3.6
    sched = waves.scheduled()
    assert sched.switch_e_m == 20.0 and sched.far.c1_1pm == 0.0033 and sched.near.c3_1ps \
        == 0.05676


def test_model_boat_profile_matches_the_design_model():
    prof = load_profile(CONFIG / "fdbs_model_boat.toml")
    dm = design_model(ModelBoatParams(), prof.design.u_mps)
    assert prof.design.a22_1ps == pytest.approx(dm.a22, rel=1e-4)
    assert prof.design.b2_1ps2 == pytest.approx(dm.b2, rel=1e-4)
    g = prof.gain_set("boat")  # Sec. 3.4: 0.35, 0.5, 10, 1e4
    assert (g.c1_1pm, g.c2_1ps, g.c3_1ps, g.p2_m2s2) == (0.35, 0.5, 10.0, 1e4)


def _write(tmp_path, text, name="p.toml"):
    src = (CONFIG / "fdbs_model_boat.toml").read_text()
    path = tmp_path / name
    path.write_text(text(src))
    return path


@pytest.mark.parametrize("edit, match", [
    (lambda s: s + "\n[extra]\nx = 1\n", r"p\.toml: key 'extra'.*unknown table"),
    (lambda s: s.replace("c3_1ps = 10.0", "c3_1ps = 10.0\nc9 = 1"), r"gains\.boat\.c9.*unknown"),
    (lambda s: s.replace("u_mps = 1.0", "u_mps = 1.5"), r"gains\.boat.*c2 > c1 u"),
    (lambda s: s.replace("delta_max_deg = 30.0", "delta_max_deg = 60.0"),
     r"rudder\.delta_max_deg.*out of range"),
    (lambda s: s.replace("[rudder]", "[rudderx]"), r"unknown table"),
    (lambda s: s.replace("period_s = 0.02", "period_s = \"fast\""), r"follower\.period_s"),
])
def test_bad_profiles_name_file_key_and_value(tmp_path, edit, match):
    with pytest.raises(ConfigError, match=match):
        load_profile(_write(tmp_path, edit))


def test_missing_gain_set_is_named():
    prof = load_profile(CONFIG / "fdbs_s175.toml")
    with pytest.raises(ConfigError, match=r"gains\.gain9.*have: compare, gain1"):
        prof.fdbs("gain9")


def _inp(e, t=0.0):
    return FollowerInput(t, e, 0.0, 10.0, 0.0)


def test_gain_schedule_switches_at_20_m():
    p = GainScheduleParams()
    f = GainScheduledFdbs(p)
    far = fdbs_gains(p.far, p.model.a22_1ps, p.model.b2_1ps2)
    near = fdbs_gains(p.near, p.model.a22_1ps, p.model.b2_1ps2)
    f.step(_inp(25.0))
    assert f.status().gain_set == "gain set 1"
    assert f.status().delta_law_rad == pytest.approx(-far[0] * 25.0)
    f.step(_inp(19.0, 0.1))
    assert f.status().gain_set == "gain set 2"
    assert f.status().delta_law_rad == pytest.approx(-near[0] * 19.0)
    f.step(_inp(-20.5, 0.2))
    assert f.status().gain_set == "gain set 1"  # |e| counts, either side


def test_gain_schedule_hysteresis_band():
    import dataclasses
    f = GainScheduledFdbs(dataclasses.replace(GainScheduleParams(), hysteresis_m=2.0))
    sets = []
    for k, e in enumerate((30.0, 19.0, 17.5, 21.0, 22.5)):
        f.step(_inp(e, 0.1 * k))
        sets.append(f.status().gain_set[-1])
    # stays on set 1 inside 18..22 m, goes to 2 below 18 m, back to 1 only above 22 m
    assert sets == ["1", "1", "2", "2", "1"]

"""Strict config loading: errors name the file, the key and the value."""

import math
from dataclasses import dataclass

import pytest

from hal.params import (
    ConfigError,
    check_ranges,
    from_mapping,
    load_toml,
    param,
    replace_checked,
    to_mapping,
)
from sim_bridge.model_boat.params import HullParams, RudderParams
from sim_bridge.s175.params import DEFAULT_CONFIG, S175Params, load_s175_params


@dataclass(frozen=True, slots=True)
class Inner:
    gain: float = param(1.0, "-", (0.0, 10.0), "a gain")


@dataclass(frozen=True, slots=True)
class Outer:
    angle_rad: float = param(0.1, "rad", (0.0, 1.0), "an angle", edge="deg")
    count: int = param(3, "-", (1, 5), "a count")
    name: str = param("x", "-", None, "a name")
    inner: Inner = Inner()


def _write(tmp_path, text):
    path = tmp_path / "c.toml"
    path.write_text(text)
    return path


def test_shipped_s175_config_loads():
    p = load_s175_params(DEFAULT_CONFIG)
    assert p.delta_max_rad == pytest.approx(math.radians(35.0))
    assert p == S175Params()


def test_degrees_at_the_edge_round_trip():
    o = from_mapping(Outer, {"angle_deg": 10.0, "count": 2, "name": "a", "inner": {"gain": 2}})
    assert o.angle_rad == pytest.approx(math.radians(10.0))
    assert to_mapping(o)["angle_deg"] == pytest.approx(10.0)


@pytest.mark.parametrize(("text", "key", "problem"), [
    ('angle_deg = 10.0\ncount = 2\nname = "a"\nbogus = 1\n[inner]\ngain = 1.0\n', "bogus",
     "unknown"),
    ('angle_deg = 10.0\nname = "a"\n[inner]\ngain = 1.0\n', "count", "missing"),
    ('angle_deg = 10.0\ncount = "2"\nname = "a"\n[inner]\ngain = 1.0\n', "count", "integer"),
    ('angle_deg = 90.0\ncount = 2\nname = "a"\n[inner]\ngain = 1.0\n', "angle_deg", "range"),
    ('angle_deg = 10.0\ncount = 2\nname = "a"\n[inner]\ngain = 11.0\n', "inner.gain", "range"),
    ('angle_deg = 10.0\ncount = true\nname = "a"\n[inner]\ngain = 1.0\n', "count", "integer"),
    ('angle_deg = nan\ncount = 2\nname = "a"\n[inner]\ngain = 1.0\n', "angle_deg", "finite"),
])
def test_errors_name_file_key_value(tmp_path, text, key, problem):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_toml(Outer, path)
    msg = str(err.value)
    assert str(path) in msg and f"'{key}'" in msg and problem in msg


def test_syntax_error_and_missing_file_name_the_file(tmp_path):
    path = _write(tmp_path, "this is = = not toml")
    with pytest.raises(ConfigError, match=r"c\.toml"):
        load_toml(Outer, path)
    with pytest.raises(ConfigError, match="not found"):
        load_toml(Outer, tmp_path / "nope.toml")


def test_s175_config_rejects_out_of_range_delta_max(tmp_path):
    text = DEFAULT_CONFIG.read_text().replace("delta_max_deg = 35.0", "delta_max_deg = 60.0")
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError, match=r"delta_max_deg' = 60"):
        load_s175_params(path)


def test_replace_checked_validates():
    p = replace_checked(S175Params(), delta_max_deg=20.0)
    assert p.delta_max_rad == pytest.approx(math.radians(20.0))
    with pytest.raises(ConfigError, match="unknown"):
        replace_checked(S175Params(), delta_max=20.0)


@dataclass(frozen=True, slots=True)
class Checked:
    angle_rad: float = param(0.1, "rad", (0.0, 1.0), "an angle", edge="deg")
    gain: float = param(1.0, "-", (0.5, 10.0), "a gain")
    pair: tuple[float, ...] = param((1.0, 2.0), "m", (0.0, 5.0), "two lengths")
    flag: bool = param(True, "-", None, "a switch")
    mode: str = param("a", "-", None, "a mode")

    def __post_init__(self) -> None:
        check_ranges(self)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"gain": 0.0}, r"Checked: field 'gain' = 0 -: out of range \[0\.5, 10\] -"),
    ({"gain": math.nan}, r"field 'gain' = nan"),
    ({"angle_rad": 2.0}, r"field 'angle_rad' = 114\.592 deg \(config key 'angle_deg'\): "
                         r"out of range \[0, 57\.2958\] deg"),
    ({"pair": (1.0, 6.0)}, r"field 'pair' = 6 m: out of range \[0, 5\] m"),
])
def test_check_ranges_on_direct_construction(kwargs, message):
    assert Checked().gain == 1.0 and Checked(gain=10.0).gain == 10.0  # bounds are inclusive
    with pytest.raises(ValueError, match=message):
        Checked(**kwargs)


def test_s175_params_checked_when_built_directly():
    # t_delta_s = 0 used to reach the model as a bare ZeroDivisionError (1 / T_delta)
    with pytest.raises(ValueError, match=r"S175Params: field 't_delta_s' = 0 s: out of range "
                                         r"\[0\.01, 20\] s"):
        S175Params(t_delta_s=0.0)
    with pytest.raises(ValueError, match=r"'delta_max_rad' = 60 deg \(config key "
                                         r"'delta_max_deg'\): out of range \[0, 45\] deg"):
        S175Params(delta_max_rad=math.radians(60.0))
    with pytest.raises(ValueError, match=r"speed_max_mps = 1\.5 m/s must exceed speed_min_mps"):
        S175Params(speed_min_mps=2.0, speed_max_mps=1.5)


def test_model_boat_params_checked_when_built_directly():
    with pytest.raises(ValueError, match=r"HullParams: field 'length_m' = 0 m: out of range"):
        HullParams(length_m=0.0)
    with pytest.raises(ValueError, match=r"RudderParams: field 'delta_domain_rad' = 5 deg"):
        RudderParams(delta_domain_rad=math.radians(5.0))

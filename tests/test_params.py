"""Strict config loading: errors name the file, the key and the value."""

import math
from dataclasses import dataclass

import pytest

from hal.params import ConfigError, from_mapping, load_toml, param, replace_checked, to_mapping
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

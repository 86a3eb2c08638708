"""The MPC's config data: `wavepilot linearize --write-config` and the committed model file."""

import math
from pathlib import Path

import numpy as np
import pytest

from firmware_py.control.mpc.params import load_model_set, load_mpc_config
from hal.params import ConfigError
from tools.cli.main import main

CONFIG = Path(__file__).resolve().parents[1] / "config"


def test_write_config_reproduces_the_committed_models(tmp_path):
    out = tmp_path / "models.toml"
    assert main(["linearize", "--u", "7", "--write-config", str(out)]) == 0
    fresh, committed = load_model_set(out, "speed_7mps"), \
        load_model_set(CONFIG / "s175_linear_models.toml", "speed_7mps")
    for name in ("m1", "m2", "m3"):
        a, b = getattr(fresh, name), getattr(committed, name)
        np.testing.assert_allclose(a.a6, b.a6, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(a.b6, b.b6, rtol=1e-9, atol=1e-12)
    assert fresh.r_c_radps == pytest.approx(committed.r_c_radps, rel=1e-9)
    # Table 4.2 M2 (delta_0 = +15 deg, r > 0): b12 = -0.0002503, b22 = 0.00001247, within one
    # unit of the last printed digit
    m2 = fresh.m2
    assert m2.b6[2][1] == pytest.approx(-0.0002503, abs=1e-7)
    assert m2.b6[3][1] == pytest.approx(0.00001247, abs=1e-8)
    assert m2.r_radps == pytest.approx(0.0089, abs=5e-5)         # Sec. 4.3.2: 0.0089 rad/s
    assert math.degrees(m2.delta_rad) == pytest.approx(15.0)
    assert fresh.m3.r_radps == pytest.approx(-m2.r_radps, rel=1e-6)
    # a second speed is added beside the first, not over it
    assert main(["linearize", "--u", "10", "--write-config", str(out)]) == 0
    assert load_model_set(out, "speed_7mps").n_ref_rpm == pytest.approx(66.8523, abs=5e-5)
    assert load_model_set(out, "speed_10mps").n_ref_rpm == pytest.approx(95.50, abs=5e-3)


def test_malformed_model_file_names_the_key(tmp_path):
    bad = tmp_path / "models.toml"
    text = (CONFIG / "s175_linear_models.toml").read_text()
    bad.write_text(text.replace("[speed_7mps.m2]\nu_mps", "[speed_7mps.m2]\nu_mpz", 1))
    with pytest.raises(ConfigError, match=r"speed_7mps\.m2\.u_mps' = None: missing"):
        load_model_set(bad, "speed_7mps")


def test_every_mpc_profile_loads():
    profiles = [p for p in sorted(CONFIG.glob("mpc*.toml")) if "[mpc]" in p.read_text()]
    assert len(profiles) >= 3  # mpc, mpc_two_input, mpc_codegen
    for path in profiles:
        cfg = load_mpc_config(path)
        assert cfg.params.horizon >= 1, path

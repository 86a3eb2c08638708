"""Generated OSQP C code (matrices mode, built offline) runs the same MPC as the Python OSQP.

Builds the one-input profile once in a temporary directory (about 7 s of gcc on this machine).
"""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from firmware_py.control.mpc.follower import MpcPathFollower
from firmware_py.control.mpc.params import load_mpc_config
from firmware_py.guidance.straight import StraightLine
from hal.params import replace_checked, to_mapping
from sim_bridge.s175.params import S175Params
from tools.closed_loop import run_s175, s175_start_state

PROFILE = Path(__file__).resolve().parents[1] / "config" / "mpc_codegen.toml"

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None or shutil.which("g++") is None,
                                reason="needs gcc and g++")


@pytest.fixture(scope="module")
def config(tmp_path_factory) -> Path:
    """The codegen profile without the Python solver's time limit (the generated code has
    none): both backends then stop by the same rules whatever the machine's load."""
    path = tmp_path_factory.mktemp("profile") / "mpc_codegen.toml"
    text = PROFILE.read_text().replace("time_limit_s = 0.05", "time_limit_s = 0.0")
    models = PROFILE.with_name("s175_linear_models.toml")
    path.write_text(text.replace('"s175_linear_models.toml"', f'"{models}"'))
    return path


@pytest.fixture(scope="module")
def build_dir(tmp_path_factory, config):
    pytest.importorskip("pybind11")
    from tools.codegen.mpc_codegen import generate_mpc

    out = tmp_path_factory.mktemp("codegen")
    generate_mpc(config, out)
    return out


def _follower(config: Path, backend: str, build_dir: Path, **overrides) -> MpcPathFollower:
    base = load_mpc_config(config)
    solver = {**to_mapping(base.params.solver), "backend": backend, "codegen_dir": str(build_dir)}
    params = replace_checked(base.params, solver=solver, **overrides)
    return MpcPathFollower(load_mpc_config(config, params))


def test_manifest_names_modules_and_settings(build_dir):
    manifest = json.loads((build_dir / "manifest.json").read_text())
    assert manifest["parameters"] == "matrices"  # rho adaptation needs "matrices" mode
    entry = manifest["qps"]["m1"]
    assert (build_dir / entry["module_file"]).is_file()
    assert manifest["settings"]["adaptive_rho_interval"] == 25


def test_closed_loop_same_rudder_commands_as_python_osqp(config, build_dir):
    runs = {}
    for backend in ("osqp", "osqp-codegen"):
        f = _follower(config, backend, build_dir)
        x0 = s175_start_state(7.0, 66.8523, 200.0, 0.0)
        runs[backend] = run_s175(f, StraightLine(), x0, duration_s=200.0, params=S175Params(),
                                 n_rpm=66.8523)
        assert f.status().solved == f.status().steps == 101
    a, b = runs["osqp"].delta_c, runs["osqp-codegen"].delta_c
    # same algorithm, settings and warm starts: equal to rounding; stated tolerance 1e-4 deg
    assert math.degrees(np.max(np.abs(a - b))) < 1e-4
    assert math.degrees(np.max(np.abs(a))) > 10.0  # a real manoeuvre, not a flat line


def test_module_for_another_configuration_is_refused(config, build_dir):
    with pytest.raises(ValueError, match="generated for another configuration"):
        _follower(config, "osqp-codegen", build_dir, horizon=40)


def test_module_with_other_solver_settings_is_refused(config, build_dir):
    base = load_mpc_config(config)
    solver = {**to_mapping(base.params.solver), "backend": "osqp-codegen",
              "codegen_dir": str(build_dir), "eps_abs": 1e-4}
    cfg = load_mpc_config(config, replace_checked(base.params, solver=solver))
    with pytest.raises(ValueError, match="generated with other solver settings"):
        MpcPathFollower(cfg)


def test_missing_build_is_a_clear_error(config, tmp_path):
    with pytest.raises(FileNotFoundError, match="run `wavepilot codegen mpc"):
        _follower(config, "osqp-codegen", tmp_path)

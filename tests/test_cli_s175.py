"""The S175 commands from the CLI, with the key names the issue fixes."""

import json
import subprocess
import sys

import pytest

from tools.cli.main import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_linearize_json(capsys):
    out = _json(capsys, ["linearize", "--model", "s175", "--u", "7", "--delta-deg", "0",
                         "--trim", "--json"])
    assert set(out["equilibrium"]) == {"u_mps", "v_mps", "r_radps", "phi_rad", "n_rpm",
                                       "delta_rad"}
    assert out["states"] == ["v", "r", "p", "phi"] and out["inputs"] == ["delta", "n"]
    assert len(out["A"]) == 4 and len(out["B"][0]) == 2 and len(out["A6"]) == 6
    assert out["A"][1][1] == pytest.approx(-0.1068, abs=5e-5)  # Table 4.2 M1 a22
    assert out["equilibrium"]["n_rpm"] == pytest.approx(66.8523, abs=1e-4)


def test_maneuver_turn_json_and_plot(capsys, tmp_path):
    png = tmp_path / "turn.png"
    out = _json(capsys, ["maneuver", "turn", "--model", "s175", "--u0", "7", "--n-rpm",
                         "66.8523", "--rudder-deg", "20", "--delta-max-deg", "35",
                         "--duration", "600", "--dt", "0.1", "--json", "--plot", str(png)])
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_u_mps",
                "steady_r_radps", "steady_phi_deg", "max_phi_deg"):
        assert isinstance(out[key], float)
    assert png.stat().st_size > 10_000


def test_maneuver_zigzag_json(capsys):
    out = _json(capsys, ["maneuver", "zigzag", "--rudder-deg", "10", "--heading-deg", "10",
                         "--duration", "300", "--json"])
    assert len(out["overshoot_deg"]) >= 2 and len(out["switch_times_s"]) >= 2


@pytest.mark.parametrize("argv", [
    ["maneuver", "turn", "--delta-max-deg", "90"],
    ["maneuver", "turn", "--dt", "-1"],
    ["linearize", "--delta-deg", "40", "--delta-max-deg", "35"],
])
def test_bad_input_is_a_clear_error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "error:" in err and "Traceback" not in err


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "tools.cli.main", "linearize", "--json"],
                          capture_output=True, text=True, check=True)
    assert json.loads(proc.stdout)["B"][0][0] == pytest.approx(-0.05699, abs=5e-6)

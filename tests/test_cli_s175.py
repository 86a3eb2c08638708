"""The S175 commands from the CLI, with the key names the issue fixes."""

import json
import subprocess
import sys

import pytest

from tools.cli import cmd_maneuver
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


@pytest.mark.parametrize(("argv", "limit"), [
    (["maneuver", "turn", "--rudder-deg", "40"], 35),
    (["maneuver", "zigzag", "--rudder-deg", "-25", "--delta-max-deg", "20"], 20),
])
def test_maneuver_rejects_rudder_beyond_delta_max(capsys, argv, limit):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"exceeds delta_max {limit} deg" in err and "--rudder-deg" in err


def test_maneuver_turn_text_warns_when_not_steady(capsys):
    # 300 s at 20 deg: heading turned 171 deg, r varies 2.1 % over the last 100 s
    assert main(["maneuver", "turn", "--rudder-deg", "20", "--duration", "300",
                 "--dt", "0.2"]) == 0
    assert "WARNING: not steady" in capsys.readouterr().out
    out = _json(capsys, ["maneuver", "turn", "--rudder-deg", "20", "--duration", "300",
                         "--dt", "0.2", "--json"])
    assert out["steady"] is False


def test_zigzag_plot_title_is_rudder_over_heading(capsys, monkeypatch, tmp_path):
    figures = []
    monkeypatch.setattr(cmd_maneuver, "save_figure", lambda fig, path: figures.append(fig))
    assert main(["maneuver", "zigzag", "--rudder-deg", "20", "--heading-deg", "10",
                 "--duration", "120", "--plot", str(tmp_path / "z.png")]) == 0
    assert figures[0].axes[0].get_title() == "zigzag 20/10"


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

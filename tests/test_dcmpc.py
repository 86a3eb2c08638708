"""DC-MPC (Ch. 6): the scheme's pieces, Table 6.1's findings on the Nomoto model, Fig. 6.7."""

import math

import numpy as np
import pytest

from firmware_py.control.base import FollowerInput
from firmware_py.control.mpc.dcmpc import DcMpcHeading, DcMpcParams, nomoto_model
from hal.params import ConfigError, from_mapping
from tools.experiments.exp_dcmpc import dcmpc_heading, dcmpc_waves


@pytest.fixture(scope="module")
def heading():
    return dcmpc_heading()


def _inp(r, psi):
    return FollowerInput(t_s=0.0, e_m=0.0, psi_tilde_rad=psi, u_mps=7.0, r_radps=r)


def test_disturbance_estimate_and_compensation():
    ctrl = DcMpcHeading(DcMpcParams())
    m = nomoto_model(ctrl.params)
    x0 = np.array([0.0, math.radians(10.0)])
    u0 = ctrl.step(_inp(*x0)).delta_c_rad
    w = np.array([-2e-4, 1e-5])                      # what the plant added (6.1)
    x1 = m.Ad @ x0 + m.Bd[:, 0] * u0 + w
    ctrl.step(_inp(*x1))
    st = ctrl.status()
    assert st.w_hat_r == pytest.approx(w[0], abs=1e-12)       # (6.7) is exact here
    assert st.delta_u_rad == pytest.approx(-w[0] / m.Bd[0, 0], rel=1e-6)  # (6.9): C B du = -C w
    assert st.residual_radps == pytest.approx(0.0, abs=1e-12)


def test_e_bound_must_be_below_the_limit():
    with pytest.raises(ConfigError, match="e_bound_radps must be smaller"):
        from_mapping(DcMpcParams, {"e_bound_radps": 0.01}, "dc.toml", partial=True)


def test_table_6_1_constant_disturbance_steady_error(heading):
    for n in (1, 2, 5, 20):
        dc = heading.run(f"dc-const-np{n}").metrics
        tv = heading.run(f"tv-const-np{n}").metrics
        assert dc["steady_error_deg"] < 0.01          # Table 6.1: 0 for every N_p
        assert tv["steady_error_deg"] > 0.3           # TV-MPC keeps an error (seed 1.38-19.07)
        assert dc["yaw_rate_violation_max_radps"] < 1e-7
        assert tv["yaw_rate_violation_max_radps"] < 1e-7
    # our constant disturbance (3.3e-4 rad/s^2) was chosen so TV-MPC at N_p = 1 matches the
    # seed's 19.07 deg; N_p = 2 is then 5.0 deg (seed 5.16) without further fitting
    assert heading.run("tv-const-np1").metrics["steady_error_deg"] == pytest.approx(19.07, rel=0.05)
    assert heading.run("tv-const-np2").metrics["steady_error_deg"] == pytest.approx(5.16, rel=0.1)


def test_table_6_1_sinusoidal_disturbance_integral_error(heading):
    for n in (1, 2, 5, 20):
        dc = heading.run(f"dc-sin-np{n}").metrics["int_abs_err_deg_s"]
        tv = heading.run(f"tv-sin-np{n}").metrics["int_abs_err_deg_s"]
        assert dc < tv, n                              # Table 6.1: DC-MPC smaller for all N_p
    # Fig. 6.6: oscillation about 0.2 deg (DC) vs 0.9 deg (TV); here 0.12 vs 0.89 at N_p = 20
    osc_dc = heading.run("dc-sin-np20").metrics["oscillation_deg"]
    osc_tv = heading.run("tv-sin-np20").metrics["oscillation_deg"]
    assert osc_dc < 0.3 and osc_tv == pytest.approx(0.9, abs=0.2)
    for n in (1, 2, 5, 20):
        assert heading.run(f"dc-sin-np{n}").metrics["yaw_rate_violation_max_radps"] < 1e-7
    # the seed says only standard MPC breaks the limit; with the sinusoidal disturbance TV-MPC
    # does too, slightly (it predicts one step of w: here up to ~9e-5 rad/s, docs/mpc.md)
    tv_violation = max(heading.run(f"tv-sin-np{n}").metrics["yaw_rate_violation_max_radps"]
                       for n in (1, 2, 5, 20))
    assert 1e-6 < tv_violation < 3e-4


def test_standard_mpc_violates_the_yaw_rate_limit(heading):
    # Fig. 6.1: fine in calm water, violations and a steady error with disturbances
    assert heading.run("standard-calm").metrics["yaw_rate_violation_max_radps"] < 1e-7
    for label in ("const", "sin"):
        assert heading.run(f"standard-{label}").metrics["yaw_rate_violation_max_radps"] > 1e-4
    assert heading.run("standard-const").metrics["steady_error_deg"] > 0.3


def test_dcmpc_on_the_s175_in_waves():
    res = dcmpc_waves()
    dc, std = res.run("dc-mpc").metrics, res.run("standard-unconstrained").metrics
    # Fig. 6.7: slower initial turn than the unconstrained MPC, both settle (within 2 deg)
    assert dc["t_within_2deg_s"] > std["t_within_2deg_s"]
    assert dc["t_within_2deg_s"] < 150.0
    # the manoeuvring yaw rate (10 s mean) is held far lower (0.0084 vs 0.0149 rad/s here);
    # the instantaneous 0.006 rad/s is not held: wave yaw alone reaches about 0.01 rad/s here
    assert dc["yaw_rate_10s_mean_max_radps"] < 0.7 * std["yaw_rate_10s_mean_max_radps"]
    assert dc["infeasible_steps"] > 0
    # large rudder action while course keeping (seed's remark): > 5 deg RMS in the last 100 s
    assert dc["rudder_rms_last100s_deg"] > 5.0


def test_config_file_holds_the_fig_6_7_settings():
    from pathlib import Path

    from firmware_py.control.mpc.dcmpc import load_dcmpc_params

    p = load_dcmpc_params(Path(__file__).resolve().parents[1] / "config" / "mpc_dcmpc.toml")
    assert (p.scheme, p.ts_s, p.horizon, p.r_max_radps) == ("dc", 1.0, 40, 0.006)
    assert math.degrees(p.delta_max_rad) == pytest.approx(35.0)


def test_disturbance_config_is_strict(tmp_path):
    from hal.params import ConfigError
    from tools.experiments.exp_dcmpc_common import DISTURBANCE_CONFIG, load_disturbance_cases

    cases = load_disturbance_cases()
    assert cases["const"].disturbance.bias_radps2 == pytest.approx(3.3e-4)
    assert cases["sin"].e_bound_radps == pytest.approx(3e-4)  # Sec. 6.4.2: E = 0.0003
    bad = tmp_path / "d.toml"
    text = DISTURBANCE_CONFIG.read_text()
    bad.write_text(text.replace("omega_radps = 0.1", "omega_radps = 0.1\nomega = 0.1"))
    with pytest.raises(ConfigError, match=r"d\.toml: key 'sin\.disturbance\.omega' = 0\.1"):
        load_disturbance_cases(bad)
    bad.write_text(text.replace("amplitude_radps2 = 9e-4", "amplitude_radps2 = -1.0"))
    with pytest.raises(ConfigError, match=r"amplitude_radps2' = -1\.0: out of range"):
        load_disturbance_cases(bad)

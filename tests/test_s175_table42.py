"""Table 4.2: the linear models M1 (7 m/s straight) and M2/M3 (steady turn, delta = +/-15 deg)."""

import math
from decimal import ROUND_DOWN, ROUND_HALF_UP, Decimal

import numpy as np
import pytest

from sim_bridge.s175.model import ModelDomainError
from sim_bridge.s175.params import S175Params
from sim_bridge.waves.free_roll import shaft_rpm_for_speed
from tools.cli.main import main as cli_main
from tools.linearize import find_equilibrium, linearize, trim_shaft_rpm

# Table 4.2 as printed: rows a11..a14, a21..a24, a31..a34 and b11 b12, b21 b22, b31 b32
TABLE_42 = {
    "M1": ("-0.02276 -2.7910 -0.09211 -0.1169 -0.0009168 -0.1068 0.009949 0 "
           "0.002032 -0.3058 -0.01982 -0.04486", "-0.05699 0 0.002838 0 0.004081 0"),
    "M2": ("-0.04062 -0.1899 -0.06664 -0.09348 0.0001167 -0.1468 0.007198 -0.0008284 "
           "0.002594 -0.3051 -0.01434 -0.04471",
           "-0.04575 -0.0002503 0.002279 0.00001247 0.003277 0.00001793"),
    "M3": ("-0.04062 -0.1899 -0.06664 -0.09348 0.0001167 -0.1468 0.007198 -0.0008284 "
           "0.002594 -0.3051 -0.01434 -0.04471",
           "-0.04575 0.0002503 0.002279 -0.00001247 0.003277 -0.00001793"),
}
DELTA_DEG = {"M1": 0.0, "M2": 15.0, "M3": -15.0}


def _printed(model: str) -> tuple[list[str], list[str]]:
    a, b = TABLE_42[model]
    return a.split(), b.split()


@pytest.fixture(scope="module")
def models():
    params = S175Params(delta_max_rad=math.radians(35.0))
    return {m: linearize(params, find_equilibrium(params, delta_rad=math.radians(d), u_mps=7.0))
            for m, d in DELTA_DEG.items()}


def test_trim_shaft_speed_at_7_mps():
    # s175_son_nomoto.md: n = 66.8523 rpm straight ahead at 7 m/s
    assert trim_shaft_rpm(S175Params(), 7.0) == pytest.approx(66.8523, abs=5e-5)


def _quantized(value: float, printed: Decimal, places: Decimal, rounding: str) -> Decimal:
    return Decimal(repr(float(value))).quantize(places, rounding=rounding)


def _sig_figs(text: str) -> int:
    """Significant figures of a printed number ("-0.0002503" -> 4, "-2.7910" -> 5)."""
    return len(text.lstrip("-").replace(".", "").lstrip("0"))


def test_m1_every_printed_digit(models):
    a, b = _printed("M1")
    got = np.concatenate([models["M1"].A[:3].ravel(), models["M1"].B[:3].ravel()])
    truncated = []
    for k, (text, value) in enumerate(zip(a + b, got, strict=True)):
        printed = Decimal(text)
        if printed == 0:
            if k < 12:
                # printed "0": the model gives |a24| = 8.7e-6 (a24 in M2 is -8.3e-4)
                assert abs(value) < 1e-5, text
            else:
                assert value == 0.0, text  # b_i2: the shaft does not enter v, r, p straight ahead
            continue
        # the computed value rounded OR truncated to the printed decimals is the printed value
        places = Decimal(1).scaleb(printed.as_tuple().exponent)
        if _quantized(value, printed, places, ROUND_HALF_UP) == printed:
            continue
        assert _quantized(value, printed, places, ROUND_DOWN) == printed, (text, value)
        truncated.append(text)
    # the table truncates b21 = 0.00283852 (Sec. 3.4: 0.0028385) and b31 = 0.00408152
    assert truncated == ["0.002838", "0.004081"]


def test_section_3_4_design_model(models):
    # Sec. 3.4 prints a22 = -0.10676 and b2 = 0.0028385 for u = 7 m/s
    assert models["M1"].A[1, 1] == pytest.approx(-0.10676, abs=5e-6)
    assert models["M1"].B[1, 0] == pytest.approx(0.0028385, abs=5e-8)


@pytest.mark.parametrize("model", ["M2", "M3"])
def test_turn_models_every_printed_significant_figure(models, model):
    # Table 4.2 M2/M3: the computed value rounded to the printed significant figures (4, e.g.
    # -0.0002503) is exactly the printed value, for all 18 entries
    a, b = _printed(model)
    got = np.concatenate([models[model].A[:3].ravel(), models[model].B[:3].ravel()])
    for text, value in zip(a + b, got, strict=True):
        printed = Decimal(text)
        places = Decimal(1).scaleb(printed.adjusted() - _sig_figs(text) + 1)
        assert _sig_figs(text) == 4, text
        assert _quantized(value, printed, places, ROUND_HALF_UP) == printed, (model, text, value)


def test_path_following_model_structure(models):
    lin = models["M1"]
    assert lin.A6[0, 1] == pytest.approx(7.0) and lin.A6[0, 2] == 1.0 and lin.A6[1, 3] == 1.0
    np.testing.assert_allclose(lin.A6[2:, 2:], lin.A)
    np.testing.assert_allclose(lin.B6[2:], lin.B)
    assert not lin.B6[:2].any()


def test_printed_form_drops_sway_from_e():
    params = S175Params()
    lin = linearize(params, find_equilibrium(params, u_mps=7.0), sway_in_e=False)
    assert lin.A6[0, 2] == 0.0


def test_trim_stays_at_or_below_n_max():
    # the search used to run to 1.5 n_max: u = 17 m/s "trimmed" at 162.36 rpm > 160 rpm, which is
    # no equilibrium (the model saturates the shaft command at n_max)
    fast = S175Params(speed_max_mps=20.0)  # so that the model itself accepts 17 m/s
    assert trim_shaft_rpm(fast, 16.0) == pytest.approx(152.81, abs=0.01)
    with pytest.raises(ModelDomainError, match=r"no shaft speed <= 160 rpm holds u = 17 m/s; "
                                               r"the most is 16\.75 m/s"):
        trim_shaft_rpm(fast, 17.0)
    # the default model stops at speed_max_mps = 15 m/s, a lower n_max names its own limit
    with pytest.raises(ModelDomainError, match=r"0\.5 <= U <= 15 m/s"):
        trim_shaft_rpm(S175Params(), 17.0)
    slow = S175Params(n_max_rpm=100.0)
    with pytest.raises(ModelDomainError, match=r"<= 100 rpm holds u = 12 m/s; the most is "):
        trim_shaft_rpm(slow, 12.0)
    # free-roll's trim (with a surge load) shares the cap
    with pytest.raises(ModelDomainError, match=r"no shaft speed <= 100 rpm"):
        shaft_rpm_for_speed(slow, 10.0, -206.3e3)


def test_cli_linearize_rejects_unreachable_speed(capsys):
    assert cli_main(["linearize", "--u", "17", "--json"]) == 2
    err = capsys.readouterr().err
    assert "U <= 15 m/s" in err and "162" not in err

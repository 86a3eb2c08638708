"""The seed's Chapter 3 calm-water findings, from the experiments' own results (~20 s)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from tools.experiments.exp_fdbs_boat import BOAT_CASES, model_boat
from tools.experiments.exp_fdbs_calm import (
    FIG32_CASES,
    compare,
    fdbs_delay,
    fdbs_gains,
    fdbs_initial,
    fdbs_noise,
)
from tools.metrics import rudder_reversals

METRIC_KEYS = {"t_con_s", "e_overshoot_m", "rudder_max_deg", "rudder_rms_deg",
               "rudder_rate_rms_degps", "roll_max_deg", "roll_rms_deg", "e_final_m",
               "converged"}


@pytest.fixture(scope="module")
def gains():
    return fdbs_gains()


def test_gains_gain3_fastest_and_saturates(gains):
    t = {g: gains.run(f"{g}-nonlinear").metrics["t_con_s"] for g in ("gain1", "gain2", "gain3")}
    assert t["gain3"] < t["gain2"] < t["gain1"]  # Fig. 3.1: larger c1, faster
    rudder = {g: gains.run(f"{g}-nonlinear").metrics["rudder_max_deg"]
              for g in ("gain1", "gain2", "gain3")}
    # saturates: the command sits at 20 deg; the gear (2.17) lags it by < 0.05 deg
    assert rudder["gain3"] == pytest.approx(20.0, abs=0.05)
    assert rudder["gain1"] < 5.0 and rudder["gain2"] < 5.0


def test_gains_linear_and_nonlinear_agree(gains):
    for g in ("gain1", "gain2", "gain3"):
        nl, lin = gains.run(f"{g}-nonlinear").metrics, gains.run(f"{g}-linear").metrics
        # "excellent agreement" (Fig. 3.1): measured max |e_nl - e_lin| is 1.4-3.8 m of 200 m
        assert gains.notes[f"{g}_max_abs_e_difference_m"] < 0.03 * 200.0
        assert lin["t_con_s"] == pytest.approx(nl["t_con_s"], rel=0.05)


def test_initial_conditions_all_converge():
    res = fdbs_initial()
    assert [r.params["e0_m"] for r in res.runs] == [c[0] for c in FIG32_CASES]
    for r in res.runs:
        assert set(r.metrics) == METRIC_KEYS
        assert r.metrics["converged"] and abs(r.metrics["e_final_m"]) < 1.0
    t = [r.metrics["t_con_s"] for r in res.runs]
    assert t == sorted(t)  # larger initial errors take longer (Fig. 3.2)


@pytest.fixture(scope="module")
def delay():
    return fdbs_delay()


def test_delay_leaves_convergence_intact(delay):
    res = delay
    base = res.run("delay 0 s").metrics
    for name in ("delay 1 s", "delay 5 s"):
        m = res.run(name).metrics
        assert m["converged"]
        assert m["t_con_s"] == pytest.approx(base["t_con_s"], rel=0.10)  # Fig. 3.3
        assert m["rudder_rate_rms_degps"] >= base["rudder_rate_rms_degps"]


def test_delay_makes_the_rudder_reverse_more_often(delay):
    # Fig. 3.3's "oscillations in the rudder": the rudder-rate RMS cannot show them (0.236 /
    # 0.237 / 0.240 deg/s for 0 / 1 / 5 s); sign reversals of the rudder rate above 0.01 deg/s
    # can: 2 (one counter-rudder) / 6 / 14 here, the 5 s ones 0.1-0.4 deg peak to peak
    res = delay
    rev = [res.run(f"delay {d} s").metrics["rudder_reversals"] for d in (0, 1, 5)]
    assert rev[0] == 2
    assert rev[1] >= rev[0] + 2 and rev[2] >= 10 and rev[2] >= 2 * rev[1]
    rms = [res.run(f"delay {d} s").metrics["rudder_rate_rms_degps"] for d in (0, 1, 5)]
    assert max(rms) < 1.05 * min(rms)  # the RMS moves by under 5 %
    assert "deviations" in res.notes


def test_rudder_reversals_ignore_the_deadband():
    t = np.linspace(0.0, 60.0, 601)
    wiggle = np.radians(0.5) * np.sin(2 * np.pi * t / 10.0)  # 6 periods: extrema 2.5, 7.5 .. 57.5 s
    assert rudder_reversals(t, wiggle, np.radians(0.01)) == 12
    assert rudder_reversals(t, 1e-3 * wiggle, np.radians(0.01)) == 0  # creeping only


def test_noise_leaves_convergence_intact_but_shakes_the_rudder():
    res = fdbs_noise()
    runs = res.runs
    base = runs[0].metrics
    for r in runs[1:]:
        assert r.metrics["converged"]
        assert r.metrics["t_con_s"] == pytest.approx(base["t_con_s"], rel=0.10)  # Fig. 3.4
    rates = [r.metrics["rudder_rate_rms_degps"] for r in runs]
    assert rates[0] < rates[1] < rates[2] and rates[2] > 2.0 * rates[0]


def test_compare_fdbs_beats_lqr():
    res = compare()
    for e0, psi0 in FIG32_CASES:
        tag = f"({e0:g} m, {psi0:g} deg)"
        fd, lin, lqr = (res.run(f"{n} {tag}").metrics
                        for n in ("fdbs", "fdbs-linearised", "lqr"))
        assert fd["rudder_rms_deg"] < lqr["rudder_rms_deg"]   # less rudder than LQR
        assert fd["e_overshoot_m"] < lqr["e_overshoot_m"]
        if e0 >= 500:  # from the two larger offsets FDBS also converges faster
            assert fd["t_con_s"] < 0.8 * lqr["t_con_s"]
        else:  # from (100 m, -5 deg) LQR is faster here (77 s vs 97 s), with overshoot
            assert lqr["t_con_s"] < fd["t_con_s"]
        # the seed's "linearised FDBS overshoots slightly" is NOT reproduced: with the same
        # gains it overshoots no more than FDBS here (sin(x) < x weakens FDBS's heading term)
        assert lin["e_overshoot_m"] <= fd["e_overshoot_m"] + 1e-6
        assert lin["t_con_s"] == pytest.approx(fd["t_con_s"], rel=0.10)
    # the JSON says so plainly, with these numbers (the "seed" note is only the seed's claim)
    dev = res.notes["deviations"]
    assert res.notes["seed"].startswith("claimed by the seed")
    assert any("from (100 m, -5 deg) LQR converges faster than FDBS (76.6 s vs 96.9 s"
               in d for d in dev)
    assert sum("linearised FDBS overshoots no more than FDBS" in d for d in dev) == 3
    assert any("(18.88 m vs 28.30 m" in d for d in dev)


def test_model_boat_converges_from_every_offset_within_30_deg():
    res = model_boat()
    assert len(res.runs) == len(BOAT_CASES)
    for r in res.runs:
        m = r.metrics
        assert m["converged"] and m["t_con_s"] < 20.0     # |e| < 0.091 m within 20 s
        assert abs(m["e_final_m"]) < 0.01
        assert m["rudder_max_deg"] <= 30.0 + 1e-9        # Sec. 2.4: +/-30 deg
    assert max(r.metrics["rudder_max_deg"] for r in res.runs) == pytest.approx(30.0)


def test_cli_json_shape(tmp_path):
    out = subprocess.run([sys.executable, "-m", "tools.cli.main", "experiment", "model-boat",
                          "--json", "--plot", str(tmp_path / "f.png")],
                         capture_output=True, text=True, check=True)
    payload = json.loads(out.stdout)
    assert payload["experiment"] == "model-boat"
    run = payload["runs"][0]
    assert set(run) == {"name", "params", "metrics"}
    assert set(run["metrics"]) >= METRIC_KEYS
    assert (tmp_path / "f.png").stat().st_size > 10_000

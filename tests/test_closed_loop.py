"""The S175 closed-loop harness: signs, zero-order hold, delay, noise, period checks."""

import math

import numpy as np
import pytest

from firmware_py.control.base import FollowerInput, FollowerOutput
from firmware_py.guidance.straight import StraightLine
from sim_bridge.s175.params import S175Params
from tools.closed_loop import MeasurementNoise, run_s175, s175_start_state

N7 = 66.8523


class Recorder:
    """A follower that logs its inputs and steps its rudder command once."""

    name = "recorder"

    def __init__(self, period_s=0.5):
        self.period_s = period_s
        self.seen = []

    def reset(self):
        self.seen = []

    def step(self, inp: FollowerInput) -> FollowerOutput:
        self.seen.append(inp)
        return FollowerOutput(math.radians(5.0) if inp.t_s >= 2.0 else 0.0)

    def status(self):
        return None


def _run(ctrl, **kw):
    x0 = s175_start_state(7.0, N7, 100.0, math.radians(-5.0))
    return run_s175(ctrl, StraightLine(), x0, duration_s=10.0, params=S175Params(),
                    n_rpm=N7, **kw)


def test_start_state_signs_and_hold():
    ctrl = Recorder()
    run = _run(ctrl)
    assert run.e[0] == pytest.approx(100.0)  # e > 0: starboard of the northbound path
    assert math.degrees(run.psi_tilde[0]) == pytest.approx(-5.0)
    assert len(ctrl.seen) == 21  # every 0.5 s over 10 s, t = 0 included
    k = int(np.argmax(run.delta_c > 0))
    assert run.t[k] == pytest.approx(2.0)  # held from the sample at 2.0 s


def test_delay_shifts_the_command():
    run = _run(Recorder(), delay_s=1.0)
    assert run.t[int(np.argmax(run.delta_c > 0))] == pytest.approx(3.0)


def test_noise_is_seeded():
    noise = MeasurementNoise(1.0, 0.01, 1e-4)
    a, b, c = Recorder(), Recorder(), Recorder()
    _run(a, noise=noise, seed=3)
    _run(b, noise=noise, seed=3)
    _run(c, noise=noise, seed=4)
    ea, eb, ec = ([s.e_m for s in r.seen] for r in (a, b, c))
    assert ea == eb and ea != ec
    clean = Recorder()
    _run(clean)
    diff = np.array(ea) - np.array([s.e_m for s in clean.seen])
    assert 0.5 < np.std(diff) < 1.6  # sigma_e = 1 m, 21 samples


def test_period_must_be_a_multiple_of_the_step():
    with pytest.raises(ValueError, match="multiple of the plant step"):
        _run(Recorder(period_s=0.25))

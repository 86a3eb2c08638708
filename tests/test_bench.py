"""Benchmark plumbing: every timed FDBS pass walks the same path; unmet targets fail the run."""

import sys
import types

import numpy as np
import pytest

import tools.bench.__main__ as bench_main
from firmware_py.control.fdbs import FdbsFollower, FdbsParams
from firmware_py.guidance.curved import CurvedPath
from tools.bench.bench_fdbs import _stepper, poses_along, zigzag
from tools.bench.core import Result


def test_every_fdbs_pass_restarts_the_path_search():
    path = CurvedPath.from_waypoints(zigzag(20), 60.0)
    poses = poses_along(path, 300)
    seen = []

    def errors(x, y, psi):
        err = path.errors(x, y, psi)
        seen.append(err.e_m)
        return err

    one = _stepper(errors, FdbsFollower(FdbsParams()), poses, path.reset)
    for _ in range(3 * len(poses)):  # three timed passes
        one()
    passes = np.array(seen).reshape(3, len(poses))
    brute = np.array([path.closest_brute(x, y)[1].e_m for x, y, _ in poses])
    # each pass finds the true closest point at every pose (15 m scatter about the path);
    # a stuck search (window left at the path's end) gives |e| of hundreds of metres
    for k in range(3):
        np.testing.assert_allclose(passes[k], brute, atol=1e-9)
    assert np.abs(brute).max() < 80.0


def _fake_bench(monkeypatch, met):
    mod = types.ModuleType("tools.bench.bench_fake")
    mod.run = lambda: [Result("fake", 2.0, 1.0, "us", "baseline", "<= 1 us", met)]
    monkeypatch.setitem(sys.modules, "tools.bench.bench_fake", mod)
    fake = [types.SimpleNamespace(name="bench_fake")]
    monkeypatch.setattr(bench_main.pkgutil, "iter_modules", lambda path: fake)


@pytest.mark.parametrize(("met", "status"), [(False, 1), (True, 0), (None, 0)])
def test_bench_exit_status_reports_unmet_targets(monkeypatch, capsys, met, status):
    _fake_bench(monkeypatch, met)
    assert bench_main.main([]) == status
    out = capsys.readouterr().out
    assert ("1 target(s) not met" in out) == (met is False)

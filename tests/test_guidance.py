"""Guidance: geometry, signs, switching, validation, and the error dynamics (1.1)-(1.2)."""

import math

import numpy as np
import pytest

from firmware_py.guidance.base import Path, wrap_pi
from firmware_py.guidance.curved import CurvedPath
from firmware_py.guidance.segments import Arc, Line
from firmware_py.guidance.serret_frenet import error_rates
from firmware_py.guidance.straight import StraightLine
from firmware_py.guidance.waypoints import WaypointPath
from sim_bridge.s175.params import S175Params
from sim_bridge.s175.simulator import S175Simulator, initial_state

N7 = 66.8523  # trim shaft speed at 7 m/s (shared/data/s175_son_nomoto.md)


def test_all_paths_implement_the_protocol():
    for path in (StraightLine(), WaypointPath([(0, 0), (10, 0)], 1.0),
                 CurvedPath.circle(0, 0, 5.0)):
        assert isinstance(path, Path)


def test_line_signs_starboard_positive():
    path = WaypointPath([(0, 0), (100, 0)], 5.0)  # due north
    err = path.errors(50.0, 3.0, math.radians(10))
    assert err.e_m == pytest.approx(3.0)  # east of a northbound leg is starboard
    assert err.psi_tilde_rad == pytest.approx(math.radians(10))
    assert err.s_m == pytest.approx(50.0)
    assert err.kappa_1pm == 0.0 and not err.finished


def test_arc_signs_and_curvature():
    # starboard (clockwise) circle of R = 100 m about (0, 100): passes the origin heading north
    path = CurvedPath.circle(0.0, 100.0, 100.0, clockwise=True, theta0_rad=-math.pi / 2)
    inside = path.errors(0.0, 10.0, 0.0)
    assert inside.kappa_1pm == pytest.approx(0.01)
    assert inside.e_m == pytest.approx(10.0)  # inside a starboard turn = starboard
    assert inside.psi_sf_rad == pytest.approx(0.0, abs=1e-12)
    port = CurvedPath.circle(0.0, 100.0, 100.0, clockwise=False, theta0_rad=-math.pi / 2)
    err = port.errors(0.0, 10.0, math.pi)
    assert err.kappa_1pm == pytest.approx(-0.01)
    assert err.psi_sf_rad == pytest.approx(math.pi)  # anticlockwise here heads south
    assert err.e_m == pytest.approx(-10.0)  # inside a port turn = port
    quarter = path.errors(100.0 + 5.0, 100.0, math.pi / 2)  # a quarter round, outside
    assert quarter.s_m == pytest.approx(100.0 * math.pi / 2)
    assert quarter.e_m == pytest.approx(-5.0)
    assert quarter.psi_tilde_rad == pytest.approx(0.0, abs=1e-12)


def test_fillet_path_geometry():
    pts = [(0, 0), (100, 0), (100, 100)]  # north, then east: a starboard corner
    path = CurvedPath.from_waypoints(pts, 20.0)
    kinds = [type(s).__name__ for s in path.segments]
    assert kinds == ["Line", "Arc", "Line"]
    assert path.length_m == pytest.approx(2 * 80 + 20 * math.pi / 2)
    mid = path.errors(100 - 20 + 20 * math.cos(math.radians(45)) - 0.0,
                      20 - 20 * math.sin(math.radians(45)) + 0.0, math.radians(45))
    assert mid.kappa_1pm == pytest.approx(1 / 20)
    assert mid.e_m == pytest.approx(0.0, abs=1e-9)
    assert mid.psi_sf_rad == pytest.approx(math.radians(45))
    end = path.errors(100.0, 130.0, math.pi / 2)  # past the end: the last line extends
    assert end.finished and end.s_m == pytest.approx(path.length_m)


def test_waypoint_switching_circle_of_acceptance():
    path = WaypointPath([(0, 0), (100, 0), (100, 100)], acceptance_radius_m=10.0)
    assert path.errors(85.0, 0.0, 0.0).psi_sf_rad == pytest.approx(0.0)
    err = path.errors(91.0, 2.0, 0.0)  # inside the 10 m circle round (100, 0): next leg
    assert path.active_leg == 1
    assert err.psi_sf_rad == pytest.approx(math.pi / 2)
    assert err.e_m == pytest.approx(9.0)  # south of an eastbound leg is starboard
    assert err.s_m == pytest.approx(100.0 + 2.0)
    path.reset()
    path.errors(150.0, -40.0, 0.0)  # missed the circle, passed the normal: switch anyway
    assert path.active_leg == 1
    assert path.errors(90.0, 120.0, 0.0).finished


@pytest.mark.parametrize("points, match", [
    ([(0, 0)], "at least two"),
    ([], "at least two"),
    ([(0, 0), (0, 0), (5, 5)], "points 0 and 1"),
    ([(0, 0), (1, math.nan)], "point 1 .* not finite"),
    ([(0, 0), (1, math.inf)], "not finite"),
    ([(0, 0), (1, 2, 3)], "point 1 .* not an"),
    ([(0, 0), ("a", 2)], "pairs of numbers"),
])
def test_bad_paths_are_rejected(points, match):
    with pytest.raises(ValueError, match=match):
        WaypointPath(points, 5.0)
    with pytest.raises(ValueError, match=match):
        CurvedPath.from_waypoints(points, 5.0)


def test_bad_curved_paths_are_rejected():
    with pytest.raises(ValueError, match="too large for leg"):
        CurvedPath.from_waypoints([(0, 0), (10, 0), (10, 10)], 50.0)
    with pytest.raises(ValueError, match="reverses at point 1"):
        CurvedPath.from_waypoints([(0, 0), (10, 0), (0, 0)], 1.0)
    with pytest.raises(ValueError, match="segment 0 ends"):
        CurvedPath([Line(0, 0, 10, 0), Line(11, 0, 20, 0)])
    with pytest.raises(ValueError, match="zero length"):
        CurvedPath([Arc(0, 0, 5.0, 0.0, 0.0)])
    with pytest.raises(ValueError, match="radius must be positive"):
        CurvedPath.circle(0, 0, -1.0)
    with pytest.raises(ValueError, match="acceptance radius"):
        WaypointPath([(0, 0), (1, 0)], math.nan)


@pytest.mark.parametrize("seg", [Line(0, 0, 10, 5), Arc(3, 4, 7.0, 0.5, 2.0),
                                 Arc(-2, 1, 3.0, -2.0, -4.5)])
def test_cheap_distance_equals_the_projection(seg):
    rng = np.random.default_rng(4)
    for x, y in rng.normal(0, 12, size=(200, 2)):
        for flags in ((False, False), (True, True)):
            assert seg.d2(x, y, *flags) == pytest.approx(seg.project(x, y, *flags).d2,
                                                         rel=1e-12, abs=1e-12)


def _zigzag_points(n: int, leg: float = 500.0) -> list[tuple[float, float]]:
    return [(i * leg, (i % 2) * 0.4 * leg) for i in range(n)]


def test_windowed_search_agrees_with_brute_force_along_the_path():
    path = CurvedPath.from_waypoints(_zigzag_points(100), 60.0)
    rng = np.random.default_rng(1)
    total = path.length_m
    path.errors(0.0, 0.0, 0.0)
    for s in np.linspace(0.0, total, 2000):
        # walk along a slightly offset copy of the path, as a vessel would
        ref = _point_at(path, s)
        x, y = ref[0] + rng.normal(0, 15), ref[1] + rng.normal(0, 15)
        fast = path.errors(x, y, 0.0)
        _, best = path.closest_brute(x, y)
        assert fast.e_m ** 2 == pytest.approx(best.d2, rel=1e-9, abs=1e-9)


def _point_at(path: CurvedPath, s: float) -> tuple[float, float]:
    k = max(i for i, s0 in enumerate(path._s0[:-1]) if s0 <= s)
    seg, local = path.segments[k], s - path._s0[k]
    if isinstance(seg, Line):
        return seg.x0 + local * math.cos(seg.chi0), seg.y0 + local * math.sin(seg.chi0)
    return seg.point(seg.theta0 + math.copysign(local / seg.radius, seg.sweep))


def _simulate_errors(path, rudder_deg: float, duration: float, psi0: float = 0.0,
                     y0: float = 0.0):
    dt = 0.1
    sim = S175Simulator(S175Params(), initial_state(7.0, N7, psi_rad=psi0, y_m=y0), dt)
    rows = []
    for k in range(round(duration / dt) + 1):
        x = sim.x
        err = path.errors(x[3], x[4], x[5])
        # the S175's kinematics (2.19) project sway and yaw rate through the roll angle:
        # the horizontal-plane velocities are v cos(phi) and r cos(phi)
        cphi = math.cos(x[7])
        rows.append((sim.t, err.e_m, err.psi_tilde_rad, x[0], x[1] * cphi, x[2] * cphi,
                     err.kappa_1pm))
        sim.step(math.radians(rudder_deg if k * dt < duration / 2 else -rudder_deg), N7)
    return np.array(rows)


@pytest.mark.parametrize("make_path, rudder_deg", [
    (lambda: StraightLine(0.0, 0.0, 0.3), 10.0),
    (lambda: CurvedPath.circle(0.0, 900.0, 900.0, clockwise=True, theta0_rad=-math.pi / 2),
     15.0),
    (lambda: CurvedPath.circle(0.0, -900.0, 900.0, clockwise=False, theta0_rad=math.pi / 2),
     -5.0),
])
def test_error_dynamics_hold_along_a_simulated_s175_run(make_path, rudder_deg):
    rows = _simulate_errors(make_path(), rudder_deg, 400.0, y0=40.0)
    t, e, pt, u, v, r, kappa = rows.T
    dt = t[1] - t[0]
    de = (e[2:] - e[:-2]) / (2 * dt)
    dpt = np.array([wrap_pi(a - b) for a, b in zip(pt[2:], pt[:-2], strict=True)]) / (2 * dt)
    rates = np.array([error_rates(*args) for args in zip(e, pt, u, v, r, kappa, strict=True)])
    # central differences at h = 0.1 s: the residual is O(h^2); the signals are O(1) m/s and
    # O(0.01) rad/s, so 1e-4 and 1e-5 bound the discretisation error with margin
    assert np.max(np.abs(de - rates[1:-1, 0])) < 1e-4
    assert np.max(np.abs(dpt - rates[1:-1, 1])) < 1e-5
    assert np.max(np.abs(rates[1:-1, 1])) > 1e-3  # the check is not vacuous


def test_printed_form_of_1_1_fails_on_a_circle():
    # the seed's printed (1.1) would need r = 0 to stay on a circle; the vessel turns at
    # r = kappa u instead (see serret_frenet.py)
    _, psi_dot, s_dot = error_rates(0.0, 0.0, 7.0, 0.0, 7.0 / 900.0, 1 / 900.0)
    assert psi_dot == pytest.approx(0.0, abs=1e-15) and s_dot == pytest.approx(7.0)

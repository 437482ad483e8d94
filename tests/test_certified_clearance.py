"""The certified clearance: contacts between step ends, and the least clearance of the continuous path.

The rule (``model.certified_clearance``) against closed forms; the runner's interpolant bound against a
fine sampling of the interpolant; then whole runs: a 1 mm disc on the probe's path, met between two step
ends, is a collision on every path at the same time, and the summary's least clearance is that of a
run logged finely, for discs, ellipses and a robot's rectangle.
"""

import copy
import dataclasses

import numpy as np
import pytest

from navesc_drake import simulate
from navesc_drake.config.loading import load_scenario, parse_scenario
from navesc_drake.config.obstacles import Disc
from navesc_drake.model.certified_clearance import search, speed_bounds
from navesc_drake.sim.hermite import sample, step_speed_bounds

OMEGA, R = 40.0, 1.0  # a point circling the origin: q(t) = R (cos omega t, sin omega t), speed R omega


def _circle(t):
    return np.stack([R * np.cos(OMEGA * t), R * np.sin(OMEGA * t)], axis=1)


def _disc_clearance(centre, radius):
    return lambda t: (np.linalg.norm(_circle(np.asarray(t)) - centre, axis=1) - radius)[None, :]


def test_speed_bound_of_a_cubic_is_its_largest_slope():
    h = 2.0
    s = np.linspace(0.0, 1.0, 4)
    values = ((s * h) ** 3)[None, :, None]  # x = t^3 on [0, 2]: x' at most 12
    assert speed_bounds(values, np.array([h]))[0] == pytest.approx(12.0, rel=1e-12)


def test_a_thin_disc_crossed_within_one_step_is_a_contact_at_the_closed_form_time():
    t = np.linspace(0.0, 1.0, 51)  # steps of 0.02 s: the point moves 0.8 m in one
    t_centre, radius = 0.0137, 1e-3  # the disc's centre is on the circle at 0.0137 s, between step ends
    centre = _circle(np.array([t_centre]))[0]
    clearance = _disc_clearance(centre, radius)
    assert (clearance(t) > 0).all()  # both step ends are clear: a sign test sees nothing
    found = search(t, clearance(t), R * OMEGA, clearance).contact
    # the circle enters the disc where the chord to the centre is the radius: 2 R sin(omega dt / 2) = r
    entry = t_centre - 2 * np.arcsin(radius / (2 * R)) / OMEGA
    assert found is not None and found[1] == 0
    assert found[0] == pytest.approx(entry, abs=1e-10)


def test_a_near_miss_is_no_contact_and_its_least_clearance_is_the_closed_form_within_tol():
    t = np.linspace(0.0, 1.0, 51)
    gap = 1e-4  # a disc of radius 1 mm whose nearest point is 0.1 mm off the circle
    centre = _circle(np.array([0.0137]))[0] * (1 + (1e-3 + gap) / R)
    clearance = _disc_clearance(centre, 1e-3)
    result = search(t, clearance(t), R * OMEGA, clearance, tol=1e-8)
    assert result.contact is None
    assert gap - 1e-12 <= result.minimum[0] <= gap + 1e-8


@pytest.mark.slow
def test_the_interpolant_never_moves_faster_than_its_bound():
    rng = np.random.default_rng(1)
    t = np.cumsum(np.r_[0.0, rng.uniform(0.01, 0.02, 60)])
    X, F = _circle(t), OMEGA * np.stack([-np.sin(OMEGA * t), np.cos(OMEGA * t)], axis=1) * R
    bound, jump, accel = step_speed_bounds(t, X, F, None, [0, 1])
    fine = np.linspace(0.0, t[-1], 400_001)
    moved = np.linalg.norm(np.diff(sample(t, X, F, fine), axis=0), axis=1)
    step = np.clip(np.searchsorted(t, fine[:-1], side="right") - 1, 0, len(t) - 2)
    assert (moved <= bound[step] * np.diff(fine) + jump[step] + 1e-15).all()
    assert (bound >= R * OMEGA * (1 - 1e-3)).all() and (bound <= 1.1 * R * OMEGA).all()  # tight
    assert jump.max() < 1e-4  # the stencils meet within their interpolation error
    assert (accel >= R * OMEGA**2 * (1 - 1e-3)).all() and (accel <= 1.2 * R * OMEGA**2).all()  # |q''| = R omega^2


@pytest.fixture(scope="module")
def thin_disc_scenario():
    """particle_static with one more disc, 1 mm across the probe's path at a time between step ends,
    unknown and never sensed."""
    sc = dataclasses.replace(load_scenario("particle_static"), duration=12.0)
    probe = simulate(dataclasses.replace(sc, duration=10.01, log_period=1e-4))
    i = int(np.searchsorted(probe.t, 10.00373))
    thin = copy.deepcopy(sc)
    thin.world.obstacles.append(Disc(center=probe.q[i].tolist(), radius=1e-3, known=False))
    # the truth: the first sample of a finely logged run within the disc
    fine = simulate(dataclasses.replace(sc, duration=9.75, log_period=2e-5))
    inside = np.hypot(*(fine.q - probe.q[i]).T) <= 1e-3
    return thin, float(fine.t[np.argmax(inside)])


@pytest.mark.slow
def test_a_1mm_disc_on_the_probe_path_is_a_collision_on_every_path_at_the_same_time(thin_disc_scenario):
    thin, first_inside = thin_disc_scenario
    times = {}
    for implementation in ("fast", "modular"):
        r = simulate(thin, implementation=implementation)
        s = r.summary
        assert np.all(np.diff(r.t) > 0), implementation  # the redo to the contact logs no sample twice
        assert s["status"] == "collided" and s["collided"], implementation
        assert s["run"]["implementation"] == implementation and "fallback" not in s["run"]
        assert s["min_clearance_m"] <= 1e-9
        times[implementation] = s["stop_time_s"]
    assert max(times.values()) - min(times.values()) < 1e-6
    assert first_inside - 2e-5 <= times["fast"] <= first_inside  # within one fine sample before entering


def test_a_thin_ellipse_needs_no_warning():
    text = "world:\n  obstacles:\n    - !Ellipse {center: [0.0, 1.9], semi_axes: [0.6, 0.001]}\n"
    assert not any("thick" in w for w in parse_scenario(text).warnings())


def _fine_least_clearance(result) -> np.ndarray:
    sc = result.scenario
    heading = result.pose[:, 2] if result.pose is not None else np.zeros(len(result.t))
    rows = sc.make_footprint().clearance_rows(sc.make_world(), result.q[:, 0], result.q[:, 1], heading)
    return rows.min(axis=1)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["particle_static", "particle_ellipses", "mecanum_known"])
def test_the_least_clearance_is_that_of_the_continuous_path(name):
    # 2^-15 s divides the duration, so the fine log holds the run's last instant too
    sc = dataclasses.replace(load_scenario(name), duration=12.0)
    result = simulate(sc)
    fine = simulate(dataclasses.replace(sc, log_period=2.0**-15))
    certified = np.array(list(result.summary["min_clearance_by_shape_m"].values()))
    sampled = _fine_least_clearance(fine)
    assert result.summary["min_clearance_certified"]
    # the search's value is a point of the path within 5e-7 m of its least: never more than that above
    # a sample of it, and the fine log's least is itself within its sampling error of the path's
    assert (certified <= sampled + 5e-7).all()
    np.testing.assert_allclose(certified, sampled, atol=1e-6)
    # the coarse log alone misses the least clearance by far more
    coarse = _fine_least_clearance(result)
    assert np.max(coarse - sampled) > 1e-5


def test_a_path_its_bounds_cannot_clear_is_an_error_not_an_endless_halving():
    """A jump bound J above the clearance: halving shrinks L h, never J, so no part is ever cleared; the search
    stops once a round would halve more than MAX_PARTS parts, with an error naming the time."""
    from navesc_drake.model.certified_clearance import MAX_PARTS, search

    calls = []

    def at(times):
        calls.append(len(times))
        return np.full((1, len(times)), 0.5)

    with pytest.raises(RuntimeError, match=r"cannot be cleared .* 1 m, against a clearance of 0.5 m"):
        search(np.array([0.0, 1.0]), np.array([[0.5, 0.5]]), 0.1, at, jumps=1.0)
    assert max(calls) <= MAX_PARTS and sum(calls) < 2 * MAX_PARTS

"""One run's arrays and its summary (what ``summary.json`` holds)."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..model.shapes import norms
from .ring import has_ring, ring_summary, time_to_reach

__all__ = ["Result", "limit_tolerance", "map_at", "map_versions", "summarize", "time_to_reach"]


@dataclasses.dataclass
class Result:
    """One run: arrays sampled every ``scenario.log_period`` seconds, and the summary."""

    scenario: object  # the Scenario
    t: np.ndarray  # (N,)
    q: np.ndarray  # (N, n) robot (probe) position, n = 2 or 3
    p_hat: np.ndarray  # (N, n) ESC centre
    phi: np.ndarray  # (N,) measured navigation function
    e: np.ndarray  # (N,) high-passed measurement
    source: np.ndarray  # (N, n) source position p_s(t)
    summary: dict
    p_av: np.ndarray | None = None  # (N, n) averaged model, from simulate_side_by_side
    pose: np.ndarray | None = None  # (N, 3) a wheeled robot's pose (x, y, theta)
    wheel_speeds: np.ndarray | None = None  # (N, n) its wheel speeds [rad/s]
    attitude: np.ndarray | None = None  # (N, 3) the quadrotor's roll, pitch, yaw [rad] (Drake's RollPitchYaw)
    map_state: object = None  # the ObstacleDetector's final MapState, for runs with an online map
    stop: dict | None = None  # set when the CollisionMonitor ended the run early
    clearance: object = None  # the certified ClearanceSearch of the continuous path (None: the samples')

    @property
    def final_map(self):
        """The agent's obstacle map at the end of the run."""
        return self.map_state.map if self.map_state is not None else self.scenario.make_obstacle_map()

    @property
    def error(self) -> np.ndarray:
        """|p_hat - p_s(t)|, the distance from the ESC centre to the (current) source."""
        return norms(self.p_hat - self.source)

    @property
    def deviation(self) -> np.ndarray | None:
        """|p_hat - p_av|(t), the distance between the ESC centre and the averaged model."""
        return None if self.p_av is None else norms(self.p_hat - self.p_av)

    def columns(self) -> dict[str, np.ndarray]:
        """The CSV columns, in order."""
        axes = "xyz"[: self.q.shape[1]]
        cols = {"t": self.t}
        cols.update({a: self.q[:, i] for i, a in enumerate(axes)})
        cols.update({f"p{a}": self.p_hat[:, i] for i, a in enumerate(axes)})
        cols.update({"phi": self.phi, "e": self.e})
        cols.update({f"s{a}": self.source[:, i] for i, a in enumerate(axes)})
        cols["error"] = self.error
        if self.p_av is not None:
            cols.update({f"p{a}_av": self.p_av[:, i] for i, a in enumerate(axes)})
            cols["deviation"] = self.deviation
        if self.pose is not None:
            cols["heading"] = self.pose[:, 2]
            for i in range(self.wheel_speeds.shape[1]):
                cols[f"wheel_{i + 1}"] = self.wheel_speeds[:, i]
        if self.attitude is not None:
            cols.update({a: self.attitude[:, i] for i, a in enumerate(("roll", "pitch", "yaw"))})
        return cols


def map_versions(result) -> list[tuple[float, object]]:
    """(time, ObstacleMap) from the start through every map update."""
    out = [(0.0, result.scenario.make_obstacle_map())]
    if result.map_state is not None:
        out += [(float(r["time_s"]), m) for r, m in zip(result.map_state.log, result.map_state.history)]
    return out


def map_at(versions: list, t: float):
    """The map of ``versions`` (``map_versions``) in force at time t."""
    current = versions[0][1]
    for t_v, m in versions:
        if t_v <= t:
            current = m
    return current


def _map_summary(result: Result) -> dict:
    m = result.final_map
    out = {"k": float(m.k), "obstacles": [o.describe() for o in m.obstacles]}
    if result.map_state is not None:
        out["discoveries"] = [dict(r) for r in result.map_state.log]
        out["discovered_obstacles"] = [int(i) for i in result.map_state.discovered]
    return out


def _clearance(result: Result):
    """(clearance at each sample, its minimum per shape): the footprint's for a wheeled robot, else q's."""
    world = result.scenario.make_world()
    if result.pose is not None:  # a wheeled robot: its real footprint against the real obstacles
        x, y, th = result.pose.T
        shapes = result.scenario.make_footprint().clearances(world, x, y, th)
        return np.min(np.vstack(list(shapes.values())), axis=0), {k: float(np.min(v)) for k, v in shapes.items()}
    return world.clearance(*result.q.T), world.clearances(*result.q.T)


def limit_tolerance(scenario) -> float:
    """The relative tolerance of the limit checks at the logged samples: 1e-9, or under error control the
    integrator's own accuracy (a first-order wheel lag riding a saturated command passes its limit by the
    integration error, not by its equation: w' = (w_cmd - w) / tau < 0 above |w_cmd| <= w_max)."""
    s = scenario.simulator
    return max(1e-9, float(s.accuracy)) if s.use_error_control else 1e-9


def _robot_summary(result: Result) -> dict:
    sc = result.scenario
    g = sc.make_geometry()
    vx, vy = g.world_velocity(result.wheel_speeds, result.pose[:, 2])
    w_max = float(np.max(np.abs(result.wheel_speeds)))
    v_norm = float(np.max(np.hypot(vx, vy)))
    v_axes = float(max(np.max(np.abs(vx)), np.max(np.abs(vy))))
    v_peak = v_norm if g.limit_kind == "norm" else v_axes
    turn = float(np.max(np.abs(np.asarray(result.wheel_speeds) @ g.W_plus[2])))
    tol = limit_tolerance(sc)
    within = w_max <= g.max_wheel_speed * (1 + tol) and v_peak <= g.linear_limit * (1 + max(tol, 1e-6))
    if g.turn_limit is not None:
        within = within and turn <= g.turn_limit * (1 + max(tol, 1e-6))
    return {
        "model": sc.robot.name,
        "footprint": sc.make_footprint().describe(),
        "max_wheel_speed_rad_s": w_max,
        "wheel_speed_limit_rad_s": g.max_wheel_speed,
        "max_speed_m_s": v_norm,
        "max_axis_speed_m_s": v_axes,
        "linear_limit_m_s": g.linear_limit,
        "linear_limit_kind": g.limit_kind,
        "max_turn_rate_rad_s": turn,
        "turn_rate_limit_rad_s": g.turn_limit,
        "limits_respected": bool(within),
        "limits_tolerance_rel": tol,
        "anti_windup": sc.robot.anti_windup,
    }


def _averaged_summary(result: Result) -> dict:
    dev = result.deviation
    j = int(np.argmax(dev))
    return {"max_deviation_m": float(dev[j]), "max_deviation_time_s": float(result.t[j]),
            "final_p_av": [float(v) for v in result.p_av[-1]], "epsilon": result.scenario.epsilon}


def _tracking_summary(result: Result) -> dict:
    every = max(1, int(round(1.0 / result.scenario.log_period)))
    return {"t_s": [float(v) for v in result.t[::every]], "error_m": [float(v) for v in result.error[::every]]}


def summarize(result: Result) -> dict:
    """The run's summary (what ``summary.json`` holds).

    Args:
        result: a Result with its arrays filled in.
    Returns:
        A dict of plain data: status, reached, errors, clearances, the map, and sections for wheeled
        robots, the averaged model and a moving source. For a loop that converges to a ring about the
        source (``sim.ring``) the section ``ring`` holds its predicted and measured radius, and reached
        means on the ring (the axle's distance within ``ring.RING_TOLERANCE`` of the predicted radius
        over the last fifth of the run), the time to reach the time from which it stays so.
    """
    sc = result.scenario
    err = result.error
    clearance, per_shape = _clearance(result)
    i_min = int(np.argmin(clearance))
    least, least_time = float(clearance[i_min]), float(result.t[i_min])
    certified = result.clearance
    if certified is not None:  # between the samples too (model.certified_clearance)
        per_shape = {name: float(v) for name, v in zip(per_shape, certified.minimum)}
        row = int(np.argmin(certified.minimum))
        least, least_time = float(certified.minimum[row]), float(certified.argmin[row])
    stop = result.stop
    status = "completed" if stop is None else ("left_workspace" if "wall" in stop["message"] else "collided")
    summary = {
        "scenario": sc.name,
        "status": status,
        "stop_time_s": None if stop is None else stop["time_s"],
        "stop_position": None if stop is None else [float(v) for v in result.q[-1]],
        "reached": bool(stop is None and err[-1] <= sc.goal_tolerance),
        "goal_tolerance_m": sc.goal_tolerance,
        "final_error_m": float(err[-1]),
        "time_to_reach_s": time_to_reach(result.t, err, sc.goal_tolerance),
        "min_clearance_m": least,
        "min_clearance_time_s": least_time,
        "min_clearance_by_shape_m": per_shape,
        "min_clearance_certified": certified is not None,
        "collided": bool(stop is not None or least <= 0.0),
        "final_p_hat": [float(v) for v in result.p_hat[-1]],
        "final_q": [float(v) for v in result.q[-1]],
        "final_source": [float(v) for v in result.source[-1]],
        "epsilon": sc.epsilon,
        "theorem_assumptions": sc.assumption_report(),
        "map": _map_summary(result),
    }
    if result.wheel_speeds is not None:
        summary["robot"] = _robot_summary(result)
    if result.pose is not None and has_ring(sc):  # reached: on the ring, not at the source
        summary["ring"] = ring_summary(result)
        summary["reached"] = bool(stop is None and summary["ring"]["on_ring"])
        summary["time_to_reach_s"] = summary["ring"]["time_to_ring_s"]
    if result.p_av is not None:
        summary["averaged_model"] = _averaged_summary(result)
    if not sc.make_source_field().is_static:
        summary["tracking_error"] = _tracking_summary(result)
    return summary

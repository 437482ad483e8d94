"""The kinematics and limits of a holonomic wheeled base (mecanum or omniwheel).

Wheel speeds w = W (v_bx, v_by, Omega) for the body twist, and the twist of given wheel speeds by the
pseudo-inverse W^+. The linear limit is either on the norm of the velocity (``limit_kind`` "norm") or on
each world axis ("axes"). A differential drive (``model.unicycle``) is the case of two wheels whose W has
no lateral column: W^+ gives it no lateral velocity.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

__all__ = ["WheelGeometry"]


@dataclasses.dataclass(frozen=True)
class WheelGeometry:
    """Kinematics and limits of a holonomic base: wheel speeds = ``inverse`` @ (v_bx, v_by, Omega)."""

    name: str
    wheel_radius: float
    inverse: tuple  # n x 3, as nested tuples
    max_wheel_speed: float  # rad/s
    linear_limit: float  # m/s
    limit_kind: str  # "norm" or "axes"
    time_constant: float  # s, first-order wheel-speed response
    heading_gain: float  # 1/s
    turn_limit: float | None = None  # rad/s, a limit of |Omega| of its own (the differential drive's), or None

    @property
    def n_wheels(self) -> int:
        return len(self.inverse)

    @property
    def W(self) -> np.ndarray:
        return np.array(self.inverse, dtype=float)

    @property
    def W_plus(self) -> np.ndarray:
        return np.linalg.pinv(self.W)

    def wheel_speeds(self, twist) -> np.ndarray:
        """Inverse kinematics: wheel speeds for a body twist (v_bx, v_by, Omega)."""
        return self.W @ np.asarray(twist, dtype=float)

    def twist(self, wheel_speeds) -> np.ndarray:
        """Forward kinematics: the body twist of the given wheel speeds."""
        return self.W_plus @ np.asarray(wheel_speeds, dtype=float)

    def world_velocity(self, wheel_speeds, heading):
        """(v_x, v_y) in the world frame for wheel speeds (N x n) at headings (N,)."""
        tw = np.asarray(wheel_speeds, dtype=float) @ self.W_plus.T
        c, s = np.cos(heading), np.sin(heading)
        return c * tw[:, 0] - s * tw[:, 1], s * tw[:, 0] + c * tw[:, 1]

    def speed_limits(self) -> tuple[float, float]:
        """(the largest speed |(v_x, v_y)| [m/s], the largest turn rate |Omega| [rad/s]) the base can reach
        with every wheel within the limit: over the corners of the box |w_i| <= w_max, which the twist
        W^+ w maps to the corners of the polytope of reachable twists, where a norm is largest."""
        corners = np.array(list(itertools.product((-1.0, 1.0), repeat=self.n_wheels))) * self.max_wheel_speed
        twists = corners @ self.W_plus.T
        return float(np.max(np.hypot(twists[:, 0], twists[:, 1]))), float(np.max(np.abs(twists[:, 2])))

"""The source and the scalar potential it induces (the paper's Eq. (J)), in R^n (n = 2 or 3, the length of
``q`` and of the position):

f0(p, t) = sum_i q_i (p_i - p_s,i(t))^2,   grad f0 = (2 q_i (p_i - p_s,i(t)))_i,

in the plane q_x (x - x_s)^2 + q_y (y - y_s)^2. A point is given by its n coordinates (``f0(*p, t=t)``).

The source p_s(t) stays at ``position`` until ``start_time``, then moves along the polyline through
``waypoints`` at constant ``speed`` and stops at the last waypoint (the paper's moving run: static for 10 s,
then 0.2 m/s, stopping at (-0.47, 0.38)). With no waypoints the source is static.

The position is a closed form in the arc length s(t) = clamp(speed (t - start_time), 0, L) built from
min/max only, so it is scalar-generic (float, numpy arrays, AutoDiffXd, Expression).

With a ``measurement`` (a field of ``model.source_fields``: Gaussian, inverse square, log-distance RSSI)
the agent measures y(p) instead and f0 = g(y(p)) is its transform; ``q`` is then f0's weights near the
source (f0 ~ sum_i q_i d_i^2 there, what the averaged and linearized analyses read). Without one (None)
f0 is the quadratic above, y = f0.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .scalar import clamp
from .shapes import distance
from .source_fields import QuadraticField

__all__ = ["SourceField"]


@dataclasses.dataclass(frozen=True)
class SourceField:
    """A quadratic potential centred on a static or moving source."""

    q: tuple
    position: tuple
    waypoints: tuple = ()
    speed: float = 0.0
    start_time: float = 0.0
    measurement: object = None  # a model.source_fields field; None: the quadratic of q (y = f0)

    @property
    def dimension(self) -> int:
        return len(self.position)

    @property
    def is_static(self) -> bool:
        """No waypoints, no speed, or a path of length 0 (every waypoint at the start)."""
        return not self.waypoints or self.speed == 0.0 or not self._segments

    @property
    def final_position(self) -> tuple[float, float]:
        return tuple(self.waypoints[-1]) if not self.is_static else tuple(self.position)

    @functools.cached_property
    def _segments(self):
        """(arc length at its start, length, a, b) of each segment of positive length, computed once."""
        pts = [tuple(self.position)] + [tuple(w) for w in self.waypoints]
        segs = []
        s0 = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            length = distance(b, a)
            if length > 0.0:
                segs.append((s0, length, a, b))
                s0 += length
        return segs

    @property
    def path_length(self) -> float:
        return sum(seg[1] for seg in self._segments)

    def arrival_time(self) -> float:
        """Time at which the source reaches its last waypoint (start_time for a static source)."""
        if self.is_static:
            return self.start_time
        return self.start_time + self.path_length / self.speed

    def source_position(self, t):
        """p_s(t), scalar-generic in t (n coordinates)."""
        if self.is_static:
            return tuple(self.position)
        s = self.speed * (t - self.start_time)
        out = list(self.position)
        for s0, length, a, b in self._segments:
            frac = clamp((s - s0) / length, 0.0, 1.0)
            for i in range(len(out)):
                out[i] = out[i] + (b[i] - a[i]) * frac
        return tuple(out)

    def goal_position(self, t) -> tuple:
        """Where f0 = 0 when the source stands at p_s(t): p_s itself, or (a plume) its peak, ``goal_offset``
        downwind of it (float)."""
        source = tuple(float(v) for v in self.source_position(t))
        if self.measurement is None:
            return source
        return tuple(a + b for a, b in zip(source, self.measurement.goal_offset(len(source))))

    def breakpoints(self) -> tuple[np.ndarray, np.ndarray]:
        """(times (m,), positions (m, n)): p_s(t) is the linear interpolation of these, held before the
        first and after the last (a static source: one point)."""
        if self.is_static:
            return np.array([self.start_time]), np.array([self.position], dtype=float)
        times, points = [self.start_time], [tuple(self.position)]
        for s0, length, a, b in self._segments:
            times.append(self.start_time + (s0 + length) / self.speed)
            points.append(tuple(b))
        return np.array(times), np.array(points, dtype=float)

    def _check(self, p) -> None:
        if len(p) != len(self.position):
            raise ValueError(f"a point of {len(p)} coordinates for a source in R^{len(self.position)} "
                             "(give the time as t=...)")

    def f0(self, *p, t=0.0):
        """f0(p, t) = sum_i q_i (p_i - p_s,i(t))^2 at the point of coordinates ``p``, scalar-generic."""
        return self.f0_from(*p, source=self.source_position(t))

    def grad_f0(self, *p, t=0.0):
        """grad f0 = (2 q_i (p_i - p_s,i(t)))_i, scalar-generic."""
        return self.grad_f0_from(*p, source=self.source_position(t))

    @property
    def transforms(self) -> bool:
        """Whether f0 is a transform g(y) of another measurement y (not the quadratic, y = f0)."""
        return self.measurement is not None and not self.measurement.identity

    @functools.cached_property
    def _field(self):
        """The measurement; without one, the quadratic of q (y = f0)."""
        return QuadraticField(tuple(self.q)) if self.measurement is None else self.measurement

    def _offset(self, p, source) -> tuple:
        """p - source, once the point is checked."""
        self._check(p)
        return tuple(pi - si for pi, si in zip(p, source))

    def measured_f0_from(self, *p, source, noise=None):
        """f0 = g(y(p) + noise) with the source at ``source``: the noise (None: none) is additive on the
        measured y, in its units, before the agent's transform (for the quadratic, on f0 = y)."""
        return self._field.f0(p, self._offset(p, source), noise)

    def measured_f0(self, *p, t=0.0, noise=None):
        """``measured_f0_from`` with the source at p_s(t)."""
        return self.measured_f0_from(*p, source=self.source_position(t), noise=noise)

    def f0_of(self, y):
        """The agent's f0 = max(g(y), 0) of a measurement y (a sensor's output; y itself for the quadratic)."""
        if self.measurement is None or self.measurement.identity:
            return y
        return self.measurement.f0_of(y)

    def measure_from(self, *p, source):
        """y(p), what the sensor reads before the transform (f0 itself for the quadratic)."""
        return self._field.measure(p, self._offset(p, source))

    def f0_from(self, *p, source):
        """f0 with the source at ``source`` (n coordinates), scalar-generic."""
        return self._field.f0(p, self._offset(p, source))

    def grad_f0_from(self, *p, source):
        """grad f0 with the source at ``source``, scalar-generic."""
        return tuple(self._field.grad_f0(p, self._offset(p, source)))

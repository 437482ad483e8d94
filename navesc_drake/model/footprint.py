"""The robot's real footprint, for clearance and collision checks against the real obstacles.

Three variants, each a YAML type of its own (``!Point {}``, ``!Circle {radius}``, ``!Rectangle {length,
width}``), all offering ``clearance_to`` (poses as arrays), ``clearance_at`` (one pose in floats, for a
witness function), ``outline`` and ``describe``:

* Point (the particle): the signed distance of q itself;
* Circle of radius r: signed distance of the centre minus r;
* Rectangle length x width, centred on the robot and turned by its heading: each shape's own
  ``rectangle_clearance`` (exact: in closed form for discs and the wall, by golden sections of the
  convex signed distance along each edge for ellipses).
"""


import dataclasses

import numpy as np

__all__ = ["Circle", "Footprint", "Point", "Rectangle", "clearance_rows_of"]


def _place(points: np.ndarray, x, y, theta) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([x + c * points[:, 0] - s * points[:, 1], y + s * points[:, 0] + c * points[:, 1]])


def clearance_rows_of(footprint, world, P, heading=None) -> np.ndarray:
    """(1 + obstacles, m): the footprint's clearance to the wall and to each obstacle at the positions P
    (m, n), with the heading (m,) in the plane. In space the footprint is a point or a ball (no heading):
    each shape's signed distance less its radius."""
    P = np.asarray(P, dtype=float)
    if P.shape[1] == 2:
        return footprint.clearance_rows(world, P[:, 0], P[:, 1], np.zeros(len(P)) if heading is None else heading)
    if footprint.turn_radius > 0:
        raise ValueError(f"a {type(footprint).__name__} footprint is planar; in space a robot is a point or a circle")
    shapes = (world.workspace,) + tuple(world.obstacles)
    return np.array([np.asarray(s.signed_distance(*P.T), dtype=float).reshape(len(P)) - footprint.radius
                     for s in shapes])


def _arrays(*values):
    return tuple(np.atleast_1d(np.asarray(v, dtype=float)) for v in values)


class _Clearances:
    """What every footprint computes from its ``clearance_to`` (a mixin, not a variant: the YAML union
    matches variants by type, so they must not inherit from each other)."""

    radius = 0.0
    turn_radius = 0.0  # how far a clearance moves per radian of heading: the farthest point's distance
    # from the centre, for a footprint whose clearance depends on the heading (0 where it does not)

    def clearance_to(self, shape, x, y, theta) -> np.ndarray:
        x, y, theta = _arrays(x, y, theta)
        return np.asarray(shape.signed_distance(x, y)) - self.radius

    def clearance_at(self, shape, x: float, y: float, theta: float) -> float:
        return shape.distance_at(x, y) - self.radius

    def clearances(self, world, x, y, theta) -> dict[str, np.ndarray]:
        """The clearance to the wall and to each obstacle of ``world``, at each pose."""
        out = {"wall": self.clearance_to(world.workspace, x, y, theta)}
        for i, o in enumerate(world.obstacles):
            out[f"obstacle_{i}"] = self.clearance_to(o, x, y, theta)
        return out

    def clearance_rows(self, world, x, y, theta) -> np.ndarray:
        """(1 + obstacles, m): the clearances of ``clearances`` as rows, the wall first."""
        x, y, theta = _arrays(x, y, theta)
        return np.array([np.broadcast_to(v, x.shape) for v in self.clearances(world, x, y, theta).values()])

    def clearance(self, world, x, y, theta) -> np.ndarray:
        return np.min(np.vstack(list(self.clearances(world, x, y, theta).values())), axis=0)


@dataclasses.dataclass
class Point(_Clearances):
    """No extent: the clearance is the position's own signed distance."""

    radius = 0.0  # a point is a circle of radius 0 for every clearance

    def outline(self, x, y, theta, n: int = 60) -> np.ndarray:
        return _place(np.zeros((1, 2)), x, y, theta)

    def describe(self) -> dict:
        return {"shape": "point"}


@dataclasses.dataclass
class Circle(_Clearances):
    """A disc of ``radius`` [m] about the robot's centre."""

    radius: float = 0.2

    def outline(self, x, y, theta, n: int = 60) -> np.ndarray:
        s = np.linspace(0, 2 * np.pi, n)
        return _place(self.radius * np.column_stack([np.cos(s), np.sin(s)]), x, y, theta)

    def describe(self) -> dict:
        return {"shape": "circle", "radius": self.radius}


@dataclasses.dataclass
class Rectangle(_Clearances):
    """A ``length`` x ``width`` [m] rectangle about the robot's centre, its length along the heading."""

    length: float = 1.0
    width: float = 0.5

    @property
    def turn_radius(self) -> float:
        """The half-diagonal: a corner moves that far per radian of heading."""
        return float(np.hypot(self.length / 2, self.width / 2))

    def outline(self, x, y, theta, n: int = 60) -> np.ndarray:
        hl, hw = self.length / 2, self.width / 2
        return _place(np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw], [hl, hw]]), x, y, theta)

    def clearance_to(self, shape, x, y, theta) -> np.ndarray:
        x, y, theta = _arrays(x, y, theta)
        return shape.rectangle_clearance(x, y, theta, self.length / 2, self.width / 2)

    def clearance_at(self, shape, x: float, y: float, theta: float) -> float:
        return shape.rectangle_clearance_at(x, y, theta, self.length / 2, self.width / 2)

    def describe(self) -> dict:
        return {"shape": "rectangle", "length": self.length, "width": self.width}


Footprint = Point | Circle | Rectangle

"""Obstacle shapes as YAML variants: in the plane ``!Disc {center, radius, known}`` and ``!Ellipse {center,
semi_axes, angle_deg, known}`` (an untagged entry is a Disc); in space ``!Sphere {center, radius, known}`` and
``!Ellipsoid {center, semi_axes, rpy_deg, known}``. The centre and the size are required; a shape is
known to the agent unless ``known: false``. Each spec builds its ``model`` shape; a new shape is a
model class and a spec (or one class that is both) registered with ``config.variants.register_variant``."""


import dataclasses
import math
import typing

from ..model.disc import DiscObstacle
from ..model.ellipse import EllipseObstacle
from ..model.ellipsoid import EllipsoidObstacle
from .rules import FINITE, Rules, each, rule

__all__ = ["Disc", "Ellipse", "Ellipsoid", "ObstacleSpec", "Sphere", "spec_of"]


_SIZE = rule(lambda a: math.isfinite(a) and 1e-6 <= a <= 1e4, "must be from 1e-6 to 1e4 m, got {v:g}")


@dataclasses.dataclass
class _Ball(Rules):
    """What the disc and the sphere share (a base, not a variant): beta_i = |p - center|^2 - radius^2."""

    REQUIRED = ("center", "radius")  # a YAML entry must give them (the defaults serve Python only)
    center: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])
    radius: float = 0.25
    known: bool = True
    RULES = ((("radius",), _SIZE),)  # the centre is checked by the caller

    def build(self) -> DiscObstacle:
        """The model shape this spec describes (a disc, or a ball in R^3)."""
        return DiscObstacle(tuple(self.center), self.radius, self.known)


@dataclasses.dataclass
class Disc(_Ball):
    """A disc obstacle, beta_i = |p - center|^2 - radius^2. ``known``: in the agent's map from the start."""

    DIMENSION = 2


@dataclasses.dataclass
class Ellipse(Rules):
    """An ellipse obstacle, beta_i = (p - c)^T A (p - c) - 1, semi-axes [a, b] rotated by ``angle_deg``."""

    REQUIRED = ("center", "semi_axes")
    DIMENSION = 2
    center: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])
    semi_axes: list[float] = dataclasses.field(default_factory=lambda: [0.3, 0.2])
    angle_deg: float = 0.0
    known: bool = True
    RULES = ((("semi_axes",), each(_SIZE)), (("angle_deg",), FINITE))

    def build(self) -> EllipseObstacle:
        """The model shape this spec describes."""
        return EllipseObstacle(tuple(self.center), tuple(self.semi_axes), math.radians(self.angle_deg), self.known)

    def problems(self) -> list[tuple[str, str]]:
        if len(self.semi_axes) != 2:
            return [("semi_axes", f"expected 2 numbers [a, b], got {len(self.semi_axes)}")]
        return super().problems()


@dataclasses.dataclass
class Sphere(_Ball):
    """A sphere obstacle in space, beta_i = |p - center|^2 - radius^2. ``known``: in the agent's map from
    the start."""

    DIMENSION = 3
    center: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclasses.dataclass
class Ellipsoid(Rules):
    """An ellipsoid obstacle in space, beta_i = (p - c)^T A (p - c) - 1, semi-axes [a, b, c] along its body
    axes, turned by ``rpy_deg`` (roll, pitch, yaw [deg]: R = Rz(yaw) Ry(pitch) Rx(roll))."""

    REQUIRED = ("center", "semi_axes")
    DIMENSION = 3
    center: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])
    semi_axes: list[float] = dataclasses.field(default_factory=lambda: [0.3, 0.2, 0.2])
    rpy_deg: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])
    known: bool = True
    RULES = ((("semi_axes",), each(_SIZE)),
             (("rpy_deg",), rule(lambda v: all(map(math.isfinite, v)), "must be finite")))

    def build(self) -> EllipsoidObstacle:
        """The model shape this spec describes."""
        return EllipsoidObstacle(tuple(self.center), tuple(self.semi_axes),
                                 tuple(math.radians(a) for a in self.rpy_deg), self.known)

    def problems(self) -> list[tuple[str, str]]:
        if len(self.semi_axes) != 3:
            return [("semi_axes", f"expected 3 numbers [a, b, c], got {len(self.semi_axes)}")]
        if len(self.rpy_deg) != 3:
            return [("rpy_deg", f"expected 3 angles [roll, pitch, yaw], got {len(self.rpy_deg)}")]
        return super().problems()


ObstacleSpec = typing.Union[Disc, Ellipse, Sphere, Ellipsoid]


_SPEC_OF = {  # model shape -> its spec, known to the agent
    DiscObstacle: lambda o: (Disc if o.dimension == 2 else Sphere)(list(o.center), float(o.radius), True),
    EllipseObstacle: lambda o: Ellipse(list(o.center), list(o.semi_axes), math.degrees(o.angle), True),
    EllipsoidObstacle: lambda o: Ellipsoid(list(o.center), list(o.semi_axes), [math.degrees(a) for a in o.rpy], True),
}


def spec_of(shape) -> ObstacleSpec:
    """The spec of a model obstacle (e.g. one an online map holds), marked known; TypeError for a shape
    with no spec."""
    try:
        return _SPEC_OF[type(shape)](shape)
    except KeyError:
        raise TypeError(f"no obstacle spec for {type(shape).__name__}") from None

"""How unknown obstacles are discovered: one type per detection model, each a YAML variant of
``detection`` (``!NoDetection {}``, ``!Proximity {range}``, ``!Lidar {...}``). Plain data; the
ObstacleDetector system reads it."""


import dataclasses

__all__ = ["Detection", "Lidar", "LIDAR_FITS", "NoDetection", "Proximity"]

LIDAR_FITS = ("auto", "circle", "ellipse")


@dataclasses.dataclass
class NoDetection:
    """Nothing is discovered: the agent's map stays the known obstacles."""

    name = "none"


@dataclasses.dataclass
class Proximity:
    """Obstacle i is discovered exactly when the robot comes within ``range`` [m] of its boundary."""

    name = "proximity"
    range: float = 0.5


@dataclasses.dataclass
class Lidar:
    """A 2-D range scanner ray-cast against the true obstacles; hits clustered and fitted.

    ``fit``: circle, ellipse, or auto (the ellipse when its fitted axes differ by more than 5 %).
    """

    name = "lidar"
    beams: int = 180
    max_range: float = 1.5
    rate: float = 10.0  # scans per second
    noise_std: float = 0.0  # range noise [m]
    seed: int = 0
    min_hits: int = 8  # hits on an obstacle before it is mapped
    fit: str = "auto"


Detection = NoDetection | Proximity | Lidar

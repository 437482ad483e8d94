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
    """A range scanner ray-cast against the true obstacles; hits clustered and fitted by the map rule of
    ``model.lidar_map`` (one entry per obstacle, phantom fits refused). In the plane ``beams`` rays 2 pi /
    beams apart; in space the Fibonacci sphere of ``beams`` directions, and every fit a sphere (``fit``
    auto or circle).

    ``fit``: circle; ellipse (the ellipse fit where it explains the hits better than a circle by more than
    chance and the hits determine it, else the circle); or auto (as ellipse, and the circle when the
    ellipse's semi-axes differ by less than 5 %). ``min_hits``: hits a cluster needs before its fit may
    enter the map (and at least one more than the fit's parameters: 4 for a circle, 6 for an ellipse).
    ``noise_std``: also what the map rule takes the range noise to be.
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

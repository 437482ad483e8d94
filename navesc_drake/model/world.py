"""The true environment: a workspace and the convex obstacles in it, known to the agent or not."""

from __future__ import annotations

import dataclasses

import numpy as np

from .disc import DiscWorkspace
from .shapes import ConvexShape

__all__ = ["World"]


@dataclasses.dataclass(frozen=True)
class World:
    """The workspace and every obstacle in it (known or not)."""

    workspace: DiscWorkspace
    obstacles: tuple[ConvexShape, ...] = ()

    def known_obstacles(self) -> tuple[ConvexShape, ...]:
        """The obstacles the agent knows from the start (the paper's initial K)."""
        return tuple(o for o in self.obstacles if o.known)

    @property
    def dimension(self) -> int:
        return len(self.workspace.center)

    def clearance(self, *p) -> np.ndarray:
        """Smallest signed distance from the points of coordinates p to the wall and to every real obstacle."""
        d = self.workspace.signed_distance(*p)
        for o in self.obstacles:
            d = np.minimum(d, o.signed_distance(*p))
        return d

    def clearances(self, *p) -> dict[str, float]:
        """Minimum over the points of the distance to the wall and to each obstacle (for reports)."""
        out = {"wall": float(np.min(self.workspace.signed_distance(*p)))}
        for i, o in enumerate(self.obstacles):
            out[f"obstacle_{i}"] = float(np.min(o.signed_distance(*p)))
        return out

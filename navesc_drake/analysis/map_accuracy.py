"""How an online map compares with the true world: entries, obstacles matched, duplicates, phantoms.

Each map entry beyond the initial (known) ones, with the inflation taken off, is *matched* to the true
unknown obstacle that contains its centre or, if none does, to the one nearest to its centre among those
whose centre it contains (a circle standing in for a thin ellipse may be centred just off it), if its
size (mean semi-axis: the radius of a disc) lies within a factor ``SIZE_FACTOR`` of that obstacle's;
else to none. The true obstacles are disjoint, so at most one contains the entry's centre. Then, entries
in map order:

* matched: the number of distinct true obstacles some entry matches;
* duplicate: an entry matched to an obstacle that an earlier entry already matched;
* phantom: an entry matched to no obstacle.

entries = matched + duplicates + phantoms. Uses the true world: an evaluation, not something the agent
knows.
"""

from __future__ import annotations

import math

__all__ = ["SIZE_FACTOR", "entry_match", "map_accuracy"]

SIZE_FACTOR = 2.0  # our choice: an entry half or twice the obstacle's size is still that obstacle's


def _mean_semi_axis(shape) -> float:
    return 0.5 * (shape.bounding_radius + shape.inradius)


def entry_match(entry, obstacles) -> int | None:
    """The index (into ``obstacles``) of the obstacle that ``entry`` (not inflated) matches, or None."""
    inside = [i for i, o in enumerate(obstacles) if float(o.signed_distance(*entry.center)) < 0.0]
    if not inside:
        holds = [i for i, o in enumerate(obstacles) if float(entry.signed_distance(*o.center)) < 0.0]
        inside = sorted(holds, key=lambda i: math.dist(obstacles[i].center, entry.center))[:1]
    if not inside:
        return None
    ratio = _mean_semi_axis(entry) / _mean_semi_axis(obstacles[inside[0]])
    return inside[0] if 1.0 / SIZE_FACTOR <= ratio <= SIZE_FACTOR else None


def map_accuracy(world, obstacle_map, n_initial: int, inflation: float) -> dict:
    """Entries, true (unknown) obstacles, matched, duplicates and phantoms of ``obstacle_map``.

    Args:
        world: the true World.
        obstacle_map: the agent's ObstacleMap (its first ``n_initial`` obstacles are the known ones).
        n_initial: how many of the map's obstacles were known from the start.
        inflation: the margin every discovered entry carries [m].
    Returns:
        {"entries", "obstacles", "matched", "duplicates", "phantoms"} (integers).
    """
    unknown = [o for o in world.obstacles if not o.known]
    seen: set[int] = set()
    duplicates = phantoms = 0
    for entry in obstacle_map.obstacles[n_initial:]:
        i = entry_match(entry.inflated(-inflation), unknown)
        if i is None:
            phantoms += 1
        elif i in seen:
            duplicates += 1
        else:
            seen.add(i)
    return {"entries": len(obstacle_map.obstacles) - n_initial, "obstacles": len(unknown),
            "matched": len(seen), "duplicates": duplicates, "phantoms": phantoms}

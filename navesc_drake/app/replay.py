"""A run replayed in Meshcat and saved as one self-contained HTML page (``navesc run NAME --html``).

Built from the logged Result, so it works for every implementation (compiled included). The plane of the
run is Meshcat's 2-D view (``Set2dRenderMode``: world x to the right, world z up, so a point (x, y) of the
run is drawn at (x, 0, y)). The page shows the wall and the true obstacles as outlines, the agent's map
filled (each entry appearing at its discovery, replaced when the lidar refits it), the lidar's hits, the
robot with its footprint and heading (about its pose: a unicycle's axle, its sensor ahead; a bar and a wedge at
the front), the ESC centre p_hat, the source (with the predicted ring about it, for a loop that converges to
one: the summary's ``ring``), and the trail of p_hat growing
behind it (the robot itself circles p_hat with the dither). The animation is Meshcat's recording (``StartRecording`` / ``PublishRecording``), sampled at
``fps`` frames per simulated second and played at real time; ``StaticHtml()`` inlines the viewer, so the
file opens offline.

A run in space is drawn in Meshcat's 3-D view: the wall a faint sphere, the true obstacles as spheres and
ellipsoids, the agent's map as its entries (translucent, each at its discovery), the robot, p_hat, the
source and p_hat's trail in space. The quadrotor (``!Quadrotor``, Drake's ``QuadrotorPlant``) is drawn as
its airframe, posed at each frame by its logged position and attitude (roll, pitch, yaw): a body, the two
arms of the plant's arm length through it along the body's x and y axes (the "+" layout of the plant's
thrust moments), a rotor disc at each arm's end and a nose on +x. Drake's own visual for it (the mesh of
``QuadrotorGeometry``) is not in the pip wheel (it is fetched from the network, as a ``drake_models``
package, when first used), so it cannot be inlined into a page that must open offline; the airframe is
built from Meshcat primitives instead, which the page holds in full.
"""

from __future__ import annotations

import logging

import numpy as np
from pydrake.geometry import Box, Cylinder, Ellipsoid, Meshcat, Rgba, Sphere
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from ..config.robots import Quadrotor
from ..model.footprint import Circle, Rectangle
from ..sim.result import map_versions

__all__ = ["QUADROTOR_PARTS", "quadrotor_arm_length", "replay_html"]

THIN = 0.002  # m: the thickness of the flat shapes, out of the plane
WALL = Rgba(0.1, 0.1, 0.1, 1.0)
TRUE_OBSTACLE = Rgba(0.35, 0.35, 0.35, 1.0)
MAPPED = Rgba(0.45, 0.45, 0.5, 0.55)
ROBOT = Rgba(0.85, 0.45, 0.1, 0.9)
CENTRE = Rgba(0.0, 0.0, 0.0, 1.0)
SOURCE = Rgba(0.1, 0.6, 0.2, 1.0)
TRAIL = Rgba(0.1, 0.1, 0.1, 1.0)
HITS = Rgba(0.8, 0.1, 0.1, 1.0)
FRONT = Rgba(0.2, 0.1, 0.0, 1.0)
RING = Rgba(0.8, 0.1, 0.1, 1.0)
ROOT = "run"  # every path of the scene; its transform puts the workspace's centre at Meshcat's origin
FLAT = RotationMatrix.MakeXRotation(np.pi / 2)  # a cylinder's axis (z) turned out of the plane (along y)


def _in_plane(points) -> np.ndarray:
    """(N, 2) points of the run as the (3, N) Meshcat vertices (x, 0, y)."""
    p = np.asarray(points, dtype=float)
    return np.vstack([p[:, 0], np.zeros(len(p)), p[:, 1]])


def _at(x: float, y: float, heading: float = 0.0) -> RigidTransform:
    """The pose of a flat object at (x, y) turned by ``heading`` in the plane (about world -y)."""
    return RigidTransform(RotationMatrix.MakeYRotation(-heading), [x, 0.0, y])


def _add_shape(meshcat: Meshcat, path: str, shape, rgba: Rgba) -> None:
    """A map entry (disc or ellipse, from its ``describe()``) as a filled flat object."""
    d = shape.describe()
    if "radius" in d:
        meshcat.SetObject(path, Cylinder(d["radius"], THIN), rgba)
        meshcat.SetTransform(path, RigidTransform(FLAT, [d["center"][0], 0.0, d["center"][1]]))
    else:
        a, b = d["semi_axes"]
        meshcat.SetObject(path, Ellipsoid(a, THIN, b), rgba)
        meshcat.SetTransform(path, _at(d["center"][0], d["center"][1], d["angle_rad"]))


def _static_scene(meshcat: Meshcat, result) -> None:
    world = result.scenario.make_world()
    meshcat.SetLine(f"{ROOT}/world/wall", _in_plane(world.workspace.outline()), 3.0, WALL)
    for i, o in enumerate(world.obstacles):
        meshcat.SetLine(f"{ROOT}/world/obstacle_{i}", _in_plane(o.outline()), 2.0, TRUE_OBSTACLE)


def _record_map(meshcat: Meshcat, result) -> None:
    """Each map entry appears at the update that adds it and is replaced when a refit changes it."""
    current: dict[int, tuple[str, object]] = {}
    count = 0
    for t, m in map_versions(result):
        for j, shape in enumerate(m.obstacles):
            if j in current and current[j][1] == shape:
                continue
            if j in current:
                meshcat.SetProperty(current[j][0], "visible", False, t)
            path = f"{ROOT}/map/entry_{j}_{count}"
            count += 1
            _add_shape(meshcat, path, shape, MAPPED)
            if t > 0.0:
                meshcat.SetProperty(path, "visible", False, 0.0)
            meshcat.SetProperty(path, "visible", True, t)
            current[j] = (path, shape)


def _record_hits(meshcat: Meshcat, result) -> None:
    """The lidar's hits at the end of the run (every cluster, thinned to 40 points), shown from the first
    lidar discovery on."""
    s = result.map_state
    clusters = [c.points for c in getattr(getattr(s, "clusters", None), "clusters", ())] if s is not None else ()
    first = {}
    for record in (s.log if s is not None else ()):
        first.setdefault(record["obstacle"], float(record["time_s"]))
    size = 0.006 * result.scenario.world.workspace.radius
    for c, hits in enumerate(clusters):
        path = f"{ROOT}/lidar/cluster_{c}"
        for i, p in enumerate(hits[:: max(1, len(hits) // 40)]):
            meshcat.SetObject(f"{path}/hit_{i}", Sphere(size), HITS)
            meshcat.SetTransform(f"{path}/hit_{i}", _at(p[0], p[1]))
        meshcat.SetProperty(path, "visible", False, 0.0)
        meshcat.SetProperty(path, "visible", True, min(first.values(), default=0.0))


def _robot(meshcat: Meshcat, result) -> None:
    footprint = result.scenario.make_footprint()
    scale = result.scenario.world.workspace.radius
    if isinstance(footprint, Rectangle):
        meshcat.SetObject(f"{ROOT}/robot/body", Box(footprint.length, THIN, footprint.width), ROBOT)
        nose = 0.5 * footprint.length
    elif isinstance(footprint, Circle):
        meshcat.SetObject(f"{ROOT}/robot/body", Cylinder(footprint.radius, THIN), ROBOT)
        meshcat.SetTransform(f"{ROOT}/robot/body", RigidTransform(FLAT, [0.0, 0.0, 0.0]))
        nose = footprint.radius
    else:
        meshcat.SetObject(f"{ROOT}/robot/body", Sphere(0.012 * scale), ROBOT)
        nose = 0.0
    if nose > 0:  # the heading: a short bar from the centre to the front, and a wedge at the front
        meshcat.SetObject(f"{ROOT}/robot/heading", Box(nose, 2 * THIN, 0.15 * nose), Rgba(0.2, 0.1, 0.0, 1.0))
        meshcat.SetTransform(f"{ROOT}/robot/heading", RigidTransform([0.5 * nose, -THIN, 0.0]))
        meshcat.SetTriangleMesh(f"{ROOT}/robot/front", _wedge(nose), np.array([[0], [1], [2]], dtype=np.int32),
                                FRONT)
    meshcat.SetObject(f"{ROOT}/p_hat", Sphere(0.01 * scale), CENTRE)
    meshcat.SetObject(f"{ROOT}/source", Sphere(0.015 * scale), SOURCE)
    radius = (result.summary or {}).get("ring", {}).get("predicted_radius_m")
    if radius is not None:  # the predicted ring, about the source (it moves with it)
        s = np.linspace(0.0, 2.0 * np.pi, 121)
        meshcat.SetLine(f"{ROOT}/source/ring", _in_plane(radius * np.column_stack([np.cos(s), np.sin(s)])),
                        2.0, RING)


def _wedge(nose: float) -> np.ndarray:
    """The front wedge's corners in the robot's frame (x ahead, z its left in the plane, in front of the
    disc along -y): its tip at the front, its base 0.6 nose wide half-way to it."""
    return np.array([[nose, 0.5 * nose, 0.5 * nose], [-3 * THIN] * 3, [0.0, 0.3 * nose, -0.3 * nose]])


def _frames(result, fps: float) -> np.ndarray:
    """Indices of the logged samples nearest to each frame time (at most ``fps`` per simulated second)."""
    t = result.t
    times = np.arange(t[0], t[-1] + 1e-12, 1.0 / fps)
    after = np.clip(np.searchsorted(t, times), 1, max(1, len(t) - 1))
    before = after - 1  # the sample just before each frame time, or the one at it (0.3 s is not 3 x 0.1 s)
    nearer = np.abs(t[before] - times) <= np.abs(t[np.minimum(after, len(t) - 1)] - times)
    return np.unique(np.where(nearer, before, np.minimum(after, len(t) - 1)))


def _record_motion(meshcat: Meshcat, result, fps: float, trail_segments: int, robot, at, vertices) -> None:
    """At each frame the robot at ``robot(i)`` (its logged sample i), p_hat and the source at ``at(point)``;
    then p_hat's trail in ``trail_segments`` pieces, each appearing when p_hat has drawn it (``vertices``: the
    (3, N) Meshcat vertices of (N, d) points)."""
    for i in _frames(result, fps):
        t = float(result.t[i])
        meshcat.SetTransform(f"{ROOT}/robot", robot(i), t)
        for name, p in (("p_hat", result.p_hat[i]), ("source", result.source[i])):
            meshcat.SetTransform(f"{ROOT}/{name}", at(p), t)
    edges = np.linspace(0, len(result.t) - 1, trail_segments + 1).astype(int)
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        path = f"{ROOT}/trail/segment_{k}"
        meshcat.SetLine(path, vertices(result.p_hat[a : b + 1]), 2.0, TRAIL)
        meshcat.SetProperty(path, "visible", False, 0.0)
        meshcat.SetProperty(path, "visible", True, float(result.t[b]))


def _record_plane_motion(meshcat: Meshcat, result, fps: float, trail_segments: int) -> None:
    heading = result.pose[:, 2] if result.pose is not None else np.zeros(len(result.t))
    centre = result.pose[:, :2] if result.pose is not None else result.q  # a unicycle's axle, behind its sensor q
    _record_motion(meshcat, result, fps, trail_segments, lambda i: _at(centre[i, 0], centre[i, 1], heading[i]),
                   lambda p: _at(p[0], p[1]), _in_plane)


SPACE_WALL = Rgba(0.3, 0.3, 0.35, 0.06)
AIRFRAME = Rgba(0.2, 0.2, 0.22, 1.0)
ROTOR = Rgba(0.85, 0.45, 0.1, 0.6)
NOSE = Rgba(0.8, 0.1, 0.1, 1.0)
QUADROTOR_PARTS = ("body", "arm_x", "arm_y", "rotor_0", "rotor_1", "rotor_2", "rotor_3", "nose")


def quadrotor_arm_length() -> float:
    """The arm length of Drake's ``QuadrotorPlant`` [m]: from the centre to each rotor's axis."""
    from pydrake.examples import QuadrotorPlant

    return float(QuadrotorPlant().length())


def _quadrotor(meshcat: Meshcat, path: str) -> None:
    """Drake's quadrotor as primitives in its body frame (x forward, z up), at the plant's arm length L:
    a body (0.8 L x 0.6 L x 0.3 L), two arms of 2 L along x and y, rotor discs of radius 0.4 L (our choice)
    at (L, 0), (0, L), (-L, 0), (0, -L), 0.15 L above the arms, and a nose at +x."""
    L = quadrotor_arm_length()
    meshcat.SetObject(f"{path}/body", Box(0.8 * L, 0.6 * L, 0.3 * L), AIRFRAME)
    meshcat.SetObject(f"{path}/arm_x", Box(2.0 * L, 0.1 * L, 0.08 * L), AIRFRAME)
    meshcat.SetObject(f"{path}/arm_y", Box(0.1 * L, 2.0 * L, 0.08 * L), AIRFRAME)
    for i, (x, y) in enumerate(((L, 0.0), (0.0, L), (-L, 0.0), (0.0, -L))):
        meshcat.SetObject(f"{path}/rotor_{i}", Cylinder(0.4 * L, 0.02 * L), ROTOR)
        meshcat.SetTransform(f"{path}/rotor_{i}", RigidTransform([x, y, 0.15 * L]))
    meshcat.SetObject(f"{path}/nose", Sphere(0.12 * L), NOSE)
    meshcat.SetTransform(f"{path}/nose", RigidTransform([0.45 * L, 0.0, 0.0]))

SPACE_MAPPED = Rgba(0.3, 0.4, 0.8, 0.35)


def _solid(meshcat: Meshcat, path: str, shape, rgba: Rgba) -> None:
    """A shape in space (a ball or an ellipsoid) as the Meshcat solid of its frame c + L u, |u| <= 1."""
    c, L = shape.frame()
    U, sigma, _ = np.linalg.svd(L)  # L = U diag(sigma) V^T, and L u over the unit ball is U diag(sigma) ball
    R = U if np.linalg.det(U) > 0 else U @ np.diag([1.0, 1.0, -1.0])
    meshcat.SetObject(path, Ellipsoid(*sigma), rgba)
    meshcat.SetTransform(path, RigidTransform(RotationMatrix(R), c))


def _space_scene(meshcat: Meshcat, result) -> None:
    """The static scene, the map's entries at their discoveries and the motion of a run in space."""
    world = result.scenario.make_world()
    ws = world.workspace
    meshcat.SetObject(f"{ROOT}/world/wall", Sphere(ws.radius), SPACE_WALL)
    for i, o in enumerate(world.obstacles):
        _solid(meshcat, f"{ROOT}/world/obstacle_{i}", o, TRUE_OBSTACLE)
    scale = ws.radius
    if isinstance(result.scenario.robot, Quadrotor):
        _quadrotor(meshcat, f"{ROOT}/robot")
    else:
        meshcat.SetObject(f"{ROOT}/robot/body", Sphere(0.012 * scale), ROBOT)
    meshcat.SetObject(f"{ROOT}/p_hat", Sphere(0.01 * scale), CENTRE)
    meshcat.SetObject(f"{ROOT}/source", Sphere(0.015 * scale), SOURCE)


def _record_space(meshcat: Meshcat, result, fps: float, trail_segments: int) -> None:
    drawn: list = []  # every entry once, at the update that adds it (proximity entries never change)
    for t, m in map_versions(result):
        for shape in m.obstacles:
            if any(shape == d for d in drawn):
                continue
            drawn.append(shape)
            path = f"{ROOT}/map/entry_{len(drawn) - 1}"
            _solid(meshcat, path, shape, SPACE_MAPPED)
            if t > 0.0:
                meshcat.SetProperty(path, "visible", False, 0.0)
            meshcat.SetProperty(path, "visible", True, t)
    attitude = result.attitude
    _record_motion(meshcat, result, fps, trail_segments, lambda i: RigidTransform(
        RotationMatrix() if attitude is None else RollPitchYaw(attitude[i]).ToRotationMatrix(), result.q[i]),
        RigidTransform, lambda points: points.T)


def replay_html(result, fps: float = 10.0, trail_segments: int = 150, meshcat: Meshcat | None = None) -> str:
    """The run as a self-contained Meshcat page.

    Args:
        result: a Result (any implementation).
        fps: recorded frames per simulated second (the file grows with it).
        trail_segments: pieces of p_hat's trail, each appearing when p_hat has drawn it.
        meshcat: a Meshcat to use (default: a new one on a free localhost port).
    Returns:
        The HTML text; it needs no network to open.
    """
    if meshcat is None:
        logging.getLogger("drake").setLevel(logging.WARNING)  # not the "listening at http://localhost" line
        meshcat = Meshcat()
    ws = result.scenario.world.workspace
    in_space = len(ws.center) == 3
    if in_space:
        meshcat.SetTransform(ROOT, RigidTransform(-np.asarray(ws.center, dtype=float)))
        _space_scene(meshcat, result)
    else:
        pad = 1.05 * ws.radius
        meshcat.Set2dRenderMode(RigidTransform([0.0, -1.0, 0.0]), -pad, pad, -pad, pad)
        meshcat.SetTransform(ROOT, RigidTransform([-ws.center[0], 0.0, -ws.center[1]]))
        _static_scene(meshcat, result)
        _robot(meshcat, result)
    meshcat.StartRecording(frames_per_second=fps, set_visualizations_while_recording=False)
    if in_space:
        _record_space(meshcat, result, fps, trail_segments)
    else:
        _record_map(meshcat, result)
        _record_hits(meshcat, result)
        _record_plane_motion(meshcat, result, fps, trail_segments)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    return meshcat.StaticHtml()

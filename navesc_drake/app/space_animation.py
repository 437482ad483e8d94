"""A run in space animated (``navesc run NAME --animate PATH.gif|.mp4`` for a world in space), with
matplotlib's mplot3d: the wall a faint wire sphere, the true obstacles (balls and ellipsoids) as shaded
solids (an unknown one reddish), the agent's map entries as translucent blue solids, each appearing at the
map update that adds it, the path of the ESC centre p_hat and of the robot so far, the robot (for the
quadrotor its airframe, posed by its logged attitude), the source and the start, under a camera that
turns slowly about the vertical (our choice: TURN_DEG over the animation), with the scenario's name,
the time and k in the title as the planar animation has them.

The figure is built once and only the moving artists are updated at each frame (no axes cleared), each
frame drawn once, which keeps a frame at about 0.15 s.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .plotting import figure_text
from ..sim.result import map_at, map_versions
from .replay import quadrotor_arm_length

__all__ = ["ELEVATION_DEG", "FRAMES", "FPS", "TURN_DEG", "SpaceAnimation"]

FRAMES = 96  # our choice: 8 s of GIF at FPS; quadrotor_known's 120 s animate in about 14 s (measured)
FPS = 12  # our choice: as the planar animation
TURN_DEG = 100.0  # our choice: the camera's turn about the vertical over the whole animation
ELEVATION_DEG = 24.0  # our choice: the camera's height above the horizontal
AZIMUTH_DEG = -60.0  # matplotlib's default azimuth, where the camera starts
ZOOM = 1.1  # our choice: the wall's sphere fills the picture, the axes' labels still in it
_U, _V = np.meshgrid(np.linspace(0, 2 * np.pi, 21), np.linspace(0, np.pi, 11))
UNIT_SPHERE = np.stack([np.cos(_U) * np.sin(_V), np.sin(_U) * np.sin(_V), np.cos(_V)], -1)  # (11, 21, 3)


def _surface(shape) -> np.ndarray:
    """Points (11, 21, 3) on the surface of a ball or an ellipsoid {c + L u : |u| <= 1}."""
    c, L = shape.frame()
    return UNIT_SPHERE @ np.asarray(L).T + np.asarray(c)


def _airframe(robot) -> list[np.ndarray] | None:
    """The quadrotor's airframe as polylines (m, 3) in its body frame (x forward, z up): the two arms of
    Drake's QuadrotorPlant's arm length L along x and y, and a rotor circle of radius 0.4 L (our choice)
    at each arm's end, (L, 0), (0, L), (-L, 0), (0, -L); None for any other robot."""
    from ..config.robots import Quadrotor

    if not isinstance(robot, Quadrotor):
        return None
    L = quadrotor_arm_length()
    s = np.linspace(0.0, 2.0 * np.pi, 13)
    ring = 0.4 * L * np.column_stack([np.cos(s), np.sin(s), np.zeros_like(s)])
    arms = [np.array([[-L, 0.0, 0.0], [L, 0.0, 0.0]]), np.array([[0.0, -L, 0.0], [0.0, L, 0.0]])]
    return arms + [ring + np.array(p) for p in ((L, 0.0, 0.0), (0.0, L, 0.0), (-L, 0.0, 0.0), (0.0, -L, 0.0))]


class SpaceAnimation:
    """The figure of a run in space and its artists; ``draw(i)`` shows the run at its logged sample ``i``.

    Args:
        result: a Result of a run in space.
        frames: frames of the animation, evenly spaced in simulated time.
        turn_deg: the camera's turn about the vertical from the first frame to the last.

    Attributes:
        fig, ax: the Figure and its 3-D Axes.
        samples: the logged sample index of each frame.
        artists: the moving artists by name: ``p_hat`` and ``q`` (the paths so far), ``robot`` (its
            position), ``airframe`` (the quadrotor's arms and rotors: a list, empty for another robot),
            ``source``, ``map`` (one solid per entry the map ever holds) and ``title``.
    """

    def __init__(self, result, frames: int = FRAMES, turn_deg: float = TURN_DEG):
        self.result, self.turn_deg = result, float(turn_deg)
        sc = result.scenario
        self.samples = np.unique(np.linspace(0, len(result.t) - 1, max(1, int(frames))).astype(int))
        self.versions = map_versions(result)
        self.fig = plt.figure(figsize=(6.0, 5.6), dpi=80)
        self.ax = self.fig.add_subplot(projection="3d", computed_zorder=False)
        self.fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.93)
        self.name, self.props = figure_text(sc.name)
        self.frame_shape = _airframe(sc.robot)
        self._static(sc.make_world())
        self.entries = self._map_entries()
        self._moving()

    # -- built once ----------------------------------------------------------------------------------
    def _static(self, world) -> None:
        """The wall (a faint wire sphere), the true obstacles, the start, the axes and the legend."""
        ax, ws = self.ax, world.workspace
        c, R = np.asarray(ws.center, dtype=float), float(ws.radius)
        W = UNIT_SPHERE * R + c
        ax.plot_wireframe(W[..., 0], W[..., 1], W[..., 2], color="0.55", lw=0.35, alpha=0.35, rstride=1, cstride=2)
        for o in world.obstacles:
            X = _surface(o)
            ax.plot_surface(X[..., 0], X[..., 1], X[..., 2], color="0.45" if o.known else "indianred",
                            shade=True, linewidth=0, edgecolor="none", antialiased=False, zorder=2)
        ax.plot(*self.result.scenario.start, "x", color="k", ms=7, mew=1.8, zorder=6)
        for i, set_lim in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
            set_lim(c[i] - R, c[i] + R)
        ax.set_box_aspect((1, 1, 1), zoom=ZOOM)
        for name, set_label in zip("xyz", (ax.set_xlabel, ax.set_ylabel, ax.set_zlabel)):
            set_label(f"{name} [m]", fontsize=8, labelpad=-6)
        ax.tick_params(labelsize=7, pad=-2)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_pane_color((0.96, 0.96, 0.97, 1.0))
        self._legend(world)

    def _legend(self, world) -> None:
        """The legend: the paths, the robot, the source, the obstacles of each kind present, the map."""
        def dot(color, **kw):
            return plt.Line2D([], [], color=color, marker="o", ls="none", ms=kw.pop("ms", 8), **kw)
        entries = [(plt.Line2D([], [], color="k", lw=1.4), r"ESC centre $\hat p$"),
                   (plt.Line2D([], [], color="0.5", lw=0.6), "robot's path"),
                   (dot("tab:orange", mec="0.2", ms=6), "robot"),
                   (dot("tab:green", mfc="none", mew=2), "source")]
        kinds = {o.known for o in world.obstacles}
        entries += [(dot("0.45"), "obstacle (known)")] if True in kinds else []
        entries += [(dot("indianred"), "obstacle (unknown)")] if False in kinds else []
        entries += [(dot("royalblue", alpha=0.45), "agent's map")]
        self.ax.legend(*zip(*entries), loc="upper left", fontsize=7, framealpha=0.85)

    def _map_entries(self) -> list:
        """(shape, solid) for every entry the agent's map ever holds, each hidden until it is in the map."""
        out: list = []
        for _, m in self.versions:
            for shape in m.obstacles:
                if any(shape == s for s, _ in out):
                    continue
                X = _surface(shape)
                solid = self.ax.plot_surface(X[..., 0], X[..., 1], X[..., 2], color="royalblue", alpha=0.16,
                                             shade=False, linewidth=0, edgecolor="none", antialiased=False, zorder=3)
                solid.set_visible(False)
                out.append((shape, solid))
        return out

    def _moving(self) -> None:
        ax = self.ax
        self.artists = {
            "q": ax.plot([], [], [], "-", color="0.5", lw=0.4, alpha=0.8, zorder=4)[0],
            "p_hat": ax.plot([], [], [], "-", color="k", lw=1.4, zorder=5)[0],
            "robot": ax.plot([], [], [], "o", color="tab:orange", mec="0.2", mew=0.6, ms=6, zorder=7)[0],
            "airframe": [ax.plot([], [], [], "-", color="0.15" if k < 2 else "tab:orange", lw=1.1, zorder=7)[0]
                         for k in range(0 if self.frame_shape is None else len(self.frame_shape))],
            "source": ax.plot([], [], [], "o", mfc="none", mec="tab:green", ms=9, mew=2, zorder=6)[0],
            "map": [solid for _, solid in self.entries],
            "title": ax.set_title("", fontsize=9, **self.props),
        }

    # -- at each frame ---------------------------------------------------------------------------------
    def _pose_airframe(self, i: int) -> None:
        """The quadrotor's arms and rotors at sample i: q + R(roll, pitch, yaw) p for p in its body frame."""
        if self.frame_shape is None:
            return
        from pydrake.math import RollPitchYaw

        R = RollPitchYaw(self.result.attitude[i]).ToRotationMatrix().matrix()
        for line, body in zip(self.artists["airframe"], self.frame_shape):
            world = body @ R.T + self.result.q[i]
            line.set_data_3d(world[:, 0], world[:, 1], world[:, 2])

    def draw(self, i: int) -> None:
        """Show the run at its logged sample ``i``: the paths up to it, the robot, the source and the
        map in force there, the camera turned by the fraction of the frames shown so far."""
        r, a = self.result, self.artists
        t = float(r.t[i])
        a["p_hat"].set_data_3d(*r.p_hat[: i + 1].T)
        a["q"].set_data_3d(*r.q[: i + 1].T)
        a["robot"].set_data_3d(*r.q[i : i + 1].T)
        a["source"].set_data_3d(*r.source[i : i + 1].T)
        self._pose_airframe(i)
        m = map_at(self.versions, t)
        for shape, solid in self.entries:
            solid.set_visible(any(shape == s for s in m.obstacles))
        done = np.searchsorted(self.samples, i) / max(1, len(self.samples) - 1)
        self.ax.view_init(elev=ELEVATION_DEG, azim=AZIMUTH_DEG + self.turn_deg * min(1.0, done))
        a["title"].set_text(f"{self.name}   t = {t:6.1f} s   k = {m.k:g}")

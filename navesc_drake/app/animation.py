"""A run animated as the paper draws it (``navesc run NAME --animate PATH.gif|.mp4``): the level sets of phi
on the agent's map at that moment (redrawn at each map update), the path of the ESC centre and of the
robot so far, the robot (its footprint and, with a logged pose, its heading as a triangle), the source (and
the predicted ring about it for a loop that converges to one), the wall and the true obstacles; for a robot
with a logged pose, a zoom about it in the lower left corner. A run in
space is drawn in 3-D instead (``space_animation``): the obstacles, the map's entries at their discovery,
the paths, the robot and the source under a slowly turning camera.

GIF through matplotlib's Pillow writer (always available); MP4 through ffmpeg, found on the PATH or in
the ``imageio-ffmpeg`` package, with a one-line error where there is neither.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib
import matplotlib.animation
import matplotlib.pyplot as plt
import numpy as np

from ..errors import ScenarioError
from .plotting import draw_headings, draw_ring, draw_world, figure_text, phi_grid, predicted_ring_radius
from ..sim.result import map_at, map_versions

__all__ = ["FORMATS", "animate", "check_path", "ffmpeg_path"]

FORMATS = (".gif", ".mp4")


def ffmpeg_path() -> str | None:
    """An ffmpeg executable: on the PATH, else the one ``imageio-ffmpeg`` ships; None if neither."""
    found = shutil.which("ffmpeg")
    if found:
        return found
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    return imageio_ffmpeg.get_ffmpeg_exe()


def check_path(path: Path) -> None:
    """Raise a one-line ScenarioError (naming --animate) for a file name that ends in neither .gif nor .mp4,
    or for an MP4 without ffmpeg."""
    if path.suffix not in FORMATS:
        raise ScenarioError("the file name must end in .gif or .mp4", "--animate", str(path))
    if path.suffix == ".mp4" and ffmpeg_path() is None:
        raise ScenarioError("MP4 needs ffmpeg: install it (apt-get install ffmpeg) or "
                            "python -m pip install imageio-ffmpeg; or write a .gif", "--animate", str(path))


def _writer(path: Path, fps: int):
    check_path(path)
    if path.suffix == ".gif":
        return matplotlib.animation.PillowWriter(fps=fps)
    matplotlib.rcParams["animation.ffmpeg_path"] = ffmpeg_path()
    return matplotlib.animation.FFMpegWriter(fps=fps, bitrate=1800)


def _write(fig, samples, draw, path: Path, writer) -> int:
    """``draw(i)`` for each logged sample i of ``samples``, each grabbed once as a frame of ``path``
    (FuncAnimation would draw each twice); the figure closed after. Returns the frames written."""
    try:
        with writer.saving(fig, str(path), fig.dpi):
            for i in samples:
                draw(i)
                writer.grab_frame()
    finally:
        plt.close(fig)
    return len(samples)


def _draw_robot(ax, footprint, result, i: int) -> None:
    """The footprint about the robot's pose at sample i (a unicycle's axle, behind its sensor q), with a
    triangle from its centre to its front for the heading (a robot with a logged pose)."""
    heading = result.pose[i, 2] if result.pose is not None else 0.0
    cx, cy = result.pose[i, :2] if result.pose is not None else result.q[i]
    body = footprint.outline(cx, cy, heading)
    if len(body) > 1:
        ax.fill(body[:, 0], body[:, 1], color="tab:orange", alpha=0.8, zorder=5)
        if result.pose is not None:
            nose = getattr(footprint, "length", 2 * footprint.radius) / 2
            draw_headings(ax, [(cx, cy, heading)], nose, facecolors="0.15", edgecolors="0.15")


def _draw_zoom(ax, footprint, result, i: int) -> None:
    """A zoom about the robot at sample i (a robot with a logged pose): its footprint and heading, the axle's
    trail, p_hat's, the source and the predicted ring, in a square of half-width 2.2 ring radii or 4
    footprint radii (the larger)."""
    ring = predicted_ring_radius(result) or 0.0
    half = max(2.2 * ring, 4.0 * max(footprint.radius, getattr(footprint, "length", 0.0) / 2.0), 1e-3)
    cx, cy = result.pose[i, :2]
    ax.plot(result.pose[: i + 1, 0], result.pose[: i + 1, 1], "-", color="0.4", lw=0.6)
    ax.plot(result.p_hat[: i + 1, 0], result.p_hat[: i + 1, 1], "k-", lw=0.8)
    _draw_robot(ax, footprint, result, i)
    ax.plot(*result.source[i], "o", mfc="none", mec="tab:green", ms=7, mew=1.5)
    draw_ring(ax, result, i)
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_facecolor("white")


def animate(result, path, frames: int | None = None, fps: int = 12, grid: int = 120) -> int:
    """Write the animation of ``result`` to ``path`` (.gif or .mp4): the planar one (level sets of phi),
    or for a run in space the 3-D one of ``space_animation``.

    Args:
        result: a Result.
        path: the output file.
        frames: frames in the animation, evenly spaced in simulated time (default: 80 in the plane,
            ``space_animation.FRAMES`` in space).
        fps: frames per second of the file.
        grid: points per side of the phi level-set grid (planar runs).
    Returns:
        The number of frames written.
    Raises:
        ScenarioError: for an unknown format, or MP4 without ffmpeg.
    """
    path = Path(path)
    writer = _writer(path, fps)
    if result.q.shape[1] == 3:
        from .space_animation import FRAMES, SpaceAnimation

        scene = SpaceAnimation(result, FRAMES if frames is None else frames)
        return _write(scene.fig, scene.samples, scene.draw, path, writer)
    sc = result.scenario
    world, field = sc.make_world(), sc.make_source_field()
    versions = map_versions(result)
    idx = np.unique(np.linspace(0, len(result.t) - 1, 80 if frames is None else frames).astype(int))
    fig, ax = plt.subplots(figsize=(5.6, 5.2), dpi=80)
    cache: dict[int, tuple] = {}
    name, props = figure_text(sc.name)

    def draw(i):
        ax.clear()
        t = float(result.t[i])
        m = map_at(versions, t)
        key = (id(m), 0.0 if field.is_static else t)  # a moving source's phi moves with it
        if key not in cache:
            cache[key] = phi_grid(m, field, world, n=grid, t=t, mask=m.obstacles)
        X, Y, Z = cache[key]
        ax.contourf(X, Y, Z, levels=np.linspace(0, 1, 21), cmap="viridis", alpha=0.8)
        for o in m.obstacles:  # the agent's map, filled
            ax.fill(*o.outline().T, color="0.55", alpha=0.7, zorder=2)
        draw_world(ax, world)
        ax.plot(result.p_hat[: i + 1, 0], result.p_hat[: i + 1, 1], "k-", lw=1.2, label=r"ESC centre $\hat p$")
        ax.plot(result.q[: i + 1, 0], result.q[: i + 1, 1], "-", color="0.5", lw=0.4, alpha=0.7)
        _draw_robot(ax, sc.make_footprint(), result, i)
        ax.plot(result.q[i, 0], result.q[i, 1], "o", color="tab:orange", ms=4, zorder=6)
        ax.plot(*result.source[i], "o", mfc="none", mec="tab:green", ms=9, mew=2, zorder=6)
        draw_ring(ax, result, i)
        ax.set_title(f"{name}   t = {t:6.1f} s   k = {m.k:g}", fontsize=9, **props)
        ax.legend(loc="upper right", fontsize=7)
        if result.pose is not None:  # a new zoom each frame (ax.clear() lets go of the last one)
            for old in [a for a in fig.axes if a is not ax]:
                old.remove()
            _draw_zoom(ax.inset_axes([0.01, 0.01, 0.3, 0.3]), sc.make_footprint(), result, i)

    return _write(fig, idx, draw, path, writer)

"""Figures: the run drawn as the paper draws it (Fig. SIM_01): level sets of phi, the true gradient-flow path
of phi from the start in magenta, the ESC path in black, start 'x', source 'o', obstacles and the wall; and,
for side-by-side runs, the averaged model's path and the deviation |p_hat - p_av|(t)."""

from __future__ import annotations

import functools

import matplotlib
import matplotlib.collections
import matplotlib.font_manager
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
from matplotlib.ft2font import FT2Font

from ..analysis.gradient_flow import gradient_flow_path
from ..analysis.tracking import predicted_lag
from ..model.k_policy import local_minima
from ..model.navigation import phi_field
from ..model.shapes import QuadricStack
from .text import length

__all__ = [
    "draw_headings", "draw_ring", "draw_world", "figure_text", "heading_wedges", "numeric_axis", "phi_grid",
    "plot_continuous_vs_discrete", "plot_deviation", "plot_deviation_scaling", "plot_discoveries", "plot_loops",
    "plot_newton_unicycle", "plot_sweep", "plot_sweep_curve", "plot_tracking", "plot_trajectory",
    "plot_wheel_speeds", "plot_work_precision", "predicted_ring_radius", "tracking_predictable"
]


def _finish(fig, path, tight: bool = True):
    """Lay the Figure out tight (unless it has its own layout), save it to ``path`` (and close it) if given;
    return it."""
    if tight:
        fig.tight_layout()
    if path is not None:
        fig.savefig(path)
        plt.close(fig)
    return fig


@functools.lru_cache(maxsize=None)
def _charmap(path: str) -> frozenset:
    try:
        return frozenset(FT2Font(path).get_charmap())
    except (OSError, RuntimeError, ValueError):
        return frozenset()


@functools.lru_cache(maxsize=None)
def _font_with(code: int) -> str | None:
    """An installed font family that draws the character ``code`` (not a last-resort font of placeholder
    boxes), or None."""
    for font in matplotlib.font_manager.fontManager.ttflist:
        if "last resort" not in font.name.lower() and code in _charmap(font.fname):
            return font.name
    return None


def figure_text(text: str) -> tuple[str, dict]:
    """(text, Text properties) to draw a user's string (a scenario's name) legibly and without warnings:
    '$' escaped (no mathtext), white space as spaces, a character the default font lacks drawn with an
    installed font that has it (a fallback family), else written as its code point (U+6E90)."""
    default = matplotlib.font_manager.findfont(matplotlib.font_manager.FontProperties())
    have = _charmap(default)
    families: list[str] = []
    out = []
    for ch in text:
        if ch.isspace():
            out.append(" ")
        elif ord(ch) in have or ch == "$":
            out.append("\\$" if ch == "$" else ch)
        elif (font := _font_with(ord(ch))) is not None:
            families += [font] if font not in families else []
            out.append(ch)
        else:
            out.append(f"U+{ord(ch):04X}")
    props = {"fontfamily": [*matplotlib.rcParams["font.family"], *families]} if families else {}
    return "".join(out), props


def _title(target, name: str, text: str, **style):
    """Title an Axes (``set_title``) or a Figure (``suptitle``) "NAME: TEXT", ``name`` a user's string drawn
    as ``figure_text`` draws it."""
    name, props = figure_text(name)
    set_title = target.suptitle if isinstance(target, matplotlib.figure.Figure) else target.set_title
    return set_title(f"{name}: {text}", **style, **props)


def _outcome(summary: dict) -> str:
    """A run's outcome for its figure's title: reached or not (or how and when it stopped), its final error
    and its minimum clearance."""
    status = "reached" if summary.get("reached") else "not reached"
    if summary.get("stop_time_s") is not None:  # ended by the CollisionMonitor
        status = f"{summary['status'].replace('_', ' ')} at t = {summary['stop_time_s']:.4g} s"
    return (f"{status}, final error {length(summary['final_error_m'])}, "
            f"min clearance {length(summary['min_clearance_m'])}")


def _free(shapes, X, Y) -> np.ndarray:
    """Where every shape's beta is positive, over a grid; the shapes' quadrics all at once, in chunks."""
    stack = QuadricStack.of(shapes)
    free = np.ones(X.shape, dtype=bool)
    if stack is None:
        for o in shapes:
            free &= o.beta(X, Y) > 0
        return free
    xs, ys, flat = X.ravel(), Y.ravel(), free.ravel()
    chunk = max(1, 1_000_000 // max(1, len(stack.offset)))  # our choice: a million values at once
    for lo in range(0, xs.size, chunk):
        beta, _ = stack.beta_and_gradient(xs[lo:lo + chunk], ys[lo:lo + chunk], with_gradient=False)
        flat[lo:lo + chunk] = np.all(beta > 0, axis=1)
    return flat.reshape(X.shape)


def phi_grid(obstacle_map, field, world, n: int = 300, t: float = 0.0, mask=None):
    """phi on an n x n grid over the workspace, NaN outside the wall and the ``mask`` shapes (default:
    every real obstacle of ``world``); every shape evaluated at once (``phi_field``), whatever their number."""
    ws = world.workspace
    xs = np.linspace(ws.center[0] - ws.radius, ws.center[0] + ws.radius, n)
    ys = np.linspace(ws.center[1] - ws.radius, ws.center[1] + ws.radius, n)
    X, Y = np.meshgrid(xs, ys)
    free = (ws.beta(X, Y) > 0) & _free(tuple(world.obstacles if mask is None else mask), X, Y)
    with np.errstate(invalid="ignore", divide="ignore"):
        Z = np.where(free, phi_field(obstacle_map, field, X, Y, t=t, with_gradient=False)[0], np.nan)
    return X, Y, Z


def draw_world(ax, world, obstacle_map=None):
    """The wall and the obstacles (known ones filled dark, unknown ones hatched), each kind one collection
    of polygons (one artist, however many obstacles)."""
    ax.plot(*world.workspace.outline().T, color="k", lw=1.5)
    for known, style in ((True, {"facecolors": "0.35", "edgecolors": "0.35"}),
                         (False, {"facecolors": "none", "edgecolors": "0.35", "hatch": "///"})):
        outlines = [o.outline() for o in world.obstacles if o.known == known]
        if outlines:
            ax.add_collection(matplotlib.collections.PolyCollection(outlines, zorder=3, **style), autolim=True)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def heading_wedges(poses, size: float) -> np.ndarray:
    """(N, 3, 2) triangles, one per pose (x, y, theta): the tip ``size`` ahead of (x, y) along theta, the
    base 0.8 size wide through (x, y)."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    x, y, th = poses.T
    e = np.column_stack([np.cos(th), np.sin(th)])
    n = np.column_stack([-np.sin(th), np.cos(th)])
    c = np.column_stack([x, y])
    return np.stack([c + size * e, c + 0.4 * size * n, c - 0.4 * size * n], axis=1)


def draw_headings(ax, poses, size: float, **style):
    """The heading of each pose as a filled triangle (``heading_wedges``), one artist for all of them."""
    style = {"facecolors": "tab:orange", "edgecolors": "0.15", "linewidths": 0.4, "zorder": 6} | style
    return ax.add_collection(matplotlib.collections.PolyCollection(list(heading_wedges(poses, size)), **style))


def predicted_ring_radius(result) -> float | None:
    """The averaged model's ring about the source (the summary's ``ring``), None for a loop without one."""
    ring = (result.summary or {}).get("ring")
    return None if ring is None else ring.get("predicted_radius_m")


def draw_ring(ax, result, i: int = -1):
    """The predicted ring as a dashed circle about the source at sample i (nothing without a ring)."""
    radius = predicted_ring_radius(result)
    if radius is None:
        return None
    s = np.linspace(0.0, 2.0 * np.pi, 181)
    cx, cy = result.source[i]
    return ax.plot(cx + radius * np.cos(s), cy + radius * np.sin(s), "--", color="red", lw=1.2, zorder=6,
                   label=f"predicted ring ({length(radius)})")[0]


def _heading_size(footprint, world) -> float:
    """The heading triangle's length: the footprint's half-length (its radius), at least 3 % of the
    workspace's radius (so that a small robot's heading shows in a large world)."""
    half = getattr(footprint, "length", 2.0 * footprint.radius) / 2.0
    return max(half, 0.03 * world.workspace.radius)


def _ring_and_zoom(ax, result) -> None:
    """The predicted ring dashed about the source (nothing without a ring), and a zoom on it (3 radii about
    the source): the last fifth of the run's axle trail, 16 of its headings, the ring."""
    if draw_ring(ax, result) is None:  # a loop without a ring: neither
        return
    radius, (cx, cy) = predicted_ring_radius(result), result.source[-1]
    inset = ax.inset_axes([0.06, 0.62, 0.32, 0.32])
    keep = result.t >= result.t[0] + 0.8 * (result.t[-1] - result.t[0])
    pose = result.pose[keep]
    inset.plot(pose[:, 0], pose[:, 1], color="k", lw=0.6)
    draw_headings(inset, pose[:: max(1, len(pose) // 16)], 0.25 * radius)
    draw_ring(inset, result)
    inset.plot(cx, cy, "o", color="red", mfc="none", ms=6, mew=1.5)
    inset.set_xlim(cx - 1.5 * radius, cx + 1.5 * radius)
    inset.set_ylim(cy - 1.5 * radius, cy + 1.5 * radius)
    inset.set_aspect("equal")
    inset.tick_params(labelsize=6)
    inset.set_title("the axle on the ring (last 20 %)", fontsize=7)


def plot_trajectory(result, path=None, show_robot: bool = True):
    """The paper's figure for one run; saved to ``path`` if given. Returns the Figure."""
    sc = result.scenario
    world = sc.make_world()
    nav_map = result.final_map  # an online map's level sets and gradient flow are those of the final map
    field = sc.make_source_field()
    fig, ax = plt.subplots(figsize=(7.2, 6.6), dpi=110)
    X, Y, Z = phi_grid(nav_map, field, world)
    levels = np.linspace(0.0, 1.0, 41)[1:-1] ** 1.5
    norm = matplotlib.colors.Normalize(0.0, 1.0)
    ax.contour(X, Y, Z, levels=levels, cmap="viridis", norm=norm, linewidths=0.7, zorder=1)
    fig.colorbar(
        matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis"),
        ax=ax,
        shrink=0.8,
        label=r"$\varphi$ (level sets, source at $t = 0$)",
    )
    draw_world(ax, world)
    flow = gradient_flow_path(nav_map, field, sc.start)
    ax.plot(flow[:, 0], flow[:, 1], color="magenta", lw=2.0, label=r"gradient flow $-\nabla\varphi$", zorder=4)
    if result.pose is not None:  # a wheeled robot: its trail and footprint, as the paper's Gazebo figures
        fp = sc.make_footprint()
        every = max(1, int(round(4.0 / sc.log_period)))
        for x, y, th in result.pose[::every]:
            ax.plot(*fp.outline(x, y, th).T, color="tab:blue", lw=0.6, alpha=0.5, zorder=4)
        draw_headings(ax, result.pose[::every], _heading_size(fp, world))  # the heading at the same poses
        for o in nav_map.obstacles:  # the agent's inflated obstacles
            ax.plot(*o.outline().T, "--", color="0.4", lw=0.8, zorder=3)
        ax.plot(result.q[:, 0], result.q[:, 1], color="k", lw=1.0, label="robot trail", zorder=5)
        ax.plot(result.p_hat[:, 0], result.p_hat[:, 1], color="tab:blue", lw=0.8, label=r"ESC centre $\hat p$", zorder=5)
    else:
        if show_robot:
            ax.plot(result.q[:, 0], result.q[:, 1], color="0.6", lw=0.3, alpha=0.6, label="robot q", zorder=4)
        ax.plot(result.p_hat[:, 0], result.p_hat[:, 1], color="k", lw=1.4, label=r"ESC centre $\hat p$", zorder=5)
    if result.p_av is not None:
        ax.plot(result.p_av[:, 0], result.p_av[:, 1], "--", color="darkorange", lw=1.6,
                label=r"averaged model $p_{av}$", zorder=5)
    ax.plot(*sc.start, "x", color="k", ms=10, mew=2.5, zorder=6, label="start")
    src = result.source
    if not field.is_static:
        ax.plot(src[:, 0], src[:, 1], "--", color="red", lw=1.5, zorder=6, label="source path")
        ax.plot(*src[-1], "o", color="red", mfc="none", ms=10, mew=2, zorder=6)
    ax.plot(*src[0], "o", color="red", mfc="none", ms=10, mew=2, zorder=6, label="source")
    _ring_and_zoom(ax, result)
    s = result.summary
    if s.get("stop_time_s") is not None:  # ended by the CollisionMonitor
        ax.plot(*s["stop_position"], "*", color="red", ms=16, mec="k", zorder=7, label="stop (contact)")
    _title(ax, sc.name, _outcome(s), fontsize=10)
    ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    return _finish(fig, path)


def plot_deviation(result, path=None):
    """|p_hat - p_av|(t) beside epsilon = alpha |C| / omega, the order the proof predicts."""
    fig, ax = plt.subplots(figsize=(7.0, 3.2), dpi=110)
    ax.plot(result.t, 1e3 * result.deviation, color="k", lw=0.8, label=r"$|\hat p - p_{av}|$")
    eps = result.scenario.epsilon
    ax.axhline(1e3 * eps, color="tab:red", ls="--", lw=1, label=rf"$\varepsilon = \alpha|C|/\omega$ = {eps:.4f} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("deviation [mm]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return _finish(fig, path)


def plot_deviation_scaling(scaling: dict, path=None):
    """Log-log deviation against epsilon for the omega and alpha sweeps of
    ``analysis.averaging_error.deviation_scaling``."""
    fig, ax = plt.subplots(figsize=(5.6, 4.2), dpi=110)
    for name, marker in (("omega", "o"), ("alpha", "s")):
        sweep = scaling[f"{name}_sweep"]
        eps = np.array([r["epsilon"] for r in sweep["rows"]])
        dev = np.array([r["sup_deviation_m"] for r in sweep["rows"]])
        ax.loglog(eps, dev, marker, ls="-", label=f"{name} sweep, slope {sweep['slope']:.2f}")
    e0 = scaling["alpha_sweep"]["rows"][0]
    guide = np.array([1e-3, 5e-2])
    ax.loglog(guide, e0["sup_deviation_m"] * guide / e0["epsilon"], ":", color="0.5", label="slope 1")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel(r"$\varepsilon = \alpha |C| / \omega$")
    ax.set_ylabel(r"sup $|\hat p - p_{av}|$ on one averaged path [m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return _finish(fig, path)


def _panel(ax, world, obstacle_map, field, path, title, marker=None, n: int = 160, flow_from=None):
    """One map's level sets, the path on them, and with ``flow_from`` the map's gradient flow from that point
    and its spurious local minima (red x), if any."""
    X, Y, Z = phi_grid(obstacle_map, field, world, n=n, mask=obstacle_map.obstacles)
    norm = matplotlib.colors.Normalize(0.0, 1.0)
    ax.contour(X, Y, Z, levels=np.linspace(0.0, 1.0, 31)[1:-1] ** 1.5, cmap="viridis", norm=norm,
               linewidths=0.6, zorder=1)
    ax.plot(*world.workspace.outline().T, color="k", lw=1.2)
    for o in world.obstacles:  # the real obstacles, as outlines
        ax.plot(*o.outline().T, color="0.3", lw=0.8, zorder=3)
    for o in obstacle_map.obstacles:  # what the agent knows, filled
        ax.fill(*o.outline().T, color="0.35", alpha=0.8, zorder=3)
    ax.plot(path[:, 0], path[:, 1], color="k", lw=1.2, zorder=5)
    if flow_from is not None and obstacle_map.k > 0:
        flow = gradient_flow_path(obstacle_map, field, flow_from)
        ax.plot(flow[:, 0], flow[:, 1], color="magenta", lw=1.4, alpha=0.8, zorder=4)
        for m in local_minima(obstacle_map, field):
            ax.plot(*m, "x", color="red", ms=9, mew=2.5, zorder=7)
    if marker is not None:
        ax.plot(*marker, "o", color="tab:orange", ms=6, zorder=6)
    ax.plot(*field.source_position(0.0), "o", color="red", mfc="none", ms=8, mew=1.5, zorder=6)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=8)
    ax.tick_params(labelsize=7)


def plot_discoveries(result, path=None, max_panels: int = 8):
    """The paper's multi-panel figure (Fig. KNOWNOT_LS): the path on the level sets of phi right before
    each map update (with the map the agent had then), and the final map and path."""
    sc = result.scenario
    world, field = sc.make_world(), sc.make_source_field()
    state = result.map_state
    log = list(state.log) if state is not None else []
    maps = [sc.make_obstacle_map()] + (list(state.history) if state is not None else [])
    events = [(j, r) for j, r in enumerate(log) if r["event"] == "discovered"]
    if len(events) > max_panels - 1:
        events = events[: max_panels - 1]
    n = len(events) + 1
    cols = min(4, n)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.3 * rows), dpi=110, squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for panel, (j, r) in enumerate(events):
        before = maps[j]
        keep = result.t <= r["time_s"]
        title = (f"t = {r['time_s']:.2f} s, before obstacle {r['obstacle']}\n"
                 f"k = {before.k:g} -> {r['k_after']:g}")
        _panel(axes.ravel()[panel], world, before, field, result.p_hat[keep], title, r["q"])
    final = result.final_map
    s = result.summary
    _panel(axes.ravel()[n - 1], world, final, field, result.p_hat,
           f"final: k = {final.k:g}, {'reached' if s.get('reached') else 'not reached'}\n"
           f"magenta: its gradient flow; x: spurious minima", flow_from=sc.start)
    _title(fig, sc.name, "the path on the level sets of phi before each map update", fontsize=10)
    return _finish(fig, path)


def _envelope(t, values, bins: int):
    """(bin centres, min, max) of ``values`` over ``bins`` equal time bins: the band the dither fills."""
    edges = np.linspace(t[0], t[-1], bins + 1)
    which = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, bins - 1)
    lo = np.full(bins, np.nan)
    hi = np.full(bins, np.nan)
    np.fmin.at(lo, which, values)
    np.fmax.at(hi, which, values)
    return 0.5 * (edges[:-1] + edges[1:]), lo, hi


def plot_wheel_speeds(result, path=None, window: float = 3.0):
    """Wheel speeds and the robot's speed against their limits: over the whole run as envelopes (the band
    each signal fills over two dither periods; a plain trace would be a solid block), and in a zoomed window
    of ``window`` seconds at the end of the run as traces, legends outside the data."""
    sc = result.scenario
    g = sc.make_geometry()
    fig, ax = plt.subplots(2, 2, figsize=(10.5, 5.4), dpi=110, gridspec_kw={"width_ratios": [3, 1.3]})
    zoom = result.t >= result.t[-1] - window
    period = 2 * np.pi / sc.esc.omega  # a band per two dither periods: no aliasing of the dither
    bins = max(1, int((result.t[-1] - result.t[0]) / (2 * period)))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    wheels = {f"wheel {i + 1}": result.wheel_speeds[:, i] for i in range(result.wheel_speeds.shape[1])}
    vx, vy = g.world_velocity(result.wheel_speeds, result.pose[:, 2])
    speeds = {"|v|": np.hypot(vx, vy)} if g.limit_kind == "norm" else {"$v_x$": vx, "$v_y$": vy}
    for row, (signals, limit, symmetric, label) in enumerate((
            (wheels, g.max_wheel_speed, True, "wheel speed [rad/s]"),
            (speeds, g.linear_limit, g.limit_kind != "norm", "speed [m/s]"))):
        for k, (name, v) in enumerate(signals.items()):
            tc, lo, hi = _envelope(result.t, v, bins)
            ax[row, 0].fill_between(tc, lo, hi, color=colors[k % len(colors)], alpha=0.35, lw=0, label=name)
            ax[row, 1].plot(result.t[zoom], v[zoom], color=colors[k % len(colors)], lw=0.9)
        for a in ax[row]:
            for sign in ((1, -1) if symmetric else (1,)):
                a.axhline(sign * limit, color="tab:red", ls="--", lw=1)
            a.grid(alpha=0.3)
        ax[row, 0].set_ylabel(label)
        ax[row, 0].legend(fontsize=7, ncol=4, loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
    ax[0, 1].set_title(f"the last {window:g} s", fontsize=9)
    ax[1, 0].set_xlabel("t [s] (band: min to max over two dither periods; dashed: the limits)")
    ax[1, 1].set_xlabel("t [s]")
    _title(fig, sc.name, "wheel speeds and speed against the limits", fontsize=10)
    return _finish(fig, path)


def tracking_predictable(result) -> bool:
    """A moving source on a fixed map with k > 0 and a linear loop, moving during the run: ``predicted_lag``
    applies."""
    sc = result.scenario
    field = sc.make_source_field()
    return (not field.is_static and result.map_state is None and sc.navigation.k > 0
            and not sc.esc.loop.normalized and bool(np.any(result.t >= field.start_time)))


def plot_tracking(result, path=None):
    """A moving source: its path and the ESC centre's on the map (left), and the tracking error
    |p_hat - p_s|(t) beside the averaged model's predicted lag |E|(t) (right)."""
    sc = result.scenario
    field = sc.make_source_field()
    t0, t1 = field.start_time, field.arrival_time()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11.5, 4.8), dpi=110, gridspec_kw={"width_ratios": [1, 1.5]})
    world = sc.make_world()
    X, Y, Z = phi_grid(sc.make_obstacle_map(), field, world, n=200, t=t1)
    a.contour(X, Y, Z, levels=np.linspace(0.0, 1.0, 21), linewidths=0.5, cmap="viridis")
    draw_world(a, world)
    moving = (result.t >= t0) & (result.t <= t1)
    a.plot(result.source[:, 0], result.source[:, 1], color="tab:orange", lw=1.2, ls="--", label="source p_s(t)")
    a.plot(result.p_hat[:, 0], result.p_hat[:, 1], color="k", lw=0.8, label="ESC centre p_hat(t)")
    a.plot(*result.p_hat[0], "kx", ms=7)
    a.plot(*field.final_position, "o", mec="tab:red", mfc="none", ms=9, mew=1.5)
    lo, hi = result.source.min(axis=0) - 1.0, result.source.max(axis=0) + 1.0  # around the source's path
    a.set_xlim(lo[0], hi[0])
    a.set_ylim(lo[1], hi[1])
    a.legend(fontsize=7, loc="lower left")
    a.set_title("paths near the source's (level sets: phi at its final position)", fontsize=9)
    b.axvspan(t0, t1, color="0.92", lw=0, label="the source moves")
    b.plot(result.t, result.error, color="k", lw=0.9, label="|p_hat - p_s| (simulated)")
    ts = result.t[moving][::10]
    lag = np.hypot(*predicted_lag(sc, ts).T) if len(ts) else np.zeros(0)
    b.plot(ts, lag, color="tab:blue", lw=1.5, label="averaged model's lag |E| = v / |lambda - i Omega|")
    b.fill_between(ts, 0.75 * lag, 1.25 * lag, color="tab:blue", alpha=0.15, lw=0, label="|E| +- 25 %")
    b.set_xlabel("t [s]")
    b.set_ylabel("distance to the source [m]")
    top = float(np.nanmax(result.error)) * 1.05
    b.set_ylim(0, min(top, 3 * float(np.nanmax(lag)) + 0.2) if np.isfinite(lag).any() else top)
    b.grid(alpha=0.3)
    b.legend(fontsize=7, loc="upper right")
    b.set_title("tracking error against the prediction", fontsize=9)
    _title(fig, sc.name, f"following a source that moves at {field.speed:g} m/s for {t1 - t0:.0f} s", fontsize=10)
    return _finish(fig, path)


def plot_continuous_vs_discrete(continuous, discrete, path=None):
    """The ESC centre of the continuous loop and of the discretised one on the level sets of phi, and
    their distance over time."""
    sc = continuous.scenario
    world, nav_map, field = sc.make_world(), sc.make_obstacle_map(), sc.make_source_field()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.8), dpi=110, gridspec_kw={"width_ratios": [1.1, 1]})
    X, Y, Z = phi_grid(nav_map, field, world, n=200)
    ax[0].contour(X, Y, Z, levels=np.linspace(0, 1, 31)[1:-1] ** 1.5, cmap="viridis", linewidths=0.6)
    draw_world(ax[0], world)
    ax[0].plot(*continuous.p_hat.T, color="k", lw=1.3, label="continuous ESC")
    ratio = discrete.scenario.esc.loop.sample_ratio
    ax[0].plot(*discrete.p_hat.T, color="tab:orange", lw=1.3, label=rf"discretised, $\omega_s = {ratio:g}\,\omega$")
    ax[0].plot(*sc.start, "x", color="k", ms=9, mew=2)
    ax[0].plot(*field.source_position(0.0), "o", color="red", mfc="none", ms=9, mew=2)
    ax[0].legend(fontsize=8, loc="lower left")
    n = min(len(continuous.t), len(discrete.t))
    ax[1].plot(continuous.t[:n], np.hypot(*(continuous.p_hat[:n] - discrete.p_hat[:n]).T), color="k", lw=0.8)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel(r"$|\hat p_{cont} - \hat p_{disc}|$ [m]")
    ax[1].grid(alpha=0.3)
    _title(fig, sc.name, "continuous against discretised ESC", fontsize=10)
    return _finish(fig, path)


def _point_labels(points: list[dict], width: int = 34) -> list[str]:
    """Each grid point by the parameters that take two or more values between the points (none: "every run"),
    a variant ``Name(...)`` by its name alone where the names tell the points apart (its values are in
    summary.json), wrapped at ``width`` characters."""
    import re
    import textwrap

    keys = list(dict.fromkeys(k for p in points for k in p["params"]))
    keys = [k for k in keys if len({str(p["params"].get(k)) for p in points}) > 1]

    def label(p, short):
        parts = [(k, str(p["params"].get(k))) for k in keys if p["params"].get(k) is not None]
        return ", ".join(f"{k} = {re.sub(r'[(].*', '', v) if short else v}" for k, v in parts) or "every run"

    labels = [label(p, True) for p in points]
    if len(set(labels)) < len(labels):  # the names alone do not tell them apart
        labels = [label(p, False) for p in points]
    return ["\n".join(textwrap.wrap(x, width, break_on_hyphens=False)) for x in labels]


def plot_sweep(doc: dict, rows: list[dict], success_path=None, clearance_path=None):
    """The sweep's summary plots: success rate per grid point (with collisions) and the fraction of
    worlds reached by time t; the histogram of the minimum clearance per grid point."""
    points = doc["points"]
    labels = _point_labels(points)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    x = np.arange(len(points))
    rates = [100 * p["success_rate"] for p in points]
    ax.bar(x, rates, color=[colors[i % len(colors)] for i in x])
    for i, p in enumerate(points):
        ax.text(i, rates[i] + 1.5, f"{p['reached']}/{p['runs']}\n{p['collisions']} collided", ha="center", fontsize=8)
    ax.set_xticks(x, _point_labels(points, max(10, 70 // len(points))), fontsize=8)
    ax.set_ylim(0, 118)
    ax.set_ylabel("reached the source [%]")
    _title(ax, doc["name"], f"{points[0]['runs']} random worlds per point")
    horizon = doc["duration_s"]
    for i, p in enumerate(points):
        times = np.sort([r["time_to_reach_s"] for r in rows if r["point"] == p["point"] and r["reached"]])
        t = np.concatenate([[0.0], times, [horizon]])
        frac = 100 * np.concatenate([[0.0], np.arange(1, len(times) + 1), [len(times)]]) / p["runs"]
        ax2.step(t, frac, where="post", color=colors[i % len(colors)], label=labels[i])
    ax2.set_xlim(0, horizon)
    ax2.set_ylim(0, 102)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("reached by t [%]")
    ax2.set_title("time to reach (within the goal tolerance, staying)")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8, loc="lower right")
    _finish(fig, success_path, tight=False)
    fig2, ax3 = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    clear = [r["min_clearance_m"] for r in rows if r["min_clearance_m"] is not None] or [0.0]
    bins = np.linspace(min(0.0, min(clear)), max(max(clear) * 1.02, 1e-3), 30)
    for i, p in enumerate(points):
        c = [r["min_clearance_m"] for r in rows if r["point"] == p["point"] and r["min_clearance_m"] is not None]
        ax3.hist(c, bins=bins, histtype="step", lw=1.6, color=colors[i % len(colors)], label=labels[i])
    ax3.axvline(0.0, color="k", lw=1)
    ax3.set_xlabel("minimum clearance to obstacles and wall over the run [m]")
    ax3.set_ylabel("worlds")
    ax3.set_title("clearance (0 = contact)")
    ax3.legend(fontsize=8)
    _finish(fig2, clearance_path, tight=False)
    return fig, fig2


def numeric_axis(points: list[dict]) -> str | None:
    """The first grid parameter that takes two or more numeric values between the points (None: none)."""
    for k in dict.fromkeys(k for p in points for k in p["params"]):
        values = [p["params"].get(k) for p in points]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values) and len(set(values)) > 1:
            return k
    return None


def plot_sweep_curve(doc: dict, rows: list[dict], path=None):
    """A sweep over a numeric axis (``numeric_axis``): the reach rate against it, a line for each value of
    the other varied parameters, collisions marked in red (left); where the runs that did not reach ended,
    their final distance to the source (right)."""
    points = doc["points"]
    axis = numeric_axis(points)
    if axis is None:
        return None
    others = [k for k in dict.fromkeys(k for p in points for k in p["params"])
              if k != axis and len({str(p["params"].get(k)) for p in points}) > 1]
    groups: dict = {}
    for p in points:
        groups.setdefault(tuple(str(p["params"].get(k)) for k in others), []).append(p)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for g, (key, members) in enumerate(groups.items()):
        members = sorted(members, key=lambda p: p["params"][axis])
        x = [p["params"][axis] for p in members]
        name = ", ".join(f"{k} = {v}" for k, v in zip(others, key)) or "every run"
        ax.plot(x, [100 * p["success_rate"] for p in members], "o-", color=colors[g % len(colors)], label=name)
        hit = [(xi, 100 * p["success_rate"], p["collisions"]) for xi, p in zip(x, members) if p["collisions"]]
        for xi, yi, n in hit:
            ax.plot(xi, yi, "x", color="red", ms=10, mew=2)
            ax.annotate(f"{n} collided", (xi, yi), textcoords="offset points", xytext=(4, -12), color="red", fontsize=8)
        spread = 0.012 * (max(x) - min(x) or 1.0)
        for j, p in enumerate(members):
            ends = [r["final_error_m"] for r in rows if r["point"] == p["point"] and not r["reached"]
                    and r["final_error_m"] is not None]
            offset = (g - (len(groups) - 1) / 2) * 3 * spread
            ax2.plot(x[j] + offset + spread * np.linspace(-1, 1, max(len(ends), 1))[: len(ends)], ends, ".",
                     color=colors[g % len(colors)], ms=4, alpha=0.7, label=name if j == 0 else None)
    ax.set_xlabel(axis)
    ax.set_ylabel("reached the source [%]")
    ax.set_ylim(-2, 105)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _title(ax, doc["name"], f"{points[0]['runs']} random worlds per point")
    ax2.set_xlabel(axis)
    ax2.set_ylabel("final distance to the source [m]")
    ax2.set_title("where the runs that did not reach ended")
    ax2.set_ylim(bottom=0.0)
    ax2.grid(alpha=0.3)
    if ax2.get_legend_handles_labels()[0]:
        ax2.legend(fontsize=8)
    return _finish(fig, path, tight=False)


def plot_loops(results: dict, path=None, gradient_flow: bool = False):
    """Several runs in the same world on the level sets of phi (left) and their errors |p_hat - p_s|(t)
    (right); ``results`` maps a label to a Result (with p_av when the averaged model ran beside it); with
    ``gradient_flow`` the true gradient flow of phi from the start too (magenta)."""
    first = next(iter(results.values()))
    sc = first.scenario
    world, nav_map, field = sc.make_world(), sc.make_obstacle_map(), sc.make_source_field()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.5, 5.6), dpi=110, gridspec_kw={"width_ratios": [1.15, 1]})
    X, Y, Z = phi_grid(nav_map, field, world)
    levels = np.linspace(0.0, 1.0, 41)[1:-1] ** 1.5
    ax.contour(X, Y, Z, levels=levels, cmap="viridis", linewidths=0.6, zorder=1)
    draw_world(ax, world)
    colors = ("k", "tab:blue", "tab:red", "tab:green")
    for (label, r), c in zip(results.items(), colors):
        s = r.summary
        tag = f"reached in {s['time_to_reach_s']:.0f} s" if s["reached"] else "not reached"
        ax.plot(r.p_hat[:, 0], r.p_hat[:, 1], color=c, lw=1.5, zorder=5, label=f"{label}: {tag}")
        ax2.semilogy(r.t, np.maximum(r.error, 1e-5), color=c, lw=1.3, label=label)
        if r.p_av is not None:
            ax.plot(r.p_av[:, 0], r.p_av[:, 1], "--", color="darkorange", lw=1.4, zorder=6, label=f"{label}: averaged model")
            err_av = np.hypot(r.p_av[:, 0] - r.source[:, 0], r.p_av[:, 1] - r.source[:, 1])
            ax2.semilogy(r.t, np.maximum(err_av, 1e-5), "--", color="darkorange", lw=1.2, label=f"{label}: averaged")
    if gradient_flow:
        flow = gradient_flow_path(nav_map, field, sc.start)
        ax.plot(flow[:, 0], flow[:, 1], color="magenta", lw=2.2, alpha=0.6, zorder=4, label="gradient flow of phi")
    ax.plot(*sc.start, "x", color="k", ms=10, mew=2.5, zorder=7, label="start")
    ax.plot(*first.source[0], "o", color="red", mfc="none", ms=10, mew=2, zorder=7, label="source")
    ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    _title(ax, sc.name, "paths of the ESC centre on the level sets of $\\varphi$", fontsize=10)
    ax2.axhline(sc.goal_tolerance, color="0.5", lw=0.8, ls=":")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel(r"$|\hat p - p^*|$ [m]")
    ax2.set_xlim(0, first.t[-1])
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    ax2.set_title("distance to the source (dotted: goal tolerance)", fontsize=10)
    return _finish(fig, path)


def plot_work_precision(result: dict, path) -> None:
    """The benchmark's work-precision plot: final error against integration wall time per method."""
    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=110)
    families = [f for f in dict.fromkeys(r["family"] for r in result["rows"])]
    for f in families:
        rows = sorted((r for r in result["rows"] if r["family"] == f), key=lambda r: r["wall_s"])
        style = "o-" if f.startswith("drake") else "s--"
        ax.loglog([r["wall_s"] for r in rows], [max(r["error_m"], 1e-12) for r in rows], style, label=f, ms=5)
    ax.axhline(result["target_error_m"], color="0.4", ls=":", lw=1)
    ax.set_xlabel("integration wall time [s] (best of repeats)")
    ax.set_ylabel(r"final $|\hat p - \hat p_{ref}|$ [m]")
    sp = result["speedup"]
    ax.set_title(f"particle_static, {result['duration_s']:g} s: scipy best / project best at 1e-4 m = "
                 + (f"{sp:.2f}" if sp else "n/a"), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    _finish(fig, path)


def _silhouette(shape, axes: tuple[int, int], n: int = 120) -> np.ndarray:
    """The outline of a ball or an ellipsoid {c + L u : |u| <= 1} projected on the plane of ``axes``: the
    ellipse P c + (P L L^T P^T)^(1/2) (cos s, sin s)."""
    c, L = shape.frame()
    P = np.eye(3)[list(axes)]
    w, V = np.linalg.eigh(P @ L @ L.T @ P.T)
    s = np.linspace(0.0, 2.0 * np.pi, n)
    return (P @ c)[None, :] + (np.column_stack([np.cos(s), np.sin(s)]) * np.sqrt(np.maximum(w, 0.0))) @ V.T


def _draw_space(ax3, result, world) -> None:
    """The 3-D panel: every obstacle as a wireframe (known grey, unknown red), p_hat, p_av, start, source."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1)
    for o in world.obstacles:
        c, L = o.frame()
        X = sphere @ L.T + c
        ax3.plot_wireframe(X[..., 0], X[..., 1], X[..., 2], color="0.35" if o.known else "tab:red", lw=0.4,
                           alpha=0.6)
    ax3.plot(*result.p_hat.T, color="k", lw=1.4, label=r"ESC centre $\hat p$")
    ax3.plot(*result.source[0], "o", color="red", mfc="none", ms=8, mew=2, label="source")
    ax3.plot(*result.scenario.start, "x", color="k", ms=8, mew=2, label="start")
    if result.p_av is not None:
        ax3.plot(*result.p_av.T, "--", color="darkorange", lw=1.4, label=r"averaged model $p_{av}$")
    for name, set_label in zip("xyz", (ax3.set_xlabel, ax3.set_ylabel, ax3.set_zlabel)):
        set_label(f"{name} [m]")
    ax3.legend(loc="upper left", fontsize=8)


def _phi_slice(ax, nav_map, field, world) -> None:
    """Level sets of phi in the plane z = z_s through the source (NaN inside the obstacles' sections)."""
    ws = world.workspace
    g = np.linspace(-ws.radius, ws.radius, 200)
    X, Y = np.meshgrid(ws.center[0] + g, ws.center[1] + g)
    Z = np.full_like(X, field.position[2])
    inside = ws.beta(X, Y, Z) > 0
    for o in world.obstacles:
        inside &= o.beta(X, Y, Z) > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        values = np.where(inside, phi_field(nav_map, field, X, Y, Z, with_gradient=False)[0], np.nan)
    ax.contour(X, Y, values, levels=np.linspace(0.0, 1.0, 31)[1:-1] ** 1.5, cmap="viridis", linewidths=0.6)


def _projection(ax, result, world, axes: tuple[int, int]) -> None:
    """The path projected on the plane of ``axes``, with the wall's and the obstacles' silhouettes."""
    ws, names, sc = world.workspace, "xyz", result.scenario
    s = np.linspace(0, 2 * np.pi, 200)
    ax.plot(ws.center[axes[0]] + ws.radius * np.cos(s), ws.center[axes[1]] + ws.radius * np.sin(s), "k", lw=1.2)
    for o in world.obstacles:
        ax.fill(*_silhouette(o, axes).T, color="0.35" if o.known else "none", ec="0.35" if o.known else "tab:red",
                hatch=None if o.known else "///", zorder=3)
    ax.plot(result.q[:, axes[0]], result.q[:, axes[1]], color="0.6", lw=0.3, alpha=0.6, zorder=4)
    ax.plot(result.p_hat[:, axes[0]], result.p_hat[:, axes[1]], color="k", lw=1.4, zorder=5)
    if result.p_av is not None:
        ax.plot(result.p_av[:, axes[0]], result.p_av[:, axes[1]], "--", color="darkorange", lw=1.4, zorder=5)
    ax.plot(result.source[0, axes[0]], result.source[0, axes[1]], "o", color="red", mfc="none", ms=9, mew=2, zorder=6)
    ax.plot(sc.start[axes[0]], sc.start[axes[1]], "x", color="k", ms=9, mew=2, zorder=6)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[axes[0]]} [m]")
    ax.set_ylabel(f"{names[axes[1]]} [m]")
    ax.set_title(f"projection on {names[axes[0]]}-{names[axes[1]]}" + (
        r" ($\varphi$ at z = z$_s$)" if axes == (0, 1) else ""), fontsize=9)


def plot_trajectory_3d(result, path=None):
    """A run in space: the path in 3-D with the obstacles, and its three projections with the obstacles'
    silhouettes, the x-y one over the level sets of phi in the plane z = z_s through the source (at t = 0).
    Saved to ``path`` if given. Returns the Figure."""
    sc = result.scenario
    world = sc.make_world()
    fig = plt.figure(figsize=(11.0, 9.6), dpi=100)
    _draw_space(fig.add_subplot(2, 2, 1, projection="3d"), result, world)
    for k, axes in enumerate(((0, 1), (0, 2), (1, 2))):
        ax = fig.add_subplot(2, 2, k + 2)
        if axes == (0, 1):
            _phi_slice(ax, result.final_map, sc.make_source_field(), world)
        _projection(ax, result, world, axes)
    _title(fig, sc.name, _outcome(result.summary), fontsize=11)
    return _finish(fig, path)


def plot_newton_unicycle(runs: dict, H: float = 0.01, path=None):
    """Todorovski and Krstic's comparison (``analysis.unicycle_seeking.reproduction``): the Newton seeker's
    d(t) against 1 / H (and its 5 % band), and both seekers' distances to x* (the dither centre solid, the
    axle faint) at curvature H."""
    fig, (ax_d, ax_x) = plt.subplots(1, 2, figsize=(11.0, 4.2), dpi=110)
    newton = runs[("newton", H)]
    rec = newton["record"]
    ax_d.plot(rec["t"], rec["d"], color="C0", lw=1.2, label="d(t), Newton seeker")
    ax_d.axhline(1.0 / H, color="k", ls="--", lw=1, label=f"1 / H = {1.0 / H:g}")
    ax_d.axhspan(0.95 / H, 1.05 / H, color="0.85", zorder=0, label="within 5 %")
    settle = newton["d_settling_s"]
    if np.isfinite(settle):
        ax_d.axvline(settle, color="0.5", ls=":", lw=1, label=f"settled from {settle:.1f} s")
    ax_d.set_xlabel("t [s]")
    ax_d.set_ylabel("d")
    ax_d.set_title(f"the Hessian's inverse estimate, H = {H:g}", fontsize=10)
    ax_d.legend(fontsize=8, loc="lower right")
    ax_d.grid(True, alpha=0.3)
    for label, colour in (("newton", "C0"), ("gradient", "C3")):
        run = runs[(label, H)]
        t = run["record"]["t"]
        ax_x.semilogy(t, run["axle_distance"], color=colour, lw=0.5, alpha=0.35)
        ax_x.semilogy(t, run["distance"], color=colour, lw=1.4,
                      label=f"{label}: {run['distance_at'][20.0]:.3g} m at 20 s, {run['distance_at'][60.0]:.3g} m at 60 s")
    ax_x.set_xlabel("t [s]")
    ax_x.set_ylabel(r"distance to $x^*$ [m] (centre; axle faint)")
    ax_x.set_title("Newton against gradient forward-speed seeking", fontsize=10)
    ax_x.legend(fontsize=8, loc="lower left")
    ax_x.grid(True, which="both", alpha=0.3)
    return _finish(fig, path)

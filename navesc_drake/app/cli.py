"""The navesc command line: list, show, run, linearize, diagram, sweep and benchmark the scenarios.

Bad input gets one line on stderr naming the file, the field and the problem, exit status 2, and nothing
written under --out; the output paths are checked before anything runs, and a closed standard output is
refused first. Warnings (the theorem's assumptions not holding, a run predicted to take long) are printed,
and the run goes on. SIGTERM, like Ctrl-C, stops the command and cleans up what it was staging.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import errno
import hashlib
import io
import json
import math
import os
import re
import signal
import sys
import tempfile
import unicodedata
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from .output_folder import (check_output_folder, check_output_path, clear_stale_staging, made_parents, os_errors,
                            output_folder, staging_prefix)
from .progress import Progress
from .text import first_line

__all__ = ["EXIT_BAD_INPUT", "EXIT_TERMINATED", "main", "safe_name", "write_outputs"]

EXIT_BAD_INPUT = 2
EXIT_TERMINATED = 128 + signal.SIGTERM  # the shell's status for a process ended by SIGTERM
DESCRIPTION = ("Source seeking with scalar measurements among convex obstacles: navigation functions and "
               "extremum seeking as Drake systems. Commands: list, show, run, linearize, diagram, sweep, bench.")


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("navesc-drake")
    except PackageNotFoundError:
        return "unknown"


class _Parser(argparse.ArgumentParser):
    """argparse, with its errors on one line."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return v


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="navesc", description=DESCRIPTION)
    p.add_argument("--version", action="version", version=f"navesc {_version()}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.add_parser("list", help="the bundled scenarios")
    show = sub.add_parser("show", help="print a scenario's resolved YAML (copy it to start your own)")
    show.add_argument("scenario", help="a bundled name (navesc list) or a YAML file")
    run = sub.add_parser("run", help="simulate a scenario; write trajectory.csv, summary.json, trajectory.png")
    run.add_argument("scenario", help="a bundled name (navesc list) or a YAML file")
    run.add_argument("--duration", type=_positive_float, help="simulated seconds (default: the scenario's)")
    run.add_argument("--out", type=str, help="output folder (default: out/SCENARIO_NAME)")
    run.add_argument(
        "--implementation",
        choices=("fast", "modular"),
        default="fast",
        help="fast (default): the Diagram with its groups of LeafSystems compiled into C++ "
        "SymbolicVectorSystems; modular: the Python LeafSystems themselves",
    )
    run.add_argument(
        "--with-averaged",
        action="store_true",
        help="simulate the averaged model beside the loop: px_av, py_av in the CSV, its path in the figure",
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--html", nargs="?", const="", type=str, metavar="PATH",
                     help="also write a Meshcat replay as one offline HTML file (default: DIR/replay.html)")
    run.add_argument("--animate", type=Path, metavar="PATH.gif|.mp4",
                     help="also write an animation of the run (GIF always; MP4 needs ffmpeg)")
    lin = sub.add_parser(
        "linearize",
        help="averaged-model eigenvalues at the source (Linearize) and the true loop's Floquet exponents",
    )
    lin.add_argument("scenario", help="a bundled name (navesc list) or a YAML file")
    lin.add_argument("--json", action="store_true", help="print one JSON object")
    bench = sub.add_parser(
        "bench", help="work-precision benchmark on particle_static against scipy.integrate.solve_ivp, and the "
                      "real-time factor of every bundled scenario"
    )
    bench.add_argument("--quick", action="store_true", help="fewer tolerances, one repeat, short scaling")
    bench.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    bench.add_argument("--out", type=str, default=str(Path("out") / "bench"),
                       help="folder for work_precision.png and bench.json (default out/bench)")
    bench.add_argument("--no-scaling", action="store_true", help="skip the obstacle and duration scaling")
    bench.add_argument("--no-scenarios", action="store_true",
                       help="skip the real-time factor of every bundled scenario (about a minute)")
    sw = sub.add_parser(
        "sweep", help="a scenario over seeded random worlds and a parameter grid, in parallel; CSV and plots"
    )
    sw.add_argument("spec", help="a sweep spec (YAML), or a bundled one by name (random_worlds)")
    sw.add_argument("--out", type=str, required=True, help="folder for results.csv, summary.json and the plots")
    sw.add_argument("--scheduler", default="", help="a Dask scheduler address (default: local processes)")
    sw.add_argument("--workers", type=int, default=0, help="local processes (default: the spec's, 0 = one per core)")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    dia = sub.add_parser("diagram", help="render the scenario's Diagram graph to SVG or PNG")
    dia.add_argument("scenario", help="a bundled name (navesc list) or a YAML file")
    dia.add_argument("--out", type=Path, required=True, help="FILE.svg or FILE.png")
    dia.add_argument("--depth", type=int, default=1, help="levels of subdiagrams to expand (default 1)")
    dia.add_argument("--with-averaged", action="store_true", help="the side-by-side Diagram (loop + averaged model)")
    return p


def _warn(source: str, warnings) -> None:
    """Each warning (a line starting "note: " is a note) as one line on stderr, naming ``source``."""
    for w in warnings:
        kind = "" if w.startswith("note: ") else "warning: "
        print(f"navesc: {kind}{source}: {w}", file=sys.stderr)


def write_outputs(result, out: Path, html: Path | None = None, animation: Path | None = None,
                  flag: str = "--out") -> list[Path]:
    """Write trajectory.csv, summary.json and trajectory.png (and discoveries.png for an online map,
    wheel_speeds.png for a wheeled robot, tracking.png for a moving source) to ``out``, all or nothing; with ``html`` a Meshcat replay and
    with ``animation`` a GIF or MP4, each at its own path (in ``out`` or elsewhere). ``flag`` names ``out``
    in errors.

    Returns:
        The extra files written (the replay and the animation).
    """
    import matplotlib

    matplotlib.use("Agg")  # files only; no window
    from .plotting import (plot_discoveries, plot_tracking, plot_trajectory, plot_trajectory_3d, plot_wheel_speeds,
                           tracking_predictable)

    extras = [(p, kind) for p, kind in ((html, "html"), (animation, "animation")) if p is not None]
    with contextlib.ExitStack() as stack:  # unwinds the extras' staging files, then the folders made for them
        staged = []  # (temporary file beside its final path, final path, kind) of the extras outside the folder
        with output_folder(out, "run", flag) as tmp:
            cols = result.columns()
            with open(tmp / "trajectory.csv", "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(list(cols))
                rows = zip(*[c.tolist() for c in cols.values()])
                w.writerows([f"{v:.9g}" for v in row] for row in rows)
            (tmp / "summary.json").write_text(json.dumps(result.summary, indent=2) + "\n")
            in_space = result.q.shape[1] == 3
            (plot_trajectory_3d if in_space else plot_trajectory)(result, tmp / "trajectory.png")
            if result.map_state is not None and not in_space:  # in space trajectory.png shows the map
                plot_discoveries(result, tmp / "discoveries.png")
            if result.wheel_speeds is not None:
                plot_wheel_speeds(result, tmp / "wheel_speeds.png")
            if not in_space and tracking_predictable(result):
                plot_tracking(result, tmp / "tracking.png")
            for p, kind in extras:
                if p.parent.resolve() == out.resolve():
                    _write_extra(result, kind, tmp / p.name)
                    continue
                with os_errors("cannot write", FLAGS[kind], p):  # the extra's flag and path named
                    stack.enter_context(made_parents(p.parent))
                    staging = _staging_file(p)
                    stack.callback(staging.unlink, missing_ok=True)  # removed if the writing fails or is stopped
                    staged.append((staging, p, kind))
                    _write_extra(result, kind, staging)
        for staging, final, kind in staged:  # the folder is in place: each extra follows, one rename
            with os_errors("cannot write", FLAGS[kind], final):
                os.replace(staging, final)
    return [p for p, _ in extras]


def _staging_file(final: Path) -> Path:
    """A new hidden file beside ``final`` (in its existing folder), with a file's usual permissions (mkstemp
    makes it private), so that moving it there is one rename; the staging files that killed runs left for
    ``final`` are removed first."""
    clear_stale_staging(final.parent, final.name)
    fd, name = tempfile.mkstemp(prefix=staging_prefix(final.name), suffix=final.suffix, dir=final.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(name, 0o666 & ~umask)
    return Path(name)


FLAGS = {"html": "--html", "animation": "--animate"}


def _write_extra(result, kind: str, path: Path) -> Path:
    if kind == "html":
        from .replay import replay_html

        path.write_text(replay_html(result))
    else:
        from .animation import animate

        animate(result, path)
    return path


def _extra_paths(args, out: Path):
    """(replay path or None, animation path or None), checked before the run."""
    html = None
    if args.html is not None:
        html = Path(args.html) if args.html else out / "replay.html"
        if html.suffix != ".html":
            raise ScenarioError("the file name must end in .html", "--html", str(html))
    animation = args.animate
    if animation is not None:
        from .animation import check_path

        check_path(animation)
    given = [(p, flag) for p, flag in ((html, "--html"), (animation, "--animate")) if p is not None]
    for p, flag in given:
        with os_errors("cannot use", flag, p):  # a name too long, a folder on the way without permission
            same, is_dir = p.resolve() == out.resolve(), p.is_dir()
        if same:
            raise ScenarioError("is the output folder itself (--out)", flag, str(p))
        if is_dir:
            raise ScenarioError("is a folder; name a file", flag, str(p))
        if p.parent.resolve() != out.resolve():  # in the output folder: checked with it
            check_output_path(p, flag)
    return html, animation


NAME_BYTES = 100  # our choice: the bytes of a scenario's name kept in its folder's name (a name has at most 255)


def safe_name(name: str) -> str:
    """A scenario name made safe as one folder name: its letters and digits (in any script), '.', '-' and
    '_' kept, anything else (separators, spaces, leading dots) one '_', at most NAME_BYTES bytes; a name so
    changed ends in '-' and 8 hex digits of its hash, so that two names never share a folder."""
    cleaned = re.sub(r"[^\w.-]+", "_", unicodedata.normalize("NFC", name)).lstrip(".")
    kept = cleaned.encode()[:NAME_BYTES].decode("utf-8", "ignore")
    if kept == name:
        return kept or "scenario"
    return f"{kept or 'scenario'}-{hashlib.sha256(name.encode()).hexdigest()[:8]}"  # our choice: 8 hex digits


def _cmd_list(args) -> int:
    from ..config.loading import bundled_scenarios, load_scenario

    for name in bundled_scenarios():
        print(f"{name:26s} {load_scenario(name).description}")
    return 0


def _cmd_show(args) -> int:
    from ..config.loading import load_scenario, scenario_path

    scenario = load_scenario(args.scenario)
    print(f"# navesc show {args.scenario}: resolved from {scenario_path(args.scenario)}")
    print(scenario.to_yaml(), end="")
    return 0


def _cmd_run(args) -> int:
    from ..config.loading import load_scenario
    from ..sim.simulation import simulate, simulate_side_by_side
    from .text import run_line

    from ..config.validation import validate

    scenario = load_scenario(args.scenario)
    if args.duration is not None:  # the run's limits hold for the duration given here too
        scenario = validate(dataclasses.replace(scenario, duration=args.duration), "--duration")
    flag = "--out" if args.out is not None else DEFAULT_OUT
    out = _out_dir(args.out, Path("out") / safe_name(scenario.name or "scenario"), "run", flag)
    html, animation = _extra_paths(args, out)
    _warn(args.scenario, scenario.warnings())
    duration = args.duration if args.duration is not None else scenario.duration
    _warn_long_run(args.scenario, scenario, duration, args.implementation, args.with_averaged)
    bar = Progress(duration, "s", f"{scenario.name} (simulated time)", not args.quiet)
    result = (simulate_side_by_side if args.with_averaged else simulate)(
        scenario, duration=duration, implementation=args.implementation, progress=bar)
    bar.close()
    with os_errors("cannot write", flag, out):
        extras = write_outputs(result, out, html, animation, flag)
    print(f"{run_line(scenario.name, result.summary)} ({result.summary['run']['wall_time_s']:.2f} s wall) -> {out}"
          + "".join(f", {p}" for p in extras))
    return 0


DEFAULT_OUT = "the output folder out/NAME (from the scenario's name; choose another with --out)"


def _warn_long_run(source: str, scenario, duration: float, implementation: str, with_averaged: bool) -> None:
    """One line on stderr, before the run, if it is predicted to take long: the estimate and its cause."""
    from ..sim.cost import LONG_RUN_S, predict_wall_time

    estimate = predict_wall_time(scenario, duration, implementation, with_averaged)
    if estimate.seconds >= LONG_RUN_S:
        print(f"navesc: note: {source}: {estimate.field}: this run may take {estimate.shown()} "
              f"({estimate.reason}); running anyway", file=sys.stderr)


def _out_dir(given, default: Path | None, kind: str, flag: str = "--out") -> Path:
    """--out as given (it must name a folder), or the default, checked to take ``kind``'s outputs
    (``check_output_folder``, naming ``flag``)."""
    if given is not None and str(given).strip() in ("", "."):
        raise ScenarioError("must name a folder (got an empty path or the current folder)", "--out", repr(str(given)))
    out = default if given is None else Path(given)
    check_output_folder(out, kind, flag)
    return out


def _pairs(values) -> list:
    return [[float(np.real(v)), float(np.imag(v))] for v in values]


def _fmt(values) -> str:
    return ", ".join(f"{np.real(v):.6g}{np.imag(v):+.6g}i" if np.imag(v) else f"{np.real(v):.6g}" for v in values)


PLANT_MODEL = ("the true loop averaged over a dither period with p_hat frozen (the robot's limits as they act), "
               "and the robot's mean position as a state: d/dt [p_hat; q_bar] = [[0, A_plant], [-L, L]]")


NO_PLANT_MODEL = "not computed: the normalized loop's speed cap is not averaged with the plant"


def _cmd_linearize(args) -> int:
    from ..analysis.floquet import floquet_analysis
    from ..analysis.linearization import linearization_map, linearize_averaged, models_used
    from ..analysis.plant_averaging import linearize_averaged_with_plant
    from ..config.loading import load_scenario

    scenario = load_scenario(args.scenario)
    if not args.json:
        _warn(args.scenario, scenario.warnings())
    if getattr(scenario.esc.loop, "commands_twist", False):
        return _linearize_seeker(args, scenario)
    with _linearising(args.scenario, passed=ScenarioError):
        obstacle_map, map_used = linearization_map(scenario)
        if 0 < obstacle_map.k < 1:
            raise ScenarioError(f"k = {obstacle_map.k:g} < 1: at the source d(f0^k)/dq = k f0^(k-1) grad f0 is "
                                "inf times 0 to autodiff, so there is no Jacobian to report; use k >= 1",
                                "navigation.k", args.scenario)
        lin = linearize_averaged(scenario, obstacle_map)
        fl = floquet_analysis(scenario, obstacle_map=obstacle_map)
        with_plant = scenario.is_wheeled and not scenario.esc.is_normalized
        plant = linearize_averaged_with_plant(scenario, obstacle_map) if with_plant else None
    h = scenario.esc.h
    data = {
        "scenario": scenario.name,
        "model": models_used(scenario),
        "map": map_used,
        "source": lin.source.tolist(),
        "A": lin.A.tolist(),
        "A_closed_form": lin.A_closed_form.tolist(),
        "A_relative_difference": lin.relative_error,
        "averaged_eigenvalues": _pairs(lin.eigenvalues),
        "averaged_eigenvalues_closed_form": _pairs(lin.eigenvalues_closed_form),
        "period_s": fl.period,
        "state_names": fl.state_names,
        "orbit_initial_state": fl.orbit_initial_state.tolist(),
        "shooting_residuals": fl.newton_residuals,
        "monodromy": fl.monodromy.tolist(),
        "floquet_multipliers": _pairs(fl.multipliers),
        "floquet_exponents": _pairs(fl.exponents),
        "minus_h": -h,
    }
    if plant is not None:
        data["model"]["averaged_with_plant"] = PLANT_MODEL
        data["averaged_with_plant"] = {
            "eigenvalues": _pairs(plant.eigenvalues_full),
            "A_plant": plant.A.tolist(),
            "A_plant_eigenvalues": _pairs(plant.eigenvalues),
            "L": plant.L.tolist(),
            "L_eigenvalues": _pairs(np.linalg.eigvals(plant.L)),
            "dither_gain": plant.dither_gain,
            "phase_lag_deg": float(np.degrees(plant.phase_lag)),
        }
    elif scenario.is_wheeled:
        data["model"]["averaged_with_plant"] = NO_PLANT_MODEL
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    _print_linearization(scenario, data, lin, fl, plant)
    return 0


FAILURES = (RuntimeError, ValueError, ArithmeticError, np.linalg.LinAlgError)  # a computation that did not work


@contextlib.contextmanager
def _linearising(source: str, failures=FAILURES, passed=()):
    """A failure (``failures``, but not ``passed``) in the block as the one-line ScenarioError "cannot
    linearise this scenario" naming ``source``."""
    try:
        yield
    except passed:
        raise
    except failures as err:
        raise ScenarioError(f"cannot linearise this scenario: {first_line(err)}", "", source) from None


def _linearize_seeker(args, scenario) -> int:
    """A unicycle seeker: its averaged model in the turning coordinates beside the true loop's Floquet
    exponents (``analysis.unicycle_seeking``)."""
    from ..analysis.unicycle_seeking import seeker_floquet, seeker_prediction
    from ..sim.ring import has_ring

    if has_ring(scenario):
        return _linearize_ring(args, scenario)
    with _linearising(args.scenario):
        pred = seeker_prediction(scenario)
        fl = seeker_floquet(scenario)
    matched = fl.matching(pred.eigenvalues, scenario.esc.loop.omega0)
    data = {"scenario": scenario.name, "model": "averaged in the coordinates turning with the heading: "
            "zeta' = [[-k, omega0], [-omega0, 0]] zeta (model.unicycle_seeking)",
            "H": pred.H, "k": pred.k, "d_star": pred.d_star, "ring_radius_m": pred.ring_radius,
            "kappa": list(pred.kappa), "averaged_eigenvalues": _pairs(np.array(pred.eigenvalues)),
            "period_s": fl.period, "state_names": fl.state_names, "shooting_residuals": fl.newton_residuals,
            "floquet_multipliers": _pairs(fl.multipliers), "floquet_exponents": _pairs(fl.exponents),
            "floquet_matching_averaged": _pairs(matched)}
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    print(f"{scenario.name}: !{type(scenario.esc.loop).__name__}, {data['model']}")
    print(f"  H = {pred.H:.6g}, k = {pred.k:.6g} 1/s, d* = {pred.d_star:.6g}, axle's ring {pred.ring_radius:.4g} m")
    print(f"  averaged eigenvalues {_fmt(np.array(pred.eigenvalues))}")
    print(f"  Floquet exponents (T = {fl.period:.4g} s; Im modulo omega0) {_fmt(fl.exponents)}")
    print(f"  nearest the averaged: {_fmt(matched)}")
    return 0


def _linearize_ring(args, scenario) -> int:
    """A seeker that converges to a ring (``!TurnRate``): the averaged loop linearised about the ring beside
    the Floquet exponents of the true loop's relative periodic orbit on it (``analysis.unicycle_seeking``).
    That orbit exists for an isotropic field with nothing but the source in it (the loop measuring f0 of a
    quadratic with q_x = q_y); elsewhere only the averaged model is printed, and the reason."""
    from ..analysis.linearization import source_time_and_position
    from ..analysis.unicycle_seeking import ring_floquet, ring_prediction

    with _linearising(args.scenario, (ValueError, ArithmeticError)):
        pred = ring_prediction(scenario)
    if not math.isfinite(pred.radius):
        raise ScenarioError("cannot linearise this scenario: the averaged loop has no ring (C R_eff >= 0: the "
                            "turn-rate law climbs J instead of descending it)", "esc.C", args.scenario)
    data = {"scenario": scenario.name, "model": "averaged about the ring in (rho, beta, nu): "
            "model.unicycle_seeking.angular_ring_matrix",
            "H": pred.H, "ring_radius_m": pred.radius, "mean_speed_m_s": pred.speed,
            "effective_offset_m": pred.effective_offset, "A": pred.matrix,
            "first_order_pair": _pairs(np.array([1j * pred.frequency, -1j * pred.frequency])),
            "averaged_eigenvalues": _pairs(np.array(pred.eigenvalues))}
    floquet_why = None
    if getattr(scenario.esc.loop, "measure", "phi") != "f0" or scenario.world.obstacles:
        floquet_why = ("the ring is a relative periodic orbit only for an isotropic field with nothing else in "
                       "it: measure f0 of a quadratic with q_x = q_y and no obstacles")
    else:
        try:
            fl = ring_floquet(scenario)
        except FAILURES as err:
            floquet_why = f"the shooting failed: {first_line(err)}"
        else:
            orbit = fl.orbit_initial_state[[fl.state_names.index("x"), fl.state_names.index("y")]]
            centre = source_time_and_position(scenario)[1]
            matched = fl.matching(pred.eigenvalues, scenario.esc.omega)
            data.update({"period_s": fl.period, "state_names": fl.state_names, "shooting_residuals": fl.newton_residuals,
                         "orbit_radius_m": float(np.linalg.norm(orbit - centre)),
                         "floquet_multipliers": _pairs(fl.multipliers), "floquet_exponents": _pairs(fl.exponents),
                         "floquet_matching_averaged": _pairs(matched)})
    if floquet_why:
        data["floquet_not_computed"] = floquet_why
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    print(f"{scenario.name}: !{type(scenario.esc.loop).__name__}, {data['model']}")
    print(f"  H = {pred.H:.6g}, ring radius rho* = {pred.radius:.4g} m, mean speed {pred.speed:.4g} m/s, "
          f"R_eff = {pred.effective_offset:.4g} m")
    print(f"  first order (neutral) +-{pred.frequency:.4g}j;  averaged eigenvalues {_fmt(np.array(pred.eigenvalues))}")
    if floquet_why:
        print(f"  Floquet exponents: not computed: {floquet_why}")
    else:
        print(f"  Floquet exponents (T = {data['period_s']:.4g} s, the turn about the source taken out) "
              f"{_fmt(fl.exponents)}; orbit radius {data['orbit_radius_m']:.4g} m")
        print(f"  nearest the averaged: {_fmt(matched)}")
    return 0


def _print_linearization(scenario, data, lin, fl, plant) -> None:
    map_used, h = data["map"], scenario.esc.h
    np.set_printoptions(precision=6, suppress=False)
    print(f"{scenario.name}: on {map_used['used']} (k = {map_used['k']:g}, {map_used['obstacles']} obstacles)")
    print(f"{data['model']['averaged']}, linearised at p* = {lin.source.tolist()}")
    how = "central differences" if scenario.esc.loop.name in ("newton", "attenuating") else "Drake Linearize"
    print(f"  A ({how}){' ' * (15 - len(how))} = {lin.A.tolist()}")
    print(f"  A (closed form)     = {lin.A_closed_form.tolist()}   relative difference {lin.relative_error:.2e}")
    print(f"  eigenvalues: {_fmt(lin.eigenvalues)}   closed form: {_fmt(lin.eigenvalues_closed_form)}")
    if plant is not None:
        print(f"with the {scenario.robot.name} in the loop: {PLANT_MODEL}")
        print(f"  the sensor sees {plant.dither_gain:.3f} of the dither, {np.degrees(plant.phase_lag):.1f} deg "
              f"late; A_plant eigenvalues {_fmt(plant.eigenvalues)}; L eigenvalues {_fmt(np.linalg.eigvals(plant.L))}")
        print(f"  eigenvalues (p_hat, q_bar): {_fmt(plant.eigenvalues_full)}")
    elif scenario.is_wheeled:
        print(f"with the {scenario.robot.name} in the loop: {NO_PLANT_MODEL}")
    print(f"true loop: {data['model']['floquet']}; state ({', '.join(fl.state_names)}), periodic orbit by shooting "
          f"over T = {fl.period:.6g} s (the loop's period)")
    print(f"  orbit x(t0) = {fl.orbit_initial_state.tolist()}   Newton residuals {', '.join(f'{r:.1e}' for r in fl.newton_residuals)}")
    print(f"  monodromy M = {fl.monodromy.tolist()}")
    print(f"  Floquet multipliers: {_fmt(fl.multipliers)}")
    print(f"  Floquet exponents log(mu)/T: {_fmt(fl.exponents)}   (compare -h = {-h:g} and the averaged eigenvalues)")


def _cmd_bench(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from ..analysis.benchmark import run_benchmark
    from .bench_report import format_table
    from .plotting import plot_work_precision

    args.out = _out_dir(args.out, None, "bench")
    progress = None if args.json else (lambda line: print(line, file=sys.stderr))
    result = run_benchmark(quick=args.quick, with_scaling=not args.no_scaling, progress=progress,
                           with_scenarios=not args.no_scenarios)
    with os_errors("cannot write", "--out", args.out), output_folder(args.out, "bench") as tmp:
        (tmp / "bench.json").write_text(json.dumps(result, indent=2, default=float) + "\n")
        plot_work_precision(result, tmp / "work_precision.png")
    if args.json:
        print(json.dumps(result, indent=2, default=float))
    else:
        print(format_table(result))
        print(f"-> {args.out / 'bench.json'}, {args.out / 'work_precision.png'}")
    return 0


def _cmd_diagram(args) -> int:
    from ..config.loading import load_scenario
    from ..wiring.diagrams import build_diagram, build_side_by_side
    from .rendering import FORMATS, render_diagram

    if args.out.suffix not in FORMATS:
        raise ScenarioError("the file name must end in .svg or .png", "--out", str(args.out))
    if args.depth < 0:
        raise ScenarioError(f"must be >= 0, got {args.depth}", "--depth", "<command line>")
    scenario = load_scenario(args.scenario)
    check_output_path(args.out, "--out")
    with os_errors("cannot use", "--out", args.out):
        if args.out.is_dir():
            raise ScenarioError("is a folder; name a file", "--out", str(args.out))
    diagram = (build_side_by_side if args.with_averaged else build_diagram)(scenario).diagram
    with os_errors("cannot write", "--out", args.out), made_parents(args.out.parent):
        render_diagram(diagram, args.out, max_depth=min(args.depth, 2**31 - 1))  # deeper than any Diagram
    print(f"{scenario.name}: diagram -> {args.out}")
    return 0


def _cmd_sweep(args) -> int:
    import time

    from ..config.sweep_spec import WORKERS_PER_CORE, load_sweep, max_workers
    from .sweep import execute, label, summarize_rows, write
    from .text import length

    sweep = load_sweep(args.spec)
    args.out = _out_dir(args.out, None, "sweep")
    if not 0 <= args.workers <= max_workers():
        raise ScenarioError(f"must be from 0 (one per core) to {max_workers()} ({WORKERS_PER_CORE} per core of this "
                            f"machine), got {args.workers}", "--workers", args.spec)
    _warn_sweep(args.spec, sweep)
    t0 = time.perf_counter()
    rows = execute(sweep, scheduler=args.scheduler, workers=args.workers, progress=not args.quiet)
    summary = summarize_rows(sweep, rows)
    wall = time.perf_counter() - t0
    with os_errors("cannot write", "--out", args.out):
        write(sweep, rows, summary, args.out, wall)
    print(f"{sweep.spec.name}: {len(rows)} runs of {sweep.base.name} on {sweep.spec.worlds.count} random worlds "
          f"({sweep.spec.duration:g} s each) in {wall:.1f} s wall")
    print(f"{'grid point':<36} {'reached':>9} {'rate':>6} {'collided':>8} {'median t':>9} {'min clear':>9}")
    for p in summary:
        med = "-" if p["median_time_to_reach_s"] is None else f"{p['median_time_to_reach_s']:.1f} s"
        print(f"{label(sweep, p['params']):<36} {p['reached']:>4}/{p['runs']:<4} {100 * p['success_rate']:>5.0f}% "
              f"{p['collisions']:>8} {med:>9} {length(p['min_clearance_m']):>10}")
        if p["errors"]:
            print(f"  {p['errors']} run(s) failed; see the status column of results.csv")
        if p["map_entries"] is not None:
            print(f"  map: {p['map_entries']} entries for {p['unknown_obstacles']} obstacles, "
                  f"{p['obstacles_matched']} matched, {p['duplicates']} duplicates, {p['phantoms']} phantoms")
    print(f"-> {args.out}")
    return 0


def _warn_sweep(source: str, sweep) -> None:
    """The warnings ``navesc run`` prints, for the runs of a sweep: each distinct one once, from the first world
    of every grid point checked at load."""
    from ..config.sweep_spec import MAX_CHECKED_POINTS

    scenarios = [sweep.scenario(params, sweep.seeds[0]) for params in (sweep.points or [{}])[:MAX_CHECKED_POINTS]]
    _warn(source, dict.fromkeys(w for sc in scenarios for w in sc.warnings()))


def _silence_stdout() -> None:
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, io.UnsupportedOperation):  # a stdout without a descriptor (captured)
        pass


class _Terminated(BaseException):
    """SIGTERM, raised where the program is when it arrives, so that every cleanup runs (as for Ctrl-C)."""


def _on_sigterm(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a second one does not interrupt the cleanup
    raise _Terminated()


def _open_closed_streams() -> None:
    """Put /dev/null on standard input and error if the caller closed them (``<&-``, ``2>&-``), so that no
    file navesc opens takes their descriptor (and a library's message to stderr cannot land in an output)."""
    for fd, name, mode in ((0, "stdin", "r"), (2, "stderr", "w")):
        if getattr(sys, name) is None:
            null = os.open(os.devnull, os.O_RDWR)
            if null != fd:
                os.dup2(null, fd)
                os.close(null)
            setattr(sys, name, open(fd, mode, closefd=False))


def _handle_sigterm():
    """Install the SIGTERM handler; return how to restore the previous one (nothing off the main thread)."""
    try:
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread: signals are not ours to handle
        return lambda: None
    return lambda: signal.signal(signal.SIGTERM, previous)


def main(argv=None) -> int:
    """The ``navesc`` command: run ``argv`` (default: the process's) and return the exit status (0; 2 for
    bad input, with one line on stderr; 130 when interrupted, 143 when terminated)."""
    _open_closed_streams()
    if sys.stdout is None:  # `navesc ... >&-`: nothing could be printed
        print("navesc: error: standard output: is closed; to discard it, send it to /dev/null (>/dev/null)",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    args = _parser().parse_args(argv)
    restore = _handle_sigterm()
    try:
        return _dispatch(args)
    except BaseException as err:
        # SIGTERM arriving inside a library's C code can surface as another error raised "during handling"
        # of ours (SystemError, an OSError of a half-written file): the run was terminated all the same
        if not _terminated(err):
            raise
        print("navesc: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    finally:
        restore()


def _terminated(err: BaseException) -> bool:
    """Whether ``err`` is our SIGTERM, or an error raised while handling it (its cause or context chain)."""
    seen = set()
    while err is not None and id(err) not in seen:
        if isinstance(err, _Terminated):
            return True
        seen.add(id(err))
        err = err.__cause__ or err.__context__
    return False


def _dispatch(args) -> int:
    """Run the command, its failures as one line and an exit status."""
    command = {
        "list": _cmd_list,
        "show": _cmd_show,
        "run": _cmd_run,
        "linearize": _cmd_linearize,
        "bench": _cmd_bench,
        "diagram": _cmd_diagram,
        "sweep": _cmd_sweep,
    }
    try:
        status = command[args.command](args)
        sys.stdout.flush()  # a full or closed stdout fails here, inside the handlers, not at exit
        return status
    except BrokenPipeError:  # e.g. `navesc list | head -1`: the reader left; no traceback
        _silence_stdout()
        return 0
    except (ScenarioError, OSError) as err:
        if _terminated(err):  # e.g. an extra's write cut short by SIGTERM: terminated, not bad input
            raise
        if isinstance(err, OSError):  # a path the system refuses (too long, no permission), or a full stdout
            if err.filename is None and err.errno not in (errno.ENOSPC, errno.EIO):
                raise  # neither a path nor the output stream: a fault of the program, with its traceback
            if err.filename is None:
                _silence_stdout()  # its buffer cannot be written: nothing more is tried at exit
            where = f"{err.filename}: " if err.filename is not None else "standard output: "
            err = f"{where}{err.strerror or err}"
        print(f"navesc: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("navesc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

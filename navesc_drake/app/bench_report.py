"""The benchmark's table, as ``navesc bench`` prints it."""

from __future__ import annotations

__all__ = ["format_table"]


def format_table(result: dict) -> str:
    """The rows, the time at the target error per method, the headline ratio and the scaling fits."""
    width = max([len("settings")] + [len(r["label"]) for r in result["rows"]])  # never cut a setting off
    lines = [f"{'method':22s} {'settings':{width}s} {'wall [s]':>9s} {'setup [s]':>9s} {'evals':>7s} {'error [m]':>10s}"]
    for r in result["rows"]:
        lines.append(f"{r['family']:22s} {r['label']:{width}s} {r['wall_s']:9.4f} {r['setup_s']:9.3f} "
                     f"{r['evaluations']:7d} {r['error_m']:10.2e}")
    lines.append("")
    for f, v in result["time_at_target_s"].items():
        lines.append(f"  time to reach {result['target_error_m']:g} m: {f:22s} " + (f"{v:.4f} s" if v else "not reached"))
    sp = result["speedup"]
    lines.append(f"headline: scipy best {result['scipy_best_s']:.4f} s / project best {result['project_best_s']:.4f} s"
                 f" = {sp:.2f}x at {result['target_error_m']:g} m" if sp else "headline: n/a")
    lines.append(f"discretised ESC (omega_s = 10 omega): {result['discrete_realtime_factor']:.0f} x real time")
    if "scaling" in result:
        for key, unit in (("obstacles", "obstacles"), ("simulated_time", "s simulated")):
            fit = result["scaling"][key]["fit"]
            pts = ", ".join(f"{r.get('obstacles', r['simulated_s']):g}: {r['wall_s']:.3f} s" for r in result["scaling"][key]["rows"])
            lines.append(f"scaling with {unit}: {pts}; linear fit R^2 = {fit['r_squared']:.4f}, "
                         f"log-log slope {fit['loglog_slope']:.2f}")
    lines += _logged_lines(result.get("logged"))
    lines += _scenario_lines(result.get("scenarios"))
    return "\n".join(lines)


def _logged_lines(logged) -> list[str]:
    if not logged:
        return []
    lines = ["", f"simulate() against scipy, {logged['duration_s']:g} s of {logged['scenario']}, both logging every "
             f"{logged['log_period_s']:g} s (best time at each final error):"]
    for target, row in logged["at_error"].items():
        p, s, sp = row["project_s"], row["scipy_s"], row["speedup"]
        lines.append(f"  <= {target} m: simulate() " + (f"{p:.4f} s" if p else "not reached") + ", scipy "
                     + (f"{s:.4f} s" if s else "not reached") + (f" -> {sp:.2f}x" if sp else ""))
    return lines


def _scenario_lines(rows) -> list[str]:
    if not rows:
        return []
    lines = ["", "every bundled scenario as `navesc run NAME` runs it (its settings, its logging):",
             f"{'scenario':28s} {'robot':9s} {'map':10s} {'loop':10s} {'path':8s} {'simulated':>9s} {'wall [s]':>9s} "
             f"{'x real time':>11s} {'steps':>7s}"]
    for r in rows:
        lines.append(f"{r['scenario']:28s} {r['robot']:9s} {r['map']:10s} {r['loop']:10s} {r['path']:8s} "
                     f"{r['simulated_s']:8.4g}s {r['wall_s']:9.3f} {r['realtime_factor']:11.4g} {r['steps']:7d}")
    return lines

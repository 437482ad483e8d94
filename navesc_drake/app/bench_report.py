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
    return "\n".join(lines)

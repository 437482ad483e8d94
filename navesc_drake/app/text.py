"""Numbers as a person reads them: lengths with the precision that shows them, times of events; an error's
first line."""

from __future__ import annotations

__all__ = ["first_line", "length", "run_line"]


def first_line(err: BaseException, width: int = 200) -> str:
    """An error's first line, at most ``width`` characters (its type's name if it has no message)."""
    return (str(err).splitlines() or [type(err).__name__])[0][:width]


def length(v: float | None) -> str:
    """A length with the precision that shows it: mm below 1 cm ("0.337 mm", not "0.000 m"), m with three
    decimals above, and m in scientific notation below a micrometre (a contact's -4.9e-07 m)."""
    if v is None:
        return "-"
    if abs(v) < 1e-6:
        return f"{v:.2g} m"
    if abs(v) < 0.01:
        return f"{1e3 * v:.3f} mm"
    return f"{v:.3f} m"


def run_line(name: str, s: dict) -> str:
    """The one stdout line of ``navesc run``: reached, error, time to reach, clearance, and a stop."""
    ttr = "-" if s["time_to_reach_s"] is None else f"{s['time_to_reach_s']:.1f} s"
    head = f"{name}: reached={s['reached']} final_error={length(s['final_error_m'])} time_to_reach={ttr} " \
           f"min_clearance={length(s['min_clearance_m'])}"
    if s.get("status") in ("collided", "left_workspace"):
        return f"{head} {s['status']} at t = {s['stop_time_s']:.6g} s"
    if s.get("stopped_when_reached_s") is not None:
        return f"{head} collided={s['collided']} stopped when reached at t = {s['stopped_when_reached_s']:.1f} s"
    return f"{head} collided={s['collided']}"

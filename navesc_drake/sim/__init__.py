"""Running: ``simulate`` and its variants on the three implementations (fast, compiled, modular), the
fast path's compiled Diagram, and the Result with its summary."""

from .result import Result, summarize
from .simulation import simulate, simulate_continuous_and_discrete, simulate_side_by_side

__all__ = ["Result", "simulate", "simulate_continuous_and_discrete", "simulate_side_by_side", "summarize"]

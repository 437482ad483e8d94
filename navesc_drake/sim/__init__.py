"""Running: ``simulate`` and its variants on the two paths (fast: the Diagram with its groups compiled,
run by the event runner; modular: the Diagram itself), and the Result with its summary."""

from .result import Result, summarize
from .simulation import simulate, simulate_continuous_and_discrete, simulate_side_by_side

__all__ = ["Result", "simulate", "simulate_continuous_and_discrete", "simulate_side_by_side", "summarize"]

"""Wiring: the builders that connect the LeafSystems into the paper's loop (``esc_loop``), the averaged
model (``averaged``), the Diagrams the project simulates (``diagrams``), the variant registries
(``loops``, ``robots``), the one table of system and port names (``names``), and the same Diagram with
its groups compiled (``compiled_loop``, on the ``compiler``), the agent's map in slots (``map_slots``)."""

from .averaged import AveragedLoop, add_averaged_model
from .diagrams import Built, build_continuous_and_discrete, build_diagram, build_probe_loop, build_side_by_side
from .esc_loop import EscLoop, add_esc_loop, add_measurement

__all__ = [
    "AveragedLoop", "Built", "EscLoop", "add_averaged_model", "add_esc_loop", "add_measurement",
    "build_continuous_and_discrete", "build_diagram", "build_probe_loop", "build_side_by_side",
]

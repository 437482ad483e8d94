"""The one error type users see: bad input, reported as one line naming the file, the field and the problem."""

from __future__ import annotations

__all__ = ["ScenarioError"]


class ScenarioError(ValueError):
    """Bad scenario input. ``str(err)`` is ``FILE: FIELD: problem``."""

    def __init__(self, problem: str, field: str = "", source: str = "<scenario>"):
        self.problem = problem
        self.field = field
        self.source = source
        where = f"{source}: {field}" if field else source
        super().__init__(f"{where}: {problem}")

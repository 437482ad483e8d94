"""Progress on stderr, with one library (tqdm): a live bar on a terminal; elsewhere nothing until a single
final line, so logs of CI runs and pipes are not flooded with updates."""

from __future__ import annotations

import sys
import time

from tqdm import tqdm

__all__ = ["Progress"]


class Progress:
    """A progress bar for ``total`` units (simulated seconds of a run, or runs of a sweep).

    ``fraction(f)`` reports the share done (the simulator's callback); ``update_to(n)`` the units done;
    ``close()`` ends the bar (off a terminal: prints the one final line).
    """

    def __init__(self, total: float, unit: str, desc: str, enabled: bool = True):
        self.total, self.unit, self.desc = total, unit, desc
        self.enabled = enabled
        self.tty = sys.stderr.isatty()
        self.t0 = time.perf_counter()
        self.done = 0.0
        self.bar = tqdm(total=total, unit=unit, desc=desc, file=sys.stderr, leave=True, dynamic_ncols=True,
                        disable=not (enabled and self.tty), bar_format=None)

    def update_to(self, n: float) -> None:
        """Report ``n`` units done."""
        self.bar.update(n - self.done)
        self.done = n

    def fraction(self, f: float) -> None:
        """Report the share ``f`` of the total done (the simulator's progress callback)."""
        self.update_to(round(f * self.total, 6))

    __call__ = fraction

    def close(self) -> None:
        """End the bar; off a terminal, print the one final line."""
        self.bar.close()
        if self.enabled and not self.tty:
            print(f"{self.desc}: {self.done:g}/{self.total:g} {self.unit} in {time.perf_counter() - self.t0:.1f} s",
                  file=sys.stderr)

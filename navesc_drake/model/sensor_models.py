"""The sensor models' maths, scalar-generic (float, AutoDiffXd, Expression): what a real sensor does to the
measured y before the agent's transform f0 = g(y).

* quantisation to a step Delta (RSSI in whole dBm): Q(y) = Delta floor(y / Delta + 1/2), y rounded to the
  nearest multiple of Delta (halves up);
* dropouts: a sample is lost with probability p, the draws from a linear congruential generator on exact
  integers held in a float,

      s[k+1] = (A s[k] + B) mod M,   u[k] = s[k] / M in [0, 1),   kept[k] = floor(u[k] - p + 1) in {0, 1},

  A = 16598013, B = 12820163, M = 2^24 (full period M: B odd, A = 1 mod 4). A s + B < 2^53, so every value is
  an integer that a double holds exactly: the Python and the compiled C++ evaluations give the same draws
  bit for bit, whatever order they add in. s[0] comes from the seed (``dropout_state``);
* a zero-order hold and a latency need no maths beyond the held state (``systems.sensing``).
"""

from __future__ import annotations

from .scalar import floor as _floor

__all__ = ["LCG_A", "LCG_B", "LCG_M", "dropout_draw", "dropout_kept", "dropout_next", "dropout_state", "quantize"]

LCG_A = 16598013.0  # the multiplier (Visual Basic's generator, 1140671485 mod 2^24)
LCG_B = 12820163.0  # the increment (odd)
LCG_M = 16777216.0  # 2^24


def quantize(y, step: float):
    """Q(y) = step floor(y / step + 1/2): y to the nearest multiple of ``step`` (a half rounds up)."""
    return step * _floor(y / step + 0.5)


def dropout_state(seed: int) -> float:
    """s[0] of the seed: the seed's 24 low bits scrambled by three steps of the generator (so that seeds
    0, 1, 2 ... start far apart in the sequence)."""
    s = float(int(seed) % int(LCG_M))
    for _ in range(3):
        s = float(dropout_next(s))
    return s


def dropout_next(s):
    """s[k+1] = (A s[k] + B) mod M, exact on integers below M."""
    v = LCG_A * s + LCG_B
    return v - LCG_M * _floor(v / LCG_M)


def dropout_draw(s):
    """u[k] = s[k] / M, uniform on [0, 1)."""
    return s / LCG_M


def dropout_kept(s, probability: float):
    """kept[k] = floor(u[k] - p + 1): 1 if u[k] >= p (the sample arrives), 0 if u[k] < p (it is lost)."""
    return _floor(dropout_draw(s) - probability + 1.0)

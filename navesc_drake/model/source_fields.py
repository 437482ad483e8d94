"""What the agent measures of the source, and how it turns the measurement into a potential.

Each field is a measurement y(p) = h(r2) (+ S(p) for the shadowed RSSI), a function of the squared distance
r2 = |p - p_s|^2 to the source, and the agent's transform g with f0 = g(y) >= 0, zero only at the source,
computed with the agent's own estimates of the parameters (``*_est``; the truth by default):

* ``QuadraticField``: y = sum_i q_i (p_i - p_s,i)^2 (the paper's Eq. (J)), g(y) = y;
* ``GaussianField``: y = peak exp(-r2 / (2 sigma^2)),  g(y) = -2 sigma_e^2 log(y / peak_e);
  with the truth g(y(p)) = r2; otherwise (sigma_e / sigma)^2 r2 - 2 sigma_e^2 log(peak / peak_e);
* ``InverseSquareField`` (light): y = intensity / (r2 + floor),  g(y) = intensity_e / y - floor_e;
  with the truth g(y(p)) = r2; otherwise (I_e / I) (r2 + floor) - floor_e;
* ``LogDistanceField`` (RSSI, dBm): the log-distance path loss smoothed at the source by
  d -> sqrt(d^2 + d0^2),

      y = p0 - 10 n log10(sqrt(r2 + d0^2) / d0) + S(p) = p0 - 5 n log10((r2 + d0^2) / d0^2) + S(p),

  which is p0 at the source and p0 - 10 n log10(d / d0) + O(d0^2 / d^2) far from it;
  g(y) = d0_e^2 (10^((p0_e - y) / (5 n_e)) - 1), the inverted path loss (= r2 with the truth and S = 0).
  The shadowing S is a smooth random field, random Fourier features of the Gaussian kernel:

      S(p) = s sqrt(2 / M) sum_j cos(w_j . p + b_j),  w_j ~ N(0, I / l^2),  b_j ~ U[0, 2 pi),

  so that E S = 0 and E S(p) S(p') = s^2 exp(-|p - p'|^2 / (2 l^2)) over the seeds (s = ``shadowing_db``,
  l = ``correlation_m``, M = ``FEATURES``); it is fixed in the world (not carried with a moving source).
* ``PlumeField`` (a gas or an odour in a wind): y = Q / (4 pi K r_e) exp(-a (r_e - s)) + b, the steady
  advection-diffusion of a point source (``PlumeField``'s docstring), not radial; g as the inverse square's.

The agent takes f0 = max(g(y), 0): the navigation function needs f0 >= 0, and g(y) < 0 where the
measurement exceeds what the agent's model allows at the source (shadowing, a wrong estimate, noise), a
set on which f0 = 0 and phi = 0 (a plateau of minima, not the source alone). With the truth and no
shadowing g(y(p)) = r2 >= 0 and the max changes nothing. The gradient of f0 is the chain rule,
grad f0 = H(g) g'(y) (2 h'(r2) (p - p_s) + grad S(p)), H the unit step (1 for g > -G_ROUNDING, so that
the rounding of g = 0 at the source keeps the gradient), in closed form. Every function is scalar-generic (float, numpy arrays, AutoDiffXd, Expression): pydrake.math
for exp, log, pow, sin and cos, numpy for arrays. A measurement noise w (additive on y, in the units of y)
enters as ``f0 = g(y + w)``; the Gaussian's and the inverse square's transforms read max(y, tiny), so a
noisy reading at or below 0 gives a large finite f0, not NaN (tiny = ``Y_FLOOR`` times the estimated peak).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pydrake.math as dmath
from pydrake.autodiffutils import AutoDiffXd
from pydrake.symbolic import Expression, if_then_else

from .scalar import cos as _cos, exp as _exp, log as _log, sin as _sin, sqrt as _sqrt, total

__all__ = ["FEATURES", "G_ROUNDING", "GaussianField", "InverseSquareField", "LogDistanceField", "PlumeField", "QuadraticField", "Shadowing",
           "Y_FLOOR"]

FEATURES = 128  # our choice: random Fourier features of the shadowing (its spectrum's samples)
Y_FLOOR = 1e-300  # our choice: the smallest y the transforms take the log or the inverse of, relative to peak
LN10 = math.log(10.0)
G_ROUNDING = 1e-12  # our choice [m^2]: a g(y) above -1e-12 counts as >= 0 for the gradient (rounding at the source)


def _is_array(v) -> bool:
    return isinstance(v, np.ndarray)


def _max(v, lo):
    return np.maximum(v, lo) if _is_array(v) else dmath.max(v, lo)


def _where_positive(g, v):
    """v where g > -G_ROUNDING, else 0: the gradient of max(g, 0), H(g) grad g, with H = 1 at g = 0 and on the
    rounding of g there (at the source g(y(p_s)) is 0 up to a few ulps, and the gradient's Jacobian there,
    the Hessian of f0 that a linearization reads, is the side g >= 0's)."""
    if _is_array(g) or _is_array(v):
        return np.where(g > -G_ROUNDING, v, 0.0)
    if isinstance(g, Expression):
        return if_then_else(g > -G_ROUNDING, v, 0.0 * v)
    value = g.value() if isinstance(g, AutoDiffXd) else g
    return v if value > -G_ROUNDING else 0.0 * v


def _r2(d):
    return total(di * di for di in d)


@dataclasses.dataclass(frozen=True)
class QuadraticField:
    """y = f0 = sum_i q_i (p_i - p_s,i)^2; the transform is the identity."""

    q: tuple
    identity = True

    def goal_offset(self, n: int) -> tuple:
        """Where f0 = 0, from the source: at it."""
        return (0.0,) * n

    @property
    def weights(self) -> tuple:
        """The q of the quadratic f0 ~ sum_i q_i d_i^2 near the source (here exactly)."""
        return tuple(self.q)

    def measure(self, p, d):
        return total(qi * di * di for qi, di in zip(self.q, d))

    def transform(self, y):
        return y

    def f0(self, p, d, noise=None):
        y = self.measure(p, d)
        return y if noise is None else y + noise

    def grad_f0(self, p, d):
        return tuple(2.0 * qi * di for qi, di in zip(self.q, d))


class _Transformed:
    """f0 = max(g(y), 0): what the fields with a transform g share."""

    identity = False

    def f0_of(self, y):
        """f0 = max(g(y), 0) of a measured y."""
        return _max(self.transform(y), 0.0)

    def f0(self, p, d, noise=None):
        """f0 = max(g(y(p) + noise), 0)."""
        y = self.measure(p, d)
        return self.f0_of(y if noise is None else y + noise)


@dataclasses.dataclass(frozen=True)
class _Radial(_Transformed):
    """y = h(r2) (+ S(p)), f0 = g(y): the chain rule shared by the radial fields."""

    def goal_offset(self, n: int) -> tuple:
        """Where f0 = 0 with the estimates right, from the source: at it (a radial field)."""
        return (0.0,) * n

    def shadow(self, p):
        return None

    def grad_shadow(self, p):
        return None

    def measure(self, p, d):
        y = self.h(_r2(d))
        s = self.shadow(p)
        return y if s is None else y + s

    def grad_f0(self, p, d):
        """grad f0 = H(g) g'(y) (2 h'(r2) d + grad S), noise-free (H the unit step of g(y))."""
        r2 = _r2(d)
        y = self.measure(p, d)
        slope = self.transform_slope(y)
        dy_dr2, grad_s = self.h_slope(r2), self.grad_shadow(p)
        dy = [2.0 * dy_dr2 * di for di in d]  # dy/dp = 2 h'(r2) d (+ grad S)
        if grad_s is not None:
            dy = [o + e for o, e in zip(dy, grad_s)]
        g = self.transform(y)
        return tuple(_where_positive(g, slope * v) for v in dy)

    def weights_for(self, n: int) -> tuple:
        return (self.scale,) * n


@dataclasses.dataclass(frozen=True)
class GaussianField(_Radial):
    """y = peak exp(-r2 / (2 sigma^2)); f0 = -2 sigma_e^2 log(max(y, tiny) / peak_e)."""

    peak: float = 1.0
    sigma: float = 1.0
    peak_est: float = 1.0
    sigma_est: float = 1.0

    def h(self, r2):
        return self.peak * _exp(-r2 / (2.0 * self.sigma**2))

    def h_slope(self, r2):
        return -self.h(r2) / (2.0 * self.sigma**2)

    def transform(self, y):
        return -2.0 * self.sigma_est**2 * _log(_max(y, Y_FLOOR * self.peak_est) / self.peak_est)

    def transform_slope(self, y):
        return -2.0 * self.sigma_est**2 / _max(y, Y_FLOOR * self.peak_est)

    @property
    def scale(self) -> float:
        """d f0 / d r2 (a constant): (sigma_e / sigma)^2."""
        return (self.sigma_est / self.sigma) ** 2

    @property
    def offset(self) -> float:
        """f0 at the source: -2 sigma_e^2 log(peak / peak_e) (0 with the true peak, < 0 if peak_e < peak)."""
        return -2.0 * self.sigma_est**2 * math.log(self.peak / self.peak_est)


@dataclasses.dataclass(frozen=True)
class InverseSquareField(_Radial):
    """y = intensity / (r2 + floor); f0 = intensity_e / max(y, tiny) - floor_e."""

    intensity: float = 1.0
    floor: float = 0.01
    intensity_est: float = 1.0
    floor_est: float = 0.01

    def h(self, r2):
        return self.intensity / (r2 + self.floor)

    def h_slope(self, r2):
        u = r2 + self.floor
        return -self.intensity / (u * u)

    def _tiny(self) -> float:
        return Y_FLOOR * self.intensity_est / self.floor_est

    def transform(self, y):
        return self.intensity_est / _max(y, self._tiny()) - self.floor_est

    def transform_slope(self, y):
        m = _max(y, self._tiny())
        return -self.intensity_est / (m * m)

    @property
    def scale(self) -> float:
        """d f0 / d r2 (a constant): intensity_e / intensity."""
        return self.intensity_est / self.intensity

    @property
    def offset(self) -> float:
        """f0 at the source: (I_e / I) floor - floor_e."""
        return self.intensity_est / self.intensity * self.floor - self.floor_est


@dataclasses.dataclass(frozen=True)
class Shadowing:
    """S(p) = s sqrt(2 / M) sum_j cos(w_j . p + b_j), the M rows of ``omegas`` and ``phases`` drawn once."""

    std: float
    omegas: tuple  # M tuples of n numbers
    phases: tuple  # M numbers

    @classmethod
    def draw(cls, std: float, correlation: float, seed: int, n: int, features: int = FEATURES) -> "Shadowing":
        """w_j ~ N(0, I / l^2), b_j ~ U[0, 2 pi) from numpy's default_rng(seed)."""
        rng = np.random.default_rng(seed)
        w = rng.normal(0.0, 1.0 / correlation, size=(features, n))
        b = rng.uniform(0.0, 2.0 * math.pi, size=features)
        return cls(float(std), tuple(tuple(float(c) for c in row) for row in w), tuple(float(c) for c in b))

    def _args(self, p):
        """(w_j, w_j . p + b_j) for each feature j (b_j + w_j1 p_1 + ..., in that order)."""
        for w, b in zip(self.omegas, self.phases):
            yield w, total([b] + [wi * pi for wi, pi in zip(w, p)])

    def value(self, p):
        c = self.std * math.sqrt(2.0 / len(self.phases))
        return c * total(_cos(a) for _, a in self._args(p))

    def gradient(self, p):
        c = self.std * math.sqrt(2.0 / len(self.phases))
        sines = [(w, _sin(a)) for w, a in self._args(p)]
        return [c * total(-w[i] * s for w, s in sines) for i in range(len(p))]


@dataclasses.dataclass(frozen=True)
class LogDistanceField(_Radial):
    """y = p0 - 5 n log10((r2 + d0^2) / d0^2) + S(p) [dBm]; f0 = d0_e^2 (10^((p0_e - y) / (5 n_e)) - 1)."""

    p0_dbm: float = -40.0
    exponent: float = 2.0
    d0: float = 1.0
    p0_est: float = -40.0
    exponent_est: float = 2.0
    d0_est: float = 1.0
    shadowing: Shadowing | None = None

    def h(self, r2):
        d0sq = self.d0 * self.d0
        return self.p0_dbm - 5.0 * self.exponent / LN10 * _log((r2 + d0sq) / d0sq)

    def h_slope(self, r2):
        return -5.0 * self.exponent / LN10 / (r2 + self.d0 * self.d0)

    def shadow(self, p):
        return None if self.shadowing is None or self.shadowing.std == 0.0 else self.shadowing.value(p)

    def grad_shadow(self, p):
        return None if self.shadowing is None or self.shadowing.std == 0.0 else self.shadowing.gradient(p)

    def transform(self, y):
        d0sq = self.d0_est * self.d0_est
        return d0sq * (_exp((self.p0_est - y) * (LN10 / (5.0 * self.exponent_est))) - 1.0)

    def transform_slope(self, y):
        c = LN10 / (5.0 * self.exponent_est)
        return -self.d0_est * self.d0_est * c * _exp((self.p0_est - y) * c)

    @property
    def scale(self) -> float:
        """d f0 / d r2 at the source with S = 0: (d0_e / d0)^2 (n / n_e) 10^((p0_e - p0) / (5 n_e))."""
        return (self.d0_est / self.d0) ** 2 * self.exponent / self.exponent_est * 10.0 ** (
            (self.p0_est - self.p0_dbm) / (5.0 * self.exponent_est))

    @property
    def offset(self) -> float:
        """f0 at the source with S = 0: d0_e^2 (10^((p0_e - p0) / (5 n_e)) - 1)."""
        return self.d0_est**2 * (10.0 ** ((self.p0_est - self.p0_dbm) / (5.0 * self.exponent_est)) - 1.0)


@dataclasses.dataclass(frozen=True)
class PlumeField(_Transformed):
    """A point source of rate Q in a uniform wind u (speed U, direction w) with eddy diffusivity K: the steady
    solution of the advection-diffusion equation U dc/ds = K lap c, smoothed at the source (its size d0),

        y = Q / (4 pi K r_e) exp(-a (r_e - s)) + b,   r_e = sqrt(r2 + d0^2),  s = (p - p_s) . w,  a = U / (2 K),

    b the background (the floor). Downwind, where r >> K / U, r - s ~ c^2 / (2 s) (c the crosswind distance)
    and this is the Gaussian plume Q / (2 pi U sigma^2) exp(-c^2 / (2 sigma^2)) with sigma^2 = 2 K s / U;
    upwind it decays as exp(-U r / K) / r, down to the floor. Its maximum lies on the downwind axis at
    s* ~ a d0^2 (``peak_offset``), where y = y_pk; the agent's transform is the inverse square's, for a
    concentration that falls as 1 / r:

        f0 = d0^2 ((Y_e / max(y - b_e, tiny))^2 - 1),   Y_e = (Q_e / Q) (y_pk - b),

    zero at the peak, ~ r2 downwind (r >> d0), growing as exp(2 a (r - s)) across and up the wind. The plume
    is a 2-D slice (z = 0) of the 3-D solution in the plane, the solution itself in space. Every function is
    scalar-generic."""

    rate: float = 1.0
    diffusivity: float = 0.5
    wind: tuple = (1.0, 0.0)
    size: float = 0.1
    floor: float = 1e-6
    rate_est: float = 1.0
    floor_est: float = 1e-6

    @property
    def speed(self) -> float:
        return math.sqrt(sum(v * v for v in self.wind))

    @property
    def direction(self) -> tuple:
        u = self.speed
        return tuple(v / u for v in self.wind) if u > 0 else tuple(0.0 for _ in self.wind)

    @property
    def a(self) -> float:
        """U / (2 K) [1/m]."""
        return self.speed / (2.0 * self.diffusivity)

    @functools.cached_property
    def peak_offset(self) -> float:
        """s* >= 0, the peak's distance downwind of the source: the root of
        d/ds log y = -s / (s^2 + d0^2) + a (1 - s / sqrt(s^2 + d0^2)) on the axis (bisection to 1e-15 m)."""
        a, d0 = self.a, self.size
        lo, hi = 0.0, max(d0, a * d0 * d0)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            r = math.hypot(mid, d0)
            if -mid / (r * r) + a * (1.0 - mid / r) > 0.0:
                lo = mid
            else:
                hi = mid
            if hi - lo < 1e-15:
                break
        return 0.5 * (lo + hi)

    def _plume(self, r_e, s):
        return self.rate / (4.0 * math.pi * self.diffusivity) / r_e * _exp(-self.a * (r_e - s))

    def goal_offset(self, n: int) -> tuple:
        """The peak's offset from the source, s* w (n coordinates): where f0 = 0 with the estimates right."""
        offset = [self.peak_offset * w for w in self.direction[:n]]
        return tuple(offset + [0.0] * (n - len(offset)))  # a wind in the plane of a 3-D world: no vertical part

    @functools.cached_property
    def plume_peak(self) -> float:
        """y_pk - b: the plume's largest value, at s* downwind."""
        s = self.peak_offset
        return self._plume(math.hypot(s, self.size), s)

    def _geometry(self, d):
        return _sqrt(_r2(d) + self.size * self.size), total(di * wi for di, wi in zip(d, self.direction))

    def measure(self, p, d):
        r_e, s = self._geometry(d)
        return self._plume(r_e, s) + self.floor

    def _tiny(self) -> float:
        return Y_FLOOR * self.rate_est / self.rate * self.plume_peak

    def transform(self, y):
        ratio = (self.rate_est / self.rate * self.plume_peak) / _max(y - self.floor_est, self._tiny())
        return self.size * self.size * (ratio * ratio - 1.0)

    def transform_slope(self, y):
        m = _max(y - self.floor_est, self._tiny())
        big = self.rate_est / self.rate * self.plume_peak
        return -2.0 * self.size * self.size * big * big / (m * m * m)

    def grad_f0(self, p, d):
        """grad f0 = H(g) g'(y) grad y, grad y = (y - b) (-(1 / r_e + a) d / r_e + a w), noise-free."""
        r_e, s = self._geometry(d)
        plume = self._plume(r_e, s)
        y = plume + self.floor
        slope = self.transform_slope(y)
        radial = -(1.0 / r_e + self.a) / r_e
        g = self.transform(y)
        return tuple(_where_positive(g, slope * plume * (radial * di + self.a * wi))
                     for di, wi in zip(d, self.direction))

    def weights_for(self, n: int) -> tuple:
        """The q of f0 ~ sum_i q_i d_i^2 about the peak: half the second difference of f0 along each axis
        there (h = 1e-4 d0)."""
        peak = [self.peak_offset * w for w in self.direction]
        step = 1e-4 * self.size
        out = []
        for i in range(n):
            plus = [c + (step if j == i else 0.0) for j, c in enumerate(peak)]
            minus = [c - (step if j == i else 0.0) for j, c in enumerate(peak)]
            f = [float(self.f0(q, q)) for q in (plus, peak, minus)]
            out.append(max((f[0] - 2.0 * f[1] + f[2]) / (2.0 * step * step), 1e-12))
        return tuple(out)

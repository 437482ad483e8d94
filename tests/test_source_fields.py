"""The source fields (config.fields, model.source_fields): what the agent measures, its transform
f0 = max(g(y), 0), the gradient, the shadowing's statistics, and the bundled scenarios that use them."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.symbolic import Expression, Variable

from navesc_drake import ScenarioError, load_scenario, parse_scenario
from navesc_drake.app.cli import main
from navesc_drake.config import variants as registry
from navesc_drake.config.fields import Gaussian, InverseSquare, LogDistance, Plume, Quadratic
from navesc_drake.config.scenario import SourceConfig
from navesc_drake.model.source_field import SourceField
from navesc_drake.model.source_fields import (FEATURES, GaussianField, InverseSquareField, LogDistanceField,
                                              PlumeField, Shadowing, _Radial)

TRUE = {  # the agent's estimates right, no shadowing: f0 = |p - p_s|^2 exactly
    "gaussian": lambda n: GaussianField(2.0, 1.3, 2.0, 1.3),
    "inverse square": lambda n: InverseSquareField(3.0, 0.02, 3.0, 0.02),
    "log distance": lambda n: LogDistanceField(-40.0, 2.7, 0.5, -40.0, 2.7, 0.5, None),
}
ALL = dict(TRUE, **{  # wrong estimates (f0 >= its offset > 0 everywhere), shadowing
    "gaussian, wrong estimates": lambda n: GaussianField(2.0, 1.3, 2.5, 1.1),
    "inverse square, wrong estimates": lambda n: InverseSquareField(3.0, 0.02, 3.5, 0.01),
    "log distance, wrong estimates": lambda n: LogDistanceField(-40.0, 2.7, 0.5, -38.0, 2.2, 0.6, None),
    "log distance, shadowed": lambda n: LogDistanceField(-40.0, 2.0, 1.0, -30.0, 2.0, 1.0,
                                                         Shadowing.draw(2.0, 1.0, 7, n)),
    "plume": lambda n: PlumeField(2.0, 0.4, (0.3, 1.0, -0.2)[:n], 0.1, 1e-4, 2.0, 1e-4),
    "plume, wrong estimates": lambda n: PlumeField(2.0, 0.4, (0.3, 1.0, -0.2)[:n], 0.1, 1e-4, 2.5, 0.0),
})


def _field(make, n, rng):
    m = make(n)
    return SourceField(q=m.weights_for(n), position=tuple(rng.uniform(-1.0, 1.0, n)), measurement=m)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("name", sorted(ALL))
def test_the_gradient_of_f0_is_its_finite_difference(name, n):
    rng = np.random.default_rng(11 + n)
    for _ in range(20):
        f = _field(ALL[name], n, rng)
        p = rng.uniform(-2.5, 2.5, n)
        g = np.array(f.grad_f0(*p))
        h = 1e-5 * max(1.0, np.abs(p).max())
        fd = np.array([(f.f0(*(p + h * e)) - f.f0(*(p - h * e))) / (2 * h) for e in np.eye(n)])  # O(h^2)
        assert f.f0(*p) > 0.0
        assert np.abs(g - fd).max() <= 1e-6 * np.abs(g).max(), (p, g, fd)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("name", sorted(TRUE))
def test_with_the_truth_the_transform_gives_the_squared_distance(name, n):
    rng = np.random.default_rng(5 + n)
    f = _field(TRUE[name], n, rng)
    assert f.q == (1.0,) * n  # the weights the analyses read: q = 1 on every axis
    p = rng.uniform(-3.0, 3.0, (1000, n))
    r2 = ((p - np.array(f.position)) ** 2).sum(axis=1)
    f0 = f.f0(*p.T)  # numpy arrays
    assert np.abs(f0 - r2).max() <= 1e-12 * max(1.0, r2.max())
    assert f.f0(*f.position) == pytest.approx(0.0, abs=1e-15)  # zero at the source
    quadratic = SourceField(q=(1.0,) * n, position=f.position)
    for row in p[:20]:
        assert float(f.f0(*row)) == pytest.approx(float(quadratic.f0(*row)), rel=1e-12, abs=1e-12)
        assert np.allclose(f.grad_f0(*row), quadratic.grad_f0(*row), rtol=1e-9, atol=1e-12)


def test_wrong_estimates_scale_and_shift_f0_as_stated():
    """Gaussian: f0 = (sigma_e/sigma)^2 r2 - 2 sigma_e^2 log(peak/peak_e); inverse square: (I_e/I)(r2 + floor) - floor_e;
    log distance: d0_e^2 (((r2 + d0^2)/d0^2)^(n/n_e) 10^((p0_e - p0)/(5 n_e)) - 1)."""
    r2 = np.linspace(0.0, 9.0, 50)
    p = (np.sqrt(r2), np.zeros_like(r2))
    g = GaussianField(2.0, 1.3, 2.5, 1.1)
    assert np.allclose(g.f0(p, p), (1.1 / 1.3) ** 2 * r2 - 2 * 1.1**2 * math.log(2.0 / 2.5), rtol=1e-12)
    assert g.scale == (1.1 / 1.3) ** 2 and g.offset == pytest.approx(-2 * 1.1**2 * math.log(2.0 / 2.5))
    i = InverseSquareField(3.0, 0.02, 3.5, 0.01)
    assert np.allclose(i.f0(p, p), 3.5 / 3.0 * (r2 + 0.02) - 0.01, rtol=1e-12)
    d = LogDistanceField(-40.0, 2.7, 0.5, -38.0, 2.2, 0.6, None)
    expected = 0.36 * (((r2 + 0.25) / 0.25) ** (2.7 / 2.2) * 10 ** (2.0 / 11.0) - 1.0)
    assert np.allclose(d.f0(p, p), expected, rtol=1e-12)
    assert d.scale == pytest.approx((0.6 / 0.5) ** 2 * 2.7 / 2.2 * 10 ** (2.0 / 11.0))


def test_where_the_measurement_exceeds_the_model_f0_is_zero():
    """A Gaussian's peak estimated low: g(y) < 0 near the source; the agent's f0 = max(g, 0) = 0 on the disc
    r2 < 2 sigma^2 log(peak / peak_e) (sigma_e = sigma), and its gradient 0 there."""
    g = SourceField(q=(1.0, 1.0), position=(0.0, 0.0), measurement=GaussianField(2.0, 1.0, 1.5, 1.0))
    radius = math.sqrt(2.0 * math.log(2.0 / 1.5))
    assert g.f0(0.9 * radius, 0.0) == 0.0 and g.grad_f0(0.9 * radius, 0.0) == (0.0, 0.0)
    assert g.f0(1.1 * radius, 0.0) == pytest.approx(1.21 * radius**2 - radius**2)


@pytest.mark.parametrize("n", [2, 3])
def test_expression_and_autodiff_evaluate_as_float(n):
    rng = np.random.default_rng(2)
    xs = [Variable(c) for c in "xyz"[:n]]
    for name in sorted(ALL):
        f = _field(ALL[name], n, rng)
        p = rng.uniform(-2.0, 2.0, n)
        env = dict(zip(xs, p))
        e, ge = f.f0(*map(Expression, xs)), f.grad_f0(*map(Expression, xs))
        assert e.Evaluate(env) == pytest.approx(f.f0(*p), rel=1e-13, abs=1e-14)
        assert np.allclose([gi.Evaluate(env) for gi in ge], f.grad_f0(*p), rtol=1e-12, atol=1e-14)
        ad = [AutoDiffXd(v, np.eye(n)[i]) for i, v in enumerate(p)]
        value = f.f0(*ad)
        assert value.value() == pytest.approx(f.f0(*p), rel=1e-14, abs=1e-15)
        assert np.allclose(value.derivatives(), f.grad_f0(*p), rtol=1e-10, atol=1e-14)
        noisy = f.measured_f0(*map(Expression, xs), noise=0.01)
        assert noisy.Evaluate(env) == pytest.approx(f.measured_f0(*p, noise=0.01), rel=1e-13, abs=1e-14)


def test_noise_is_on_the_measurement_before_the_transform():
    f = SourceField(q=(1.0, 1.0), position=(0.0, 0.0), measurement=InverseSquareField(1.0, 0.01, 1.0, 0.01))
    y = f.measure_from(1.0, 0.5, source=(0.0, 0.0))
    assert f.measured_f0(1.0, 0.5, noise=0.003) == pytest.approx(1.0 / (y + 0.003) - 0.01, rel=1e-14)
    q = SourceField(q=(1.0, 2.0), position=(0.0, 0.0))  # the quadratic: y = f0, the noise additive on f0
    assert q.measured_f0(1.0, 0.5, noise=0.003) == q.f0(1.0, 0.5) + 0.003


def test_the_shadowing_has_the_stated_std_and_correlation():
    """Over seeds, at fixed points: E S = 0, E S^2 = s^2, E S(p) S(p') / s^2 = exp(-|p - p'|^2 / (2 l^2));
    within four standard errors of N = 1000 draws. One draw over a wide region: its spatial std is s."""
    s, length, N = 2.0, 0.8, 1000
    lags = np.array([0.0, 0.4, 0.8, 1.6])
    points = np.column_stack([lags, np.full_like(lags, 0.3)])
    values = np.empty((N, len(lags)))
    for seed in range(N):
        sh = Shadowing.draw(s, length, seed, 2)
        W, b = np.array(sh.omegas), np.array(sh.phases)  # S(p) = s sqrt(2/M) sum_j cos(w_j . p + b_j)
        values[seed] = s * math.sqrt(2.0 / len(b)) * np.cos(points @ W.T + b).sum(axis=1)
        if seed < 3:
            assert np.allclose(values[seed], sh.value(tuple(points.T)), rtol=1e-12, atol=1e-12)
    assert abs(values[:, 0].mean()) < 4 * s / math.sqrt(N)
    var = (values[:, 0] ** 2).mean()
    assert abs(var - s**2) < 4 * s**2 * math.sqrt(2.0 / N)
    rho = (values[:, 0:1] * values).mean(axis=0) / s**2
    assert np.all(np.abs(rho - np.exp(-lags**2 / (2 * length**2))) < 4 * math.sqrt(2.0 / N)), rho
    one = Shadowing.draw(s, length, 1, 3)
    p = np.random.default_rng(0).uniform(-40 * length, 40 * length, (20000, 3))
    assert abs(one.value(tuple(p.T)).std() / s - 1.0) < 0.15  # the M = FEATURES cosines' own spread
    assert len(one.phases) == FEATURES


@pytest.mark.parametrize("spec, where", [
    ("!Gaussian {peak: -1.0, sigma: 1.0}", "source.field.peak: must be positive"),
    ("!Gaussian {peak: 1.0, sigma: .nan}", "source.field.sigma: must be finite"),
    ("!Gaussian {peak: 1.0, sigma: 0.01}", "source.field.sigma: 0.01 m is too narrow"),
    ("!InverseSquare {intensity: 1.0, floor: 0.0}", "source.field.floor: must be positive"),
    ("!LogDistance {exponent: 0.0}", "source.field.exponent: must be positive"),
    ("!LogDistance {shadowing_db: -1.0}", "source.field.shadowing_db: must be at least 0"),
    ("!LogDistance {correlation_m: 0.0}", "source.field.correlation_m: must be positive"),
    ("!LogDistance {seed: -1}", "source.field.seed: must be from 0"),
    ("!LogDistance {estimate: {d0: -1.0}}", "source.field.estimate.d0: must be positive"),
    ("!LogDistance {estimate: {seed: 3.0}}", "source.field.estimate.seed: not a parameter"),
    ("!Quadratic {q: [1.0, 0.0]}", "source.field.q[1]: must be positive"),
    ("!Plume {diffusivity: 0.0}", "source.field.diffusivity: must be positive"),
    ("!Plume {wind: [1.0, 0.0, 0.0]}", "source.field.wind: expected 2 numbers"),
    ("!Plume {wind: [100.0, 0.0], diffusivity: 0.1}", "source.field.wind: |wind| / (2 diffusivity) = 500 /m is too steep"),
    ("!Plume {estimate: {wind: 1.0}}", "source.field.estimate.wind: not a parameter"),
    ("!LogDistance {margin: -1.0}", "source.field.margin: must be at least 0"),
    ("!Smoke {rate: 1.0}", "source.field: unknown type !Smoke"),
])
def test_a_bad_field_is_one_line_naming_the_file_and_field_exit_2(spec, where, tmp_path, capsys):
    path = tmp_path / "scenario.yaml"
    path.write_text(f"source:\n  field: {spec}\n")
    code = main(["run", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert f"{path}: {where}" in err
    assert not (tmp_path / "out").exists()


def test_yaml_builds_the_field_with_its_estimates():
    sc = parse_scenario("source:\n  field: !Gaussian {peak: 2.0, sigma: 1.5, estimate: {sigma: 1.2}}\n")
    m = sc.make_source_field().measurement
    assert (m.peak, m.sigma, m.peak_est, m.sigma_est) == (2.0, 1.5, 2.0, 1.2)
    assert sc.make_source_field().q == ((1.2 / 1.5) ** 2,) * 2
    assert isinstance(parse_scenario("start: [0, 2.5]\n").source.field, Quadratic)
    assert parse_scenario("source: {q: [2.0, 3.0]}\n").make_source_field() == SourceField(q=(2.0, 3.0), position=(0.0, 0.0))
    assert parse_scenario("source: {field: !Quadratic {q: [2.0, 3.0]}}\n").make_source_field().q == (2.0, 3.0)
    assert isinstance(Gaussian(), Gaussian) and InverseSquare().build(2).scale == 1.0 and LogDistance().build(3).scale == 1.0


def test_bundled_fields_without_shadowing_measure_the_squared_distance():
    for name in ("particle_beacon", "particle_light"):
        f = load_scenario(name).make_source_field()
        assert f.q == (1.0, 1.0) and f.f0(1.2, -0.7) == pytest.approx(1.2**2 + 0.7**2, rel=1e-14)
    shadowed = load_scenario("particle_beacon_shadowed").make_source_field()
    assert shadowed.measurement.shadowing.std == 2.0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["particle_beacon", "particle_light"])
def test_bundled_field_scenarios_reach_as_the_quadratic_does(name):
    from navesc_drake import simulate

    run, quadratic = simulate(load_scenario(name)), simulate(load_scenario("particle_static"))
    assert run.summary["reached"] and not run.summary["collided"]
    # f0 = |p - p_s|^2 to rounding: the run is particle_static's
    assert np.abs(run.p_hat - quadratic.p_hat).max() < 1e-6


@pytest.mark.slow
def test_shadowing_leaves_a_plateau_where_the_run_stops():
    """2 dB at 1 m: the agent's f0 = max((r2 + d0^2) 10^(-S / (5 n)) - d0^2, 0) is 0 on a region away from the
    source (S > 0 there raises the RSSI above p0); the ESC stops at its edge, not at the source."""
    from navesc_drake import simulate

    sc = load_scenario("particle_beacon_shadowed")
    run = simulate(sc)
    f = sc.make_source_field()
    end = run.p_hat[-1]
    assert not run.summary["reached"] and not run.summary["collided"]
    assert np.linalg.norm(end) > 0.5  # far from the source
    assert f.f0(0.0, 0.0) > 0.0  # the source itself is not where f0 vanishes
    ring = [f.f0(end[0] + 0.1 * math.cos(a), end[1] + 0.1 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 24)]
    assert min(ring) == 0.0  # within 10 cm of the end: the plateau f0 = 0


@pytest.mark.parametrize("n", [2, 3])
def test_the_plume_solves_advection_diffusion_and_is_the_gaussian_plume_downwind(n):
    """With a point source (size -> 0), y - b solves U dc/ds = K lap c in space (n = 3) away from the source,
    and far downwind it is the Gaussian plume Q / (2 pi U sigma^2) exp(-c^2 / (2 sigma^2)), sigma^2 = 2 K s / U."""
    wind = np.array((0.6, 0.8, 0.0)[:n])
    f = PlumeField(1.5, 0.3, tuple(wind), 1e-9, 0.0, 1.5, 0.0)
    U, K = 1.0, 0.3
    conc = lambda p: f.measure(p, p)
    rng = np.random.default_rng(4)
    if n == 3:
        h = 1e-3
        for _ in range(20):
            p = rng.uniform(-1.5, 1.5, 3)
            if np.linalg.norm(p) < 0.5:
                continue
            grad = np.array([(conc(p + h * e) - conc(p - h * e)) / (2 * h) for e in np.eye(3)])
            lap = sum((conc(p + h * e) - 2 * conc(p) + conc(p - h * e)) / h**2 for e in np.eye(3))
            residual = U * grad @ wind - K * lap
            assert abs(residual) < 1e-4 * (abs(U * grad @ wind) + abs(K * lap)), (p, residual)
    side = np.array([-wind[1], wind[0]] + [0.0] * (n - 2))
    for s_down, c in [(20.0, 0.5), (40.0, 1.0), (80.0, 0.0)]:
        p = s_down * wind + c * side
        sigma2 = 2 * K * s_down / U
        gaussian = 1.5 / (2 * math.pi * U * sigma2) * math.exp(-c * c / (2 * sigma2))
        assert conc(p) == pytest.approx(gaussian, rel=0.02)


def test_the_plume_peaks_downwind_where_f0_vanishes_and_f0_is_r2_downwind():
    f = PlumeField(1.0, 0.5, (0.0, 1.0), 0.1, 1e-6, 1.0, 1e-6)
    s = f.peak_offset
    assert 0.0 < s < f.a * f.size**2  # s* ~ a d0^2, a little less
    r = math.hypot(s, f.size)
    assert -s / r**2 + f.a * (1 - s / r) == pytest.approx(0.0, abs=1e-9)  # d/ds log y = 0 on the axis
    assert f.f0((0.0, s), (0.0, s)) == pytest.approx(0.0, abs=1e-12)
    rng = np.random.default_rng(0)
    pts = rng.uniform(-3.0, 3.0, (5000, 2))
    y = f.measure(pts.T, pts.T)
    assert y.max() < f.measure((0.0, s), (0.0, s))  # the global maximum
    # downwind (r >> d0, r_e - s -> 0): f0 -> (d0 / r*)^2 exp(-2 a (r* - s*)) r2, r* = |(s*, d0)|
    slope = (f.size / r) ** 2 * math.exp(-2 * f.a * (r - s))
    assert 0.8 < slope < 1.0
    for d in (1.0, 2.0, 2.5):
        assert f.f0((0.0, d), (0.0, d)) == pytest.approx(slope * d * d, rel=0.1 / d)
    assert f.f0((d, 0.0), (d, 0.0)) > 10 * d * d  # across the wind it grows as exp(2 a (r - s))


@pytest.mark.slow
def test_the_bundled_plume_reaches_on_both_paths():
    from navesc_drake import simulate

    sc = load_scenario("particle_plume")
    fast = simulate(sc)
    assert fast.summary["run"]["implementation"] == "fast"
    assert fast.summary["reached"] and not fast.summary["collided"]
    peak = sc.make_source_field().measurement.peak_offset
    assert np.linalg.norm(fast.p_hat[-1] - np.array([0.0, peak])) < 5e-3  # at the plume's peak, s* downwind
    from pydrake.systems.analysis import SimulatorConfig

    tight = dataclasses.replace(sc, simulator=SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10,
                                                              max_step_size=0.005))
    a, b = simulate(tight, duration=20.0), simulate(tight, duration=20.0, implementation="modular")
    assert np.abs(a.p_hat - b.p_hat).max() < 1e-6


def test_a_shadowing_margin_keeps_f0_above_the_squared_distance_where_the_shadowing_is_below_it():
    spec = LogDistance(shadowing_db=2.0, seed=3, margin=2.0)
    f = parse_scenario("source:\n  field: " + f"!LogDistance {{shadowing_db: 2.0, seed: 3, margin: 2.0}}" + "\n").make_source_field()
    m = f.measurement
    assert m.p0_est == -40.0 + 4.0 and spec.build(2).p0_est == -36.0
    rng = np.random.default_rng(1)
    pts = rng.uniform(-3.0, 3.0, (4000, 2))
    shadow = np.array([m.shadowing.value(p) for p in pts])
    f0 = np.array([f.f0(*p) for p in pts])
    below = shadow <= 4.0
    assert below.mean() > 0.9 and np.all(f0[below] >= (pts[below] ** 2).sum(axis=1) * (1 - 1e-12))
    assert LogDistance(shadowing_db=2.0).build(2).p0_est == -40.0  # no margin: the estimate as given


# -- a field registered from outside: a range sensor to the source, one class and one registration ---------


@dataclasses.dataclass(frozen=True)
class _RangeField(_Radial):
    """y = sqrt(r2 + c^2) (a range to the source, smoothed by c), g(y) = y^2 - c^2 = r2."""

    c: float = 0.1

    def h(self, r2):
        return (r2 + self.c**2) ** 0.5

    def h_slope(self, r2):
        return 0.5 * (r2 + self.c**2) ** -0.5

    def transform(self, y):
        return y * y - self.c**2

    def transform_slope(self, y):
        return 2.0 * y

    scale = 1.0


@dataclasses.dataclass
class Range:
    c: float = 0.1

    def build(self, n):
        return _RangeField(self.c)

    def problems(self):
        return [] if self.c > 0 else [("c", f"must be positive, got {self.c:g}")]


@pytest.fixture
def range_variant():
    field = SourceConfig.__dataclass_fields__["field"]
    saved = field.type, SourceConfig.__annotations__["field"]
    registry.register_variant("field", Range)
    try:
        yield
    finally:
        field.type, SourceConfig.__annotations__["field"] = saved


@pytest.mark.slow
def test_a_registered_field_loads_by_its_tag_and_runs_on_both_paths(range_variant):
    from navesc_drake import simulate

    sc = parse_scenario("source:\n  field: !Range {c: 0.2}\nsimulator: {accuracy: 1.0e-10, max_step_size: 0.005}\n")
    assert isinstance(sc.source.field, Range) and sc.make_source_field().f0(1.0, 2.0) == pytest.approx(5.0, rel=1e-14)
    with pytest.raises(ScenarioError, match="source.field.c: must be positive"):
        parse_scenario("source:\n  field: !Range {c: 0.0}\n")
    fast, ref = simulate(sc, duration=3.0), simulate(sc, duration=3.0, implementation="modular")
    assert fast.summary["run"]["implementation"] == "fast"
    assert np.abs(fast.p_hat - ref.p_hat).max() < 1e-6


def test_drake_linearizes_a_field_at_the_source_as_its_quadratic():
    """At the source grad^2 f0 = 2 scale I: Drake's Linearize of the averaged model through the transform (the
    rounding of g = 0 there keeps the gradient) gives the closed form of the quadratic with q = scale."""
    from navesc_drake import linearize_averaged

    quadratic = linearize_averaged(load_scenario("particle_static"))
    for name in ("particle_beacon", "particle_light"):
        lin = linearize_averaged(load_scenario(name))
        assert lin.relative_error < 1e-9 and np.allclose(lin.A, quadratic.A, rtol=1e-9, atol=1e-12)
    sc = parse_scenario("source:\n  field: !Gaussian {peak: 2.0, sigma: 1.5, estimate: {sigma: 1.2}}\n")
    lin = linearize_averaged(sc)  # f0 = (1.2 / 1.5)^2 r2: the Hessian scaled by 0.64
    assert lin.relative_error < 1e-9
    base = linearize_averaged(parse_scenario("start: [0, 2.5]\n"))
    assert np.allclose(lin.A, 0.64 * base.A, rtol=1e-9)


def test_the_plume_linearises_at_its_peak_and_a_shadowed_beacon_says_why_it_cannot():
    """f0 = 0 at the plume's peak, s* downwind of the source: the averaged model's equilibrium is there, and
    Drake's A matches the closed form (on the peak's q) to 1e-6. A shadowed beacon's phi is not stationary
    at the source: a ValueError that says so, not Drake's 'not an equilibrium'."""
    from navesc_drake.analysis.linearization import linearize_averaged

    sc = load_scenario("particle_plume")
    field = sc.make_source_field()
    lin = linearize_averaged(sc)
    peak = np.array(sc.source.position) + field.measurement.peak_offset * np.array(field.measurement.direction)
    np.testing.assert_allclose(lin.source, peak, atol=1e-12)
    assert lin.relative_error < 1e-6 and np.all(lin.eigenvalues.real < 0)
    with pytest.raises(ValueError, match="not 0: the agent's f0 has its minimum elsewhere"):
        linearize_averaged(load_scenario("particle_beacon_shadowed"))

"""The O(epsilon) law of the proof, and the residual neighbourhood of the source."""

import numpy as np
import pytest

from navesc_drake.analysis.averaging_error import deviation_scaling, fit_loglog_slope, residual_neighbourhood


def test_fit_loglog_slope_recovers_a_power_law():
    x = np.array([1.0, 2.0, 4.0, 8.0])
    assert fit_loglog_slope(x, 3.0 * x**1.5) == pytest.approx(1.5)


@pytest.mark.slow
def test_deviation_is_order_epsilon(static_scenario):
    out = deviation_scaling(static_scenario)
    for sweep in ("omega_sweep", "alpha_sweep"):
        assert 0.9 <= out[sweep]["slope"] <= 1.1, out[sweep]
        dev = [r["sup_deviation_m"] for r in out[sweep]["rows"]]
        eps = [r["epsilon"] for r in out[sweep]["rows"]]
        assert max(eps) / min(eps) >= 8  # a real range of epsilon
        assert all(d < e for d, e in zip(dev, eps))  # below epsilon itself for these gains


@pytest.mark.slow
def test_residual_neighbourhood(static_scenario):
    rows = residual_neighbourhood(static_scenario)["rows"]
    res = np.array([r["residual_m"] for r in rows])
    bound = np.array([r["alpha2_plus_inv_omega2"] for r in rows])
    # within the paper's O(alpha^2 + 1/omega^2) neighbourhood, with room to spare
    assert np.all(res**2 <= 1e-3 * bound)
    # second-order averaging predicts the orbit centre: the zero of the demodulated gradient
    for r in rows:
        assert np.hypot(*(np.array(r["orbit_centre"]) - r["predicted_centre"])) <= 0.02 * r["residual_m"]
    # so the offset grows as alpha^2 and does not depend on omega
    omega40 = [r for r in rows if r["omega"] == 40.0]
    slope = fit_loglog_slope([r["alpha"] for r in omega40], [r["residual_m"] for r in omega40])
    assert slope == pytest.approx(2.0, abs=0.05)
    alpha07 = [r["residual_m"] for r in rows if r["alpha"] == 0.07]
    assert max(alpha07) / min(alpha07) < 1.01

"""The true loop near the source: its periodic orbit, monodromy matrix and Floquet exponents."""

import json
import subprocess
import sys

import numpy as np
import pytest

from navesc_drake.analysis.floquet import PeriodMap, floquet_analysis
from navesc_drake.analysis.linearization import linearize_averaged


@pytest.fixture(scope="module")
def floquet(static_scenario):
    return floquet_analysis(static_scenario)


@pytest.mark.slow
def test_shooting_finds_a_periodic_orbit(static_scenario, floquet):
    pm = PeriodMap(static_scenario, t0=0.0)
    x0 = floquet.orbit_initial_state
    assert np.abs(pm(x0) - x0).max() < 1e-10
    assert floquet.newton_residuals[-1] < 1e-12
    # the orbit is near the source
    names = floquet.state_names
    p = x0[[names.index("p_hat_x"), names.index("p_hat_y")]]
    assert np.hypot(*p) < 1e-3


def test_monodromy_from_autodiff_matches_central_differences(static_scenario, floquet):
    pm = PeriodMap(static_scenario, t0=0.0)
    x0 = floquet.orbit_initial_state
    _, M = pm.monodromy(x0)
    d = 1e-6
    fd = np.column_stack([(pm(x0 + d * e) - pm(x0 - d * e)) / (2 * d) for e in np.eye(len(x0))])
    assert np.abs(M - fd).max() < 1e-5
    assert np.abs(M - floquet.monodromy).max() < 1e-12


def test_floquet_exponents_match_averaging(static_scenario, floquet):
    h = static_scenario.esc.h
    lam = linearize_averaged(static_scenario).eigenvalues
    ex = floquet.exponents
    fast = ex[np.argmin(ex.real)]
    assert abs(fast - (-h)) <= 0.02 * h
    slow = np.sort_complex(ex[ex != fast])
    lam = np.sort_complex(lam)
    assert len(slow) == 2
    for s, a in zip(slow, lam):
        assert abs(s - a) <= 0.02 * abs(a)


@pytest.mark.slow
def test_cli_json_reports_the_same_numbers(floquet):
    p = subprocess.run([sys.executable, "-m", "navesc_drake", "linearize", "particle_static", "--json"],
                       capture_output=True, text=True, check=True)
    data = json.loads(p.stdout)
    ex = np.array([complex(*v) for v in data["floquet_exponents"]])
    np.testing.assert_allclose(ex, floquet.exponents, rtol=1e-9)
    assert len(data["averaged_eigenvalues"]) == 2 and all(len(v) == 2 for v in data["averaged_eigenvalues"])
    assert np.array(data["monodromy"]).shape == (3, 3) and np.array(data["A"]).shape == (2, 2)

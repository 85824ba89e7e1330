"""The fast paths of the NMPC step (issue 13, Speed) against the plain computations they
replace: the vectorised steady-heel table, the Jacobi PSD projection, the compiled QP build,
the whole-iterate shift and the observer's step."""
from __future__ import annotations

import numpy as np

from gyrostab.models.dynamics import design_model_for, parameter_vector
from gyrostab.models.scenario import load_scenario
from gyrostab.mpc.heel import SteadyHeel


def test_heel_table_equals_the_scalar_newton_on_every_moment():
    sc = load_scenario("thesis-disturbed-periodic-wave")
    heel = SteadyHeel(design_model_for(sc), parameter_vector(sc))
    moments = np.concatenate([np.linspace(-2000.0, 2000.0, 41), [0.0, 1e6, -1e6, 25.0]])
    scalar = np.array([heel(np.array([m, 0.0])) for m in moments])
    table = heel.table(moments)
    np.testing.assert_allclose(table, scalar, rtol=0, atol=1e-12)
    assert np.count_nonzero(table) >= 8          # the small moments have a heel
    assert np.all(table[moments == 0.0] == 0.0) and table[-3] == 0.0   # upright; capsizing
    assert heel.table(np.array([])).shape == (0,)

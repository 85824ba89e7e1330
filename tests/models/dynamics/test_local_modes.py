"""The screened divergence check gives the exact eigenvalue path's verdict, and numpy-buffer
calls give the plain CasADi call's numbers."""
import numpy as np
import pytest

from gyrostab.models.craft import Craft
from gyrostab.models.dynamics import local_modes
from gyrostab.models.dynamics.integrators import feedback_simulator
from gyrostab.models.sim.simulator import RK4_STABILITY_LIMIT, Simulator, first_unresolved
from gyrostab.models.util.buffered import MAP_CHUNK, call, map_rows
from gyrostab.mpc.linear.feedback import StateFeedback
from gyrostab.mpc.registry import make_controller


def exact_modes(model, p, X, d):
    """Spectral radius of the full Jacobian at every finite state, inf elsewhere."""
    lam = np.full(X.shape[0], np.inf)
    ok = np.isfinite(X).all(axis=1)
    A = local_modes.jacobians(model, p, X[ok], d[ok])
    good = np.isfinite(A).all(axis=(1, 2))
    rad = np.full(A.shape[0], np.inf)
    rad[good] = np.max(np.abs(np.linalg.eigvals(A[good])), axis=1)
    lam[ok] = rad
    return lam


def random_states(n, seed=3):
    """Rows (n x 4) of angles up to 1.5 rad and rates up to 400 rad/s, a few not finite."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.5, 1.5, (n, 4)) * np.array([1.0, 300.0, 1.0, 300.0])
    X[::97, 1] = np.nan
    X[5::131, 3] = 1e300
    return X, rng.uniform(-2e3, 2e3, (n, 2))


@pytest.mark.parametrize("limit", [300.0, 700.0, 30000.0])
def test_screened_verdict_is_the_eigenvalue_verdict_on_random_states(preset, limit):
    s = preset("thesis-water-a")
    model, p = Craft.from_scenario(s).model, Craft.from_scenario(s).p.copy()
    X, d = random_states(3000)
    exact = exact_modes(model, p, X, d)
    fast = local_modes.fastest_local_modes(model, p, X, d, below=limit)
    assert ((fast <= limit) == (exact <= limit)).all()
    # both verdicts occur, some states are decided by the bound alone, and the bound never
    # undercuts the spectral radius
    assert np.any(exact <= limit) and np.any(exact > limit)
    screened = local_modes.balanced_bounds(model, p, X, d) <= limit
    assert screened.any() and (fast[screened] <= limit).all()
    ok = fast <= limit
    assert (fast[ok] >= exact[ok] * (1 - 1e-12)).all()
    # unscreened (no ``below``): the eigenvalues themselves
    plain = local_modes.fastest_local_modes(model, p, X, d)
    assert plain == pytest.approx(exact, rel=1e-12)


def test_balanced_bound_matches_numpy_and_flags_non_finite_jacobians(preset):
    s = preset("thesis-water-a")
    model, p = Craft.from_scenario(s).model, Craft.from_scenario(s).p.copy()
    X, d = random_states(MAP_CHUNK + 300)  # one threaded bulk call and padded small ones
    bound = local_modes.balanced_bounds(model, p, X, d)
    ok = np.isfinite(X).all(axis=1)
    A = local_modes.jacobians(model, p, X[ok], d[ok])
    t = local_modes.balancing(model, tuple(p))
    with np.errstate(all="ignore"):
        ref = np.abs(A / t[None, :, None] * t[None, None, :]).sum(axis=2).max(axis=1)
    finite = np.isfinite(A).all(axis=(1, 2))
    assert bound[ok][finite] == pytest.approx(ref[finite], rel=1e-12)
    assert np.isnan(bound[~ok]).all() and np.isnan(bound[ok][~finite]).all()
    assert (~finite).sum() > 0


def test_diverging_run_has_the_same_first_unresolved_period_both_ways(preset):
    """A finite but unresolved run (|lambda| h about 3 on the nutation): the screened check
    stops it at the same period as the eigenvalues of every sample do."""
    s = preset("thesis-water-a", "simulation.dt=0.0285", "simulation.substeps=1",
               "simulation.duration=2")
    sim = Simulator(s)
    r = sim.run(make_controller(s))
    assert r.stop_reason == "diverged"
    model, h = sim.model, sim.dt / sim.substeps
    steps = s.simulation.steps
    D = sim.disturbance_samples(steps)
    # the raw run, before truncation at the divergence
    X, _, _ = sim._run_feedback(make_controller(s).state_feedback, r.x[0], D, steps)
    dist = sim._sample_disturbance(D, X.shape[0])
    exact = first_unresolved(exact_modes(model, sim.p, X, dist), h)
    fast = first_unresolved(local_modes.fastest_local_modes(
        model, sim.p, X, dist, RK4_STABILITY_LIMIT / h), h)
    assert fast.tolist() == exact.tolist() == [0]
    assert r.diverged_at_s == pytest.approx(0.0, abs=1e-12)


def test_batch_verdicts_match_single_runs_with_one_diverging(preset):
    s = preset("thesis-water-a", "simulation.duration=0.5")
    sim = Simulator(s)
    K = np.asarray(s.controller.gains)
    x0s = np.zeros((40, 4))
    x0s[:, 2] = np.radians(np.linspace(-15.0, 15.0, 40))
    x0s[7, 3] = 1e4  # rad/s: finite, far beyond what the substep resolves
    x0s[8, 1] = 1e5  # rad/s: resolved at the start, over the loss angle after one period
    out = sim.run_batch(K, 0.0, x0s)
    for i in (0, 7, 8, 20, 39):
        r = sim.run(StateFeedback(K), x0=x0s[i])
        assert out["stop_reason"][i] == r.stop_reason
        if r.stop_reason == "diverged":
            assert out["diverged_at_s"][i] == r.diverged_at_s
        elif r.stop_reason == "duration":
            assert out["final_state"][i] == pytest.approx(r.x[-1], abs=1e-12)
    assert out["stop_reason"][[7, 8]].tolist() == ["diverged", "precession_limit"]
    assert (out["stop_reason"][np.r_[:7, 9:40]] == "duration").all()


def test_buffered_call_and_rows_give_the_plain_call_numbers(preset):
    s = preset("thesis-disturbed-periodic", "simulation.duration=2")
    sim = Simulator(s)
    steps = s.simulation.steps
    D = sim.disturbance_samples(steps)
    Dflat = D.transpose(2, 0, 1).reshape(-1, steps)
    fn = feedback_simulator(sim.model, sim.dt, sim.substeps, steps)
    args = (np.asarray(s.initial.state, float), Dflat, sim.p, np.array([[1.0, 2.0, 3.0, 4.0]]),
            50.0)
    for mine, plain in zip(call(fn, *args), fn(*args), strict=True):
        assert mine.shape == np.array(plain).shape
        assert np.array_equal(mine, np.array(plain))
    X = np.random.default_rng(1).normal(size=(333, 4))
    energy = map_rows(sim.model.energy, (X,), (sim.p,))
    assert energy.shape == (333, 1)
    assert energy[:, 0] == pytest.approx(np.array(sim.model.energy(X.T, sim.p)).ravel(),
                                         rel=1e-14)
    with pytest.raises(ValueError, match="takes 4 x 1"):
        call(sim.model.energy, np.zeros(3), sim.p)


@pytest.mark.parametrize("limit", [300.0, 30000.0])
def test_one_state_screen_is_the_mapped_screen_to_the_bit(preset, limit):
    s = preset("thesis-water-a")
    craft = Craft.from_scenario(s)
    model, p = craft.model, craft.p.copy()
    X, d = random_states(400, seed=5)
    mapped = local_modes.fastest_local_modes(model, p, X, d, below=limit)
    screen = local_modes.StateScreen(model, p)
    one = np.array([screen.fastest(x, dd, limit) for x, dd in zip(X, d, strict=True)])
    assert np.array_equal(one, mapped)
    assert np.isinf(one).any() and (one <= limit).any() and (one > limit).any()

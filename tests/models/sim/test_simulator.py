"""Closed-loop simulator: closed forms, symmetry, energy identity, convergence, thesis tables."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gyrostab.models.dynamics.model import G
from gyrostab.models.sim.simulator import Simulator
from gyrostab.mpc.linear.feedback import NoControl, StateFeedback
from gyrostab.mpc.registry import make_controller


def test_no_spin_roll_is_the_free_pendulum(preset):
    """Omega = 0, u = 0, gimbal at rest: I0 rho'' = -m g GM0 sin(rho) (thesis eq. 5.12)."""
    s = preset("thesis-water-a", "gyro.spin=0", "controller.kind='none'", "simulation.duration=6",
               "simulation.substeps=16")
    r = Simulator(s).run(NoControl())
    v, g = s.vessel, s.gyro
    IG11 = g.mass * (3 * g.radius ** 2 + g.thickness ** 2) / 12
    I0 = v.body_mass * (v.height ** 2 + v.width ** 2) / 12 + v.body_mass * v.body_cg_height ** 2 \
        + g.mass * g.cg_height ** 2 + IG11
    mgGM = (v.body_mass + v.point_mass + g.mass) * G * v.gm0
    ref = solve_ivp(lambda t, y: [y[1], -mgGM * math.sin(y[0]) / I0], (0, r.t[-1]),
                    [math.radians(20), 0], t_eval=r.t, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(r.x[:, 2], ref.y[0], atol=1e-8)
    assert np.max(np.abs(r.x[:, 0])) == 0.0  # the gimbal never moves
    # Small-angle period check on the linear frequency sqrt(mgGM0 / I0).
    assert math.sqrt(mgGM / I0) == pytest.approx(2.370, abs=1e-3)


@pytest.mark.parametrize("name", ["thesis-water-a", "thesis-land", "thesis-water-b"])
def test_mirror_symmetry(preset, name):
    """Negating the initial state negates the whole trajectory (no disturbance)."""
    s = preset(name, "initial.precession_deg=3", "initial.roll_rate_deg_s=-4")
    sim = Simulator(s)
    c = make_controller(s)
    a = sim.run(c)
    b = sim.run(c, x0=-np.asarray(s.initial.state))
    np.testing.assert_allclose(b.x, -a.x, atol=1e-12)
    np.testing.assert_allclose(b.u, -a.u, atol=1e-9)


@pytest.mark.parametrize("name", ["thesis-water-a", "thesis-land", "thesis-disturbed-periodic",
                                  "thesis-disturbed-constant"])
def test_energy_identity_over_10_s(preset, name):
    """E(t) - E(0) = integral of u theta_dot + M_d rho_dot dt (thesis 5.4,
    docs/physics.md#energy-identity)."""
    s = preset(name, "simulation.duration=10", "gyro.loss_angle_deg=180",
               "simulation.roll_limit_deg=180")
    r = Simulator(s).run(make_controller(s))
    assert r.metrics["energy_balance_rel_error"] < 1e-5
    de = r.energy - r.energy[0]
    assert np.max(np.abs(de - r.work)) < 1e-5 * max(np.max(np.abs(r.work)), 1.0)


def test_integrator_converges(preset):
    """Halving the inner RK4 step changes the trajectory by < 1e-8 rad; 4th-order rate."""
    runs = {}
    for n in (8, 16, 32, 64):
        s = preset("thesis-disturbed-periodic", "simulation.duration=10",
                   f"simulation.substeps={n}")
        runs[n] = Simulator(s).run(make_controller(s)).x[:, [0, 2]]
    change = {n: np.max(np.abs(runs[n] - runs[2 * n])) for n in (8, 16, 32)}
    assert change[32] < 1e-8
    assert 10 < change[8] / change[16] < 22  # about 2^4 for RK4


def test_thesis_tables_5_3_2_to_5_3_4(preset):
    """Published gains: lost after about 1.5 s (constant), about 8 s (periodic wave), held
    beyond 10 s (both periodic)."""
    ends = {}
    for name in ("thesis-disturbed-constant", "thesis-disturbed-periodic-wave",
                 "thesis-disturbed-periodic"):
        s = preset(name)
        ends[name] = Simulator(s).run(make_controller(s)).metrics
    c = ends["thesis-disturbed-constant"]
    assert c["stop_reason"] == "precession_limit"
    assert c["endurance_s"] == pytest.approx(1.5, abs=0.3)
    w = ends["thesis-disturbed-periodic-wave"]
    assert w["stop_reason"] == "precession_limit"
    assert w["endurance_s"] == pytest.approx(8.0, abs=1.2)
    p = ends["thesis-disturbed-periodic"]
    assert p["stop_reason"] == "duration" and p["endurance_s"] is None
    assert p["max_abs_precession_deg"] < 90


def test_stop_reasons_and_metrics(preset):
    s = preset("thesis-water-a", "simulation.roll_limit_deg=10")
    r = Simulator(s).run(make_controller(s))
    assert r.stop_reason == "roll_limit" and r.endurance_s == 0.0  # starts at 20 deg
    s = preset("thesis-water-a")
    r = Simulator(s).run(make_controller(s))
    m = r.metrics
    assert m["stop_reason"] == "duration" and m["endurance_s"] is None
    assert m["max_abs_roll_deg"] == pytest.approx(20.0, abs=1e-6)
    t_rec = m["recovery_time_s"]
    after = r.t >= t_rec
    assert np.all(np.abs(np.degrees(r.x[after, 2])) < 1.0)
    assert np.abs(np.degrees(r.x[r.t < t_rec][-1, 2])) >= 1.0
    H = s.gyro.angular_momentum
    tau = np.abs(H * np.cos(r.x[:, 0]) * r.x[:, 1])
    assert m["max_abs_gyro_torque_Nm"] == pytest.approx(tau.max(), rel=1e-12)
    assert m["max_abs_motor_torque_Nm"] == pytest.approx(np.abs(r.u).max())


def test_torque_limit_saturates(preset):
    s = preset("thesis-water-a", "controller.torque_limit=50")
    r = Simulator(s).run(make_controller(s))
    assert np.max(np.abs(r.u)) == pytest.approx(50.0)
    loop = Simulator(s)._run_loop(make_controller(s), np.asarray(s.initial.state),
                                  Simulator(s).disturbance_samples(1000), 1000)
    np.testing.assert_allclose(loop[0], r.x[:1001], atol=1e-10)  # fast path == loop path


def test_batch_equals_single_runs(preset):
    s = preset("thesis-disturbed-periodic-wave", "simulation.duration=12")
    sim = Simulator(s)
    K = np.asarray(s.controller.gains)
    rolls = np.radians(np.linspace(1.0, 16.0, 37))  # 37 runs: two threads, one run padded
    x0s = np.zeros((rolls.size, 4))
    x0s[:, 2] = rolls
    out = sim.run_batch(K, 0.0, x0s)
    assert out["final_state"].shape == (37, 4)
    for i in range(0, 37, 4):
        r = sim.run(StateFeedback(K), x0=x0s[i])
        if r.endurance_s is None:
            assert np.isnan(out["endurance_s"][i])
        else:
            assert out["endurance_s"][i] == pytest.approx(r.endurance_s, abs=1e-12)
        assert out["stop_reason"][i] == r.stop_reason
        assert out["max_abs_roll_deg"][i] == pytest.approx(r.metrics["max_abs_roll_deg"], abs=1e-6)


def test_land_mode_falls_as_the_inverted_pendulum(preset):
    """No spin, no torque: I0 rho'' = (mB dB + mG dG) g sin(rho) (thesis eq. 5.1)."""
    s = preset("thesis-land", "controller.kind='none'", "gyro.spin=0", "simulation.substeps=16")
    r = Simulator(s).run(NoControl())
    v, g = s.vessel, s.gyro
    IG11 = g.mass * (3 * g.radius ** 2 + g.thickness ** 2) / 12
    I0 = v.body_mass * (v.height ** 2 + v.width ** 2) / 12 + v.body_mass * v.body_cg_height ** 2 \
        + g.mass * g.cg_height ** 2 + IG11
    mgd = (v.body_mass * v.body_cg_height + g.mass * g.cg_height) * G
    hit = lambda t, y: abs(y[0]) - math.radians(s.simulation.roll_limit_deg)  # noqa: E731
    hit.terminal = True
    ref = solve_ivp(lambda t, y: [y[1], mgd * math.sin(y[0]) / I0], (0, 5),
                    [math.radians(5), 0], events=hit, rtol=1e-11, atol=1e-12)
    assert r.stop_reason == "roll_limit"
    assert r.endurance_s == pytest.approx(ref.t_events[0][0], abs=2e-4)


@pytest.mark.parametrize("name", ["thesis-water-a", "thesis-disturbed-periodic"])
def test_energy_identity_with_gz_restoring(preset, name):
    """The identity still holds with the hull's GZ curve as the restoring moment (issue 4)."""
    s = preset(name, "vessel.restoring='gz'", "vessel.hull='newt-round-bilge'",
               "simulation.duration=10", "gyro.loss_angle_deg=180")
    r = Simulator(s).run(make_controller(s))
    assert r.metrics["energy_balance_rel_error"] < 1e-5


@pytest.mark.parametrize("name", ["thesis-disturbed-constant", "thesis-disturbed-periodic",
                                  "thesis-water-b"])
def test_stroke_impulse_identity(preset, name):
    """integral of the counter torque over a stroke = -H (sin theta_2 - sin theta_1): the
    bound on what a gyro can give (docs/physics.md#impulse-identity), to integrator accuracy."""
    s = preset(name, "simulation.duration=10")
    r = Simulator(s).run(make_controller(s))
    H = s.gyro.angular_momentum
    closed = -H * (np.sin(r.x[:, 0]) - np.sin(r.x[0, 0]))
    assert np.max(np.abs(r.impulse - closed)) < 1e-6 * H
    # A whole stroke from the start to the largest precession reached, at most H.
    k = int(np.argmax(np.abs(r.x[:, 0])))
    assert abs(r.impulse[k]) <= H * 1.000001


def test_undamped_swing_is_not_a_recovery(preset):
    """No spin, no torque: the hull swings undamped at +-20 deg; whatever the last sample,
    it has not recovered, and its energy is conserved (relative error tiny, not 1)."""
    for duration in (10.0, 10.37, 11.0):
        s = preset("thesis-water-a", "gyro.spin=0", "controller.kind='none'",
                   f"simulation.duration={duration}")
        r = Simulator(s).run(NoControl())
        assert r.metrics["recovery_time_s"] is None
        assert r.metrics["energy_balance_rel_error"] < 1e-6


def test_spread_metrics_are_about_the_mean():
    """mean, standard deviation and 2 sigma significant amplitude of a sine on an offset (issue 12):
    over whole cycles the mean is the offset, the deviation amplitude / sqrt(2), the rms the root of
    the sum of their squares."""
    from gyrostab.models.sim.simulator import run_metrics

    t = np.linspace(0.0, 10.0, 1001)
    x = np.zeros((t.size, 4))
    x[:, 2] = np.radians(2.0 + 3.0 * np.sin(2 * np.pi * t))
    x[:, 0] = np.radians(-5.0 + 8.0 * np.cos(2 * np.pi * t))
    ones, u = np.ones(t.size), np.zeros(t.size - 1)
    m = run_metrics(t, x, u, 0 * ones, ones, 0 * ones, "duration", None)
    # the 1001 samples repeat the first one at the end: the discrete means are within 1e-2 deg
    assert m["mean_roll_deg"] == pytest.approx(2.0, abs=1e-2)
    assert m["roll_std_deg"] == pytest.approx(3.0 / np.sqrt(2), rel=1e-3)
    assert m["significant_roll_amplitude_deg"] == pytest.approx(2 * m["roll_std_deg"], rel=1e-12)
    assert m["rms_roll_deg"] ** 2 == pytest.approx(m["mean_roll_deg"] ** 2
                                                   + m["roll_std_deg"] ** 2, rel=1e-9)
    assert m["mean_precession_deg"] == pytest.approx(-5.0, abs=1e-2)
    assert m["precession_std_deg"] == pytest.approx(8.0 / np.sqrt(2), rel=1e-3)


def test_long_run_in_chunks_is_the_one_call_run_to_the_bit(preset, monkeypatch):
    """A run longer than ``ACCUMULATE_CHUNK`` periods goes in calls of that many with the
    state carried: the same states, torques and quadratures as one call over the run."""
    from gyrostab.models.sim import simulator

    s = preset("thesis-disturbed-periodic", "simulation.duration=10.05")
    whole = Simulator(s).run(make_controller(s))
    monkeypatch.setattr(simulator, "ACCUMULATE_CHUNK", 128)   # 1005 periods: 8 calls
    chunked = Simulator(s).run(make_controller(s))
    assert whole.x.shape == chunked.x.shape == (1006, 4)
    assert np.array_equal(whole.x, chunked.x) and np.array_equal(whole.u, chunked.u)
    assert np.array_equal(whole.work, chunked.work)

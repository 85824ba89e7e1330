"""Sampled-data designs: the zero-order hold, Van Loan's sampled cost, the sampled closed loop of
every preset's pole placement and LQR, the refusal of an unstable design, the thesis's gains."""
import json
import math

import control
import numpy as np
import pytest
from scipy.integrate import quad_vec
from scipy.linalg import expm

from gyrostab.models.config.scenario import preset_names
from gyrostab.models.craft import Craft
from gyrostab.models.errors import ParameterError
from gyrostab.models.sim.simulator import Simulator
from gyrostab.mpc.linear.feedback import lqr_gains, sampled_lqr_gains, sampled_place_gains
from gyrostab.mpc.linear.sampled import sampled_cost, split_hidden, zoh
from gyrostab.mpc.registry import make_controller

#: The thesis's published gains (Tables 5.1.1-5.3.1; models/config/presets/thesis-*.toml).
PUBLISHED = {
    "thesis-land": [-207.0, 10.0, -845.0, 132.0],
    "thesis-water-a": [32.3, 6.85, -31.4, 411.9],
    "thesis-water-b": [-38.3, 6.85, -52.9, 394.4],
    "thesis-disturbed-constant": [-23.0, 16.0, -2902.0, 283.8],
    "thesis-disturbed-periodic-wave": [-23.0, 16.0, -2902.0, 283.8],
    "thesis-disturbed-periodic": [-23.0, 16.0, -2902.0, 283.8],
}

DESIGN_PRESETS = [n for n in preset_names() if not n.startswith("thesis-")]


def _ab(s):
    return Craft.from_scenario(s).design_model.linearise(Craft.from_scenario(s).p.copy())


def test_zoh_is_the_held_input_response():
    A = np.array([[0.0, 1.0], [-4.0, -0.4]])
    B = np.array([[0.0], [2.0]])
    dt = 0.3
    Ad, Bd = zoh(A, B, dt)
    np.testing.assert_allclose(Ad, expm(A * dt), rtol=1e-12)
    integral, _ = quad_vec(lambda s: expm(A * s) @ B, 0.0, dt, epsabs=1e-13)
    np.testing.assert_allclose(Bd, integral, rtol=1e-9, atol=1e-12)


def test_sampled_cost_is_the_continuous_cost_over_one_period():
    A = np.array([[0.0, 1.0], [-4.0, -0.4]])
    B = np.array([[0.0], [2.0]])
    Q, R, dt = np.diag([3.0, 0.5]), np.array([[0.2]]), 0.3
    Qd, Rd, Nd = sampled_cost(A, B, Q, R, dt)
    x0, u = np.array([0.7, -1.1]), 0.9
    Ad_s = lambda s: expm(A * s)  # noqa: E731
    Bd_s = lambda s: zoh(A, B, s)[1] if s > 0 else np.zeros((2, 1))  # noqa: E731

    def running(s):
        x = Ad_s(s) @ x0 + (Bd_s(s) * u).ravel()
        return x @ Q @ x + R[0, 0] * u ** 2

    J, _ = quad_vec(running, 0.0, dt, epsabs=1e-12)
    Jd = x0 @ Qd @ x0 + Rd[0, 0] * u ** 2 + 2 * u * float(x0 @ Nd[:, 0])
    assert Jd == pytest.approx(float(J), rel=1e-9)


def test_sampled_placement_puts_z_at_exp_s_dt(preset):
    s = preset("thesis-water-a", "controller.gains=none")
    A, B = _ab(s)
    poles, dt = np.array([-5.0, -10.0, -15.0, -20.0]), s.simulation.dt
    K = sampled_place_gains(A, B, poles, dt)
    Ad, Bd = zoh(A, B, dt)
    z = np.sort(np.linalg.eigvals(Ad - Bd @ K[None, :]).real)
    np.testing.assert_allclose(z, np.sort(np.exp(poles * dt)), rtol=1e-8)


def test_sampled_lqr_is_dlqr_of_the_sampled_cost_and_tends_to_the_continuous(preset):
    s = preset("thesis-water-b", "controller.kind='lqr'", "controller.design='sampled'")
    A, B = _ab(s)
    Q, R = np.diag(s.controller.lqr_weights), np.array([[s.controller.lqr_input_weight]])
    K = sampled_lqr_gains(A, B, Q, R, 0.01)
    Kd, _, _ = control.dlqr(*zoh(A, B, 0.01), *sampled_cost(A, B, Q, R, 0.01))
    np.testing.assert_allclose(K, np.ravel(Kd), rtol=1e-12)
    np.testing.assert_allclose(make_controller(s).gains, K, rtol=1e-9)
    # As dt -> 0 the sampled-data LQR becomes the continuous one.
    np.testing.assert_allclose(sampled_lqr_gains(A, B, Q, R, 1e-5), lqr_gains(A, B, Q, R),
                               rtol=2e-2)


@pytest.mark.slow
@pytest.mark.parametrize("name", DESIGN_PRESETS)
def test_every_design_preset_is_sampled_stable_for_2_to_40_kg(preset, name):
    """The issue's check: spectral radius < 1 of every designed linear controller, sampled at
    the control period, for flywheels of 2 to 40 kg, on the design model and on the plant."""
    for mass in (2.0, 4.0, 8.0, 20.0, 40.0):
        s = preset(name, f"gyro.mass={mass}", "controller.gains=none")
        assert s.controller.design == "sampled"
        craft = Craft.from_scenario(s)  # one craft per mass, for the three laws
        for kind in ("pole", "lqr", "lqr-sat"):
            loop = make_controller(craft, kind).design
            assert loop.design == "sampled" and loop.dt_s == s.simulation.dt
            assert loop.spectral_radius < 1.0, (name, mass, kind)
            assert loop.plant_spectral_radius < 1.0, (name, mass, kind)
            assert loop.plant_states == craft.model.nx
            if kind == "pole":
                poles = s.controller.poles or (-20.0,) * 4
                assert loop.spectral_radius == pytest.approx(
                    math.exp(max(poles) * s.simulation.dt), abs=2e-3)


def test_the_plant_only_hides_the_free_sway_drift(preset):
    s = preset("design-wave-hold", "gyro.mass=8", "controller.kind='lqr'")
    loop = make_controller(s).design
    assert loop.plant_states == Craft.from_scenario(s).model.nx > 4 and loop.plant_hidden_modes == 1
    assert loop.plant_hidden_radius == pytest.approx(1.0, abs=1e-9)
    assert loop.spectral_radius == pytest.approx(0.99739, abs=1e-4)
    seen, hidden = split_hidden(np.diag([0.5, 0.2, 0.1, 0.3, 1.0]))
    assert sorted(seen) == [0.1, 0.2, 0.3, 0.5] and hidden.tolist() == [1.0]


def test_the_8_kg_lqr_holds_in_design_wave_hold(preset):
    """The issue's case: the continuous LQR's sampled loop has radius 3.2 at 8 kg and lost the
    gyro at 0.12 s with 7 kN m; the sampled-data LQR holds with a few N m."""
    over = ("gyro.mass=8", "controller.kind='lqr'", "simulation.duration=2")
    cont = make_controller(preset("design-wave-hold", *over, "controller.design='continuous'"))
    assert cont.design.design == "continuous"
    assert cont.design.spectral_radius == pytest.approx(3.2, abs=0.1)
    s = preset("design-wave-hold", *over)
    r = Simulator(s).run(make_controller(s))
    assert r.stop_reason == "duration" and r.duration == pytest.approx(2.0)
    assert r.metrics["max_abs_motor_torque_Nm"] < 20.0
    assert r.metrics["max_abs_roll_deg"] < 2.0


@pytest.mark.parametrize("kind, key", [("pole", "controller.poles")])
def test_an_unstable_sampled_design_is_refused_naming_the_parameter(preset, kind, key):
    # Poles so slow that z = exp(s dt) rounds onto the unit circle: the realised loop is not
    # stable (a four-fold pole spreads as eps^(1/4)).
    s = preset("thesis-water-a", "controller.gains=none", "controller.design='sampled'",
               "controller.poles=[-1e-9, -1e-9, -1e-9, -1e-9]")
    with pytest.raises(ParameterError, match=key) as info:
        make_controller(s, kind)
    assert "spectral radius" in str(info.value) and "dt = 0.01 s" in str(info.value)


def test_a_control_period_that_hides_the_nutation_is_refused(preset):
    s = preset("thesis-water-a")
    A, B = _ab(s)
    omega = float(np.max(np.abs(np.linalg.eigvals(A).imag)))
    with pytest.raises(ParameterError, match="simulation.dt"):
        sampled_place_gains(A, B, [-20.0] * 4, math.pi / omega)


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_the_replication_keeps_the_published_continuous_gains(preset, name):
    s = preset(name)
    assert s.controller.design == "continuous"
    c = make_controller(s)
    assert c.gains.tolist() == PUBLISHED[name]
    assert c.design.design == "explicit" and c.design.dt_s == s.simulation.dt


def test_the_thesis_continuous_design_is_unchanged(preset):
    """Without its gains, a thesis preset places -20 on (A, B) as imp3.m does."""
    s = preset("thesis-water-a", "controller.gains=none")
    A, B = _ab(s)
    K = make_controller(s).gains
    np.testing.assert_allclose(np.poly(A - B @ K[None, :]), np.poly([-20.0] * 4), rtol=1e-8)


def test_simulate_json_reports_the_sampled_loop(capsys):
    from gyrostab.studies.cli.main import main

    assert main(["simulate", "--scenario", "thesis-water-a", "--poles=-5,-6,-7,-8",
                 "--set", "controller.design='sampled'", "--duration", "0.2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)["controller_design"]
    assert d["design"] == "sampled" and d["dt_s"] == 0.01 and d["stable"] is True
    z = sorted(complex(*p).real for p in d["sampled_poles"])
    np.testing.assert_allclose(z, np.exp(np.array([-8.0, -7.0, -6.0, -5.0]) * 0.01), rtol=1e-8)
    assert d["spectral_radius"] == pytest.approx(math.exp(-0.05), rel=1e-8)

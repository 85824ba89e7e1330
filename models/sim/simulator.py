"""Closed-loop simulation: the controller sampled every ``dt`` and held, the plant by RK4.

The thesis restarts ``ode45`` at every control period (Appendix D, ``imp3.m``); here the plant
is integrated by the model's fixed-step RK4 inside each period (``simulation.substeps`` steps),
with the supplied work integrated alongside so that the energy identity of
docs/physics.md#energy-identity can be checked.
A run ends at its duration, or when ``|theta|`` reaches the
gyro's loss angle (``gyro.loss_angle_deg``) or ``|rho|`` the roll limit, whichever comes
first, or when the numbers break (``stop_reason = "diverged"``, below). A run asked not to stop
at the roll limit (``stop_at_roll_limit=False``: the comparison's runs) goes on through it;
``first_limit_s`` and ``time_over_limit_s`` record it either way.

Metrics (:func:`run_metrics`): the roll and precession statistics of
:func:`models.sim.motion_stats.motion_stats` over the measuring window, from
``simulation.metrics_start_s`` to the end of the run; a run that lost its gyro (precession at
the loss angle, or more than :data:`LOST_SHARE` of its record at the gimbal's stop, within
:data:`STOP_BAND_DEG` of the loss angle, where it gives no counter torque) or diverged has
``lost_at_s`` and its metrics up to the last instant before the loss
(docs/study.md#fair-metrics, docs/limits.md#a-gyro-at-its-stop).

Divergence: a control period is *unresolved* when the state at either of its ends is not
finite, or when the fastest local mode there, the spectral radius ``|lambda|`` of the plant's
Jacobian ``d xdot / d x`` (the model's own, :attr:`GyroRollModel.jacobians`, by
:func:`models.dynamics.local_modes.fastest_local_modes`), times the RK4 substep ``h = dt /
substeps`` exceeds :data:`RK4_STABILITY_LIMIT`. Within a period the torque
is held, so this Jacobian (independent of ``u``, which enters additively) is exactly what
governs RK4's error growth; beyond the limit that growth is unbounded (Hairer & Wanner,
*Solving ODEs II*, sec. IV.2). A run whose first unresolved period starts before its
physical stop ends there: ``stop_reason = "diverged"``, no endurance, ``diverged_at_s`` the
start of that period, the metrics over the states up to it, and ``divergence_hint`` naming
the likely cause (the substep against the nutation ``H / sqrt(IG22 I_rho)``, the spin, the
gains). A diverged run is never reported as a precession or roll limit.

Controllers implement :class:`models.sim.controller.Controller` (no import of ``mpc``):
``setup(plant)``, ``reset()``, ``__call__(t, x) -> torque`` and, for pure state feedback
``u = sat(-K x)``, a ``state_feedback`` attribute ``(K, torque_limit)`` that lets the whole run
go to CasADi in one call.
"""
from __future__ import annotations

import functools
import math
import os
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from gyrostab.models.craft import Craft, as_craft
from gyrostab.models.dynamics.integrators import (
    feedback_batch_simulator,
    feedback_simulator,
    law_simulator,
    plant_step,
)
from gyrostab.models.dynamics.local_modes import (
    StateScreen,
    balanced_bounds,
    balancing,
    bound_values,
    fastest_local_modes,
)
from gyrostab.models.dynamics.model import GyroRollModel
from gyrostab.models.sea.disturbances import Disturbance
from gyrostab.models.sim.motion_stats import motion_stats, window_mask
from gyrostab.models.util.buffered import BufferedCall, call, map_rows
from gyrostab.models.util.compile_cache import compiled
from gyrostab.models.util.limits import check_run_length

RECOVERY_BAND_DEG = 1.0  # |roll| below this counts as recovered (docs/study.md#fair-metrics)
RECOVERY_HOLD_S = 1.0    # ... if it stays there at least this long before the run ends
#: A gimbal within this band (deg) of the loss angle is at its stop: its counter torque
#: ``-H cos(theta) theta_dot`` has at most sin(1 deg) = 1.7 % of its authority at a 90 deg
#: loss angle, so it counts as time over the limit (docs/limits.md#a-gyro-at-its-stop).
STOP_BAND_DEG = 1.0
#: A run whose gimbal spends more than this share of its record (the measuring window) at
#: its stop has lost its gyro, from the first instant there (docs/limits.md#a-gyro-at-its-stop).
LOST_SHARE = 0.01
#: Largest |lambda| h one RK4 step resolves: its stability interval is 2.785 on the negative
#: real axis and 2 sqrt(2) = 2.83 on the imaginary one (Hairer & Wanner, sec. IV.2).
RK4_STABILITY_LIMIT = 2.78
#: |lambda| dt beyond which a torque held over a control period cannot follow a closed-loop
#: pole (a sampled loop with |lambda| dt > 2 is unstable for a real pole: Franklin, Powell
#: & Workman, *Digital Control of Dynamic Systems*, sec. 4.3); used only in the hint.
HELD_POLE_LIMIT = 2.0
#: The controller loop checks the fastest local mode every this many periods (the whole
#: run is checked afterwards at every sample): an unresolved run stops within them.
LOOP_CHECK_PERIODS = 10
STOP_REASONS = ("duration", "precession_limit", "roll_limit", "diverged")
BATCH_CHUNK_MIN = 16     # runs per CPU thread below which a batch stays on one thread


@dataclass(frozen=True)
class Plant:
    """What a controller may know of the plant it is set up for: the craft, its model and
    parameters, the disturbance and the control period (s)."""

    craft: Craft
    model: GyroRollModel
    p: np.ndarray
    disturbance: Disturbance
    dt: float


@dataclass
class SimulationResult:
    """Time series at the control instants and the run's metrics.

    ``t`` (n+1) s; ``x`` (n+1, nx) rad, rad/s (the first four [theta, theta_dot, rho,
    rho_dot], then with hydrodynamics the sway velocity m/s and the radiation states);
    ``u`` (n) N m held over each period;
    ``gyro_torque`` (n+1) N m, the counter torque ``-H cos(theta) theta_dot`` on the hull;
    ``energy`` and ``work`` (n+1) J (the work net of the radiated energy); ``impulse`` (n+1)
    N m s, the running integral of the counter torque; ``disturbance`` (n+1, nd) N m (and the
    sway force, N); ``elevation`` (n+1) m, the wave elevation at G the loads belong to.
    """

    scenario: str
    controller: str
    gains: list | None
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    gyro_torque: np.ndarray
    energy: np.ndarray
    work: np.ndarray
    impulse: np.ndarray
    disturbance: np.ndarray
    dt: float
    duration: float
    stop_reason: str
    endurance_s: float | None
    loss_angle_deg: float
    roll_limit_deg: float
    controller_stats: dict = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    diverged_at_s: float | None = None
    divergence_hint: str | None = None
    elevation: np.ndarray | None = None
    hydrodynamics: dict = field(default_factory=dict)

    def to_dict(self, series: bool = False) -> dict:
        """Summary as a dict: scenario, controller, gains, duration and dt (s), the metrics, the
        controller's stats; with ``series`` also the time series (:meth:`series`)."""
        out = {"scenario": self.scenario, "controller": self.controller, "gains": self.gains,
               "duration_s": self.duration, "dt_s": self.dt, **self.metrics}
        if self.hydrodynamics:
            out["hydrodynamics"] = self.hydrodynamics
        if self.controller_stats:
            out["controller_stats"] = self.controller_stats
        if series:
            out["series"] = self.series()
        return out

    def series(self) -> dict:
        """Columns for CSV and JSON: time, angles in degrees, torques in N m."""
        u = np.append(self.u, np.nan)
        extra = {}
        if self.elevation is not None:
            extra["wave_elevation_m"] = self.elevation
        if self.disturbance.shape[1] > 2:
            extra["sway_force_N"] = self.disturbance[:, 2]
        if self.x.shape[1] > 4:
            extra["sway_velocity_m_s"] = self.x[:, 4]
        return {
            "t_s": self.t, "precession_deg": np.degrees(self.x[:, 0]),
            "precession_rate_deg_s": np.degrees(self.x[:, 1]),
            "roll_deg": np.degrees(self.x[:, 2]), "roll_rate_deg_s": np.degrees(self.x[:, 3]),
            "motor_torque_Nm": u, "gyro_torque_Nm": self.gyro_torque,
            "wave_moment_Nm": self.disturbance[:, 0],
            "wind_moment_Nm": self.disturbance[:, 1] * np.cos(self.x[:, 2]),
            "energy_J": self.energy, "work_J": self.work, "impulse_Nms": self.impulse,
            **extra,
        }


def first_crossings(t, values, limit) -> tuple[np.ndarray, np.ndarray]:
    """Per row of ``values`` (runs x samples): the first sample index where ``|value| >=
    limit`` or is non-finite (-1 if none), and the crossing time interpolated linearly
    between that sample and the one before (NaN if none)."""
    mag = np.abs(np.atleast_2d(values))
    bad = ~np.isfinite(mag) | (mag >= limit)
    hit = bad.any(axis=1)
    k = np.where(hit, np.argmax(bad, axis=1), -1)
    rows = np.arange(mag.shape[0])
    kk = np.maximum(k, 1)
    a, b = mag[rows, kk - 1], mag[rows, kk]
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(np.isfinite(b) & (b != a), (limit - a) / (b - a), 1.0)
    time = t[kk - 1] + np.clip(frac, 0.0, 1.0) * (t[kk] - t[kk - 1])
    time = np.where(k == 0, t[0], time)
    return k, np.where(hit, time, np.nan)


def stop_of(t, theta, rho, theta_limit, rho_limit):
    """Per run: (stop_reason, endurance time or NaN, last sample index kept)."""
    k_th, t_th = first_crossings(t, theta, theta_limit)
    k_rho, t_rho = first_crossings(t, rho, rho_limit)
    n_last = np.atleast_2d(theta).shape[1] - 1
    theta_first = (k_th >= 0) & ((k_rho < 0) | (t_th <= np.where(k_rho >= 0, t_rho, np.inf)))
    reason = np.where(theta_first, "precession_limit",
                      np.where(k_rho >= 0, "roll_limit", "duration"))
    endurance = np.where(theta_first, t_th, np.where(k_rho >= 0, t_rho, np.nan))
    k_end = np.where(theta_first, k_th, np.where(k_rho >= 0, k_rho, n_last))
    return reason, endurance, k_end


def metrics_end(reason, k_end) -> np.ndarray:
    """Per run: the last sample index its metrics use: the stop's ``k_end``, or for a gyro lost
    at the loss angle (``precession_limit``) the sample before the crossing (at least 0)."""
    k_end = np.asarray(k_end)
    return np.where(np.asarray(reason) == "precession_limit", np.maximum(k_end - 1, 0), k_end)


def run_metrics(t, x, u, gyro_torque, energy, work, stop_reason, endurance,
                start_s: float = 0.0, motor_driven: bool = True) -> dict:
    """The metrics of a run from its time series (SI in, degrees out where named), over the
    samples given (the caller cuts a lost run before its loss).

    The roll and precession statistics are :func:`models.sim.motion_stats.motion_stats` over the
    window ``t >= start_s`` (s; ``window_s`` the instants used); the torques, the motor energy
    (J) and the energy balance over every sample given (docs/study.md#fair-metrics).
    ``motor_driven`` False: the gimbal is held by a brake, not the motor (a lock), and the
    motor energy is zero.
    """
    roll = x[:, 2]
    finite = np.isfinite(x).all(axis=1) & np.isfinite(energy) & np.isfinite(gyro_torque)
    stats = motion_stats(t[finite], x[finite], start_s)
    recovery = None
    if stop_reason == "duration":
        outside = np.abs(np.degrees(roll)) >= RECOVERY_BAND_DEG
        if not outside.any():
            recovery = 0.0
        elif not outside[-1]:
            settled = float(t[int(np.nonzero(outside)[0][-1]) + 1])
            # An undamped swing that happens to end inside the band has not recovered.
            if t[-1] - settled >= min(RECOVERY_HOLD_S, 0.5 * t[-1]):
                recovery = settled
    # Energy identity, docs/physics.md#energy-identity: E(t) - E(0) = integral of supplied power.
    de = energy[finite] - energy[0]
    wk = work[finite]
    # Relative to the energy in play: the change, the work, and the energy itself (a run
    # that conserves its energy exactly has no change and no work to compare with).
    scale = max(float(np.max(np.abs(de), initial=0.0)), float(np.max(np.abs(wk), initial=0.0)),
                float(np.max(np.abs(energy[finite]), initial=0.0)), 1e-12)
    residual = float(np.max(np.abs(de - wk), initial=0.0))
    rel_error = residual / scale if finite.any() and math.isfinite(residual / scale) else None
    return {
        "endurance_s": endurance,
        "stop_reason": stop_reason,
        **stats,
        "max_abs_gyro_torque_Nm": float(np.max(np.abs(gyro_torque[finite]), initial=0.0)),
        "max_abs_motor_torque_Nm": float(np.max(np.abs(u[np.isfinite(u)]), initial=0.0)),
        "recovery_time_s": recovery,
        "motor_energy_J": motor_energy(x[:, 0], u) if motor_driven else 0.0,
        "energy_balance_rel_error": rel_error,
    }


def motor_energy(theta, u) -> float:
    """The motor's energy over a run, J: per control period the magnitude of the work of its held
    torque, ``|u_k (theta_{k+1} - theta_k)|`` (exact for a torque held over the period, the
    quadrature of the energy identity, docs/physics.md#energy-identity), summed; driving and
    braking both count (no regeneration). ``theta`` (n+1) rad, ``u`` (n) N m."""
    u = np.asarray(u, float)
    if not u.size:
        return 0.0
    dtheta = np.diff(np.asarray(theta, float)[:u.size + 1])
    return float(np.sum(np.abs(u * dtheta)))


def first_unresolved(lam: np.ndarray, h: float) -> np.ndarray:
    """Per row of ``lam`` (runs x samples, 1/s): the first period ``k`` whose end states
    ``k`` or ``k + 1`` have ``|lambda| h > RK4_STABILITY_LIMIT`` or are not finite (-1 if
    none)."""
    lam = np.atleast_2d(lam)
    worst = np.maximum(lam[:, :-1], lam[:, 1:]) * h
    bad = ~(worst <= RK4_STABILITY_LIMIT)
    return np.where(bad.any(axis=1), np.argmax(bad, axis=1), -1)


def divergence_hint(model: GyroRollModel, p, craft: Craft, lam: float, t: float,
                    gains=None) -> str:
    """The likely cause of a diverged run, with its numbers: the RK4 substep against the
    nutation ``H / sqrt(IG22 I_rho)`` (upright), the spin, the gains."""
    sim, gy = craft.simulation, craft.gyro
    h = sim.dt / sim.substeps
    A, B = model.linearise(p)
    # Upright: d theta_ddot / d rho_dot = H / IG22 and d rho_ddot / d theta_dot = -H / I_rho.
    nutation = math.sqrt(abs(A[1, 3] * A[3, 1]))
    local = ("a non-finite state or Jacobian" if not math.isfinite(lam) else
             f"a local mode |lambda| = {lam:.3g} 1/s, |lambda| h = {lam * h:.3g} > "
             f"{RK4_STABILITY_LIMIT}")
    text = (f"the RK4 substep h = dt / substeps = {sim.dt:g} / {sim.substeps} = {h:.3g} s met "
            f"{local} in the period from t = {t:g} s; ")
    need = max(1, math.ceil(sim.dt * nutation))  # |lambda| h <= 1 on the nutation
    text += (f"the nutation H / sqrt(IG22 I_roll) = {nutation:.4g} rad/s at gyro.spin = "
             f"{gy.spin:g} rad/s gives |lambda| h = {nutation * h:.3g}")
    if nutation * h > RK4_STABILITY_LIMIT:
        return text + (f": the step cannot resolve it; raise simulation.substeps to at least "
                       f"{need}, or lower simulation.dt or gyro.spin")
    if gains is not None:
        K = np.zeros((1, model.nx))
        K[0, :np.size(gains)] = np.ravel(gains)
        pole = float(np.max(np.abs(np.linalg.eigvals(A - B @ K))))
        text += (f"; the gains K = {[float(f'{k:.4g}') for k in K.ravel()]} put the fastest "
                 f"closed-loop pole at |lambda| = {pole:.3g} 1/s, |lambda| dt = "
                 f"{pole * sim.dt:.3g}")
        if pole * sim.dt > HELD_POLE_LIMIT:
            return text + (f": a torque held over dt = {sim.dt:g} s cannot follow it (above "
                           f"{HELD_POLE_LIMIT}); choose slower poles or gains, or set "
                           "controller.torque_limit")
    return text + ("; the initial rates, the disturbance or the torque drove the state beyond "
                   "what the step resolves: lower them or simulation.dt")


@functools.lru_cache(maxsize=16)
def energy_and_counter_torque(model: GyroRollModel) -> ca.Function:
    """``(x, p) -> [E, tau]`` at one state: the model's energy (J) and the gyro's counter
    torque (N m), the expressions of ``model.energy`` and ``model.counter_torque`` in one
    function compiled to C (:func:`models.util.compile_cache.compiled`, once per model), to be
    mapped over a run's samples: the same numbers as the two interpreted functions, in a third
    of the time."""
    both = ca.vertcat(model.energy_expr, model.counter_torque_expr)
    return compiled(ca.Function("energy_counter_torque", [model.x, model.p], [both]))


def _stage_times(t0: float, dt: float, substeps: int, steps: int) -> np.ndarray:
    """RK4 stage times ``t_k + i h / 2`` (steps x (2 substeps + 1))."""
    offsets = np.arange(2 * substeps + 1) * (dt / (2 * substeps))
    return t0 + dt * np.arange(steps)[:, None] + offsets[None, :]


#: Periods per call of a whole-run function (``mapaccum``) in a longer run: CasADi builds the
#: function of a few thousand periods in a few hundredths of a second, of 16384 periods and
#: more in over a second (measured on the sway-roll plant), so a long run (a stationary record
#: of tens of thousands of periods) goes in calls of this many and one of the rest, the state
#: carried from each call to the next (the same numbers as one call).
ACCUMULATE_CHUNK = 4096


def accumulated(make, x0, Dflat, *args) -> tuple:
    """``(X, U, Q)`` of a whole-run function over the columns of ``Dflat`` (one per period):
    ``make(n)`` the function of ``n`` periods (``(x0, D, *args) -> (X, U, Q)``,
    :func:`models.dynamics.integrators.feedback_simulator` and its kin), called on
    :data:`ACCUMULATE_CHUNK` periods at a time beyond that many."""
    steps = Dflat.shape[1]
    if steps <= ACCUMULATE_CHUNK:
        return call(make(steps), x0, Dflat, *args)
    parts, x = [], x0
    for i in range(0, steps, ACCUMULATE_CHUNK):
        n = min(ACCUMULATE_CHUNK, steps - i)
        part = call(make(n), x, Dflat[:, i:i + n], *args)
        parts.append(part)
        x = part[0][:, -1]
    return tuple(np.hstack(p) for p in zip(*parts, strict=True))


class Simulator:
    """Closed-loop simulator of one craft (a :class:`models.craft.Craft`, or a scenario built
    into one); build once, run many controllers or states. ``model`` and ``disturbance``
    replace the craft's (the co-design's periodic check, a test's plant)."""

    def __init__(self, craft, model: GyroRollModel | None = None,
                 disturbance: Disturbance | None = None):
        craft = as_craft(craft)
        self.craft = craft
        self.model = model or craft.model
        self.p = craft.p
        self.disturbance = disturbance if disturbance is not None else craft.disturbance
        sim = craft.simulation
        self.dt, self.substeps = sim.dt, sim.substeps
        self.theta_limit = craft.loss_angle_rad
        self.theta_stop = max(0.0, self.theta_limit - math.radians(STOP_BAND_DEG))
        self.rho_limit = math.radians(sim.roll_limit_deg)
        self._dist_cache: dict = {}
        self._elevation_cache: dict = {}
        # (model, parameters, StateScreen) of the divergence screen, built on first use
        self._screen: tuple | None = None

    def _steps(self, duration: float | None) -> int:
        """Control periods of a run of ``duration`` s (default the scenario's), checked
        before anything is allocated (:func:`models.util.limits.check_run_length`)."""
        if duration is None:
            return self.craft.simulation.steps
        return check_run_length("simulation.duration", float(duration), self.dt, self.substeps)

    @property
    def plant(self) -> Plant:
        """The :class:`Plant` a controller is set up for: craft, model, parameters, disturbance,
        dt (s)."""
        return Plant(self.craft, self.model, self.p, self.disturbance, self.dt)

    def disturbance_samples(self, steps: int) -> np.ndarray:
        """Disturbance at every RK4 stage time: (nd, steps, 2 substeps + 1), N m (cached)."""
        if steps not in self._dist_cache:
            times = _stage_times(0.0, self.dt, self.substeps, steps)
            self._dist_cache = {steps: self.disturbance.samples(times, self.model.nd)}
        return self._dist_cache[steps]

    def _elevation(self, n: int) -> np.ndarray:
        """Wave elevation at G (m) at the first ``n`` control instants ``k dt`` (cached for
        the longest ``n`` asked)."""
        cached = self._elevation_cache.get("z")
        if cached is None or cached.size < n:
            cached = self.disturbance.elevation(self.dt * np.arange(n))
            self._elevation_cache = {"z": cached}
        return cached[:n]

    # ------------------------------------------------------------------------------------
    def run(self, controller, duration: float | None = None, x0=None,
            name: str | None = None, stop_at_roll_limit: bool = True) -> SimulationResult:
        """Simulate ``controller`` from ``x0`` (the scenario's initial state by default); with
        ``stop_at_roll_limit`` False the run goes on through the roll limit (it still ends
        where the gyro is lost or the numbers break)."""
        steps = self._steps(duration)
        rho_stop = self.rho_limit if stop_at_roll_limit else math.inf
        x0 = self._full_state(self.craft.initial.state if x0 is None else x0)
        D = self.disturbance_samples(steps)
        if hasattr(controller, "setup"):
            controller.setup(self.plant)
        controller.reset()
        feedback = getattr(controller, "state_feedback", None)
        law = getattr(controller, "closed_loop_law", None)
        wall = time.perf_counter()
        if feedback is not None:
            X, U, W = self._run_feedback(feedback, x0, D, steps)
        elif law is not None:
            X, U, W = self._run_law(law, x0, D, steps)
        else:
            X, U, W = self._run_loop(controller, x0, D, steps, rho_stop)
        wall = time.perf_counter() - wall
        t = self.dt * np.arange(X.shape[0])
        return self._result(controller, name, t, X, U, W, D, steps, wall, rho_stop,
                            ran_law=feedback is None and law is not None)

    def _full_state(self, x0) -> np.ndarray:
        """``x0`` with the hydrodynamic states (sway velocity, memory) appended at rest when
        only the first four are given."""
        x0 = np.asarray(x0, float)
        if x0.shape[-1] == self.model.nx:
            return x0
        out = np.zeros(x0.shape[:-1] + (self.model.nx,))
        out[..., :x0.shape[-1]] = x0
        return out

    def _gains(self, K) -> np.ndarray:
        """The feedback row over the model's state: gains on the first four, zeros after."""
        out = np.zeros((1, self.model.nx))
        out[0, :np.size(K)] = np.ravel(np.asarray(K, float))
        return out

    def _run_feedback(self, feedback, x0, D, steps):
        K, umax = feedback
        # Column k is D[:, k, :] flattened column-major, as CasADi's reshape reads it.
        Dflat = D.transpose(2, 0, 1).reshape(-1, steps)
        X, U, W = accumulated(
            lambda n: feedback_simulator(self.model, self.dt, self.substeps, n), x0, Dflat,
            self.p, self._gains(K), umax or 0.0)
        X = np.vstack([x0, X.T])
        return X, U.ravel(), W.T

    def _run_law(self, law, x0, D, steps):
        """The whole run of a controller's CasADi law (``closed_loop_law``) in whole-run
        calls (:func:`accumulated`)."""
        Dflat = D.transpose(2, 0, 1).reshape(-1, steps)
        X, U, W = accumulated(
            lambda n: law_simulator(self.model, self.dt, self.substeps, n, law), x0, Dflat,
            self.p)
        return np.vstack([x0, X.T]), U.ravel(), W.T

    def _run_loop(self, controller, x0, D, steps, rho_stop: float | None = None):
        rho_stop = self.rho_limit if rho_stop is None else rho_stop
        # the plant step evaluated in place (no conversion of its arguments and results)
        step = BufferedCall(plant_step(self.model, self.dt, self.substeps))
        x_in, u_in, d_in, p_in = step.inputs
        p_in[:] = self.p
        x_next, w_next = step.outputs
        Dk = D.transpose(1, 2, 0).reshape(steps, -1)   # period k: D[:, k, :] column-major
        X = np.empty((steps + 1, self.model.nx))
        U = np.empty(steps)
        W = np.empty((steps, 2))
        X[0] = x0
        x = x0
        h = self.dt / self.substeps
        for k in range(steps):
            # an unresolved period (the whole run is checked afterwards) ends the loop: the
            # controller never sees the garbage after it
            unresolved = k % LOOP_CHECK_PERIODS == 0 and not self._resolved(x, D[:, k, 0], h)
            u = float(controller(k * self.dt, x))
            x_in[:] = x
            u_in[0] = u
            d_in[:] = Dk[k]
            step()
            x = x_next.copy()
            X[k + 1], U[k], W[k] = x, u, w_next
            if unresolved or not (np.isfinite(x).all() and abs(x[0]) < self.theta_limit
                                  and abs(x[2]) < rho_stop):
                return X[:k + 2], U[:k + 1], W[:k + 1]
        return X, U, W

    def _resolved(self, x, d, h: float) -> bool:
        """Whether RK4 at substep ``h`` resolves the fastest local mode at state ``x``."""
        screen = self._screen        # one state at a time, in place (the same numbers)
        if screen is None or screen[0] is not self.model or screen[1] is not self.p:
            screen = self._screen = (self.model, self.p, StateScreen(self.model, self.p))
        lam = screen[2].fastest(x, d, RK4_STABILITY_LIMIT / h)
        return bool(lam * h <= RK4_STABILITY_LIMIT)

    def _limit_times(self, t, X) -> dict:
        """``first_limit_s``: the first time (s, interpolated as the stop) ``|theta|`` reaches
        the gimbal's stop (within :data:`STOP_BAND_DEG` of the loss angle) or ``|rho|`` the roll
        limit, None if never; ``time_over_limit_s``: the samples at or past either limit times
        ``dt`` (s)."""
        over = (np.abs(X[:, 0]) >= self.theta_stop) | (np.abs(X[:, 2]) >= self.rho_limit)
        if t.size == 1:  # one sample: nothing to interpolate between
            first = [t[0] if over[0] else np.nan]
        else:
            first = [first_crossings(t, X[:, i], lim)[1][0]
                     for i, lim in ((0, self.theta_stop), (2, self.rho_limit))]
        return {"first_limit_s": None if np.isnan(first).all() else float(np.nanmin(first)),
                "time_over_limit_s": float(np.count_nonzero(over) * self.dt)}

    def _at_stop(self, t, X, start_s: float) -> tuple[float, int | None]:
        """``(time_at_stop_s, k)``: the time (s) the gimbal spends at its stop (``|theta|``
        within :data:`STOP_BAND_DEG` of the loss angle) over the record ``t >= start_s``, and
        when that exceeds :data:`LOST_SHARE` of the record the first sample at the stop (the
        loss), else None."""
        theta = np.abs(X[:, 0])
        at = np.isfinite(theta) & (theta >= self.theta_stop)
        window = window_mask(t, start_s)
        time = float(np.count_nonzero(at & window) * self.dt)
        record = float(np.count_nonzero(window) * self.dt)
        if not (record > 0 and time > LOST_SHARE * record):
            return time, None
        return time, int(np.argmax(at))

    def _sample_disturbance(self, D, n: int) -> np.ndarray:
        """The disturbance (n x nd, N m) at the first ``n`` control instants."""
        return np.vstack([D[:, :, 0].T, D[:, -1:, -1].T])[:n]

    def _result(self, controller, name, t, X, U, W, D, steps, wall,
                rho_stop: float, ran_law: bool = False) -> SimulationResult:
        craft = self.craft
        reason, end, k = stop_of(t, X[:, 0], X[:, 2], self.theta_limit, rho_stop)
        stop, k_end = str(reason[0]), int(k[0])
        endurance = None if np.isnan(end[0]) else float(end[0])
        dist = self._sample_disturbance(D, X.shape[0])
        h = self.dt / self.substeps
        lam = fastest_local_modes(self.model, self.p, X, dist, RK4_STABILITY_LIMIT / h)
        k_div = int(first_unresolved(lam, h)[0])
        K = getattr(controller, "gains", None)
        diverged_at = hint = None
        if 0 <= k_div < k_end:  # the numbers broke before any physical stop
            stop, endurance, k_end = "diverged", None, k_div
            diverged_at = float(t[k_div])
            hint = divergence_hint(self.model, self.p, craft,
                                   float(max(lam[k_div], lam[k_div + 1])), diverged_at, K)
        X, t = X[:k_end + 1], t[:k_end + 1]
        U, W = U[:k_end], W[:k_end]
        work = np.concatenate([[0.0], np.cumsum(W[:, 0])])
        impulse = np.concatenate([[0.0], np.cumsum(W[:, 1])])
        good = np.isfinite(X).all(axis=1)
        Xg = np.where(good[:, None], X, 0.0)
        samples = map_rows(energy_and_counter_torque(self.model), (Xg,), (self.p,))
        energy = np.where(good, samples[:, 0], np.nan)
        tau = np.where(good, samples[:, 1], np.nan)
        dist = dist[:k_end + 1]
        elevation = self._elevation(t.size)
        limits = self._limit_times(t, X)
        lost_at = diverged_at if stop == "diverged" else None
        n = int(metrics_end(stop, k_end)) + 1
        if stop == "precession_limit":  # the gyro is lost: metrics up to the instant before
            lost_at = endurance
        start_s = craft.simulation.metrics_start_s
        at_stop, k_stop = self._at_stop(t, X, start_s)
        if lost_at is None and k_stop is not None:  # pinned at its stop: lost from there
            lost_at, n = float(t[k_stop]), max(k_stop, 1)
        if math.isinf(rho_stop) and stop != "diverged":
            endurance = limits["first_limit_s"]  # time until the first limit, passed or not
        metrics = run_metrics(t[:n], X[:n], U[:n - 1], tau[:n], energy[:n], work[:n], stop,
                              endurance, start_s,
                              motor_driven=getattr(controller, "motor_driven", True))
        metrics.update(limits, lost_at_s=lost_at, time_at_stop_s=at_stop)
        metrics["diverged_at_s"], metrics["divergence_hint"] = diverged_at, hint
        metrics["wall_time_s"] = wall
        if ran_law:  # the samples the law acted on: every one but the last
            controller.record_run(t[:-1], X[:-1])
        stats = controller.stats() if hasattr(controller, "stats") else {}
        return SimulationResult(
            scenario=craft.name,
            controller=name or getattr(controller, "name", type(controller).__name__),
            gains=None if K is None else [float(k) for k in np.ravel(K)],
            t=t, x=X, u=U, gyro_torque=tau, energy=energy, work=work, impulse=impulse,
            disturbance=dist,
            dt=self.dt, duration=float(steps * self.dt), stop_reason=stop, endurance_s=endurance,
            loss_angle_deg=craft.gyro.loss_angle_deg,
            roll_limit_deg=craft.simulation.roll_limit_deg, controller_stats=stats, metrics=metrics,
            diverged_at_s=diverged_at, divergence_hint=hint, elevation=elevation,
            hydrodynamics={} if self.model.hydro is None else self.model.hydro.summary())

    # ------------------------------------------------------------------------------------
    def run_batch(self, K, torque_limit: float, x0s, duration: float | None = None) -> dict:
        """Many runs of the state feedback ``u = sat(-K x)`` from the rows of ``x0s``.

        One mapped CasADi call; returns arrays ``endurance_s`` (NaN where held to the end or
        diverged), ``stop_reason`` (``"diverged"`` as in :meth:`run`), ``diverged_at_s``
        (NaN unless diverged), ``max_abs_roll_deg``, ``max_abs_precession_deg`` (up to the
        stop) and the final states (NaN for a diverged run).
        """
        steps = self._steps(duration)
        x0s = self._full_state(np.atleast_2d(np.asarray(x0s, float)))
        n, nx = x0s.shape
        D = self.disturbance_samples(steps)
        Dflat = D.transpose(2, 0, 1).reshape(-1, steps)
        threads = max(1, min(os.cpu_count() or 1, n // BATCH_CHUNK_MIN))
        m = -(-n // threads)  # runs per thread; the last chunk padded with copies
        padded = np.vstack([x0s, np.repeat(x0s[-1:], threads * m - n, axis=0)])
        batch = feedback_batch_simulator(self.model, self.dt, self.substeps, steps,
                                         threads * m, threads)
        balance = balancing(self.model, tuple(self.p))
        X, B = call(batch, padded.T, Dflat, self.p, self._gains(K), torque_limit or 0.0,
                    balance)

        def by_run(Y, width):
            # rows chunk-major, period-major -> (run, period, width)
            Y = Y.T.reshape(threads, steps, m, width).transpose(0, 2, 1, 3)
            return Y.reshape(threads * m, steps, width)[:n]

        X = np.concatenate([x0s[:, None, :], by_run(X, nx)], axis=1)
        t = self.dt * np.arange(steps + 1)
        theta, rho = X[:, :, 0], X[:, :, 2]
        reason, endurance, k_end = stop_of(t, theta, rho, self.theta_limit, self.rho_limit)
        samples = self._sample_disturbance(D, steps + 1)
        dist = np.tile(samples, (n, 1))
        h = self.dt / self.substeps
        # the divergence check's bound: the batch's at each period's start, then the last
        # samples' (the local-mode screen's own function, the same numbers)
        with np.errstate(all="ignore"):
            last = balanced_bounds(self.model, self.p, X[:, -1, :],
                                   np.repeat(samples[-1:], n, axis=0))
            bounds = np.concatenate([bound_values(by_run(B, 2).reshape(-1, 2)).reshape(n, steps),
                                     last[:, None]], axis=1)
        lam = fastest_local_modes(self.model, self.p, X.reshape(-1, nx), dist,
                                  RK4_STABILITY_LIMIT / h, bounds=bounds.ravel())
        k_div = first_unresolved(lam.reshape(n, steps + 1), h)
        diverged = (k_div >= 0) & (k_div < k_end)
        reason = np.where(diverged, "diverged", reason)
        endurance = np.where(diverged, np.nan, endurance)
        k_end = np.where(diverged, k_div, k_end)
        mask = np.arange(steps + 1)[None, :] <= metrics_end(reason, k_end)[:, None]
        with np.errstate(invalid="ignore"):
            max_roll = np.degrees(np.nanmax(np.where(mask, np.abs(rho), 0.0), axis=1))
            max_prec = np.degrees(np.nanmax(np.where(mask, np.abs(theta), 0.0), axis=1))
        final = np.where(diverged[:, None], np.nan, X[:, -1, :])
        return {"endurance_s": endurance, "stop_reason": reason, "max_abs_roll_deg": max_roll,
                "max_abs_precession_deg": max_prec, "final_state": final,
                "diverged_at_s": np.where(diverged, t[np.maximum(k_div, 0)], np.nan)}


def simulate(craft, controller, duration: float | None = None) -> SimulationResult:
    """One closed-loop run of ``controller`` on ``craft`` (a craft or a scenario)."""
    return Simulator(craft).run(controller, duration)

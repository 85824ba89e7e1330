"""Disturbance observer: the roll moment's steady part and harmonics from the measured states.

Model of the lumped roll moment (wave plus wind, entering the model as ``d = [M, 0]``):

    M(t) = b + sum_i [ c_i cos(Phi_i(t)) + s_i sin(Phi_i(t)) ],   dPhi_i/dt = omega_i

with ``b, c_i, s_i`` random walks (a Kalman filter on a harmonic disturbance model with
known frequencies: Bodson & Douglas 1997, "Adaptive algorithms for the rejection of
sinusoidal disturbances with unknown frequency", Automatica 33(12); the classic
disturbance-observer idea of Ohnishi 1987). The measurement is the one-step prediction
residual of the model's own plant step (:func:`models.integrators.plant_step_function`): with
``x_{k+1}`` measured, ``r = x_{k+1} - F(x_k, u_k, M_hat)`` is ``G dM`` to first order, ``G =
dF/dM``, and the roll-rate row gives the moment error ``r_3 / G_3`` (N m).

With ``estimate_frequency`` the first harmonic's frequency is measured online instead of
being told: the reconstructed moment ``M_hat + r_3 / G_3`` less its steady part ``b`` is a
wave signal whose mean zero up-crossing interval is its mean period (Rice 1944, "Mathematical
analysis of random noise", sec. 3.3; Kedem 1986, "Spectral analysis and discrimination by
zero-crossings", Proc. IEEE 74(11)); crossings are counted with a hysteresis of a fraction of
the estimated amplitude (noise does not add crossings) and timed by linear interpolation, and
``omega = 2 pi (n - 1) / (t_n - t_1)`` over the last ``ZC_WINDOW`` up-crossings. Until three
crossings are seen the observer keeps its first guess. The other harmonics (a periodic
wind's) keep their frequencies.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from gyrostab.models.compile_cache import compiled
from gyrostab.models.dynamics import ND, NP, NX, GyroRollModel
from gyrostab.models.integrators import plant_step_function

#: Default noise levels: moment random walks in N m / sqrt(s), measurement noise in N m.
BIAS_WALK, HARMONIC_WALK, MOMENT_NOISE = 50.0, 150.0, 5.0
#: Up-crossings over which the mean period is measured (about this many wave periods).
ZC_WINDOW = 9
#: Hysteresis of the crossing count: this fraction of the estimated wave amplitude (and at
#: least three times the moment noise, N m) must be passed on both sides between crossings.
ZC_HYSTERESIS = 0.3
#: Initial standard deviation of ``b, c_i, s_i``, N m. Larger than any moment the gimbal can
#: hold (2 H sin(70 deg) / 1 s is about 790 N m), so the first residuals set the estimate
#: instead of a prior of zero: measured on thesis-disturbed-periodic-wave, the estimated
#: NMPC's closed-loop cost over 2-20 s was 0.41 with 300 N m and is 0.35 with 1000 N m
#: (preview: 0.335); 100 N m gave 0.60 (tests/mpc/test_observer.py).
INITIAL_STD = 1000.0
OBSERVER_SUBSTEPS = 2


class DisturbanceObserver:
    """Kalman filter on ``[b, c_1, s_1, ...]``; ``frequencies`` in rad/s, ``rate_noise``
    the measured roll rate's noise std (rad/s)."""

    def __init__(self, model: GyroRollModel, p, dt: float, frequencies=(),
                 estimate_frequency: bool = False, bias_walk: float = BIAS_WALK,
                 harmonic_walk: float = HARMONIC_WALK, moment_noise: float = MOMENT_NOISE,
                 rate_noise: float = 0.0):
        self.p, self.dt = np.asarray(p, float), float(dt)
        self.omega0 = np.asarray([w for w in frequencies if w > 0], float)
        self.nh = self.omega0.size
        self.estimate_frequency = bool(estimate_frequency)
        n = 1 + 2 * self.nh
        q = np.full(n, harmonic_walk ** 2 * dt)
        q[0] = bias_walk ** 2 * dt
        self._Qn, self._Rn = np.diag(q), moment_noise ** 2
        # a measured roll rate with white noise of std rate_noise (rad/s) puts the noise of
        # the difference of two samples, sqrt(2) rate_noise / G_3 (N m), on the moment residual
        self._rate_var = 2.0 * float(rate_noise) ** 2
        ns = 2 * OBSERVER_SUBSTEPS + 1
        step = plant_step_function(model, dt, OBSERVER_SUBSTEPS)
        x = ca.SX.sym("x", NX)
        u = ca.SX.sym("u")
        m = ca.SX.sym("m", ns)
        delta = ca.SX.sym("delta")
        pp = ca.SX.sym("p", NP)
        D = ca.vertcat((m + delta).T, ca.DM.zeros(ND - 1, ns))
        xn = step(x, u, D, pp)[0]
        G = ca.jacobian(xn, delta)
        self._F = compiled(ca.Function("observer_step", [x, u, m, pp],
                                       [ca.substitute(ca.vertcat(xn, G), delta, 0)]))
        self._tau = np.arange(ns) * dt / (ns - 1)
        self.reset()

    # ------------------------------------------------------------------------------------
    def reset(self):
        """Back to the initial estimate: zero disturbance states, initial covariance, nominal
        frequencies (rad/s)."""
        n = 1 + 2 * self.nh
        self.theta = np.zeros(n)
        self.P = np.diag(np.full(n, INITIAL_STD ** 2))
        self.omega = self.omega0.copy()
        self.phase = np.zeros(self.nh)
        self._prev = None
        self._armed = False          # the moment was below -hysteresis since the last crossing
        self._last = None            # (t, moment - b) of the previous sample
        self._crossings: list = []   # times of the last up-crossings, s
        self.updates = 0

    def _moment(self, phase_offsets: np.ndarray) -> np.ndarray:
        """M_hat at phase offsets (nh, n) from the current phases."""
        b, c, s = self.theta[0], self.theta[1::2], self.theta[2::2]
        if self.nh == 0:
            return np.full(phase_offsets.shape[1], b)
        ph = self.phase[:, None] + phase_offsets
        return b + c @ np.cos(ph) + s @ np.sin(ph)

    def predict(self, t: float, times: np.ndarray) -> np.ndarray:
        """Predicted disturbance ``[M, 0]`` (2, n) at ``times`` (s) from the last update at
        ``t``."""
        tau = np.asarray(times, float) - t
        M = self._moment(self.omega[:, None] * tau[None, :])
        return np.vstack([M, np.zeros_like(M)])

    @property
    def steady(self) -> float:
        """The estimated steady roll moment ``b``, N m."""
        return float(self.theta[0])

    @property
    def amplitudes(self) -> np.ndarray:
        """Estimated harmonic amplitudes ``sqrt(c^2 + s^2)``, N m."""
        return np.hypot(self.theta[1::2], self.theta[2::2])

    def update(self, t: float, x, u_prev: float | None):
        """Take the measurement ``x`` at ``t``; ``u_prev`` the torque held since the last one."""
        x = np.asarray(x, float)
        if self._prev is not None and u_prev is not None:
            t_prev, x_prev = self._prev
            m = self._moment(self.omega[:, None] * self._tau[None, :])
            out = np.array(self._F(x_prev, u_prev, m, self.p)).ravel()
            xn, G = out[:NX], out[NX:]
            if abs(G[3]) > 0:
                innov = (x[3] - xn[3]) / G[3]
                mid = self.phase + self.omega * self.dt / 2
                phi = np.concatenate([[1.0], np.column_stack([np.cos(mid), np.sin(mid)]).ravel()])
                P = self.P + self._Qn
                Pphi = P @ phi
                S = phi @ Pphi + self._Rn + self._rate_var / G[3] ** 2
                K = Pphi / S
                measured = float(np.mean(m)) + innov    # the moment over the step, N m
                self.theta = self.theta + K * innov
                self.P = P - np.outer(K, Pphi)
                self.updates += 1
                if self.estimate_frequency and self.nh:
                    self._count_crossing(t, measured - self.theta[0])
            self.phase = self.phase + self.omega * (t - t_prev)
        self._prev = (t, x)

    def _count_crossing(self, t: float, y: float):
        """Zero up-crossings of the wave part ``y`` (N m) of the measured moment, and the
        first harmonic's frequency (rad/s) from their mean interval (module docstring)."""
        h = max(ZC_HYSTERESIS * float(np.max(self.amplitudes)), 3 * math.sqrt(self._Rn))
        if y < -h:
            self._armed = True
        last, self._last = self._last, (t, y)
        if not (self._armed and last is not None and last[1] < 0.0 <= y):
            return
        self._armed = False
        t0, y0 = last
        self._crossings = (self._crossings + [t0 + (t - t0) * (-y0) / (y - y0)])[-ZC_WINDOW:]
        n = len(self._crossings)
        if n >= 3:
            self.omega[0] = 2 * math.pi * (n - 1) / (self._crossings[-1] - self._crossings[0])

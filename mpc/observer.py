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
being told. The reconstructed moment ``M_hat + r_3 / G_3`` less the other harmonics (a periodic
wind's, at the period of the scenario's wind) is differenced sample to sample (which removes
its steady part exactly and keeps a sinusoid's frequency) and band-passed
(:class:`mpc.bandpass.BandPass`, from ``BAND[0]`` to ``BAND[1]`` times the first guess, the
roll natural frequency), so neither the mean nor a slow wind sets the measurement; its
frequency comes from the lagged autocorrelation (:class:`mpc.frequency.LagFrequencyEstimator`:
exact for a regular wave, the mean zero-crossing frequency ``sqrt(m2 / m0)`` of a sea), with a
forgetting time of ``FORGET_S``. The estimate is frozen at the first guess for the first
``SETTLE_S`` and whenever the measurement leaves the band. Only past samples are used.
"""
from __future__ import annotations


import casadi as ca
import numpy as np

from gyrostab.models.compile_cache import compiled
from gyrostab.models.dynamics import ND, NP, NX, GyroRollModel
from gyrostab.models.integrators import plant_step_function
from gyrostab.mpc.bandpass import BandPass
from gyrostab.mpc.frequency import LagFrequencyEstimator
from gyrostab.mpc.qp_build import BufferedCall

#: Default noise levels: moment random walks in N m / sqrt(s), measurement noise in N m.
BIAS_WALK, HARMONIC_WALK, MOMENT_NOISE = 50.0, 150.0, 5.0
#: Pass band of the frequency measurement, multiples of the first guess (rad/s / rad/s).
BAND = (0.5, 3.0)
#: Forgetting time constant of the frequency measurement, s (about two wave periods).
FORGET_S = 3.0
#: Data seen before the measured frequency replaces the first guess, s.
SETTLE_S = 0.5
#: Initial standard deviation of ``c_i, s_i``, N m. Larger than any moment the gimbal can
#: hold (2 H sin(70 deg) / 1 s is about 790 N m), so the first residuals set the estimate
#: instead of a prior of zero: measured on thesis-disturbed-periodic-wave, the estimated
#: NMPC's closed-loop cost over 2-20 s was 0.41 with 300 N m and is 0.35 with 1000 N m
#: (preview: 0.335); 100 N m gave 0.60 (tests/mpc/test_observer.py).
INITIAL_STD = 1000.0
#: Initial standard deviation of the steady moment ``b``, N m: a 15 m/s wind on the thesis's
#: 3.25 m^2 at 0.8 m is 350 N m, the 5 m/s of the presets 40 N m. A wide prior on ``b`` let the
#: first residuals split between ``b`` and a slow harmonic that look alike over a second
#: (b = 180 N m against a true 0 on thesis-disturbed-periodic); measured over 20 s, the
#: estimated NMPC's roll std there was 3.2 deg with 100 N m and 3.0 with 30; with 1000 N m it
#: lost its gyro at 1.7 s, and on design-wave-hold at 0.4 s.
INITIAL_BIAS_STD = 100.0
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
        # evaluated in place (no argument conversion per step): inputs x, u, m, p
        self._Fcall = BufferedCall(self._F)
        self._Fcall.inputs[3][:] = self.p
        self._tau = np.arange(ns) * dt / (ns - 1)
        self._band = None
        if self.estimate_frequency and self.nh:
            self.band = (BAND[0] * self.omega0[0], BAND[1] * self.omega0[0])
            self._band = BandPass(*self.band, dt)
            self._freq = LagFrequencyEstimator(self.omega0[0], dt, self.band, FORGET_S,
                                               SETTLE_S)
        self.reset()

    # ------------------------------------------------------------------------------------
    def reset(self):
        """Back to the initial estimate: zero disturbance states, initial covariance, nominal
        frequencies (rad/s)."""
        n = 1 + 2 * self.nh
        self.theta = np.zeros(n)
        self.P = np.diag(np.full(n, INITIAL_STD ** 2))
        self.P[0, 0] = INITIAL_BIAS_STD ** 2
        self.omega = self.omega0.copy()
        self.phase = np.zeros(self.nh)
        self._prev = None
        self._last = None            # (moment N m, phases rad) of the previous step
        if self._band is not None:
            self._band.reset()
            self._freq.reset()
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
            fc = self._Fcall
            fc.inputs[0][:] = x_prev
            fc.inputs[1][0] = u_prev
            fc.inputs[2][:] = m
            out = fc()[0]
            xn, G = out[:NX], out[NX:].copy()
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
                if self._band is not None:
                    self._measure_frequency(measured, mid)
            self.phase = self.phase + self.omega * (t - t_prev)
        self._prev = (t, x)

    def _measure_frequency(self, measured: float, mid: np.ndarray) -> None:
        """The first harmonic's frequency (rad/s) from the step's measured moment (N m) at the
        phases ``mid`` (rad): its change since the last step less that of the other
        harmonics, both with the current estimate (its own updates are no signal), band-passed
        and measured (module docstring)."""
        if self._last is not None:
            m0, mid0 = self._last
            c, s = self.theta[3::2], self.theta[4::2]
            others = float(c @ (np.cos(mid[1:]) - np.cos(mid0[1:]))
                           + s @ (np.sin(mid[1:]) - np.sin(mid0[1:])))
            self.omega[0] = self._freq(self._band(measured - m0 - others))
        self._last = (measured, mid.copy())

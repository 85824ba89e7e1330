"""Linear state feedback ``u = sat(-K x)``: explicit gains, pole placement, LQR, none.

Gains are designed on the model's own linearisation at upright (CasADi Jacobians,
:meth:`models.dynamics.GyroRollModel.linearise`), never on a hand-written A and B.
"""
from __future__ import annotations

import numpy as np
import control

from gyrostab.models.errors import ParameterError
from gyrostab.models.controller import Controller, saturate


class StateFeedback(Controller):
    """``u = sat(-K x)`` with ``K`` (4,) in N m per rad and per rad/s."""

    def __init__(self, gains, torque_limit: float = 0.0, name: str = "state-feedback"):
        K = np.asarray(gains, float).ravel()
        if K.shape != (4,) or not np.isfinite(K).all():
            raise ParameterError("controller.gains", list(np.ravel(gains)),
                                 "4 finite numbers [k_theta, k_theta_dot, k_rho, k_rho_dot]")
        if torque_limit < 0:
            raise ParameterError("controller.torque_limit", torque_limit, "a number >= 0")
        self.gains, self.torque_limit, self.name = K, float(torque_limit), name
        self.state_feedback = (K, self.torque_limit)

    def __call__(self, t, x):
        # The gains act on [theta, theta_dot, rho, rho_dot]; hydrodynamic states get none.
        return saturate(-float(self.gains @ np.asarray(x, float)[:4]), self.torque_limit)


def place_gains(A, B, poles) -> np.ndarray:
    """K placing the eigenvalues of ``A - B K`` at ``poles``.

    Ackermann's formula (python-control ``acker``, as the thesis's ``acker``) where poles
    repeat (``place`` cannot place a pole more than rank(B) times); ``place`` otherwise.
    """
    poles = np.asarray(poles, complex if np.iscomplexobj(poles) else float)
    ctrb_rank = np.linalg.matrix_rank(control.ctrb(A, B))
    if ctrb_rank < A.shape[0]:
        # The torque reaches the roll only through the gyro's coupling H: rank < 4 means
        # H = 0 (no spin, or no flywheel).
        raise ParameterError("gyro.spin", 0.0,
                             "> 0 rad/s: the motor torque reaches the roll only through the "
                             "gyro's momentum H = IG33 Omega",
                             reason=f"poles {[float(v) for v in np.real(poles)]} cannot be "
                                    f"placed: the linearisation has controllability rank "
                                    f"{ctrb_rank} < 4")
    if len(set(np.round(poles, 9))) < len(poles):
        K = control.acker(A, B, poles)
    else:
        K = control.place(A, B, poles)
    return np.asarray(K, float).ravel()


def lqr_gains(A, B, Q, R) -> np.ndarray:
    """The continuous-time LQR gain of ``(A, B)`` with weights ``Q`` (4x4) and ``R`` (1x1)."""
    try:
        K, _, _ = control.lqr(A, B, np.atleast_2d(Q), np.atleast_2d(R))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ParameterError("controller.lqr_weights", np.diag(np.atleast_2d(Q)).tolist(),
                             "weights whose Riccati equation has a finite solution",
                             reason=f"the LQR design failed: {exc}") from None
    return np.asarray(K, float).ravel()


def pole_placement(model, p, poles, torque_limit: float = 0.0) -> StateFeedback:
    """Pole placement on the model's linearisation at upright."""
    A, B = model.linearise(p)
    return StateFeedback(place_gains(A, B, poles), torque_limit, name="pole")


def lqr(model, p, state_weights, input_weight, torque_limit: float = 0.0,
        name: str = "lqr") -> StateFeedback:
    """LQR on the model's linearisation at upright, ``Q = diag(state_weights)``."""
    A, B = model.linearise(p)
    return StateFeedback(lqr_gains(A, B, np.diag(state_weights), input_weight), torque_limit,
                         name=name)


class NoControl(StateFeedback):
    """No motor torque: the gimbal is free (u = 0)."""

    def __init__(self):
        super().__init__(np.zeros(4), 0.0, name="none")

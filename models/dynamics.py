"""The coupled roll and precession equations of motion, written once in CasADi symbols.

Source: thesis Appendix D (``imp3_func.m``), eq. 5.1-5.2 (land) and 5.12-5.15 (water), as
restated in physics.md section 2. State ``x = [theta, theta_dot, rho, rho_dot]`` (rad, rad/s):
precession angle, its rate, roll angle, its rate. Input ``u``: gimbal motor torque, N m.
Disturbance ``d = [M_wave, F_w dW]``: the wave roll moment (N m) and the wind force times its
arm (N m), the wind moment being ``F_w dW cos(rho)`` (thesis eq. 5.14).

Everything else (the linearisation, the energy and power, the gyro's counter torque, the
plant and closed-loop integrators of the simulator in :mod:`models.integrators`, the NMPC's
prediction model, the sizing constraints) is derived from the expressions built here; nothing
outside this module writes the dynamics.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from gyrostab.models.constants import GRAVITY_M_S2
from gyrostab.models.hydrostatics import gz_key, vessel_gz_restoring
from gyrostab.models.params import Scenario

G = GRAVITY_M_S2  # m/s^2 (models.constants)

#: Physical parameters, symbolic in the model (so sizing can differentiate), in this order.
PARAM_NAMES = (
    "body_mass",            # mB, kg
    "point_mass",           # mP, kg
    "point_mass_counted",   # 1.0 if mP counts in the roll inertia (and land gravity), else 0.0
    "point_mass_height",    # dP, m
    "width",                # wB, m
    "height",               # hB, m
    "body_cg_height",       # dB, m
    "gm0",                  # GM0, m
    "gyro_mass",            # mG, kg
    "gyro_radius",          # rG, m
    "gyro_thickness",       # tG, m
    "spin",                 # Omega, rad/s
    "gyro_cg_height",       # dG, m
    "g",                    # gravity, m/s^2
    "gyro_shape_factor",    # k of IG33 = k mG rG^2: 0.5 solid disk (thesis), -> 1 thin rim
)
STATE_NAMES = ("theta", "theta_dot", "rho", "rho_dot")
NX, NU, ND, NP = 4, 1, 2, len(PARAM_NAMES)


def parameter_vector(scenario: Scenario) -> np.ndarray:
    """The numeric parameter vector ``p`` (order :data:`PARAM_NAMES`) of a scenario."""
    v, gy = scenario.vessel, scenario.gyro
    return np.array([
        v.body_mass, v.point_mass, 1.0 if v.point_mass_in_inertia else 0.0,
        v.point_mass_height, v.width, v.height, v.body_cg_height, v.gm0,
        gy.mass, gy.radius, gy.thickness, gy.spin, gy.cg_height, G, gy.shape_factor,
    ], dtype=float)


@dataclass(frozen=True)
class Inertias:
    """Symbolic inertias (physics.md section 1): flywheel as an axisymmetric wheel (a solid
    cylinder by default, the thesis's), hull as a box."""

    IG11: ca.SX   # transverse flywheel inertia, kg m^2: IG33 / 2 + mG tG^2 / 12
    IG22: ca.SX   # = IG11 (axisymmetric wheel), the gimbal axis
    IG33: ca.SX   # spin-axis inertia, kg m^2: k mG rG^2 (k = 1/2: solid disk)
    IB11: ca.SX   # hull box roll inertia about its CG, kg m^2: mB (hB^2 + wB^2) / 12
    H: ca.SX      # angular momentum IG33 Omega, N m s


def inertias(p: ca.SX) -> Inertias:
    """Flywheel and hull inertias from the parameter vector (thesis ``imp3.m``).

    ``IG33 = k mG rG^2`` with the shape factor ``k`` (1/2 for the thesis's solid cylinder,
    towards 1 for a rim-weighted wheel); ``IG11 = IG33 / 2 + mG tG^2 / 12`` (perpendicular-
    axis theorem for the wheel's plane plus its axial extent), which for ``k = 1/2`` is the
    thesis's ``mG (3 rG^2 + tG^2) / 12`` exactly.
    """
    P = dict(zip(PARAM_NAMES, ca.vertsplit(p), strict=True))
    mG, rG, tG = P["gyro_mass"], P["gyro_radius"], P["gyro_thickness"]
    IG33 = P["gyro_shape_factor"] * mG * rG ** 2
    IG11 = IG33 / 2 + mG * tG ** 2 / 12
    IB11 = P["body_mass"] * (P["height"] ** 2 + P["width"] ** 2) / 12
    return Inertias(IG11, IG11, IG33, IB11, IG33 * P["spin"])


class GyroRollModel:
    """One symbolic model of roll and precession for one mode and restoring law.

    Parameters
    ----------
    mode : ``"water"`` or ``"land"``.
    restoring : ``"gm0"`` (thesis: ``-m_all g GM0 sin(rho)``) or ``"gz"`` (``-m_all g GZ(rho)``
        with the hull's large-angle curve; needs ``gz``).
    gz : an object with ``gz(rho)`` and ``potential(rho)`` giving CasADi expressions with
        ``d potential / d rho == gz`` (see :mod:`models.gz_restoring`), for ``restoring="gz"``.
    """

    def __init__(self, mode: str = "water", restoring: str = "gm0", gz=None):
        if mode not in ("water", "land"):
            raise ValueError(f"mode must be 'water' or 'land', not {mode!r}")
        if restoring == "gz" and gz is None:
            raise ValueError("restoring='gz' needs a GZ restoring object")
        self.mode, self.restoring = mode, restoring
        x = ca.SX.sym("x", NX)
        u = ca.SX.sym("u")
        d = ca.SX.sym("d", ND)
        p = ca.SX.sym("p", NP)
        P = dict(zip(PARAM_NAMES, ca.vertsplit(p), strict=True))
        theta, theta_dot, rho, rho_dot = ca.vertsplit(x)
        c, s = ca.cos(theta), ca.sin(theta)
        J = inertias(p)
        g = P["g"]
        counted = P["point_mass_counted"]
        m_all = P["body_mass"] + P["gyro_mass"] + P["point_mass"]

        # Roll inertia about the pivot, physics.md section 1 (thesis imp3_func.m denominator);
        # the point load enters only when counted (the thesis code leaves it out).
        I_rho = (J.IB11 + P["body_mass"] * P["body_cg_height"] ** 2
                 + P["gyro_mass"] * P["gyro_cg_height"] ** 2
                 + counted * P["point_mass"] * P["point_mass_height"] ** 2
                 + J.IG11 * c ** 2 + J.IG33 * s ** 2)

        # Restoring moment M_restore(rho) and its potential V, dV/drho = -M_restore.
        if mode == "land":
            # Inverted pendulum on the wheels (thesis eq. 5.1): +(mB dB + mG dG) g sin(rho).
            mgd = (P["body_mass"] * P["body_cg_height"] + P["gyro_mass"] * P["gyro_cg_height"]
                   + counted * P["point_mass"] * P["point_mass_height"]) * g
            M_restore = mgd * ca.sin(rho)
            V = mgd * (ca.cos(rho) - 1)
        elif restoring == "gm0":
            # Thesis eq. 5.12: -m_all g GM0 sin(rho).
            M_restore = -m_all * g * P["gm0"] * ca.sin(rho)
            V = m_all * g * P["gm0"] * (1 - ca.cos(rho))
        elif restoring == "gz":
            # physics.md section 2, general form: -m_all g GZ(rho), large-angle GZ curve.
            M_restore = -m_all * g * gz.gz(rho)
            V = m_all * g * gz.potential(rho)
        else:
            raise ValueError(f"restoring must be 'gm0' or 'gz', not {restoring!r}")

        M_wave, wind_moment_arm = d[0], d[1]
        M_wind = wind_moment_arm * ca.cos(rho)             # thesis eq. 5.14
        dI = J.IG33 - J.IG11
        counter = -J.H * c * theta_dot                      # gyro counter torque on the hull
        # Equations of motion, thesis imp3_func.m (physics.md section 2).
        theta_ddot = (u + J.H * c * rho_dot + rho_dot ** 2 * c * s * dI) / J.IG22
        rho_ddot = (M_restore + M_wind + M_wave - 2 * c * s * dI * theta_dot * rho_dot
                    + counter) / I_rho
        xdot = ca.vertcat(theta_dot, theta_ddot, rho_dot, rho_ddot)

        # Energy and supplied power, physics.md section 2 / thesis section 5.4:
        # E = 1/2 IG22 theta_dot^2 + 1/2 I_rho rho_dot^2 + V,  dE/dt = u theta_dot + M_d rho_dot.
        energy = 0.5 * J.IG22 * theta_dot ** 2 + 0.5 * I_rho * rho_dot ** 2 + V
        power = u * theta_dot + (M_wind + M_wave) * rho_dot

        self.x, self.u, self.d, self.p = x, u, d, p
        self.xdot, self.energy_expr, self.power_expr = xdot, energy, power
        self.counter_torque_expr, self.roll_inertia_expr = counter, I_rho
        self.restoring_moment_expr = M_restore
        self.angular_momentum_expr = J.H
        self.f = ca.Function("f", [x, u, d, p], [xdot], ["x", "u", "d", "p"], ["xdot"])
        self.energy = ca.Function("energy", [x, p], [energy], ["x", "p"], ["E"])
        self.power = ca.Function("power", [x, u, d, p], [power], ["x", "u", "d", "p"], ["P"])
        self.counter_torque = ca.Function("counter_torque", [x, p], [counter], ["x", "p"], ["tau"])
        self.roll_inertia = ca.Function("roll_inertia", [x, p], [I_rho], ["x", "p"], ["I_rho"])
        self.restoring_moment = ca.Function("restoring_moment", [x, p], [M_restore])
        self.angular_momentum = ca.Function("angular_momentum", [p], [J.H])
        # Linearisation by CasADi Jacobians (thesis eq. 5.3-5.10 and Appendix B are the check).
        self.jacobians = ca.Function(
            "jacobians", [x, u, d, p],
            [ca.jacobian(xdot, x), ca.jacobian(xdot, u), ca.jacobian(xdot, d)],
            ["x", "u", "d", "p"], ["A", "B", "E"])

    # -- linearisation -------------------------------------------------------------------
    def linearise(self, p, x=None, u: float = 0.0, d=None) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of ``xdot = A dx + B du`` at ``(x, u, d)``, upright and calm by default."""
        x = np.zeros(NX) if x is None else np.asarray(x, float)
        d = np.zeros(ND) if d is None else np.asarray(d, float)
        A, B, _ = self.jacobians(x, u, d, np.asarray(p, float))
        return np.array(A), np.array(B)


@functools.lru_cache(maxsize=32)
def _cached_model(mode: str, restoring: str, key) -> GyroRollModel:
    gz = None
    if restoring == "gz" and mode == "water":
        gz = vessel_gz_restoring(*key)
    return GyroRollModel(mode, restoring if mode == "water" else "gm0", gz)


def model_for(scenario: Scenario) -> GyroRollModel:
    """The (cached) model of a scenario's mode and restoring law."""
    restoring = scenario.vessel.restoring if scenario.mode == "water" else "gm0"
    return _cached_model(scenario.mode, restoring, gz_key(scenario))

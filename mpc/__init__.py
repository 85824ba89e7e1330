"""The controllers: pole placement and LQR state feedback (continuous or sampled-data), the
locked gyro, the adaptive precession brake, the NMPC (RTI with OSQP) and the disturbance
observer. Names are imported on first use.
"""
from __future__ import annotations

from gyrostab._lazy import lazy_exports as _lazy_exports

_EXPORTS = {
    "make_controller": "gyrostab.mpc.factory",
    "Controller": "gyrostab.mpc.base",
    "StateFeedback": "gyrostab.mpc.linear",
    "NoControl": "gyrostab.mpc.linear",
    "pole_placement": "gyrostab.mpc.linear",
    "lqr": "gyrostab.mpc.linear",
    "place_gains": "gyrostab.mpc.linear",
    "lqr_gains": "gyrostab.mpc.linear",
    "sampled_place_gains": "gyrostab.mpc.linear",
    "sampled_lqr_gains": "gyrostab.mpc.linear",
    "SampledLoop": "gyrostab.mpc.sampled",
    "LockedGyro": "gyrostab.mpc.baselines",
    "saturated_lqr": "gyrostab.mpc.baselines",
    "PrecessionBrake": "gyrostab.mpc.brake",
    "NMPC": "gyrostab.mpc.nmpc",
    "DisturbanceObserver": "gyrostab.mpc.observer",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

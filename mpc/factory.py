"""Build the controller a scenario (or the command line) names, through the one interface."""
from __future__ import annotations

import numpy as np

from gyrostab.models.dynamics import model_for, parameter_vector
from gyrostab.models.errors import ParameterError
from gyrostab.models.params import CONTROLLER_KINDS, Scenario
from gyrostab.mpc.linear import NoControl, StateFeedback, lqr, pole_placement

#: The thesis's design: all four closed-loop poles at -20 1/s (imp3.m, P = [-20 -20 -20 -20]).
THESIS_POLES = (-20.0, -20.0, -20.0, -20.0)


def make_controller(scenario: Scenario, kind: str | None = None):
    """The controller of ``kind`` (default ``scenario.controller.kind``) for ``scenario``.

    ``pole``: the scenario's explicit ``controller.gains`` if given, else pole placement at
    ``controller.poles`` (default the thesis's four poles at -20) on the model's linearisation.
    ``lqr``: LQR with ``controller.lqr_weights`` / ``lqr_input_weight`` (gains given
    explicitly are ignored). ``none``: no motor torque. ``lqr-sat``, ``locked`` and ``nmpc``
    are built in :mod:`mpc.baselines` and :mod:`mpc.nmpc`.
    """
    spec = scenario.controller
    kind = kind or spec.kind
    if kind not in CONTROLLER_KINDS:
        raise ParameterError("controller.kind", kind, "one of " + ", ".join(CONTROLLER_KINDS))
    model = model_for(scenario)
    p = parameter_vector(scenario)
    if kind == "pole":
        if spec.gains is not None and spec.poles is None:
            return StateFeedback(np.array(spec.gains), spec.torque_limit, name="pole")
        return pole_placement(model, p, spec.poles or THESIS_POLES, spec.torque_limit)
    if kind == "lqr":
        return lqr(model, p, spec.lqr_weights, spec.lqr_input_weight, spec.torque_limit)
    if kind == "none":
        return NoControl()
    if kind in ("lqr-sat", "locked"):
        from gyrostab.mpc import baselines

        return baselines.make(kind, scenario)
    from gyrostab.mpc.nmpc import NMPC

    return NMPC.from_scenario(scenario)

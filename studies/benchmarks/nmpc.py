"""NMPC benchmark: the RTI step time (OSQP) against the converged IPOPT NMPC, and their
closed-loop costs, on the thesis's periodic wave with constant wind.

One closed-loop run per solver (the solver built once, before the timed run); the step time
is the controller's whole ``__call__`` (the observer's update, the shift, the QP build in one
in-place CasADi call, OSQP update and solve, the Python around them), taken from the
controller's own log. The NMPC runs as configured by default: estimated disturbance, the
precession bounds also on the first stage's inner control periods. Besides the default 20
stages over 1 s, the same 1 s horizon on 50 stages of 0.02 s (the size of issue 13's acados
comparison).
"""
from __future__ import annotations

import statistics

from gyrostab.models.scenario import load_scenario
from gyrostab.models.simulator import Simulator
from gyrostab.mpc.nmpc import NMPC, closed_loop_cost

CASE = "thesis-disturbed-periodic-wave"
HORIZON_S = 1.0          # 20 stages of 0.05 s
N50_STEP_S = 0.02        # 50 stages over the same horizon
RTI_DURATION_S = 20.0
IPOPT_DURATION_S = 10.0  # the cost ratio compares the first 10 s of both runs


def _run(scenario, solver: str, duration: float, **options):
    controller = NMPC.from_scenario(scenario, solver=solver, horizon=HORIZON_S, **options)
    sim = Simulator(scenario)
    controller.setup(sim.plant)        # build (and compile) outside the timed run
    result = sim.run(controller, duration)
    return controller, result


def run(repeat: int = 3) -> dict:
    """Keys: ``nmpc_rti_step_ms_median``, ``nmpc_rti_step_ms_p99``, ``nmpc_rti_solve_ms_median``,
    ``nmpc_rti_step_ms_median_n50`` (50 stages), ``nmpc_ipopt_step_ms_median``,
    ``nmpc_speedup_vs_ipopt``, ``nmpc_rti_cost_ratio``, ``nmpc_rti_qrqp_step_ms_median``,
    ``nmpc_rti_failures``, ``nmpc_build_s``."""
    scenario = load_scenario(CASE)
    medians, p99s, solves = [], [], []
    rti_result = None
    for _ in range(max(1, repeat)):
        ctrl, rti_result = _run(scenario, "osqp-rti", RTI_DURATION_S)
        st = ctrl.stats()
        medians.append(st["step_ms_median"])
        p99s.append(st["step_ms_p99"])
        solves.append(st["solve_ms_median"])
        build = st["build_time_s"]
        failures = st["solver_failures"]
    n50 = []
    for _ in range(max(1, repeat)):
        c50, _ = _run(scenario, "osqp-rti", RTI_DURATION_S, prediction_step=N50_STEP_S)
        n50.append(c50.stats()["step_ms_median"])
    qctrl, _ = _run(scenario, "qrqp-rti", 5.0)
    ictrl, ipopt_result = _run(scenario, "ipopt", IPOPT_DURATION_S)
    n = int(round(IPOPT_DURATION_S / scenario.simulation.dt))
    r = rti_result
    cost_rti = closed_loop_cost(scenario, r.t[:n + 1], r.x[:n + 1], r.u[:n])
    ri = ipopt_result
    cost_ipopt = closed_loop_cost(scenario, ri.t, ri.x, ri.u)
    rti_median = statistics.median(medians)
    ipopt_median = ictrl.stats()["step_ms_median"]
    return {
        "nmpc_rti_step_ms_median": rti_median,
        "nmpc_rti_step_ms_p99": statistics.median(p99s),
        "nmpc_rti_solve_ms_median": statistics.median(solves),
        "nmpc_rti_step_ms_median_n50": statistics.median(n50),
        "nmpc_rti_qrqp_step_ms_median": qctrl.stats()["step_ms_median"],
        "nmpc_ipopt_step_ms_median": ipopt_median,
        "nmpc_speedup_vs_ipopt": ipopt_median / rti_median,
        "nmpc_rti_cost_ratio": cost_rti / cost_ipopt,
        "nmpc_rti_failures": failures,
        "nmpc_build_s": build,
    }

"""`gyrostab bench`: speed of the hot paths, as medians over repeated runs in one process."""
from __future__ import annotations

import argparse
import importlib
import sys

from gyrostab.studies.common import print_json, print_table

#: Targets on the 2-core reference machine (issues 2-6): key -> (bound, "max" or "min").
TARGETS = {
    "simulate_20s_ms": (20.0, "max"), "simulate_batch_1000_s": (5.0, "max"),
    "speedup_vs_solve_ivp": (50.0, "min"), "gz_curve_ms": (500.0, "max"),
    "nmpc_rti_step_ms_median": (1.0, "max"), "nmpc_rti_step_ms_p99": (3.0, "max"),
    "nmpc_speedup_vs_ipopt": (10.0, "min"), "nmpc_rti_cost_ratio": (1.05, "max"),
    "sizing_static_s": (1.0, "max"), "sizing_dynamic_s": (30.0, "max"),
    "sizing_pareto_20_s": (15.0, "max"), "sweep_pole_points_per_s": (100.0, "min"),
    "study_s": (180.0, "max"),
    "bem_hydro_s": (60.0, "max"), "bem_cached_ms": (200.0, "max"),
}


def register(sub) -> None:
    from gyrostab.studies.benchmarks import BENCH_MODULES

    p = sub.add_parser("bench", help="time the hot paths (medians in one process)",
                       description="Benchmark simulation, hydrostatics, NMPC, sizing and "
                                   "sweeps; report medians and the targets.")
    p.add_argument("--only", action="append", choices=BENCH_MODULES,
                   help="run only this group; may be repeated")
    p.add_argument("--repeat", type=int, default=5, help="repetitions per timing (default 5)")
    p.add_argument("--json", action="store_true", help="print the timings as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gyrostab.models.errors import ParameterError
    from gyrostab.studies.benchmarks import BENCH_MODULES

    if args.repeat < 1:
        raise ParameterError("--repeat", args.repeat, "an integer >= 1")
    groups = args.only or [m for m in BENCH_MODULES]
    results: dict = {}
    for name in groups:
        module = importlib.import_module(f"gyrostab.studies.benchmarks.{name}")
        print(f"bench: {name} ...", file=sys.stderr)
        results.update(module.run(args.repeat))
    checks = {}
    for key, (bound, kind) in TARGETS.items():
        if key in results and results[key] is not None:
            value = results[key]
            checks[key] = value <= bound if kind == "max" else value >= bound
    if args.json:
        print_json({**results, "targets": {k: {"bound": b, "kind": kd}
                                           for k, (b, kd) in TARGETS.items() if k in results},
                    "meets_target": checks})
        return 0
    rows = [{"key": k, "value": v, "target": (f"<= {TARGETS[k][0]:g}" if TARGETS[k][1] == "max"
                                             else f">= {TARGETS[k][0]:g}") if k in TARGETS else "",
             "meets": checks.get(k)} for k, v in results.items()]
    print_table(rows, ["key", "value", "target", "meets"])
    return 0

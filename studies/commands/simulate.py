"""`gyrostab simulate`: one closed-loop run of a scenario, as a table, JSON, CSV or plot."""
from __future__ import annotations

import argparse
import csv
import os
import sys

import numpy as np

from gyrostab.models.errors import ParameterError
from gyrostab.models.params import CONTROLLER_KINDS
from gyrostab.studies.common import add_scenario_args, print_json, print_table, scenario_from_args

METRIC_UNITS = {
    "endurance_s": "s", "stop_reason": "", "max_abs_precession_deg": "deg",
    "max_abs_roll_deg": "deg", "rms_roll_deg": "deg", "max_abs_gyro_torque_Nm": "N m",
    "max_abs_motor_torque_Nm": "N m", "recovery_time_s": "s", "motor_energy_J": "J",
    "energy_balance_rel_error": "-", "diverged_at_s": "s",
}


def _floats(text: str, name: str, n: int = 4) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != n:
        raise ParameterError(name, text, f"{n} comma-separated numbers")
    return values


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate one scenario in closed loop",
                       description="Simulate one scenario in closed loop and report the "
                                   "metrics (endurance, roll, torques, energy balance).")
    add_scenario_args(p, default="thesis-water-a")
    p.add_argument("--controller", choices=CONTROLLER_KINDS, help="controller kind "
                   "(default: the scenario's controller.kind)")
    p.add_argument("--gains", metavar="K1,K2,K3,K4", help="explicit gains of u = -K x")
    p.add_argument("--poles", metavar="P1,P2,P3,P4",
                   help="poles to place (1/s); write --poles=-20,-20,-20,-20 (with =)")
    p.add_argument("--duration", type=float, metavar="S", help="simulated time, s")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--series", action="store_true", help="with --json: include the time series")
    p.add_argument("--csv", metavar="FILE", help="write the time series as CSV")
    p.add_argument("--plot", metavar="FILE", help="write a PNG plot (thesis Figures 5.1.2-5.3.4)")
    p.set_defaults(func=run)


def scenario_for(args: argparse.Namespace):
    """The scenario with the command-line controller options folded in as overrides."""
    extra = []
    if args.controller:
        extra.append(f'controller.kind="{args.controller}"')
    if args.gains:
        extra.append(f"controller.gains={_floats(args.gains, '--gains')}")
        extra.append("controller.poles=none")
    if args.poles:
        extra.append(f"controller.poles={_floats(args.poles, '--poles')}")
        extra.append("controller.gains=none")
    if args.duration is not None:
        extra.append(f"simulation.duration={args.duration!r}")
    args.overrides = list(args.overrides) + extra
    return scenario_from_args(args)


def check_writable(flag: str, path: str | None) -> None:
    """A file can be written at ``path``: its folder exists and is writable (nothing is
    created); raises a ParameterError naming the option otherwise."""
    if not path:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path) or not os.path.isdir(folder) or not os.access(folder, os.W_OK):
        raise ParameterError(flag, path, "a file path in an existing, writable folder")


def write_csv(result, path: str) -> None:
    """Write the time series of a run to ``path`` (one row per control instant), through a
    temporary file so that no half-written file is left behind."""
    series = result.series()
    keys = list(series)
    tmp = f"{path}.part"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        for row in zip(*(np.asarray(series[k]) for k in keys)):
            w.writerow([f"{v:.9g}" for v in row])
    os.replace(tmp, path)


def run(args: argparse.Namespace) -> int:
    from gyrostab.models.simulator import Simulator
    from gyrostab.mpc.factory import make_controller

    scenario = scenario_for(args)
    for flag, path in (("--plot", args.plot), ("--csv", args.csv)):
        check_writable(flag, path)  # before the run, and without creating the file
    controller = make_controller(scenario)
    result = Simulator(scenario).run(controller, name=scenario.controller.kind)
    if args.csv:
        write_csv(result, args.csv)
    if args.plot:
        from gyrostab.studies.plots import plot_run

        plot_run([result], args.plot, precession_limit_deg=scenario.gyro.precession_limit_deg)
    if args.json:
        print_json(result.to_dict(series=args.series))
        return 0
    d = result.to_dict()
    print(f"scenario {d['scenario']}  controller {d['controller']}  gains "
          f"{np.round(d['gains'], 4).tolist() if d['gains'] else '-'}  "
          f"duration {d['duration_s']:g} s  dt {d['dt_s']:g} s")
    rows = [{"metric": k, "value": d.get(k), "unit": u} for k, u in METRIC_UNITS.items()]
    print_table(rows, ["metric", "value", "unit"])
    if d.get("divergence_hint"):  # the numbers broke: say why, beside the table
        print(f"diverged: {d['divergence_hint']}")
    for path in filter(None, (args.csv, args.plot)):
        print(f"wrote {path}", file=sys.stderr)
    return 0

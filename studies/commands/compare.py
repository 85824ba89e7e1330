"""`gyrostab compare`: run several controllers on one scenario and tabulate their metrics."""
from __future__ import annotations

import argparse

from gyrostab.studies.common import add_scenario_args, print_json, print_table, scenario_from_args

DEFAULT_SCENARIO = "thesis-disturbed-periodic-wave"


def register(subparsers) -> argparse.ArgumentParser:
    from gyrostab.mpc.factory import controllers_help
    from gyrostab.studies.compare import DEFAULT_CONTROLLERS

    parser = subparsers.add_parser(
        "compare", help="compare controllers (pole, LQR, NMPC, locked gyro) on one scenario",
        description="Run each controller on the same scenario and print a table of metrics "
                    "(roll RMS and its reduction against the locked gyro, precession and "
                    "the time over its limit, motor energy, solver times and failures).")
    add_scenario_args(parser, default=DEFAULT_SCENARIO)
    parser.add_argument("--controllers", default=None, metavar="A,B,...",
                        help="comma-separated names (default " + ",".join(DEFAULT_CONTROLLERS)
                             + "): " + controllers_help())
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="simulated time, s (default the scenario's)")
    parser.add_argument("--json", action="store_true",
                        help='print {"scenario": ..., "controllers": {NAME: metrics}}')
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="write a PNG overlaying roll, precession, torque, gyro torque")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    from gyrostab.studies.compare import TABLE_COLUMNS, compare, parse_controllers

    scenario = scenario_from_args(args)
    names = parse_controllers(args.controllers, scenario)
    result = compare(scenario, names, args.duration)
    if args.plot:
        from gyrostab.studies.plots_compare import plot_comparison

        plot_comparison(result, args.plot)
    if args.json:
        print_json(result.to_dict())
    else:
        print(f"scenario {result.scenario}, {result.duration_s:g} s, precession bound "
              f"{result.precession_bound_deg:g} deg")
        print_table(result.rows(), TABLE_COLUMNS)
        if args.plot:
            print(f"plot written to {args.plot}")
    return 0

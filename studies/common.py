"""Shared pieces of the command line: scenario arguments, JSON and table output."""
from __future__ import annotations

import argparse
import math
import sys
from typing import Any, Iterable, Sequence

import numpy as np

from gyrostab.models.jsonout import _clean, to_json  # noqa: F401  (re-exported for the commands)


def add_scenario_args(parser: argparse.ArgumentParser, default: str | None = None) -> None:
    """Add ``--scenario NAME|FILE`` and repeated ``--set section.key=value``."""
    parser.add_argument("--scenario", default=default, metavar="NAME|FILE",
                        help="built-in preset name or path to a scenario TOML file"
                             + (f" (default {default})" if default else ""))
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="SECTION.KEY=VALUE",
                        help="override one scenario key; may be repeated")


def scenario_from_args(args: argparse.Namespace):
    """The validated scenario named by ``--scenario`` with the ``--set`` overrides applied."""
    from gyrostab.models.scenario import load_scenario

    return load_scenario(args.scenario, args.overrides)


def print_json(obj: Any) -> None:
    """Print ``obj`` as JSON on standard output."""
    sys.stdout.write(to_json(obj) + "\n")


def format_value(value: Any, digits: int = 4) -> str:
    """A number or string as people read it in a table."""
    if value is None:
        return "-"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            return "-"
        if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
            return f"{v:.{digits - 1}e}"
        return f"{v:.{digits}g}"
    return str(value)


def format_table(rows: Iterable[dict], columns: Sequence[str],
                 headers: Sequence[str] | None = None) -> str:
    """A plain-text table of ``rows`` (dicts) with the given columns, aligned."""
    headers = list(headers or columns)
    cells = [[format_value(row.get(c)) for c in columns] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]
    line = "  ".join(h.ljust(w) for h, w in zip(headers, widths))
    out = [line.rstrip(), "  ".join("-" * w for w in widths)]
    out += ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in cells]
    return "\n".join(out)


def print_table(rows: Iterable[dict], columns: Sequence[str],
                headers: Sequence[str] | None = None) -> None:
    """Print :func:`format_table` on standard output."""
    sys.stdout.write(format_table(list(rows), columns, headers) + "\n")


def write_text_atomic(path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder, so a reader
    (or an interrupted run) never sees a half-written file."""
    import os

    tmp = f"{path}.part"
    with open(tmp, "w", newline="") as fh:
        fh.write(text)
    os.replace(tmp, path)

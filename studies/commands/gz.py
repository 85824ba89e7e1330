"""`gyrostab gz`: GZ curve, upright hydrostatics and stability criteria of a hull (thesis chapter 4).

Single curve: ``gyrostab gz --hull box --mass 450 --kg 0.4 [--gz-added 0.1374] [--json] [--plot F]``.
Families (thesis Figures 4.2.2-4.2.4): ``--family mass=350,400,450 --family kg=0.3,0.4,0.5,0.6
--family beam=0.8,1.0,1.2,1.4``; every combination is computed and its criteria tabulated.
"""
from __future__ import annotations

import argparse
import itertools

import numpy as np

from gyrostab.models.criteria import (CRITERIA_SETS, binding_criterion, criterion_values, evaluate_criteria,
                             lever_infeasibility_reason, required_lever_from_values)
from gyrostab.models.errors import ParameterError
from gyrostab.models.hull import GZTable, load_hull_or_table
from gyrostab.models.hydrostatics import gz_curve, upright_hydrostatics
from gyrostab.studies.common import print_json, print_table

FAMILY_KEYS = ("mass", "kg", "beam", "lcg", "length", "depth")
DEFAULTS = {"mass": 450.0, "kg": 0.4}


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "gz", help="GZ curve, hydrostatics and stability criteria of a hull",
        description="Large-angle GZ curve (free trim), upright hydrostatics and the criteria of "
                    "thesis chapter 4 for a box, a Britfair file, an offsets CSV (x, y, z) or a "
                    "tabulated GZ curve CSV (heel_deg, gz_m).")
    p.add_argument("--hull", default="box",
                   help="box, thesis-box, newt-round-bilge, FILE.bri, FILE.csv or a mesh "
                        "FILE.stl/.obj/.ply/.off (default box)")
    p.add_argument("--length", type=float, help="hull length, m (box default 2.5)")
    p.add_argument("--beam", type=float, help="hull beam, m (box default 1.0)")
    p.add_argument("--depth", type=float, help="hull depth, m (box default 1.3)")
    p.add_argument("--mass", type=float, default=None, help="displacement, kg (default 450)")
    p.add_argument("--kg", type=float, default=None, help="KG above the keel, m (default 0.4)")
    p.add_argument("--lcg", type=float, default=None, help="LCG from the aft end, m (default mid)")
    p.add_argument("--criteria", default="msa-small-workboat", choices=sorted(CRITERIA_SETS),
                   help="criteria set (default msa-small-workboat)")
    p.add_argument("--gz-added", type=float, default=None, metavar="M",
                   help="also show the curve with this constant added lever, m (thesis Fig. 4.3.2)")
    p.add_argument("--max-angle", type=float, default=180.0, help="last heel, deg (default 180)")
    p.add_argument("--step", type=float, default=1.0, help="heel step, deg (default 1)")
    p.add_argument("--fixed-trim", action="store_true", help="hold the upright trim at every heel")
    p.add_argument("--family", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="vary one of " + ", ".join(FAMILY_KEYS) + "; may be repeated")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="FILE", help="write a PNG plot")
    p.set_defaults(func=run)


def _angles(args) -> np.ndarray:
    if not (0 < args.step <= 90) or not (0 < args.max_angle <= 180):
        raise ParameterError("step/max-angle", (args.step, args.max_angle),
                             "0 < step <= 90 deg and 0 < max-angle <= 180 deg")
    a = np.arange(0.0, args.max_angle + 1e-9, args.step)
    if a[-1] < args.max_angle - 1e-9:
        a = np.append(a, args.max_angle)
    if a[-1] < 40.0:
        raise ParameterError("max-angle", args.max_angle, ">= 40 deg (the criteria need 0-40 deg)")
    return a


def _parse_families(specs: list[str]) -> dict[str, list[float]]:
    fam: dict[str, list[float]] = {}
    for spec in specs:
        key, sep, vals = spec.partition("=")
        key = key.strip().lower()
        if not sep or key not in FAMILY_KEYS:
            raise ParameterError("family", spec, "KEY=V1,V2,... with KEY one of "
                                 + ", ".join(FAMILY_KEYS))
        try:
            fam[key] = [float(v) for v in vals.split(",") if v.strip()]
        except ValueError:
            raise ParameterError("family", spec, "comma-separated numbers after KEY=") from None
        if not fam[key]:
            raise ParameterError("family", spec, "at least one value")
    return fam


def analyse(hull_spec: str, mass=None, kg=None, lcg=None, length=None, beam=None, depth=None,
            criteria: str = "msa-small-workboat", angles_deg=None,
            free_trim: bool = True, gz_added: float | None = None) -> dict:
    """Everything `gyrostab gz` reports for one hull and loading, as a JSON-ready dict
    (``angles_deg`` heels, deg; default 0..180 deg in 1 deg steps)."""
    hull = load_hull_or_table(hull_spec, length, beam, depth)
    mass = DEFAULTS["mass"] if mass is None else mass
    kg = DEFAULTS["kg"] if kg is None else kg
    curve = gz_curve(hull, mass, kg, lcg, angles_deg, free_trim)
    out = {"hull": getattr(hull, "name", str(hull_spec)), "hull_spec": str(hull_spec),
           "tabulated": isinstance(hull, GZTable)}
    if isinstance(hull, GZTable):
        out.update(displacement_kg=None, kg_m=None, lcg_m=None, draught_m=None, trim_deg=None,
                   gm0_m=curve.gm0_m)
    else:
        up = upright_hydrostatics(hull, mass, kg, lcg)
        L, B, D = hull.length_m, hull.beam_m, hull.depth_m
        out.update(length_m=L, beam_m=B, depth_m=D, displacement_kg=float(mass), kg_m=float(kg),
                   lcg_m=up.lcg_m, draught_m=up.draught_m, trim_deg=up.trim_deg, gm0_m=up.gm0_m,
                   kb_m=up.kb_m, bm_m=up.bm_m, waterplane_area_m2=up.waterplane_area_m2,
                   lcb_m=up.lcb_m, volume_m3=up.volume_m3)
    rep = evaluate_criteria(curve.angles_rad, curve.gz_m, curve.gm0_m, criteria)
    vals = criterion_values(curve.angles_rad, curve.gz_m, curve.gm0_m, criteria)
    out.update(
        free_trim=curve.free_trim, angles_deg=curve.angles_deg, gz_m=curve.gz_m,
        trims_deg=curve.trims_deg, max_gz_m=curve.max_gz_m,
        angle_of_max_gz_deg=curve.angle_of_max_gz_deg, vanishing_angle_deg=curve.vanishing_angle_deg,
        deck_edge_angle_deg=curve.deck_edge_angle_deg, bilge_angle_deg=curve.bilge_angle_deg,
        criteria_set=criteria, criteria=[c.to_dict() for c in rep.criteria], passes=rep.passes,
        required_gz_added_m=required_lever_from_values(vals, criteria),
        required_gz_added_reason=lever_infeasibility_reason(curve.angles_rad, curve.gz_m,
                                                            curve.gm0_m, criteria),
        binding_criterion=binding_criterion(vals, criteria))
    if gz_added is not None:
        rep2 = evaluate_criteria(curve.angles_rad, curve.gz_m, curve.gm0_m, criteria, gz_added)
        out.update(gz_added_m=float(gz_added), gz_with_added_m=curve.gz_m + gz_added,
                   criteria_with_added=[c.to_dict() for c in rep2.criteria],
                   passes_with_added=rep2.passes)
    return out


def _print_single(res: dict) -> None:
    print(f"hull {res['hull']}: " + ("tabulated GZ curve" if res["tabulated"] else
          f"L {res['length_m']:.4g} m, B {res['beam_m']:.4g} m, D {res['depth_m']:.4g} m"))
    if not res["tabulated"]:
        print(f"displacement {res['displacement_kg']:.1f} kg, KG {res['kg_m']:.4g} m, "
              f"LCG {res['lcg_m']:.4g} m")
        print(f"draught {res['draught_m']:.4f} m, trim {res['trim_deg']:.3f} deg (bow down +), "
              f"KB {res['kb_m']:.4f} m, BM {res['bm_m']:.4f} m, GM0 {res['gm0_m']:.4f} m, "
              f"Awp {res['waterplane_area_m2']:.4f} m^2, LCB {res['lcb_m']:.4f} m")
    van = res["vanishing_angle_deg"]
    print(f"max GZ {res['max_gz_m']:.4f} m at {res['angle_of_max_gz_deg']:.4g} deg, vanishing "
          f"angle {'-' if van is None else f'{van:.2f} deg'}"
          + ("" if res["deck_edge_angle_deg"] is None else
             f", deck edge {res['deck_edge_angle_deg']:.2f} deg, bilge {res['bilge_angle_deg']:.2f} deg"))
    print(f"criteria {res['criteria_set']}:")
    rows = [dict(c) for c in res["criteria"]]
    cols = ["name", "value", "required", "unit", "margin", "pass"]
    if "criteria_with_added" in res:
        for r, r2 in zip(rows, res["criteria_with_added"]):
            r["with_added"], r["pass_added"] = r2["value"], r2["pass"]
        cols += ["with_added", "pass_added"]
    print_table(rows, cols)
    req = res["required_gz_added_m"]
    print(f"passes: {'yes' if res['passes'] else 'no'}; least constant added lever: "
          + (f"{req:.4f} m" + (f" (binding: {res['binding_criterion']})"
                               if res["binding_criterion"] else "")
             if req is not None else f"none helps ({res['required_gz_added_reason']})"))
    if "gz_added_m" in res:
        print(f"with GZ_added = {res['gz_added_m']:.4f} m: passes "
              f"{'yes' if res['passes_with_added'] else 'no'}")


def plot_single(res: dict, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(res["angles_deg"], res["gz_m"], label="GZ")
    if "gz_with_added_m" in res:
        ax.plot(res["angles_deg"], res["gz_with_added_m"], "--",
                label=f"GZ + GZ_added ({res['gz_added_m']:.4g} m)")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("heel (deg)")
    ax.set_ylabel("GZ (m)")
    ax.set_title(f"{res['hull']}" + ("" if res["tabulated"] else
                 f": {res['displacement_kg']:.0f} kg, KG {res['kg_m']:g} m"))
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _families(args, fam: dict[str, list[float]], angles) -> list[dict]:
    keys = list(fam)
    base = {"mass": args.mass, "kg": args.kg, "lcg": args.lcg, "length": args.length,
            "beam": args.beam, "depth": args.depth}
    members = []
    for combo in itertools.product(*(fam[k] for k in keys)):
        p = dict(base, **dict(zip(keys, combo)))
        res = analyse(args.hull, p["mass"], p["kg"], p["lcg"], p["length"], p["beam"], p["depth"],
                      args.criteria, angles, not args.fixed_trim, args.gz_added)
        res["family"] = dict(zip(keys, combo))
        members.append(res)
    return members


def _family_rows(members: list[dict], keys: list[str]) -> list[dict]:
    rows = []
    for m in members:
        r = dict(m["family"])
        r.update(gm0_m=m["gm0_m"], max_gz_m=m["max_gz_m"], at_deg=m["angle_of_max_gz_deg"],
                 vanish_deg=m["vanishing_angle_deg"])
        for c in m["criteria"]:
            r[c["name"]] = c["value"]
        r.update(passes=m["passes"], req_added_m=m["required_gz_added_m"])
        rows.append(r)
    return rows


def _plot_families(members: list[dict], keys: list[str], path: str) -> None:
    """Panels over every family key but the curve key (kg if varied, else the last); one curve per
    value of the curve key in each panel: the layout of thesis Figures 4.2.2-4.2.4."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve_key = "kg" if "kg" in keys else keys[-1]
    panel_keys = [k for k in keys if k != curve_key]
    row_key = panel_keys[0] if panel_keys else None
    col_keys = panel_keys[1:]
    row_vals = sorted({m["family"][row_key] for m in members}) if row_key else [None]
    col_vals = sorted({tuple(m["family"][k] for k in col_keys) for m in members})
    fig, axes = plt.subplots(len(row_vals), len(col_vals), squeeze=False, sharex=True,
                             figsize=(3.2 * len(col_vals) + 1, 2.6 * len(row_vals) + 0.6))
    for i, rv in enumerate(row_vals):
        for j, cv in enumerate(col_vals):
            ax = axes[i][j]
            for m in members:
                f = m["family"]
                if (row_key is None or f[row_key] == rv) and tuple(f[k] for k in col_keys) == cv:
                    ax.plot(m["angles_deg"], m["gz_m"], label=f"{curve_key} {f[curve_key]:g}")
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(True, alpha=0.3)
            title = [f"{row_key} {rv:g}"] if row_key else []
            title += [f"{k} {v:g}" for k, v in zip(col_keys, cv)]
            ax.set_title(", ".join(title), fontsize=9)
            if i == len(row_vals) - 1:
                ax.set_xlabel("heel (deg)")
            if j == 0:
                ax.set_ylabel("GZ (m)")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def run(args: argparse.Namespace) -> int:
    angles = _angles(args)
    if args.family:
        fam = _parse_families(args.family)
        members = _families(args, fam, angles)
        keys = list(fam)
        if args.json:
            print_json({"hull": args.hull, "criteria_set": args.criteria, "families": fam,
                        "members": members})
        else:
            names = [c["name"] for c in members[0]["criteria"]]
            print(f"hull {args.hull}, criteria {args.criteria}")
            print_table(_family_rows(members, keys),
                        keys + ["gm0_m", "max_gz_m", "at_deg", "vanish_deg"] + names
                        + ["passes", "req_added_m"])
        if args.plot:
            _plot_families(members, keys, args.plot)
        return 0
    res = analyse(args.hull, args.mass, args.kg, args.lcg, args.length, args.beam, args.depth,
                  args.criteria, angles, not args.fixed_trim, args.gz_added)
    if args.json:
        print_json(res)
    else:
        _print_single(res)
    if args.plot:
        plot_single(res, args.plot)
    return 0

"""Regenerate the shipped BEM coefficients (needs the ``bem`` extra):
``python tools/generate_hydro_data.py`` (the records), ``--headings`` (the heading data only).

One file per shipped hull at the loading of the preset that uses it, default periods and panels:
``box.json`` (thesis-water-a: the thesis box, 450 kg, KG 0.4 m) and ``newt-round-bilge.json``
(newt-stockholm, the default study). Each records the Capytaine version and the mesh hash.
``--loadings`` writes the records of newt-stockholm's hull carrying the whole gyro unit of the
flywheel masses of :data:`SHIPPED_LOADINGS` (``newt-round-bilge-<displacement>kg.json``, with
their heading data), so that the sizing's candidates and the mass-endurance front (0.5 to 40 kg
flywheels, 437 to 581 kg afloat) find a shipped record within the near-loading window without
Capytaine.
``headings/newt-round-bilge.json`` holds the excitation of newt-stockholm's hull at the headings
of :data:`SHIPPED_HEADINGS_DEG` (90 deg is the record's own, the headings beyond 180 deg the
mirror images of these: a port-starboard symmetric hull).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from gyrostab.models.config.scenario import load_scenario
from gyrostab.models.craft import Craft
from gyrostab.models.hydro.coefficients import (
    GRAVITY,
    HEADING_DATA,
    _complex,
    _key_fields,
    heading_excitation,
    hydro_coefficients,
    period_grid,
    to_record,
)
from gyrostab.models.hydro.wetted_mesh import wetted_mesh
from gyrostab.models.util.atomic import write_text_atomic

#: The shipped records' folder in the repository.
OUT = Path(__file__).resolve().parents[1] / "models" / "hydro" / "data"
#: Shipped file stem -> preset whose hull and loading it covers.
SHIPPED = {"box": "thesis-water-a", "newt-round-bilge": "newt-stockholm"}
#: Shipped heading-data stem -> preset, and the headings solved (deg; 30 deg steps from 0 to 180
#: without the record's 90).
SHIPPED_HEADINGS = {"newt-round-bilge": "newt-stockholm"}
SHIPPED_HEADINGS_DEG = (0.0, 30.0, 60.0, 120.0, 150.0, 180.0)
#: Shipped file stem -> (preset, flywheel masses in kg whose whole unit the craft carries): with
#: the preset's own loading (450 kg) the records chain, each within the near-loading window
#: (:data:`models.hydro.model.NEAR_LOADING`, 5 % of the displacement) of the next.
SHIPPED_LOADINGS = {"newt-round-bilge": ("newt-stockholm", (15.0, 25.0, 35.0))}


def generate(stem: str, preset: str, craft: Craft | None = None) -> Path:
    """Solve the coefficients of ``preset``'s hull and loading (or ``craft``'s) at the default
    periods and panels (SI) and write them to ``<stem>.json`` in models/hydro/data/; returns the
    path."""
    craft = craft or Craft.from_scenario(load_scenario(preset))
    hull, ld = craft.hull, craft.loading      # the loading as the craft floats it
    periods = period_grid()
    c = hydro_coefficients(hull, ld.displacement_kg, ld.kg_m, ld.lcg_m, ld.water_density,
                           periods, None, GRAVITY, use_cache=False, use_shipped=False)
    mesh = wetted_mesh(hull, ld.displacement_kg, ld.kg_m, ld.lcg_m, ld.water_density, periods)
    rec = to_record(c, _key_fields(mesh, periods, GRAVITY))
    rec["preset"] = preset
    path = OUT / f"{stem}.json"
    write_text_atomic(path, json.dumps(rec, indent=1) + "\n")
    return path


def generate_headings(stem: str, preset: str, craft: Craft | None = None) -> Path:
    """Solve the excitation of ``preset``'s hull and loading (or ``craft``'s) at
    :data:`SHIPPED_HEADINGS_DEG` (default periods and panels) and write
    ``headings/<stem>.json``; returns the path."""
    craft = craft or Craft.from_scenario(load_scenario(preset))
    hull, ld = craft.hull, craft.loading
    periods = period_grid()
    he = heading_excitation(hull, ld.displacement_kg, ld.kg_m, ld.lcg_m, ld.water_density,
                            periods, None, SHIPPED_HEADINGS_DEG, GRAVITY, use_cache=False,
                            use_shipped=False)
    mesh = wetted_mesh(hull, ld.displacement_kg, ld.kg_m, ld.lcg_m, ld.water_density, periods)
    rec = {"key": _key_fields(mesh, periods, GRAVITY), "preset": preset, "hull": he.hull,
           "capytaine_version": he.capytaine_version, "headings_deg": he.headings_deg.tolist(),
           "excitation": _complex(he.excitation), "froude_krylov": _complex(he.froude_krylov)}
    path = OUT / HEADING_DATA / f"{stem}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, json.dumps(rec, indent=1) + "\n")
    return path


def generate_loadings(stem: str, preset: str, masses_kg) -> list[Path]:
    """The records and heading data of ``preset``'s craft carrying the whole unit of each
    flywheel mass of ``masses_kg`` (kg; :func:`studies.analyses.endurance.unit_mass_kg`, as
    the front and the recommendation count it); returns the paths."""
    from gyrostab.studies.analyses.endurance import unit_mass_kg

    base = Craft.from_scenario(load_scenario(preset))
    out = []
    for m in masses_kg:
        craft = base.with_changes(gyro={"mass": float(m), "unit_mass": unit_mass_kg(m)})
        disp = craft.loading.displacement_kg
        out.append(generate(f"{stem}-{disp:.0f}kg", preset, craft))
        out.append(generate_headings(f"{stem}-{disp:.0f}kg", preset, craft))
    return out


def main(argv=None) -> None:
    """Regenerate every file of :data:`SHIPPED` (or, with ``--headings``, of
    :data:`SHIPPED_HEADINGS`), printing each path."""
    p = argparse.ArgumentParser(description="Regenerate the shipped BEM data.")
    p.add_argument("--headings", action="store_true", help="the heading data only")
    p.add_argument("--loadings", action="store_true", help="the records at the loadings of "
                   "SHIPPED_LOADINGS only")
    args = p.parse_args(argv)
    if args.loadings:
        for stem, (preset, masses) in SHIPPED_LOADINGS.items():
            for path in generate_loadings(stem, preset, masses):
                print(path)
        return
    if args.headings:
        for stem, preset in SHIPPED_HEADINGS.items():
            print(generate_headings(stem, preset))
        return
    for stem, preset in SHIPPED.items():
        print(generate(stem, preset))


if __name__ == "__main__":
    main()

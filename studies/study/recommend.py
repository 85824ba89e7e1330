"""The study's recommendation: one whole gyro unit and one controller for the craft and its seas.

Built from part results alone (no physics), like the summary (docs/study.md#the-recommendation):

- **Candidates** (phase 1 of the study): the flywheels the sizing parts found, each as a whole
  unit (flywheel, housing, gimbal and motor: the sizing's unit-mass rule,
  :attr:`sizing.options.SizingOptions.unit_factor`, 3.77 times the flywheel from Seakeeper 1,
  :mod:`sizing.commercial`): the static sizing for the criteria alone, the sizing with the
  stroke of the craft's own sea, the dynamic co-design and the lightest mass of the
  mass-endurance front at which a controller holds in the design sea and meets the comfort
  criterion in every sea (its lightest held mass when none does). Sorted by unit mass.
- **Rule.** The recommended unit is the lightest candidate that (i) meets the stability
  criteria the study names at the loading with that unit aboard, credited nothing for the
  device (IS Code 2008 A 2.1.3: a stabiliser may not count in the intact criteria), (ii) meets
  the comfort criterion (RMS roll, :func:`comfort_limit`) in every sea of the study with the
  recommended controller, from stationary statistics, and (iii) holds (no loss) in every sea,
  the design sea (the one with the largest locked roll) among them. The study tries the
  lightest candidate first and, when (ii) or (iii) fails at it, the next heavier one; past the
  heaviest candidate it scales that flywheel's mass by :data:`UNIT_STEP_FACTOR` (radius and
  spin kept); at most ``StudyConfig.unit_steps`` units are tried. (i) does not depend on the
  gyro beyond its weight: when the hull fails its criteria on its own no unit meets it and
  the recommendation is conditional on the hull being made to pass (a lower KG, stated).
- **Controller.** Among the controllers that need no wave forecast and, at the unit, hold and
  meet the comfort criterion in every sea, the one with the least mean roll standard
  deviation; a simpler controller (:data:`SIMPLICITY`) whose 95 % interval of the roll std
  overlaps the best's in every sea is not distinguishable from it and is recommended instead.
"""
from __future__ import annotations

import math

from gyrostab.models.errors import GyrostabError
from gyrostab.models.operability.criteria import DEFAULT_COMFORT, NORDFORSK, NORDFORSK_WORK
from gyrostab.studies.study.parts import endurance_key, sea_tag, unit_tag

#: Controllers from the simplest (a fixed linear law) to the most involved (an NMPC that
#: previews the wave); a simpler controller not distinguishable from the best is recommended.
SIMPLICITY = ("pole", "lqr", "brake", "nmpc", "nmpc-estimated", "nmpc-preview")
#: Past the heaviest candidate, each step multiplies the flywheel's mass by this.
UNIT_STEP_FACTOR = 1.5
#: The damping scales of the sensitivity (``damping.scale``): half, the default and double.
DAMPING_SCALES = (0.5, 1.0, 2.0)
#: The front's candidate: its lightest mass meeting the comfort criterion in every sea, or,
#: when none does, its lightest mass that holds.
FRONT_CANDIDATE = "front's lightest comfortable mass"
FRONT_HELD_CANDIDATE = "front's lightest held mass"
#: The flywheel keys of ``size --json`` a unit carries.
FLYWHEEL_KEYS = ("mass_kg", "radius_m", "thickness_m", "spin_rad_s", "spin_rpm",
                 "angular_momentum_Nms", "rim_speed_m_s", "rim_stress_MPa", "material", "wheel",
                 "shape_factor", "inner_radius_m")


def comfort_limit(config) -> tuple[float, str]:
    """(RMS roll limit in deg, its source) of the study: ``config.comfort_rms_roll_deg`` when
    given, else NORDFORSK 1987's for ``config.comfort`` (default transit passengers, 2.5 deg;
    :mod:`models.operability.criteria`)."""
    if config.comfort_rms_roll_deg is not None:
        return float(config.comfort_rms_roll_deg), "given (StudyConfig.comfort_rms_roll_deg)"
    kind = config.comfort or DEFAULT_COMFORT
    return float(NORDFORSK_WORK[kind][1]), f"{NORDFORSK}: {kind.replace('-', ' ')}"


def unit_factor() -> float:
    """The sizing's whole-unit mass per kg of flywheel (:class:`sizing.options.SizingOptions`)."""
    from gyrostab.sizing.options import SizingOptions  # lazy: start-up

    return SizingOptions().unit_factor


def make_unit(candidate: str, flywheel: dict, unit_mass_kg: float | None,
              spin_loss_W: float | None, spin_up_s: float | None, source: str) -> dict:
    """A candidate unit: the flywheel's ``size --json`` keys, the whole unit's mass (kg; the
    unit-mass rule when None), its spin-loss power (W) and spin-up time (s)."""
    fw = {k: flywheel[k] for k in FLYWHEEL_KEYS if k in flywheel}
    fw.setdefault("shape_factor", 0.5)
    if "spin_rpm" not in fw and fw.get("spin_rad_s") is not None:
        fw["spin_rpm"] = fw["spin_rad_s"] * 30.0 / math.pi
    unit = unit_mass_kg if unit_mass_kg is not None else fw["mass_kg"] * unit_factor()
    return {"candidate": candidate, "source": source, **fw, "unit_mass_kg": float(unit),
            "spin_loss_W": spin_loss_W, "spin_up_s": spin_up_s}


def gyro_changes(unit: dict) -> dict:
    """The ``[gyro]`` changes that put ``unit`` aboard: the flywheel and the unit's other parts
    (``gyro.unit_mass``, counted in the displacement and KG)."""
    return {"mass": float(unit["mass_kg"]), "radius": float(unit["radius_m"]),
            "thickness": float(unit["thickness_m"]), "spin": float(unit["spin_rad_s"]),
            "shape_factor": float(unit.get("shape_factor") or 0.5),
            "unit_mass": max(0.0, float(unit["unit_mass_kg"]) - float(unit["mass_kg"]))}


def _ok(results: dict, key: str) -> bool:
    r = results.get(key)
    return bool(r and r["ok"])


def _sizing_candidates(results: dict) -> list[dict]:
    if not _ok(results, "sizing"):
        return []
    v = results["sizing"]["value"]
    out = []
    st = v["static"]
    if st["status"] == "optimal":
        out.append(make_unit("criteria only", st["flywheel"], st.get("unit_mass_kg"),
                             (st.get("power_W") or {}).get("total"), st.get("spin_up_time_s"),
                             "static sizing: the criteria with the static lever, no stroke"))
    own = (v.get("by_sea") or [None])[0]
    if own and own["status"] == "optimal" and own.get("flywheel"):
        out.append(make_unit("with the stroke", own["flywheel"], own.get("unit_mass_kg"),
                             own.get("power_W"), own.get("spin_up_time_s"),
                             f"static sizing with the stroke of the {own['sea']} (half its "
                             f"{own['wave_period_s']:g} s period)"))
    return out


def _codesign_candidate(results: dict) -> list[dict]:
    if not _ok(results, "codesign"):
        return []
    v = results["codesign"]["value"]
    r = v.get("result") or {}
    if r.get("status") != "optimal" or not r.get("flywheel"):
        return []
    verified = "verified in the simulator" if v.get("verified") else "NOT verified"
    return [make_unit("co-design", r["flywheel"], None, (r.get("power_W") or {}).get("total"),
                      r.get("spin_up_time_s"),
                      f"dynamic co-design in the regular design wave ({verified})")]


def _forecast(name: str) -> bool:
    """True for a controller that is told the future disturbance (it cannot be built)."""
    from gyrostab.mpc.registry import controller_entry  # lazy: start-up

    try:
        return controller_entry(name).preview
    except GyrostabError:
        return False


def front_comfortable(config, row: dict, limit_deg: float) -> list[str]:
    """The front's controllers (no forecast) that, at ``row``'s mass, hold in the design sea
    and in every sea of the study and meet the comfort limit ``limit_deg`` (roll std, deg) in
    every sea over the front's stationary records."""
    seas = [sea_tag(site) for site, _ in config.sites]
    out = []
    for c in config.endurance_controllers:
        if _forecast(c) or not row.get(f"{c}.held") or not seas:
            continue
        stds = [row.get(f"{s}.{c}.roll_std_deg") for s in seas]
        if all(row.get(f"{s}.{c}.held") for s in seas) and all(
                x is not None and x <= limit_deg for x in stds):
            out.append(c)
    return out


def _front_candidate(config, results: dict) -> list[dict]:
    """The front's lightest mass at which a controller holds in the design sea and meets the
    comfort criterion in every sea (the front runs every sea over its stationary record);
    when no mass does, its lightest held mass, said so."""
    limit, _ = comfort_limit(config)
    rows = []
    for m in config.endurance_masses_kg:
        key = endurance_key(m)
        if _ok(results, key):
            rows.append(results[key]["value"]["row"])
    rows.sort(key=lambda r: r["mass_kg"])
    for row in rows:
        good = front_comfortable(config, row, limit)
        if good:
            return [make_unit(FRONT_CANDIDATE, row, None, row.get("power_W"),
                              row.get("spin_up_time_s"),
                              f"the mass-endurance front's lightest mass that holds in the "
                              f"design sea and meets RMS roll <= {limit:g} deg in every sea "
                              f"({', '.join(good)})")]
    held = [r for r in rows if any(r.get(f"{c}.held") for c in config.endurance_controllers)]
    if not held:
        return []
    row = held[0]
    names = ", ".join(c for c in config.endurance_controllers if row.get(f"{c}.held"))
    return [make_unit(FRONT_HELD_CANDIDATE, row, None, row.get("power_W"),
                      row.get("spin_up_time_s"),
                      f"the mass-endurance front's lightest mass whose run held ({names}); "
                      f"no mass of the front meets RMS roll <= {limit:g} deg in every sea")]


def candidates(config, results: dict) -> list[dict]:
    """The candidate units of phase 1, lightest whole unit first (equal flywheels merged: the
    first name kept, the others in ``also``)."""
    found = (_sizing_candidates(results) + _codesign_candidate(results)
             + _front_candidate(config, results))
    found.sort(key=lambda u: u["unit_mass_kg"])
    out: list[dict] = []
    for u in found:
        same = next((o for o in out if unit_tag(o) == unit_tag(u)
                     and abs(o["radius_m"] - u["radius_m"]) < 1e-6), None)
        if same is not None:
            same.setdefault("also", []).append(u["candidate"])
        else:
            out.append(u)
    return out


def heavier_unit(unit: dict, factor: float = UNIT_STEP_FACTOR) -> dict:
    """``unit`` with its flywheel's mass times ``factor``: radius and spin kept, the disk
    thicker, the momentum, unit mass and spin-loss power scaled with the mass (spin-up time
    kept: torque and inertia scale alike)."""
    out = dict(unit)
    out.pop("also", None)
    for k in ("mass_kg", "thickness_m", "angular_momentum_Nms", "unit_mass_kg"):
        if out.get(k) is not None:
            out[k] = out[k] * factor
    if out.get("spin_loss_W") is not None:
        out["spin_loss_W"] = out["spin_loss_W"] * factor
    out["candidate"] = f"{unit['candidate']} x{factor:g}"
    out["source"] = (f"the {unit['candidate']} unit with a flywheel {factor:g} times as heavy "
                     "(radius and spin kept; the study's stepping rule)")
    return out


def unit_sequence(config, results: dict) -> list[dict]:
    """The units the study tries, in order, at most ``config.unit_steps``: the candidates from
    the lightest, then the heaviest scaled by :data:`UNIT_STEP_FACTOR` step by step."""
    seq = candidates(config, results)
    if not seq:
        return []
    while len(seq) < config.unit_steps:
        seq.append(heavier_unit(seq[-1]))
    return seq[:config.unit_steps]


# --------------------------------------------------------------------------- the controller
def _rank(name: str) -> int:
    return SIMPLICITY.index(name) if name in SIMPLICITY else len(SIMPLICITY)


def _overlap(a, b) -> bool:
    """Do 95 % intervals ``a`` and ``b`` ([lo, hi], deg) overlap? False when either is
    unknown (a fixed run has none: the roll stds decide)."""
    if not a or not b:
        return False
    return a[0] <= b[1] and b[0] <= a[1]


def controller_verdicts(sea_values: list[dict], limit_deg: float) -> dict:
    """Per controller (not the locked reference) of the comparisons ``sea_values`` (the parts'
    values, one per sea): held in every sea, roll std per sea (deg), meets the comfort limit
    in every sea, whether it needs a wave forecast, and its mean roll std."""
    out: dict = {}
    for v in sea_values:
        info = v.get("controller_info") or {}
        for name, m in v["controllers"].items():
            if name == "locked":
                continue
            e = out.setdefault(name, {"held": True, "comfort": True, "roll_std_deg": [],
                                      "roll_std_ci95_deg": [], "forecast": False})
            held = bool(m.get("held")) and m.get("lost_at_s") is None
            std = m.get("roll_std_deg")
            e["held"] &= held
            e["comfort"] &= held and std is not None and std <= limit_deg
            e["roll_std_deg"].append(std)
            e["roll_std_ci95_deg"].append(m.get("roll_std_ci95_deg"))
            e["forecast"] |= (info.get(name) or {}).get("disturbance") == "preview"
    for e in out.values():
        stds = [s for s in e["roll_std_deg"] if s is not None]
        e["mean_roll_std_deg"] = sum(stds) / len(stds) if stds else None
    return out


def choose_controller(verdicts: dict) -> dict:
    """The recommended controller of :func:`controller_verdicts` (module docstring's rule):
    ``{"name", "best", "indistinguishable", "rule", "passing"}``; ``name`` None when no
    controller without a forecast holds and meets the comfort criterion everywhere."""
    passing = [n for n, e in verdicts.items() if e["held"] and e["comfort"]
               and not e["forecast"] and e["mean_roll_std_deg"] is not None]
    rule = ("the least mean roll std among the controllers without a wave forecast that hold "
            "and meet the comfort criterion in every sea; a simpler one (pole < lqr < brake < "
            "nmpc) whose 95 % interval of the roll std overlaps the best's in every sea is not "
            "distinguishable from it and is recommended instead")
    if not passing:
        return {"name": None, "best": None, "indistinguishable": [], "rule": rule,
                "passing": []}
    best = min(passing, key=lambda n: verdicts[n]["mean_roll_std_deg"])
    same = [n for n in passing if n != best and all(
        _overlap(a, b) for a, b in zip(verdicts[n]["roll_std_ci95_deg"],
                                       verdicts[best]["roll_std_ci95_deg"], strict=True))]
    name = min([best] + same, key=_rank)
    return {"name": name, "best": best, "indistinguishable": sorted(same, key=_rank),
            "rule": rule, "passing": sorted(passing, key=_rank)}


def design_sea(sea_values: list[dict]) -> str | None:
    """The title of the design sea among the comparisons: the one with the largest locked roll
    std (the harshest for the gyro)."""
    rolls = [(v["controllers"]["locked"]["roll_std_deg"], v["title"]) for v in sea_values
             if "locked" in v["controllers"]
             and v["controllers"]["locked"].get("roll_std_deg") is not None]
    return max(rolls)[1] if rolls else None


def judge_unit(sea_values: list[dict], limit_deg: float) -> dict:
    """Does the unit the comparisons ``sea_values`` ran meet (ii) and (iii)? ``{"passes",
    "controller": choose_controller(...), "verdicts", "design_sea", "reason"}``."""
    verdicts = controller_verdicts(sea_values, limit_deg)
    choice = choose_controller(verdicts)
    reason = None
    if choice["name"] is None:
        held = [n for n, e in verdicts.items() if e["held"] and not e["forecast"]]
        reason = ("no controller without a forecast holds the gyro in every sea" if not held
                  else f"held by {', '.join(held)} but none meets RMS roll <= "
                       f"{limit_deg:g} deg in every sea")
    return {"passes": choice["name"] is not None, "controller": choice, "verdicts": verdicts,
            "design_sea": design_sea(sea_values), "reason": reason}

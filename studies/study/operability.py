"""The study's operability parts and answers: the share of time the craft's comfort and gyro
criteria hold over the scenario's route in its wave climate (the scenario's ``[operation]``,
:func:`studies.analyses.operability.operability`; docs/study.md#operability).

Three answers, one per question of the report:

- **need** (part ``operability:need``, phase 1): the locked gyro's operability at the
  scenario's loading, as the stability part is;
- **controller** (parts ``operability:CONTROLLER:SEA@UNIT``, phase 3): each controller the seas
  compared, at the recommended unit, on the settings tuned in the design sea ``SEA`` at that
  unit (looked up, never tuned here);
- **size** (parts ``operability-mass:MASS:CONTROLLER:SEA@UNIT``, phase 3): the locked gyro and
  the recommended controller at each flywheel of a grid (the mass-endurance front's masses by
  default), each the front's max-momentum flywheel of that mass with its whole unit aboard,
  the controller on the same tuned knobs scaled to the flywheel as the front does; the answer
  is the lightest unit whose operability reaches ``StudyConfig.operability_target_pct``.

The linear laws and the locked gyro go by the spectral route over every sea state; the NMPC
and the brake by stationary time-domain runs on the sea states that decide the answer, at most
``operability_points`` of them (``operability_grid_points`` on the grid), the likeliest first.
The deciding states not run keep their linearised law's verdict; the answer states how much of
the time they carry and the bounds that gives (:func:`bounds`): the lower bound counts them
failing, the upper holding. A unit reaches the target only when its lower bound does.
"""
from __future__ import annotations

import base64
import math
import tempfile
from pathlib import Path

import numpy as np

from gyrostab.models.craft import Craft
from gyrostab.studies.output import format_value

NEED_KEY = "operability:need"
#: The quantities the analysis gives per sea state (the criteria's and the precession's).
_VALUES = ("rms_roll_deg", "rms_lateral_acceleration_g", "gyro_stop_share", "precession_std_deg")


def pct(x) -> float | None:
    """A share of time in percent clipped to [0, 100] (sums of probabilities may pass 100 by a
    rounding error); None stays None."""
    return None if x is None else min(100.0, max(0.0, float(x)))


def pct_text(x) -> str:
    """A share of time (percent) as people read it: three decimals, more where it would print
    as 100 without being 100, ``100`` when it is."""
    if x is None:
        return "-"
    x = pct(x)
    if x >= 100.0:
        return "100"
    d = 3
    while round(x, d) >= 100.0 and d < 9:
        d += 1
    return f"{x:.{d}f}"


# --------------------------------------------------------------------------- the plan
def grid_masses(config) -> tuple:
    """The flywheel masses (kg) of the size grid: ``config.operability_masses_kg``, else the
    mass-endurance front's."""
    return tuple(float(m) for m in (config.operability_masses_kg
                                    or config.endurance_masses_kg))


def controller_key(controller: str, sea: str, tag: str) -> str:
    """The part of one controller's operability at the recommended unit of tag ``tag``, on
    the settings tuned in sea ``sea``: ``"operability:nmpc:sea-slussen@2kg"``."""
    return f"operability:{controller}:{sea}@{tag}"


def mass_key(mass_kg: float, controllers, sea: str, tag: str) -> str:
    """The size grid's part at flywheel ``mass_kg`` running ``controllers`` (joined by
    ``+``): ``"operability-mass:5:locked+pole+nmpc:sea-slussen@2kg"``."""
    return f"operability-mass:{mass_kg:g}:{'+'.join(controllers)}:{sea}@{tag}"


def design_sea_of(sea_values: list[dict], title: str | None) -> dict | None:
    """The seas' comparison value whose title is the design sea's ``title`` (else the first)."""
    for v in sea_values:
        if v["title"] == title:
            return v
    return sea_values[0] if sea_values else None


def time_domain(name: str) -> bool:
    """Does controller ``name`` go by the time-domain route (the NMPC, the brake)?"""
    from gyrostab.mpc.registry import controller_entry  # lazy: start-up
    from gyrostab.studies.analyses.operability import TIME_DOMAIN_FAMILIES  # lazy: SciPy

    return controller_entry(name, "controllers").family in TIME_DOMAIN_FAMILIES


def grid_controllers(controller: str) -> tuple:
    """The controllers every grid flywheel runs: the locked gyro, and ``controller`` (the
    recommended one) when it goes by the spectral route."""
    return ("locked",) if time_domain(controller) else tuple(dict.fromkeys(("locked",
                                                                            controller)))


def phase_keys(config, sea_values: list[dict], design_title: str | None, tag: str,
               controller: str, unit_mass_kg: float) -> list[str]:
    """The third phase's operability parts at the recommended unit ``tag`` (its flywheel
    ``unit_mass_kg``, kg) with the recommended ``controller``: one per controller the design
    sea compared, and the size grid (:func:`grid_masses`): the locked gyro at every flywheel,
    and ``controller`` at every flywheel when it is spectral, at the flywheels lighter than
    the recommended one when it goes by the time domain (the heavier ones only when needed,
    :func:`heavier_keys`)."""
    v = design_sea_of(sea_values, design_title)
    if v is None:
        return []
    sea, names = v["tag"], list(v["controllers"])
    base = grid_controllers(controller)
    keys = [controller_key(n, sea, tag) for n in names]
    for m in grid_masses(config):
        lighter = time_domain(controller) and m < unit_mass_kg * (1 - 1e-9)
        keys.append(mass_key(m, base + ((controller,) if lighter else ()), sea, tag))
    return keys


def heavier_keys(config, results: dict, rec: dict) -> list[str]:
    """The size grid's parts still to run after the third phase: a time-domain recommended
    controller at the grid's flywheels heavier than the recommended one, when neither a
    lighter flywheel nor the recommended unit reaches the target (the lightest reaching it
    is the answer, so no heavier one is run once it is known)."""
    sea, _, ctrl, tag = _plan(config, results, rec)
    if sea is None or not time_domain(ctrl):
        return []
    rows, _ = size_rows(config, results, rec)
    if any(r["reaches_target"] for r in rows):
        return []
    unit = rec["recommended"]["mass_kg"]
    return [mass_key(m, (ctrl,), sea, tag) for m in grid_masses(config)
            if m > unit * (1 + 1e-9)]


def known_key(kind: str, arg: str) -> bool:
    """Is ``kind:arg`` the form of an operability part at a unit?"""
    n = len(arg.split(":")) if arg else 0
    return (kind == "operability" and n == 2) or (kind == "operability-mass" and n == 3)


# --------------------------------------------------------------------------- one result
def bounds(d: dict, name: str, operation, criteria, stop_rad: float) -> dict:
    """For controller ``name`` of the analysis's dict ``d``: the share of time (percent) of the
    deciding states the time domain did not run (they keep the linearised law's verdict), the
    bounds of the operability they leave (``[counted failing, counted holding]``), and the
    states it ran (share of time, Hs, period, heading, leg, the quantities, holds)."""
    from gyrostab.studies.analyses.operability import decisive  # lazy: SciPy

    e = d["controllers"][name]
    shares = {leg.name: float(leg.share) for leg in operation.route.legs}
    items = []
    if d["mode"] == "route":
        items = [(shares[leg], leg, x) for leg, x in e["by_leg"].items()]
    else:
        h = len(e["by_heading"])
        items = [(shares[leg] / h, leg, x) for c in e["by_heading"].values()
                 for leg, x in c["by_leg"].items()]
    lose = gain = 0.0
    ran = []
    for w, leg, x in items:
        s = x["sea_states"]
        route = np.asarray(s["route"], object)
        p = np.asarray(s["probability"], float)
        holds = np.asarray(s["holds"], bool)
        dec = decisive({q: np.asarray(s[q], float) for q in _VALUES}, criteria, stop_rad)
        unrun = dec & (route == "proxy")
        lose += w * float(p[unrun & holds].sum())
        gain += w * float(p[unrun & ~holds].sum())
        for j in np.nonzero((route != "proxy") & (route != "spectral"))[0]:
            ran.append({"leg": leg, "share_of_time_pct": 100.0 * w * float(p[j]),
                        "hs_m": float(s["hs_m"][j]), "period_s": float(s["period_s"][j]),
                        "period_kind": s["period_kind"],
                        "heading_deg": float(s["heading_deg"][j]),
                        **{q: _num(s[q][j]) for q in _VALUES},
                        "holds": bool(holds[j]), "route": str(route[j])})
    o = e["operability_pct"]
    return {"unrun_deciding_pct": 100.0 * (lose + gain),
            "bounds_pct": [pct(o - 100.0 * lose), pct(o + 100.0 * gain)], "states": ran}


def _num(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def summarise(d: dict, name: str, operation, criteria, stop_rad: float) -> dict:
    """Controller ``name``'s answer of the analysis's dict ``d``, without the per-state
    arrays: the operability, its bounds, each criterion's, the share each criterion alone
    fails, per leg (and per heading on a heading grid) and the time domain's runs."""
    e = d["controllers"][name]
    shares = {leg.name: float(leg.share) for leg in operation.route.legs}
    if d["mode"] == "route":
        legs = e["by_leg"]
        by_leg = {k: {"operability_pct": pct(x["operability_pct"]),
                      "by_criterion_pct": {c: pct(v) for c, v in x["by_criterion_pct"].items()},
                      "only_failing_pct": {c: pct(v) for c, v in x["only_failing_pct"].items()},
                      "share": shares[k], "speed_m_s": x["speed_m_s"],
                      "calm_probability": x["calm_probability"]} for k, x in legs.items()}
        only = {c: pct(sum(shares[k] * x["only_failing_pct"][c] for k, x in legs.items()))
                for c in next(iter(legs.values()))["only_failing_pct"]}
        by_heading = None
    else:
        conds = e["by_heading"]
        h = len(conds)
        leg_names = list(next(iter(conds.values()))["by_leg"])
        by_leg = {k: {"operability_pct": pct(sum(c["by_leg"][k]["operability_pct"]
                                                 for c in conds.values()) / h),
                      "share": shares[k]} for k in leg_names}
        only = {c: pct(sum(shares[k] * x["by_leg"][k]["only_failing_pct"][c]
                           for x in conds.values() for k in leg_names) / h)
                for c in next(iter(next(iter(conds.values()))["by_leg"].values()))[
                    "only_failing_pct"]}
        by_heading = {k: {"operability_pct": pct(x["operability_pct"]),
                          "by_criterion_pct": {c: pct(v)
                                               for c, v in x["by_criterion_pct"].items()}}
                      for k, x in conds.items()}
    o = pct(e["operability_pct"])
    out = {"operability_pct": o, "not_operable_pct": 100.0 - o,
           "by_criterion_pct": {c: pct(v) for c, v in e["by_criterion_pct"].items()},
           "only_failing_pct": only, "by_leg": by_leg, "route": e["route"],
           "bounds_pct": None, "time_domain": None}
    if by_heading is not None:
        out["by_heading"] = by_heading
    if "time_domain" in e:
        b = bounds(d, name, operation, criteria, stop_rad)
        out["bounds_pct"] = b["bounds_pct"]
        out["time_domain"] = {**e["time_domain"], "unrun_deciding_pct": b["unrun_deciding_pct"],
                              "states": b["states"]}
    return out


def context(d: dict, craft: Craft) -> dict:
    """What an answer was computed over: the criteria, the climate, the route's legs, the
    analysis's settings and notes, the loading."""
    op = craft.scenario.operation
    return {"scenario": craft.name, "criteria": d["criteria"], "climate": d["climate"],
            "mode": d["mode"],
            "legs": [{"name": leg.name, "site": leg.site, "course_deg": leg.course_deg,
                      "speed_m_s": leg.speed_m_s, "share": leg.share}
                     for leg in op.route.legs],
            "headings_deg": list(op.headings_deg or ()), "settings": d["settings"],
            "notes": d["notes"], "loading": loading(craft)}


def loading(craft: Craft) -> dict:
    """The craft's flywheel, whole unit and displacement (kg)."""
    return {"gyro_mass_kg": float(craft.gyro.mass),
            "unit_mass_kg": float(craft.gyro.mass + craft.gyro.unit_mass),
            "displacement_kg": float(craft.loading.displacement_kg)}


# --------------------------------------------------------------------------- the runs
def operability_craft(craft: Craft, config) -> Craft:
    """The study's craft with ``config.operability_set`` (``--set`` items on the
    ``[operation]``, e.g. a smaller climate) applied."""
    return craft.with_changes(list(config.operability_set)) if config.operability_set else craft


def _run(craft: Craft, config, name: str, points: int) -> tuple[dict, dict]:
    """(the analysis's dict, the summary of ``name``) on ``craft``."""
    from gyrostab.studies.analyses.operability import operability  # lazy: SciPy

    kw = {"max_time_domain_points": int(points)}
    if config.operability_record_s is not None:
        kw.update(record_s=float(config.operability_record_s),
                  burn_in_s=float(config.operability_burn_in_s or 0.0))
    d = operability(craft, (name,), **kw).to_dict()
    op = craft.scenario.operation
    return d, summarise(d, name, op, op.criteria.criteria(), craft.loss_angle_rad)


def tuned_settings(craft: Craft, case: Craft, name: str, mode) -> tuple[dict | None, dict]:
    """(the ``[controller]`` changes ``name`` ran with in the seas' comparison ``case`` (the
    design sea at the unit ``craft`` carries), or None, and where they came from); looked up
    in the cache and the shipped data, never tuned here (``mode`` False: the scenario's own)."""
    from gyrostab.studies.analyses.compare import controller_tuning  # lazy: start-up
    from gyrostab.studies.tuning.space import tunable, user_set_in  # lazy: start-up

    if tunable(name) and user_set_in(name, craft.scenario):
        return None, {"settings": "user"}
    if not mode:
        return None, {"settings": "default"}
    r = controller_tuning(case.scenario, name, "cached")
    if r is None:
        return None, {"settings": "default"}
    return dict(r.settings), {"settings": "tuned", "origin": r.origin, "key": r.key,
                              "overrides": list(r.overrides())}


def task_need(craft: Craft, config, render) -> dict:
    """Part ``operability:need``: the locked gyro's operability at the scenario's loading
    (None with the reason when the scenario has no ``[operation]``); the value and figure."""
    if craft.scenario.operation is None:
        return {"value": {"operation": None, "reason": "the scenario has no [operation] "
                          "table (route, climate, criteria)"}, "figures": ()}
    craft = operability_craft(craft, config)
    d, s = _run(craft, config, "locked", 0)
    value = {"controller": "locked", **s, **context(d, craft)}
    fig = legs_figure(render, {"locked": s}, d, craft.name, "operability_need.png",
                      f"{craft.name}: the locked craft's share of time not operable per leg "
                      f"at the scenario's loading ({_climate_label(d['climate'])})")
    return {"value": value, "figures": (fig,)}


def task_controller(craft: Craft, config, name: str, case: Craft, mode) -> dict:
    """Part ``operability:NAME:SEA@UNIT``: controller ``name``'s operability at the unit the
    base scenario carries, on the settings tuned in the sea comparison ``case``."""
    changes, origin = tuned_settings(craft, case, name, mode)
    craft = operability_craft(craft, config)
    run_on = craft.with_changes(controller=changes) if changes else craft
    d, s = _run(run_on, config, name, config.operability_points)
    return {"value": {"controller": name, **s, "controller_settings": origin,
                      **context(d, run_on)}, "figures": ()}


def grid_unit(craft: Craft, mass_kg: float) -> tuple[Craft, dict]:
    """The craft with the mass-endurance front's unit of flywheel ``mass_kg`` aboard (the
    max-momentum flywheel, :func:`sizing.static.max_momentum_design`, and the unit-mass
    rule) and that unit's description."""
    from gyrostab.models.errors import ParameterError  # lazy: start-up
    from gyrostab.sizing.static import max_momentum_design  # lazy: CasADi
    from gyrostab.studies.analyses.endurance import flywheel_overrides, unit_mass_kg  # lazy

    design = max_momentum_design(float(mass_kg), craft.with_changes(gyro={"mass": mass_kg}))
    if design.status != "optimal" or design.flywheel is None:
        raise ParameterError("config.operability_masses_kg", mass_kg, "a mass the sizing "
                             "limits admit", reason=f"no flywheel: {design.status}")
    fw = design.flywheel
    gyro = {**flywheel_overrides(fw), "unit_mass": unit_mass_kg(fw["mass_kg"])}
    unit = {"mass_kg": fw["mass_kg"], "radius_m": fw["radius_m"],
            "thickness_m": fw["thickness_m"], "spin_rad_s": fw["spin_rad_s"],
            "angular_momentum_Nms": fw["angular_momentum_Nms"],
            "unit_mass_kg": fw["mass_kg"] + gyro["unit_mass"]}
    return craft.with_changes(gyro=gyro), unit


def task_mass(craft: Craft, config, mass_kg: float, names, case: Craft, mode) -> dict:
    """Part ``operability-mass:MASS:NAMES:SEA@UNIT``: controllers ``names`` with the front's
    unit of flywheel ``mass_kg`` aboard, each on the knobs tuned in sea ``sea`` at the
    recommended unit (the base's), scaled to the flywheel as the front does."""
    from gyrostab.studies.analyses.endurance import scaled_settings  # lazy: start-up

    base = craft
    craft = operability_craft(craft, config)
    sized, unit = grid_unit(craft, mass_kg)
    out = {"unit": unit, "loading": loading(sized), "controllers": {},
           "controller_settings": {}}
    for n in names:
        changes, origin = tuned_settings(base, case, n, mode)
        own = sized.with_changes(controller=scaled_settings(changes, sized)) if changes \
            else sized
        _, s = _run(own, config, n, config.operability_grid_points)
        out["controllers"][n] = s
        out["controller_settings"][n] = origin
    return {"value": out, "figures": ()}


# --------------------------------------------------------------------------- figures
def _climate_label(climate: dict) -> str:
    return f"climate {climate['name']}" + (", an estimate" if climate.get("estimate") else "")


def legs_figure(render_png, summaries: dict, d: dict, scenario: str, file: str,
                caption: str) -> dict:
    """The per-leg figure (:func:`studies.plots.operability.plot_operability_by_leg`) of the
    controllers' summaries ``summaries`` (name -> :func:`summarise`), as the report's figure
    dict with its PNG (``render_png``: :func:`studies.study.parts.render_png`)."""
    from gyrostab.studies.plots.operability import plot_operability_by_leg  # lazy: matplotlib

    mode = "route" if d["mode"] == "route" else "headings"
    key = "by_leg" if mode == "route" else "by_heading"
    shaped = {"mode": mode, "scenario": scenario, "climate": d["climate"],
              "controllers": {n: {key: s[key]} for n, s in summaries.items()}}
    return render_png(plot_operability_by_leg, shaped, file, caption,
                      title=f"{scenario}: time not operable per "
                            f"{'leg' if mode == 'route' else 'heading'} "
                            f"({_climate_label(d['climate'])})")


def mass_figure(rows: list[dict], scenario: str, climate: dict,
                target_pct: float | None = None) -> dict | None:
    """Operability against flywheel mass of every controller over the size grid's rows
    (:func:`studies.plots.operability.plot_operability`; a controller only where it ran), as
    a figure dict; None without a row that ran."""
    from gyrostab.studies.plots.operability import plot_operability  # lazy: matplotlib

    ok = [r for r in rows if r["operability_pct"]]
    if not ok:
        return None
    names = list(dict.fromkeys(n for r in ok for n in r["operability_pct"]))
    own = ok[0]["flywheel_mass_kg"]
    controllers = {}
    for n in names:
        # plot_operability draws a controller's own point at settings.flywheel_mass_kg (the
        # grid's lightest) and its by_mass points: a controller not run there is a gap (NaN)
        pts = {r["flywheel_mass_kg"]: r["operability_pct"][n] for r in ok
               if n in r["operability_pct"]}
        controllers[n] = {"operability_pct": pts.get(own, float("nan")),
                          "by_mass": {f"{m:.12g}": {"operability_pct": o}
                                      for m, o in pts.items() if m != own}}
    d = {"scenario": scenario, "mode": "route", "climate": climate,
         "settings": {"flywheel_mass_kg": own}, "controllers": controllers}
    with tempfile.TemporaryDirectory() as tmp:
        files = plot_operability(d, tmp, target_pct)
        if not files:
            return None
        data = base64.b64encode(Path(files[0]).read_bytes()).decode("ascii")
    return {"file": "operability_mass.png", "png_base64": data,
            "caption": f"{scenario}: operability against flywheel mass per controller, each "
                       f"grid flywheel's whole unit aboard ({_climate_label(climate)})"}


# --------------------------------------------------------------------------- the answers
def _status(results: dict, key: str) -> str:
    r = results.get(key)
    if r is None:
        return "not run"
    return "ok" if r["ok"] else f"failed: {r['error']}"


def _plan(config, results: dict, rec: dict) -> tuple[str | None, list[str], str | None, str]:
    """(the design sea's tag, the controllers compared there, the recommended controller,
    the unit tag) of the third phase, from the recommendation."""
    unit, ctrl = rec.get("recommended"), (rec.get("controller") or {}).get("name")
    if unit is None or ctrl is None:
        return None, [], ctrl, ""
    tag = rec["shown_tag"]
    seas = [r["value"] for k, r in results.items() if k.startswith("compare:sea-")
            and k.endswith(f"@{tag}") and r.get("ok")]
    v = design_sea_of(seas, rec.get("design_sea"))
    if v is None:
        return None, [], ctrl, tag
    return v["tag"], list(v["controllers"]), ctrl, tag


def need_answer(config, results: dict) -> dict:
    """``answers.need.operability``: the locked craft's operability over the route, with the
    criteria, the climate and the target."""
    target = float(config.operability_target_pct)
    r = results.get(NEED_KEY)
    if not (r and r["ok"]):
        return {"status": _status(results, NEED_KEY), "operability_pct": None,
                "target_pct": target}
    v = r["value"]
    if v.get("operation") is None and "operability_pct" not in v:
        return {"status": "not computed: " + v["reason"], "operability_pct": None,
                "target_pct": target}
    return {"status": "ok", "controller": "locked", "operability_pct": v["operability_pct"],
            "not_operable_pct": v["not_operable_pct"], "target_pct": target,
            "meets_target": v["operability_pct"] >= target,
            "by_criterion_pct": v["by_criterion_pct"], "only_failing_pct": v["only_failing_pct"],
            "by_leg_pct": {k: x["operability_pct"] for k, x in v["by_leg"].items()},
            "criteria": v["criteria"], "climate": v["climate"], "legs": v["legs"],
            "headings_deg": v["headings_deg"], "loading": v["loading"],
            "figure": "operability_need.png"}


def controller_answer(config, results: dict, rec: dict) -> dict:
    """``answers.controller.operability``: each compared controller's operability at the
    recommended unit, by leg; a failed part is reported failed."""
    sea, names, ctrl, tag = _plan(config, results, rec)
    if sea is None:
        return {"status": "not computed: no recommended unit and controller",
                "controllers": {}}
    out = {}
    for n in names:
        key = controller_key(n, sea, tag)
        r = results.get(key)
        if not (r and r["ok"]):
            out[n] = {"status": _status(results, key), "operability_pct": None}
            continue
        v = r["value"]
        out[n] = {"status": "ok", "operability_pct": v["operability_pct"],
                  "not_operable_pct": v["not_operable_pct"], "bounds_pct": v["bounds_pct"],
                  "route": v["route"], "by_criterion_pct": v["by_criterion_pct"],
                  "only_failing_pct": v["only_failing_pct"],
                  "by_leg_pct": {k: x["operability_pct"] for k, x in v["by_leg"].items()},
                  "time_domain": (None if v["time_domain"] is None else
                                  {k: x for k, x in v["time_domain"].items() if k != "states"}),
                  "controller_settings": v["controller_settings"], "part": key}
    return {"status": "ok", "unit_tag": tag, "recommended": ctrl, "tuned_in": sea,
            "controllers": out, "figure": "operability_legs.png"}


def _reaches(s: dict, target: float) -> bool | None:
    """Does a controller's summary reach ``target`` (percent)? None when the deciding states
    the time domain did not run leave it open (its bounds straddle the target)."""
    lo, hi = s["bounds_pct"] or [s["operability_pct"]] * 2
    return True if lo >= target else False if hi < target else None


def _grid_parts(results: dict, mass_kg: float, sea: str, tag: str) -> list[tuple[str, dict]]:
    """The size grid's parts at flywheel ``mass_kg``: (key, result) each."""
    head, tail = f"operability-mass:{mass_kg:g}:", f":{sea}@{tag}"
    return [(k, r) for k, r in results.items() if k.startswith(head) and k.endswith(tail)]


def _same_unit(a: dict, b: dict) -> bool:
    return all(abs(float(a[k]) - float(b[k])) <= 1e-9 * max(1.0, abs(float(b[k])))
               for k in ("mass_kg", "radius_m", "spin_rad_s", "unit_mass_kg"))


def size_rows(config, results: dict, rec: dict) -> tuple[list[dict], str | None]:
    """The size grid's rows, lightest flywheel first, and the recommended controller: each
    row's unit, every controller's operability there (``operability_pct``: name -> percent),
    the recommended controller's with its bounds and whether it reaches the target. The
    recommended controller's answer at the recommended unit is its controller part's when the
    grid's unit is that unit."""
    sea, names, ctrl, tag = _plan(config, results, rec)
    if sea is None:
        return [], ctrl
    target = float(config.operability_target_pct)
    at_unit = results.get(controller_key(ctrl, sea, tag))
    rows = []
    for m in sorted(grid_masses(config)):
        parts = _grid_parts(results, m, sea, tag)
        failed = [f"{k} {_status(results, k)}" for k, r in parts if not r["ok"]]
        done = [(k, r["value"]) for k, r in parts if r["ok"]]
        row = {"flywheel_mass_kg": m, "unit_mass_kg": None, "operability_pct": {},
               "controller_pct": None, "bounds_pct": None, "locked_pct": None,
               "reaches_target": None, "status": "ok", "parts": [k for k, _ in parts]}
        mine = None
        for _, v in done:
            row["flywheel_mass_kg"] = v["unit"]["mass_kg"]
            row["unit_mass_kg"] = v["unit"]["unit_mass_kg"]
            for n, x in v["controllers"].items():
                row["operability_pct"][n] = x["operability_pct"]
                if n == ctrl:
                    mine = x
            if mine is None and at_unit and at_unit["ok"] and _same_unit(
                    v["unit"], rec["recommended"]):
                mine = at_unit["value"]
                row["operability_pct"][ctrl] = mine["operability_pct"]
                row["parts"].append(controller_key(ctrl, sea, tag))
        row["recommended_unit"] = any(_same_unit(v["unit"], rec["recommended"])
                                      for _, v in done)
        row["locked_pct"] = row["operability_pct"].get("locked")
        if mine is not None:
            row.update(controller_pct=mine["operability_pct"], bounds_pct=mine["bounds_pct"],
                       reaches_target=_reaches(mine, target))
        elif failed:
            row["status"] = "failed: " + "; ".join(failed)
        elif not parts:
            row["status"] = "not run"
        else:
            row["status"] = (f"`{ctrl}` not run: heavier than a unit that reaches the target "
                             "(the lightest reaching it is the answer)")
        rows.append(row)
    if not any(r["recommended_unit"] for r in rows):
        rows.append(_unit_row(results, sea, tag, names, ctrl, rec["recommended"], target))
        rows.sort(key=lambda r: r["flywheel_mass_kg"])
    return rows, ctrl


def _unit_row(results: dict, sea: str, tag: str, names, ctrl: str, unit: dict,
              target: float) -> dict:
    """The size table's row of the recommended unit (not a grid flywheel): its controller
    parts."""
    row = {"flywheel_mass_kg": unit["mass_kg"], "unit_mass_kg": unit["unit_mass_kg"],
           "operability_pct": {}, "controller_pct": None, "bounds_pct": None,
           "locked_pct": None, "reaches_target": None, "status": "ok", "parts": [],
           "recommended_unit": True}
    for n in names:
        key = controller_key(n, sea, tag)
        r = results.get(key)
        if r and r["ok"]:
            row["operability_pct"][n] = r["value"]["operability_pct"]
            row["parts"].append(key)
            if n == ctrl:
                row.update(controller_pct=r["value"]["operability_pct"],
                           bounds_pct=r["value"]["bounds_pct"],
                           reaches_target=_reaches(r["value"], target))
        elif n == ctrl:
            row["status"] = f"{_status(results, key)} ({key})"
    row["locked_pct"] = row["operability_pct"].get("locked")
    return row


def size_answer(config, results: dict, rec: dict) -> dict:
    """``answers.size.operability``: the target, the grid, the lightest unit reaching the
    target with the recommended controller (or that none or every one does) and whether the
    locked craft already meets it."""
    target = float(config.operability_target_pct)
    rows, ctrl = size_rows(config, results, rec)
    if not rows:
        return {"status": "not computed: no recommended unit and controller",
                "target_pct": target, "rows": [], "lightest": None}
    lightest, open_below, failed_below = None, [], []
    for r in rows:
        if r["controller_pct"] is None:
            if r["status"].startswith(("failed", "not run")):
                failed_below.append(r["flywheel_mass_kg"])
            continue
        if r["reaches_target"]:
            lightest = r
            break
        if r["reaches_target"] is None:
            open_below.append(r["flywheel_mass_kg"])
    ran = [r for r in rows if r["controller_pct"] is not None]
    every = bool(ran) and len(ran) == len(rows) and all(r["reaches_target"] for r in ran)
    none = bool(ran) and len(ran) == len(rows) and not any(r["reaches_target"] for r in ran)
    lockeds = [r["locked_pct"] for r in rows if r["locked_pct"] is not None]
    locked = all(x >= target for x in lockeds) if lockeds else None
    unit = rec.get("recommended") or {}
    if lightest is None:
        statement = (f"no unit on the grid reaches {format_value(target)} % with `{ctrl}`"
                     if none else "cannot say: the grid's parts did not run" if not ran else
                     f"no unit of the grid that ran reaches {format_value(target)} % for "
                     f"certain with `{ctrl}`")
    else:
        got = f"{pct_text(lightest['controller_pct'])} %"
        if lightest.get("bounds_pct"):
            lo, hi = lightest["bounds_pct"]
            got += f", {pct_text(lo)}-{pct_text(hi)} % with the deciding states not run"
        statement = ((f"every unit on the grid reaches {format_value(target)} % with `{ctrl}`,"
                      " so the lightest does" if every else
                      f"the lightest unit on the grid reaching {format_value(target)} % with "
                      f"`{ctrl}`")
                     + f": {format_value(lightest['unit_mass_kg'])} kg (flywheel "
                     f"{format_value(lightest['flywheel_mass_kg'])} kg{lightest_label(lightest)}"
                     f"), {got}")
    if failed_below:
        statement += ("; lighter grid units did not run (" + ", ".join(
            f"{format_value(m)} kg flywheel" for m in failed_below) + "), so a lighter one "
            "may reach it too")
    if open_below:
        statement += ("; lighter units are open (the deciding states not run straddle the "
                      "target: " + ", ".join(f"{format_value(m)} kg flywheel"
                                             for m in open_below) + ")")
    if locked:
        statement += ("; the locked craft already meets the target at every unit: in this "
                      "climate the operability target does not size the gyro")
    return {"status": "ok", "target_pct": target, "controller": ctrl, "rows": rows,
            "lightest": lightest, "every_unit_reaches": every, "no_unit_reaches": none,
            "locked_meets_target": locked, "statement": statement,
            "recommended_unit_mass_kg": unit.get("unit_mass_kg"),
            "figure": "operability_mass.png"}


# --------------------------------------------------------------------------- the words
_LABELS = {"rms_roll_deg": "RMS roll", "rms_lateral_acceleration_g":
           "RMS lateral acceleration at the seat"}


def criteria_text(criteria: list[dict]) -> str:
    """The criteria as one phrase: ``RMS roll <= 2.5 deg, ...``."""
    out = []
    for c in criteria:
        if c["quantity"] == "gyro_stop_share":
            out.append(f"the gyro at its stops <= {format_value(100 * c['limit'])} % of the "
                       "time")
        else:
            out.append(f"{_LABELS.get(c['quantity'], c['name'])} <= "
                       f"{format_value(c['limit'])} {c['unit']}")
    return ", ".join(out)


def where_text(a: dict) -> str:
    """The route and climate an answer is over, the climate labelled when an estimate."""
    legs = a.get("legs") or []
    speeds = sorted({float(leg["speed_m_s"]) for leg in legs})
    clim = a["climate"]
    est = (", an estimate (wind seas from a wind climate and the sites' fetches, without ship "
           "wakes; docs/operability.md)" if clim.get("estimate") else "")
    heads = a.get("headings_deg") or []
    over = (f"over the scenario's route ({len(legs)} legs at "
            f"{', '.join(format_value(s) for s in speeds)} m/s)" if not heads else
            f"over the route's legs ({len(legs)}, at {', '.join(format_value(s) for s in speeds)}"
            f" m/s) met at the headings {', '.join(format_value(h) for h in heads)} deg "
            "(the operation's heading grid), equally likely")
    return f"{over} in the climate `{clim['name']}`{est}"


_NAMES = {"rms_roll": "the RMS roll", "rms_lateral_acceleration": "the RMS lateral "
          "acceleration", "gyro_holding": "the gyro's holding"}


def _alone(only: dict) -> str:
    """The criterion that most often fails alone, and how often (the binding one)."""
    worst = max(only, key=only.get) if only else None
    if worst is None or only[worst] <= 0:
        return ""
    return (f"; {_NAMES.get(worst, worst)} alone fails {pct_text(only[worst])} % of the time, "
            "the binding criterion")


def need_sentence(a: dict, fmt, gyro_needed_for_comfort: bool | None) -> str:
    """(a)'s operability sentence from ``answers.need.operability`` (``fmt(key, *path)``
    prints a part's number and records it)."""
    head = " **Operability:** "
    if a["status"] != "ok":
        return head + f"{a['status']}."
    text = (head + f"{where_text(a)}, the locked craft is operable "
            f"{pct_text(a['operability_pct'])} % of the time ({criteria_text(a['criteria'])}; "
            f"not operable {fmt(NEED_KEY, 'not_operable_pct')} %"
            f"{_alone(a['only_failing_pct'])}), "
            + ("above" if a["meets_target"] else "below")
            + f" the {format_value(a['target_pct'])} % target without a gyro (figure "
            "operability_need.png; at the scenario's loading).")
    if gyro_needed_for_comfort and a["meets_target"]:
        text += (" The two answers differ because their seas do: the comfort answer is in "
                 "the thesis's measured seas, the operability in the climate's wind seas, "
                 "which are shorter and most of the time lower" + (
                     " (an estimate)" if a["climate"].get("estimate") else "") + ".")
    return text


def lightest_label(row: dict) -> str:
    """``", the recommended unit"`` for the row of the recommended unit."""
    return ", the recommended unit" if row.get("recommended_unit") else ""


def size_sentence(a: dict) -> str:
    """(b)'s operability sentence from ``answers.size.operability``."""
    head = " **Operability:** "
    if a["status"] != "ok":
        return head + f"{a['status']}."
    return (head + a["statement"][0].upper() + a["statement"][1:]
            + f" (target {format_value(a['target_pct'])} % of the time, "
            "StudyConfig.operability_target_pct; the grid: the front's flywheels with their "
            "whole units, and the recommended unit; figure operability_mass.png).")


def controller_sentence(a: dict, fmt) -> str:
    """(c)'s operability sentence from ``answers.controller.operability``."""
    head = " **Operability:** "
    if a["status"] != "ok":
        return head + f"{a['status']}."
    items = []
    for n, x in sorted(a["controllers"].items(),
                       key=lambda kv: -(kv[1]["operability_pct"] or -1.0)):
        if x["status"] != "ok":
            items.append(f"`{n}` {x['status']}")
            continue
        notes = []
        if n == a["recommended"]:
            notes.append(f"recommended, not operable {fmt(x['part'], 'not_operable_pct')} %")
        td = x.get("time_domain")
        if td:
            lo, hi = x["bounds_pct"]
            notes.append(f"time domain on {td['run_points']} of {td['deciding_points']} "
                         f"deciding states, {pct_text(lo)}-{pct_text(hi)} % with the rest"
                         + (f", {td['failed_points']} run(s) failed, counted not holding"
                            if td.get("failed_points") else ""))
        items.append(f"`{n}` {pct_text(x['operability_pct'])} %"
                     + (f" ({'; '.join(notes)})" if notes else ""))
    return (head + f"at the recommended unit ({a['unit_tag'][:-2]} kg flywheel), each "
            "controller "
            "on the settings it ran in the comparison in the design sea "
            f"({a['tuned_in']}): " + "; ".join(items) + " (figure operability_legs.png).")


# --------------------------------------------------------------------------- the section
def section(config, results: dict, rec: dict, render_png) -> dict:
    """The report's operability section: the three answers' tables and their figures (the
    per-leg figure of the controllers at the recommended unit and the operability against
    flywheel mass are rendered here from the parts' values); ``rec`` the recommendation."""
    title = "Operability over the route and the wave climate"
    need = need_answer(config, results)
    ctrl = controller_answer(config, results, rec)
    size = size_answer(config, results, rec)
    figures, tables, words, done = [], [], [], {}
    r = results.get(NEED_KEY)
    if need["status"] == "ok":
        figures += list(r["figures"])
        words.append(f"Computed {where_text(need)}; criteria {criteria_text(need['criteria'])}"
                     " (" + "; ".join(f"{c['name']}: {c['source']}" for c in need["criteria"])
                     + "). Operability is the share of time every criterion holds (the calm "
                     "share included), each leg weighted by its share of the crossing.")
        tables.append(_table("Legs: the locked craft at the scenario's loading (percent of "
                             "time)", ["leg", "share", "operability_pct", "not_operable_pct"],
                             [{"leg": k, "share": x["share"], "operability_pct": x[
                                 "operability_pct"], "not_operable_pct": 100.0 - x[
                                 "operability_pct"]} for k, x in r["value"]["by_leg"].items()]))
    else:
        words.append(f"The locked craft: {need['status']}.")
    if ctrl["status"] == "ok":
        done = {n: results[x["part"]]["value"] for n, x in ctrl["controllers"].items()
                if x["status"] == "ok"}
        rows = [{"controller": n, "status": x["status"],
                 "operability_pct": x["operability_pct"],
                 "not_operable_pct": x.get("not_operable_pct"),
                 "lower_bound_pct": (x.get("bounds_pct") or [None, None])[0],
                 "upper_bound_pct": (x.get("bounds_pct") or [None, None])[1],
                 "route": x.get("route"),
                 **{f"{c}_alone_fails_pct": (x.get("only_failing_pct") or {}).get(c)
                    for c in (need.get("by_criterion_pct") or {})}}
                for n, x in ctrl["controllers"].items()]
        tables.append(_table(f"Controllers at the recommended unit ({ctrl['unit_tag'][:-2]} "
                             "kg flywheel), percent of time", list(rows[0]), rows))
        if done:
            first = next(iter(done.values()))
            figures.append(legs_figure(render_png, done, first, first["scenario"],
                                       "operability_legs.png",
                                       f"{first['scenario']}: share of time not operable "
                                       "per leg, each controller at the recommended unit "
                                       f"({ctrl['unit_tag'][:-2]} kg "
                                       "flywheel; "
                                       f"{_climate_label(first['climate'])})"))
        words.append("The linear laws and the locked gyro go by the spectral response over "
                     "every sea state; the NMPC and the brake by stationary time-domain runs "
                     f"on the deciding sea states (near a criterion's limit), at most "
                     f"{config.operability_points} per controller, the likeliest first; the "
                     "deciding states not run keep the linearised law's verdict and give the "
                     "bounds (counted failing, counted holding).")
    else:
        words.append(f"The controllers: {ctrl['status']}.")
    if size["status"] == "ok":
        name = next((v["scenario"] for v in done.values()), None) or (
            (r or {}).get("value") or {}).get("scenario", "")
        fig = mass_figure(size["rows"], name, need.get("climate") or {"name": "-"},
                          size["target_pct"])
        if fig is not None:
            figures.append(fig)
        cols = sorted({n for row in size["rows"] for n in row["operability_pct"]})
        rows = [{"flywheel_mass_kg": row["flywheel_mass_kg"],
                 "unit_mass_kg": row["unit_mass_kg"],
                 **{f"{n}_pct": row["operability_pct"].get(n) for n in cols},
                 "lower_bound_pct": (row["bounds_pct"] or [None, None])[0],
                 "reaches_target": row["reaches_target"], "status": row["status"]}
                for row in size["rows"]]
        tables.append(_table(f"Size grid: operability per flywheel (percent of time; target "
                             f"{format_value(size['target_pct'])} % with `{size['controller']}`"
                             ")", list(rows[0]), rows))
        words.append(f"Size: {size['statement']}. A unit reaches the target only when its "
                     "lower bound does; the heavier flywheels run the time-domain controller "
                     "only when no lighter one reaches it. The grid's flywheels are the "
                     "mass-endurance front's max-momentum designs, each with its whole unit "
                     "aboard (displacement and KG).")
    else:
        words.append(f"Size: {size['status']}.")
    return {"id": "operability", "title": title, "text": " ".join(words), "tables": tables,
            "figures": figures, "error": None,
            "data": {"need": need, "controller": ctrl, "size": size}}


def _table(title, columns, rows) -> dict:
    return {"title": title, "columns": list(columns), "headers": list(columns),
            "rows": list(rows)}

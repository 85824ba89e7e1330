"""The study's answers as data: each unit tried, the recommendation, the damping sensitivity and
``study.json``'s ``answers`` (docs/study.md#the-answers). From part results alone (no physics);
the rule is :mod:`studies.study.recommend`'s.
"""
from __future__ import annotations

from gyrostab.studies.study import operability
from gyrostab.studies.study.parts import at_unit, damping_keys, sea_compare_keys, sea_tag
from gyrostab.studies.study.recommend import (
    candidates,
    judge_unit,
    unit_tag,
)

#: The key of the recommendation among the study's results (computed, not a part).
RECOMMENDATION = "recommendation"


def _ok(results: dict, key: str) -> bool:
    r = results.get(key)
    return bool(r and r["ok"])


def sea_values(config, results: dict, tag: str) -> list[dict]:
    """The seas' comparison values at the unit of ``tag`` (the parts that ran)."""
    keys = [at_unit(k, tag) for k in sea_compare_keys(config)]
    return [results[k]["value"] for k in keys if _ok(results, k)]


def shown_compare_keys(config, results: dict) -> list[str]:
    """The comparison parts the report shows: the thesis presets and the seas at the
    recommended unit (or, when none was recommended, the heaviest unit tried)."""
    rec = (results.get(RECOMMENDATION) or {}).get("value") or {}
    tag = rec.get("shown_tag")
    seas = [at_unit(k, tag) for k in sea_compare_keys(config)] if tag else []
    return [f"compare:{n}" for n in config.disturbed_presets] + seas


def judge_step(config, results: dict, unit: dict, limit_deg: float) -> dict:
    """One unit tried: (i) at its loading (recorded; no gyro fixes it), (ii) and (iii) from the
    seas' comparisons at it (:func:`studies.study.recommend.judge_unit`)."""
    tag = unit_tag(unit)
    keys = [at_unit(k, tag) for k in sea_compare_keys(config)]
    crit_key = at_unit("unit-stability", tag)
    crit = results[crit_key]["value"] if _ok(results, crit_key) else None
    step = {"candidate": unit["candidate"], "tag": tag, "mass_kg": unit["mass_kg"],
            "unit_mass_kg": unit["unit_mass_kg"],
            "criteria_pass": None if crit is None else crit["passes"],
            "required_kg_reduction_m": None if crit is None else crit["required_kg_reduction_m"]}
    failed = [k for k in keys if not _ok(results, k)]
    if failed:
        return {**step, "passes": False, "controller": None, "design_sea": None,
                "reason": "part(s) did not run: " + ", ".join(failed)}
    v = judge_unit(sea_values(config, results, tag), limit_deg)
    return {**step, "passes": v["passes"], "controller": v["controller"],
            "design_sea": v["design_sea"], "reason": v["reason"],
            "verdicts": v["verdicts"]}


def _candidate_rows(config, results: dict, steps: list[dict], chosen: dict | None) -> list[dict]:
    """Every candidate and unit tried, with why it was or was not chosen."""
    tried = {s["tag"]: s for s in steps}
    units = {unit_tag(u): u for u in candidates(config, results)}
    for s in steps:
        units.setdefault(s["tag"], {"candidate": s["candidate"], "mass_kg": s["mass_kg"],
                                    "unit_mass_kg": s["unit_mass_kg"]})
    rows = []
    for tag, u in sorted(units.items(), key=lambda kv: kv[1]["unit_mass_kg"]):
        s = tried.get(tag)
        if chosen is not None and tag == unit_tag(chosen):
            why = "recommended: the lightest unit tried that meets the comfort criterion and holds"
        elif s is not None:
            why = f"tried, not chosen: {s['reason']}"
        elif chosen is not None and u["unit_mass_kg"] > chosen["unit_mass_kg"]:
            why = "heavier than the recommended unit"
        else:
            why = "not tried (beyond the study's unit_steps)"
        name = u["candidate"] + ("".join(f" = {a}" for a in u.get("also", [])))
        rows.append({"candidate": name, "flywheel_mass_kg": u["mass_kg"],
                     "unit_mass_kg": u["unit_mass_kg"],
                     "angular_momentum_Nms": u.get("angular_momentum_Nms"),
                     "spin_loss_W": u.get("spin_loss_W"), "source": u.get("source"),
                     "reason": why})
    return rows


def damping_sensitivity(config, results: dict, chosen: dict | None, controller: str | None,
                        limit_deg: float) -> dict | None:
    """Per damping scale (half, the default, double) and sea: the locked roll (spectral, and
    the time domain's where it ran), the recommended controller's roll std and whether it
    meets the comfort limit and holds; per scale whether the unit still does everywhere."""
    if chosen is None or controller is None:
        return None
    tag = unit_tag(chosen)
    by_scale: dict = {}
    for key in damping_keys(config, tag, controller):
        if not _ok(results, key):
            continue
        v = results[key]["value"]
        scale = v["scale"]
        base_key = at_unit(f"compare:{v['tag']}", tag)
        if scale == 1.0 and _ok(results, base_key):
            td = results[base_key]["value"]["controllers"]
        else:
            td = v.get("time_domain") or {}
        ctrl = td.get(controller) or {}
        locked = td.get("locked") or {}
        std = ctrl.get("roll_std_deg")
        held = bool(ctrl.get("held")) and ctrl.get("lost_at_s") is None if ctrl else None
        row = {"sea": v["title"], "damping_ratio": v.get("damping_ratio"),
               "locked_rms_roll_spectral_deg": v["spectral"]["locked"]["rms_roll_deg"],
               "locked_roll_std_deg": locked.get("roll_std_deg"),
               "controller_roll_std_deg": std,
               "controller_roll_std_ci95_deg": ctrl.get("roll_std_ci95_deg"),
               "held": held, "meets_comfort": (None if std is None else
                                               bool(held) and std <= limit_deg)}
        by_scale.setdefault(f"{scale:g}", {"scale": scale, "seas": []})["seas"].append(row)
    for entry in by_scale.values():
        flags = [r["meets_comfort"] for r in entry["seas"]]
        entry["unit_meets_comfort_and_holds"] = (all(flags) if flags and None not in flags
                                                 else None)
    half = by_scale.get("0.5")
    if half is None or half["unit_meets_comfort_and_holds"] is None:
        lightest_half = None
    elif half["unit_meets_comfort_and_holds"]:
        lighter = [u for u in candidates(config, results)
                   if u["unit_mass_kg"] < chosen["unit_mass_kg"]]
        lightest_half = ("the recommended unit (no lighter candidate)" if not lighter else
                         "the recommended unit (the lighter units failed at the default "
                         "damping and are not rerun at half: assumed to fail there too)")
    else:
        lightest_half = ("heavier than the recommended unit: it fails at half the damping "
                         "(the heavier units were not run at half damping)")
    return {"controller": controller, "unit_tag": tag, "comfort_rms_roll_deg": limit_deg,
            "scales": [by_scale[k] for k in sorted(by_scale, key=float)],
            "lightest_unit_at_half_damping": lightest_half,
            "method": ("the locked roll from the spectral route (gyrostab rao) at each scale and "
                       "the recommended controller's from stationary time-domain runs on the "
                       "same seeds, with the settings tuned at the default damping")}


def recommendation(config, results: dict, steps: list[dict], chosen: dict | None,
                   limit_deg: float, source: str) -> dict:
    """The recommendation's record: the comfort criterion, each unit tried, the candidates'
    table, the recommended unit and controller, (i) at it and the damping sensitivity."""
    last = steps[-1] if steps else None
    pick = next((s for s in steps if chosen is not None and s["tag"] == unit_tag(chosen)), None)
    controller = (pick or {}).get("controller") or {}
    shown = pick or last
    return {
        "comfort": {"rms_roll_deg": limit_deg, "source": source,
                    "statistic": "the roll's RMS about its mean (its standard deviation) over "
                                 "stationary records, pooled over the sea realisations"},
        "steps": [{k: v for k, v in s.items() if k != "verdicts"} for s in steps],
        "candidates": _candidate_rows(config, results, steps, chosen),
        "recommended": chosen,
        "shown_tag": None if shown is None else shown["tag"],
        "controller": controller,
        "criteria_pass": None if pick is None else pick["criteria_pass"],
        "required_kg_reduction_m": None if pick is None else pick["required_kg_reduction_m"],
        "design_sea": None if shown is None else shown.get("design_sea"),
        "damping_sensitivity": damping_sensitivity(config, results, chosen,
                                                   controller.get("name"), limit_deg),
    }


def answers(config, results: dict) -> dict:
    """``study.json``'s ``answers``: ``need`` (a), ``size.recommended`` (b; the ``size --json``
    flywheel keys with ``unit_mass_kg``, ``spin_loss_W`` and ``spin_up_s``),
    ``controller.recommended`` (c), each with its ``operability``
    (:mod:`studies.study.operability`), and ``damping_sensitivity``."""
    rec = results[RECOMMENDATION]["value"]
    crit = config.stability_criteria
    need: dict = {"criteria_set": crit, "comfort": rec["comfort"]}
    if _ok(results, "stability"):
        c = results["stability"]["value"]["criteria"][crit]
        need.update(hull_passes_alone=c["passes"],
                    required_gz_added_m=c["required_gz_added_m"],
                    required_kg_reduction_m=c.get("required_kg_reduction_m"))
    tag = rec["shown_tag"]
    locked = {}
    for v in sea_values(config, results, tag) if tag else []:
        m = v["controllers"].get("locked")
        if m:
            locked[v["title"]] = {"roll_std_deg": m["roll_std_deg"],
                                  "roll_std_ci95_deg": m.get("roll_std_ci95_deg")}
    need["locked_roll_std_deg"] = locked
    need["gyro_needed_for_comfort"] = (any(x["roll_std_deg"] > rec["comfort"]["rms_roll_deg"]
                                           for x in locked.values()) if locked else None)
    if _ok(results, "sizing"):
        st = results["sizing"]["value"]["static"]
        need["static_lever_credit"] = {
            "method": "the thesis's: the sized gyro credited as a constant righting lever "
                      "(replication only; IS Code A 2.1.3 does not allow it)",
            "gz_added_m": st.get("gz_added_m"), "criteria_pass": st.get("criteria_pass")}
    need["operability"] = operability.need_answer(config, results)
    unit = rec["recommended"]
    ctrl = rec["controller"] or {}
    return {"need": need,
            "size": {"recommended": unit, "criteria_pass_with_unit": rec["criteria_pass"],
                     "candidates": rec["candidates"],
                     "operability": operability.size_answer(config, results, rec)},
            "controller": {"recommended": ctrl.get("name"), "best": ctrl.get("best"),
                           "indistinguishable": ctrl.get("indistinguishable"),
                           "rule": ctrl.get("rule"),
                           "operability": operability.controller_answer(config, results, rec)},
            "damping_sensitivity": rec["damping_sensitivity"]}


__all__ = ["RECOMMENDATION", "answers", "damping_sensitivity", "judge_step", "recommendation",
           "sea_tag", "sea_values"]

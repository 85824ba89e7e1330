"""The study report's opening summary: the three answers, every failed check, the loadings.

Built from the part results alone (no physics), like the sections of :mod:`studies.study.sections`:

- (a) does this hull need a gyro: the criteria without it (part ``stability``) and with the
  statically sized gyro's lever (part ``sizing``), and the roll in the study's seas with the
  gyro locked against the roll limit (the ``locked`` runs of the ``compare:sea-*`` parts);
- (b) how small can the flywheel be: the lightest flywheel that meets the criteria with the
  stroke of the scenario's sea (``sizing.by_sea``) and the lightest mass of the mass-endurance
  front whose run held in the design sea (parts ``endurance:MASS``), the larger of the two, what
  binds, its power and spin-up time, and the sizing in each sea;
- (c) which controller: the comparison over the study's seas (roll std, precession margin,
  motor energy), with the disturbance each controller knew, read from the results (names,
  descriptions), so that any controller a comparison holds is ranked the same way.

Each of (a), (b) and (c) closes with its operability sentence (:mod:`studies.study.operability`):
the locked craft's share of time operable over the scenario's route, the lightest unit reaching
the target with the recommended controller, each controller's at the recommended unit.

(b) and (c) say how the controllers were set: tuned (the objective, each family's budget, the
sea realisations and where the tuning came from, read from the parts' ``tuning`` records),
the scenario's own or the user's settings; and that a preview NMPC, where one is shown, is an
upper bound that assumes a perfect wave forecast.

Every number the text prints is recorded with its path into ``study.json``'s ``results``
(``data["numbers"]``: ``{"path": [part, key, ...], "value"}``), so a test can check the text
against the JSON. A missing or failed part makes its answer say ``not run`` or ``failed: reason``.
"""
from __future__ import annotations

from gyrostab.studies.output import format_value
from gyrostab.studies.study import operability
from gyrostab.studies.study.answers import RECOMMENDATION, shown_compare_keys
from gyrostab.studies.study.parts import (
    endurance_key,
    plan_keys,
    stability_presets,
)

#: A held run whose mean roll is at least this (deg) is noted as a steady heel.
STEADY_HEEL_DEG = 5.0
TITLE = "Summary: the answers"


class _Numbers:
    """Reads part values by path and records each number it hands out (for ``data``)."""

    def __init__(self, results: dict):
        self.results, self.used = results, []

    def ok(self, key: str) -> bool:
        r = self.results.get(key)
        return bool(r and r["ok"])

    def get(self, key: str, *path):
        value = self.results[key]["value"]
        for p in path:
            value = value[p]
        self.used.append({"path": [key, *path], "value": value})
        return value

    def fmt(self, key: str, *path) -> str:
        return format_value(self.get(key, *path))


def _status(results: dict, key: str) -> str:
    r = results.get(key)
    if r is None:
        return "not run"
    return "ok" if r["ok"] else f"failed: {r['error']}"


def interval_text(ci) -> str | None:
    """A 95 % interval [lo, hi] (deg) as ``"lo-hi"`` in the tables' number format."""
    return None if not ci else f"{format_value(ci[0])}-{format_value(ci[1])}"


def _table(title, columns, rows) -> dict:
    return {"title": title, "columns": list(columns), "headers": list(columns),
            "rows": list(rows)}


def _sea_keys(config, results: dict) -> list[str]:
    """The comparison parts in the study's seas (the Stockholm sites) at the recommended unit;
    the thesis presets when the study has no sea."""
    keys = shown_compare_keys(config, results)
    seas = [k for k in keys if k.startswith("compare:sea-")]
    return seas or keys


# --------------------------------------------------------------------------- failed checks
def failed_checks(config, results: dict) -> list[dict]:
    """Every check that failed: parts not run or failed, the co-design's simulated check,
    lost or diverged runs, criteria not met, NMPC stability rows that did not hold, and the
    replication's disagreements (``{"check", "detail"}`` each)."""
    keys = list(plan_keys(config)) + sorted(k for k in results if "@" in k)
    out = [{"check": f"part {key}", "detail": _status(results, key)}
           for key in keys if _status(results, key) != "ok"]
    n = _Numbers(results)
    for checker in _CHECKERS:
        out.extend(checker(config, results, n))
    return out


def _failed_codesign(config, results: dict, n: _Numbers) -> list[dict]:
    """The co-design's simulated check and its flywheel's criteria with the static lever."""
    if not n.ok("codesign"):
        return []
    out = []
    v = results["codesign"]["value"]
    if not v.get("verified"):
        out.append({"check": "co-design", "detail": "FAILED its simulated check: "
                    + str(v.get("reason"))})
    return out


def _failed_comparisons(config, results: dict, n: _Numbers) -> list[dict]:
    """Comparison runs that lost their gyro or diverged."""
    out = []
    for key in shown_compare_keys(config, results):
        if not n.ok(key):
            continue
        for name, m in results[key]["value"]["controllers"].items():
            if m.get("diverged"):
                out.append({"check": f"{key} {name}", "detail": "the numbers diverged"})
    return out


def _failed_stability(config, results: dict, n: _Numbers) -> list[dict]:
    """Criteria sets the bare hull fails."""
    if not n.ok("stability"):
        return []
    out = []
    for name, c in results["stability"]["value"]["criteria"].items():
        if not c["passes"]:
            bad = ", ".join(r["name"] for r in c["criteria"] if not r["pass"])
            out.append({"check": f"criteria {name} without the gyro",
                        "detail": f"fails {bad or c.get('reason')}"})
    return out


def _failed_sizing(config, results: dict, n: _Numbers) -> list[dict]:
    """The static sizing's status and criteria, criteria met only beyond flooding, and the
    per-sea sizings that did not solve."""
    if not n.ok("sizing"):
        return []
    out = []
    st = results["sizing"]["value"]["static"]
    if st["status"] != "optimal":
        out.append({"check": "static sizing", "detail": f"status {st['status']}, criteria "
                    f"with the gyro pass: {format_value(st.get('criteria_pass'))}"})
    for row in results["sizing"]["value"].get("by_sea", []):
        if row["status"] != "optimal":
            out.append({"check": f"sizing in the {row['sea']} sea",
                        "detail": f"status {row['status']}"})
    return out


def _failed_endurance(config, results: dict, n: _Numbers) -> list[dict]:
    """Endurance runs whose numbers diverged."""
    out = []
    for m in config.endurance_masses_kg:
        r = results.get(endurance_key(m))
        if not (r and r["ok"]):
            continue
        for c in config.endurance_controllers:
            if r["value"]["row"].get(f"{c}.diverged_at_s") is not None:
                out.append({"check": f"endurance {m:g} kg {c}",
                            "detail": "the numbers diverged"})
    return out


def _failed_nmpc_stability(config, results: dict, n: _Numbers) -> list[dict]:
    """NMPC stability runs that stopped early, had QP failures or fell back."""
    out = []
    for preset in stability_presets(config):
        key = f"nmpc-stability:{preset}"
        if not n.ok(key):
            continue
        row = results[key]["value"]
        if row["stop_reason"] != "duration" or row["solver_failures"] or row["fallbacks"]:
            out.append({"check": f"NMPC stability {preset}", "detail": (
                f"stop {row['stop_reason']}, {row['solver_failures']} QP failure(s), "
                f"{row['fallbacks']} fallback(s)")})
    return out


def _failed_replication(config, results: dict, n: _Numbers) -> list[dict]:
    """Replication sections with quantities that disagree with the thesis."""
    out = []
    for section in config.replication_sections:
        key = f"replication:{section}"
        if not n.ok(key):
            continue
        rows = results[key]["value"]["rows"]
        bad = [r for r in rows if not r["agrees"]]
        if bad:
            out.append({"check": f"replication {section}",
                        "detail": f"{len(bad)} of {len(rows)} quantities disagree with the "
                                  "thesis"})
    return out


#: The tool's own checks (a failed part, an unverified co-design, diverged numbers, a sizing
#: that did not solve, an NMPC that stopped or fell back). The hull failing its criteria alone
#: is answer (a), a lost gyro is a result in the tables, the replication's differences are in
#: the replication section: none of them is a failed check.
_CHECKERS = (_failed_codesign, _failed_comparisons, _failed_sizing, _failed_endurance,
             _failed_nmpc_stability)


# --------------------------------------------------------------------------- tuning
def tuning_note(config, results: dict, n: _Numbers, keys, where: str) -> str:
    """How the controllers of parts ``keys`` were set, in one sentence: tuned (objective, each
    family's budget and realisations, the origin) from the parts' ``tuning`` records, or the
    scenario's own settings (``config.compare_settings = "default"``). ``where``: the phrase
    naming where they were tuned."""
    if config.compare_settings == "default":
        return ("The controllers ran the scenario's own settings, untuned (`--untuned`: "
                "compare_settings = \"default\").")
    seen, objectives, origins, seeds = {}, set(), set(), set()
    for key in keys:
        if not n.ok(key):
            continue
        for name, t in (results[key]["value"].get("tuning") or {}).items():
            if name not in seen:
                seen[name] = key
                objectives.add(t["objective"])
                origins.add(t["origin"])
                seeds.update(t["seeds"])
    if not seen:
        return ("No controller ran tuned settings (none had a tuning"
                + (" in the cache or the shipped data" if config.compare_settings == "cached"
                   else "") + ", or the scenario set their knobs itself).")
    budgets = ", ".join(f"`{name}` {n.fmt(key, 'tuning', name, 'budget')}"
                        for name, key in seen.items())
    where_from = {"shipped": "the tuned settings shipped with gyrostab", "cache": "the cache",
                  "tuned": "tuned during the study"}
    return (f"The controllers ran tuned settings, {where} (objective "
            f"{', '.join(sorted(objectives))}: the least roll standard deviation about the mean "
            "within the limits every controller shares, precession angle and rate and motor "
            f"torque; evaluations per family: {budgets}; sea realisations, wave seeds "
            f"{', '.join(str(x) for x in sorted(seeds))}; from "
            f"{' and '.join(where_from.get(o, o) for o in sorted(origins))}; "
            "docs/controllers.md#tuning).")


# --------------------------------------------------------------------------- (a)
def _rec(results: dict) -> dict:
    return (results.get(RECOMMENDATION) or {}).get("value") or {}


def _comfort(results: dict, n: _Numbers) -> tuple[float, str]:
    limit = n.get(RECOMMENDATION, "comfort", "rms_roll_deg")
    return limit, _rec(results)["comfort"]["source"]


def _damping_line(results: dict, what: str) -> str:
    """How answer ``what`` ("locked", "unit", "controller") moves with the roll damping."""
    ds = _rec(results).get("damping_sensitivity")
    if not ds:
        return " Damping sensitivity: not computed (no recommended unit and controller)."
    parts = []
    for entry in ds["scales"]:
        seas = entry["seas"]
        if what == "locked":
            vals = ", ".join(format_value(r["locked_rms_roll_spectral_deg"]) for r in seas)
            parts.append(f"x{entry['scale']:g} {vals} deg")
        elif what == "controller":
            vals = ", ".join(format_value(r["controller_roll_std_deg"]) for r in seas)
            parts.append(f"x{entry['scale']:g} {vals} deg")
        else:
            parts.append(f"x{entry['scale']:g} "
                         + {True: "meets comfort and holds", False: "fails",
                            None: "not known"}[entry["unit_meets_comfort_and_holds"]])
    label = {"locked": "the locked RMS roll (spectral) at damping",
             "controller": f"`{ds['controller']}`'s roll std at damping",
             "unit": "the unit at damping"}[what]
    out = f" Damping sensitivity ({label} " + "; ".join(parts) + ", section damping)."
    if what == "unit" and ds.get("lightest_unit_at_half_damping"):
        out = out[:-1] + f"; the lightest unit at half damping: " \
                         f"{ds['lightest_unit_at_half_damping']}."
    return out


def answer_need(config, results: dict, n: _Numbers) -> tuple[str, list[dict]]:
    """(a): the hull's own criteria with the device failed, and the locked craft's roll in the
    seas against the comfort criterion."""
    crit = config.stability_criteria
    head = "**(a) Does this hull need a gyro?** "
    tables: list[dict] = []
    if not n.ok("stability"):
        return head + f"Cannot say: the stability part {_status(results, 'stability')}.", tables
    c = results["stability"]["value"]["criteria"]
    limit, source = _comfort(results, n)
    safety = (f"**Safety:** at {n.fmt('stability', 'summary', 'displacement_kg')} kg the hull "
              f"on its own (the device failed, IS Code 2008 A 2.1.3: a stabiliser is not "
              f"credited in the intact criteria) ")
    if c[crit]["passes"]:
        safety += f"meets {crit}."
    else:
        bad = [r for r in c[crit]["criteria"] if not r["pass"]]
        safety += (f"fails {crit}: " + ", ".join(
            f"{r['name']} {format_value(r['value'])} against {format_value(r['required'])} "
            f"{r['unit']}" for r in bad) + ". A gyro does not fix a static stability failure;")
        lever = c[crit].get("required_gz_added_m")
        dkg = c[crit].get("required_kg_reduction_m")
        if dkg is not None:
            dkg_text = n.fmt("stability", "criteria", crit, "required_kg_reduction_m")
            safety += (f" lowering KG by {dkg_text} m would (GZ + dKG sin(phi), GM0 + dKG at "
                       "the same displacement)")
        if lever is not None:
            safety += (f", as would a constant added righting lever of "
                       f"{n.fmt('stability', 'criteria', crit, 'required_gz_added_m')} m")
        safety += "."
    others = ", ".join(f"{k} {'passes' if v['passes'] else 'fails'}" for k, v in c.items()
                       if k != crit)
    if others:
        safety += f" The other sets: {others} (figure stability_gz.png)."
    rows, over, seas_text = [], [], []
    for key in _sea_keys(config, results):
        if not n.ok(key) or "locked" not in results[key]["value"]["controllers"]:
            seas_text.append(f"{key}: {_status(results, key)}")
            continue
        v = results[key]["value"]
        std = n.get(key, "controllers", "locked", "roll_std_deg")
        ci = v["controllers"]["locked"].get("roll_std_ci95_deg")
        if std > limit:
            over.append(v["title"])
        rows.append({"sea": v["title"], "locked roll_std_deg": std,
                     "roll_std_ci95_deg": interval_text(ci),
                     "comfort_rms_roll_deg": limit, "meets_comfort": std <= limit,
                     "figure": f"compare_{v['tag']}.png"})
        seas_text.append(f"{v['title']} {format_value(std)} deg (figure compare_{v['tag']}.png)")
    if rows:
        tables.append(_table("(a) Roll with the gyro locked in the study's seas, against the "
                             "comfort criterion", list(rows[0]), rows))
    if not rows:
        verdict = "For comfort: cannot say (the seas' comparisons did not run). "
    elif over:
        verdict = (f"Yes, for comfort: locked, the craft rolls more than {format_value(limit)} "
                   f"deg RMS in {', '.join(over)}. ")
    else:
        verdict = (f"No: locked, the craft stays within {format_value(limit)} deg RMS roll in "
                   "every sea. ")
    comfort = ("**Comfort:** the locked craft's roll std (stationary records): "
               + "; ".join(seas_text) + f", against {format_value(limit)} deg RMS ({source}).")
    credit = ""
    if n.ok("sizing") and results["sizing"]["value"]["static"]["status"] == "optimal":
        credit = (" The thesis's method, crediting the sized gyro as a static righting lever "
                  f"({n.fmt('sizing', 'static', 'gz_added_m')} m), is kept for the replication "
                  "only (section sizing).")
    needed = bool(over) if rows else None
    oper = operability.need_sentence(operability.need_answer(config, results), n.fmt, needed)
    return (head + verdict + comfort + _damping_line(results, "locked") + oper + " " + safety
            + credit, tables)


# --------------------------------------------------------------------------- (b)
def answer_size(config, results: dict, n: _Numbers) -> tuple[str, list[dict]]:
    """(b): the recommended whole unit, the rule, and the candidates with why each was not
    chosen."""
    head = "**(b) Which unit?** "
    rec = _rec(results)
    tables = []
    if rec.get("candidates"):
        tables.append(_table("(b) Candidate units, lightest first, and why each was or was not "
                             "chosen", ["candidate", "flywheel_mass_kg", "unit_mass_kg",
                                        "angular_momentum_Nms", "spin_loss_W", "source",
                                        "reason"], rec["candidates"]))
    unit = rec.get("recommended")
    limit, _ = _comfort(results, n)
    if unit is None:
        steps = rec.get("steps") or []
        tried = "; ".join(f"{format_value(s['unit_mass_kg'])} kg: {s['reason']}" for s in steps)
        if not config.sites:
            return (head + "Not run: the study's configuration has no sea, so no unit can be "
                    "judged on comfort and holding.", tables)
        return (head + ("No unit tried meets the comfort criterion and holds in every sea "
                        f"({tried or 'no candidate was found'})."), tables)
    m = lambda *k: n.fmt(RECOMMENDATION, "recommended", *k)  # noqa: E731
    text = (f"A {m('unit_mass_kg')} kg unit: a {m('mass_kg')} kg steel flywheel of radius "
            f"{m('radius_m')} m at {m('spin_rpm')} rpm ({m('angular_momentum_Nms')} N m s, the "
            f"{unit['candidate']} candidate), {m('spin_loss_W')} W spin-loss power, spin-up "
            f"{m('spin_up_s')} s. It is the lightest unit tried that meets RMS roll <= "
            f"{format_value(limit)} deg in every sea and holds in every sea, the design sea "
            f"({rec.get('design_sea')}) among them, with the recommended controller (figure "
            "endurance_front.png for the front, the comparisons' figures for the seas)")
    steps = rec.get("steps") or []
    if len(steps) > 1:
        text += ("; lighter units failed: " + "; ".join(
            f"{format_value(s['unit_mass_kg'])} kg ({s['reason']})" for s in steps[:-1]))
    text += "."
    if rec.get("criteria_pass") is False:
        text += (f" With it aboard the hull still fails {config.stability_criteria} on its own "
                 f"(a lower KG by {n.fmt(RECOMMENDATION, 'required_kg_reduction_m')} m would "
                 "pass): the recommendation stands only once the hull is made to pass.")
    elif rec.get("criteria_pass"):
        text += f" With it aboard the hull meets {config.stability_criteria} on its own."
    oper = operability.size_sentence(operability.size_answer(config, results, rec))
    return head + text + _damping_line(results, "unit") + oper, tables


# --------------------------------------------------------------------------- (c)
def _knowledge(v: dict, name: str, m: dict) -> tuple[str | None, str | None]:
    """(description, disturbance known) of controller ``name`` of a comparison value: the
    metrics' own when they carry them, else the part's ``controller_info``."""
    info = (v.get("controller_info") or {}).get(name, {})
    desc = m.get("description") or m.get("label") or info.get("description")
    return desc, m.get("disturbance") or info.get("disturbance")


def answer_controller(config, results: dict, n: _Numbers) -> tuple[str, list[dict]]:
    """(c): the controllers ranked over the study's seas."""
    head = "**(c) Which controller?** "
    keys = _sea_keys(config, results)
    if not keys:
        return head + "Not run: the study's configuration has no comparison.", []
    done = [k for k in keys if n.ok(k)]
    if not done:
        return head + "Cannot say: " + "; ".join(f"{k} {_status(results, k)}"
                                                 for k in keys) + ".", []
    rows, agg = [], {}
    for key in done:
        v = results[key]["value"]
        bound = v["precession_bound_deg"]
        for name, m in v["controllers"].items():
            desc, known = _knowledge(v, name, m)
            held = bool(m.get("held")) and m.get("lost_at_s") is None
            peak = m.get("max_abs_precession_deg")  # None: lost before the window
            margin = None if peak is None else bound - peak
            rows.append({"sea": v["title"], "controller": name,
                         "settings": m.get("settings"), "held": held,
                         "roll_std_deg": m["roll_std_deg"],
                         "roll_std_ci95_deg": interval_text(m.get("roll_std_ci95_deg")),
                         "realisations": len(m.get("realisations") or []) or None,
                         "roll_reduction_pct": m.get("roll_reduction_pct"),
                         "mean_roll_deg": m["mean_roll_deg"],
                         "max_abs_precession_deg": m["max_abs_precession_deg"],
                         "precession_margin_deg": margin, "motor_energy_J": m["motor_energy_J"],
                         "disturbance": known, "figure": f"compare_{v['tag']}.png"})
            a = agg.setdefault(name, {"desc": desc, "known": known, "held": True, "std": [],
                                      "margin": [], "energy": [], "paths": []})
            a["held"] &= held
            a["std"].append(m["roll_std_deg"])
            a["margin"].append(margin)
            a["energy"].append(m["motor_energy_J"])
            a["paths"].append(key)
    table = _table("(c) Controllers over the study's seas (precession margin = bound - peak)",
                   ["sea", "controller", "settings", "held", "roll_std_deg",
                    "roll_std_ci95_deg", "realisations", "roll_reduction_pct", "mean_roll_deg",
                    "max_abs_precession_deg", "precession_margin_deg", "motor_energy_J",
                    "disturbance", "figure"], rows)
    ranked = sorted((name for name, a in agg.items() if a["held"] and name != "locked"),
                    key=lambda name: sum(agg[name]["std"]) / len(agg[name]["std"]))
    figs = ", ".join(f"compare_{results[k]['value']['tag']}.png" for k in done)
    seas = ", ".join(results[k]["value"]["title"] for k in done)

    def describe(name):
        a = agg[name]
        return (f"`{name}` ({a['desc'] or 'no description in the results'}): roll std "
                + ", ".join(format_value(s) for s in a["std"]) + " deg, precession margin "
                + ", ".join(format_value(s) for s in a["margin"]) + " deg, motor energy "
                + ", ".join(format_value(s) for s in a["energy"]) + " J")

    choice = _rec(results).get("controller") or {}
    if choice.get("name") in agg:
        ranked = [choice["name"]] + [c for c in ranked if c != choice["name"]]
    if not ranked:
        text = (f"None of the controllers held the gyro in every sea ({seas}); see the table "
                f"and figures {figs}.")
    else:
        best = ranked[0]
        text = f"In {seas}: {describe(best)} (figures {figs})."
        if choice.get("name") == best:
            limit, _ = _comfort(results, n)
            text = (f"`{best}` is recommended: {choice['rule']} (comfort: RMS roll <= "
                    f"{format_value(limit)} deg)."
                    + (f" `{choice['best']}` has the least roll std but its interval overlaps "
                       f"`{best}`'s in every sea: not distinguishable, the simpler recommended."
                       if choice.get("best") != best else "")
                    + f" {text}" + _damping_line(results, "controller"))
        else:
            text = ("No controller meets the comfort criterion and holds at the unit shown; "
                    "the least roll std that held: " + text)
        if agg[best]["known"] == "preview":
            text += (" It was given the wave and wind over its horizon (`disturbance = "
                     "\"preview\"`): a perfect forecast, so its result is an upper bound, not "
                     "what a boat without a wave forecast gets.")
            practical = next((c for c in ranked if agg[c]["known"] not in ("preview", None)),
                             None)
            if practical:
                text += f" Without a forecast the best is {describe(practical)}."
            else:
                text += " No controller without a forecast held in every sea."
        elif agg[best]["known"] is None:
            text += " The results do not say which disturbance it knew."
        else:
            text += f" It needs no wave forecast (disturbance knowledge: {agg[best]['known']})."
        lost = [c for c, a in agg.items() if not a["held"] and c != "locked"]
        if lost:
            text += " Lost or over a limit in some sea: " + ", ".join(lost) + "."
    previews = [c for c, a in agg.items() if a["known"] == "preview"
                and not (ranked and c == ranked[0])]
    if previews:
        text += (" " + ", ".join(f"`{c}`" for c in previews) + " knew the wave and wind over "
                 "its horizon (preview): an upper bound that assumes a perfect wave forecast.")
    text += operability.controller_sentence(
        operability.controller_answer(config, results, _rec(results)), n.fmt)
    text += " " + tuning_note(config, results, n, done, "each tuned on its own sea")
    return head + text, [table]


def steady_heels(config, results: dict, n: _Numbers) -> list[str]:
    """The NMPC runs of every comparison that held with a mean roll of at least
    :data:`STEADY_HEEL_DEG`: "held" there hides a steady heel."""
    out = []
    for key in shown_compare_keys(config, results):
        if not n.ok(key):
            continue
        v = results[key]["value"]
        for name, m in v["controllers"].items():
            mean = m.get("mean_roll_deg")
            if (name.startswith("nmpc") and m.get("held") and mean is not None
                    and abs(mean) >= STEADY_HEEL_DEG):
                out.append(f"`{name}` held in {v['title']} with a mean roll of "
                           f"{n.fmt(key, 'controllers', name, 'mean_roll_deg')} deg (roll std "
                           f"{n.fmt(key, 'controllers', name, 'roll_std_deg')} deg): a steady "
                           "heeling moment (wind) that no gyro removes, since a precession that "
                           "returns gives no mean torque (figure "
                           f"compare_{v['tag']}.png)")
    return out


# --------------------------------------------------------------------------- loadings
def loadings(config, results: dict, n: _Numbers) -> str:
    """Which flywheel mass each table's loading counts (one displacement story)."""
    out = ["**Loadings.**"]
    if n.ok("stability"):
        out.append(f"The stability section is at the scenario's loading, "
                   f"{n.fmt('stability', 'summary', 'displacement_kg')} kg with its "
                   f"{n.fmt('stability', 'gyro_mass_kg')} kg flywheel;")
    tag = _rec(results).get("shown_tag")
    crit = f"unit-stability@{tag}" if tag else None
    if crit and n.ok(crit):
        out.append(f"the comparisons in the seas and the damping sensitivity carry the unit "
                   f"({n.fmt(crit, 'unit_mass_kg')} kg, its {n.fmt(crit, 'gyro_mass_kg')} kg "
                   f"flywheel among it) at {n.fmt(crit, 'displacement_kg')} kg, KG "
                   f"{n.fmt(crit, 'kg_m')} m;")
    if n.ok("sizing") and results["sizing"]["value"]["static"]["status"] == "optimal":
        out.append(f"the static sizing counts the sized unit "
                   f"({n.fmt('sizing', 'static', 'unit_mass_kg')} kg: flywheel, housing, "
                   f"gimbal and motor) at {n.fmt('sizing', 'static', 'displacement_kg')} kg, "
                   "and each sea's sizing its own;")
    if n.ok("codesign") and results["codesign"]["value"]["result"].get("criteria_check"):
        out.append(f"the co-design counts its own flywheel at "
                   f"{n.fmt('codesign', 'result', 'criteria_check', 'displacement_kg')} kg;")
    out.append("the mass-endurance front counts each tested flywheel on its design preset; the "
               "thesis presets of the comparison carry their own flywheels.")
    return " ".join(out)


QUICK_LINE = ("**Smoke run (`--quick`): short runs on few cases, to check that the tool "
              "works; its numbers are not answers.** Run `gyrostab study` without `--quick` "
              "for the answers.")


def is_quick(config) -> bool:
    """Is ``config`` the quick smoke run's (:data:`studies.study.parts.QUICK`)?"""
    from gyrostab.studies.study.parts import QUICK  # lazy: the plan

    return config == QUICK


def summary(config, results: dict) -> dict:
    """The opening section as a decision: the answers (a)-(c) first, each with its number,
    figure and damping sensitivity, then the tool's own checks apart; ``data["numbers"]`` the
    numbers printed with their JSON paths."""
    n = _Numbers(results)
    failed = failed_checks(config, results)
    blocks, tables = ([QUICK_LINE] if is_quick(config) else []), []
    for answer in (answer_need, answer_size, answer_controller):
        try:
            text, tabs = answer(config, results, n)
        except (KeyError, TypeError, IndexError) as exc:  # a part's value is not as expected
            text, tabs = (f"**{answer.__doc__.split(':')[0]}** failed: "
                          f"{type(exc).__name__}: {exc}"), []
        blocks.append(text)
        tables += tabs
    heels = steady_heels(config, results, n)
    if heels:
        blocks.append("**Steady heel behind a held run.** " + "; ".join(heels) + ".")
    blocks.append(loadings(config, results, n))
    if failed:
        blocks.append(f"**Tool checks: {len(failed)} FAILED** (a part or check of the tool, "
                      "not an answer): " + "; ".join(f"{f['check']}: {f['detail']}"
                                                      for f in failed) + ".")
    else:
        blocks.append("**Tool checks: none failed** (every part ran, the co-design passed its "
                      "simulated check, no numbers diverged).")
    return {"id": "summary", "title": TITLE, "text": "\n\n".join(blocks), "tables": tables,
            "figures": [], "error": None, "failed": [], "checks_failed": [
                f"{f['check']}: {f['detail']}" for f in failed],
            "data": {"numbers": n.used}}


#: Exit status of `gyrostab study` when a part failed or a tool check failed; 0 when every
#: part ran and every tool check passed, 2 for bad input (docs/study.md#exit-status).
EXIT_FAILED = 1


def study_failures(report: dict) -> list[str]:
    """What makes the study FAILED: each failed part, the co-design when it ran but failed its
    verification, and every other failed tool check of the summary."""
    out = [f"part {k} failed" for k, t in report["tasks"].items() if not t["ok"]]
    codesign = (report.get("results") or {}).get("codesign")
    if isinstance(codesign, dict) and codesign.get("verified") is False:
        out.append("the co-design failed its simulated check (verified: false)")
    for s in report.get("sections") or []:
        out += [c for c in s.get("checks_failed") or []
                if not c.startswith(("part ", "co-design:"))]
    return out


def exit_line(report: dict) -> tuple[int, str]:
    """(exit status, the report's last line documenting it)."""
    failures = study_failures(report)
    if failures:
        return EXIT_FAILED, (f"Exit status {EXIT_FAILED}: {len(failures)} tool check(s) "
                             "failed (" + "; ".join(failures) + "); docs/study.md#exit-status.")
    return 0, ("Exit status 0: every part ran and no tool check failed (the answers above may "
               "still say no unit or controller qualifies); docs/study.md#exit-status.")

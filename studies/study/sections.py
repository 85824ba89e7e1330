"""The sections of the study report, assembled from the study's part results (no physics).

Each builder is handed ``(config, results)``: the :class:`studies.study.parts.StudyConfig` and
the results by part key, each ``{"ok", "status", "error", "value", "figures", "seconds"}``
(:func:`studies.study.run.collect_parts`). It returns a report section (see
:mod:`studies.study.render`): text, tables whose rows are the JSON's own values, and the figures the
parts rendered (a figure the builder renders from the results carries its PNG as ``png_base64``; the
study writes every figure into the output folder). No builder computes an analysis.
"""
from __future__ import annotations

from gyrostab.studies.analyses.endurance import EnduranceFront
from gyrostab.studies.analyses.nmpc_stability import COLUMNS as NMPC_STABILITY_COLUMNS
from gyrostab.studies.output import format_value, lost_marked
from gyrostab.studies.plots.pareto import plot_endurance_front
from gyrostab.studies.study.answers import shown_compare_keys
from gyrostab.studies.study.operability import section as operability_section
from gyrostab.studies.study.parts import endurance_key, render_png, stability_presets


def _table(title, columns, rows, headers=None) -> dict:
    return {"title": title, "columns": list(columns), "headers": list(headers or columns),
            "rows": list(rows)}


def _failed(results: dict, key: str) -> str | None:
    r = results.get(key)
    if r is None:
        return f"{key}: not run"
    return None if r["ok"] else r["error"]


def _error_of(r: dict | None) -> str:
    return r["error"] if r else "not run"


def _section(sid, title, text="", tables=(), figures=(), error=None, data=None) -> dict:
    return {"id": sid, "title": title, "text": text, "tables": list(tables),
            "figures": list(figures), "error": error, "data": data or {}}


# --------------------------------------------------------------------------- stability
def stability(config, results: dict) -> dict:
    """The hull's upright hydrostatics and GZ curve (m, kg, deg) and each criteria set's
    verdict with its least added lever (part ``stability``)."""
    err = _failed(results, "stability")
    if err:
        return _section("stability", "Stability of the hull (GZ and criteria)", error=err)
    v = results["stability"]["value"]
    s = v["summary"]
    text = (f"Hull `{s['hull']}` at {format_value(s['displacement_kg'])} kg, KG "
            f"{format_value(s['kg_m'])} m: draught {format_value(s['draught_m'])} m, GM0 "
            f"{format_value(s['gm0_m'])} m, maximum GZ {format_value(s['max_gz_m'])} m at "
            f"{format_value(s['angle_of_max_gz_deg'])} deg, vanishing angle "
            f"{format_value(s['vanishing_angle_deg'])} deg. The criteria are those of the "
            "thesis (UK MSA small workboats) and two sets that add a GM0 floor. The least "
            "constant added lever is the thesis's way of crediting the gyro (section 4.3); "
            "IS Code A 2.1.3 wants the criteria met with the device failed, so the hull's own "
            "result stands first. Loading: the scenario's, counting its "
            f"{format_value(v.get('gyro_mass_kg'))} kg flywheel.")
    summary = _table("Upright hydrostatics and curve", ["quantity", "value", "unit"], [
        {"quantity": "displacement", "value": s["displacement_kg"], "unit": "kg"},
        {"quantity": "draught", "value": s["draught_m"], "unit": "m"},
        {"quantity": "trim", "value": s["trim_deg"], "unit": "deg"},
        {"quantity": "KB", "value": s["kb_m"], "unit": "m"},
        {"quantity": "BM", "value": s["bm_m"], "unit": "m"},
        {"quantity": "GM0", "value": s["gm0_m"], "unit": "m"},
        {"quantity": "max GZ", "value": s["max_gz_m"], "unit": "m"},
        {"quantity": "angle of max GZ", "value": s["angle_of_max_gz_deg"], "unit": "deg"},
        {"quantity": "vanishing angle", "value": s["vanishing_angle_deg"], "unit": "deg"}])
    tables = [summary]
    for name, c in v["criteria"].items():
        lever = c["required_gz_added_m"]
        lever_text = (f"least added lever {format_value(lever)} m"
                      + (f" (binding {c['binding_criterion']})" if c["binding_criterion"] else "")
                      if lever is not None else f"no constant lever helps ({c['reason']})")
        tables.append(_table(f"{name}: passes {format_value(c['passes'])}; {lever_text}",
                             ["name", "value", "required", "unit", "margin", "pass"],
                             c["criteria"]))
    return _section("stability", "Stability of the hull (GZ and criteria)", text, tables,
                    results["stability"]["figures"])


# --------------------------------------------------------------------------- sizing
def sizing(config, results: dict) -> dict:
    """The static flywheel design (kg, m, rad/s, W), its criteria with and without the gyro,
    and the mass-power front (part ``sizing``)."""
    title = "Static sizing of the flywheel (GZ criteria, weight and power)"
    err = _failed(results, "sizing")
    if err:
        return _section("sizing", title, error=err)
    v = results["sizing"]["value"]
    st = v["static"]
    fw = st["flywheel"] or {}
    text = (f"Status `{st['status']}`" + (f" ({st['reason']})" if st.get("reason") else "")
            + f", objective {st['objective']}. Active constraints: "
            + (", ".join(st["active_constraints"]) or "none") + ". Loading: the sized unit ("
            f"{format_value(st.get('unit_mass_kg'))} kg with housing, gimbal and motor) in the "
            f"displacement ({format_value(st.get('displacement_kg'))} kg) and the KG, not the "
            "scenario's flywheel.")
    rows = [{"quantity": k, "value": fw.get(k)} for k in (
        "mass_kg", "radius_m", "thickness_m", "spin_rad_s", "spin_rpm", "angular_momentum_Nms",
        "rim_speed_m_s", "rim_stress_MPa")]
    rows += [{"quantity": "gz_added_m", "value": st["gz_added_m"]},
             {"quantity": "required_gz_added_m", "value": st["required_gz_added_m"]},
             {"quantity": "max_gyro_torque_Nm", "value": st["max_gyro_torque_Nm"]},
             {"quantity": "spin_up_time_s", "value": st["spin_up_time_s"]}]
    for k, val in (st["power_W"] or {}).items():
        rows.append({"quantity": f"power_W.{k}", "value": val})
    tables = [_table("Optimal flywheel", ["quantity", "value"], rows)]
    tables.append(_table("Criteria with the gyro's lever", ["name", "value", "required", "unit",
                                                             "margin", "pass"], st["criteria"]))
    if st.get("criteria_without_gyro"):
        tables.append(_table("Criteria with the gyro failed (IS Code A 2.1.3)",
                             ["name", "value", "required", "unit", "margin", "pass"],
                             st["criteria_without_gyro"]))
    front_rows = v["front"].get("points") or v["front"].get("rows") or []
    if front_rows:
        cols = [c for c in ("mass_kg", "power_W", "radius_m", "spin_rad_s", "status")
                if c in front_rows[0]]
        tables.append(_table("Mass-power front (epsilon-constraint)", cols, front_rows))
    if v.get("by_sea"):
        tables.append(_table("Sizing with the stroke of each sea (t_required = half the period)",
                             ["sea", "wave_period_s", "t_required_s", "status", "mass_kg",
                              "power_W", "spin_up_time_s", "binding", "criteria_pass"],
                             v["by_sea"]))
    return _section("sizing", title, text, tables, results["sizing"]["figures"])


def codesign(config, results: dict) -> dict:
    """The co-designed flywheel and its periodic orbit in the design wave (deg, N m, s), the
    check in the simulator and the refinements of the verified loop (part ``codesign``);
    a design that failed its check is flagged in ``failed``."""
    title = "Dynamic co-design (flywheel and periodic torque in the design wave)"
    err = _failed(results, "codesign")
    if err:
        return _section("codesign", title, error=err)
    v = results["codesign"]["value"]
    r = v["result"]
    fw = r["flywheel"] or {}
    verdict = ("verified: the simulated check met the targets" if v.get("verified") else
               f"FAILED: {v.get('reason')}")
    targets = v.get("targets") or {}
    text = (f"Status `{r['status']}`" + (f" ({r['reason']})" if r.get("reason") else "")
            + f"; {verdict}. One period ({format_value(r['period_s'])} s) of the design "
            "regular wave, the core model's dynamics as constraints with a periodic boundary "
            "condition; the design is then run in the closed-loop simulator for several periods "
            "and, when it misses a target by more than "
            f"{format_value(100 * v.get('tolerance', 0.0))} %, the targets the optimisation "
            "uses are tightened by the missed ratio and it is solved again (stated targets: roll "
            f"amplitude {format_value(targets.get('roll_amplitude_deg'))} deg, precession "
            f"{format_value(targets.get('precession_limit_deg'))} deg). Active: "
            + (", ".join(r["active_constraints"]) or "none") + ". Loading: the co-design's own "
            "flywheel in the displacement and KG.")
    rows = [{"quantity": k, "value": fw.get(k)} for k in ("mass_kg", "radius_m", "spin_rad_s",
                                                          "angular_momentum_Nms")]
    rows += [{"quantity": k, "value": r.get(k)} for k in (
        "roll_amplitude_deg", "roll_centre_deg", "max_abs_precession_deg", "max_motor_torque_Nm",
        "max_gyro_torque_Nm", "spin_up_time_s")]
    tables = [_table("Co-designed flywheel and orbit", ["quantity", "value"], rows)]
    if v.get("iterations"):
        tables.append(_table("Verified loop: each solve and its simulated check",
                             ["iteration", "roll_target_deg", "precession_bound_deg", "status",
                              "mass_kg", "simulated_roll_amplitude_deg",
                              "simulated_max_abs_precession_deg", "stop_reason", "missed"],
                             v["iterations"]))
    if v.get("missed"):
        tables.append(_table("Missed targets (stated limits)", ["name", "value", "limit", "unit"],
                             v["missed"]))
    if v.get("verification"):
        ver = v["verification"]
        tables.append(_table("Check in the core simulator (closed loop, several periods)",
                             ["quantity", "value"], [{"quantity": k, "value": val}
                                                     for k, val in ver.items()]))
    out = _section("codesign", title, text, tables, results["codesign"]["figures"])
    if not v.get("verified"):
        out["failed"] = [f"co-design not verified: {v.get('reason')}"]
    return out


# --------------------------------------------------------------------------- comparison
COMPARE_COLUMNS = ("controller", "settings", "stop_reason", "lost_at_s", "first_limit_s",
                   "time_at_stop_s", "max_abs_precession_deg", "time_over_precession_limit_s",
                   "roll_std_deg", "roll_std_ci95_deg", "rao_roll_std_deg",
                   "roll_reduction_pct", "max_abs_motor_torque_Nm", "motor_energy_J",
                   "solve_ms_median", "solver_failures")


def _interval(row: dict) -> dict:
    """A comparison row with its 95 % interval as ``lo..hi`` (deg) for a table."""
    ci = row.get("roll_std_ci95_deg")
    return {**row, "roll_std_ci95_deg": f"{ci[0]:.4g}..{ci[1]:.4g}"} if ci else row


def _case_line(v: dict) -> str:
    """A comparison table's title: the case, its window and, for a stationary record, its
    seeds, burn-in and record (docs/study.md#stationary-records)."""
    window = v.get("window_s") or (0.0, v["duration_s"])
    rec = v.get("record")
    if not rec:
        thesis = (" the thesis's wave moment, 7-16x the coupled sway-roll forcing;"
                  if v["title"].startswith("preset ") else "")
        return f"{v['title']} ({thesis} window {window[0]:g}-{window[1]:g} s)"
    seeds = ", ".join(str(s) for s in v.get("seeds") or ())
    return (f"{v['title']} (stationary: from rest, burn-in {window[0]:g} s, record "
            f"{window[1] - window[0]:.4g} s per sea, seeds {seeds})")


def comparison(config, results: dict) -> dict:
    """One table of controller metrics (s, deg, N m, J) and one figure per comparison case
    (the parts ``compare:TAG``)."""
    title = ("Controllers compared: NMPC against pole placement, LQR, the precession brake and "
             "the locked gyro")
    tables, figures, errors = [], [], []
    for key in shown_compare_keys(config, results):
        if key not in results:
            errors.append(f"{key}: not run")
            continue
        r = results[key]
        if not r["ok"]:
            errors.append(f"{key}: {r['error']}")
            continue
        v = r["value"]
        rows = [_interval(lost_marked({"controller": name, **m}))
                for name, m in v["controllers"].items()]
        tables.append(_table(_case_line(v), COMPARE_COLUMNS, rows))
        figures += r["figures"]
    seas = ("over a fixed run of " + format_value(config.sea_duration_s) + " s from the start"
            if config.sea_duration_s is not None else
            "from rest over stationary records sized for a "
            f"{format_value(100 * config.sea_record_error)} % standard error of the mean locked "
            "roll std (docs/study.md#stationary-records), each controller on the same sea "
            "realisations, with the 95 % interval of its roll std and, for the linear laws, "
            "the spectral roll std of `gyrostab rao` beside it")
    text = (f"Each controller on the same scenario, every run to the end (the roll limit "
            "recorded, not a stop) and measured over the same window: the thesis presets "
            f"released from their heel over {config.compare_duration_s:g} s, as the thesis; the "
            f"seas {seas}. The NMPC keeps the precession within 70 deg (soft); the thesis's "
            "pole placement lets it run to 90 deg under sustained disturbance, where the gyro "
            "is lost, and a gimbal that dwells within 1 deg of its stop for more than 1 % of "
            "the record is lost too (docs/limits.md#a-gyro-at-its-stop): its figures stop "
            "there and its roll reduction reads `lost`. Roll reduction is 1 - roll_std / "
            "roll_std_locked, against the locked gyro (the passive reference; "
            "docs/study.md#fair-metrics). " + _settings_text(config) + " Loading: the seas at "
            "the recommended unit (flywheel and unit counted in the displacement and KG); each "
            "thesis preset with its own. The thesis presets' wave moment is the thesis's own, "
            "7-16 times the coupled sway-roll forcing of the hull's hydrodynamics (section "
            "replication): their comparison replicates the thesis, it is not a sea the craft "
            "meets.")
    return _section("comparison", title, text, tables, figures,
                    error="; ".join(errors) or None)


def _settings_text(config) -> str:
    """What the ``settings`` column of the comparison tables means under the study's mode."""
    if config.compare_settings == "default":
        return ("Every controller ran the case's own settings (untuned; `pole` on the thesis "
                "presets is their published gains).")
    return ("The `settings` column says how each controller was set: `tuned` (its knobs tuned "
            "on that case for the least roll standard deviation within the shared limits, "
            "docs/controllers.md#tuning), `default` (the case's own: no knobs, or no tuning "
            "available) or `user` (the scenario sets the knobs itself).")


#: How the NMPC stability rows name their QP solver and Hessian, for the section's title.
SOLVER_NAMES = {"riccati-rti": "RTI with the Riccati solver", "osqp-rti": "RTI with OSQP",
                "ipopt": "IPOPT to convergence", "gauss-newton": "Gauss-Newton Hessian",
                "projected": "projected exact Hessian", "exact": "exact Hessian"}


def solver_label(rows: list[dict]) -> str:
    """The solver and Hessian the rows ran (each distinct pair, from the runs' own info)."""
    pairs = dict.fromkeys((r.get("solver"), r.get("hessian")) for r in rows)
    if not pairs:
        return "not run"
    return "; ".join(f"{SOLVER_NAMES.get(sv, sv)}, {SOLVER_NAMES.get(h, f'{h} Hessian')}"
                     for sv, h in pairs)


def nmpc_stability(config, results: dict) -> dict:
    """The default NMPC's row on each preset of the stability table (the parts
    ``nmpc-stability:PRESET``)."""
    rows, errors = [], []
    for preset in stability_presets(config):
        r = results.get(f"nmpc-stability:{preset}")
        if r is None or not r["ok"]:
            errors.append(f"{preset}: {_error_of(r)}")
        else:
            rows.append(r["value"])
    title = "NMPC stability on every preset (" + solver_label(rows) + ")"
    held = sum(1 for r in rows if r["stop_reason"] == "duration" and not r["solver_failures"]
               and not r["fallbacks"])
    text = (f"The default NMPC on each built-in preset for {config.stability_duration_s:g} s: "
            f"{held} of {len(rows)} held with no QP failure and no fallback, with the solver "
            "and Hessian of each row's own run (the columns `solver` and `hessian`); "
            "tests/mpc/nmpc/test_nmpc_stability.py asserts the same rows.")
    table = _table("Per preset", NMPC_STABILITY_COLUMNS, rows)
    return _section("nmpc-stability", title, text, [table], error="; ".join(errors) or None)


# --------------------------------------------------------------------------- endurance
def _front_record(design: dict) -> str:
    """How the front's run was sized: the design flywheel's stationary record, or as given."""
    start = design.get("metrics_start_s") or 0.0
    if design.get("record") == "stationary" and start > 0:
        return (f" (the design flywheel's stationary record: a {start:g} s burn-in and 20 wave "
                "periods, the roll statistics over the periods; docs/study.md#stationary-records)")
    return ""


def endurance(config, results: dict) -> dict:
    """The mass-endurance rows (kg, s) per controller, their non-dominated fronts and their
    figure (the parts ``endurance:MASS``)."""
    title = "Flywheel mass against endurance"
    controllers = config.endurance_controllers
    design = next((r["value"]["design"] for m in config.endurance_masses_kg
                   if (r := results.get(endurance_key(m))) and r["ok"]), None)
    duration = design["duration_s"] if design else config.endurance_duration_s
    name = design["preset"] if design else "the study's craft"
    first = next((r["value"] for m in config.endurance_masses_kg
                  if (r := results.get(endurance_key(m))) and r["ok"]), {})
    front = EnduranceFront(name, duration, controllers,
                           design_sea=(design or {}).get("design_sea"),
                           seas={k: {x: v for x, v in d.items() if x != "tuning"}
                                 for k, d in (first.get("seas") or {}).items()})
    errors = []
    for m in config.endurance_masses_kg:
        r = results.get(endurance_key(m))
        if r is None or not r["ok"]:
            errors.append(f"{m:g} kg: {_error_of(r)}")
            front.rows.append({"mass_kg": m, "error": _error_of(r),
                               **{f"{c}.endurance_s": None for c in controllers}})
        else:
            front.rows.append(r["value"]["row"])
    front.rows.sort(key=lambda row: row["mass_kg"])
    figures = []
    if front.rows:
        case = f"{name}: endurance against flywheel mass in the design sea"
        if design:
            case += (f" (regular H {format_value(design.get('wave_height_m'))} m, T "
                     f"{format_value(design.get('wave_period_s'))} s)")
        figures.append(render_png(plot_endurance_front, front, "endurance_front.png",
                                  f"Endurance against flywheel mass per controller, {case} "
                                  "(filled: non-dominated)", title=case))
    if design:
        held = front.holds()
        text = (f"`{name}` with each flywheel and its whole unit aboard (the loading changes "
                f"with it), in the design sea: {design['description']}. For each mass the "
                "flywheel with the most angular momentum the sizing limits allow (stress, fit, "
                "thickness, spin); endurance is the time from rest until the precession or roll "
                "limit, or until the gimbal is lost at its stop, capped at "
                f"{duration:g} s" + _front_record(design) + ". Held in the design sea: "
                + "; ".join(f"{c} " + (", ".join(f"{m:g}" for m in ms) + " kg" if ms else "none")
                            for c, ms in held.items())
                + ". The rows also hold each Stockholm sea's runs (`study.json`, keys "
                "`sea-SITE.CONTROLLER.*`). " + _endurance_settings(config, results, design))
    else:
        text = "The mass-endurance front: no mass of the front was computed."
    cols = ["mass_kg", "angular_momentum_Nms", "radius_m", "spin_rad_s"]
    for c in controllers:
        cols += [f"{c}.endurance_s", f"{c}.stop_reason", f"{c}.on_front"]
    table = _table("Mass-endurance rows", cols, front.table_rows())
    return _section("endurance", title, text, [table], figures,
                    error="; ".join(errors) or None, data=front.to_dict())


def _endurance_settings(config, results: dict, design: dict) -> str:
    """How the front's controllers were set: the knobs tuned at the design preset's flywheel
    and applied at every mass, or the preset's own poles."""
    tuning = next((r["value"].get("tuning") for m in config.endurance_masses_kg
                   if (r := results.get(endurance_key(m))) and r["ok"]), None) or {}
    own = (f"`pole` is pole placement on each flywheel's own linearisation at "
           f"{design['poles']} 1/s")
    if not tuning:
        return own + "; the other controllers run the preset's own settings."
    names = ", ".join(f"`{c}`" for c in tuning)
    return (f"{names} ran knobs tuned on `{design['preset']}` in its own seas at its own "
            f"{format_value(design.get('gyro_mass_kg'))} kg flywheel (objective "
            f"{next(iter(tuning.values()))['objective']}) and applied unchanged to every other "
            "mass: the knobs are scale-free (pole scale and spread, LQR and NMPC weights, the "
            "brake's time constants and target), the linear designs are redone on each "
            "flywheel's linearisation and the motor torque limit is each flywheel's own.")


# --------------------------------------------------------------------------- replication
def replication(config, results: dict) -> dict:
    """The thesis's published quantities beside ours, with the agreement count and notes
    (the parts ``replication:SECTION``)."""
    title = "Replication of the thesis (Zhang 2014)"
    rows, errors = [], []
    for section in config.replication_sections:
        r = results.get(f"replication:{section}")
        if r is None or not r["ok"]:
            errors.append(f"{section}: {_error_of(r)}")
            continue
        rows += r["value"]["rows"]
    agree = sum(1 for r in rows if r["agrees"])
    text = (f"{agree} of {len(rows)} published quantities agree with ours; every "
            "disagreement has a note from the physics or from the thesis's own code.")
    table = _table("Thesis beside ours", ["case", "quantity", "unit", "thesis", "ours",
                                          "agrees", "note"], rows)
    return _section("replication", title, text, [table], error="; ".join(errors) or None)


def damping(config, results: dict) -> dict:
    """How the answers move with the roll damping: the locked roll, the recommended unit and
    controller at half, the default and double the viscous damping (``damping.scale``)."""
    from gyrostab.studies.study.answers import RECOMMENDATION  # lazy: a cycle

    title = "Sensitivity to the roll damping (half, default, double)"
    rec = (results.get(RECOMMENDATION) or {}).get("value") or {}
    ds = rec.get("damping_sensitivity")
    if not ds:
        return _section("damping", title, "Not computed: the study recommended no unit and "
                        "controller.")
    from gyrostab.studies.study.summary import interval_text  # lazy: a cycle

    rows = [{"damping_scale": e["scale"], **r,
             "controller_roll_std_ci95_deg": interval_text(r["controller_roll_std_ci95_deg"])}
            for e in ds["scales"] for r in e["seas"]]
    verdicts = "; ".join(
        f"x{e['scale']:g}: " + {True: "the unit meets comfort and holds in every sea",
                                False: "the unit fails comfort or holding",
                                None: "not known"}[e["unit_meets_comfort_and_holds"]]
        for e in ds["scales"])
    text = (f"Roll damping is a small craft's largest uncertainty, so the recommended unit "
            f"({format_value(rec['recommended']['unit_mass_kg'])} kg) and controller "
            f"(`{ds['controller']}`) are rerun with the viscous roll damping halved and "
            f"doubled ({ds['method']}). {verdicts}. The lightest unit at half damping: "
            f"{ds['lightest_unit_at_half_damping']}. The damping ratio is the locked craft's "
            "equivalent one at the reference roll amplitude.")
    table = _table(f"Per damping scale and sea (comfort: RMS roll <= "
                   f"{format_value(ds['comfort_rms_roll_deg'])} deg)", list(rows[0]) if rows
                   else ["damping_scale"], rows)
    return _section("damping", title, text, [table], data={"damping_sensitivity": ds})


def operability(config, results: dict) -> dict:
    """The operability over the route and the climate (:func:`studies.study.operability.
    section`)."""
    from gyrostab.studies.study.answers import RECOMMENDATION  # lazy: a cycle

    rec = (results.get(RECOMMENDATION) or {}).get("value") or {}
    return operability_section(config, results, rec, render_png)


BUILDERS = (stability, sizing, codesign, comparison, damping, operability,
            nmpc_stability, endurance, replication)


# --------------------------------------------------------------------------- scenario, limits
def _tuning_limits(config: dict) -> str:
    """The tuning's own limits, when the study ran tuned settings."""
    if config.get("compare_settings") == "default":
        return "; the controllers ran their cases' own settings, untuned"
    return ("; the controllers were tuned on two sea realisations, each over its case's "
            "whole run (the tuned knobs carry that sampling error), by a budget of "
            "evaluations, not to convergence, and the front's knobs once at the design "
            "preset's flywheel, not at each mass")


def flatten(d: dict, prefix: str = "") -> list[dict]:
    """Every key of a nested dict as ``{"key": "a.b", "value"}`` rows, in the dict's order."""
    rows = []
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            rows += flatten(v, key + ".")
        else:
            rows.append({"key": key, "value": v})
    return rows


def scenario_section(scenario: dict, config: dict) -> dict:
    """The full scenario the study ran (every key, as ``[section] key`` of its TOML) and the
    study's configuration."""
    rows = flatten(scenario)
    text = (f"The scenario `{scenario.get('name')}` in full ({len(rows)} keys, SI units as the "
            "scenario file names them; load it again with `--set KEY=VALUE` overrides on its "
            "preset), then the study's own configuration.")
    return _section("scenario", "The scenario used (every key)", text, [
        _table("Scenario", ["key", "value"], rows),
        _table("Study configuration", ["key", "value"], flatten(config))])


#: The main job's time budget, s of wall time on 2 cores from an empty cache.
STUDY_BUDGET_S = 180.0


def front_cost(config: dict, results: dict | None) -> str:
    """The mass-endurance front's recorded part time (s) against the study's budget (for the
    report's intro: a wall-clock time, not a result)."""
    masses = config.get("endurance_masses_kg") or ()
    secs = [r.get("seconds") for m in masses
            if (r := (results or {}).get(endurance_key(m))) and r.get("seconds") is not None]
    if not secs:
        return ""
    total = float(sum(secs))
    names = ", ".join(config.get("endurance_controllers") or ())
    text = (f" The front's {len(secs)} masses with {names} took {format_value(total)} s of part "
            "time")
    if total > 2.0 * STUDY_BUDGET_S:  # two cores: twice the wall budget in part time
        return text + (f", more than the main job's {STUDY_BUDGET_S:g} s budget on two cores "
                       "allows for the whole study: most of it is the NMPC's runs, one per "
                       "mass; `endurance_controllers` without `nmpc` keeps the linear laws "
                       "and the brake.")
    return text + "."


def _sea_limits(config: dict) -> str:
    """The limits paragraph's words on the seas' sampling error."""
    if config.get("sea_duration_s") is not None:
        return (f"each sea is a fixed run of {format_value(config.get('sea_duration_s'))} s "
                "from rest, not a stationary record, so its roll statistics carry the "
                "build-up and a large sampling error")
    return ("each sea is measured over stationary records sized for a "
            f"{format_value(100 * config.get('sea_record_error', 0.1))} % standard error of "
            "the mean locked roll std, so the roll statistics carry that sampling error (their "
            "95 % intervals are in the tables)")


def limits(scenario: dict, config: dict, results: dict | None = None) -> dict:
    """The model's limits in one paragraph, with the scenario's own model choices (and, from
    ``results``, the front's measured cost)."""
    v, d, w = scenario.get("vessel", {}), scenario.get("damping", {}), scenario.get("wave", {})
    hydro = {"none": "no added mass or radiation damping (dry roll inertia, as the thesis)",
             "constant": "added mass and radiation damping constant at the roll natural "
                         "frequency",
             "bem": "sway-roll added mass and radiation damping from the hull's BEM table"}
    text = (
        "Roll (with the gimbal's precession, and sway only through the sway-roll "
        f"hydrodynamics) at zero forward speed; hydrodynamics: "
        f"{hydro.get(v.get('hydrodynamics'), v.get('hydrodynamics'))}; viscous roll damping "
        f"`{d.get('model')}`; wave moments by the `{w.get('model')}` model of a linear sea "
        "(no steep or breaking waves, no wave-induced change of the GZ curve); the flywheel "
        "spins at a constant rate (no spin-down under load; the spin-up is a time, not "
        "simulated); the criteria are the static rules (GZ areas and angles), not a dynamic "
        "capsize assessment; " + _sea_limits(config) + "; an NMPC given the disturbance by "
        "preview knows the wave perfectly (an upper bound); the mass-endurance front is a grid of "
        f"{len(config.get('endurance_masses_kg') or ())} masses on one regular design sea; "
        "the co-design is one period of a regular wave, checked in the simulator for a few "
        "periods" + _tuning_limits(config) + ".")
    return _section("limits", "Limits of the model", text)

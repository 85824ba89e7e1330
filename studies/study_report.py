"""The sections of the study report, assembled from the study's part results (no physics).

Each builder is handed ``(config, results)``: the :class:`studies.study_parts.StudyConfig` and
the results by part key, each ``{"ok", "status", "error", "value", "figures", "seconds"}``
(:func:`studies.study.collect_parts`). It returns a report section (see :mod:`studies.report`):
text, tables whose rows are the JSON's own values, and the figures the parts rendered (a
figure the builder renders from the results carries its PNG as ``png_base64``; the study
writes every figure into the output folder). No builder computes an analysis.
"""
from __future__ import annotations

from gyrostab.studies.common import format_value, lost_marked
from gyrostab.studies.endurance import DESIGN_PRESET, EnduranceFront
from gyrostab.studies.nmpc_stability import COLUMNS as NMPC_STABILITY_COLUMNS
from gyrostab.studies.plots_pareto import plot_endurance_front
from gyrostab.studies.study_parts import (compare_keys, endurance_key, render_png,
                                          stability_presets)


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
            "result stands first.")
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
            + (", ".join(st["active_constraints"]) or "none") + ".")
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
    return _section("sizing", title, text, tables, results["sizing"]["figures"])


def codesign(config, results: dict) -> dict:
    """The co-designed flywheel and its periodic orbit in the design wave (deg, N m, s), with
    the check in the simulator (part ``codesign``)."""
    title = "Dynamic co-design (flywheel and periodic torque in the design wave)"
    err = _failed(results, "codesign")
    if err:
        return _section("codesign", title, error=err)
    v = results["codesign"]["value"]
    r = v["result"]
    fw = r["flywheel"] or {}
    text = (f"Status `{r['status']}`" + (f" ({r['reason']})" if r.get("reason") else "")
            + f". One period ({format_value(r['period_s'])} s) of the design regular wave, "
            "the core model's dynamics as constraints with a periodic boundary condition. "
            "Active: " + (", ".join(r["active_constraints"]) or "none") + ".")
    rows = [{"quantity": k, "value": fw.get(k)} for k in ("mass_kg", "radius_m", "spin_rad_s",
                                                          "angular_momentum_Nms")]
    rows += [{"quantity": k, "value": r.get(k)} for k in (
        "roll_amplitude_deg", "roll_centre_deg", "max_abs_precession_deg", "max_motor_torque_Nm",
        "max_gyro_torque_Nm", "spin_up_time_s")]
    tables = [_table("Co-designed flywheel and orbit", ["quantity", "value"], rows)]
    if v.get("verification"):
        ver = v["verification"]
        tables.append(_table("Check in the core simulator (closed loop, several periods)",
                             ["quantity", "value"], [{"quantity": k, "value": val}
                                                     for k, val in ver.items()]))
    return _section("codesign", title, text, tables, results["codesign"]["figures"])


# --------------------------------------------------------------------------- comparison
COMPARE_COLUMNS = ("controller", "stop_reason", "lost_at_s", "first_limit_s",
                   "max_abs_precession_deg", "time_over_precession_limit_s", "roll_std_deg",
                   "roll_reduction_pct", "max_abs_motor_torque_Nm", "motor_energy_J",
                   "solve_ms_median", "solver_failures")


def comparison(config, results: dict) -> dict:
    """One table of controller metrics (s, deg, N m, J) and one figure per comparison case
    (the parts ``compare:TAG``)."""
    title = "Controllers compared: NMPC against pole placement, LQR and the locked gyro"
    tables, figures, errors = [], [], []
    for key in compare_keys(config):
        if key not in results:
            errors.append(f"{key}: not run")
            continue
        r = results[key]
        if not r["ok"]:
            errors.append(f"{key}: {r['error']}")
            continue
        v = r["value"]
        rows = [lost_marked({"controller": name, **m}) for name, m in v["controllers"].items()]
        window = v.get("window_s") or (0.0, v["duration_s"])
        tables.append(_table(f"{v['title']} (window {window[0]:g}-{window[1]:g} s)",
                             COMPARE_COLUMNS, rows))
        figures += r["figures"]
    text = (f"Each controller on the same scenario, {config.compare_duration_s:g} s, every run "
            "to the end (the roll limit recorded, not a stop) and measured over the same "
            "window. The NMPC keeps the precession within 70 deg (soft); the thesis's pole "
            "placement lets it run to 90 deg under sustained disturbance, where the gyro is "
            "lost: its figures stop there and its roll reduction reads `lost`. Roll reduction "
            "is 1 - roll_std / roll_std_locked, against the locked gyro (the passive "
            "reference; docs/study.md#fair-metrics); `pole` is the scenario's pole "
            "placement (published gains on the thesis presets). The model has no hydrodynamic roll "
            "damping (as the thesis), so the locked hull may resonate in an irregular sea.")
    return _section("comparison", title, text, tables, figures,
                    error="; ".join(errors) or None)


def nmpc_stability(config, results: dict) -> dict:
    """The default NMPC's row on each preset of the stability table (the parts
    ``nmpc-stability:PRESET``)."""
    title = "NMPC stability on every preset (RTI with OSQP, projected exact Hessian)"
    rows, errors = [], []
    for preset in stability_presets(config):
        r = results.get(f"nmpc-stability:{preset}")
        if r is None or not r["ok"]:
            errors.append(f"{preset}: {_error_of(r)}")
        else:
            rows.append(r["value"])
    held = sum(1 for r in rows if r["stop_reason"] == "duration" and not r["solver_failures"]
               and not r["fallbacks"])
    text = (f"The default NMPC on each built-in preset for {config.stability_duration_s:g} s: "
            f"{held} of {len(rows)} held with no QP failure and no fallback. The exact "
            "Hessian is projected per stage onto the positive semidefinite cone so OSQP sees "
            "a convex QP (issue 3); tests/mpc/test_nmpc_stability.py asserts the same rows, "
            "with the Gauss-Newton Hessian too.")
    table = _table("Per preset", NMPC_STABILITY_COLUMNS, rows)
    return _section("nmpc-stability", title, text, [table], error="; ".join(errors) or None)


# --------------------------------------------------------------------------- endurance
def endurance(config, results: dict) -> dict:
    """The mass-endurance rows (kg, s) per controller, their non-dominated fronts and their
    figure (the parts ``endurance:MASS``)."""
    title = "Flywheel mass against endurance"
    controllers = config.endurance_controllers
    design = next((r["value"]["design"] for m in config.endurance_masses_kg
                   if (r := results.get(endurance_key(m))) and r["ok"]), None)
    duration = design["duration_s"] if design else config.endurance_duration_s
    front = EnduranceFront(DESIGN_PRESET, duration, controllers)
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
        figures.append(render_png(plot_endurance_front, front, "endurance_front.png",
                                  "Endurance against flywheel mass per controller (filled: "
                                  "non-dominated)"))
    if design:
        text = (f"Design scenario `{DESIGN_PRESET}`: {design['description']}. For each mass the "
                "flywheel with the most angular momentum the sizing limits allow (stress, fit, "
                "thickness, spin); endurance is the time until the precession or roll limit, "
                f"capped at {duration:g} s. The hull alone rolls far past the "
                "10 deg limit in this sea, so a light flywheel loses the craft and the time held "
                "grows with mass; `pole` is pole placement on each flywheel's own linearisation "
                f"at {design['poles']} 1/s.")
    else:
        text = f"Design scenario `{DESIGN_PRESET}`: no mass of the front was computed."
    cols = ["mass_kg", "angular_momentum_Nms", "radius_m", "spin_rad_s"]
    for c in controllers:
        cols += [f"{c}.endurance_s", f"{c}.stop_reason", f"{c}.on_front"]
    table = _table("Mass-endurance rows", cols, front.table_rows())
    return _section("endurance", title, text, [table], figures,
                    error="; ".join(errors) or None, data=front.to_dict())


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


BUILDERS = (stability, sizing, codesign, comparison, nmpc_stability, endurance, replication)

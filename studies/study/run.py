"""The main job, `gyrostab study`: every analysis of the tool on one craft, as one report.

It composes the pieces (nothing here computes physics). The study runs in phases
(:func:`_phases`, docs/study.md#the-recommendation): the candidate units and every part that does
not depend on the unit; the seas' comparisons at each unit tried, lightest first, until one
meets the comfort criterion and holds (:mod:`studies.study.recommend`); the damping sensitivity
and the operability at the recommended unit (:mod:`studies.study.operability`). Each phase is a
plan of parts (:mod:`studies.study.parts`: the hull's GZ curve and criteria, the static sizing
and its mass-power front, the dynamic co-design, the controller comparison on the thesis's
disturbed presets and in irregular seas at the three Stockholm sea states, the mass-endurance
front, the NMPC stability table, the thesis replication and the operability over the route),
each part a point of a parameter study run by the executors of :mod:`studies.batch.executors`
(local processes or a Dask cluster). The points are recorded in ``DIR/points/`` (a unit's in
``DIR/points-unit-MASSkg/``, the damping sensitivity's and the operability's at the recommended
unit in ``DIR/points-damping-MASSkg/``, the size grid's heavier flywheels, when needed, in
``DIR/points-operability-MASSkg/``) as they finish, so an interrupted study resumes where it
stopped; a part that fails is recorded with its error and the study goes on.
The report builders are then handed ``(config, results)`` and render: the summary that answers
the study's three questions and lists the tool's checks apart (:mod:`studies.study.summary`),
the sections (:mod:`studies.study.sections`), the scenario in full and the model's limits.
Everything lands in ``DIR``: ``study.json`` (every number), ``report.md``, ``report.html``
(figures inline) and the PNG figures.
"""
from __future__ import annotations

import base64
import json
import os
import time
from pathlib import Path

from gyrostab.models.config.scenario import replace
from gyrostab.models.config.schema import Scenario
from gyrostab.models.errors import ParameterError
from gyrostab.models.util.atomic import write_bytes_atomic
from gyrostab.models.util.limits import check_workers
from gyrostab.studies.batch.executors import (
    SerialExecutor,
    make_executor,
    open_study_dir,
    run_points,
)
from gyrostab.studies.batch.points import PART_KEY, STUDY_WHAT
from gyrostab.studies.batch.sweep import Axis, StudyDefinition
from gyrostab.studies.output import to_json, write_text_atomic
from gyrostab.studies.study.answers import (
    RECOMMENDATION,
    answers,
    judge_step,
    recommendation,
    sea_values,
)
from gyrostab.studies.study.operability import heavier_keys
from gyrostab.studies.study.operability import phase_keys as operability_keys
from gyrostab.studies.study.parts import (
    DEFAULT_SCENARIO,
    QUICK,
    STOCKHOLM_HS_M,
    STOCKHOLM_SITES,
    StudyConfig,
    damping_keys,
    plan_keys,
    run_part,
    unit_keys,
)
from gyrostab.studies.study.recommend import comfort_limit, gyro_changes, unit_sequence, unit_tag
from gyrostab.studies.study.render import linked_files, render_html, render_markdown
from gyrostab.studies.study.sections import BUILDERS, front_cost, limits, scenario_section
from gyrostab.studies.study.summary import exit_line, is_quick, summary

__all__ = ["DEFAULT_SCENARIO", "QUICK", "STOCKHOLM_HS_M", "STOCKHOLM_SITES", "StudyConfig",
           "POINTS_DIR", "study_definition", "collect_parts", "run_study"]

#: Sub-folder of the output folder holding the study's point records (``points.jsonl``) and
#: their definition; rerunning the same study on the same folder resumes from it.
POINTS_DIR = "points"


def study_definition(scenario: Scenario, config: StudyConfig) -> StudyDefinition:
    """The study as a parameter study: one point per part key (``part="KEY"``), ``what =
    "study"``, the configuration in its options."""
    axis = Axis(PART_KEY, tuple(plan_keys(config)))
    return StudyDefinition(base=scenario.to_dict(), axes=(axis,), what=STUDY_WHAT,
                           options={"config": config.to_dict()}, scenario=scenario.name)


def collect_parts(definition: StudyDefinition, records) -> dict:
    """Part key -> ``{"ok", "status", "error", "value", "figures", "seconds"}`` from the point
    records (the last record of a part wins); parts without a record are absent."""
    latest = {r["id"]: r for r in records}
    out = {}
    for p in definition.points():
        rec = latest.get(p.id)
        if rec is None:
            continue
        metrics = rec.get("metrics") or {}
        ok = rec.get("status") == "ok"
        out[p.values[PART_KEY]] = {"ok": ok, "status": rec.get("status"),
                                   "error": rec.get("error"),
                                   "value": metrics.get("value") if ok else None,
                                   "figures": list(metrics.get("figures") or []) if ok else [],
                                   "seconds": rec.get("elapsed_s")}
    return out


def _build_sections(config: StudyConfig, results: dict, scenario: Scenario) -> list[dict]:
    """The summary, the sections of :data:`studies.study.sections.BUILDERS`, the scenario in full
    and the model's limits, in that order; a builder that raises becomes a failed section."""
    sc, conf = scenario.to_dict(), config.to_dict()
    builders = ([summary] + list(BUILDERS) + [lambda c, r: scenario_section(sc, conf),
                                              lambda c, r: limits(sc, conf, r)])
    ids = ["summary"] + [b.__name__ for b in BUILDERS] + ["scenario", "limits"]
    sections = []
    for build, sid in zip(builders, ids, strict=True):
        try:
            sections.append(build(config, results))
        except Exception as exc:  # noqa: BLE001 - a broken section is reported, not fatal
            sections.append({"id": sid, "title": sid, "text": "",
                             "tables": [], "figures": [], "data": {},
                             "error": f"{type(exc).__name__}: {exc}"})
    return sections


def _write_figures(out: Path, sections: list[dict]) -> list[dict]:
    """Write each section figure's PNG into ``out``; the sections without the PNG bytes."""
    clean = []
    for s in sections:
        figures = []
        for f in s.get("figures", []):
            if f.get("png_base64"):
                write_bytes_atomic(out / f["file"], base64.b64decode(f["png_base64"]))
            figures.append({"file": f["file"], "caption": f["caption"]})
        clean.append({**s, "figures": figures})
    return clean


def _check_args(out: Path, workers) -> None:
    if out.exists() and not out.is_dir():
        raise ParameterError("--out", str(out), "a directory (or a path to create one)")
    check_workers("--workers", workers)


def unit_definition(scenario: Scenario, config: StudyConfig, unit: dict,
                    keys: list[str]) -> StudyDefinition:
    """A later phase as a parameter study: the parts ``keys`` (their keys carry the unit's
    mass) on the base scenario with ``unit`` aboard (:func:`studies.study.recommend.
    gyro_changes`)."""
    base = replace(scenario, gyro=gyro_changes(unit))
    return StudyDefinition(base=base.to_dict(), axes=(Axis(PART_KEY, tuple(keys)),),
                           what=STUDY_WHAT, options={"config": config.to_dict()},
                           scenario=scenario.name)


def _run_phase(folder: Path, definition: StudyDefinition, executor, retry_failed: bool,
               quiet: bool) -> tuple[dict, int]:
    """Run the points of ``definition`` not yet recorded in ``folder``; (the part results of
    :func:`collect_parts`, the records found before)."""
    store = open_study_dir(folder, definition)
    try:
        recorded = len(store.records())
        run_points(definition, executor, store, retry_failed=retry_failed, quiet=quiet,
                   label="study", unit="parts")
        return collect_parts(definition, store.records()), recorded
    finally:
        store.close()


def _phases(scenario: Scenario, config: StudyConfig, out: Path, executor, retry_failed: bool,
            quiet: bool) -> tuple[dict, list[str], int]:
    """The study's phases (docs/study.md#the-recommendation): the candidates and every part
    that does not depend on the unit; the seas' comparisons at each unit tried, the lightest
    first, until one meets the comfort criterion and holds in every sea; the damping
    sensitivity and the operability (each controller, and the size grid with the recommended
    one) at the recommended unit. Returns (part results with ``recommendation``, every
    part key run, the parts recorded by an earlier run)."""
    definition = study_definition(scenario, config)
    results, recorded = _run_phase(out / POINTS_DIR, definition, executor, retry_failed, quiet)
    keys = list(plan_keys(config))

    def later(folder: str, unit: dict, parts: list[str]) -> None:
        """Run ``parts`` with ``unit`` aboard, recorded in ``out/folder``, into the totals."""
        nonlocal recorded
        found, before = _run_phase(out / folder, unit_definition(scenario, config, unit, parts),
                                   executor, retry_failed, quiet)
        results.update(found)
        keys.extend(parts)
        recorded += before

    limit, source = comfort_limit(config)
    steps, chosen, verdict = [], None, None
    # without a sea, (ii) and (iii) cannot be judged: no unit is tried
    for unit in unit_sequence(config, results) if config.sites else []:
        tag = unit_tag(unit)
        later(f"{POINTS_DIR}-unit-{tag}", unit, unit_keys(config, tag))
        step = judge_step(config, results, unit, limit)
        steps.append(step)
        if step["passes"]:
            chosen, verdict = unit, step
            break
    if chosen is not None and verdict["controller"]["name"]:
        tag = unit_tag(chosen)
        name = verdict["controller"]["name"]
        parts = damping_keys(config, tag, name)
        if scenario.operation is not None:
            parts += operability_keys(config, sea_values(config, results, tag),
                                      verdict["design_sea"], tag, name, chosen["mass_kg"])
        later(f"{POINTS_DIR}-damping-{tag}", chosen, parts)
    rec = recommendation(config, results, steps, chosen, limit, source)
    heavier = heavier_keys(config, results, rec) if chosen is not None else []
    if heavier:
        # the size grid's heavier flywheels, only when no lighter one reached the target
        later(f"{POINTS_DIR}-operability-{unit_tag(chosen)}", chosen, heavier)
    results[RECOMMENDATION] = {"ok": True, "status": "ok", "error": None, "value": rec,
                               "figures": [], "seconds": 0.0}
    return results, keys, recorded


#: The phase-1 parts the candidate units come from (studies.study.recommend.candidates).
def candidate_keys(config: StudyConfig) -> list[str]:
    """The first phase's parts that the candidate units come from: the sizing, the co-design
    and the mass-endurance front."""
    return ["sizing", "codesign"] + [k for k in plan_keys(config) if k.startswith("endurance:")]


def first_unit(scenario: Scenario, config: StudyConfig | None = None) -> dict | None:
    """The first unit the study tries on ``scenario`` (the lightest candidate,
    :func:`studies.study.recommend.unit_sequence`), its candidate parts run here in this
    process: what ``tools/ship_tuning.py`` tunes the seas at, keyed as the study keys them."""
    config = config or StudyConfig()
    base = scenario.to_dict()
    results = {}
    for key in candidate_keys(config):
        value = run_part(key, base, config).value
        results[key] = {"ok": True, "value": value}
    seq = unit_sequence(config, results)
    return seq[0] if seq else None


def run_study(scenario: Scenario, out, workers: int | None = None, quiet: bool = False,
              config: StudyConfig | None = None, scheduler: str | None = None,
              retry_failed: bool = False, executor=None) -> dict:
    """Run the parts not yet recorded in ``out`` (all on a new folder), write ``study.json``,
    ``report.md``, ``report.html`` and the figures into ``out``; returns the report dict (the
    content of ``study.json``).

    ``workers``: local processes (1: in this process; default all cores, at most one per
    part); ``scheduler``: a Dask scheduler address or ``"local"`` (see
    :func:`studies.batch.executors.make_executor`); ``retry_failed``: run recorded failed parts
    again; ``executor``: one to use instead (not closed here).
    """
    out = Path(out)
    _check_args(out, workers)
    config = config or StudyConfig()
    own = executor is None
    if own:
        if workers == 1 and not scheduler:
            executor = SerialExecutor()
        else:
            executor = make_executor(scheduler, workers or min(os.cpu_count() or 1,
                                                               len(plan_keys(config))))
    start = time.perf_counter()
    try:
        results, keys, recorded = _phases(scenario, config, out, executor, retry_failed, quiet)
    finally:
        if own:
            executor.close()
    elapsed = time.perf_counter() - start
    sections = _write_figures(out, _build_sections(config, results, scenario))
    runner = (f"the Dask cluster {scheduler}" if scheduler else
              f"{getattr(executor, 'workers', 1)} processes")
    resumed = f" ({recorded} parts recorded by an earlier run)" if recorded else ""
    quick = is_quick(config)
    report = {
        "title": (f"gyrostab study (quick smoke run, its numbers are not answers): "
                  f"{scenario.name}" if quick else f"gyrostab study: {scenario.name}"),
        "intro": (("A quick smoke run (`--quick`): short runs on few cases; its numbers are "
                   "not answers. " if quick else "")
                  + f"{scenario.description or scenario.name}. Computed by gyrostab from the "
                  "scenario below; every number in this report is in study.json beside it. "
                  f"{len(keys)} parts on {runner} in {elapsed:.0f} s{resumed}."
                  + front_cost(config.to_dict(), results)),
        "scenario": scenario.to_dict(),
        "config": config.to_dict(),
        "sections": sections,
        "tasks": {k: {"ok": bool(results.get(k, {}).get("ok")),
                      "status": results[k]["status"] if k in results else "not run",
                      "seconds": results.get(k, {}).get("seconds"),
                      "error": results[k]["error"] if k in results else "not run"}
                  for k in keys},
        "results": {**{k: results[k]["value"] if k in results else None for k in keys},
                    RECOMMENDATION: results[RECOMMENDATION]["value"]},
        "answers": answers(config, results),
        "elapsed_s": elapsed,
    }
    report["exit_status"], report["footer"] = exit_line(report)
    text = to_json(report) + "\n"
    clean = json.loads(text)  # the reports render exactly what the JSON holds
    write_text_atomic(out / "study.json", text)
    write_text_atomic(out / "report.md", render_markdown(clean))
    write_text_atomic(out / "report.html", render_html(clean, out))
    missing = [f for f in linked_files(clean) if not (out / f).exists()]
    if missing:
        raise ParameterError("report", missing, "figures the parts rendered",
                             reason="the report links files that were not written")
    return clean

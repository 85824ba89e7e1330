"""The main job, `gyrostab study`: every analysis of the tool on one craft, as one report.

It composes the pieces (nothing here computes physics): the hull's GZ curve and criteria
(:mod:`studies.commands.gz`), the static sizing and its mass-power front (:mod:`sizing`), the
dynamic co-design, the controller comparison (:mod:`studies.compare`) on the thesis's
disturbed presets and in irregular seas at the three Stockholm sea states, the
mass-endurance front (:mod:`studies.endurance`) and the thesis replication. Independent tasks
run in parallel processes; a task that fails is reported with its error and the study goes
on. Everything lands in ``DIR``: ``study.json`` (every number), ``report.md``, ``report.html``
(figures inline) and the PNG figures.
"""
from __future__ import annotations

import json
import os
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from gyrostab.models.errors import ParameterError
from gyrostab.models.params import Scenario
from gyrostab.studies.common import to_json, write_text_atomic

DEFAULT_SCENARIO = "newt-stockholm"
#: The thesis's Stockholm inner-city sites (Appendix C, Tables 5.3.2-5.3.4): mean period Tz, s.
STOCKHOLM_SITES = (("Lidingobron", 1.6), ("Nacka Strand", 1.9), ("Slussen", 2.0))
STOCKHOLM_HS_M = 0.2
CRITERIA_SETS = ("msa-small-workboat", "imo-is2008-general", "mca-workboat-12b38")


@dataclass(frozen=True)
class StudyConfig:
    """What the study runs: the comparison cases and controllers, the masses of the
    mass-endurance front (kg), run lengths (s). ``QUICK`` is a short smoke run."""

    disturbed_presets: tuple = ("thesis-disturbed-constant", "thesis-disturbed-periodic-wave",
                                "thesis-disturbed-periodic")
    sites: tuple = STOCKHOLM_SITES
    compare_controllers: tuple = ("pole", "lqr", "nmpc", "nmpc-estimated", "locked")
    compare_duration_s: float = 20.0
    endurance_masses_kg: tuple = (2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0)
    endurance_controllers: tuple = ("pole", "nmpc")
    endurance_duration_s: float | None = None  # None: the design preset's duration
    sizing_front_points: int = 12
    replication_sections: tuple = ("chapter4", "sizing", "chapter5")
    stability_presets: tuple | None = None  # None: every preset
    stability_duration_s: float = 10.0

    def to_dict(self) -> dict:
        return asdict(self)


QUICK = StudyConfig(disturbed_presets=("thesis-disturbed-periodic-wave",),
                    sites=STOCKHOLM_SITES[:1], compare_controllers=("pole", "nmpc", "locked"),
                    compare_duration_s=3.0, endurance_masses_kg=(2.0, 20.0),
                    endurance_controllers=("pole",), endurance_duration_s=3.0,
                    sizing_front_points=4, replication_sections=("sizing",),
                    stability_presets=("thesis-water-a",), stability_duration_s=2.0)


# ============================================================================ the tasks
# Each task takes plain data (picklable) and the output folder, writes its figures there and
# returns a JSON-ready dict.

def task_stability(scenario_dict: dict, out: str) -> dict:
    from gyrostab.models.scenario import scenario_from_dict
    from gyrostab.studies.commands.gz import analyse, plot_single

    s = scenario_from_dict(scenario_dict)
    v = s.vessel
    sets = {}
    for name in CRITERIA_SETS:
        sets[name] = analyse(v.hull, s.displacement_kg, v.kg, v.lcg_m, v.length, v.width,
                             v.height, criteria=name)
    base = sets[CRITERIA_SETS[0]]
    plot_single(base, os.path.join(out, "stability_gz.png"))
    keep = ("hull", "displacement_kg", "kg_m", "draught_m", "trim_deg", "gm0_m", "kb_m", "bm_m",
            "waterplane_area_m2", "max_gz_m", "angle_of_max_gz_deg", "vanishing_angle_deg")
    return {"summary": {k: base.get(k) for k in keep},
            "curve": {"angles_deg": base["angles_deg"], "gz_m": base["gz_m"]},
            "criteria": {name: {"criteria": r["criteria"], "passes": r["passes"],
                                "required_gz_added_m": r["required_gz_added_m"],
                                "binding_criterion": r["binding_criterion"],
                                "reason": r["required_gz_added_reason"]}
                         for name, r in sets.items()},
            "figures": [{"file": "stability_gz.png",
                         "caption": "GZ curve of the hull at the study's loading"}]}


def task_sizing(scenario_dict: dict, out: str, front_points: int = 12) -> dict:
    from gyrostab.models.scenario import scenario_from_dict
    from gyrostab.sizing.options import SizingOptions
    from gyrostab.sizing.pareto import pareto_front
    from gyrostab.sizing.plots import plot_front, plot_gz
    from gyrostab.sizing.static import solve_static

    s = scenario_from_dict(scenario_dict)
    options = SizingOptions()
    res = solve_static(s, options)
    figures = []
    if res.status == "optimal":
        plot_gz(res, os.path.join(out, "sizing_gz.png"))
        figures.append({"file": "sizing_gz.png", "caption": "GZ of the hull with and without "
                        "the sized gyro's added lever, against the criteria"})
    front = pareto_front(s, options, points=front_points)
    plot_front(front, os.path.join(out, "sizing_front.png"))
    figures.append({"file": "sizing_front.png",
                    "caption": "Flywheel mass against spin-loss power (epsilon-constraint)"})
    return {"static": res.to_dict(), "front": front.to_dict(), "figures": figures}


def task_codesign(scenario_dict: dict, out: str) -> dict:
    from gyrostab.models.scenario import scenario_from_dict
    from gyrostab.sizing.dynamic import solve_dynamic, verify_in_simulator
    from gyrostab.sizing.plots import plot_orbit

    s = scenario_from_dict(scenario_dict)
    res = solve_dynamic(s)
    figures, check = [], None
    if res.status == "optimal":
        check = verify_in_simulator(res, s)
        plot_orbit(res, os.path.join(out, "codesign_orbit.png"))
        figures.append({"file": "codesign_orbit.png", "caption": "Co-designed flywheel: roll, "
                        "precession and gimbal torque over one period of the design wave"})
    return {"result": res.to_dict(), "verification": check, "figures": figures}


def task_compare(scenario_dict: dict, out: str, tag: str, title: str, controllers: tuple,
                 duration: float) -> dict:
    from gyrostab.models.scenario import scenario_from_dict
    from gyrostab.studies.compare import compare
    from gyrostab.studies.plots_compare import plot_comparison

    s = scenario_from_dict(scenario_dict)
    res = compare(s, controllers, duration)
    fig = f"compare_{tag}.png"
    plot_comparison(res, os.path.join(out, fig))
    return {"tag": tag, "title": title, "scenario": s.name, **res.to_dict(),
            "figures": [{"file": fig, "caption": f"Controllers compared: {title}"}]}


def task_endurance(scenario_dict: dict, out: str, mass: float, controllers: tuple,
                   duration: float | None) -> dict:
    from gyrostab.models.scenario import replace, scenario_from_dict
    from gyrostab.studies.endurance import endurance_metrics

    s = replace(scenario_from_dict(scenario_dict), gyro={"mass": float(mass)})
    return endurance_metrics(s, controllers, duration)


def task_nmpc_stability(preset: str, out: str, duration: float) -> dict:
    from gyrostab.studies.nmpc_stability import run_preset

    row, _ = run_preset(preset, duration=duration)
    return row


def task_replication(section: str, out: str) -> dict:
    import importlib

    module = importlib.import_module(f"gyrostab.studies.replication.{section}")
    return {"section": section, "rows": [r.to_dict() for r in module.rows()]}


# ============================================================================ running
def _run(fn, *args):
    """Run a task, timing it; a failure becomes ``{"error": ...}`` (the study goes on)."""
    start = time.perf_counter()
    try:
        value = fn(*args)
        return {"ok": True, "value": value, "seconds": time.perf_counter() - start}
    except Exception as exc:  # noqa: BLE001 - recorded in the report
        return {"ok": False, "error": f"{type(exc).__name__}: {exc}",
                "trace": traceback.format_exc(limit=6), "seconds": time.perf_counter() - start}


def sea_tag(site: str) -> str:
    return "sea-" + site.lower().replace(" ", "-")


def stability_presets(config: StudyConfig) -> tuple:
    """The presets of the NMPC stability table (all built-in ones by default)."""
    from gyrostab.models.scenario import preset_names

    return tuple(config.stability_presets if config.stability_presets is not None
                 else preset_names())


def compare_keys(config: StudyConfig) -> list[str]:
    """Task keys of the comparisons, in report order: the thesis presets, then the seas."""
    return [f"compare:{n}" for n in config.disturbed_presets] + \
        [f"compare:{sea_tag(site)}" for site, _ in config.sites]


def plan(scenario: Scenario, config: StudyConfig) -> list[tuple[str, object, tuple]]:
    """The study's tasks: (key, function, arguments without the output folder)."""
    from gyrostab.models.scenario import load_scenario, replace

    base = scenario.to_dict()
    cmp = (config.compare_controllers, config.compare_duration_s)
    tasks = [("stability", task_stability, (base,)),
             ("sizing", task_sizing, (base, config.sizing_front_points))]
    design = replace(scenario, wave={"kind": "regular"})
    tasks.append(("codesign", task_codesign, (design.to_dict(),)))
    for name in config.disturbed_presets:
        tasks.append((f"compare:{name}", task_compare,
                      (load_scenario(name).to_dict(), name, f"preset {name}", *cmp)))
    for site, tz in config.sites:
        sea = replace(scenario, wave={"kind": "irregular", "height": STOCKHOLM_HS_M,
                                      "period": tz})
        tag = sea_tag(site)
        tasks.append((f"compare:{tag}", task_compare,
                      (sea.to_dict(), tag, f"{site}: irregular sea Hs {STOCKHOLM_HS_M} m, "
                                            f"Tz {tz} s", *cmp)))
    design_case = load_scenario("design-wave-hold").to_dict()
    for m in config.endurance_masses_kg:
        tasks.append((f"endurance:{m:g}", task_endurance,
                      (design_case, m, config.endurance_controllers,
                       config.endurance_duration_s)))
    for section in config.replication_sections:
        tasks.append((f"replication:{section}", task_replication, (section,)))
    for preset in stability_presets(config):
        tasks.append((f"nmpc-stability:{preset}", task_nmpc_stability,
                      (preset, config.stability_duration_s)))
    return tasks


def _with_out(args: tuple, out: Path) -> tuple:
    """Every task takes the output folder as its second argument."""
    return args[:1] + (str(out),) + args[1:]


def run_tasks(tasks, out: Path, workers: int | None, progress=None) -> dict:
    """Run the tasks on ``workers`` processes (1: in this process); results by key."""
    results: dict = {}
    if workers == 1:
        for key, fn, args in tasks:
            results[key] = _run(fn, *_with_out(args, out))
            if progress:
                progress(key, results[key])
        return results
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(_run, fn, *_with_out(args, out)): key for key, fn, args in tasks}
        for fut in as_completed(futures):
            key = futures[fut]
            results[key] = fut.result()
            if progress:
                progress(key, results[key])
    return results


# ============================================================================ the study
def _progress_printer(total: int, quiet: bool):
    import sys

    done = [0]
    start = time.perf_counter()

    def report(key, result):
        done[0] += 1
        if quiet:
            return
        state = "ok" if result["ok"] else "FAILED: " + result["error"][:120]
        sys.stderr.write(f"[{done[0]:2d}/{total}] {time.perf_counter() - start:6.1f} s  "
                         f"{key} ({result['seconds']:.1f} s) {state}\n")

    return report


def run_study(scenario: Scenario, out, workers: int | None = None, quiet: bool = False,
              config: StudyConfig | None = None) -> dict:
    """Run every task, write ``study.json``, ``report.md``, ``report.html`` and the figures
    into ``out``; returns the report dict (the content of ``study.json``)."""
    from gyrostab.studies.report import linked_files, render_html, render_markdown
    from gyrostab.studies.study_report import BUILDERS

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ParameterError("--out", str(out), "a directory (or a path to create one)")
    if workers is not None and workers < 1:
        raise ParameterError("--workers", workers, "an integer >= 1")
    out.mkdir(parents=True, exist_ok=True)
    config = config or StudyConfig()
    tasks = plan(scenario, config)
    start = time.perf_counter()
    workers = workers or min(os.cpu_count() or 1, 2 * len(tasks))
    results = run_tasks(tasks, out, workers, _progress_printer(len(tasks), quiet))
    results["_out"] = str(out)
    results["_config"] = config
    sections = []
    for build in BUILDERS:
        try:
            sections.append(build(results, scenario))
        except Exception as exc:  # noqa: BLE001 - a broken section is reported, not fatal
            sections.append({"id": build.__name__, "title": build.__name__, "text": "",
                             "tables": [], "figures": [], "data": {},
                             "error": f"{type(exc).__name__}: {exc}"})
    elapsed = time.perf_counter() - start
    report = {
        "title": f"gyrostab study: {scenario.name}",
        "intro": (f"{scenario.description or scenario.name}. Computed by gyrostab from the "
                  "scenario below; every number in this report is in study.json beside it. "
                  f"{len(tasks)} tasks on {workers} processes in {elapsed:.0f} s."),
        "scenario": scenario.to_dict(),
        "config": config.to_dict(),
        "sections": sections,
        "tasks": {k: {"ok": r["ok"], "seconds": r["seconds"], "error": r.get("error")}
                  for k, r in results.items() if not k.startswith("_")},
        "results": {k: r.get("value") for k, r in results.items() if not k.startswith("_")},
        "elapsed_s": elapsed,
        "footer": "Limits: roll only, zero forward speed, no hydrodynamic roll damping or "
                  "added inertia (as the thesis); constant flywheel spin; Froude-Krylov wave "
                  "moments without diffraction.",
    }
    text = to_json(report) + "\n"
    clean = json.loads(text)  # the reports render exactly what the JSON holds
    write_text_atomic(out / "study.json", text)
    write_text_atomic(out / "report.md", render_markdown(clean))
    write_text_atomic(out / "report.html", render_html(clean, out))
    missing = [f for f in linked_files(clean) if not (out / f).exists()]
    if missing:
        raise ParameterError("report", missing, "figures the tasks wrote",
                             reason="the report links files that were not written")
    return clean

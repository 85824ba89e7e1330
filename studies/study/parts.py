"""The parts of `gyrostab study`: its configuration, its plan of part keys and the runner of
each part (GZ and criteria, static sizing, co-design, a comparison, a mass-endurance point,
the NMPC stability row, a replication section).

A part is a point of a parameter study (:mod:`studies.batch.executors` runs it, ``what = "study"``):
:func:`run_part` takes the part's key, the study's base scenario (a dict) and its configuration
(a dict) and returns a :class:`PartResult`. Figures are rendered by the runner to PNG bytes
(base64) so that a part run on another machine brings its figures back; the study writes them.
"""
from __future__ import annotations

import base64
import importlib
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

from gyrostab.models.config.scenario import load_scenario, preset_names, scenario_from_dict
from gyrostab.models.craft import Craft
from gyrostab.models.errors import ParameterError
from gyrostab.sizing.options import SizingOptions
from gyrostab.sizing.pareto import pareto_front
from gyrostab.sizing.static import solve_static
from gyrostab.studies.analyses.endurance import front_window
from gyrostab.studies.analyses.stability import analyse_craft
from gyrostab.studies.plots.gz import plot_single
from gyrostab.studies.plots.sizing import plot_front, plot_gz, plot_orbit
from gyrostab.studies.study.operability import NEED_KEY
from gyrostab.studies.study.operability import known_key as known_operability_key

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
    compare_controllers: tuple = ("pole", "lqr", "brake", "nmpc", "nmpc-estimated", "locked")
    #: Run length (s) of the comparisons on the thesis's presets: their releases, as the thesis.
    compare_duration_s: float = 20.0
    #: The seas' stationary records (docs/study.md#stationary-records): the relative standard
    #: error of the mean locked roll standard deviation they are sized for (0.1: a 95 %
    #: interval of about +-20 % on the locked roll, +-5 to 10 % on the stabilised ones, whose
    #: broader roll spectra converge faster), or a fixed run of ``sea_duration_s`` instead.
    sea_record_error: float = 0.1
    sea_duration_s: float | None = None
    #: The settings of the comparisons and the mass-endurance front (docs/controllers.md#tuning):
    #: "tuned" the tuned ones (the user's cache, else the shipped data, else tuned in the part);
    #: "cached" the tuned ones where the cache or the shipped data have them (never tuning);
    #: "default" the scenario's own. Knobs the scenario sets itself are always kept.
    compare_settings: str = "tuned"
    #: The front's flywheel masses (kg): from below the lightest that meets the comfort
    #: criterion on NEWT (0.5 and 1 kg do not) to twice the thesis's 20 kg, about doubling.
    endurance_masses_kg: tuple = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0)
    endurance_controllers: tuple = ("pole", "lqr", "brake", "nmpc")
    endurance_duration_s: float | None = None  # None: each sea's stationary record
    sizing_front_points: int = 12
    replication_sections: tuple = ("chapter4", "sizing", "chapter5")
    stability_presets: tuple | None = None  # None: every preset
    stability_duration_s: float = 10.0
    codesign_roll_target_deg: float = 3.0    # the co-design's roll amplitude target, deg
    codesign_precession_bound_deg: float = 70.0
    codesign_refinements: int = 3            # re-solves with tightened targets at most
    #: The criteria set the recommended unit must meet at its loading, without crediting the
    #: device (IS Code 2008 A 2.1.3); one of :data:`CRITERIA_SETS`.
    stability_criteria: str = CRITERIA_SETS[0]
    #: The comfort criterion in every sea: NORDFORSK 1987's RMS roll for this kind of work
    #: (``models.operability.criteria.NORDFORSK_WORK``; transit passengers: 2.5 deg), or a
    #: given limit ``comfort_rms_roll_deg`` (deg) instead.
    comfort: str = "transit-passengers"
    comfort_rms_roll_deg: float | None = None
    #: Units tried at most (studies.study.recommend: the candidates from the lightest, then
    #: the heaviest scaled by 1.5).
    unit_steps: int = 4
    #: The damping scales of the sensitivity beside the default (``damping.scale``).
    damping_scales: tuple = (0.5, 2.0)
    #: The operability (docs/study.md#operability) over the scenario's ``[operation]`` (route,
    #: climate, criteria): the target share of time the size answer asks of a unit with the
    #: recommended controller (percent; an owner's choice per mission, this default the
    #: project's), the size grid's flywheels (kg; None: the mass-endurance front's), the most
    #: deciding sea states run in the time domain per controller at the recommended unit and
    #: per grid flywheel (the likeliest first; the rest keep the linearised law's verdict and
    #: bound the answer), fixed time-domain records (s; None: each state's stationary record)
    #: and ``--set`` items on the operation for the study's operability parts.
    operability_target_pct: float = 95.0
    operability_masses_kg: tuple | None = None
    operability_points: int = 4
    operability_grid_points: int = 2
    operability_record_s: float | None = None
    operability_burn_in_s: float | None = None
    operability_set: tuple = ()

    def to_dict(self) -> dict:
        """The fields as a JSON-ready dict (tuples stay tuples; :func:`config_from_dict`
        reads it back)."""
        return asdict(self)


QUICK = StudyConfig(disturbed_presets=("thesis-disturbed-periodic-wave",),
                    sites=STOCKHOLM_SITES[:1], compare_controllers=("pole", "nmpc", "locked"),
                    compare_duration_s=3.0, sea_duration_s=3.0, endurance_masses_kg=(2.0, 20.0),
                    endurance_controllers=("pole",), endurance_duration_s=3.0,
                    sizing_front_points=4, replication_sections=("sizing",),
                    stability_presets=("thesis-water-a",), stability_duration_s=2.0,
                    unit_steps=2, compare_settings="cached",
                    operability_masses_kg=(20.0,), operability_points=1,
                    operability_grid_points=1,
                    operability_record_s=20.0, operability_burn_in_s=5.0,
                    operability_set=("operation.headings_deg=[90.0]",
                                     "operation.climate.calm_hs_m=0.15"))


#: StudyConfig.compare_settings -> the ``tuned`` mode of :func:`studies.analyses.compare.compare`.
SETTINGS_MODES = {"tuned": True, "cached": "cached", "default": False}


def _tuples(value):
    return tuple(_tuples(v) for v in value) if isinstance(value, (list, tuple)) else value


def config_from_dict(d: dict) -> StudyConfig:
    """The :class:`StudyConfig` of ``to_dict()`` (lists back to tuples)."""
    if isinstance(d, StudyConfig):
        return d
    names = set(StudyConfig.__dataclass_fields__)
    unknown = sorted(set(d) - names)
    if unknown:
        raise ParameterError("config", unknown[0], "one of " + ", ".join(sorted(names)),
                             reason="unknown study configuration key")
    if d.get("compare_settings", "tuned") not in SETTINGS_MODES:
        raise ParameterError("config.compare_settings", d["compare_settings"],
                             "one of " + ", ".join(repr(m) for m in SETTINGS_MODES))
    if d.get("stability_criteria", CRITERIA_SETS[0]) not in CRITERIA_SETS:
        raise ParameterError("config.stability_criteria", d["stability_criteria"],
                             "one of " + ", ".join(CRITERIA_SETS))
    from gyrostab.models.operability.criteria import NORDFORSK_WORK  # lazy: SciPy

    if d.get("comfort", "transit-passengers") not in NORDFORSK_WORK:
        raise ParameterError("config.comfort", d["comfort"],
                             "one of " + ", ".join(NORDFORSK_WORK))
    limit = d.get("comfort_rms_roll_deg")
    if limit is not None and not (isinstance(limit, (int, float)) and 0 < limit <= 90):
        raise ParameterError("config.comfort_rms_roll_deg", limit, "an RMS roll in (0, 90] deg")
    steps = d.get("unit_steps", 1)
    if not (isinstance(steps, int) and 1 <= steps <= 10):
        raise ParameterError("config.unit_steps", steps, "an integer from 1 to 10")
    _check_operability(d)
    return StudyConfig(**{k: _tuples(v) for k, v in d.items()})


def _check_operability(d: dict) -> None:
    """The operability fields of a configuration dict, each named when out of range."""
    target = d.get("operability_target_pct", 95.0)
    if not (isinstance(target, (int, float)) and 0 < target <= 100):
        raise ParameterError("config.operability_target_pct", target,
                             "a share of time in (0, 100] percent")
    masses = d.get("operability_masses_kg")
    if masses is not None and not (masses and all(
            isinstance(m, (int, float)) and 0 < m <= 1000 for m in masses)):
        raise ParameterError("config.operability_masses_kg", masses,
                             "None or flywheel masses in (0, 1000] kg")
    for key in ("operability_points", "operability_grid_points"):
        n = d.get(key, 0)
        if not (isinstance(n, int) and 0 <= n <= 400):
            raise ParameterError(f"config.{key}", n, "an integer from 0 to 400")
    rec, burn = d.get("operability_record_s"), d.get("operability_burn_in_s")
    if rec is not None and not (isinstance(rec, (int, float)) and 1 <= rec <= 1e5):
        raise ParameterError("config.operability_record_s", rec, "None or a record in "
                             "[1, 1e5] s")
    if (rec is None) != (burn is None) or (
            burn is not None and not (isinstance(burn, (int, float)) and 0 <= burn <= 1e4)):
        raise ParameterError("config.operability_burn_in_s", burn, "a burn-in in [0, 1e4] s "
                             "given with operability_record_s (both None: stationary records)")


# ============================================================================ the plan
def sea_tag(site: str) -> str:
    """The comparison tag of a Stockholm site: ``"Nacka Strand"`` -> ``"sea-nacka-strand"``."""
    return "sea-" + site.lower().replace(" ", "-")


def stability_presets(config: StudyConfig) -> tuple:
    """The presets of the NMPC stability table (all built-in ones by default)."""
    return tuple(config.stability_presets if config.stability_presets is not None
                 else preset_names())


def compare_keys(config: StudyConfig) -> list[str]:
    """Part keys of the comparisons, in report order: the thesis presets, then the seas."""
    return ([f"compare:{n}" for n in config.disturbed_presets]
            + [f"compare:{sea_tag(site)}" for site, _ in config.sites])


def endurance_key(mass_kg: float) -> str:
    """The part key of the mass-endurance point of ``mass_kg`` (kg): ``"endurance:20"``."""
    return f"endurance:{mass_kg:g}"


def plan_keys(config: StudyConfig) -> list[str]:
    """The parts of the study's first phase (the candidates and everything that does not
    depend on the unit), in the order they are handed to the executor: the seas' comparisons
    run later, at each unit tried (:func:`unit_keys`)."""
    return (["stability", "sizing", "codesign"]
            + [f"compare:{n}" for n in config.disturbed_presets]
            + [endurance_key(m) for m in config.endurance_masses_kg]
            + [f"replication:{s}" for s in config.replication_sections]
            + [f"nmpc-stability:{p}" for p in stability_presets(config)]
            + [NEED_KEY])


def sea_compare_keys(config: StudyConfig) -> list[str]:
    """The comparison keys of the study's seas (without a unit)."""
    return [f"compare:{sea_tag(site)}" for site, _ in config.sites]


def unit_tag(unit: dict) -> str:
    """The tag part keys of a unit carry: its flywheel mass, ``"14.8kg"``."""
    return f"{unit['mass_kg']:.4g}kg"


def at_unit(key: str, tag: str) -> str:
    """Part ``key`` run at the unit of tag ``tag`` (:func:`studies.study.recommend.unit_tag`):
    ``"compare:sea-slussen@14.8kg"``; the unit's mass in the key keeps a resumed study right."""
    return f"{key}@{tag}"


def unit_keys(config: StudyConfig, tag: str) -> list[str]:
    """The second phase's parts at one unit: its criteria at its loading and the comparisons
    in the study's seas."""
    return [at_unit("unit-stability", tag)] + [at_unit(k, tag) for k in sea_compare_keys(config)]


def damping_keys(config: StudyConfig, tag: str, controller: str) -> list[str]:
    """The third phase's parts: the sensitivity to the roll damping at the recommended unit,
    per sea and scale (the default 1 and ``config.damping_scales``), with ``controller``."""
    scales = (1.0,) + tuple(s for s in config.damping_scales if s != 1.0)
    return [at_unit(f"damping:{s:g}:{sea_tag(site)}:{controller}", tag)
            for s in scales for site, _ in config.sites]


def _check_key(key: str, config: StudyConfig, base: dict) -> None:
    """A part key of the plan, or of a unit's phase whose unit tag is the base's flywheel."""
    plain, _, tag = key.partition("@")
    if not tag:
        if key in plan_keys(config):
            return
    else:
        own = unit_tag({"mass_kg": float((base.get("gyro") or {}).get("mass", 0.0))})
        kind, _, arg = plain.partition(":")
        known = (plain == "unit-stability" or plain in sea_compare_keys(config)
                 or (kind == "damping" and len(arg.split(":")) == 3)
                 or known_operability_key(kind, arg))
        if known and tag == own:
            return
    raise ParameterError("part", key, "a part of the study's plan: "
                         + ", ".join(plan_keys(config))
                         + ", or a unit's part KEY@MASSkg at the base's flywheel")


# ============================================================================ results
@dataclass(frozen=True)
class PartResult:
    """A part's JSON-ready value and its figures (``file``, ``caption``, ``png_base64``)."""

    key: str
    value: dict
    figures: tuple = ()

    def to_dict(self) -> dict:
        """JSON-ready: the key, the value and the figures (each a dict)."""
        return {"key": self.key, "value": self.value, "figures": [dict(f) for f in self.figures]}


def render_png(plot, obj, file: str, caption: str, title: str | None = None) -> dict:
    """``plot(obj, path)`` (with ``title=title``, the case the figure shows, when given) into a
    temporary file; the figure as ``{file, caption, png_base64}``."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / file
        if title is None:
            plot(obj, str(path))
        else:
            plot(obj, str(path), title=title)
        data = base64.b64encode(path.read_bytes()).decode("ascii")
    return {"file": file, "caption": caption, "png_base64": data}


# ============================================================================ the runners
def task_stability(craft: Craft, config: StudyConfig) -> PartResult:
    """GZ curve at the craft's loading, computed once, and every criteria set on it."""
    analysis = analyse_craft(craft, CRITERIA_SETS)
    base = analysis.report(CRITERIA_SETS[0])
    keep = ("hull", "displacement_kg", "kg_m", "draught_m", "trim_deg", "gm0_m", "kb_m", "bm_m",
            "waterplane_area_m2", "max_gz_m", "angle_of_max_gz_deg", "vanishing_angle_deg")
    value = {"scenario": craft.name, "gyro_mass_kg": craft.gyro.mass,
             "summary": {k: base.get(k) for k in keep},
             "curve": {"angles_deg": base["angles_deg"], "gz_m": base["gz_m"]},
             "criteria": {name: {"criteria": list(v.criteria), "passes": v.passes,
                                 "required_gz_added_m": v.required_gz_added_m,
                                 "binding_criterion": v.binding_criterion, "reason": v.reason,
                                 "required_kg_reduction_m": kg_reduction(analysis, name)}
                          for name, v in analysis.verdicts.items()}}
    case = (f"{craft.name}: hull alone at {base['displacement_kg']:.0f} kg (counts the "
            f"scenario's {craft.gyro.mass:g} kg flywheel)")
    fig = render_png(plot_single, base, "stability_gz.png",
                     f"GZ curve of the hull at the study's loading ({case})", title=case)
    return PartResult("stability", value, (fig,))


def kg_reduction(analysis, set_name: str) -> float | None:
    """The least lowering of KG (m) with which the analysed curve passes ``set_name`` at the
    same displacement (:func:`models.hull.criteria.required_kg_reduction`: GZ + dKG sin(phi),
    GM0 + dKG); None if none up to 2 m does."""
    import numpy as np  # lazy: start-up

    from gyrostab.models.hull.criteria import required_kg_reduction  # lazy: start-up

    c = analysis.curve
    return required_kg_reduction(np.radians(c.angles_deg), c.gz_m,
                                 analysis.upright.get("gm0_m"), set_name,
                                 analysis.downflooding_deg)


def task_unit_stability(craft: Craft, config: StudyConfig, tag: str) -> PartResult:
    """(i) at one unit: the study's criteria set at the loading with the unit aboard (the
    base scenario carries it), crediting nothing for the device (IS Code 2008 A 2.1.3), and
    the KG reduction that would make the hull pass."""
    name = config.stability_criteria
    analysis = analyse_craft(craft, (name,))
    v = analysis.verdicts[name]
    ld = craft.loading
    return PartResult(f"unit-stability@{tag}", {
        "criteria_set": name, "passes": v.passes, "criteria": list(v.criteria),
        "required_gz_added_m": v.required_gz_added_m, "binding_criterion": v.binding_criterion,
        "reason": v.reason, "required_kg_reduction_m": kg_reduction(analysis, name),
        "displacement_kg": ld.displacement_kg, "kg_m": ld.kg_m,
        "gyro_mass_kg": craft.gyro.mass, "unit_mass_kg": craft.gyro.mass + craft.gyro.unit_mass})


def design_seas(craft: Craft, config: StudyConfig) -> list[tuple[str, float]]:
    """(name, wave period s) of the seas the flywheel is sized for beside the stroke-free
    sizing: the craft's own sea, then each Stockholm site's (its Tz)."""
    return ([(f"{craft.name} sea", float(craft.sea.period_s))]
            + [(site, float(tz)) for site, tz in config.sites])


def task_sizing(craft: Craft, config: StudyConfig) -> PartResult:
    """Static sizing (:func:`sizing.static.solve_static`), its mass-power front, and the sizing
    again in each design sea with the stroke constraint (the stroke lasting half the sea's
    period, ``sizing.design_wave_period_s``): how the lightest flywheel moves with the sea."""
    options = SizingOptions()
    res = solve_static(craft, options)
    figures = []
    if res.status == "optimal":
        case = f"{craft.name}: static sizing, {res.displacement_kg:.0f} kg with the sized unit"
        figures.append(render_png(plot_gz, res, "sizing_gz.png", "GZ of the hull with and "
                                  f"without the sized gyro's added lever ({case})", title=case))
    front = pareto_front(craft, options, points=config.sizing_front_points)
    case = f"{craft.name}: flywheel mass against spin-loss power"
    figures.append(render_png(plot_front, front, "sizing_front.png",
                              f"Flywheel mass against spin-loss power, epsilon-constraint "
                              f"({craft.name})", title=case))
    by_sea, solved = [], {}
    for name, period in design_seas(craft, config):
        if period not in solved:  # the stroke depends on the period alone
            solved[period] = solve_static(craft, options.replace(design_wave_period_s=period))
        r = solved[period]
        fw = r.flywheel or {}
        by_sea.append({"sea": name, "wave_period_s": period,
                       "t_required_s": (r.stroke or {}).get("t_required_s"),
                       "status": r.status, "mass_kg": fw.get("mass_kg"),
                       "angular_momentum_Nms": fw.get("angular_momentum_Nms"),
                       "power_W": (r.power_W or {}).get("total"),
                       "spin_up_time_s": r.spin_up_time_s,
                       "binding": ", ".join(r.active_constraints),
                       "criteria_pass": r.criteria_pass, "unit_mass_kg": r.unit_mass_kg,
                       "flywheel": r.flywheel})
    return PartResult("sizing", {"static": res.to_dict(), "front": front.to_dict(),
                                 "by_sea": by_sea}, tuple(figures))


def task_codesign(craft: Craft, config: StudyConfig) -> PartResult:
    """Dynamic co-design in the craft's regular design wave, checked in the simulator and
    refined until it passes or reported failed (:func:`sizing.verified.solve_verified`)."""
    from gyrostab.sizing.options import DynamicOptions  # lazy: start-up
    from gyrostab.sizing.verified import solve_verified  # lazy: SciPy

    design = craft.with_changes(wave={"kind": "regular"})
    dyn = DynamicOptions(roll_target_deg=config.codesign_roll_target_deg,
                         precession_bound_deg=config.codesign_precession_bound_deg)
    out = solve_verified(design, dynamic=dyn, refinements=config.codesign_refinements)
    res = out.result
    figures = []
    if res.status == "optimal":
        verdict = "verified in the simulator" if out.verified else "FAILED its simulated check"
        case = (f"{craft.name} in a regular wave H {design.sea.height_m:g} m, T "
                f"{design.sea.period_s:g} s: {res.mass_kg:.3g} kg, {verdict}")
        figures.append(render_png(plot_orbit, res, "codesign_orbit.png", (
            f"Co-designed flywheel, {case}: roll, precession and gimbal torque over one "
            "period"), title=case))
    return PartResult("codesign", out.to_dict(), tuple(figures))


def sea_changes(tz: float, config: StudyConfig | None = None) -> dict:
    """The scenario section changes of a Stockholm site's sea: irregular, Hs
    :data:`STOCKHOLM_HS_M` m, mean period ``tz`` s, measured over a stationary record sized for
    ``config.sea_record_error`` (default :class:`StudyConfig`'s), or over a fixed run of
    ``config.sea_duration_s`` from the start."""
    config = config or StudyConfig()
    record = ({"record": "stationary", "record_error": config.sea_record_error}
              if config.sea_duration_s is None else
              {"record": "fixed", "duration": config.sea_duration_s, "metrics_start_s": 0.0})
    return {"wave": {"kind": "irregular", "height": STOCKHOLM_HS_M, "period": tz},
            "simulation": record}


def compare_case(tag: str, craft: Craft, config: StudyConfig):
    """(craft, title) of comparison ``tag``: a disturbed thesis preset, or the study's craft in
    the irregular sea of a Stockholm site (Hs :data:`STOCKHOLM_HS_M` m, its Tz s)."""
    if tag in config.disturbed_presets:
        return Craft.from_scenario(load_scenario(tag)), f"preset {tag}"
    for site, tz in config.sites:
        if sea_tag(site) == tag:
            sea = craft.with_changes(**sea_changes(tz, config))
            return sea, f"{site}: irregular sea Hs {STOCKHOLM_HS_M} m, Tz {tz} s"
    raise ParameterError("part", f"compare:{tag}", "a comparison of the study's configuration")


#: Registry names that are the scenario's own ``nmpc`` when its disturbance knowledge is this.
_SAME_AS_NMPC = {"estimated": "nmpc-estimated", "preview": "nmpc-preview"}


def distinct_controllers(case, names) -> tuple:
    """``names`` without the one that would run the scenario's own ``nmpc`` a second time
    (``nmpc-estimated`` when the case's NMPC estimates the disturbance, ``nmpc-preview`` when
    it previews it)."""
    same = _SAME_AS_NMPC.get(case.controller.disturbance)
    if "nmpc" not in names:
        return tuple(names)
    return tuple(n for n in names if n != same)


def task_compare(craft: Craft, config: StudyConfig, tag: str,
                 unit: str | None = None) -> PartResult:
    """The configured controllers on one case (:func:`studies.analyses.compare.compare`); in
    a sea, at the unit ``unit`` (its tag; the base scenario carries the unit)."""
    from gyrostab.studies.analyses.compare import compare  # lazy: start-up (the controllers)
    from gyrostab.studies.plots.compare import plot_comparison  # lazy: matplotlib

    case, title = compare_case(tag, craft, config)
    thesis = tag in config.disturbed_presets  # a release of the thesis's, over its 20 s
    res = compare(case, distinct_controllers(case, config.compare_controllers),
                  config.compare_duration_s if thesis else None,
                  tuned=SETTINGS_MODES[config.compare_settings])
    case_title = title if tag in config.disturbed_presets else (
        f"{case.name}, {title}, {case.gyro.mass:.3g} kg flywheel "
        f"({case.gyro.mass + case.gyro.unit_mass:.3g} kg unit)")
    fig = render_png(plot_comparison, res, f"compare_{tag}.png",
                     f"Controllers compared: {case_title}", title=case_title)
    key = f"compare:{tag}" if unit is None else f"compare:{tag}@{unit}"
    return PartResult(key, {"tag": tag, "title": title, "scenario": case.name,
                            "unit_mass_kg": case.gyro.mass + case.gyro.unit_mass,
                            "roll_limit_deg": case.simulation.roll_limit_deg,
                            "gyro_mass_kg": case.gyro.mass,
                            "controller_info": controller_info(case, res.controllers),
                            "tuning": tuning_info(case, res.controllers, config),
                            **res.to_dict()}, (fig,))


def _tuned_variant(case: Craft, reference: Craft, name: str, config: StudyConfig) -> Craft:
    """``case`` with the settings ``name`` was tuned to on ``reference`` (the same sea at the
    default damping; looked up, never tuned here), or ``case`` itself."""
    from gyrostab.studies.analyses.compare import controller_tuning  # lazy: start-up
    from gyrostab.studies.tuning.tune import tuned_scenario

    mode = SETTINGS_MODES[config.compare_settings]
    r = controller_tuning(reference.scenario, name, "cached" if mode else False)
    return case if r is None else Craft(tuned_scenario(case.scenario, r), reuse=case)


def task_damping(craft: Craft, config: StudyConfig, scale: float, tag: str, controller: str,
                 unit: str) -> PartResult:
    """The sensitivity to the roll damping at one scale (``damping.scale``) in one sea, at the
    unit the base scenario carries: the spectral roll (:func:`studies.analyses.rao.rao`) of the
    locked gyro and the linear laws, and, for a ``controller`` that is not linear, its
    stationary time-domain roll beside the locked one's (:func:`studies.analyses.compare.
    compare`; at the default scale the seas' comparison has it already). Every controller runs
    the settings tuned at the default damping."""
    from gyrostab.mpc.registry import controller_entry  # lazy: start-up
    from gyrostab.studies.analyses.compare import compare, spectral_names  # lazy: start-up
    from gyrostab.studies.analyses.rao import rao  # lazy: SciPy

    reference, _ = compare_case(tag, craft, config)
    case, title = compare_case(tag, craft.with_changes(damping={"scale": float(scale)}), config)
    names = tuple(dict.fromkeys(("locked",) + spectral_names(
        config.compare_controllers + (controller,))))
    spectral = {}
    for n in names:
        r = rao(_tuned_variant(case, reference, n, config), (n,)).controllers[n]
        spectral[n] = {"rms_roll_deg": r.get("rms_roll_deg"), "stable": r.get("stable")}
    time_domain = None
    linear = controller_entry(controller, "controllers").linear
    if controller != "locked" and not linear and scale != 1.0:
        res = compare(_tuned_variant(case, reference, controller, config),
                      (controller, "locked"), None, tuned=False, spectral=False)
        time_domain = {n: {k: m.get(k) for k in ("roll_std_deg", "roll_std_ci95_deg", "held",
                                                  "lost_at_s", "max_abs_precession_deg",
                                                  "roll_reduction_pct")}
                       for n, m in res.to_dict()["controllers"].items()}
    return PartResult(f"damping:{scale:g}:{tag}:{controller}@{unit}", {
        "scale": float(scale), "tag": tag, "title": title, "controller": controller,
        "damping_ratio": _damping_ratio(case), "spectral": spectral, "time_domain": time_domain,
        "unit_mass_kg": case.gyro.mass + case.gyro.unit_mass})


def _damping_ratio(craft: Craft) -> float | None:
    """The locked craft's equivalent roll damping ratio (:meth:`models.craft.Craft.
    damping_ratio`), None where it has none."""
    r = craft.damping_ratio()
    return None if r is None else float(r.damping_ratio)


def tuning_info(case, names, config: StudyConfig) -> dict:
    """Per tuned controller name of a part: where its tuning came from (``origin``: cache,
    shipped or tuned), the objective, budget, seeds, run length (s), the improvement on the
    untuned default (%) and the key (:func:`studies.analyses.compare.controller_tuning`; the lookup
    only, nothing is tuned here that the part did not tune already)."""
    from gyrostab.studies.analyses.compare import controller_tuning  # lazy: start-up

    mode = SETTINGS_MODES[config.compare_settings]
    out = {}
    for name in names:
        r = controller_tuning(case.scenario, name, "cached" if mode else False)
        if r is not None:
            out[name] = {"tuned_as": r.controller, "origin": r.origin,
                         "objective": r.objective, "budget": r.budget, "seeds": list(r.seeds),
                         "duration_s": r.duration_s, "improvement_pct": r.improvement_pct,
                         "key": r.key}
    return out


def controller_info(case, names) -> dict:
    """Per controller name: its description and the disturbance it knows (``"preview"``: the
    wave and wind over the horizon, a perfect forecast; ``"estimated"``: an observer's estimate;
    ``"none"``: feedback on the measured state only; None for a name the registry does not
    hold), from :data:`mpc.registry.CONTROLLERS` and the case's ``controller.disturbance``."""
    from gyrostab.mpc.registry import CONTROLLERS  # lazy: start-up (the controllers)

    out = {}
    for name in names:
        entry = CONTROLLERS.get(name)
        if entry is None:
            out[name] = {"description": None, "disturbance": None}
            continue
        known = (dict(entry.changes).get("disturbance", case.controller.disturbance)
                 if entry.kind == "nmpc" else "none")
        out[name] = {"description": entry.description, "disturbance": known}
    return out


def _front_settings(scenario, controllers, mode) -> tuple[dict, dict]:
    """(controller -> tuned ``[controller]`` changes, controller -> where they came from) of
    ``controllers`` tuned on ``scenario`` (:func:`studies.analyses.compare.controller_tuning`
    in ``mode``, :data:`SETTINGS_MODES`); a controller without a tuning runs its own."""
    from gyrostab.studies.analyses.compare import controller_tuning  # lazy: start-up

    settings, tuning = {}, {}
    for c in controllers:
        r = controller_tuning(scenario, c, mode)
        if r is not None:
            settings[c] = r.settings
            tuning[c] = {"tuned_as": r.controller, "origin": r.origin,
                         "objective": r.objective, "budget": r.budget,
                         "seeds": list(r.seeds), "tuned_at_mass_kg": scenario.gyro.mass,
                         "tuned_on": scenario.name, "settings": r.settings}
    return settings, tuning


def task_endurance(craft: Craft, config: StudyConfig, mass: float) -> PartResult:
    """One mass of the mass-endurance front on the study's craft
    (:func:`studies.analyses.endurance.front_row`): the max-momentum flywheel of ``mass`` kg
    with its whole unit aboard, in the design sea (a regular wave at the craft's roll
    resonance, stepped in height until it separates the front's masses,
    :func:`studies.analyses.design_sea.choose_design_sea`) and in each Stockholm sea over its
    stationary record. With tuned settings (``config.compare_settings``) each controller runs
    the knobs tuned on the craft in its own sea at its own flywheel, in every sea and at this
    mass (the knobs are scale-free; the linear designs are redone on this flywheel's
    linearisation)."""
    from gyrostab.studies.analyses.design_sea import choose_design_sea, design_craft  # lazy
    from gyrostab.studies.analyses.endurance import FrontSea, front_row  # lazy: start-up

    mode = SETTINGS_MODES[config.compare_settings]
    kinds = config.endurance_controllers
    settings, tuning = _front_settings(craft.scenario, kinds, mode)
    sea = choose_design_sea(craft, config.endurance_masses_kg, kinds, settings,
                            config.endurance_duration_s)
    craft_design = design_craft(craft, sea["height_m"], sea["period_s"])
    duration, start = front_window(craft_design, config.endurance_duration_s)
    seas, sea_info = [], {}
    for site, tz in config.sites:
        case = craft.with_changes(**sea_changes(tz, config))
        d, st = front_window(case, config.endurance_duration_s)
        # The knobs tuned on the craft in its own sea serve every sea: the front's candidates
        # decide the unit the seas' comparisons (and their tunings) run at, so the front may
        # not depend on those.
        seas.append(FrontSea(sea_tag(site), case, d, st, settings))
        sea_info[sea_tag(site)] = {"site": site, "kind": "irregular",
                                   "height_m": STOCKHOLM_HS_M, "period_s": tz,
                                   "duration_s": d, "metrics_start_s": st, "tuning": tuning}
    row = front_row(mass, kinds, FrontSea("", craft_design, duration, start, settings), seas)
    return PartResult(endurance_key(mass), {
        "row": row, "tuning": tuning, "seas": sea_info,
        "design": {"preset": craft.name, "description": sea["why"],
                   "poles": list(craft.controller.poles or ()), "duration_s": duration,
                   "metrics_start_s": start, "record": craft.simulation.record,
                   "wave_height_m": sea["height_m"], "wave_period_s": sea["period_s"],
                   "roll_limit_deg": craft.simulation.roll_limit_deg,
                   "gyro_mass_kg": craft.gyro.mass, "design_sea": sea}})


def task_nmpc_stability(craft: Craft, config: StudyConfig, preset: str) -> PartResult:
    """The default NMPC on one preset (:func:`studies.analyses.nmpc_stability.run_preset`)."""
    from gyrostab.studies.analyses.nmpc_stability import run_preset  # lazy: start-up (SciPy)

    row, _ = run_preset(preset, duration=config.stability_duration_s)
    return PartResult(f"nmpc-stability:{preset}", row)


def task_replication(craft: Craft, config: StudyConfig, section: str) -> PartResult:
    """The rows of one section of the thesis replication (:mod:`studies.replication`)."""
    module = importlib.import_module(f"gyrostab.studies.replication.{section}")
    return PartResult(f"replication:{section}",
                      {"section": section, "rows": [r.to_dict() for r in module.rows()]})


def task_operability(craft: Craft, config: StudyConfig, key: str) -> PartResult:
    """An operability part (:mod:`studies.study.operability`): the locked craft's at the
    scenario's loading (``operability:need``), a controller's at the recommended unit
    (``operability:CONTROLLER:SEA@UNIT``) or the size grid's at one flywheel
    (``operability-mass:MASS:CONTROLLER:SEA@UNIT``)."""
    from gyrostab.studies.study import operability as op  # lazy: SciPy

    plain = key.partition("@")[0]
    kind, _, arg = plain.partition(":")
    mode = SETTINGS_MODES[config.compare_settings]
    if key == NEED_KEY:
        r = op.task_need(craft, config, render_png)
    elif kind == "operability":
        name, sea = arg.split(":")
        r = op.task_controller(craft, config, name, compare_case(sea, craft, config)[0], mode)
    else:
        mass, names, sea = arg.split(":")
        r = op.task_mass(craft, config, float(mass), tuple(names.split("+")),
                         compare_case(sea, craft, config)[0], mode)
    return PartResult(key, r["value"], tuple(r["figures"]))


def run_part(key: str, base: dict, config) -> PartResult:
    """Run part ``key`` of the study of scenario ``base`` (a dict) and configuration
    ``config`` (a :class:`StudyConfig` or its dict); raises when the part fails."""
    config = config_from_dict(config)
    _check_key(key, config, base)
    craft = Craft.from_scenario(scenario_from_dict(base, "study scenario"))
    plain, _, tag = key.partition("@")
    kind, _, arg = plain.partition(":")
    runner = PARTS[kind]
    if kind == "endurance":
        return runner(craft, config, float(arg))
    if kind == "damping":
        scale, sea, controller = arg.split(":")
        return runner(craft, config, float(scale), sea, controller, tag)
    if kind.startswith("operability"):
        return runner(craft, config, key)
    if tag:
        return runner(craft, config, arg, tag) if arg else runner(craft, config, tag)
    return runner(craft, config, arg) if arg else runner(craft, config)


#: Part kind (the key before ``:``) -> its runner ``(craft, config[, argument]) -> PartResult``.
PARTS = {"stability": task_stability, "sizing": task_sizing, "codesign": task_codesign,
         "compare": task_compare, "endurance": task_endurance,
         "replication": task_replication, "nmpc-stability": task_nmpc_stability,
         "unit-stability": task_unit_stability, "damping": task_damping,
         "operability": task_operability, "operability-mass": task_operability}

"""The summary's answer (c) and its flags on constructed comparison results: the ranking over
the seas, the forecast caveat, controllers the registry does not know, lost runs, steady heels."""
from gyrostab.studies.study.answers import RECOMMENDATION
from gyrostab.studies.study.parts import StudyConfig
from gyrostab.studies.study.summary import failed_checks, summary

SEAS = (("Slussen", 2.0), ("Nacka Strand", 1.9))


def _metrics(std, prec, energy, held=True, lost=None, mean=1.0):
    return {"held": held, "lost_at_s": lost, "roll_std_deg": std, "mean_roll_deg": mean,
            "max_abs_precession_deg": prec, "motor_energy_J": energy, "diverged": False}


def _compare(tag, title, controllers, info):
    return {"ok": True, "status": "ok", "error": None, "figures": [], "seconds": 1.0,
            "value": {"tag": tag, "title": title, "precession_bound_deg": 70.0,
                      "roll_limit_deg": 10.0, "controllers": controllers,
                      "controller_info": info}}


INFO = {"nmpc": {"description": "NMPC", "disturbance": "preview"},
        "nmpc-estimated": {"description": "NMPC, observer", "disturbance": "estimated"},
        "pole": {"description": "pole placement", "disturbance": "none"},
        "locked": {"description": "locked", "disturbance": "none"}}


def _results(extra_controller=None):
    results = {}
    for i, (site, _) in enumerate(SEAS):
        ctrl = {"nmpc": _metrics(0.5 + i, 60.0, 10.0),
                "nmpc-estimated": _metrics(0.8 + i, 50.0, 12.0),
                "pole": _metrics(0.4, 95.0, 30.0, held=i == 0, lost=None if i == 0 else 2.5),
                "locked": _metrics(4.0 + i, 0.0, 0.0, mean=8.0)}
        if extra_controller:
            ctrl[extra_controller] = _metrics(0.3 + i, 40.0, 8.0, mean=6.5)
        tag = "sea-" + site.lower().replace(" ", "-")
        results[f"compare:{tag}@{UNIT}"] = _compare(tag, site, ctrl, INFO)
    results[RECOMMENDATION] = {"ok": True, "value": {
        "shown_tag": UNIT, "comfort": {"rms_roll_deg": 2.5, "source": "NORDFORSK 1987"},
        "controller": {}, "recommended": None, "steps": [], "candidates": [],
        "damping_sensitivity": None}}
    return results


#: The unit tag the constructed comparisons ran at.
UNIT = "2kg"


def _sea_parts(results):
    return [k for k in results if k != RECOMMENDATION]


CONFIG = StudyConfig(disturbed_presets=(), sites=SEAS, endurance_masses_kg=(),
                     replication_sections=(), stability_presets=())


def test_the_best_held_controller_with_the_forecast_caveat():
    s = summary(CONFIG, _results())
    c = next(b for b in s["text"].split("\n\n") if b.startswith("**(c)"))
    # pole has the lowest roll but lost its gyro in Nacka Strand: not ranked
    assert "`nmpc` (NMPC): roll std 0.5, 1.5 deg, precession margin 10, 10 deg" in c
    assert "upper bound" in c and "Without a forecast the best is `nmpc-estimated`" in c
    assert "Lost or over a limit in some sea: pole." in c
    assert "compare_sea-slussen.png" in c and "compare_sea-nacka-strand.png" in c
    rows = s["tables"][-1]["rows"]
    assert [r["precession_margin_deg"] for r in rows if r["controller"] == "pole"] == [-25.0,
                                                                                         -25.0]
    # a lost gyro is a result in the table, not a failed check of the tool
    assert not any("lost its gyro" in f for f in s["checks_failed"]) and s["failed"] == []
    # parts the configuration plans but the results lack are flagged as not run
    assert "part stability: not run" in s["checks_failed"]
    assert "(a) Does this hull need a gyro?** Cannot say: the stability part not run" in s["text"]


def test_a_controller_the_registry_does_not_know_flows_in():
    s = summary(CONFIG, _results("nmpc-tuned"))
    c = next(b for b in s["text"].split("\n\n") if b.startswith("**(c)"))
    assert "`nmpc-tuned` (no description in the results): roll std 0.3, 1.3 deg" in c
    assert "do not say which disturbance it knew" in c
    heel = next(b for b in s["text"].split("\n\n") if b.startswith("**Steady heel"))
    assert "`nmpc-tuned` held in Slussen with a mean roll of 6.5 deg" in heel
    assert "locked" not in heel   # only NMPC runs are flagged


def test_metrics_that_carry_their_own_description_win():
    results = _results("nmpc-tuned")
    for key in _sea_parts(results):
        m = results[key]["value"]["controllers"]["nmpc-tuned"]
        m.update(description="NMPC with tuned weights", disturbance="estimated")
    s = summary(CONFIG, results)
    c = next(b for b in s["text"].split("\n\n") if b.startswith("**(c)"))
    assert "`nmpc-tuned` (NMPC with tuned weights)" in c
    assert "needs no wave forecast (disturbance knowledge: estimated)" in c


def test_failed_parts_are_listed():
    results = _results()
    results[f"compare:sea-slussen@{UNIT}"] = {"ok": False, "status": "failed", "error": "boom",
                                      "value": None, "figures": [], "seconds": 1.0}
    checks = failed_checks(CONFIG, results)
    assert {"check": "part compare:sea-slussen@2kg", "detail": "failed: boom"} in checks
    s = summary(CONFIG, results)
    assert "In Nacka Strand:" in s["text"]


def _tuning(budget, seeds=(1, 2), origin="shipped"):
    return {"tuned_as": "x", "origin": origin, "objective": "roll-std", "budget": budget,
            "seeds": list(seeds), "duration_s": 10.0, "improvement_pct": 10.0, "key": "k"}


def _tuned_results():
    results = _results()
    for key in _sea_parts(results):
        v = results[key]["value"]
        v["tuning"] = {"pole": _tuning(40), "nmpc": _tuning(6),
                       "nmpc-estimated": _tuning(6)}
        for name, m in v["controllers"].items():
            m["settings"] = "tuned" if name in v["tuning"] else "default"
    return results


def _block(s, head):
    return next(b for b in s["text"].split("\n\n") if b.startswith(head))


def test_the_controller_answer_says_how_they_were_tuned():
    s = summary(CONFIG, _tuned_results())
    c = _block(s, "**(c)")
    assert "ran tuned settings, each tuned on its own sea (objective roll-std" in c
    assert "evaluations per family: `pole` 40, `nmpc` 6, `nmpc-estimated` 6" in c
    assert "wave seeds 1, 2" in c and "the tuned settings shipped with gyrostab" in c
    # the budgets printed are the JSON's, with their paths
    paths = [u["path"] for u in s["data"]["numbers"]]
    assert ["compare:sea-slussen@2kg", "tuning", "pole", "budget"] in paths
    rows = s["tables"][-1]["rows"]
    assert {r["settings"] for r in rows if r["controller"] == "pole"} == {"tuned"}
    assert {r["settings"] for r in rows if r["controller"] == "locked"} == {"default"}


def test_untuned_study_says_so_and_a_preview_nmpc_is_an_upper_bound():
    import dataclasses

    config = dataclasses.replace(CONFIG, compare_settings="default")
    results = _results()
    for key in _sea_parts(results):  # the preview NMPC is not the best here: the estimated one
        results[key]["value"]["controllers"]["nmpc"]["roll_std_deg"] = 5.0
    c = _block(summary(config, results), "**(c)")
    assert "ran the scenario's own settings, untuned" in c
    assert "`nmpc` knew the wave and wind over its horizon (preview): an upper bound that " \
           "assumes a perfect wave forecast" in c
    assert "`nmpc-estimated` (NMPC, observer)" in c.split("In ")[1]


def _endurance(mass, held):
    row = {"mass_kg": mass, "angular_momentum_Nms": 100.0 * mass, "power_W": 10.0 * mass,
           "spin_up_time_s": 60.0, "pole.held": held, "pole.endurance_s": 20.0 if held else 3.0,
           "nmpc.held": True, "nmpc.endurance_s": 20.0}
    design = {"preset": "design-wave-hold", "description": "d", "poles": [-20.0] * 4,
              "duration_s": 20.0, "wave_height_m": 0.6, "wave_period_s": 1.9,
              "roll_limit_deg": 10.0, "gyro_mass_kg": 20.0}
    return {"ok": True, "status": "ok", "error": None, "figures": [], "seconds": 30.0,
            "value": {"row": row, "design": design,
                      "tuning": {"pole": _tuning(40), "nmpc": _tuning(6, seeds=(0,))}}}


def test_the_fronts_lightest_held_mass_is_a_candidate_unit():
    from gyrostab.studies.study.recommend import candidates, unit_factor

    config = StudyConfig(disturbed_presets=(), sites=SEAS, endurance_masses_kg=(5.0, 10.0),
                         endurance_controllers=("pole", "nmpc"), replication_sections=(),
                         stability_presets=())
    results = {**_tuned_results(), "endurance:5": _endurance(5.0, False),
               "endurance:10": _endurance(10.0, True)}
    for key in ("endurance:5", "endurance:10"):
        results[key]["value"]["row"].update(radius_m=0.1, thickness_m=0.02, spin_rad_s=900.0)
    (front,) = candidates(config, results)
    assert front["candidate"] == "front's lightest held mass" and front["mass_kg"] == 5.0
    assert abs(front["unit_mass_kg"] - 5.0 * unit_factor()) < 1e-9
    assert abs(unit_factor() - 3.77) < 0.01   # Seakeeper 1's unit over its flywheel
    b = _block(summary(config, results), "**(b)")
    assert "No unit tried meets the comfort criterion" in b


def _with_seas(entry, stds, held=True):
    """``entry``'s row with the front's sea keys: ``stds`` the roll std (deg) per sea of
    :data:`SEAS` for both controllers."""
    row = entry["value"]["row"]
    row.update(radius_m=0.1, thickness_m=0.02, spin_rad_s=900.0)
    for (site, _), std in zip(SEAS, stds, strict=True):
        tag = "sea-" + site.lower().replace(" ", "-")
        for c in ("pole", "nmpc"):
            row.update({f"{tag}.{c}.held": held, f"{tag}.{c}.roll_std_deg": std})
    return entry


def test_the_fronts_lightest_comfortable_mass_is_the_candidate_not_the_lightest_held():
    from gyrostab.studies.study.recommend import FRONT_CANDIDATE, candidates

    config = StudyConfig(disturbed_presets=(), sites=SEAS, endurance_masses_kg=(1.0, 5.0, 10.0),
                         endurance_controllers=("pole", "nmpc"), replication_sections=(),
                         stability_presets=())
    # every mass holds; 1 kg rolls 6 deg in the second sea, 5 kg exactly at the 2.5 deg limit
    results = {"endurance:1": _with_seas(_endurance(1.0, True), (2.0, 6.0)),
               "endurance:5": _with_seas(_endurance(5.0, True), (2.0, 2.5)),
               "endurance:10": _with_seas(_endurance(10.0, True), (1.0, 1.5))}
    (front,) = candidates(config, results)
    assert front["candidate"] == FRONT_CANDIDATE and front["mass_kg"] == 5.0
    assert "RMS roll <= 2.5 deg in every sea (pole, nmpc)" in front["source"]
    # a run lost in a sea disqualifies the mass however small its roll
    results["endurance:5"] = _with_seas(_endurance(5.0, True), (1.0, 1.0), held=False)
    (front,) = candidates(config, results)
    assert front["mass_kg"] == 10.0
    # a given comfort limit moves the answer
    import dataclasses
    (front,) = candidates(dataclasses.replace(config, comfort_rms_roll_deg=6.0), results)
    assert front["mass_kg"] == 1.0


def test_the_study_exit_status_and_last_line_say_failed(monkeypatch, capsys, tmp_path):
    from gyrostab.studies.cli.main import main
    from gyrostab.studies.cli.study import EXIT_FAILED, study_failures
    from gyrostab.studies.study import run as study

    ok = {"tasks": {"codesign": {"ok": True}}, "results": {"codesign": {"verified": True}},
          "sections": [], "elapsed_s": 1.0}
    bad = {**ok, "results": {"codesign": {"verified": False}}}
    broken = {**ok, "tasks": {"codesign": {"ok": True}, "sizing": {"ok": False}}}
    assert study_failures(ok) == []
    assert study_failures(bad) == ["the co-design failed its simulated check (verified: false)"]
    assert study_failures(broken) == ["part sizing failed"]
    for report, status in ((ok, 0), (bad, EXIT_FAILED), (broken, EXIT_FAILED)):
        monkeypatch.setattr(study, "run_study", lambda *a, report=report, **k: report)
        assert main(["study", "--out", str(tmp_path / "s")]) == status
        last = capsys.readouterr().out.splitlines()[-1]
        assert last == "study: ok" if status == 0 else last.startswith("study: FAILED (")
    # every part ran, but a tool check of the summary failed: FAILED, and the status says so
    flagged = {**ok, "sections": [{"title": "Summary", "failed": [],
                                   "checks_failed": ["endurance 2 kg pole: the numbers "
                                                     "diverged"]}]}
    monkeypatch.setattr(study, "run_study", lambda *a, **k: flagged)
    assert main(["study", "--out", str(tmp_path / "s")]) == EXIT_FAILED
    last = capsys.readouterr().out.splitlines()[-1]
    assert last == ("study: FAILED (endurance 2 kg pole: the numbers diverged), exit status 1")
    # the report's own last line documents the same status
    from gyrostab.studies.study.summary import exit_line
    assert exit_line(flagged)[0] == EXIT_FAILED and exit_line(ok) == (0, exit_line(ok)[1])
    assert exit_line(ok)[1].startswith("Exit status 0")
    assert EXIT_FAILED == 1

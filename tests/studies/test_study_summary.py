"""The summary's answer (c) and its flags on constructed comparison results: the ranking over
the seas, the forecast caveat, controllers the registry does not know, lost runs, steady heels."""
from gyrostab.studies.study_parts import StudyConfig
from gyrostab.studies.study_summary import failed_checks, summary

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
        results[f"compare:{tag}"] = _compare(tag, site, ctrl, INFO)
    return results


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
    assert any("lost its gyro at 2.5 s" in f for f in s["failed"])
    # parts the configuration plans but the results lack are flagged as not run
    assert "part stability: not run" in s["failed"]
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
    for key in results:
        m = results[key]["value"]["controllers"]["nmpc-tuned"]
        m.update(description="NMPC with tuned weights", disturbance="estimated")
    s = summary(CONFIG, results)
    c = next(b for b in s["text"].split("\n\n") if b.startswith("**(c)"))
    assert "`nmpc-tuned` (NMPC with tuned weights)" in c
    assert "needs no wave forecast (disturbance knowledge: estimated)" in c


def test_failed_parts_are_listed():
    results = _results()
    results["compare:sea-slussen"] = {"ok": False, "status": "failed", "error": "boom",
                                      "value": None, "figures": [], "seconds": 1.0}
    checks = failed_checks(CONFIG, results)
    assert {"check": "part compare:sea-slussen", "detail": "failed: boom"} in checks
    s = summary(CONFIG, results)
    assert "In Nacka Strand:" in s["text"]

"""The study runs on the executors: `--scheduler local` and an interrupted then resumed study
give the numbers of a plain run; a failed part is recorded (never "ok") and the rest goes on."""
import json
import math
import re
import shutil

import pytest

from gyrostab.models.config.scenario import load_scenario, replace
from gyrostab.studies.batch.executors import POINTS_FILE, SerialExecutor
from gyrostab.studies.batch.points import PART_KEY
from gyrostab.studies.cli.main import main
from gyrostab.studies.study import parts as study_parts
from gyrostab.studies.study import run as study

#: Keys whose values are wall-clock times (they differ run to run, not physics).
TIMING = re.compile(r"(_ms_|^wall_|^time_s$|^build_time_s$|^seconds$|^elapsed_s$|^intro$)")


def numbers(report):
    """The report without its wall-clock times."""
    if isinstance(report, dict):
        return {k: numbers(v) for k, v in report.items() if not TIMING.search(k)}
    if isinstance(report, list):
        return [numbers(v) for v in report]
    return report


def differences(a, b, path="", rel=1e-9):
    """Paths where two reports' numbers differ by more than floating-point round-off (``rel``):
    worker processes may sum the same numbers in a different order (NumPy's vectorised
    reductions depend on array alignment), a last-digit difference, not a different answer."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return [f"{path}: keys {sorted(set(a) ^ set(b))}"]
        return [d for k in a for d in differences(a[k], b[k], f"{path}/{k}", rel)]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} != {len(b)} items"]
        pairs = enumerate(zip(a, b, strict=True))
        return [d for i, (u, v) in pairs for d in differences(u, v, f"{path}[{i}]", rel)]
    if isinstance(a, float) and isinstance(b, float) and not (math.isnan(a) or math.isnan(b)):
        return [] if math.isclose(a, b, rel_tol=rel, abs_tol=1e-12) else [f"{path}: {a} != {b}"]
    return [] if a == b or (a != a and b != b) else [f"{path}: {a!r} != {b!r}"]


def read(out):
    return json.loads((out / "study.json").read_text())


#: ``quick_study`` (tests/conftest.py) is one quick study shared with test_study.py; the
#: command line's own run of it is checked by the resume tests below (`study --quick`).
pytestmark = pytest.mark.xdist_group("quick-study")


@pytest.fixture(scope="module")
def plain(quick_study):
    """The numbers of a plain quick study (one process, nothing recorded before)."""
    return read(quick_study[0])


class Interrupting(SerialExecutor):
    """Stops the study (Ctrl-C) after ``after`` parts are recorded."""

    def __init__(self, after):
        self.after = after

    def run(self, what, base, options, tasks, on_record):
        done = [0]

        def record(rec):
            on_record(rec)
            done[0] += 1
            if done[0] == self.after:
                raise KeyboardInterrupt

        super().run(what, base, options, tasks, record)


#: The cheap parts of the quick study (each under a few seconds): the resumed and the Dask
#: runs below run only these, and check their numbers against the plain run's; the long
#: optimisations and comparisons run the same code whatever executor or resume runs them.
CHEAP = ("stability", "endurance:20", "replication:sizing", "nmpc-stability:thesis-water-a")


def part_of(line: str) -> str:
    """The part key of a record line of a study's points file."""
    return json.loads(line)["values"][PART_KEY]


def test_interrupted_then_resumed_study_gives_the_plain_numbers(quick_study, plain, tmp_path):
    parts = len(study_parts.plan_keys(study.QUICK))
    with pytest.raises(KeyboardInterrupt):  # Ctrl-C once the first part is recorded
        study.run_study(load_scenario(study.DEFAULT_SCENARIO), tmp_path, quiet=True,
                        config=study.QUICK, executor=Interrupting(1))
    points = tmp_path / study.POINTS_DIR / POINTS_FILE
    first = points.read_text().splitlines(keepends=True)
    assert len(first) == 1 and part_of(first[0]) == "stability"
    assert not (tmp_path / "study.json").exists()
    # the later parts as the plain run recorded them, but the cheap ones, then a record torn
    # by a kill while it was written
    shared = (quick_study[0] / study.POINTS_DIR / POINTS_FILE).read_text()
    kept = [x for x in shared.splitlines(keepends=True) if part_of(x) not in CHEAP]
    with open(points, "a") as fh:
        fh.writelines(kept)
        fh.write('{"index": 3, "id": "torn')
    # the later phases (at the unit, the damping sensitivity) as the plain run recorded them
    later = 0
    for folder in quick_study[0].glob(f"{study.POINTS_DIR}-*"):
        shutil.copytree(folder, tmp_path / folder.name)
        later += len((folder / POINTS_FILE).read_text().splitlines())
    assert later > 0
    assert main(["study", "--quick", "--workers", "1", "--quiet", "--out", str(tmp_path)]) == 0
    lines = points.read_text().splitlines()
    assert len(lines) == parts  # the recorded parts were not run again
    assert sorted(part_of(x) for x in lines[1 + len(kept):]) == sorted(set(CHEAP) - {"stability"})
    for folder in quick_study[0].glob(f"{study.POINTS_DIR}-*"):  # nor the later phases'
        assert ((tmp_path / folder.name / POINTS_FILE).read_text()
                == (folder / POINTS_FILE).read_text())
    resumed = read(tmp_path)
    assert f"{1 + len(kept) + later} parts recorded by an earlier run" in resumed["intro"]
    assert differences(numbers(resumed), numbers(plain)) == []
    assert resumed["results"]["sizing"]["static"]["flywheel"]["mass_kg"] == pytest.approx(
        plain["results"]["sizing"]["static"]["flywheel"]["mass_kg"], rel=1e-12)


def test_a_resume_of_a_finished_study_runs_nothing_and_refuses_another(quick_study, plain,
                                                                      tmp_path):
    # a finished quick study: a copy of the shared one's folder (its run is not repeated)
    out = tmp_path / "finished"
    shutil.copytree(quick_study[0], out)
    args = ["study", "--quick", "--workers", "1", "--quiet", "--out", str(out)]
    first = (out / study.POINTS_DIR / POINTS_FILE).read_text()
    assert len(first.splitlines()) == len(study_parts.plan_keys(study.QUICK))
    assert main(args) == 0
    assert (out / study.POINTS_DIR / POINTS_FILE).read_text() == first
    assert differences(numbers(read(out)), numbers(plain)) == []
    assert main(["study", "--workers", "1", "--quiet", "--out", str(out)]) == 2  # not quick


def cheap_definition(keys=CHEAP):
    """The quick study's definition with only the parts ``keys``."""
    from gyrostab.studies.batch.sweep import Axis

    definition = study.study_definition(load_scenario(study.DEFAULT_SCENARIO), study.QUICK)
    axis = definition.axes[0]
    return type(definition)(definition.base, (Axis(axis.key, tuple(keys)),), definition.what,
                            definition.options, scenario=definition.scenario)


@pytest.mark.slow
def test_scheduler_local_gives_the_plain_numbers(plain, tmp_path):
    """The cheap parts on a local Dask cluster of two workers give the plain run's numbers."""
    pytest.importorskip("distributed")
    from gyrostab.studies.batch.executors import DaskExecutor, open_study_dir, run_points

    definition = cheap_definition()
    store = open_study_dir(tmp_path, definition)
    with DaskExecutor("local", workers=2) as dask:
        run_points(definition, dask, store, quiet=True)
    results = study.collect_parts(definition, store.records())
    store.close()
    assert sorted(results) == sorted(CHEAP) and all(results[k]["ok"] for k in CHEAP)
    for key in CHEAP:
        assert differences(numbers(results[key]["value"]), numbers(plain["results"][key]),
                           key) == []


SMALL = study.StudyConfig(disturbed_presets=(), sites=(), endurance_masses_kg=(),
                          replication_sections=("sizing",), sizing_front_points=3,
                          stability_presets=())


def test_a_failed_part_is_recorded_with_its_reason_and_kept_on_resume(tmp_path, monkeypatch):
    """Two cheap parts of the study, the first broken: it is recorded failed with its reason
    and the other runs; a resume keeps the failure (nothing runs again); ``retry_failed`` runs
    it again, and the other part's numbers stay. (The report's view of a failed part:
    tests/studies/study/test_study.py.)"""
    from gyrostab.studies.batch.executors import open_study_dir, run_points

    definition = cheap_definition(("stability", "replication:sizing"))

    def run(retry_failed=False):
        store = open_study_dir(tmp_path, definition)
        run_points(definition, SerialExecutor(), store, quiet=True, retry_failed=retry_failed)
        records = store.records()
        store.close()
        return study.collect_parts(definition, records), len(records)

    def broken(*args):
        raise RuntimeError("the GZ part exploded")

    monkeypatch.setitem(study_parts.PARTS, "stability", broken)
    first, n = run()
    task = first["stability"]
    assert task["status"] == "failed" and task["ok"] is False and n == 2
    assert task["error"] == "RuntimeError: the GZ part exploded" and task["value"] is None
    assert first["replication:sizing"]["ok"]
    monkeypatch.undo()
    again, n_again = run()
    assert again["stability"]["status"] == "failed" and n_again == n  # recorded: not run again
    retried, _ = run(retry_failed=True)
    assert retried["stability"]["status"] == "ok" and retried["stability"]["value"]
    assert differences(numbers(retried["replication:sizing"]["value"]),
                       numbers(first["replication:sizing"]["value"])) == []


def test_a_lost_worker_is_a_failed_part_and_the_rest_goes_on(tmp_path):
    from gyrostab.studies.batch.executors import LocalExecutor
    from gyrostab.studies.batch.points import run_point

    base = load_scenario(study.DEFAULT_SCENARIO).to_dict()
    ok = run_point("study", base, ('part="replication:sizing"',),
                   {"config": study.QUICK.to_dict()})
    assert ok["key"] == "replication:sizing" and all(r["agrees"] for r in ok["value"]["rows"])
    # three parts, the one that kills its worker between the two others
    definition = cheap_definition(("stability", "replication:chapter4", "replication:sizing"))
    crash = 'part="replication:chapter4"'
    definition = type(definition)(definition.base, definition.axes, definition.what,
                                  {**definition.options, "crash_on": crash},
                                  scenario=definition.scenario)
    from gyrostab.studies.batch.executors import open_study_dir, run_points

    store = open_study_dir(tmp_path, definition)
    with LocalExecutor(1, max_attempts=1) as ex:
        run_points(definition, ex, store, quiet=True)
    results = study.collect_parts(definition, store.records())
    store.close()
    assert results["replication:chapter4"]["status"] == "failed"
    assert "worker process lost" in results["replication:chapter4"]["error"]
    assert results["replication:sizing"]["ok"] and results["stability"]["ok"]  # the rest went on


def test_bad_part_and_scheduler(tmp_path, monkeypatch):
    from gyrostab.models.errors import ParameterError
    from gyrostab.studies.batch import executors

    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 1.0)  # nothing answers on port 1
    from gyrostab.studies.batch.points import run_point

    with pytest.raises(ParameterError, match="part"):
        study_parts.run_part("compare:nowhere", {}, SMALL.to_dict())
    with pytest.raises(ParameterError, match="part"):
        run_point("study", {}, ("gyro.mass=3",), {"config": SMALL.to_dict()})
    with pytest.raises(ParameterError, match="config"):
        study_parts.config_from_dict({"bogus": 1})
    assert main(["study", "--quick", "--scheduler", "tcp://127.0.0.1:1", "--quiet",
                 "--out", str(tmp_path / "s")]) == 2


def test_the_study_runs_the_scenarios_own_nmpc_once():
    """`nmpc-estimated` is the case's own `nmpc` when it estimates the disturbance (the
    default): the comparison runs it once; a preview case keeps both."""
    names = study_parts.StudyConfig().compare_controllers
    estimated = load_scenario("newt-stockholm")
    assert estimated.controller.disturbance == "estimated"
    kept = study_parts.distinct_controllers(estimated, names)
    assert "nmpc" in kept and "nmpc-estimated" not in kept and len(kept) == len(names) - 1
    preview = replace(estimated, controller={"disturbance": "preview"})
    assert study_parts.distinct_controllers(preview, names) == tuple(names)
    assert study_parts.distinct_controllers(preview, ("pole", "nmpc-preview")) == (
        "pole", "nmpc-preview")

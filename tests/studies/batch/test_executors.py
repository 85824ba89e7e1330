"""Study execution: local pool and Dask give the serial table; interrupt + resume gives it too;
failed points are rows; a lost worker loses no points; bad scheduler input fails up front."""
from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
import warnings

import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.models.errors import ParameterError
from gyrostab.studies.batch import executors as ex
from gyrostab.studies.batch.executors import (
    DaskExecutor,
    LocalExecutor,
    PointStore,
    SerialExecutor,
    open_study_dir,
    run_points,
)
from gyrostab.studies.batch.points import run_point
from gyrostab.studies.batch.progress import Progress
from gyrostab.studies.batch.records import FORMAT_KEY, RECORD_FORMAT, checksum
from gyrostab.studies.batch.sweep import make_definition
from gyrostab.studies.cli.main import main

SHORT = ["simulation.duration=0.5", "controller.gains=none"]
# 12 points; gyro.radius = 0.6 m does not fit the 1 m beam: 4 failed rows (the definitions are
# built unchecked, check=False, so these points reach the workers and fail there).
VARY = ["gyro.radius=0.1,0.6,0.2", "initial.roll_deg=5:20:4"]


@pytest.fixture(scope="module")
def base():
    return load_scenario("thesis-water-a", SHORT).to_dict()


@pytest.fixture(scope="module")
def definition(base):
    return make_definition(base, VARY, check=False)


@pytest.fixture(scope="module")
def reference(definition):
    return strip(run_points(definition, SerialExecutor(), quiet=True))


def strip(table) -> list[dict]:
    """Rows without the wall-clock column (the only one that differs between runs)."""
    return [{k: v for k, v in r.items() if k != "elapsed_s"} for r in table.rows]


def with_options(definition, **options):
    return make_definition(definition.base, VARY, options={**definition.options, **options},
                           check=False)


def test_reference_has_failed_rows(reference):
    assert len(reference) == 12
    failed = [r for r in reference if r["status"] == "failed"]
    assert [r["gyro.radius"] for r in failed] == [0.6] * 4
    assert all("gyro.radius" in r["error"] for r in failed)


def test_local_pool_matches_serial(definition, reference):
    with LocalExecutor(2) as pool:
        assert strip(run_points(definition, pool, quiet=True)) == reference
        assert pool.restarts == 0


def test_interrupt_then_resume_gives_the_same_table(definition, reference, tmp_path):
    class Interrupt(Progress):
        def update(self, ok=True, n=1, **kw):
            super().update(ok, n, **kw)
            if self.done == 5:
                raise KeyboardInterrupt

    store = open_study_dir(tmp_path, definition)
    with LocalExecutor(2) as pool, pytest.raises(KeyboardInterrupt):
        run_points(definition, pool, store, quiet=True, progress_cls=Interrupt)
    store.close()
    lines = (tmp_path / ex.POINTS_FILE).read_text().splitlines()
    assert len(lines) == 5
    with open(tmp_path / ex.POINTS_FILE, "a") as fh:  # killed while writing a line
        fh.write('{"index": 7, "id": "torn')
    store = open_study_dir(tmp_path, definition)
    assert len(store.records()) == 5
    seen = []

    class Count(Progress):
        def __init__(self, total, skipped=0, **kw):
            seen.append((total, skipped))
            super().__init__(total, skipped, **kw)

    with LocalExecutor(2) as pool:
        table = run_points(definition, pool, store, quiet=True, progress_cls=Count)
    store.close()
    assert strip(table) == reference
    assert seen == [(12, 5)]
    records = [json.loads(x) for x in (tmp_path / ex.POINTS_FILE).read_text().splitlines()]
    assert len(records) == 12 and len({r["id"] for r in records}) == 12


def test_resume_refuses_another_definition(definition, tmp_path):
    open_study_dir(tmp_path, definition).close()
    other = make_definition(definition.base, ["gyro.radius=0.1,0.2", "initial.roll_deg=5:20:4"])
    with pytest.raises(ParameterError, match="different study.*axes"):
        open_study_dir(tmp_path, other)
    store = open_study_dir(tmp_path, definition)
    with pytest.raises(ParameterError, match="lock"):  # a second run on the same directory
        open_study_dir(tmp_path, definition)
    store.close()


def test_failed_points_rerun_only_with_retry_failed(definition, tmp_path):
    store = open_study_dir(tmp_path, definition)
    run_points(definition, SerialExecutor(), store, quiet=True)
    n = len(store.records())
    assert len(run_points(definition, SerialExecutor(), store, quiet=True).rows) == 12
    assert len(store.records()) == n
    table = run_points(definition, SerialExecutor(), store, retry_failed=True, quiet=True)
    assert len(store.records()) == n + 4 and table.failed == 4
    store.close()


def test_lost_worker_loses_no_points(definition, reference, tmp_path):
    crashing = with_options(definition, crash_marker=str(tmp_path / "crashed"))
    with LocalExecutor(2) as pool:
        table = run_points(crashing, pool, quiet=True)
        assert pool.restarts == 1
    assert (tmp_path / "crashed").exists()
    assert strip(table) == reference


def test_point_that_always_kills_its_worker_is_a_failed_row(definition, reference):
    killer = with_options(definition, crash_on="initial.roll_deg=10.0")
    with LocalExecutor(2, max_attempts=2) as pool:
        table = run_points(killer, pool, quiet=True)
    rows = strip(table)
    lost = [r for r in rows if r.get("initial.roll_deg") == 10.0]
    assert [r["status"] for r in lost] == ["failed"] * 3
    assert all("worker process lost" in r["error"] for r in lost)
    assert [r for r in rows if r["initial.roll_deg"] != 10.0] == \
        [r for r in reference if r["initial.roll_deg"] != 10.0]


def test_progress_bar_and_summary():
    class TTY(io.StringIO):
        def isatty(self):
            return True

    s = io.StringIO()
    p = Progress(10, skipped=2, stream=s)
    for ok in (True, False, True):
        p.update(ok)
    p.close()
    lines = s.getvalue().splitlines()
    # off a terminal: one line per finished point, then the summary
    assert len(lines) == 4 and lines[1].startswith("sweep: 4/10 points done (1 failed)")
    assert "elapsed" in lines[0] and "3 points run (1 failed, 2 already done)" in lines[-1]
    t = TTY()
    p = Progress(4, stream=t)
    p.INTERVAL = 0.0
    p.update(True)
    assert "\r" in t.getvalue() and "1/4 points" in t.getvalue() and "ETA" in t.getvalue()
    q = io.StringIO()
    p = Progress(4, stream=q, enabled=False)
    p.update()
    p.close()
    assert q.getvalue() == ""


def test_store_reads_back_what_it_wrote(tmp_path):
    s = PointStore(tmp_path / "p.jsonl")
    s.append({"id": "a", "status": "ok", "metrics": {"x": float("nan")}})
    s.close()
    assert PointStore(tmp_path / "p.jsonl").records() == [
        {"id": "a", "status": "ok", "metrics": {"x": None}}]


# ----------------------------------------------------------------------- Dask
def test_missing_distributed_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ParameterError, match="not installed.*cluster"):
        DaskExecutor("local")


def test_unreachable_scheduler_fails_before_any_point(monkeypatch, tmp_path, capsys):
    pytest.importorskip("distributed", reason="the optional 'cluster' extra (distributed) "
                                              "is not installed")
    monkeypatch.setattr(ex, "CONNECT_TIMEOUT_S", 1.0)
    rc = main(["sweep", "--set", "simulation.duration=0.5", "--vary", "gyro.mass=10,20",
               "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "s"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "tcp://127.0.0.1:9" in err and "no Dask scheduler answered" in err
    assert not (tmp_path / "s").exists()


@pytest.mark.slow
def test_dask_local_cluster_matches_serial_and_survives_a_lost_worker(definition, reference,
                                                                      tmp_path, capfd):
    pytest.importorskip("distributed", reason="the optional 'cluster' extra (distributed) "
                                              "is not installed")
    import logging

    with DaskExecutor("local", workers=2) as dask:
        assert strip(run_points(definition, dask, quiet=True)) == reference
        crashing = with_options(definition, crash_marker=str(tmp_path / "crashed"))
        table = run_points(crashing, dask, quiet=True)
        try:  # what Dask itself logs while it recovers is one line, never a traceback
            raise ConnectionError("Stream is closed\nsecond line")
        except ConnectionError:
            logging.getLogger("distributed.worker").exception("worker lost\nmore")
    assert (tmp_path / "crashed").exists()
    assert strip(table) == reference
    err = capfd.readouterr().err
    assert "Traceback" not in err and "more" not in err and "second line" not in err
    assert "distributed.worker - ERROR - worker lost (ConnectionError: Stream is closed)" in err


# ----------------------------------------------------------------------- Ctrl-C, end to end
#: A bound that only stops a hung test (a sweep that never records or never ends): the waits
#: below are on events (points on record, the process ended), never on how fast the machine is.
HUNG_S = 600


def wait_until(ready, proc, poll_s):
    """Poll ``ready()`` every ``poll_s`` s until it holds or ``proc`` has ended."""
    deadline = time.monotonic() + HUNG_S
    while proc.poll() is None and not ready():
        assert time.monotonic() < deadline, f"no progress in {HUNG_S} s: the run hung"
        time.sleep(poll_s)


def test_cli_ctrl_c_then_resume(tmp_path):
    out = tmp_path / "study"
    # 400 points of 20 s in chunks of at most 32, two in flight per worker: the interrupt, sent
    # once 20 are on record, comes while most of them are still to run however fast the machine
    total = 400
    args = ["sweep", "--set", "simulation.duration=20", "--set", "controller.gains=none",
            "--vary", "gyro.mass=10:40:20", "--vary", "initial.roll_deg=2:20:20",
            "--workers", "2", "--out", str(out), "--quiet", "--no-plots", "--json"]
    env = dict(os.environ)
    # The child must start with Ctrl-C's default action, as from a shell: a child inherits an
    # ignored SIGINT, and this test process may have one from an earlier test that ran a pool
    # initialiser in-process (executors._worker_init ignores it), so the sweep would finish.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        proc = subprocess.Popen([sys.executable, "-m", "gyrostab", *args], cwd=tmp_path,
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                start_new_session=True)
    finally:
        signal.signal(signal.SIGINT, previous)
    points = out / ex.POINTS_FILE
    wait_until(lambda: points.exists() and len(points.read_text().splitlines()) >= 20, proc,
               0.02)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=HUNG_S)
    assert proc.returncode == 130, err.decode()
    before = points.read_text()
    n = len(before.splitlines())
    assert 20 <= n < total, "the study finished before it could be interrupted"
    assert json.loads((out / "results.json").read_text())["points"] == n
    assert main(args) == 0
    after = points.read_text()
    assert after.startswith(before)  # append-only: nothing recorded is rewritten
    records = [json.loads(x) for x in after.splitlines()]
    assert len(records) == total and len({r["id"] for r in records}) == total
    table = json.loads((out / "results.json").read_text())
    assert table["points"] == total and table["failed"] == 0
    base = json.loads((out / "study.json").read_text())["base"]
    for row in table["rows"][::133]:  # spot checks against in-process runs
        m = run_point("simulate", base, [f"gyro.mass={row['gyro.mass']!r}",
                                         f"initial.roll_deg={row['initial.roll_deg']!r}"])
        assert {k: row[k] for k in m} == m


# ----------------------------------------------------------------------- the record file
def count_runs(seen):
    class Count(Progress):
        def __init__(self, total, skipped=0, **kw):
            seen.append((total, skipped))
            super().__init__(total, skipped, **kw)

    return Count


def test_each_line_carries_the_checksum_of_its_record(tmp_path):
    s = PointStore(tmp_path / "p.jsonl")
    s.append({"id": "a", "status": "ok", "metrics": {"x": 1.5}})
    s.close()
    line = json.loads((tmp_path / "p.jsonl").read_text())
    sha = line.pop("sha")
    assert line == {"id": "a", "status": "ok", "metrics": {"x": 1.5}}
    assert sha == checksum(line) and len(sha) == 64


def test_damaged_lines_anywhere_rerun_only_their_points(definition, reference, tmp_path):
    store = open_study_dir(tmp_path, definition)
    run_points(definition, SerialExecutor(), store, quiet=True)
    store.close()
    path = tmp_path / ex.POINTS_FILE
    lines = path.read_text().splitlines(keepends=True)
    assert len(lines) == 12
    good = json.loads(lines[4])
    lines[4] = lines[4].replace(f'"index": {good["index"]}', f'"index": {good["index"] + 1}')
    lines[7] = lines[7][: len(lines[7]) // 2] + "\n"  # half a line, then the next ones
    lines.insert(2, "{}\n")  # a record without id or status
    path.write_text("".join(lines))
    with pytest.warns(ex.RecordFileWarning,
                      match=r"skipped 3 damaged line\(s\): line 3 \(no point id or status\); "
                            r"line 6 \(checksum mismatch\); line 9 \(not JSON\)"):
        store = open_study_dir(tmp_path, definition)
    assert store.bad_lines == [3, 6, 9] and len(store.records()) == 10
    seen = []
    table = run_points(definition, SerialExecutor(), store, quiet=True,
                      progress_cls=count_runs(seen))
    store.close()
    assert seen == [(12, 10)]  # only the two damaged points ran again
    assert strip(table) == reference
    assert path.read_text().startswith("".join(lines))  # nothing recorded was rewritten


def _old_record(definition) -> dict:
    p = definition.points()[0]
    return {"index": 0, "id": p.id, "values": p.values, "status": "ok", "error": None,
            "metrics": {"max_abs_roll_deg": 1.0}, "elapsed_s": 0.1}


def test_a_directory_from_before_checksums_is_migrated_once_with_a_note(definition, tmp_path):
    open_study_dir(tmp_path, definition).close()
    study = tmp_path / ex.STUDY_FILE
    marked = json.loads(study.read_text())
    assert marked.pop(FORMAT_KEY) == RECORD_FORMAT
    study.write_text(json.dumps(marked, indent=2) + "\n")  # as an older gyrostab wrote it
    old = _old_record(definition)
    (tmp_path / ex.POINTS_FILE).write_text(json.dumps(old) + "\n")
    with pytest.warns(ex.RecordFileWarning, match="1 record.*without checksums.*given theirs"):
        store = open_study_dir(tmp_path, definition)
    assert store.records() == [old] and store.migrated_lines == [1]
    assert len(ex.pending_tasks(definition, store.records())) == 11
    store.close()
    line = json.loads((tmp_path / ex.POINTS_FILE).read_text())
    assert line.pop("sha") == checksum(old) and line == old
    assert json.loads(study.read_text())[FORMAT_KEY] == RECORD_FORMAT
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # once: the second open has nothing to say
        open_study_dir(tmp_path, definition).close()


def test_a_line_stripped_of_its_checksum_is_damaged(definition, tmp_path):
    open_study_dir(tmp_path, definition).close()
    forged = {**_old_record(definition), "metrics": {"max_abs_roll_deg": 0.0}}
    (tmp_path / ex.POINTS_FILE).write_text(json.dumps(forged) + "\n")
    with pytest.warns(ex.RecordFileWarning, match=r"line 1 \(no checksum\)"):
        store = open_study_dir(tmp_path, definition)
    assert store.records() == [] and store.bad_lines == [1]
    store.close()


def test_a_record_file_that_is_a_folder_is_refused_by_name(definition, tmp_path):
    open_study_dir(tmp_path, definition).close()
    (tmp_path / ex.POINTS_FILE).unlink()
    (tmp_path / ex.POINTS_FILE).mkdir()
    with pytest.raises(ParameterError, match="points.jsonl is not a regular file"):
        open_study_dir(tmp_path, definition)


def test_a_full_disk_while_appending_names_the_record_file(tmp_path, monkeypatch):
    from gyrostab.models.errors import OutputError

    s = PointStore(tmp_path / "p.jsonl")
    s.append({"id": "a", "status": "ok"})

    class Full:
        def write(self, text):
            raise OSError(28, "No space left on device")

        def close(self):
            pass

    s._fh = Full()
    with pytest.raises(OutputError, match=r"p\.jsonl: No space left on device") as info:
        s.append({"id": "b", "status": "ok"})
    assert info.value.exit_status == 1
    s.close()
    assert [r["id"] for r in PointStore(tmp_path / "p.jsonl").records()] == ["a"]


def test_a_refused_second_sweep_writes_nothing(definition, tmp_path):
    store = open_study_dir(tmp_path, definition)
    path = tmp_path / ex.POINTS_FILE
    with open(path, "a") as fh:  # the running sweep is half-way through a line
        fh.write('{"index": 3, "id": "half')
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    with pytest.raises(ParameterError, match="holds its lock"):
        open_study_dir(tmp_path, definition)
    with pytest.raises(ParameterError, match="holds its lock"):
        PointStore(path)
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before
    store.close()
    assert len(PointStore(path).records()) == 0 and path.read_text() == ""  # torn line cut


def test_points_lost_with_an_older_versions_cluster_are_pending(definition):
    ps = definition.points()
    recs = [{"id": ps[0].id, "status": "failed", "error": "failed on the cluster: "
             "FutureCancelledError: run_tasks-1 cancelled for reason: scheduler-connection-lost"},
            {"id": ps[1].id, "status": "failed", "error": "gyro.radius = 0.6 is invalid"}]
    assert [t.id for t in ex.pending_tasks(definition, recs)][:1] == [ps[0].id]
    assert ps[1].id not in {t.id for t in ex.pending_tasks(definition, recs)}


# ----------------------------------------------------------------------- exit status
def test_cli_exit_status_says_whether_every_point_succeeded(tmp_path, capsys, monkeypatch):
    args = ["sweep", "--set", "simulation.duration=0.5", "--set", "controller.gains=none",
            "--workers", "1", "--quiet"]
    # The up-front check refuses gyro.radius = 0.6 (exit 2); without it the point fails when
    # it runs, which is what this test needs.
    assert main(args + ["--vary", "gyro.radius=0.1,0.6,0.2"]) == 2
    assert "--vary gyro.radius = 0.6" in capsys.readouterr().err
    import gyrostab.studies.batch.sweep as sweep_module

    monkeypatch.setattr(sweep_module, "validate", lambda definition: None)
    assert main(args + ["--vary", "gyro.radius=0.1,0.6,0.2"]) == 3
    assert "point 1 failed: gyro.radius" in capsys.readouterr().out
    assert main(args + ["--vary", "gyro.radius=0.1,0.2", "--worker-timeout", "5"]) == 2
    assert "--worker-timeout" in capsys.readouterr().err


def test_cli_lost_cluster_exits_4_with_the_points_pending(tmp_path, capsys, monkeypatch):
    class Lost(SerialExecutor):
        def run(self, what, base, options, tasks, on_record):
            tasks = list(tasks)
            for rec in ex.run_tasks(tasks[:1], what, base, options):
                on_record(rec)
            raise ex.ClusterLostError("tcp://x:8786", 6, len(tasks) - 1, "OSError: refused")

    monkeypatch.setattr(ex, "make_executor", lambda *a: Lost())
    out = tmp_path / "s"
    args = ["sweep", "--set", "simulation.duration=0.5", "--set", "controller.gains=none",
            "--vary", "gyro.mass=10,20,30", "--out", str(out), "--quiet", "--no-plots"]
    assert main(args) == ex.EXIT_CLUSTER_LOST == 4
    err = capsys.readouterr().err
    assert "2 points not run and still pending" in err and "Traceback" not in err
    saved = json.loads((out / "results.json").read_text())
    assert saved["points"] == 1 and saved["failed"] == 0
    monkeypatch.setattr(ex, "make_executor", lambda *a: SerialExecutor())
    assert main(args) == 0  # the plain rerun runs the pending points
    assert json.loads((out / "results.json").read_text())["points"] == 3


# ----------------------------------------------------------------------- kill -9
def test_kill_9_of_a_sweep_leaves_no_worker_process(tmp_path):
    psutil = pytest.importorskip("psutil")
    out = tmp_path / "study"
    # 400 points: far more than run before the kill, which comes once two are on record, so the
    # workers are still there however fast the machine is
    proc = subprocess.Popen(
        [sys.executable, "-m", "gyrostab", "sweep", "--set", "simulation.duration=20",
         "--set", "controller.gains=none", "--vary", "gyro.mass=10:40:400", "--workers", "2",
         "--out", str(out), "--quiet", "--no-plots"],
        cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    points = out / ex.POINTS_FILE
    wait_until(lambda: points.exists() and points.read_text().count("\n") >= 2, proc, 0.05)
    children = psutil.Process(proc.pid).children(recursive=True)
    assert len(children) >= 2, "the sweep has no worker processes"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=HUNG_S)
    # the workers end once they see their parent gone: waited on, returning as soon as they have
    gone, alive = psutil.wait_procs(children, timeout=HUNG_S)
    alive = [p for p in alive if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    assert alive == [], f"worker processes {[p.pid for p in alive]} outlived the sweep"


# ----------------------------------------------------------------------- a Dask cluster lost
def free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dask_cli(*args) -> subprocess.Popen:
    dask = os.path.join(os.path.dirname(sys.executable), "dask")
    return subprocess.Popen([dask, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def scheduler(port: int) -> subprocess.Popen:
    return dask_cli("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard")


def stop(*procs) -> None:
    for p in procs:
        if p is not None and p.poll() is None:
            p.kill()
            p.wait(timeout=10)


def worker(address: str) -> subprocess.Popen:
    return dask_cli("worker", address, "--nthreads", "1", "--no-dashboard")


@pytest.mark.slow
def test_scheduler_without_workers_is_reported_within_the_timeout():
    pytest.importorskip("distributed")
    port = free_port()
    sched = scheduler(port)
    try:
        # the message names the worker wait (2 s), not the 20 s connection timeout
        with pytest.raises(ParameterError, match="no worker joined within 2 s"):
            DaskExecutor(f"tcp://127.0.0.1:{port}", timeout=20, worker_timeout=2)
    finally:
        stop(sched)


@pytest.mark.slow
def test_killed_and_restarted_scheduler_marks_no_point_failed(definition, reference, tmp_path):
    pytest.importorskip("distributed")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = {"scheduler": scheduler(port)}
    procs["worker"] = worker(address)
    restarted = []

    class KillScheduler(Progress):
        def update(self, ok=True, n=1, **kw):
            super().update(ok, n, **kw)
            if self.done == 1 and not restarted:  # mid-study: the scheduler dies, comes back
                stop(procs["scheduler"])
                procs["scheduler"] = scheduler(port)
                # A worker ends when it loses its scheduler (distributed >= 2023): the
                # cluster's supervisor starts a new one.
                stop(procs["worker"])
                procs["worker"] = worker(address)
                restarted.append(True)

    try:
        store = open_study_dir(tmp_path / "s", definition)
        with DaskExecutor(address, timeout=10, worker_timeout=30, chunk=1,
                          backoff_s=0.5) as dask:
            table = run_points(definition, dask, store, quiet=True, progress_cls=KillScheduler)
            store.close()
            assert restarted and dask.lost_rounds >= 1 and strip(table) == reference
            records = PointStore(tmp_path / "s" / ex.POINTS_FILE).records()
            assert len(records) == 12  # every point recorded once: none failed for the outage
            assert all(r["error"] is None or "gyro.radius" in r["error"] for r in records)
            # The scheduler gone for good: the study stops, its points pending, none failed.
            stop(procs["scheduler"], procs["worker"])
            dask.timeout, dask.worker_timeout, dask.max_losses, dask.backoff_s = 1, 1, 2, 0.1
            store = open_study_dir(tmp_path / "t", definition)
            with pytest.raises(ex.ClusterLostError, match="12 points not run and still pending"):
                run_points(definition, dask, store, quiet=True)
            assert store.records() == []
            store.close()
    finally:
        stop(*procs.values())


@pytest.mark.slow
def test_workers_gone_mid_study_stop_it_with_the_points_pending(definition, tmp_path):
    pytest.importorskip("distributed")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [scheduler(port)]
    procs.append(worker(address))

    class KillWorker(Progress):
        def update(self, ok=True, n=1, **kw):
            super().update(ok, n, **kw)
            if self.done == 1:
                stop(procs[1])  # the only worker goes, none comes back

    try:
        store = open_study_dir(tmp_path, definition)
        with DaskExecutor(address, timeout=10, worker_timeout=2, chunk=1, max_losses=1,
                          backoff_s=0.1) as dask:
            # reported (the error is raised), not waited on forever
            with pytest.raises(ex.ClusterLostError, match="points not run and still pending"):
                run_points(definition, dask, store, quiet=True, progress_cls=KillWorker)
        assert 1 <= len(store.records()) < 12
        assert all(r["error"] is None or "gyro.radius" in r["error"] for r in store.records())
        store.close()
    finally:
        stop(*procs)


def test_progress_off_a_terminal_writes_a_line_per_point(definition, capsys):
    """A log (not a terminal) sees each point finish, named, with its count and the time."""
    run_points(definition, SerialExecutor(), label="front", unit="masses")
    lines = capsys.readouterr().err.splitlines()
    done = [ln for ln in lines if " done " in ln]
    assert len(done) == 12 and all(ln.startswith("front: ") for ln in done)
    assert [ln.split()[1] for ln in done] == [f"{k}/12" for k in range(1, 13)]
    # the 4 points whose flywheel does not fit fail, named as such
    assert sum(" ok in " in ln for ln in done) == 8 and sum(" FAILED" in ln for ln in done) == 4
    assert all("elapsed" in ln and "gyro.radius=" in ln for ln in done)
    assert lines[-1].startswith("front: 12 masses run (4 failed)")


def test_study_progress_names_the_study_and_its_parts():
    from gyrostab.studies.batch.executors import point_name

    s = io.StringIO()
    p = Progress(3, stream=s, label="study", unit="parts")
    p.update(True, name=point_name({"part": "sizing"}), seconds=41.2)
    p.update(False, name=point_name({"part": "compare:sea-slussen"}), seconds=3.0)
    first, second = s.getvalue().splitlines()
    assert first.startswith("study: 1/3 parts done (0 failed): sizing ok in 41 s; elapsed ")
    assert second.startswith("study: 2/3 parts done (1 failed): compare:sea-slussen FAILED")
    assert point_name({"gyro.mass": 20.0, "wave.kind": "regular"}) == \
        "gyro.mass=20, wave.kind=regular"

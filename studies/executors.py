"""Running a study's points: on local cores (processes) or a Dask cluster, written as they finish.

- :class:`PointStore`: the append-only ``points.jsonl`` (one JSON line per finished point; a
  torn last line from a killed run is dropped), or an in-memory list.
- :func:`open_study_dir`: ``study.json`` written on the first run and compared on a resume
  (a different definition is refused), and a lock so two runs never share a directory.
- :class:`LocalExecutor`: ``ProcessPoolExecutor`` whose workers build the CasADi objects once
  (initializer; with ``fork`` they inherit the parent's compiled model); points go in chunks
  sized to about 0.2 s of work; a lost worker (``BrokenProcessPool``) restarts the pool and
  its points run again, alone, up to ``max_attempts`` times.
- :class:`DaskExecutor`: the same on ``distributed`` (optional: imported only here), tasks with
  ``retries``; workers lost mid-study are re-run by the scheduler.
- :func:`run_study`: skips recorded points (failed ones too unless ``retry_failed``), runs the
  rest, shows progress and returns the result table.
"""
from __future__ import annotations

import json
import math
import multiprocessing
import os
import signal
import sys
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path

from gyrostab.models.errors import GyrostabError, ParameterError
from gyrostab.studies.points import run_point, warm_up
from gyrostab.studies.progress import Progress
from gyrostab.studies.sweep import ResultTable, StudyDefinition, collect

POINTS_FILE, STUDY_FILE = "points.jsonl", "study.json"
CONNECT_TIMEOUT_S = 5.0  # how long to try to reach a Dask scheduler
RESULTS_CSV, RESULTS_JSON, PLOTS_DIR = "results.csv", "results.json", "plots"


# ----------------------------------------------------------------------- tasks
@dataclass(frozen=True)
class Task:
    """A point to run: index, identity, varied values and its overrides."""

    index: int
    id: str
    values: dict
    overrides: tuple


def error_text(exc: BaseException) -> str:
    """The message a failed row shows: ours as they are, others with their type."""
    if isinstance(exc, GyrostabError):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"


def run_tasks(tasks, what: str, base: dict, options: dict) -> list[dict]:
    """Run points one after the other; a record per point (``status`` ok or failed)."""
    out = []
    for t in tasks:
        start = time.perf_counter()
        try:
            metrics, status, error = run_point(what, base, t.overrides, options), "ok", None
        except Exception as exc:  # noqa: BLE001 - a failed point is recorded, the study goes on
            metrics, status, error = {}, "failed", error_text(exc)
        out.append({"index": t.index, "id": t.id, "values": t.values, "status": status,
                    "error": error, "metrics": metrics,
                    "elapsed_s": time.perf_counter() - start})
    return out


def lost_record(task: Task, attempts: int, detail: str) -> dict:
    """The failed record of a point whose worker died on every attempt."""
    return {"index": task.index, "id": task.id, "values": task.values, "status": "failed",
            "error": f"worker process lost on all {attempts} attempts ({detail})",
            "metrics": {}, "elapsed_s": None}


def _worker_init(what: str, base: dict, options: dict) -> None:
    """Pool initializer: leave Ctrl-C to the parent, drop copies of the parent's study-directory
    locks (inherited by ``fork``), build the CasADi objects once."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for fd in list(_HELD_LOCKS):
        try:
            os.close(fd)
        except OSError:
            pass
    _HELD_LOCKS.clear()
    warm_up(what, base, options)


# ----------------------------------------------------------------------- store
class PointStore:
    """Point records: appended to ``path`` (JSON lines, flushed per line) or kept in memory."""

    def __init__(self, path: str | os.PathLike | None = None):
        self.path = Path(path) if path is not None else None
        self._records: list[dict] = []
        self._fh = None
        if self.path is not None:
            self._records = self._read()
            self._fh = open(self.path, "a", encoding="utf-8")

    def _read(self) -> list[dict]:
        if not self.path.exists():
            return []
        data = self.path.read_bytes()
        good_end, records = 0, []
        pos = 0
        while pos < len(data):
            nl = data.find(b"\n", pos)
            if nl < 0:  # a torn last line (killed while writing): dropped
                break
            line = data[pos:nl].strip()
            if line:
                try:
                    records.append(json.loads(line))
                except json.JSONDecodeError:
                    break
            pos = good_end = nl + 1
        if good_end < len(data):
            with open(self.path, "r+b") as fh:
                fh.truncate(good_end)
        return records

    def records(self) -> list[dict]:
        return list(self._records)

    def append(self, record: dict) -> None:
        from gyrostab.studies.common import to_json

        self._records.append(record)
        if self._fh is not None:
            self._fh.write(to_json(record, indent=None) + "\n")
            self._fh.flush()

    def close(self) -> None:
        if self._fh is not None:
            _HELD_LOCKS.discard(self._fh.fileno())
            self._fh.close()
            self._fh = None


def _differences(old: dict, new: dict) -> list[str]:
    keys = []
    for k in sorted(set(old) | set(new)):
        if k == "base" and isinstance(old.get(k), dict) and isinstance(new.get(k), dict):
            for s in sorted(set(old[k]) | set(new[k])):
                if old[k].get(s) != new[k].get(s):
                    keys.append(f"base.{s}")
        elif old.get(k) != new.get(k):
            keys.append(k)
    return keys


def open_study_dir(out, definition: StudyDefinition) -> PointStore:
    """The store of study directory ``out``: created with ``study.json`` on the first run; on a
    resume the stored definition must equal ``definition``. Locked while the study runs."""
    from gyrostab.studies.common import _clean

    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError("--out", str(out), "a writable directory", reason=str(exc)) from None
    new = json.loads(json.dumps(_clean(definition.to_dict())))
    study = out / STUDY_FILE
    if study.exists():
        try:
            old = json.loads(study.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ParameterError("--out", str(out), "a study directory with a readable "
                                 "study.json", reason=str(exc)) from None
        if old != new:
            raise ParameterError("--out", str(out), "a new directory, or the directory of this "
                                 "same study to resume it",
                                 reason="it holds a different study (differs in "
                                        + ", ".join(_differences(old, new)) + ")")
    elif (out / POINTS_FILE).exists():
        raise ParameterError("--out", str(out), "a new directory, or a study directory",
                             reason=f"{POINTS_FILE} exists without {STUDY_FILE}")
    else:
        tmp = study.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(new, indent=2) + "\n")
        tmp.replace(study)
    store = PointStore(out / POINTS_FILE)
    _lock(store, out)
    return store


#: File descriptors holding a study-directory lock in this process (closed in forked workers).
_HELD_LOCKS: set = set()


def _lock(store: PointStore, out: Path) -> None:
    try:
        import fcntl
    except ImportError:  # not on POSIX: no lock
        return
    try:
        fcntl.flock(store._fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        _HELD_LOCKS.add(store._fh.fileno())
    except OSError:
        store.close()
        raise ParameterError("--out", str(out), "a directory no other sweep is writing",
                             reason="another gyrostab sweep holds its lock") from None


class SerialExecutor:
    """Points one after the other in this process (the reference the parallel runs match)."""

    def run(self, what: str, base: dict, options: dict, tasks, on_record) -> None:
        for task in tasks:
            for rec in run_tasks([task], what, base, options):
                on_record(rec)

    def close(self) -> None:
        pass


# ----------------------------------------------------------------------- local processes
def _mp_context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods and sys.platform == "linux"
                                       else None)


class LocalExecutor:
    """Points on ``workers`` local processes (default: all cores).

    ``target_chunk_s``: wall time a chunk of points should take (points are batched to cut
    the per-task overhead); ``max_attempts``: runs of a point whose worker dies each time
    before it is recorded as failed. Reusable: the pool is kept between :meth:`run` calls of
    the same study (``close()`` ends it).
    """

    def __init__(self, workers: int | None = None, target_chunk_s: float = 0.2,
                 max_chunk: int = 32, max_attempts: int = 3):
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise ParameterError("--workers", workers, "an integer >= 1")
        self.workers = workers or os.cpu_count() or 1
        self.target_chunk_s, self.max_chunk = target_chunk_s, max_chunk
        self.max_attempts = max_attempts
        self._pool = None
        self._job = None
        self.restarts = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self, wait_for: bool = True) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=wait_for, cancel_futures=True)
            self._pool = None

    def _ensure_pool(self, what, base, options):
        job = json.dumps([what, base, options], sort_keys=True, default=str)
        if self._pool is not None and self._job == job:
            return self._pool
        self.close()
        ctx = _mp_context()
        if ctx.get_start_method() == "fork":
            warm_up(what, base, options)  # compiled once here, inherited by every worker
        self._pool = ProcessPoolExecutor(self.workers, mp_context=ctx, initializer=_worker_init,
                                         initargs=(what, base, options))
        self._job = job
        return self._pool

    def _restart(self, what, base, options):
        self.restarts += 1
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None
        return self._ensure_pool(what, base, options)

    def run(self, what: str, base: dict, options: dict, tasks, on_record) -> None:
        """Run ``tasks``, calling ``on_record(record)`` in this process as each point ends."""
        queue = deque(tasks)
        suspects: deque = deque()   # points in flight when a worker died: rerun one at a time
        attempts: dict = {}
        inflight: dict = {}
        self._mean_s = None
        pool = self._ensure_pool(what, base, options)
        try:
            while queue or suspects or inflight:
                broken = not self._fill(pool, what, base, options, queue, suspects, inflight)
                if not broken:
                    done, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
                    for fut in done:
                        if isinstance(fut.exception(), BrokenProcessPool):
                            broken = True
                        else:
                            self._deliver(fut.result(), on_record)
                            del inflight[fut]
                if broken:
                    self._recover(inflight, suspects, attempts, on_record)
                    pool = self._restart(what, base, options)
        except BaseException:
            self.close(wait_for=False)
            raise

    def _chunk_size(self, queued: int) -> int:
        n = 1 if self._mean_s is None else int(min(self.max_chunk, max(
            1, self.target_chunk_s / max(self._mean_s, 1e-6))))
        return max(1, min(n, math.ceil(queued / self.workers)))

    def _fill(self, pool, what, base, options, queue, suspects, inflight) -> bool:
        """Submit work up to two chunks per worker (a suspect only alone); False if the pool
        turned out broken."""
        try:
            if suspects:
                if not inflight:
                    task = suspects[0]
                    inflight[pool.submit(run_tasks, [task], what, base, options)] = [task]
                    suspects.popleft()
                return True
            while queue and len(inflight) < 2 * self.workers:
                chunk = [queue[i] for i in range(min(self._chunk_size(len(queue)), len(queue)))]
                inflight[pool.submit(run_tasks, chunk, what, base, options)] = chunk
                for _ in chunk:
                    queue.popleft()
        except BrokenProcessPool:
            return False
        return True

    def _deliver(self, records, on_record) -> None:
        for rec in records:
            on_record(rec)
            e = rec.get("elapsed_s")
            if e is not None:
                self._mean_s = e if self._mean_s is None else 0.8 * self._mean_s + 0.2 * e

    def _recover(self, inflight, suspects, attempts, on_record) -> None:
        """After a worker died: keep the chunks that finished, queue the others' points as
        suspects; a point that was running alone is charged an attempt."""
        lost = []
        for fut, chunk in inflight.items():
            if fut.done() and fut.exception() is None:
                self._deliver(fut.result(), on_record)
            else:
                lost.extend(chunk)
        inflight.clear()
        alone = len(lost) == 1
        for t in reversed(lost):
            if alone:
                attempts[t.id] = attempts.get(t.id, 0) + 1
            if attempts.get(t.id, 0) >= self.max_attempts:
                on_record(lost_record(t, attempts[t.id],
                                      "killed or crashed while running this point"))
            else:
                suspects.appendleft(t)


# ----------------------------------------------------------------------- Dask
DASK_MISSING = ("the 'distributed' package: pip install 'gyrostab[cluster]' "
                "(or pip install distributed)")


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise ParameterError("--scheduler", "distributed", DASK_MISSING,
                             reason="not installed") from None
    return distributed


class DaskExecutor:
    """Points on a Dask ``distributed`` cluster: ``address`` of a running scheduler
    (``tcp://host:8786``), or ``"local"`` for a :class:`LocalCluster` of ``workers``
    single-threaded processes. Connects at construction (``timeout`` s, default
    :data:`CONNECT_TIMEOUT_S`), so an unreachable scheduler is reported before any point
    runs. The workers of a remote cluster need gyrostab installed (checked before the first
    point). A task whose worker is lost is re-run by the scheduler; ``retries`` more runs are
    allowed for a task that raises."""

    def __init__(self, address: str, workers: int | None = None, timeout: float | None = None,
                 retries: int = 2, chunk: int | None = None):
        distributed = _import_distributed()
        timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
        self.address, self.retries, self.chunk = address, retries, chunk
        self.cluster = None
        import logging

        try:
            if address == "local":
                self.cluster = distributed.LocalCluster(
                    n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                    processes=True, dashboard_address=None, silence_logs=logging.ERROR)
                self.client = distributed.Client(self.cluster, timeout=timeout)
            else:
                self.client = distributed.Client(address, timeout=timeout)
        except Exception as exc:  # noqa: BLE001 - refused, timed out, or not a Dask scheduler
            if self.cluster is not None:
                self.cluster.close()
            detail = f"{type(exc).__name__}: {exc}"
            raise ParameterError("--scheduler", address, "the address of a running Dask "
                                 "scheduler (e.g. tcp://host:8786) or 'local'",
                                 reason=f"no Dask scheduler answered within {timeout:g} s; "
                                        + (detail if len(detail) < 200 else detail[:200] + "...")
                                 ) from None

    def close(self) -> None:
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def n_workers(self) -> int:
        try:
            return max(1, len(self.client.scheduler_info()["workers"]))
        except Exception:  # noqa: BLE001
            return 1

    def run(self, what: str, base: dict, options: dict, tasks, on_record) -> None:
        distributed = _import_distributed()
        tasks = list(tasks)
        if not tasks:
            return
        try:
            self.client.run(_import_points)
        except Exception as exc:  # noqa: BLE001 - a worker without gyrostab
            raise ParameterError("--scheduler", self.address, "a cluster whose workers can "
                                 "import gyrostab (install it on every worker)",
                                 reason=error_text(exc)) from None
        try:
            self.client.run(warm_up, what, base, options)  # CasADi objects once per worker
        except Exception:  # noqa: BLE001 - warming is best effort
            pass
        n = self.chunk or (1 if what != "simulate" else
                           max(1, min(16, len(tasks) // (4 * self.n_workers()))))
        chunks = [tasks[i:i + n] for i in range(0, len(tasks), n)]
        futures = self.client.map(run_tasks, chunks, what=what, base=base, options=options,
                                  pure=False, retries=self.retries)
        owner = dict(zip((f.key for f in futures), chunks))
        try:
            for fut in distributed.as_completed(futures):
                try:
                    records = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after retries
                    records = [{**lost_record(t, self.retries + 1, ""),
                                "error": f"failed on the cluster: {error_text(exc)}"}
                               for t in owner[fut.key]]
                for rec in records:
                    on_record(rec)
        except BaseException:
            self.client.cancel(futures)
            raise


def _import_points() -> bool:
    """Run on every Dask worker before a study: gyrostab must be importable there."""
    import gyrostab.studies.points  # noqa: F401

    return True


def make_executor(scheduler: str | None = None, workers: int | None = None):
    """:class:`LocalExecutor` by default, :class:`DaskExecutor` with a scheduler address."""
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ParameterError("--workers", workers, "an integer >= 1")
    if scheduler:
        return DaskExecutor(scheduler, workers)
    return LocalExecutor(workers)


# ----------------------------------------------------------------------- the study
def pending_tasks(definition: StudyDefinition, records, retry_failed: bool = False) -> list[Task]:
    """The points of ``definition`` still to run (one task per distinct point)."""
    latest = {r["id"]: r for r in records}
    tasks, seen = [], set()
    for p in definition.points():
        if p.id in seen:
            continue
        seen.add(p.id)
        rec = latest.get(p.id)
        if rec is not None and (rec.get("status") == "ok" or not retry_failed):
            continue
        tasks.append(Task(p.index, p.id, p.values, p.overrides))
    return tasks


def run_study(definition: StudyDefinition, executor, store: PointStore | None = None,
              retry_failed: bool = False, quiet: bool = False,
              progress_cls=Progress) -> ResultTable:
    """Run the points of ``definition`` not yet in ``store`` and return the whole table."""
    store = store if store is not None else PointStore()
    distinct = len({p.id for p in definition.points()})
    tasks = pending_tasks(definition, store.records(), retry_failed)
    progress = progress_cls(distinct, skipped=distinct - len(tasks), enabled=not quiet)

    def on_record(rec: dict) -> None:
        store.append(rec)
        progress.update(rec.get("status") == "ok")

    try:
        if tasks:
            executor.run(definition.what, definition.base, definition.options, tasks, on_record)
    finally:
        progress.close()
    return collect(definition, store.records())


def write_results(out, table: ResultTable) -> list[Path]:
    """``results.csv`` and ``results.json`` in study directory ``out``."""
    out = Path(out)
    table.write_csv(out / RESULTS_CSV)
    table.write_json(out / RESULTS_JSON)
    return [out / RESULTS_CSV, out / RESULTS_JSON]

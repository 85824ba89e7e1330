"""Record the part values of a finished default study for the replay test of the full study.

    python tools/record_study_parts.py STUDY_DIR

reads the point records of every phase of ``gyrostab study --out STUDY_DIR`` (the default
configuration on newt-stockholm) and writes their values, figures left out, with the study's
recommended unit, to ``tests/studies/study/data/full_study_parts.json.gz``.
tests/studies/study/test_study_full_replay.py replays them through the study's own phases,
so the full configuration's plan, recommendation and unit wiring are checked in seconds. Rerun
it after a change of the study's default configuration or of the physics behind its numbers.
"""
from __future__ import annotations

import argparse
import gzip
import json
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "tests/studies/study/data/full_study_parts.json.gz"


def read_parts(study_dir: Path) -> dict:
    """Part key -> its recorded value (the last ok record of each part) over every phase."""
    parts = {}
    for f in sorted(study_dir.glob("points*/points.jsonl")):
        for line in f.read_text().splitlines():
            r = json.loads(line)
            if r.get("status") == "ok":
                parts[r["values"]["part"]] = r["metrics"]["value"]
    return parts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir", type=Path)
    args = ap.parse_args(argv)
    report = json.loads((args.study_dir / "study.json").read_text())
    data = {"config": report["config"], "scenario": report["scenario"]["name"],
            "recommended": report["answers"]["size"]["recommended"],
            "controller": report["answers"]["controller"]["recommended"],
            "parts": read_parts(args.study_dir)}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_bytes(gzip.compress(json.dumps(data, sort_keys=True).encode(), mtime=0))
    print(f"{OUT}: {len(data['parts'])} parts, {OUT.stat().st_size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

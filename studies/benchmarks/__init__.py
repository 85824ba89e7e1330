"""Benchmarks behind `gyrostab bench`: each module has ``run(repeat) -> dict`` of timing keys.

Timings are medians over ``repeat`` runs in one process; they are never asserted in tests.
"""

#: Benchmark modules, run in this order by `gyrostab bench`.
BENCH_MODULES = ("core", "hydro", "nmpc", "sizing", "sweep", "study", "bem")

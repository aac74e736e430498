"""Several runs side by side, one process each (ANDES is single-threaded and holds
the GIL; a run is independent of every other)."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

from . import master


def default_jobs() -> int:
    return max(1, min(int(os.environ.get("GRID_JOBS", "0")) or os.cpu_count() or 1, 8))


def map_jobs(fn, items, jobs=None) -> list:
    """[fn(x) for x in items], over `jobs` processes (fn must be picklable)."""
    items = list(items)
    jobs = min(jobs or default_jobs(), len(items)) if items else 1
    if jobs <= 1:
        return [fn(x) for x in items]
    # spawn: a fresh interpreter per worker, whatever FMUs the parent has loaded.
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        return list(pool.map(fn, items))


def run_many(specs, jobs=None) -> list:
    """master.run of each Spec, in that order."""
    return map_jobs(master.run, specs, jobs)

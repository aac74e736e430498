"""Several master runs side by side, one process each (ANDES is single-threaded and
holds the GIL; a run is independent of every other)."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

from . import master


def _one(spec):
    args, kwargs = spec
    return master.run(*args, **kwargs)


def default_jobs() -> int:
    return max(1, min(int(os.environ.get("GRID_JOBS", "0")) or os.cpu_count() or 1, 8))


def run_many(specs, jobs=None):
    """`specs`: a list of (args, kwargs) of master.run; the Results in that order."""
    specs = list(specs)
    jobs = min(jobs or default_jobs(), len(specs))
    if jobs <= 1:
        return [_one(s) for s in specs]
    # spawn: a fresh interpreter per worker, whatever FMUs the parent has loaded.
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        return list(pool.map(_one, specs))

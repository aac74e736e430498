"""The variable speed hydropower plant's Python side: driving VSHP.fmu and
Generator.fmu with FMPy, the paper's analyses, the grid study on ANDES, the
coupling (SSP, HELICS), the benchmarks and the scipy reference models.

`vshp.fmu_path("VSHP")` / `vshp.fmu_path("Generator")` locate the FMUs; the
command line is `vshp --help` (or `python -m vshp --help`).
"""

from __future__ import annotations

import os
import pathlib

__version__ = "0.1.0"

FMU_NAMES = ("VSHP", "Generator")

_HERE = pathlib.Path(__file__).resolve().parent
# The wheel carries the multi-platform FMUs here (`make wheel` copies them in).
PACKAGED = _HERE / "fmus"
# python/vshp/ in a source checkout: the repository two levels up.
SOURCE_ROOT = _HERE.parents[1] if (_HERE.parents[1] / "Cargo.toml").is_file() else None


def work_dir() -> pathlib.Path:
    """Where generated files go: the checkout's target/, or the user's cache
    (XDG_CACHE_HOME, else ~/.cache) under vshp/ where the package is installed."""
    if SOURCE_ROOT is not None:
        return SOURCE_ROOT / "target"
    return pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache")) / "vshp"


def fmu_path(name: str = "VSHP", check: bool = True) -> pathlib.Path:
    """The FMU `name` ("VSHP" or "Generator").

    In a source checkout, the tree's own builds: target/fmu/ (`cargo build
    --release`, native), else target/dist/ (`make dist`, every platform); a
    copy left in the package folder by `make wheel` may be older than either,
    so it is not used there. Installed from the wheel: the FMU it carries.
    With `check` False a missing FMU is no error: the first place it is
    looked for comes back (for callers that name what is missing themselves).
    """
    if name not in FMU_NAMES:
        raise ValueError(f"unknown FMU {name!r}; one of {FMU_NAMES}")
    if SOURCE_ROOT is not None:
        candidates = [SOURCE_ROOT / "target" / "fmu", SOURCE_ROOT / "target" / "dist"]
        hint = "run `cargo build --release` (target/fmu/) or `make dist` (target/dist/)"
    else:
        candidates = [PACKAGED]
        hint = "this installation carries no FMUs: install the wheel `make wheel` builds"
    for folder in candidates:
        path = folder / f"{name}.fmu"
        if path.is_file():
            return path
    if not check:
        return candidates[0] / f"{name}.fmu"
    raise FileNotFoundError(f"{name}.fmu is not in {', '.join(map(str, candidates))}: {hint}")

"""The wheel of `make wheel` (dist/vshp-<version>-py3-none-any.whl): both FMUs of
`make dist` inside it as package data, and the `vshp` command of a fresh venv
holding only the wheel (its dependencies from PyPI or pip's cache), run from a
temporary directory without PYTHONPATH, so nothing of the checkout is on its path.
Its S1 must equal S1 through the checkout's own FMU."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.util import write_csv

import vshp
from vshp import scenario

ROOT = Path(__file__).resolve().parents[2]
WHEEL = ROOT / "dist" / f"vshp-{vshp.__version__}-py3-none-any.whl"
# As tests/platforms/test_dist.py: another build of the same code, relative, floor 1.
TOL = 1e-12


@pytest.fixture(scope="module")
def wheel():
    if not WHEEL.is_file():
        pytest.fail(f"{WHEEL} is missing: run `make wheel`")
    return WHEEL


def test_the_wheel_carries_both_dist_fmus(wheel):
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for fmu in vshp.FMU_NAMES:
            packaged = z.read(f"vshp/fmus/{fmu}.fmu")
            assert packaged == (ROOT / "target" / "dist" / f"{fmu}.fmu").read_bytes(), \
                f"{fmu}.fmu in the wheel is not target/dist's: run `make wheel` again"
        assert "vshp/coupling/SystemStructure.ssd" in names
        entry_points = next(n for n in names if n.endswith(".dist-info/entry_points.txt"))
        assert "vshp = vshp.__main__:main" in z.read(entry_points).decode()
    assert {n.split("/")[0] for n in names} == {"vshp", f"vshp-{vshp.__version__}.dist-info"}


@pytest.fixture(scope="module")
def venv_bin(wheel, tmp_path_factory):
    """bin/ of a fresh venv with the wheel installed."""
    env_dir = tmp_path_factory.mktemp("wheel-venv")
    subprocess.run([sys.executable, "-m", "venv", str(env_dir)], check=True)
    subprocess.run([str(env_dir / "bin" / "python"), "-m", "pip", "install", "--quiet",
                    "--disable-pip-version-check", str(wheel)],
                   check=True, env=clean_env(), cwd=str(env_dir), timeout=900)
    return env_dir / "bin"


def clean_env():
    """This process's environment without anything that points Python at the checkout."""
    return {k: v for k, v in os.environ.items()
            if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")}


def run(cmd, cwd):
    out = subprocess.run(cmd, cwd=str(cwd), env=clean_env(), capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


def test_vshp_run_s1_from_the_wheel(venv_bin, tmp_path):
    where = run([str(venv_bin / "python"), "-c",
                 "import vshp; print(vshp.__file__); print(vshp.fmu_path('VSHP')); "
                 "print(vshp.fmu_path('Generator'))"], tmp_path).split()
    site = venv_bin.parent.resolve()
    assert all(Path(p).resolve().is_relative_to(site) for p in where), where
    assert Path(where[1]).parent.name == "fmus"

    run([str(venv_bin / "vshp"), "run", "S1", "--out", "out"], tmp_path)
    csv = tmp_path / "out" / "S1.csv"
    assert csv.is_file() and (tmp_path / "out" / "S1.png").is_file()
    got = np.genfromtxt(csv, delimiter=",", names=True)
    assert len(got) == 30001 and got["time"][-1] == pytest.approx(300.0)
    final = got[-1]
    # 300 s after the load step 0.5 -> 0.9 the governor has the speed back near its
    # reference (the surge tank's slow swing still decaying, 2.5e-3 pu at 300 s) and
    # the turbine delivers the new load; the step itself took the speed down ~0.2 pu.
    assert final["omega"] == pytest.approx(1.0, abs=1e-2)
    assert final["P_m"] == pytest.approx(0.9, abs=2e-2)
    assert 0.0 < final["g"] < 1.0 and 0.0 < final["h"] < 1.2 and 0.0 < final["q"] < 1.2
    assert 0.7 < got["omega"].min() < 0.9

    # The same scenario in this process through the checkout's own FMU, same writer.
    write_csv(str(tmp_path / "here.csv"), scenario.s1(str(vshp.fmu_path("VSHP"))))
    here = np.genfromtxt(tmp_path / "here.csv", delimiter=",", names=True)
    for name in got.dtype.names:
        scale = np.maximum(1.0, np.abs(here[name]))
        assert np.max(np.abs(got[name] - here[name]) / scale) <= TOL, name


def test_vshp_grid_from_the_wheel(venv_bin, tmp_path):
    """The grid study's command is there without ANDES installed (vshp[grid] adds it)."""
    out = run([str(venv_bin / "vshp"), "grid", "--help"], tmp_path)
    assert "study50" in out

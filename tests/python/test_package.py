"""The vshp package itself: where vshp.fmu_path finds the FMUs, the `vshp`
command's table, and no sys.path manipulation left in the Python sources."""

import importlib
import re
import subprocess
import sys

import pytest

import vshp
from vshp.__main__ import COMMANDS

from conftest import ROOT


def test_the_checkout_is_the_source_root():
    assert vshp.SOURCE_ROOT == ROOT
    assert vshp.work_dir() == ROOT / "target"


def test_fmu_path_prefers_the_native_build_then_dist(tmp_path, monkeypatch):
    monkeypatch.setattr(vshp, "SOURCE_ROOT", tmp_path)
    (tmp_path / "target" / "dist").mkdir(parents=True)
    (tmp_path / "target" / "fmu").mkdir()
    dist = tmp_path / "target" / "dist" / "VSHP.fmu"
    dist.write_bytes(b"")
    assert vshp.fmu_path("VSHP") == dist
    native = tmp_path / "target" / "fmu" / "VSHP.fmu"
    native.write_bytes(b"")
    assert vshp.fmu_path("VSHP") == native


def test_a_missing_fmu_names_what_to_build(tmp_path, monkeypatch):
    monkeypatch.setattr(vshp, "SOURCE_ROOT", tmp_path)
    with pytest.raises(FileNotFoundError, match=r"cargo build --release.*make dist"):
        vshp.fmu_path("Generator")
    assert vshp.fmu_path("Generator", check=False) == tmp_path / "target/fmu/Generator.fmu"
    with pytest.raises(ValueError, match="unknown FMU"):
        vshp.fmu_path("vshp")


def test_installed_without_a_checkout_it_is_the_packaged_fmu(tmp_path, monkeypatch):
    monkeypatch.setattr(vshp, "SOURCE_ROOT", None)
    monkeypatch.setattr(vshp, "PACKAGED", tmp_path)
    with pytest.raises(FileNotFoundError, match="make wheel"):
        vshp.fmu_path("VSHP")
    (tmp_path / "VSHP.fmu").write_bytes(b"")
    assert vshp.fmu_path("VSHP") == tmp_path / "VSHP.fmu"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_has_a_main(command):
    module = importlib.import_module(COMMANDS[command][0])
    assert callable(module.main)


def test_the_command_line_lists_its_commands_and_refuses_others():
    out = subprocess.run([sys.executable, "-m", "vshp", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert all(name in out for name in COMMANDS)
    bad = subprocess.run([sys.executable, "-m", "vshp", "nope"], capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown command 'nope'" in bad.stderr


def test_no_sys_path_manipulation_is_left():
    """The package is installed: nothing puts the sources on the path by hand."""
    files = [*(ROOT / "python").rglob("*.py"), *(ROOT / "tests").rglob("*.py"),
             *(ROOT / "scripts").glob("*.sh"), *(ROOT / "docs").glob("*.md"),
             ROOT / "Makefile", ROOT / "README.md", ROOT / ".ci" / "run"]
    hits = [str(f.relative_to(ROOT)) for f in files
            if f != ROOT / "tests" / "python" / "test_package.py"
            and re.search(r"sys\.path\.(insert|append)|PYTHONPATH=", f.read_text())]
    assert hits == []

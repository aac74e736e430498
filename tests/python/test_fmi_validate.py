"""The FMU passes FMPy's validation and runs from FMPy's command line."""

import pathlib
import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from vshp.fmu import platforms

FMPY = str(pathlib.Path(sys.executable).with_name("fmpy"))
ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_validate_fmu_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_cli_validate(fmu_path):
    out = subprocess.run([FMPY, "validate", fmu_path], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No problems found." in out.stdout


def test_cli_simulate(fmu_path, tmp_path):
    csv = tmp_path / "out.csv"
    cmd = [FMPY, "simulate", fmu_path, "--stop-time", "5", "--output-interval", "0.01",
           "--output-file", str(csv)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    data = np.genfromtxt(csv, delimiter=",", names=True)
    assert len(data) == 501
    assert np.all(np.isfinite(data["omega"]))


def test_model_structure_lists_the_outputs(model_description):
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    assert [u.variable.name for u in model_description.outputs] == outputs
    # Knowns are inputs and continuous states; an output that is a state
    # cannot depend on P_g or omega_ref directly (tests/python/test_fmi_structure.py
    # checks every entry against the Jacobian).
    inputs = {"P_g", "omega_ref", "omega_shaft"}
    states = {v.derivative.name for v in model_description.modelVariables if v.derivative}
    for u in model_description.outputs:
        knowns = {d.name for d in u.dependencies}
        assert knowns <= inputs | states, u.variable.name
        if u.variable.name in states:
            assert not knowns & {"P_g", "omega_ref"}, u.variable.name


def _model_structure(fmu_path):
    """The raw XML (FMPy's parser hides the order of `dependencies`)."""
    import xml.etree.ElementTree as ET
    import zipfile

    root = ET.fromstring(zipfile.ZipFile(fmu_path).read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    return variables, root.find("ModelStructure")


def test_states_are_in_ascending_value_reference_order(fmu_path):
    """Hosts built on FMI++ (mosaik-fmi, ...) sort the states by value
    reference; the standard's order (that of <Derivatives>) must agree, and so
    must the derivatives' own value references."""
    variables, structure = _model_structure(fmu_path)
    derivatives = [variables[int(u.get("index")) - 1]
                   for u in structure.find("Derivatives").findall("Unknown")]
    assert len(derivatives) == 25
    state_vrs = [int(variables[int(d.find("Real").get("derivative")) - 1].get("valueReference"))
                 for d in derivatives]
    der_vrs = [int(d.get("valueReference")) for d in derivatives]
    assert state_vrs == sorted(state_vrs) and len(set(state_vrs)) == len(state_vrs)
    assert der_vrs == sorted(der_vrs)


def test_every_dependency_list_is_sorted(fmu_path):
    """FMI 2.0 section 2.2.8: dependencies are listed in ascending order."""
    _, structure = _model_structure(fmu_path)
    lists = [u for u in structure.iter("Unknown") if u.get("dependencies")]
    assert any(u.get("index") for u in lists)
    for u in lists:
        deps = [int(i) for i in u.get("dependencies").split()]
        assert deps == sorted(deps) and len(set(deps)) == len(deps), u.attrib
    initial = structure.find("InitialUnknowns").findall("Unknown")
    assert [int(u.get("index")) for u in initial] == sorted(int(u.get("index")) for u in initial)


def _page_facts(text):
    """Interfaces, continuous states and event indicators a page or README states."""
    states = re.search(r"(\d+) continuous states", text)
    indicators = re.search(r"(\d+) event indicators", text)
    return (int(states.group(1)) if states else None,
            int(indicators.group(1)) if indicators else 0)


def test_documentation_states_what_the_xml_declares(fmu_path, model_description):
    """documentation/index.html and README.md's "Behaviour at the FMI boundary" say
    what modelDescription.xml declares: the interfaces, the continuous states and
    the event indicators."""
    with zipfile.ZipFile(fmu_path) as z:
        page = z.read("documentation/index.html").decode()
    md = model_description
    interfaces = "Co-Simulation and Model Exchange" if md.modelExchange else "Co-Simulation"
    assert f"FMI 2.0 {interfaces}," in page
    n_states = len(md.derivatives)
    declared = (n_states, md.numberOfEventIndicators)
    assert _page_facts(page) == declared, "documentation/index.html"
    readme = (ROOT / "README.md").read_text()
    boundary = readme.split("## Behaviour at the FMI boundary", 1)[1].split("\n## ", 1)[0]
    assert _page_facts(boundary) == declared, "README.md, Behaviour at the FMI boundary"


def test_readme_variables_are_the_xmls(model_description):
    """README.md's "Variables" table lists every variable but the locals, in
    value-reference order, with the XML's attributes and description."""
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Variables", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    expected = []
    for v in model_description.modelVariables:
        if v.causality == "local":
            continue
        cells = [f"`{v.name}`", v.causality, v.variability, v.type, v.unit or "",
                 "" if v.start is None else str(v.start),
                 "" if v.min is None else str(v.min), "" if v.max is None else str(v.max),
                 (v.description or "").replace("|", "\\|")]
        expected.append("| " + " | ".join(cells) + " |")
    assert rows == expected


@pytest.mark.parametrize("name", ["VSHP", "Generator"])
def test_documentation_names_the_platforms_the_archive_holds(name):
    """The page's platforms are the archive's binaries/ folders (a native
    build: its one platform; `make dist` checks the merged FMU likewise)."""
    path = ROOT / "target" / "fmu" / f"{name}.fmu"
    named, held = platforms(path)
    assert held and named == held, f"{path}: the page names {named}, binaries/ holds {held}"

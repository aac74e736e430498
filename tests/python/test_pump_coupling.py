"""VSHP pumping under the converter (docs/model.md §13, §16): the converter's
P_g into VSHP every 20 ms, VSHP's speed and its zone (P_pump_min,
P_pump_max) back. A frequency drop lowers the absorbed power; connected,
the zone holds the pump inside it through a drop that asks for less than
the zone allows, where the unconnected converter drives it out."""

import numpy as np
import pytest
from fmpy import extract, read_model_description

import vshp
from vshp.fmu import FMU2SlaveLogged, step_or_discard

DT = 0.02


def slave(name, tmp_path):
    path = str(vshp.fmu_path(name))
    md = read_model_description(path)
    s = FMU2SlaveLogged(guid=md.guid, unzipDirectory=extract(path, unzipdir=str(tmp_path / name)),
                        modelIdentifier=name, instanceName=name)
    s.instantiate()
    return s, {v.name: v.valueReference for v in md.modelVariables}


def run(tmp_path, f_low, connected, margin=None, T=120.0):
    """Pumping 0.9 pu, the grid frequency stepping to f_low at 1 s (droop 5 %):
    (rows of t, P_g, omega, phi/phi_b, P_pump_min; the Discard message or None)."""
    # FMPy's logger proxy is one per process: the instance made last keeps
    # it, and VSHP's messages are the ones read.
    g, gv = slave("Generator", tmp_path)
    v, vv = slave("VSHP", tmp_path)
    try:
        v.setInteger([vv["operating_mode"]], [2])
        v.start(inputs={vv["P_g"]: -0.9})
        g.setupExperiment(startTime=0.0)
        g.enterInitializationMode()
        zone = v.getReal([vv["P_pump_min"], vv["P_pump_max"]])
        g.setReal([gv["P_ref"], gv["f_grid"], gv["omega"]], [-0.9, 1.0, v.getReal([vv["omega"]])[0]])
        if connected:
            g.setReal([gv["P_pump_min"], gv["P_pump_max"]], zone)
        if margin is not None:
            g.setReal([gv["pump_margin"]], [margin])
        g.exitInitializationMode()
        phi_b = v.getReal([vv["phi_b"]])[0]
        t, rows = 0.0, []
        while t < T - 1e-9:
            omega, lo, hi = v.getReal([vv["omega"], vv["P_pump_min"], vv["P_pump_max"]])
            g.setReal([gv["f_grid"], gv["omega"]], [f_low if t >= 1.0 else 1.0, omega])
            if connected:
                g.setReal([gv["P_pump_min"], gv["P_pump_max"]], [lo, hi])
            g.doStep(t, DT)
            P_g = g.getReal([gv["P_g"]])[0]
            v.setReal([vv["P_g"]], [P_g])
            if step_or_discard(v, t, DT, "VSHP") is not None:
                return np.array(rows), v.log_text()
            t += DT
            q, omega = v.getReal([vv["q"], vv["omega"]])
            rows.append((t, P_g, omega, -q / omega / phi_b, lo))
        return np.array(rows), None
    finally:
        v.freeInstance()
        g.freeInstance()


def test_a_small_drop_lowers_the_absorbed_power_by_the_droop(tmp_path):
    rows, stop = run(tmp_path, 0.995, connected=True)
    assert stop is None
    # -0.9 + 20*0.005 = -0.8, and the speed falls to where the pump absorbs 0.8.
    assert rows[-1, 1] == pytest.approx(-0.8, abs=1e-9)
    assert rows[-1, 2] < rows[0, 2]
    assert np.all(rows[:, 3] > 0.75)


def test_connected_zone_holds_the_pump_inside_it(tmp_path):
    """A drop to 0.985 asks for 0.6 pu, below the zone's 0.691: held at
    P_pump_min*(1 + pump_margin), the speed settles above the zone's limit."""
    rows, stop = run(tmp_path, 0.985, connected=True)
    assert stop is None, stop
    P_min = rows[-1, 4]
    assert P_min == pytest.approx(0.6911, abs=1e-4)
    assert rows[-1, 1] == pytest.approx(-P_min * 1.02, abs=1e-9)
    assert rows[:, 3].min() > 0.75


def test_unconnected_converter_drives_the_pump_out_of_its_zone(tmp_path):
    rows, stop = run(tmp_path, 0.985, connected=False)
    assert stop is not None and "below phi_lo = 0.75" in stop, stop
    assert rows[-1, 1] == pytest.approx(-0.6, abs=1e-6)


def test_without_a_margin_the_settling_overshoot_leaves_the_zone(tmp_path):
    """Why the converter keeps a margin: held exactly at P_pump_min the speed
    settles at the zone's limit through the slow mode's overshoot, below it."""
    rows, stop = run(tmp_path, 0.985, connected=True, margin=0.0)
    assert stop is not None and "below phi_lo = 0.75" in stop, stop
    assert rows[-1, 1] == pytest.approx(-rows[-1, 4], abs=1e-9)

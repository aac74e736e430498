"""Waterway start values from drawings: the formulas of docs/model.md §2
checked by hand, and accepted by the FMU (whose Z_0 = T_w/T_e follows)."""

import math

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from vshp.paper.dimensions import Pipe, start_values

PENSTOCK = Pipe(L=600.0, A=12.0, D=3.9, f_D=0.012, a=1200.0)
TUNNEL = Pipe(L=3000.0, A=30.0, D=6.2, f_D=0.02)


def test_formulas_by_hand():
    v = start_values(PENSTOCK, TUNNEL, surge_tank_area=40.0)
    # 600*170/(9.81*12*425) = 102000/50031
    assert v["T_w"] == pytest.approx(102000 / 50031.0, rel=1e-14)
    assert v["T_e"] == pytest.approx(0.5, rel=1e-15)
    # 0.012*600*170^2/(2*9.81*3.9*144*425)
    assert v["f_p1"] == pytest.approx(208080.0 / 4682901.6, rel=1e-12)
    assert v["T_w2"] == pytest.approx(510000.0 / 125077.5, rel=1e-14)
    assert v["f_p2"] == pytest.approx(0.02 * 3000 * 28900 / (2 * 9.81 * 6.2 * 900 * 425), rel=1e-14)
    assert v["C_s"] == pytest.approx(40.0 * 425 / 170, rel=1e-15)


def test_missing_wave_speed_is_refused():
    with pytest.raises(ValueError, match="wave speed"):
        start_values(Pipe(L=600.0, A=12.0, D=3.9, f_D=0.012), TUNNEL, 40.0)


def test_the_fmu_takes_them(fmu_path, tmp_path):
    v = start_values(PENSTOCK, TUNNEL, surge_tank_area=40.0)
    md = read_model_description(fmu_path)
    vr = {x.name: x.valueReference for x in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path, str(tmp_path)),
                    modelIdentifier="VSHP", instanceName="dims")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr[k] for k in v], list(v.values()))
    fmu.exitInitializationMode()
    Z_0, P_m = fmu.getReal([vr["Z_0"], vr["P_m"]])
    assert Z_0 == pytest.approx(v["T_w"] / v["T_e"], rel=1e-15)
    assert math.isfinite(P_m)
    fmu.terminate()
    fmu.freeInstance()

"""Fixtures for testing the packaged FMU through FMPy's low-level API."""

import math
import pathlib
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, printLogMessage
from fmpy.logging import addLoggerProxy

import vshp
from vshp.fmu import FMU2ModelLogged, FMU2SlaveLogged

ROOT = pathlib.Path(__file__).resolve().parents[2]

# FMPy's native logger proxy (fmpy.logging.addLoggerProxy) keeps ONE global
# pointer to the Python logger it wraps, shared by every callbacks struct it
# has proxied, FMPy's own defaultCallbacks included. After a test's custom
# logger is freed, the next FMU that logs through the default callbacks calls
# a dangling pointer and the process segfaults (an FMPy limitation, seen with
# simulate_fmu after any custom logger). After every test the proxy is
# pointed back at FMPy's printing logger, through callbacks kept alive here.
_PRINT_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)
_DEFAULT_LOGGING = fmi2CallbackFunctions()


@pytest.fixture(autouse=True)
def restore_fmpy_default_logger():
    yield
    # addLoggerProxy only takes a logger that is not its proxy yet.
    _DEFAULT_LOGGING.logger = _PRINT_LOGGER
    addLoggerProxy(byref(_DEFAULT_LOGGING))


@pytest.fixture(scope="session")
def fmu_path():
    try:
        return str(vshp.fmu_path("VSHP"))
    except FileNotFoundError as e:
        pytest.fail(str(e))


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    return extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def vr(model_description):
    """Value reference by variable name."""
    return {v.name: v.valueReference for v in model_description.modelVariables}


@pytest.fixture
def make_slave(model_description, unzipdir):
    """Factory of instantiated slaves, freed after the test."""
    made = []

    def make(name="vshp", guid=None, instantiate=True, loggingOn=False):
        s = FMU2SlaveLogged(
            guid=guid or model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        if instantiate:
            s.instantiate(loggingOn=loggingOn)
            made.append(s)
        return s

    yield make
    for s in made:
        s.freeInstance()


@pytest.fixture
def make_model(model_description, unzipdir):
    """Factory of instantiated Model Exchange instances, freed after the test."""
    made = []

    def make(name="vshp-me", loggingOn=False):
        m = FMU2ModelLogged(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.modelExchange.modelIdentifier,
            instanceName=name,
        )
        m.instantiate(loggingOn=loggingOn)
        made.append(m)
        return m

    yield make
    for m in made:
        m.freeInstance()


def finite(rows):
    return all(math.isfinite(x) for row in rows for x in row)

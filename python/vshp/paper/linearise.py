"""Linearisation through the FMU's Model Exchange interface.

`linearise` uses fmi2GetDirectionalDerivative, which the project requires to be
exact (analytic or forward-mode AD inside the FMU). It never falls back to
finite differences: when the FMU offers no Model Exchange, or no directional
derivatives, it raises `ModelExchangeUnavailable`.

`finite_difference_linearise` is the separately named central
finite-difference Jacobian of fmi2GetDerivatives (and of the outputs), used
by the tests to validate the exact one; it needs Model Exchange too (Co-
Simulation has no fmi2GetDerivatives).

The operating point is the equilibrium the FMU computes at
ExitInitializationMode for the inputs (P_g, omega_ref) (docs/model.md §7).
States a model does not use are held constant by the FMU (zero rows and
columns); they are dropped from A, B, C (the full matrices stay available).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from fmpy.fmi1 import FMICallException

from .. import fmu as F
from .linear import ModalResult, modal_analysis


class ModelExchangeUnavailable(NotImplementedError):
    """The FMU offers no Model Exchange (or no directional derivatives)."""


@dataclass
class LinearModel:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: list
    input_names: list
    output_names: list
    x0: np.ndarray
    u0: np.ndarray
    y0: np.ndarray
    method: str  # "directional_derivative" or "central_fd"
    params: dict = field(default_factory=dict)
    operating_point: dict = field(default_factory=dict)
    # Before dropping the held-constant states:
    A_full: np.ndarray | None = None
    B_full: np.ndarray | None = None
    C_full: np.ndarray | None = None
    state_names_full: list | None = None
    kept: np.ndarray | None = None

    def modal(self) -> ModalResult:
        return modal_analysis(self.A, self.state_names)


def _operating_point(op) -> dict:
    if op is None:
        return {"P_g": 0.6, "omega_ref": 1.0}
    if isinstance(op, dict):
        return {"omega_ref": 1.0, **op}
    P_g, omega_ref = op
    return {"P_g": float(P_g), "omega_ref": float(omega_ref)}


def require_model_exchange(fmu_path, directional=True):
    md, _ = F.unpacked(fmu_path)
    if md.modelExchange is None:
        raise ModelExchangeUnavailable(
            f"{fmu_path} has no Model Exchange interface: the "
            "eigen analysis needs fmi2GetDerivatives and the exact "
            "fmi2GetDirectionalDerivative. Finite differences of Co-Simulation runs are "
            "deliberately not substituted (the analysis requires exact Jacobians).")
    if directional and not md.modelExchange.providesDirectionalDerivative:
        raise ModelExchangeUnavailable(
            f"{fmu_path} offers Model Exchange without providesDirectionalDerivative=\"true\": "
            "exact Jacobians are not available; use finite_difference_linearise only as a "
            "cross-check.")
    return md


class _MESession(F.Session):
    """An ME instance in continuous-time mode at the equilibrium."""

    def __init__(self, fmu_path, params, op, name="linearise"):
        md, unzipdir = F.unpacked(fmu_path)
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.fmu = F.FMU2ModelLogged(guid=md.guid, unzipDirectory=unzipdir,
                                     modelIdentifier=md.modelExchange.modelIdentifier,
                                     instanceName=name)
        self.fmu.instantiate()
        try:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
            F._set(self.fmu, self.vars, params)
            F._set(self.fmu, self.vars, op)
            self.fmu.exitInitializationMode()
            for _ in range(100):
                needed, terminate, *_ = self.fmu.newDiscreteStates()
                if terminate:
                    raise F.InitialisationError("the FMU asked to terminate at initialisation")
                if not needed:
                    break
            self.fmu.enterContinuousTimeMode()
        except FMICallException as e:
            text = self.fmu.log_text()
            self.fmu.freeInstance()
            raise F.InitialisationError(text or str(e)) from e
        ders = md.derivatives
        self.der_vrs = [d.variable.valueReference for d in ders]
        self.state_vrs = [d.variable.derivative.valueReference for d in ders]
        self.state_md_names = [d.variable.derivative.name for d in ders]
        self.nx = len(ders)
        shaft = int(params.get("shaft_model", 1))
        self.input_names = ["P_g", "omega_ref"] if shaft == 1 else ["omega_shaft", "omega_ref"]
        self.input_vrs = [self.vars[n].valueReference for n in self.input_names]
        self.output_names = [o.variable.name for o in md.outputs]
        self.output_vrs = [o.variable.valueReference for o in md.outputs]
        self._x = np.zeros(self.nx)
        self._dx = np.zeros(self.nx)

    def states(self):
        from ctypes import POINTER
        from fmpy.fmi2 import fmi2Real
        self.fmu.getContinuousStates(self._x.ctypes.data_as(POINTER(fmi2Real)), self.nx)
        return self._x.copy()

    def set_states(self, x):
        from ctypes import POINTER
        from fmpy.fmi2 import fmi2Real
        x = np.ascontiguousarray(x, dtype=float)
        self.fmu.setContinuousStates(x.ctypes.data_as(POINTER(fmi2Real)), self.nx)

    def derivatives(self):
        from ctypes import POINTER
        from fmpy.fmi2 import fmi2Real
        self.fmu.getDerivatives(self._dx.ctypes.data_as(POINTER(fmi2Real)), self.nx)
        return self._dx.copy()

    def inputs(self):
        return np.array(self.fmu.getReal(self.input_vrs))

    def set_inputs(self, u):
        self.fmu.setReal(self.input_vrs, [float(v) for v in u])

    def outputs(self):
        return np.array(self.fmu.getReal(self.output_vrs))



def _display_names(session, params):
    """State names: the layout's (src/plant/system/mod.rs) when the FMU declares
    the full layout, otherwise the model description's."""
    layout = F.state_layout(params)
    if session.nx == len(layout):
        return [name for _, name, _ in layout], np.array([u for _, _, u in layout])
    return list(session.state_md_names), None


def _finish(A, B, C, D, session, params, op, method, x0, u0, y0, drop_unused):
    names, used = _display_names(session, params)
    zero_row = ~np.any(A != 0.0, axis=1) & ~np.any(B != 0.0, axis=1)
    zero_col = ~np.any(A != 0.0, axis=0)
    numeric_unused = zero_row & zero_col
    if used is None:
        used = ~numeric_unused
    else:
        bad = [names[k] for k in np.flatnonzero(~used & ~zero_row)]
        if bad:
            raise RuntimeError(f"states {bad} should be held constant for {params} but have "
                               "non-zero derivative rows: the FMU's state layout differs from "
                               "src/plant/system/mod.rs as this tool assumes")
    keep = used if drop_unused else np.ones(len(names), bool)
    idx = np.flatnonzero(keep)
    return LinearModel(
        A=A[np.ix_(idx, idx)], B=B[idx, :], C=C[:, idx], D=D,
        state_names=[names[k] for k in idx], input_names=list(session.input_names),
        output_names=list(session.output_names), x0=x0[idx], u0=u0, y0=y0, method=method,
        params=dict(params), operating_point=dict(op), A_full=A, B_full=B, C_full=C,
        state_names_full=names, kept=keep)


def _prepare(params, operating_point):
    params = dict(params or {})
    s = F.structure_of(params)
    if s["penstock"] == "travelling_wave":
        if s["turbine"] in ("euler", "ieee"):
            raise ValueError("the travelling-wave penstock has no finite state (a delay): "
                             "linearise with penstock_model = 3 (lumped_tanh) or 1 (rigid)")
        # Hygov and Linearised ignore the penstock (docs/model.md D10); ME would
        # run travelling_wave as the lumped tanh of order 8 (D16), so ask for
        # the lumped one of the given order.
        params["penstock_model"] = F.PENSTOCKS["lumped_tanh"]
    params.setdefault("penstock_model", F.PENSTOCKS["lumped_tanh"])
    return params, _operating_point(operating_point)


def linearise(fmu_path=None, params=None, operating_point=None, drop_unused=True,
              ) -> LinearModel:
    """A, B, C, D of the FMU at the equilibrium for operating_point
    ((P_g, omega_ref) or a dict), from fmi2GetDirectionalDerivative:
    A = d(der x)/dx, B = d(der x)/du, C = dy/dx, D = dy/du with u = (P_g,
    omega_ref) and y the FMU's outputs. Exact by the FMU's contract."""
    require_model_exchange(fmu_path, directional=True)
    params, op = _prepare(params, operating_point)
    with _MESession(fmu_path, params, op) as s:
        x0, u0, y0 = s.states(), s.inputs(), s.outputs()
        unknowns = s.der_vrs + s.output_vrs
        knowns = s.state_vrs + s.input_vrs
        J = np.empty((len(unknowns), len(knowns)))
        for j, vr in enumerate(knowns):
            J[:, j] = s.fmu.getDirectionalDerivative(unknowns, [vr], [1.0])
        nx, nu = s.nx, len(s.input_vrs)
        A, B = J[:nx, :nx], J[:nx, nx:nx + nu]
        C, D = J[nx:, :nx], J[nx:, nx:nx + nu]
        return _finish(A, B, C, D, s, params, op, "directional_derivative", x0, u0, y0,
                       drop_unused)


def finite_difference_linearise(fmu_path=None, params=None, operating_point=None,
                                rel_step=1e-6, drop_unused=True) -> LinearModel:
    """Central finite differences of fmi2GetDerivatives and of the outputs
    with respect to the states (fmi2SetContinuousStates) and the inputs:
    a cross-check of `linearise`, never a substitute for it."""
    require_model_exchange(fmu_path, directional=False)
    params, op = _prepare(params, operating_point)
    with _MESession(fmu_path, params, op, name="fd") as s:
        x0, u0, y0 = s.states(), s.inputs(), s.outputs()
        nx, nu, ny = s.nx, len(u0), len(y0)
        J = np.empty((nx + ny, nx + nu))
        for j in range(nx + nu):
            base = x0[j] if j < nx else u0[j - nx]
            h = rel_step * max(abs(base), 1.0)
            cols = []
            for sign in (1.0, -1.0):
                if j < nx:
                    x = x0.copy()
                    x[j] += sign * h
                    s.set_states(x)
                else:
                    u = u0.copy()
                    u[j - nx] += sign * h
                    s.set_inputs(u)
                cols.append(np.concatenate([s.derivatives(), s.outputs()]))
            s.set_states(x0)
            s.set_inputs(u0)
            J[:, j] = (cols[0] - cols[1]) / (2.0 * h)
        A, B = J[:nx, :nx], J[:nx, nx:]
        C, D = J[nx:, :nx], J[nx:, nx:]
        return _finish(A, B, C, D, s, params, op, "central_fd", x0, u0, y0, drop_unused)

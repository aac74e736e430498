"""Analysis tool and paper-reproduction pipeline for the VSHP FMU.

Modules:

- `vshp.fmu` (shared with the grid study and the tests): driving the packaged
  FMU through FMPy (Co-Simulation runs, the equilibrium at
  ExitInitializationMode, structural parameters).
- `linear`: the linear-analysis core in numpy (eigenvalues, frequency,
  damping, left/right eigenvectors, participation factors, writers).
- `linearise`: A, B, C, D through Model Exchange and
  fmi2GetDirectionalDerivative (exact), and the separately named central
  finite-difference cross-check of fmi2GetDerivatives.
- `scenarios`: S1-S3 step responses, F1 efficiency curves, the stall demo.
- `sweeps`: E1-E3 eigenvalue sweeps and participation matrices.
- `plots`, `report`: figures and docs/paper-reproduction.md.

CLI: `vshp paper --help`.
"""

from .linear import ModalResult, modal_analysis  # noqa: F401
from .linearise import (  # noqa: F401
    LinearModel,
    ModelExchangeUnavailable,
    finite_difference_linearise,
    linearise,
)

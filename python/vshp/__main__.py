"""vshp: the command line of the VSHP package.

    vshp run [S1] [--fmu F] [--out DIR]     scenario S1 (CSV and figure)
    vshp paper [--fmu F] paper|linearise    the paper's analyses (docs/model.md §11)
    vshp grid study|study50|report|...      the grid study on ANDES (docs/grid-study.md)
    vshp compare OLD.fmu NEW.fmu            two VSHP.fmu builds, bit for bit
    vshp reference-results | xc             reference results in the FMUs, cross-check set

`vshp COMMAND --help` gives each command's options; `vshp --help` lists them all.
"""

from __future__ import annotations

import importlib
import sys

# command -> (module with main(argv), what it does)
COMMANDS = {
    "run": ("vshp.scenario", "scenario S1 through the FMU: CSV and figure"),
    "paper": ("vshp.paper.__main__", "the paper's analyses: S1-S3, F1, claim 8, E1-E3, "
              "linearisation"),
    "grid": ("vshp.grid.__main__", "the grid study on ANDES (IEEE 14-bus, Nordic 44)"),
    "compare": ("vshp.compare.plant", "two builds of VSHP.fmu, bit for bit"),
    "reference-results": ("vshp.reference_results", "the FMI-LS-REF reference results the "
                          "FMUs carry (modelDescription/reference/)"),
    "xc": ("vshp.xc", "the FMI cross-check set of both FMUs (target/xc/)"),
    "compare-converter": ("vshp.compare.converter", "two builds of Generator.fmu, bit for bit"),
    "ssp": ("vshp.coupling.ssp", "VSHP.fmu + Generator.fmu as an SSP system (FMPy)"),
    "coupling-table": ("vshp.coupling.table", "external-shaft coupling error table"),
    "helics": ("vshp.coupling.helics_run", "the HELICS federation (needs vshp[helics])"),
    "bench": ("vshp.bench.report", "the benchmark report (after cargo bench)"),
    "bench-fmpy": ("vshp.bench.fmpy_host", "S2 through FMPy, timed"),
    "bench-scipy": ("vshp.bench.scipy_ref", "S2 through scipy's solve_ivp, timed"),
    "bench-steps": ("vshp.bench.steps", "internal steps an FMU takes in S2"),
    "grid-unit-figures": ("vshp.tools.grid_unit_figures", "best efficiency and the converter's "
                          "frequency event (docs/model.md §12-§13)"),
    "pump-map": ("vshp.tools.pump_map", "the pump's steady map: power, flow, efficiency "
                 "against speed at three heads (docs/model.md §16)"),
    "wave-accuracy": ("vshp.tools.wave_accuracy", "travelling-wave accuracy against tolerances"),
    "closure-convergence": ("vshp.tools.closure_convergence", "closure convergence study"),
    "fuzz-seeds": ("vshp.tools.fuzz_seeds", "the fuzz corpora's hand-made seeds"),
}


def usage() -> str:
    width = max(map(len, COMMANDS))
    lines = [f"  {name:<{width}}  {what}" for name, (_, what) in COMMANDS.items()]
    return "usage: vshp COMMAND [ARGS...]\n\ncommands:\n" + "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[0] + "\n\n" + usage())
        return 0 if argv else 2
    if argv[0] == "--version":
        from . import __version__

        print(__version__)
        return 0
    if argv[0] not in COMMANDS:
        print(f"vshp: unknown command {argv[0]!r}\n\n{usage()}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())

"""Bit-for-bit comparison of two builds of VSHP.fmu at their common interface:
every turbine and penstock model, a P_g step and an omega_ref step with the
internal shaft and an omega_shaft step with the external one, every common output at every communication point, the default values of every
other variable. Prints the largest difference; exits 1 if any is not 0.

    vshp compare OLD.fmu NEW.fmu
"""

import sys

import numpy as np

from .builds import builds_from_command_line, simulate

DT, T_END = 0.01, 60.0


def run(unzipdir, md, names, turbine, penstock, event):
    shaft = 2 if event[0] == "omega_shaft" else 1
    return simulate(unzipdir, md, names, DT, T_END,
                    ints={"turbine_model": turbine, "penstock_model": penstock,
                          "shaft_model": shaft},
                    events=[(500, "set", *event)])


def main(argv=None):
    mds, dirs, names = builds_from_command_line("vshp compare", __doc__.splitlines()[0], argv)
    starts = [{v.name: v.start for v in md.modelVariables} for md in mds]
    changed = [n for n in starts[0] if n in starts[1] and starts[0][n] != starts[1][n]]
    worst = 0.0
    for turbine in (1, 2, 3, 4):
        for penstock in (1, 2, 3):
            for event in (("P_g", 0.9), ("omega_ref", 0.95), ("omega_shaft", 0.99)):
                y = [run(d, md, names, turbine, penstock, event)
                     for d, md in zip(dirs, mds)]
                diff = np.abs(y[0] - y[1]).max()
                worst = max(worst, diff)
                print(f"turbine {turbine} penstock {penstock} {event[0]} step: "
                      f"max |difference| = {diff:.3g} over {len(names)} outputs x {len(y[0])} points")
    print(f"start values that differ: {changed or 'none'}")
    print(f"largest difference: {worst}")
    sys.exit(0 if worst == 0.0 and not changed else 1)


if __name__ == "__main__":
    main()

"""Bit-for-bit comparison of two builds of Generator.fmu at their common
interface: frequency events with droop, virtual inertia, the speed guard and
the boost above P_avail acting, the frequency below the FFR's default level
0.994 inside steps (input ramps through fmi2SetRealInputDerivatives and steps through
fmi2SetReal), every common output at every communication point. Inputs the
old build lacks keep their defaults in the new one. Prints the largest
difference; exits 1 if any output is not the same bits.

    vshp compare-converter OLD.fmu NEW.fmu
"""

import sys

import numpy as np

from .builds import builds_from_command_line, simulate

DT, T_END = 0.01, 30.0

# (time, kind, variable, value): "set" = fmi2SetReal, "rate" = an input derivative.
EVENTS = {
    "dip_with_inertia_into_the_guard": (
        {"P_ref": 0.7, "H_v": 4.0},
        [(1.0, "rate", "f_grid", -0.005), (3.0, "rate", "f_grid", 0.0),
         (2.0, "rate", "omega", -0.03), (7.0, "rate", "omega", 0.0),
         (10.0, "rate", "f_grid", 0.0025), (12.0, "rate", "omega", 0.03),
         (17.0, "rate", "omega", 0.0), (14.0, "rate", "f_grid", 0.0)],
    ),
    "steps_with_dead_band_and_built_in_step": (
        {"P_ref": 0.6, "H_v": 2.0, "dz": 0.001, "P_step": 0.2, "t_step": 4.005},
        [(1.0, "set", "f_grid", 0.99), (6.0, "set", "omega", 0.85),
         (9.0, "set", "f_grid", 1.004), (12.0, "set", "P_ref", 1.2),
         (15.0, "set", "omega", 1.0), (20.0, "set", "f_grid", 0.97)],
    ),
    # The boost from 4.846 s and 0.994 crossed at 5.615 s, both inside steps.
    "boost_and_a_ramp_through_the_ffr_level": (
        {"P_ref": 0.7, "P_avail": 0.8, "H_v": 2.0, "t_boost": 5.0},
        [(1.0, "rate", "f_grid", -0.0013), (9.0, "rate", "f_grid", 0.0),
         (20.0, "set", "f_grid", 1.0)],
    ),
}


def run(unzipdir, md, names, start, events):
    return simulate(unzipdir, md, names, DT, T_END, reals=start, tolerance=1e-8,
                    events=[(round(t / DT), kind, name, value)
                            for t, kind, name, value in events])


def main(argv=None):
    mds, dirs, names = builds_from_command_line("vshp compare-converter", __doc__.splitlines()[0],
                                                argv)
    worst, identical = 0.0, True
    for label, (start, events) in EVENTS.items():
        y = [run(d, md, names, start, events) for d, md in zip(dirs, mds)]
        diff = np.abs(y[0] - y[1]).max()
        same = np.array_equal(y[0].view(np.uint64), y[1].view(np.uint64))
        worst, identical = max(worst, diff), identical and same
        print(f"{label}: max |difference| = {diff:.3g}, bit-identical {same}, "
              f"over {len(names)} outputs x {len(y[0])} points")
    print(f"largest difference: {worst:.3g}, bit-identical {identical}")
    sys.exit(0 if identical else 1)


if __name__ == "__main__":
    main()

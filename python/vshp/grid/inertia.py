"""The effective inertia of a run: the inertia constant H of a synchronous machine at
bus 8, in place of the unit and at its dispatch, holding its mechanical power, that
gives the same RoCoF (master.rocof) after the same event. Found by bisection on
ANDES runs: RoCoF falls monotonically in size as H grows."""

from __future__ import annotations

import functools

import numpy as np

from . import master
from .grid import F_N, Grid, Machine

H_LO, H_HI = 0.05, 30.0   # s, the bracket (the machine needs M = 2H > 0)
H_TOL = 0.02              # s


@functools.lru_cache(maxsize=None)
def machine_rocof(H: float, p0: float, event: str, dt: float = master.DT) -> float:
    """RoCoF (Hz/s) of the COI frequency with a machine of inertia H at bus 8."""
    ev = master.EVENTS[event]
    grid = Grid(Machine(2.0 * H, "paux"), p0, ev, dt)
    t_end = ev.t + 0.5 + 0.5
    n = round(t_end / dt)
    t, f = [0.0], [grid.coi_frequency()]
    for k in range(n):
        grid.step((k + 1) * dt)
        t.append((k + 1) * dt)
        f.append(grid.coi_frequency())
    return master.rocof(np.array(t), np.array(f) * F_N, ev.t)


def effective_inertia(rocof_hz_s: float, p0: float, event: str, dt: float = master.DT):
    """(H_eff in s, 'exact' | 'below' | 'above'): 'below'/'above' when the RoCoF is
    steeper than with H_LO or flatter than with H_HI (H_eff is then that bound)."""
    target = abs(rocof_hz_s)
    lo, hi = H_LO, H_HI
    if target >= abs(machine_rocof(lo, p0, event, dt)):
        return lo, "below"
    if target <= abs(machine_rocof(hi, p0, event, dt)):
        return hi, "above"
    while hi - lo > H_TOL:
        mid = 0.5 * (lo + hi)
        if abs(machine_rocof(mid, p0, event, dt)) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi), "exact"

"""External shaft (shaft_model = 2) coupled with an inertia in Python
reproduces the internal-shaft run of S1 (docs/coupling.md)."""


import pytest


from vshp.coupling import common as cc

T_END = 300.0  # all of S1


@pytest.fixture(scope="module")
def reference(fmu_path, unzipdir):
    return cc.monolithic(0.01, T_END, fmu_path, unzipdir)


def test_s1_transient_is_not_trivial(reference):
    omega = [w for _, w, _ in reference]
    assert min(omega) < 0.9  # the 0.4 pu load step pulls the speed down
    assert omega[-1] == pytest.approx(1.0, abs=5e-3)  # and the governor restores it


# Stated tolerances on the speed (pu), measured values in docs/coupling.md.
@pytest.mark.parametrize("dt, derivatives, tol", [
    (0.01, True, 1e-6),
    (0.01, False, 2e-3),
    (0.05, True, 2e-5),
    (0.2, True, 3e-4),
])
def test_coupled_speed_matches_the_internal_shaft(fmu_path, unzipdir, reference,
                                                  dt, derivatives, tol):
    rows = cc.coupled(dt, T_END, derivatives, fmu_path, unzipdir)
    e_w, e_p = cc.max_error(rows, reference, 0.01)
    assert e_w < tol
    assert e_p < 3 * tol


def test_derivatives_reduce_the_coupling_error(fmu_path, unzipdir, reference):
    for dt in (0.01, 0.05, 0.2):
        held = cc.max_error(cc.coupled(dt, 60.0, False, fmu_path, unzipdir), reference, 0.01)
        ramp = cc.max_error(cc.coupled(dt, 60.0, True, fmu_path, unzipdir), reference, 0.01)
        assert ramp[0] < held[0] / 50, (dt, held, ramp)

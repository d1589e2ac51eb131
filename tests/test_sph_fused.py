"""The second pass's combine fused with the corrector (Tuning.fuse_corrector, sph/interaction.py combine_correct)
does the arithmetic of the two kernels it replaces, in the same order, so the state after many steps is the same
to the last bit: tolerance zero. Cases cover the corrector's branches: fluid, moving walls and mDBC with
shifting (a roll), and two-phase air (riemann)."""
import numpy as np
import pytest
import warp as wp

import sloshing.scene
import sph

wp.config.log_level = wp.LOG_WARNING


def cases():
    a = 0.05
    dam = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    yield "dam", dam, dict(dim=2, dp=a / 10, coefsound=20.0), 200
    roll = sloshing.scene.load("p25-roll-1.04hz-8.66deg").with_overrides(settle_s=0.0, end_time_s=1.0)
    yield "roll_mdbc_shift", sph.case_from_scene(roll, 2, end_time=1.0), dict(
        dim=2, dp=6e-3, coefsound=20.0, boundary="mdbc", density_diffusion="fourtakas", shifting=True), 200
    yield "roll_air", sph.case_from_scene(roll, 2, end_time=1.0), dict(
        dim=2, dp=1e-2, phases=2, two_phase="riemann"), 150


@pytest.mark.parametrize("name,case,options,steps", list(cases()), ids=lambda v: v if isinstance(v, str) else "")
def test_fused_corrector_is_bit_identical(name, case, options, steps):
    out = {}
    for fused in (False, True):
        s = sph.Solver(case, sph.RunConfig.flat(device="cpu", progress=False, lanes=4, lane_sums="scratch",
                                                fuse_corrector=fused, **options))
        assert s.fused_corrector is fused
        s.run_steps(steps)
        out[fused] = (s.steps_done(), s.time_now(), s.particles(), s.gauge_series()[1])
    (n0, t0, p0, g0), (n1, t1, p1, g1) = out[False], out[True]
    assert n0 == n1 and t0 == t1
    for k in ("pos", "vel", "rho", "prs", "kind"):
        np.testing.assert_array_equal(p1[k], p0[k], err_msg=f"{name}: {k}")
    np.testing.assert_array_equal(g1, g0)


def test_one_lane_keeps_two_kernels():
    # with one thread per particle the sums and the moves would share a kernel (a race): never fused
    a = 0.05
    dam = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    s = sph.Solver(dam, sph.RunConfig.flat(device="cpu", progress=False, dim=2, dp=a / 10, lanes=1))
    assert not s.fused_corrector

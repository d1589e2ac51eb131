"""Restart: a run stopped, saved and resumed in a new solver matches the uninterrupted run."""
import numpy as np
import pytest
import warp as wp

import sph
from sph.geometry import InputError

wp.config.log_level = wp.LOG_WARNING


def _solver(**kw):
    a = 0.05
    case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    return sph.Solver(case, sph.RunConfig(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False,
                                          sort_every=0, **kw))


def test_resume_matches_uninterrupted_run(tmp_path):
    full = _solver()
    full.run_steps(80)
    first = _solver()
    first.run_steps(40)
    ck = str(tmp_path / "ck.npz")
    first.save_checkpoint(ck)
    second = _solver()
    second.load_checkpoint(ck)
    assert second.steps_done() == 40
    second.run_steps(40)
    assert second.steps_done() == full.steps_done() == 80
    assert abs(second.time_now() - full.time_now()) < 1e-9 * full.time_now()
    a, b = full.particles(), second.particles()
    # same arithmetic; only the list build times (so the order of each neighbour sum) may differ:
    # float32 round-off, ~1e-7 relative per step
    np.testing.assert_allclose(b["pos"], a["pos"], atol=1e-6)
    np.testing.assert_allclose(b["rho"], a["rho"], rtol=1e-5)
    ta, pa = full.gauge_series()
    tb, pb = second.gauge_series()
    assert len(ta) == len(tb)


def test_checkpoint_of_another_run_is_refused(tmp_path):
    s = _solver()
    ck = str(tmp_path / "ck.npz")
    s.save_checkpoint(ck)
    other = _solver(boundary_layers=6)    # more wall particles: another particle set
    with pytest.raises(InputError, match="another run"):
        other.load_checkpoint(ck)

"""The stray-particle policy (sph/integrator.py, issue #13 item 4): one stray fluid particle is set aside and the
run goes on (counted in the probe file); many are a blow-up that stops the run with where and when."""
import numpy as np
import pytest

import sph
from sph.config import KIND_ASIDE, RunConfig
from sph.solver import SimulationError


def _solver(**kw):
    cfg = RunConfig.flat(dim=2, dp=0.006, coefsound=20, device="cpu", progress=False, end_time=0.05, **kw)
    return sph.make_solver("p25-rest", cfg)


def _throw_out(s, i=0):
    """Put fluid particle i 1 m beside the tank (more than 2h outside the section: a stray)."""
    pos = s.state.pos.numpy()
    pos[i, 0] += 1.0
    s.state.pos.assign(pos)
    s.refresh_packed()


def test_one_stray_is_set_aside_and_the_run_goes_on():
    s = _solver()
    _throw_out(s)
    s.run()
    P = s.particles()
    assert s.set_aside_count() == 1 and P["kind"][0] == KIND_ASIDE
    assert np.allclose(P["pos"][0], 1.0e3) and np.allclose(P["vel"][0], 0.0)        # parked, frozen
    assert (P["kind"] == KIND_ASIDE).sum() == 1
    ds = sph.api.to_dataset(s)
    assert ds.attrs["set_aside_particles"] == 1 and ds.attrs["complete"] == 1
    assert "a fluid particle left the tank; particle 0 at" in ds.attrs["set_aside_first"]
    assert "t = 0.0000" in ds.attrs["set_aside_first"] and "step 0" in ds.attrs["set_aside_first"]
    # the rest of the tank is untouched by it: the calm P1 reads as in a run without the stray, to round-off of
    # the one missing particle's kernel weight at the gauge (it was not near P1: 0 exactly is not required)
    ref = _solver()
    ref.run()
    np.testing.assert_allclose(s.gauge_series()[1], ref.gauge_series()[1], atol=1.0)   # Pa, of ~500 Pa


def test_stray_abort_stops_at_the_first():
    s = _solver(stray="abort")
    _throw_out(s)
    with pytest.raises(SimulationError, match=r"blow-up at t = 0\.0+ s, step 0: a fluid particle left the tank; "
                                              r"particle 0 at"):
        s.run()


def test_many_strays_are_a_blow_up():
    """A density band no run can keep (1e-5) makes most particles strays in the first steps: more than
    stray_max_fraction of the fluid is a blow-up, not a stray, and stops the run with where and when."""
    s = _solver(rho_band=1.0e-5)
    with pytest.raises(SimulationError, match=r"blow-up at t = \d\.\d+ s, step \d+: more stray fluid particles set "
                                              r"aside than stray_max_fraction allows .*; particle \d+ at"):
        s.run()
    assert s.set_aside_count() > max(1, int(1e-3 * s.n_fluid))     # all in one step here: counted, then stopped
    # the time spent counts after a blow-up too (it stayed 0, and the summary's rate read ~1e16 particle-steps/s)
    assert s.wall_time > 0.0

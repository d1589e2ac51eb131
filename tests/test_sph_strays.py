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


def test_a_set_aside_particle_does_not_bound_the_time_step():
    # a stray leaves its band near 1.2 rho0 and is parked with its last density: its local sound speed
    # c0 (rho/rho0)^3 = 1.6 c0 must not hold dt at CFL h / c for the rest of the run (a Verlet paper run on one
    # H200, 2026-12-25: dt fell from 6.3 to 3.8 us after its first stray and stayed there; docs: README performance)
    import numpy as np
    import sph

    def solver():
        a = 0.05
        case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
        return sph.Solver(case, sph.RunConfig.flat(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False,
                                                   sort_every=0))

    free, parked = solver(), solver()
    st = parked.state
    kind, rho, pos = st.kind.numpy(), st.rho.numpy(), st.pos.numpy()
    k = int(np.flatnonzero(kind == 0)[0])
    kind[k], rho[k], pos[k] = 2, 1.19 * 1000.0, (1.0e3, 1.0e3, 1.0e3)
    st.kind.assign(kind), st.rho.assign(rho), st.pos.assign(pos)
    parked.refresh_packed()
    parked.rebuild_lists()
    for s in (free, parked):
        s.run_steps(1)
    dt_free, dt_parked = (float(s.state.clock.dt.numpy()[0]) for s in (free, parked))
    # at rest dt = CFL h / c_max of the particles in the run; the parked one would make it 1.19^-3 = 0.59 x that
    assert dt_parked == pytest.approx(dt_free, rel=1e-3), (dt_parked, dt_free)


@pytest.mark.parametrize("phase", ["air", "water"])
def test_a_two_phase_stray_says_its_phase(phase):
    """In a two-phase run the set-aside record says which phase left (an air particle out through a wall is a
    different defect from a water particle in a run-up sheet; docs/TWO_PHASE.md Sec. 6.6)."""
    cfg = RunConfig.flat(dim=2, dp=0.006, device="cpu", progress=False, end_time=0.002, phases=2, two_phase="riemann")
    s = sph.make_solver("p25-rest", cfg)
    mat, kind = s.state.mat.numpy(), s.state.kind.numpy()
    i = int(np.flatnonzero((kind == 0) & (mat == (1 if phase == "air" else 0)))[0])
    _throw_out(s, i)
    s.run()
    first = s.set_aside_first()
    assert s.set_aside_count() == 1 and f"particle {i} at" in first and first.endswith(f" m ({phase})")

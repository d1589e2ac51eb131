"""Restart: a run stopped, saved and resumed in a new solver repeats the uninterrupted run bit for bit on the
CPU, and a restart file of another run is refused in one line naming the field that differs (issue #10)."""
import numpy as np
import pytest
import warp as wp

import sloshing.scene
import sph
from sph.geometry import InputError

wp.config.log_level = wp.LOG_WARNING


def _solver(**kw):
    a = 0.05
    case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    opts = dict(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False, sort_every=0)
    opts.update(kw)
    return sph.Solver(case, sph.RunConfig.flat(**opts))


@pytest.mark.parametrize("sort_every,integrator", [(0, "symplectic"), (25, "symplectic"), (25, "verlet")])
def test_resume_repeats_uninterrupted_run_bit_for_bit(tmp_path, sort_every, integrator):
    # verlet: the n-1 state (vel_n, rho_n) and the Euler schedule (the step count) travel in the file too
    full = _solver(sort_every=sort_every, integrator=integrator)
    full.advance_to(0.0095)
    first = _solver(sort_every=sort_every, integrator=integrator)
    first.advance_to(0.004)
    ck = str(tmp_path / "ck.npz")
    first.save_checkpoint(ck)
    second = _solver(sort_every=sort_every, integrator=integrator)
    second.load_checkpoint(ck)
    assert second.steps_done() == first.steps_done() > 0
    second.advance_to(0.0095)
    assert second.steps_done() == full.steps_done()
    assert second.time_now() == full.time_now()
    a, b = full.particles(), second.particles()
    for k in ("pos", "vel", "rho", "prs"):
        assert np.array_equal(a[k], b[k]), f"{k}: resumed run differs by {np.abs(a[k] - b[k]).max():.3g}"
    assert int(second.state.n_rebuilds.numpy()[0]) == int(full.state.n_rebuilds.numpy()[0])


@pytest.mark.parametrize("change,field", [
    (dict(boundary_layers=6), "config.boundary_layers"),   # more wall particles: another particle set
    (dict(visc_alpha=0.03), "config.visc_alpha"),
    (dict(lanes=3), "config.lanes"),                 # another summation order: not the same run bit for bit
    (dict(integrator="verlet"), "config.integrator"),
])
def test_checkpoint_of_another_config_is_refused(tmp_path, change, field):
    s = _solver()
    ck = str(tmp_path / "ck.npz")
    s.save_checkpoint(ck)
    other = _solver(**change)
    with pytest.raises(InputError, match=f"another run: {field} ="):
        other.load_checkpoint(ck)


def test_checkpoint_of_another_scene_is_refused(tmp_path):
    # same tank, same particles, another motion frequency: the case the issue found accepted ("resumed")
    def make(name):
        scene = sloshing.scene.load(name).with_overrides(settle_s=0.0, end_time_s=0.5)
        return sph.make_solver(scene, sph.RunConfig.flat(dim=2, dp=0.01, coefsound=20.0, device="cpu",
                                                         progress=False))
    a = make("p50-sway-1.34hz-6.52mm")
    ck = str(tmp_path / "ck.npz")
    a.save_checkpoint(ck)
    b = make("p50-roll-1.30hz-8.66deg")
    with pytest.raises(InputError, match="another run: case"):
        b.load_checkpoint(ck)


def test_foreign_file_is_refused(tmp_path):
    bad = tmp_path / "x.npz"
    np.savez(bad, pos=np.zeros(3))
    with pytest.raises(InputError, match="not a restart file"):
        _solver().load_checkpoint(str(bad))


def _box_two_phase(**kw):
    a = 0.05
    case = sph.box_case("box2", width=4 * a, height=2 * a, fluid_width=4 * a, fluid_height=a)
    opts = dict(dim=2, dp=a / 10, device="cpu", progress=False, sort_every=0, phases=2)
    opts.update(kw)
    return sph.Solver(case, sph.RunConfig.flat(**opts))


def _as_written_before_resolved(fp: dict, coefh=1.2, coefsound=60.0) -> dict:
    """A fingerprint as files before 2026-12-25 hold it: coefh / coefsound as given (the defaults 1.2 / 60 unless
    set), no "config.table_values"."""
    old = {k: v for k, v in fp.items() if k != "config.table_values"}
    old.update({"config.coefh": coefh, "config.coefsound": coefsound})
    return old


def test_restart_files_written_before_resolved_values_still_match():
    """Restart fingerprints hold the coefh / coefsound a run used (RunConfig.resolved); files written before hold the
    fields as given, which for phases 2 meant Table 6's twins were used (a review of 2026-12-25 found such files
    refused: "config.coefh = 1.2 there, 0.95 here"). They are read in today's terms, so the same run still matches,
    and a run that truly used other values still differs."""
    s = _box_two_phase()
    assert s.fingerprint_differs(_as_written_before_resolved(s.fingerprint())) is None
    # before, '--coefsound 20 --phases 2' ran Table 6's 65: such a file is not today's coefsound-20 run
    s20 = _box_two_phase(coefsound=20.0)
    assert "config.coefsound = 65.0 there, 20.0 here" in s20.fingerprint_differs(
        _as_written_before_resolved(s20.fingerprint(), coefsound=20.0))
    one = _solver()       # one phase, coefsound 20 given: as before
    assert one.fingerprint_differs(_as_written_before_resolved(one.fingerprint(), coefsound=20.0)) is None
    given_c = _solver(coefsound=None, sound_speed=20.0)     # c0 in m/s: the old files held coefsound 60 beside it
    assert given_c.fingerprint_differs(_as_written_before_resolved(given_c.fingerprint())) is None

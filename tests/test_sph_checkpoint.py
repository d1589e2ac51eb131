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

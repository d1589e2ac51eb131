"""Runs that outlive their job: a run stopped at its wall limit writes its restart file, and the same call again
resumes it, until the probe file is the one an uninterrupted run writes (CPU: bit for bit), snapshots included;
the same for a batch and for the workflow's stale restart files (Control.restart_file, wall_limit_s)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import warp as wp

import sloshing.probes
import sloshing.scene
import sph
from sph.batch import BatchJob, run_batch
from sph.geometry import InputError
from sph.cli import main
from tests.cli_helpers import run_main

wp.config.log_level = wp.LOG_WARNING

SWAY = "p25-sway-1.08hz-6.52mm"
END_S = 0.2


def _scene():
    return sloshing.scene.load(SWAY).with_overrides(settle_s=0.0, end_time_s=END_S, snapshots_s=(0.05, 0.12))


def _config(**kw):
    opts = dict(dim=2, dp=0.01, coefsound=20.0, device="cpu", progress=False, check_every_s=0.02)
    opts.update(kw)
    return sph.RunConfig.flat(**opts)


def _until_done(make, limit_errors=400):
    """Call make().run() again after every WallLimitReached; (solver that finished, number of stops)."""
    for stops in range(limit_errors):
        s = make()
        try:
            s.run()
            return s, stops
        except sph.WallLimitReached as e:
            assert "restart file" in str(e) and "run again to resume" in str(e)
    raise AssertionError(f"not finished after {limit_errors} resumed calls")


def _same_answer(a, b):
    da, db = sph.to_dataset(a), sph.to_dataset(b)
    assert a.steps_done() == b.steps_done()
    assert np.array_equal(da["pressure"].values, db["pressure"].values, equal_nan=True)
    pa, pb = a.particles(), b.particles()
    for k in ("pos", "vel", "rho"):
        assert np.array_equal(pa[k], pb[k]), f"{k} differs by {np.abs(pa[k] - pb[k]).max():.3g}"
    assert [s.request_s for s in a.snapshots] == [s.request_s for s in b.snapshots] == [0.05, 0.12]
    for sa, sb in zip(a.snapshots, b.snapshots):
        assert sa.time_s == sb.time_s and np.array_equal(sa.x_m, sb.x_m) and np.array_equal(sa.alpha, sb.alpha)


def test_run_stopped_at_its_wall_limit_resumes_to_the_uninterrupted_answer(tmp_path):
    full = sph.make_solver(_scene(), _config()).run()
    ck = str(tmp_path / "restart.npz")
    done, stops = _until_done(lambda: sph.make_solver(_scene(), _config(restart_file=ck, wall_limit_s=0.05)))
    assert stops >= 2, "the wall limit should have stopped the run at least twice"
    _same_answer(full, done)
    assert done.wall_time > 0


def test_batch_stopped_at_its_wall_limit_resumes_every_run(tmp_path):
    def jobs(**kw):
        return [BatchJob("a", _scene(), _config(**({k: v(0) for k, v in kw.items()}))),
                BatchJob("b", _scene().with_overrides(end_time_s=0.12), _config(dp=0.012, sort_every=20,
                                                                              **({k: v(1) for k, v in kw.items()})))]
    solo = [sph.make_solver(j.scene, j.config).run() for j in jobs()]
    paths = [str(tmp_path / f"r{i}.npz") for i in (0, 1)]
    for stops in range(400):
        try:
            results = run_batch(jobs(restart_file=lambda i: paths[i], wall_limit_s=lambda i: 0.05))
            break
        except sph.WallLimitReached as e:
            assert "restart files written for" in str(e)
    else:
        raise AssertionError("batch not finished after 400 resumed calls")
    assert stops >= 2
    assert all(r.ok for r in results)
    for r, s in zip(results, solo):
        _same_answer(s, r.solver)


def test_restart_file_of_other_options_is_refused_or_set_aside(tmp_path):
    ck = tmp_path / "restart.npz"
    with pytest.raises(sph.WallLimitReached):
        sph.make_solver(_scene(), _config(restart_file=str(ck), wall_limit_s=1e-3)).run()
    other = sph.make_solver(_scene(), _config(restart_file=str(ck), visc_alpha=0.03))
    with pytest.raises(InputError, match="another run: config.visc_alpha"):
        other.resume()
    other = sph.make_solver(_scene(), _config(restart_file=str(ck), visc_alpha=0.03))
    assert other.resume(stale="set_aside") is False
    assert (tmp_path / "restart.npz.stale").exists() and not ck.exists()


def test_wall_limit_needs_a_restart_file():
    with pytest.raises(ValueError, match="wall_limit_s needs restart_file"):
        _config(wall_limit_s=10.0).validate()


def test_cli_exits_75_at_the_wall_limit_and_resumes(tmp_path, capsys):
    out, ck = tmp_path / "p.nc", tmp_path / "r.npz"
    args = ["run", SWAY, "--dim", "2", "--dp", "0.012", "--end-time", "0.05", "--coefsound", "20", "--device", "cpu",
            "--quiet", "--restart-file", str(ck), "--out", str(out)]
    code, _, err = run_main(main, args + ["--wall-limit-s", "0.001"], capsys)
    assert code == 75 and "wall limit" in err and not out.exists() and ck.exists()
    code, _, err = run_main(main, args, capsys)
    assert code == 0 and out.exists()


@pytest.mark.parametrize("minutes,limit", [(None, None), (0, None), (7, 360.0), (600, 34200.0), (1, 30.0)])
def test_job_wall_limit_from_the_runtime_resource(minutes, limit):
    """The job's runtime resource less 5 % (at least 60 s, at most half of it): a 7-minute job stops at 6 min."""
    from types import SimpleNamespace

    from sloshing.cli import job_wall_limit_s

    smk = SimpleNamespace(resources=SimpleNamespace(**({} if minutes is None else {"runtime": minutes})))
    assert job_wall_limit_s(smk) == limit


def test_batch_run_that_blew_up_is_reported_from_its_record_not_run_again(tmp_path):
    """A batch member that blows up while another goes on to its wall limit leaves restart.diverged.nc (its probes
    so far, the error, its fingerprint); the call that resumes the other reports it at once from that record (no
    step taken, the same partial probes) instead of running it again from t = 0, which cost a quarter of a GPU in
    three resumed calls of the paper campaign's gpu-2d-cs batch (2026-12-24). A record of other options is set
    aside as .stale and the run goes again."""
    from sph.batch import diverged_record_path

    def jobs(**bad_kw):
        return [BatchJob("bad", _scene(), _config(dp=0.006, rho_band=1e-5, restart_file=str(tmp_path / "bad.npz"),
                                                  wall_limit_s=0.05, **bad_kw)),
                BatchJob("good", _scene(), _config(restart_file=str(tmp_path / "good.npz"), wall_limit_s=0.05))]
    record = diverged_record_path(str(tmp_path / "bad.npz"))
    assert record.name == "bad.diverged.nc"
    with pytest.raises(sph.WallLimitReached) as stop:
        run_batch(jobs())
    assert "good at t =" in str(stop.value) and "bad at" not in str(stop.value)
    assert record.exists() and not (tmp_path / "bad.npz").exists()
    first = sloshing.probes.open(record, allow_partial=True)
    assert first.attrs["complete"] == 0 and "blow-up at t =" in first.attrs["batch_diverged_error"]
    for stops in range(400):
        try:
            results = run_batch(jobs())
            break
        except sph.WallLimitReached as e:
            assert "bad at" not in str(e)
    else:
        raise AssertionError("batch not finished after 400 resumed calls")
    bad, good = results
    assert good.ok and not bad.ok
    assert "recorded by an earlier call" in bad.error and bad.error.startswith(first.attrs["batch_diverged_error"])
    assert bad.solver.host_steps == 0
    np.testing.assert_array_equal(bad.partial["pressure"].values, first["pressure"].values)
    other = run_batch(jobs(visc_alpha=0.03))[0]        # other options: the record is not this run's
    assert Path(f"{record}.stale").exists()
    assert "recorded by an earlier call" not in other.error and other.solver.host_steps > 0

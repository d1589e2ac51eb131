"""sph batch (issue #15 item 3): several runs side by side on one device, each writing the probe file it writes
alone. CPU here; the CUDA streams path in the gpu-marked test (and its speed in benchmarks/batch_speed.py)."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import warp as wp

import sph
from sph.batch import BatchJob, run_batch
from sph.cli import main
from sph.config import RunConfig
from tests.cli_helpers import run_main

SWAY, SWAY50 = "p25-sway-1.08hz-6.52mm", "p50-sway-1.34hz-6.52mm"


def _jobs(device="cpu", **kw):
    return [BatchJob("a", SWAY, RunConfig.flat(dim=2, dp=0.01, end_time=0.25, coefsound=20, device=device, **kw)),
            BatchJob("b", SWAY50, RunConfig.flat(dim=2, dp=0.012, end_time=0.15, coefsound=20, sort_every=50,
                                                 device=device, **kw))]


def test_batch_answers_are_the_solo_answers():
    """Each run of a batch repeats its run alone bit for bit on the CPU (same steps, rebuilds and sorts at the same
    absolute steps; the solvers share nothing), so batching cannot change a result."""
    results = run_batch(_jobs())
    assert [r.ok for r in results] == [True, True]
    for r in results:
        solo = sph.run(r.job.scene, r.job.config)
        assert int(r.dataset.attrs["n_steps"]) == int(solo.attrs["n_steps"])
        np.testing.assert_array_equal(r.dataset["pressure"].values, solo["pressure"].values)
        assert r.dataset.attrs["batch_runs"] == 2 and "batch_runs" not in solo.attrs


@pytest.mark.gpu
@pytest.mark.skipif(wp.get_cuda_device_count() == 0, reason="no CUDA device")
def test_batch_answers_are_the_solo_answers_on_cuda():
    """The same on CUDA, where each run has its own stream and replays its own CUDA graphs concurrently with the
    others: two runs of different particle counts (and a third, two-phase), each bit for bit its solo answer.
    With wp.HashGrid the graphs of one process shared one grid descriptor and one sort scratch (sph/cells.py):
    batched runs blew up or hit an illegal memory access on an H100 while each alone was fine."""
    jobs = _jobs("cuda:0", steps_per_graph=50) + [
        BatchJob("c", SWAY, RunConfig.flat(dim=2, dp=0.01, end_time=0.05, phases=2, two_phase="riemann",
                                           device="cuda:0", steps_per_graph=50))]
    results = run_batch(jobs)
    assert [r.error for r in results] == [None, None, None]
    for r in results:
        solo = sph.run(r.job.scene, r.job.config)
        assert int(r.dataset.attrs["n_steps"]) == int(solo.attrs["n_steps"])
        np.testing.assert_array_equal(r.dataset["pressure"].values, solo["pressure"].values)


def _batch_file(d: Path, runs: str, defaults="{device: cpu, dim: 2, coefsound: 20}") -> Path:
    f = d / "batch.yaml"
    f.write_text(f"defaults: {defaults}\nruns:\n{runs}")
    return f


def test_a_blow_up_is_reported_and_the_others_are_written(tmp_path, capsys):
    """A run that blows up is one line (its name, time, step, where), writes nothing and keeps the older file as
    <out>.previous; the other run's file is written; exit 1."""
    old = tmp_path / "bad.nc"
    old.write_text("an older result")
    f = _batch_file(tmp_path, f"  good: {{scene: {SWAY}, out: {tmp_path}/good.nc, dp: 0.01, end_time: 0.1}}\n"
                              f"  bad: {{scene: {SWAY}, out: {old}, dp: 0.006, end_time: 0.2, rho_band: 1.0e-5}}\n")
    code, _, err = run_main(main, ["batch", str(f), "--quiet"], capsys)
    assert code == 1, err
    line = next(x for x in err.splitlines() if x.startswith("sph: run bad:"))
    assert re.search(r"blow-up at t = \d+\.\d+ s, step \d+: .*particle", line), line
    assert f"nothing written to {old}" in line and f"kept as {old}.previous" in line
    assert not old.exists() and Path(f"{old}.previous").read_text() == "an older result"
    ds = xr.open_dataset(tmp_path / "good.nc")
    assert ds.attrs["complete"] == 1 and ds.sizes["time"] > 1
    assert "1 written, 1 failed" in err
    assert not list(tmp_path.glob(".*.part"))


@pytest.mark.parametrize("runs, message", [
    ("  a: {{scene: {s}, out: {d}/a.nc, dp: 0.01}}\n  b: {{scene: {s}, out: {d}/a.nc, dp: 0.02}}\n",
     "runs 'a' and 'b' write the same file"),
    ("  a: {{scene: {s}, out: {d}/a.nc, dp: 0.01, coefsond: 20}}\n", "run 'a': unknown SPH option(s): coefsond"),
    ("  a: {{out: {d}/a.nc, dp: 0.01}}\n", "run 'a' has no 'scene'"),
    ("  a: {{scene: no-such-scene, out: {d}/a.nc, dp: 0.01}}\n", "run 'a': cannot load scene 'no-such-scene'"),
    ("  a: {{scene: {s}, out: {d}/a.nc, dp: .nan}}\n", "run 'a': dp must be a finite number"),
    ("  a: {{scene: {s}, out: {d}, dp: 0.01}}\n", "is a directory"),
])
def test_bad_batch_input_is_one_line_and_writes_nothing(tmp_path, capsys, runs, message):
    f = _batch_file(tmp_path, runs.format(s=SWAY, d=tmp_path))
    code, _, err = run_main(main, ["batch", str(f), "--quiet"], capsys)
    lines = [x for x in err.splitlines() if x.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("sph: error:"), err
    assert message in lines[0], lines[0]
    assert not list(tmp_path.glob("*.nc"))


def test_batch_file_must_have_runs(tmp_path, capsys):
    f = tmp_path / "b.yaml"
    f.write_text("defaults: {dim: 2}\n")
    code, _, err = run_main(main, ["batch", str(f)], capsys)
    assert code == 2 and "needs a mapping 'runs:'" in err

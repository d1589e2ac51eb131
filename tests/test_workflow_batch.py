"""The workflow's sph_batches (workflow/rules/solvers.smk): the runs of a batch are made by one `sph batch` job
and give the files `sph_run` gives (sph/batch.py runs each solver as it runs alone)."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parent.parent

_CAMPAIGN = """campaign: bt
campaigns:
  bt:
    description: batch test
    runs:
      a: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.01, end_time_s: 0.2, settle_s: 0.05, options: {coefsound: 20, device: cpu}}
      b: {solver: sph, scene: p50-sway-1.34hz-6.52mm, dim: 2, resolution_m: 0.012, end_time_s: 0.15, settle_s: 0.05, options: {coefsound: 20, device: cpu}}
      c: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.01, end_time_s: 0.2, settle_s: 0.05, options: {coefsound: 20, device: cpu}}
    comparisons: []
"""


def _smk(d: Path, cfg: str, *targets):
    d.mkdir(parents=True, exist_ok=True)
    f = d / "config.yaml"
    f.write_text(cfg)
    return subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-c1", "--configfile",
                           str(f), "-d", str(d), *targets], capture_output=True, text=True, timeout=900)


def test_a_batch_job_makes_the_files_single_runs_make(tmp_path):
    batched, single = tmp_path / "batched", tmp_path / "single"
    r = _smk(batched, _CAMPAIGN + "    sph_batches: {pair: [a, b]}\n", "sph_all")
    assert r.returncode == 0, r.stderr[-3000:]
    assert "sph_batch_pair" in r.stderr and r.stderr.count("rule sph_run:") == 1   # a, b batched; c alone
    r = _smk(single, _CAMPAIGN, "sph_all")
    assert r.returncode == 0, r.stderr[-3000:]
    for run in ("a", "b"):
        got = xr.open_dataset(batched / f"results/bt/sph/{run}/probes.nc")
        want = xr.open_dataset(single / f"results/bt/sph/{run}/probes.nc")
        assert got.attrs["batch_runs"] == 2 and "batch_runs" not in want.attrs
        assert got.attrs["n_steps"] == want.attrs["n_steps"]
        np.testing.assert_array_equal(got["pressure"].values, want["pressure"].values)


def test_a_blow_up_in_a_batch_is_recorded_and_the_others_are_written(tmp_path):
    """With on_divergence: record, a run of a batch that blows up gets a 'diverged' status record (where and when)
    and its probes so far marked complete = 0; the other run is complete; a single sph_run job records the same."""
    from sloshing import probes, status

    cfg = _CAMPAIGN.replace("    comparisons: []\n", "    comparisons: []\n    on_divergence: record\n")
    cfg = cfg.replace("options: {coefsound: 20, device: cpu}}\n      c:", "options: {coefsound: 20, device: cpu, "
                      "rho_band: 1.0e-5}}\n      c:")
    cfg = cfg.replace("resolution_m: 0.01, end_time_s: 0.2, settle_s: 0.05, options: {coefsound: 20, device: cpu}}\n"
                      "    comparisons", "resolution_m: 0.01, end_time_s: 0.2, settle_s: 0.05, options: {coefsound: 20, "
                      "device: cpu, rho_band: 1.0e-5}}\n    comparisons")
    r = _smk(tmp_path, cfg + "    sph_batches: {pair: [a, b]}\n", "sph_all")
    assert r.returncode == 0, r.stderr[-3000:]
    run_dir = tmp_path / "results/bt/sph"
    good = status.read_status(run_dir / "a/status.json")
    assert good.state == "complete" and good.reached_end and good.n_steps > 0
    for bad_run in ("b", "c"):        # b: in the batch; c: a single sph_run job
        st = status.read_status(run_dir / f"{bad_run}/status.json")
        assert st.state == "diverged" and not st.reached_end and "blow-up at t = " in st.error, st
        assert st.t_stop_s is not None and st.step_stop is not None
        ds = probes.open(run_dir / f"{bad_run}/probes.nc", allow_partial=True)
        assert not probes.is_complete(ds)


def test_jobs_stopped_at_their_wall_limit_resume_on_the_next_call(tmp_path):
    """A job that reaches its wall limit (here the option wall_limit_s; in a campaign the job's runtime resource,
    sloshing.cli.job_wall_limit_s) fails with its runs recorded as interrupted and restart.npz beside them; the
    next call resumes, and the files are the ones an uninterrupted call writes (CPU: bit for bit)."""
    from sloshing import status

    limited = _CAMPAIGN.replace("device: cpu}", "device: cpu, wall_limit_s: 0.4}") + "    sph_batches: {pair: [a, b]}\n"
    calls, seen = 0, set()
    while True:
        r = _smk(tmp_path / "limited", limited, "sph_all")
        calls += 1
        if r.returncode == 0:
            break
        assert "wall limit" in r.stderr, r.stderr[-3000:]
        for run in ("a", "b", "c"):
            st_file = tmp_path / f"limited/results/bt/sph/{run}/status.json"
            if st_file.exists() and status.read_status(st_file).state == "interrupted":
                seen.add(run)
                assert (st_file.parent / "restart.npz").exists()
                # its own time, the one its restart file holds (before: the first run's, for every run)
                t_restart = float(np.load(st_file.parent / "restart.npz")["time"][0])
                assert status.read_status(st_file).t_reached_s == pytest.approx(t_restart, abs=1e-4)
        assert calls < 30, "not finished after 30 calls"
    assert calls >= 2 and seen, "the wall limit never stopped a job"
    r = _smk(tmp_path / "plain", _CAMPAIGN + "    sph_batches: {pair: [a, b]}\n", "sph_all")
    assert r.returncode == 0, r.stderr[-3000:]
    for run in ("a", "b", "c"):
        d = tmp_path / "limited/results/bt/sph" / run
        got, want = xr.open_dataset(d / "probes.nc"), xr.open_dataset(tmp_path / f"plain/results/bt/sph/{run}/probes.nc")
        assert got.attrs["n_steps"] == want.attrs["n_steps"]
        np.testing.assert_array_equal(got["pressure"].values, want["pressure"].values)
        assert status.read_status(d / "status.json").state == "complete"
        assert not (d / "restart.npz").exists()


def test_a_blow_up_in_a_batch_stays_recorded_across_wall_limit_calls(tmp_path):
    """A run of a batch that blows up while the other goes on to the job's wall limit keeps its 'diverged' record
    through that call and the next ones (before, the wall-limit exit recorded it 'interrupted' and the next call ran
    it again from t = 0: the paper campaign's gpu-2d-cs batch, 2026-12-24); the last call writes its probes so far
    (complete = 0) and removes every restart file and blow-up record."""
    from sloshing import probes, status

    cfg = _CAMPAIGN.replace("    comparisons: []\n", "    comparisons: []\n    on_divergence: record\n")
    cfg = cfg.replace("device: cpu}", "device: cpu, wall_limit_s: 0.4}")
    cfg = cfg.replace("resolution_m: 0.012, end_time_s: 0.15, settle_s: 0.05, options: {coefsound: 20, device: cpu, ",
                      "resolution_m: 0.012, end_time_s: 0.15, settle_s: 0.05, options: {coefsound: 20, device: cpu, "
                      "rho_band: 1.0e-5, ")
    assert "rho_band" in cfg
    # a long enough to outlast its 0.4 s wall limit on a quiet machine too (0.2 s of simulated time did not)
    a_line = "      a: {solver: sph, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.01, end_time_s: 0.2,"
    assert a_line in cfg
    cfg = cfg.replace(a_line, a_line.replace("end_time_s: 0.2,", "end_time_s: 1.5,"))
    bad = tmp_path / "results/bt/sph/b"
    calls = 0
    while True:
        r = _smk(tmp_path, cfg + "    sph_batches: {pair: [a, b]}\n", "results/bt/sph/a/probes.nc")
        calls += 1
        st = status.read_status(bad / "status.json")
        assert st.state == "diverged" and "blow-up at t = " in st.error, (calls, st)
        if r.returncode == 0:
            break
        assert "wall limit" in r.stderr, r.stderr[-3000:]
        assert (bad / "restart.diverged.nc").exists()
        assert calls < 60, "not finished after 60 calls"    # 6 calls here (2-core box, one other job)
    assert calls >= 2, "the wall limit never stopped the batch"
    assert status.read_status(tmp_path / "results/bt/sph/a/status.json").state == "complete"
    assert not probes.is_complete(probes.open(bad / "probes.nc", allow_partial=True))
    assert not list((tmp_path / "results/bt/sph").glob("*/restart*"))

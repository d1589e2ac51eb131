"""The benchmark scripts' argument handling (CPU, tiny cases): they run through the solver's public API
(Solver.profile, RunConfig.flat), refuse bad options in one line, and write results files."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable


def _run(args, cwd, timeout=300):
    return subprocess.run([PY, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_sph_profile_writes_rows_from_the_public_profile_hook(tmp_path):
    out = tmp_path / "prof.json"
    r = _run([str(ROOT / "benchmarks/sph_profile.py"), "--device", "cpu", "--dim", "2", "--dp", "0.008",
              "--lanes", "1,2", "--steps", "10", "--reps", "2", "--set", "sort_every=0", "--out", str(out)], tmp_path)
    assert r.returncode == 0, r.stderr
    rows = json.loads(out.read_text())
    assert [row["lanes"] for row in rows] == [1, 2]
    for row in rows:
        assert "error" not in row, row
        assert row["steps"] >= 10 and row["fluid_particle_steps_per_s"] < row["particle_steps_per_s"]
        assert set(row["stage_us"]) >= {"interact (with dt bound)", "predictor (+ dt)", "gauges"}


@pytest.mark.parametrize("item", ["nosuchfield=1", "coefsound"])
def test_profile_refuses_a_bad_set_option(tmp_path, item):
    r = _run([str(ROOT / "benchmarks/sph_profile.py"), "--set", item, "--out", str(tmp_path / "p.json")], tmp_path)
    assert r.returncode == 2 and "expected FIELD=VALUE" in r.stderr
    assert not (tmp_path / "p.json").exists()


def test_pick_lanes_picks_the_fastest_row(tmp_path):
    f = tmp_path / "p.json"
    f.write_text(json.dumps([{"lanes": 1, "steps_per_s": 10.0, "lane_sums": "scratch"},
                             {"lanes": 4, "steps_per_s": 12.0, "lane_sums": "scratch"}]))
    r = _run([str(ROOT / "benchmarks/pick_lanes.py"), str(f), "--sums"], tmp_path)
    assert r.returncode == 0 and r.stdout.split() == ["4", "scratch"]


def test_pick_lanes_sets_gives_the_fastest_rows_options(tmp_path):
    f = tmp_path / "p.json"
    f.write_text(json.dumps([{"lanes": 4, "steps_per_s": 10.0, "config_overrides": {"skin_h": 0.15}},
                             {"lanes": 4, "steps_per_s": 12.0, "config_overrides": {"grid_cell_factor": 0.5}}]))
    r = _run([str(ROOT / "benchmarks/pick_lanes.py"), str(f), "--sets"], tmp_path)
    assert r.returncode == 0 and r.stdout.split() == ["--lanes", "4", "--set", "grid_cell_factor=0.5"]


def test_paper_run_refuses_a_bad_set_option_before_the_run(tmp_path):
    r = _run([str(ROOT / "benchmarks/paper_run.py"), "--device", "cpu", "--dp", "0.01", "--set", "nosuchfield=1",
              "--out", str(tmp_path / "p.nc")], tmp_path, timeout=60)
    assert r.returncode == 2 and "expected FIELD=VALUE" in r.stderr
    assert not list(tmp_path.glob("p*.nc"))


def test_paper_run_refuses_a_foreign_checkpoint_before_writing(tmp_path):
    ck = tmp_path / "ck.npz"
    ck.write_bytes(b"not a restart file")
    r = _run([str(ROOT / "benchmarks/paper_run.py"), "--device", "cpu", "--dp", "0.01", "--checkpoint", str(ck),
              "--out", str(tmp_path / "p.nc")], tmp_path)
    assert r.returncode == 2 and "paper_run: error:" in r.stderr and "Traceback" not in r.stderr
    assert not list(tmp_path.glob("p*.nc"))


def test_paper_run_refuses_an_unwritable_target_before_the_run(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = _run([str(ROOT / "benchmarks/paper_run.py"), "--device", "cpu", "--dp", "0.01",
              "--out", str(blocker / "p.nc")], tmp_path, timeout=60)
    assert r.returncode == 2 and "paper_run: error:" in r.stderr


def test_gpu_session_driver_parses_and_refuses_an_unknown_phase(tmp_path):
    script = ROOT / "benchmarks/gpu_session.sh"
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0
    r = subprocess.run(["bash", str(script), "nosuchphase"], cwd=ROOT, capture_output=True, text=True, timeout=30)
    assert r.returncode == 2 and "unknown phase" in r.stderr



def test_gpu_session_carry_phase_unpacks_the_carried_results(tmp_path):
    """Phase carry (the call between the two halves of Warp): .gpu/results.tar.xz, an unfinished batch's restart
    files, unpacked into results/ where the workflow phase resumes them; no wheels carried is not an error."""
    import tarfile

    src = tmp_path / "src" / "results/paper/sph/r1"
    src.mkdir(parents=True)
    (src / "restart.npz").write_bytes(b"state")
    (tmp_path / ".gpu").mkdir()
    with tarfile.open(tmp_path / ".gpu/results.tar.xz", "w:xz") as t:
        t.add(tmp_path / "src/results", arcname="results")
    r = subprocess.run(["bash", str(ROOT / "benchmarks/gpu_session.sh"), "carry"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "results/paper/sph/r1/restart.npz").read_bytes() == b"state"


def test_split_pack_parts_fit_a_call_beside_the_tree_and_rejoin(tmp_path):
    """benchmarks/split_pack.sh in a scratch checkout: the re-split parts join to the same bytes, and every part plus
    the tree (plus kcache.tar.xz with part 00) stays under the device tool's 64 MiB per call (the 18.5 MB parts used
    by hand until 2026-12-25 would not, beside this tree); no pack is an error."""
    import hashlib
    import lzma

    repo = tmp_path / "repo"
    (repo / "benchmarks").mkdir(parents=True)
    (repo / "benchmarks/split_pack.sh").write_bytes((ROOT / "benchmarks/split_pack.sh").read_bytes())
    (repo / "big.bin").write_bytes(os.urandom(50 * 2**20))    # a 50 MiB tree (untracked, not ignored: carried too)
    (repo / ".gitignore").write_text(".gpu/\n")
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    r = subprocess.run(["bash", "benchmarks/split_pack.sh"], cwd=repo, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "pack-warp.sh first" in r.stderr
    (repo / ".gpu").mkdir()
    pack = lzma.compress(os.urandom(50 * 2**20), preset=0)           # incompressible: ~50 MiB
    half = len(pack) // 2
    (repo / ".gpu/site.part-00").write_bytes(pack[:half])
    (repo / ".gpu/site.part-01").write_bytes(pack[half:])
    (repo / ".gpu/kcache.tar.xz").write_bytes(b"k" * 2**20)
    r = subprocess.run(["bash", "benchmarks/split_pack.sh"], cwd=repo, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    parts = sorted((repo / ".gpu").glob("site.part-??"))
    assert len(parts) >= 3
    assert hashlib.sha256(b"".join(p.read_bytes() for p in parts)).digest() == hashlib.sha256(pack).digest()
    tree = sum(f.stat().st_size for f in (repo / "benchmarks").iterdir()) + (repo / "big.bin").stat().st_size \
        + (repo / ".gitignore").stat().st_size
    for p in parts:
        extra = 2**20 if p.name == "site.part-00" else 0
        assert tree + p.stat().st_size + extra < 64 * 2**20
    assert "stage: carry [\".gpu/site.part-00\", \".gpu/kcache.tar.xz\"]" in r.stdout


@pytest.mark.parametrize("args, says", [(["--grid", "4:0.004"], "dim must be 2 or 3"),
                                        (["--grid", "2-0.004"], "DIM:CELL_M"),
                                        (["--grid", "2:0.004", "--end-time", "0"], "--end-time must be > 0")])
def test_openfoam_ranks_refuses_bad_input_before_any_run(tmp_path, args, says):
    out = tmp_path / "r.json"
    r = _run([str(ROOT / "benchmarks/openfoam_ranks.py"), *args, "--out", str(out)], tmp_path, timeout=60)
    assert r.returncode == 2 and says in r.stderr and not out.exists()


def test_openfoam_ranks_writes_a_row_per_rank_count(tmp_path):
    """A tiny real run (2D 10 mm, 0.02 s): one row per rank count with the speed-up against 1 rank."""
    import shutil

    if shutil.which("interFoam") is None:
        pytest.skip("interFoam not installed")
    out = tmp_path / "r.json"
    r = _run([str(ROOT / "benchmarks/openfoam_ranks.py"), "--grid", "2:0.01", "--end-time", "0.02", "--ranks", "1",
              "--out", str(out)], tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = json.loads(out.read_text())["runs"]
    assert [(x["dim"], x["ranks"]) for x in rows] == [(2, 1)]
    assert rows[0]["steps"] > 0 and rows[0]["sim_s"] > 0 and rows[0]["speedup_vs_1_rank"] == 1.0


def test_targets_projects_the_paper_3d_case_from_a_profile_row(tmp_path):
    """targets.py --paper-3d: the 35 s projection is the 2D paper run's steps x sqrt(2/3) (h = coefh dp sqrt(dim),
    T19 Sec. 4) over the 3D row's steps per second; a CPU row carries no device memory and the file is refused
    when it has no 3D row."""
    import math

    import xarray as xr

    paper = ROOT / "benchmarks/results/paper_run_h100_dp0.8mm_onego_probes.nc"
    with xr.open_dataset(paper) as ds:
        steps_2d = int(ds.attrs["n_steps"])
    prof = tmp_path / "p3d.json"
    prof.write_text(json.dumps([{"dim": 3, "dp_m": 8e-4, "device": "card X", "particles": 10, "fluid": 7,
                                 "steps_per_s": 2.0, "particle_steps_per_s": 20.0}]))
    out = tmp_path / "t.json"
    r = _run([str(ROOT / "benchmarks/targets.py"), "--paper-run", str(paper), "--paper-3d", str(prof),
              "--out", str(out)], tmp_path)
    assert r.returncode == 0, r.stderr
    case = json.loads(out.read_text())["3d_paper_case"]
    assert case["projected_steps_35s"] == round(steps_2d * math.sqrt(2 / 3))
    assert case["projected_wall_h_35s"] == round(steps_2d * math.sqrt(2 / 3) / 2.0 / 3600, 1)
    assert case["device_memory_high_bytes"] is None
    prof.write_text(json.dumps([{"dim": 2, "particles": 10, "steps_per_s": 2.0, "particle_steps_per_s": 20.0}]))
    r = _run([str(ROOT / "benchmarks/targets.py"), "--paper-3d", str(prof), "--out", str(tmp_path / "u.json")],
             tmp_path)
    assert r.returncode != 0 and "no 3D row" in r.stderr and not (tmp_path / "u.json").exists()


def test_targets_refuses_missing_or_foreign_files_in_one_line(tmp_path):
    """A results file that is not there, or is not the file it should be, stops targets.py with one line on stderr
    (no traceback) and a non-zero exit, and writes no targets file."""
    out = tmp_path / "t.json"
    r = _run([str(ROOT / "benchmarks/targets.py"), "--batch", str(tmp_path / "none.json"), "--out", str(out)], tmp_path)
    assert r.returncode == 2 and "no results file" in r.stderr and "Traceback" not in r.stderr and not out.exists()
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = _run([str(ROOT / "benchmarks/targets.py"), "--batch", str(bad), "--out", str(out)], tmp_path)
    assert r.returncode != 0 and "Traceback" not in r.stderr and not out.exists()
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_air_state_bins_the_air_by_its_distance_from_walls_and_water(tmp_path):
    """benchmarks/air_state.py on a restart-like file: a wall row at z = 0, a water row at z = 10 dp, air rows between
    them at 0.3, 1, 3 dp from the wall (one in the wall's layer) with pressures 1, 2, 3 Pa; 5.5 dp from both in the
    middle reads as bulk."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import air_state

    dp = 0.01
    x = np.arange(20) * dp
    rows = [(0.0, 1, 0, 0.0), (10 * dp, 0, 0, 0.0), (0.3 * dp, 0, 1, 1.0), (1.0 * dp, 0, 1, 2.0), (3.0 * dp, 0, 1, 3.0),
            (5.5 * dp, 0, 1, 4.0)]
    pos = np.concatenate([np.stack([x, 0 * x, 0 * x + z], 1) for z, *_ in rows])
    kind = np.concatenate([np.full(x.size, k) for _, k, _, _ in rows])
    mat = np.concatenate([np.full(x.size, m) for _, _, m, _ in rows])
    prs = np.concatenate([np.full(x.size, p) for *_, p in rows])
    f = tmp_path / "r.npz"
    np.savez(f, pos=pos.astype(np.float32), kind=kind, mat=mat, prs=prs.astype(np.float32), time=np.array([1.5]),
             fingerprint=np.array(json.dumps({"config.dp": dp})))
    out = air_state.air_state(air_state.load(str(f)))
    assert out["air_particles"] == 80 and out["inside_wall_layer"] == 20
    assert out["p_by_wall_distance_dp"]["0.0-0.5"] == (20, 1.0) and out["p_by_wall_distance_dp"]["0.8-1.2"] == (20, 2.0)
    assert out["p_bulk_pa"] == 3.5            # 3 dp from the wall (7 from water) and 5.5 dp (4.5 from water)
    assert out["nearest_water_dp_min_1pct"][0] == pytest.approx(4.5)
    assert out["p_next_to_water_pa"] is None

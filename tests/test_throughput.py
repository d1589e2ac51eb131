"""Benchmark results files -> the report's throughput table (sloshing.throughput)."""
import json
from pathlib import Path

import pytest

from sloshing import plots, throughput

ROOT = Path(__file__).resolve().parents[1]
ROW = dict(device="NVIDIA H100", dim=3, particles=2_000_000, particle_steps_per_s=1.2e8, steps_per_s=60.0)


def _write(tmp_path, name, data):
    p = tmp_path / name
    p.write_text(json.dumps(data))
    return p


def test_list_and_runs_layouts_and_failed_variants(tmp_path):
    a = _write(tmp_path, "sph_a.json", [ROW, dict(ROW, dim=2, particles=10_000), dict(dim=2, lanes=32, error="boom")])
    b = _write(tmp_path, "sph_b.json", {"note": "n", "runs": [dict(ROW, device="cpu", particle_steps_per_s=5e5)]})
    t = throughput.load([a, b])
    assert len(t) == 3                               # the failed variant is not a throughput
    assert list(t.columns[:5]) == ["source", "device", "dim", "particles", "particle_steps_per_s"]
    assert set(t["source"]) == {"sph_a.json", "sph_b.json"}
    assert t.loc[t["device"] == "cpu", "particle_steps_per_s"].item() == 5e5
    png = plots.throughput(t, tmp_path / "tp.png")
    assert png.stat().st_size > 1000


@pytest.mark.parametrize("data,msg", [
    ({"runs": 3}, "expected a list"),
    ([{"device": "cpu", "dim": 2}], "lacks particles, particle_steps_per_s"),
    ([dict(ROW, particle_steps_per_s=0.0)], "non-positive"),
])
def test_malformed_files_are_refused(tmp_path, data, msg):
    with pytest.raises(throughput.ThroughputFileError, match=msg):
        throughput.load([_write(tmp_path, "sph_bad.json", data)])


def test_not_json(tmp_path):
    p = tmp_path / "sph_x.json"
    p.write_text("{")
    with pytest.raises(throughput.ThroughputFileError, match="not readable JSON"):
        throughput.load([p])


def test_committed_results_files_load():
    files = sorted((ROOT / "benchmarks" / "results").glob("sph_*.json"))
    assert files, "benchmarks/results/ holds no sph_*.json"
    t = throughput.load(files)
    assert len(t) >= len(files) and (t["particle_steps_per_s"] > 0).all()


def test_published_figures_are_marked_and_kept_apart():
    """benchmarks/published/*.json (other codes' own figures) load as rows marked published with their code; our
    rows are labelled as this solver's."""
    from pathlib import Path

    from sloshing import throughput

    root = Path(__file__).resolve().parent.parent
    pub = sorted(str(p) for p in (root / "benchmarks" / "published").glob("*.json"))
    ours = sorted(str(p) for p in (root / "benchmarks" / "results").glob("sph_*.json"))
    t = throughput.load(ours + pub)
    p = t[t["published"]]
    assert set(p["code"]) == {"DualSPHysics 5.2", "TNL::SPH"} and (p["particles"] == 4989696).all()
    # 4,989,696 particles / 16.596 ms per step (the source's total-average), and / 14.295 ms
    assert abs(p[p["code"] == "DualSPHysics 5.2"]["particle_steps_per_s"].iloc[0] - 4989696 / 0.016596) < 1.0
    assert (t[~t["published"]]["code"] == "this solver (sph-warp)").all()


def test_openfoam_cost_files_load_and_reach_the_report():
    """benchmarks/results/openfoam_ranks_*.json (benchmarks/openfoam_ranks.py) -> one row per run, with its file and
    machine; the report's section shows the 2-rank speed-up beside the 1-rank row of the same mesh."""
    from sloshing import report

    files = sorted((ROOT / "benchmarks" / "results").glob("openfoam_ranks_*.json"))
    assert files, "benchmarks/results/ holds no openfoam_ranks_*.json"
    t = throughput.load_openfoam_cost(files)
    assert len(t) >= 2 and set(t["ranks"]) >= {1, 2} and (t["wall_s_per_sim_s"] > 0).all()
    one = t[t["ranks"] == 1]
    assert (one["speedup_vs_1_rank"] == 1.0).all()
    html = report.openfoam_cost_section(t)
    assert "interFoam cost against MPI ranks" in html and files[0].name in html
    assert report.openfoam_cost_section(throughput.load_openfoam_cost([])) == ""


@pytest.mark.parametrize("data,msg", [
    ([{"dim": 2}], "an object with a 'runs' list"),
    ({"runs": [{"dim": 2, "ranks": 1}]}, "lacks cell_m, cells, steps, sim_s, wall_s_per_sim_s"),
    ({"runs": [dict(dim=2, cell_m=0.004, cells=10, ranks=0, steps=1, sim_s=1.0, wall_s_per_sim_s=1.0)]}, "non-positive"),
])
def test_malformed_openfoam_cost_files_are_refused(tmp_path, data, msg):
    with pytest.raises(throughput.ThroughputFileError, match=msg):
        throughput.load_openfoam_cost([_write(tmp_path, "openfoam_ranks_bad.json", data)])

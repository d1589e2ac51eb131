"""The Snakemake workflow: lint, config validation, and the real `ci` campaign end to end.

The ci campaign runs tiny real interFoam cases (and a tiny SPH case on the CPU) and the
checks below read their results files. Tolerances: the issues' acceptance criteria —
hydrostatics at rest within 2 % of rho g depth; free-decay frequency within 5 % of the
linear eigen-solver (a 6 mm mesh resolves the 0.0525 m deep layer with ~9 cells, whose
numerical dispersion is well below that).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _smk(*args, cwd=ROOT, timeout=1500):
    return subprocess.run([*SNAKEMAKE, "-s", str(ROOT / "Snakefile"), *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_lint_is_clean():
    r = _smk("--lint")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Congratulations" in r.stdout + r.stderr


def test_unknown_campaign_is_a_clear_error(tmp_path):
    r = _smk("-n", "--config", "campaign=nope", "-d", str(tmp_path))
    assert r.returncode != 0
    assert "campaign 'nope' is not defined" in r.stdout + r.stderr


def test_config_schema_rejects_bad_run(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n      r: {solver: fluent, scene: p25-rest, dim: 2, resolution_m: 0.004}\n    comparisons: []\n")
    r = _smk("-n", "--configfile", str(bad), "-d", str(tmp_path))
    assert r.returncode != 0
    assert "fluent" in r.stdout + r.stderr


def test_window_past_a_run_is_refused_before_any_run(tmp_path):
    """Issue #10: a comparison window longer than its runs fails at DAG time, not after the solvers."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n"
                   "      r: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.006, end_time_s: 1.0}\n"
                   "    comparisons:\n      - {name: c, reference: r, candidates: [], window_s: [0.5, 3.0]}\n")
    r = _smk("-n", "--configfile", str(bad), "-d", str(tmp_path))
    assert r.returncode != 0
    assert "window [0.5, 3] s ends after run r's end time 1 s" in r.stdout + r.stderr


@pytest.mark.openfoam
def test_ci_campaign_end_to_end(tmp_path):
    if shutil.which("interFoam") is None:
        if os.environ.get("CI"):
            pytest.fail("interFoam is not on PATH in CI: .ci/install.sh should have installed openfoam")
        pytest.skip("interFoam (Debian package openfoam) is not installed")
    r = _smk("--profile", str(ROOT / "workflow" / "profiles" / "ci"), "-d", str(tmp_path))
    assert r.returncode == 0, (r.stdout + r.stderr)[-4000:]
    assert (tmp_path / "reports" / "ci.html").is_file()
    # the benchmark files' sections: SPH throughput and interFoam's cost against ranks (benchmarks/openfoam_ranks.py)
    page = (tmp_path / "reports" / "ci.html").read_text()
    assert "SPH throughput (benchmark files)" in page and "interFoam cost against MPI ranks" in page
    rest = pd.read_csv(tmp_path / "results" / "ci" / "metrics" / "rest.csv")
    of = rest[(rest.engine == "openfoam") & (rest.hydrostatic_pa > 0)]
    assert len(of) >= 1
    # issue #2: at rest |p_hydrodynamic| stays within 2 % of rho g depth at a submerged gauge
    assert (of.max_abs_over_hydrostatic <= 0.02).all(), of[["probe", "max_abs_pa", "hydrostatic_pa"]]
    pulse = pd.read_csv(tmp_path / "results" / "ci" / "metrics" / "pulse.csv")
    p1 = pulse[(pulse.engine == "openfoam") & (pulse.probe == "P1")].iloc[0]
    # issue #2: free-surface (here: P1 pressure) frequency within 5 % of the eigen-solver's
    assert abs(p1.frequency_error) <= 0.05, (p1.dominant_frequency_hz, p1.natural_frequency_hz)


_BATCH_RUNS = ("      a: {solver: sph, scene: p25-rest, dim: 2, resolution_m: 0.005, end_time_s: 1.0}\n"
               "      b: {solver: sph, scene: p25-rest, dim: 3, resolution_m: 0.005, end_time_s: 1.0}\n"
               "      c: {solver: sph, scene: p25-rest, dim: 2, resolution_m: 0.004, end_time_s: 1.0}\n"
               "      f: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.006, end_time_s: 1.0}\n")


@pytest.mark.parametrize("batches, message", [
    ("{g: [a, b]}", "sph_batches g mixes dim 2 and 3"),
    ("{g: [a, f]}", "sph_batches g: run f has solver openfoam, not sph"),
    ("{g: [a, zz]}", "sph_batches g names unknown run 'zz'"),
    ("{g: [a], h: [c, a]}", "run a is in two sph_batches (g and h)"),
    ("{g: []}", "[] should be non-empty"),                 # schema: minItems 1
    ("{g: [a, a]}", "has non-unique elements"),           # schema: uniqueItems
])
def test_bad_sph_batches_are_refused_at_parse_time(tmp_path, batches, message):
    bad = tmp_path / "bad.yaml"
    bad.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n" + _BATCH_RUNS
                   + f"    comparisons: []\n    sph_batches: {batches}\n")
    r = _smk("-n", "--configfile", str(bad), "-d", str(tmp_path))
    assert r.returncode != 0
    assert message in r.stdout + r.stderr, (r.stdout + r.stderr)[-2000:]


def test_paper_sph_batches_cover_the_2d_sph_runs_once():
    """The paper campaign's batches: the four coarse 2D dp runs; every 0.8 mm 2D SPH run but the p25 sway's (a job
    of its own: one GPU call), Fig. 6's coefsound set in a batch of its own (two GPU calls) but cs20 (a job of its
    own: it diverges), the cheap two-phase model's and the faithful one's (dt 7x smaller) in batches of their own
    (a batch runs at the pace of its slowest run), and the interior
    study's best settings (mDBC + floor with accurate's) at dp 1.6 and 0.8 mm in one more."""
    import yaml

    from sloshing.campaign import check_sph_batches

    camp = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())["campaigns"]["paper"]
    b = check_sph_batches("paper", camp)
    assert b["gpu-2d-coarse"] == ["p25-sway-sph2d-4.0mm", "p25-sway-sph2d-3.2mm", "p25-sway-sph2d-2.4mm", "p25-sway-sph2d-1.6mm",
                                  "p25-sway-sph2d-1.6mm-air"]
    fine_2d = {r for r, s in camp["runs"].items() if s["solver"] == "sph" and s["dim"] == 2 and s["resolution_m"] == 0.0008}
    mokos = {r for r in fine_2d if camp["runs"][r].get("options", {}).get("two_phase") == "mokos"}
    alone = {"p25-sway-sph2d-0.8mm", "p25-roll-sph2d-cs20"}   # cs20 diverges (config comment): not in a batch
    assert not alone & {r for runs in b.values() for r in runs}
    cs = {r for r in fine_2d if camp["runs"][r]["scene"].startswith("p25-roll")
          and "coefsound" in camp["runs"][r].get("options", {})}
    assert len(cs) == 4 and set(b["gpu-2d-cs"]) == cs - alone                          # Fig. 6: coefsound 20..80
    best = {"p25-sway-sph2d-0.8mm-mdbc-floor-accurate", "p25-sway-sph2d-1.6mm-mdbc-floor-accurate"}
    assert set(b["gpu-2d-best"]) == best                                               # docs/results/best-2d
    riemann = {r for r in fine_2d if camp["runs"][r].get("options", {}).get("two_phase") == "riemann"}
    assert set(b["gpu-2d-fine"]) == fine_2d - mokos - riemann - alone - cs - best and len(b["gpu-2d-fine"]) == 3
    assert set(b["gpu-2d-fine-air"]) == riemann and len(riemann) == 4                  # one per paper scene
    assert set(b["gpu-2d-mokos"]) == mokos and len(mokos) == 4                        # one per paper scene


_SERIES_RUNS = ("      a: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.006, end_time_s: 1.0}\n"
                "      b: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.004, end_time_s: 1.0}\n"
                "      c: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.003, end_time_s: 1.0}\n"
                "      d: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.003, end_time_s: 1.0, options: {mesh_layout: cgrid}}\n"
                "      e: {solver: openfoam, scene: p50-rest, dim: 2, resolution_m: 0.002, end_time_s: 1.0}\n"
                "      f: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.004, end_time_s: 1.0}\n")


def _series_config(tmp_path, series):
    cfg = tmp_path / "series.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n" + _SERIES_RUNS
                   + "    comparisons:\n      - {name: c, reference: c, candidates: [], window_s: [0.5, 1.0]}\n"
                   + f"    mesh_convergence: {series}\n")
    return cfg


@pytest.mark.parametrize("series, message", [
    ("{s: [a, b]}", "mesh_convergence s: 2 run(s), a GCI needs three"),
    ("{s: [a, b, b]}", "mesh_convergence s names a run twice"),
    ("{s: [a, b, zz]}", "mesh_convergence s names unknown run 'zz'"),
    ("{s: [a, b, d]}", "runs a and d differ in options"),
    ("{s: [a, b, e]}", "runs a and e differ in scene"),
    ("{s: [a, b, f]}", "two runs share a resolution_m"),
    ("[a, b]", "mesh_convergence mesh: 2 run(s), a GCI needs three"),  # the old list form: one series "mesh"
])
def test_bad_mesh_series_are_refused_at_parse_time(tmp_path, series, message):
    r = _smk("-n", "--configfile", str(_series_config(tmp_path, series)), "-d", str(tmp_path))
    assert r.returncode != 0
    assert message in r.stdout + r.stderr, (r.stdout + r.stderr)[-2000:]


@pytest.mark.parametrize("series, name", [("{s1: [a, b, c]}", "s1"), ("[a, b, c]", "mesh")])
def test_mesh_series_dict_and_old_list_form_plan_one_gci_per_series(tmp_path, series, name):
    r = _smk("-n", "--configfile", str(_series_config(tmp_path, series)), "-d", str(tmp_path))
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-2000:]
    assert f"results/x/mesh_convergence/{name}/gci.csv" in out
    assert f"results/x/figures/mesh_convergence/{name}.png" in out


def _stability_campaign(tmp_path, diverge):
    """A campaign recording divergence, with its runs' probes and status records made here (synthetic: the
    solvers' own records are tested in tests/test_status.py); the solver rules are not allowed to run."""
    import numpy as np

    from sloshing import probes, scene, status

    cfg = tmp_path / "hard.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    on_divergence: record\n    runs:\n"
                   "      a: {solver: openfoam, scene: p25-rest, dim: 2, resolution_m: 0.006, end_time_s: 1.0}\n"
                   "      b: {solver: sph, scene: p25-rest, dim: 2, resolution_m: 0.005, end_time_s: 1.0}\n"
                   "    comparisons: []\n")
    s = scene.load("p25-rest")
    for run, solver, stops in (("a", "openfoam", False), ("b", "sph", diverge)):
        out = tmp_path / "results" / "x" / solver / run / "probes.nc"
        out.parent.mkdir(parents=True)
        t = np.arange(0.0, (0.6 if stops else 1.0) + 1e-9, 0.01)
        ds = probes.make_dataset(t, np.zeros((len(t), len(s.gauges))), s, solver=solver, solver_version="0", dim=2,
                                 phases=1, resolution_m=0.005, n_elements=100, n_steps=50, wall_time_s=1.0, device="cpu",
                                 complete=not stops)
        rec = dict(run=run, solver=solver, scene="p25-rest", dim=2, resolution_m=0.005, end_time_s=1.0, state="complete",
                   reached_end=True, n_steps=50, t_reached_s=float(t[-1]))
        if stops:
            rec.update(state="diverged", reached_end=False, error="blow-up at t = 0.600000 s, step 50: fluid density "
                       "outside the allowed band", t_stop_s=0.6, step_stop=50)
        status.write_status(status.status_path(out), **rec)
        probes.write(ds, out)
    return cfg


@pytest.mark.parametrize("diverge", [True, False])
def test_stability_check_fails_loudly_and_keeps_the_table_and_report(tmp_path, diverge):
    cfg = _stability_campaign(tmp_path, diverge)
    r = _smk("-c1", "--configfile", str(cfg), "-d", str(tmp_path), "--allowed-rules", "stability", "stability_check",
             "report", "throughput", "--", "results/x/stability.ok")
    out = r.stdout + r.stderr
    table = pd.read_csv(tmp_path / "results" / "x" / "stability.csv")
    html = (tmp_path / "reports" / "x.html").read_text()
    assert list(table.run) == ["a", "b"] and list(table.reached_end) == [True, not diverge]
    if diverge:
        assert r.returncode != 0, out[-3000:]
        assert "x: 1 of 2 run(s) did not reach their end time: b (diverged: blow-up at t = 0.600000 s, step 50" in out
        assert not (tmp_path / "results" / "x" / "stability.ok").exists()
        assert "1 of 2 run(s) did not reach their end time" in html and "no (stopped early" in html
    else:
        assert r.returncode == 0, out[-3000:]
        assert (tmp_path / "results" / "x" / "stability.ok").is_file()
        assert "All 2 run(s) reached their end time." in html


@pytest.mark.openfoam
def test_a_real_divergence_is_recorded_reported_and_fails_the_check(tmp_path):
    """interFoam in SI units at Courant 40 blows up within a few steps (the watchdog: Courant number blow-up);
    with on_divergence: record the run's status record and partial probes stay, the report shows the stability
    table, and the workflow exits non-zero naming the run. The rest run beside it completes."""
    if shutil.which("interFoam") is None:
        pytest.skip("interFoam (Debian package openfoam) is not installed")
    cfg = tmp_path / "div.yaml"
    cfg.write_text("campaign: d\ncampaigns:\n  d:\n    description: forced divergence\n    on_divergence: record\n"
                   "    runs:\n      rest-of-6mm: {solver: openfoam, scene: p50-rest, dim: 2, resolution_m: 0.006, end_time_s: 0.3}\n"
                   "      blowup-of-6mm: {solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.006,"
                   " end_time_s: 3.0, settle_s: 0.2, options: {max_co: 40, max_alpha_co: 40, max_dt_s: 0.05,"
                   " initial_dt_s: 0.02, length_scale: 1.0}}\n    comparisons: []\n")
    r = _smk("-c1", "--configfile", str(cfg), "-d", str(tmp_path))
    out = r.stdout + r.stderr
    assert r.returncode != 0, out[-3000:]
    assert "d: 1 of 2 run(s) did not reach their end time: blowup-of-6mm (diverged: interFoam diverged:" in out
    t = pd.read_csv(tmp_path / "results" / "d" / "stability.csv").set_index("run")
    assert bool(t.loc["rest-of-6mm", "reached_end"]) and t.loc["rest-of-6mm", "state"] == "complete"
    bad = t.loc["blowup-of-6mm"]
    assert bad.state == "diverged" and not bad.reached_end and bad.t_reached_s < 3.0 and bad.wall_time_s > 0
    assert "at t = " in bad.error and "see results/d/openfoam/blowup-of-6mm/case/log.interFoam" in bad.error
    html = (tmp_path / "reports" / "d.html").read_text()
    assert "1 of 2 run(s) did not reach their end time" in html
    assert not (tmp_path / "results" / "d" / "stability.ok").exists()


def test_mesh_series_per_reference_through_the_workflow(tmp_path):
    """Two references with a series each (config {series: [runs]}) on synthetic probe files (the solver rules are
    not allowed to run): each series' GCI table, figure and the comparison's band verdicts are made, and the report
    draws each reference with its own bar. p = (100 + C h^2) sin(2 pi f t): order 2 exactly (Celik eq. 6)."""
    import numpy as np

    from sloshing import probes, scene

    s = scene.load("p25-sway-1.08hz-6.52mm")
    hs = {"6mm": 0.006, "4mm": 0.004, "3mm": 0.003}
    runs, lines = {}, []
    for ref, c in (("a", 2e5), ("b", 6e5)):
        for tag, h in hs.items():
            runs[f"{ref}-of-{tag}"] = ("openfoam", h, 100 + c * h ** 2)
        runs[f"{ref}-sph"] = ("sph", 0.005, 100.0)
    for name, (solver, h, amp) in runs.items():
        out = tmp_path / "results" / "x" / solver / name / "probes.nc"
        out.parent.mkdir(parents=True)
        t = np.arange(0.0, 6.0 + 1e-9, 2e-3)
        p = amp * np.sin(2 * np.pi * 1.08 * t)[:, None] * np.array([1.0, 0.5, 0.1])[None, :]
        probes.write(probes.make_dataset(t, p + 5.0, s, solver=solver, solver_version="0", dim=2, phases=1,
                                         resolution_m=h, n_elements=int(round(0.036 / h ** 2)), n_steps=10,
                                         wall_time_s=1.0, device="cpu"), out)
        lines.append(f"      {name}: {{solver: {solver}, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: {h}, end_time_s: 6.0}}\n")
    cfg = tmp_path / "series.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: two series\n    runs:\n" + "".join(lines)
                   + "    comparisons:\n"
                   + "".join(f"      - {{name: {r}, reference: {r}-of-3mm, candidates: [{r}-sph], window_s: [1.0, 6.0]}}\n"
                             for r in ("a", "b"))
                   + "    mesh_convergence:\n"
                   + "".join(f"      {r}: [{r}-of-6mm, {r}-of-4mm, {r}-of-3mm]\n" for r in ("a", "b")))
    r = _smk("-c1", "--configfile", str(cfg), "-d", str(tmp_path), "--allowed-rules", "prepare_run", "compare",
             "plot_comparison", "speed_vs_error", "throughput", "mesh_convergence", "mesh_convergence_figure", "report")
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    res = tmp_path / "results" / "x"
    gci = {k: pd.read_csv(res / "mesh_convergence" / k / "gci.csv") for k in ("a", "b")}
    for k, g in gci.items():
        assert (g[g.quantity == "mean_peak"].status == "ok").all(), g.message.tolist()
        assert (res / "figures" / "mesh_convergence" / f"{k}.png").is_file()
        m = pd.read_csv(res / "metrics" / f"{k}.csv")
        ref = m[(m.role == "reference") & (m.probe == "P1")].iloc[0]
        g1 = g[(g.probe == "P1") & (g.quantity == "mean_peak")].iloc[0]
        assert ref.ref_mean_peak_gci_pa == pytest.approx(g1.gci_fine_pa, rel=1e-9)  # its own series' bar
    # b's amplitude error is 3x a's at every h, so its bar is 3x a's (the GCI is linear in phi2 - phi1)
    ga, gb = (g[(g.probe == "P1") & (g.quantity == "mean_peak")].iloc[0].gci_fine_pa for g in gci.values())
    assert gb == pytest.approx(3 * ga, rel=1e-3)
    html = (tmp_path / "reports" / "x.html").read_text()
    assert "mesh series <code>a</code>" in html and "mesh series <code>b</code>" in html


@pytest.mark.parametrize("ens, message", [
    ("{e: {runs: [a], window_s: [0.5, 1.0]}}", "ensembles e: 1 run(s), an ensemble needs two or more"),
    ("{e: {runs: [a, a], window_s: [0.5, 1.0]}}", "ensembles e names a run twice"),
    ("{e: {runs: [b, zz], window_s: [0.5, 1.0]}}", "ensembles e names unknown run 'zz'"),
    ("{e: {runs: [a, b], window_s: [0.5, 1.0]}}", "runs a and b differ in resolution_m"),
    ("{e: {runs: [c, e], window_s: [0.5, 1.0]}}", "runs c and e differ in scene"),
    ("{e: {runs: [c, d], window_s: [1.0, 0.5]}}", "ensembles e: window [1, 0.5] s is empty"),
])
def test_bad_ensembles_are_refused_at_parse_time(tmp_path, ens, message):
    cfg = tmp_path / "ens.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n" + _SERIES_RUNS
                   + "    comparisons: []\n" + f"    ensembles: {ens}\n")
    r = _smk("-n", "--configfile", str(cfg), "-d", str(tmp_path))
    assert r.returncode != 0
    assert message in r.stdout + r.stderr, (r.stdout + r.stderr)[-2000:]


def test_ensemble_through_the_workflow(tmp_path):
    """Three runs of one case whose options differ (the motion table's sampling) on synthetic probe files (the solver
    rules are not allowed to run): rule ensemble writes their scatter and the report shows it. P1 mean peak =
    amplitude + 5 Pa (amplitudes 100, 104, 96): mean 105, std 4, half-range 4 Pa."""
    import numpy as np

    from sloshing import probes, scene

    s = scene.load("p25-sway-1.08hz-6.52mm")
    lines = []
    for k, (amp, dt) in enumerate(((100.0, 0.001), (104.0, 0.0005), (96.0, 0.002))):
        name = f"of-m{k}"
        out = tmp_path / "results" / "x" / "openfoam" / name / "probes.nc"
        out.parent.mkdir(parents=True)
        t = np.arange(0.0, 12.0 + 1e-9, 1e-3)
        p = amp * np.sin(2 * np.pi * 1.08 * t)[:, None] * np.array([1.0, 0.5, 0.1])[None, :]
        probes.write(probes.make_dataset(t, p + 5.0, s, solver="openfoam", solver_version="0", dim=2, phases=2,
                                         resolution_m=0.004, n_elements=2250, n_steps=10, wall_time_s=1.0,
                                         device="cpu"), out)
        lines.append(f"      {name}: {{solver: openfoam, scene: p25-sway-1.08hz-6.52mm, dim: 2, resolution_m: 0.004, "
                     f"end_time_s: 12.0, options: {{motion_dt_s: {dt}}}}}\n")
    cfg = tmp_path / "ens.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: an ensemble\n    runs:\n" + "".join(lines)
                   + "    comparisons:\n      - {name: c, reference: of-m0, candidates: [of-m1, of-m2], window_s: [2.0, 11.0]}\n"
                   + "    ensembles:\n      e: {runs: [of-m0, of-m1, of-m2], window_s: [2.0, 11.0]}\n")
    r = _smk("-c1", "--configfile", str(cfg), "-d", str(tmp_path), "--allowed-rules", "prepare_run", "compare",
             "plot_comparison", "speed_vs_error", "throughput", "ensemble", "report")
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    tab = pd.read_csv(tmp_path / "results" / "x" / "ensemble" / "e.csv")
    p1 = tab[(tab.probe == "P1") & (tab.quantity == "mean_peak")].iloc[0]
    assert p1.n_members == 3 and p1.members == "of-m0 of-m1 of-m2"
    assert p1.mean_pa == pytest.approx(105.0, rel=1e-3) and p1.std_pa == pytest.approx(4.0, rel=2e-2)
    assert p1.half_range_pa == pytest.approx(4.0, rel=2e-2)
    html = (tmp_path / "reports" / "x.html").read_text()
    assert "Ensemble <code>e</code>" in html and "of-m1" in html

"""One factor at a time (issue #14 item 3): the wet fraction, the change labels, the factor table and its
place in the workflow and report. Synthetic probe files with closed-form answers."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sloshing import campaign, factors, metrics, plots, probes, scene

ROOT = Path(__file__).resolve().parent.parent
SCENE = "p25-sway-1.08hz-6.52mm"
F = 1.08


def test_wet_fraction_sample_and_hold_is_independent_of_sampling():
    # wet on [0, 1) and [2, 3), dry on [1, 2) and [3, 4): half of [0, 4] whatever the sampling
    fine = np.linspace(0.0, 4.0, 4001)
    coarse = np.unique(np.concatenate([np.linspace(0.0, 1.0, 3), np.linspace(1.0, 4.0, 301)]))
    for t in (fine, coarse):
        x = np.where((t % 2.0) < 1.0, 50.0, 0.0)
        got = metrics._wet_fraction_np(x, t, 9.81, 0.0, 4.0)
        assert got == pytest.approx(0.5, abs=2e-3)   # one sample interval of the finer grid at each edge
    t = np.linspace(0.0, 1.0, 11)
    assert metrics._wet_fraction_np(np.full(11, 9.81), t, 9.81) == 1.0   # at the threshold counts as wet
    assert metrics._wet_fraction_np(np.zeros(11), t, 9.81) == 0.0
    x = np.ones(11) * 20.0
    x[5] = np.nan
    assert np.isnan(metrics._wet_fraction_np(x, t, 9.81))                # NaN propagates (module policy)
    assert metrics._wet_fraction_np(x, t, 9.81, 0.6, 1.0) == 1.0         # outside the window: ignored


def _dataset(amp, *, lag=0.0, offset=0.0, solver="sph-warp", res=0.005, wall=10.0, t_end=12.0):
    """Hydrodynamic p(t) = amp sin(2 pi f (t - lag)) + offset at P1 (half and a tenth of it at P2, P3)."""
    s = scene.load(SCENE)
    t = np.arange(0.0, t_end + 5e-4, 1e-3)
    base = amp * np.sin(2 * np.pi * F * (t - lag)) + offset
    hydro = np.stack([base, 0.5 * base, 0.1 * base], axis=1)
    kw = dict(solver=solver, solver_version="0", dim=2, phases=1, resolution_m=res,
              n_elements=int(round(0.036 / res ** 2)), n_steps=100, wall_time_s=wall, device="cpu")
    return probes.make_dataset(t, hydro, s, **kw)


def test_wet_fraction_in_the_comparison_table_from_total_pressure():
    """P1 of the 25 % fill sits under 73 Pa of calm water: a hydrodynamic swing of 73 Pa amplitude has a total
    of 73 (1 + sin) Pa, wet (>= rho g 1 mm) except near the trough."""
    calm = float(_dataset(1.0)["calm_pressure"].sel(probe="P1"))
    assert calm > 70.0
    ds = _dataset(calm)          # hydrodynamic calm sin: total calm (1 + sin)
    d = campaign.describe(ds, 2.0, 2.0 + 9 / F, 1 / F).set_index("probe")   # whole cycles
    thr = scene.load(SCENE).water.density_kg_m3 * 9.81 * metrics.WET_DEPTH_M
    # total = calm (1 + sin(phi)) >= thr  <=>  sin(phi) >= thr / calm - 1: share 1/2 + asin(1 - thr/calm)/pi
    want = 0.5 + np.arcsin(1.0 - thr / calm) / np.pi
    assert d.loc["P1", "wet_fraction"] == pytest.approx(want, abs=2e-3)
    assert np.isnan(d.loc["P1", "alpha_wet_fraction"])                 # no gauge_alpha in an SPH file


def _runs():
    return {
        "ref": {"solver": "openfoam", "scene": SCENE, "dim": 2, "resolution_m": 0.003},
        "base": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005, "options": {"coefsound": 20}},
        "fine": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.004, "options": {"coefsound": 20}},
        "cs40": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005, "options": {"coefsound": 40}},
        "air": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005,
                "options": {"coefsound": 20, "phases": 2, "two_phase": "riemann", "coefh_two_phase": None,
                            "coefsound_two_phase": None}},
        "mdbc": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005,
                 "options": {"coefsound": 20, "boundary": "mdbc"}},
        "default-cs": {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005},
        "of-6mm": {"solver": "openfoam", "scene": SCENE, "dim": 2, "resolution_m": 0.006},
    }


def test_change_labels_read_off_the_run_specs():
    r = _runs()
    assert factors.change_label(r["base"], r["fine"]) == "dp 4 mm"
    assert factors.change_label(r["base"], r["cs40"]) == "coefsound 20 -> 40"
    assert factors.change_label(r["base"], r["air"]) == "air (two_phase riemann)"
    assert factors.change_label(r["base"], r["mdbc"]) == "boundary mdbc"
    assert factors.change_label(r["base"], r["default-cs"]) == "coefsound default (not 20)"
    assert factors.change_label(r["base"], r["base"]) == "(base)"
    assert factors.change_label(r["base"], {**r["fine"], "end_time_s": 8.0}) == "end_time_s None -> 8, dp 4 mm"


def test_factor_table_known_answers(tmp_path):
    """Reference 100 Pa; base 60 Pa, 20 ms late, fine 80 Pa on time, cs40 50 Pa 30 ms late; one interFoam
    candidate (another engine: not in the table)."""
    spec = {"ref": (100.0, 0.0, 100.0), "base": (60.0, 0.02, 10.0), "fine": (80.0, 0.0, 25.0),
            "cs40": (50.0, 0.03, 20.0), "of-6mm": (90.0, 0.0, 30.0)}
    paths = []   # in the comparison's order: reference, then candidates
    for n in ["ref", "of-6mm", "base", "fine", "cs40"]:
        a, lag, wall = spec[n]
        ds = _dataset(a, lag=lag, wall=wall, solver="openfoam" if n.startswith(("ref", "of")) else "sph-warp",
                      res=_runs()[n]["resolution_m"])
        paths.append(str(probes.write(ds, tmp_path / f"{n}.nc")))
    comp = {"name": "sway", "reference": "ref", "candidates": ["of-6mm", "base", "fine", "cs40"], "window_s": [2.0, 11.0],
            "base": "base"}
    m = campaign.compare(comp, _runs(), paths)
    t = factors.table(m, comp, _runs())
    assert list(t["run"]) == ["base", "fine", "cs40"]
    assert list(t["change"]) == ["(base)", "dp 4 mm", "coefsound 20 -> 40"]
    t = t.set_index("run")
    # mean peaks of pure sines = amplitudes (9 cycles, 1 kHz sampling: within 0.1 %)
    assert t.loc["base", "mean_peak_rel_error"] == pytest.approx(-0.4, abs=2e-3)
    assert t.loc["fine", "d_mean_peak_rel_error"] == pytest.approx(0.2, abs=2e-3)
    assert t.loc["fine", "gap_closed"] == pytest.approx(0.5, abs=5e-3)
    assert t.loc["cs40", "gap_closed"] == pytest.approx(-0.25, abs=5e-3)
    assert t.loc["base", "lag_s"] == pytest.approx(0.02, abs=1e-3)     # lag: 1 ms sampling, parabolic refinement
    assert t.loc["fine", "d_lag_s"] == pytest.approx(-0.02, abs=1e-3)
    assert t.loc["cs40", "d_lag_s"] == pytest.approx(0.01, abs=1e-3)
    assert t.loc["fine", "cost_ratio"] == pytest.approx(2.5)
    # work: 100 steps each (the synthetic files), elements round(0.036 / h^2): 1440 at 5 mm, 2250 at 4 mm
    assert t.loc["fine", "work_ratio"] == pytest.approx(2250 / 1440)
    assert t.loc["fine", "mean_error_pa"] == pytest.approx(0.0, abs=0.5)   # sines about 0 over ~9.7 cycles
    assert t.loc["base", "reference_mean_peak_pa"] == pytest.approx(100.0, rel=2e-3)
    plots.factor_effects(t.reset_index(), tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="has no base run"):
        factors.table(m, {k: v for k, v in comp.items() if k != "base"}, _runs())


def test_a_base_that_is_not_a_candidate_is_refused_at_parse_time(tmp_path):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: d\n    runs:\n"
                   f"      r: {{solver: openfoam, scene: {SCENE}, dim: 2, resolution_m: 0.006, end_time_s: 6.0}}\n"
                   f"      a: {{solver: sph, scene: {SCENE}, dim: 2, resolution_m: 0.005, end_time_s: 6.0}}\n"
                   "    comparisons:\n      - {name: c, reference: r, candidates: [a], window_s: [1.0, 6.0], base: zz}\n")
    r = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-n", "--configfile", str(cfg),
                        "-d", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode != 0
    assert "comparison c: base 'zz' is not one of its candidates" in r.stdout + r.stderr


def test_factor_table_and_figure_through_the_workflow_into_the_report(tmp_path):
    """Synthetic probe files (no solver rule may run): the factors rule makes the table and figure and the
    report shows them in the comparison's section."""
    spec = {"ref": ("openfoam", 0.003, 100.0), "base": ("sph", 0.005, 60.0), "fine": ("sph", 0.004, 80.0)}
    lines = []
    for name, (solver, h, amp) in spec.items():
        out = tmp_path / "results" / "x" / solver / name / "probes.nc"
        out.parent.mkdir(parents=True)
        probes.write(_dataset(amp, res=h, t_end=6.0, solver="openfoam" if solver == "openfoam" else "sph-warp"), out)
        lines.append(f"      {name}: {{solver: {solver}, scene: {SCENE}, dim: 2, resolution_m: {h}, end_time_s: 6.0}}\n")
    cfg = tmp_path / "f.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: factors\n    runs:\n" + "".join(lines)
                   + "    comparisons:\n      - {name: c, reference: ref, candidates: [base, fine], window_s: [1.0, 6.0], "
                   "base: base}\n")
    r = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-c1", "--configfile", str(cfg),
                        "-d", str(tmp_path), "--allowed-rules", "prepare_run", "compare", "plot_comparison", "factors",
                        "column", "speed_vs_error", "throughput", "report"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    t = pd.read_csv(tmp_path / "results" / "x" / "factors" / "c.csv")
    assert list(t["change"]) == ["(base)", "dp 4 mm"]
    assert t["gap_closed"].iloc[1] == pytest.approx(0.5, abs=5e-3)
    assert (tmp_path / "results" / "x" / "figures" / "c-factors.png").is_file()
    # the synthetic files have no wave probes: the column table is empty and its figure says so
    assert pd.read_csv(tmp_path / "results" / "x" / "factors" / "c-column.csv").empty
    assert (tmp_path / "results" / "x" / "figures" / "c-column.png").is_file()
    html = (tmp_path / "reports" / "x.html").read_text()
    assert "One change at a time from <code>base</code> at P1" in html


def test_factor_figure_clips_a_wild_bar_and_writes_its_value(tmp_path):
    """A run whose mean peak is 38x the reference's (gap-fine's mDBC run at 1.6 mm: spikes) would shrink every
    other bar of its panel to a line: it is drawn clipped at ten times the panel's median offset, its value
    written on it; a panel without such a run is left as it is."""
    from sloshing import plots as _plots

    assert _plots.off_scale_limit(np.array([-0.40, -0.09, 0.005, 0.006, 38.0])) == pytest.approx(0.9)
    assert _plots.off_scale_limit(np.array([0.18, 0.09, 0.04, 0.06])) is None
    t = pd.DataFrame({"comparison": "sway", "probe": "P1", "run": ["base", "a", "b", "mdbc"],
                      "change": ["(base)", "a", "b", "boundary mdbc"], "work_ratio": 1.0,
                      "mean_peak_rel_error": [-0.40, -0.09, 0.005, 38.0], "mean_error_pa": [-42.0, -28.0, -38.0, -46.0],
                      "lag_s": [0.18, 0.09, 0.04, 0.18], "wet_fraction": [0.54, 0.55, 0.43, 0.54],
                      "reference_wet_fraction": 0.46, "reference_alpha_wet_fraction": 0.48})
    import matplotlib.pyplot as plt

    seen = {}
    real_save = _plots._save

    def keep(fig, path):
        seen["axes"] = fig.axes
        return real_save(fig, path)

    _plots._save = keep
    try:
        _plots.factor_effects(t, tmp_path / "f.png")
    finally:
        _plots._save = real_save
    peak = seen["axes"][0]
    assert max(p.get_width() for p in peak.patches) == pytest.approx(100 * 10 * np.median([0.40, 0.09, 0.005, 38.0]))
    assert any("3.8e+03" in a.get_text() for a in peak.texts)
    assert not seen["axes"][2].texts                    # the lag panel has no wild bar
    plt.close("all")


def test_artificial_viscosity_is_monaghans_equivalent_kinematic_viscosity():
    """nu = alpha h c0 / 8 in 2D, / 10 in 3D (Monaghan 2005, Sec. 5.2): the paper's alpha 0.07 at dp 1.6 mm
    (h = 1.2 sqrt(2) 1.6 mm) and c0 = 60 sqrt(g 0.0525) is ~1e-3 m^2/s, a thousand times water's."""
    h, c = 1.2 * np.sqrt(2.0) * 1.6e-3, 60.0 * np.sqrt(9.81 * 0.0525)
    nu = factors.artificial_viscosity_m2_s({"visc_alpha": 0.07, "smoothing_length_m": h, "sound_speed_m_s": c, "dim": 2})
    assert nu == pytest.approx(0.07 * h * c / 8.0, rel=1e-12) and 9e-4 < nu < 1.1e-3
    nu3 = factors.artificial_viscosity_m2_s({"visc_alpha": 0.07, "smoothing_length_m": h, "sound_speed_m_s": c, "dim": 3})
    assert nu3 == pytest.approx(0.07 * h * c / 10.0, rel=1e-12)
    assert np.isnan(factors.artificial_viscosity_m2_s({"solver": "interFoam", "dim": 2}))


def test_viscosity_figure_from_a_factor_table(tmp_path):
    """``python -m sloshing viscosity``: one point per SPH run at its artificial viscosity; a table without the
    column (written before it existed) is refused in one line, and nothing is written."""
    t = pd.DataFrame({"comparison": "sway", "probe": "P1", "run": ["base", "cs20", "a", "off"],
                      "change": ["(base)", "coefsound 60 -> 20", "visc_alpha 0.01", "gauge_offset_h 1"],
                      "artificial_viscosity_m2_s": [1.0e-3, 3.4e-4, 1.5e-4, 1.0e-3],
                      "lag_s": [0.184, 0.090, 0.061, 0.153], "elevation_lag_W1_s": [0.14, 0.071, 0.042, 0.14],
                      "mean_peak_rel_error": [-0.40, -0.09, 0.006, -0.67]})
    good, old = tmp_path / "f.csv", tmp_path / "old.csv"
    t.to_csv(good, index=False)
    t.drop(columns=["artificial_viscosity_m2_s"]).to_csv(old, index=False)
    cli = [sys.executable, "-m", "sloshing", "viscosity"]
    r = subprocess.run(cli + [str(good), "--out", str(tmp_path / "v.png")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "v.png").stat().st_size > 10_000
    r = subprocess.run(cli + [str(old), "--out", str(tmp_path / "w.png")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode != 0 and "no column artificial_viscosity_m2_s" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "w.png").exists()


def test_report_factor_section_carries_the_viscosity_figure(tmp_path):
    """The report's factor section shows the factor figure, then (where the rule made one) the errors against the
    artificial viscosity with its formula, then the table with the viscosity column."""
    from sloshing import report

    t = pd.DataFrame({"comparison": "sway", "probe": "P1", "run": ["base", "a"], "change": ["(base)", "visc_alpha 0.01"],
                      "mean_peak_rel_error": [-0.4, 0.006], "reference_mean_peak_pa": 317.5, "lag_s": [0.184, 0.061],
                      "elevation_lag_W1_s": [0.14, 0.042], "artificial_viscosity_m2_s": [1.0e-3, 1.5e-4],
                      "work_ratio": 1.0, "mean_error_pa": [-42.0, -38.0], "wet_fraction": [0.54, 0.43],
                      "reference_wet_fraction": 0.46, "reference_alpha_wet_fraction": 0.48})
    plots.factor_effects(t, tmp_path / "f.png")
    plots.viscosity_effects(t, tmp_path / "v.png")
    html = report.factors_section(t, str(tmp_path / "f.png"), str(tmp_path / "v.png"))
    assert html.count("<img") == 2 and "Monaghan 2005" in html and "artificial_viscosity_m2_s" in html
    assert report.factors_section(t, str(tmp_path / "f.png")).count("<img") == 1
    # the rule's figure for a comparison without SPH runs: a note, not an error
    plots.viscosity_effects(t.assign(artificial_viscosity_m2_s=np.nan), tmp_path / "e.png", empty_ok=True)
    with pytest.raises(ValueError, match="no run of the table has an artificial viscosity"):
        plots.viscosity_effects(t.drop(columns=["artificial_viscosity_m2_s"]), tmp_path / "x.png")

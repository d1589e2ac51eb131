"""Campaign logic, figures and the report, on synthetic probe files with known answers."""

import numpy as np
import pandas as pd
import pytest

from sloshing import campaign, plots, probes, report, scene

SCENE = "p25-sway-1.08hz-6.52mm"
F = 1.08


def _write(path, amp, offset=0.0, solver="openfoam", res=0.004, wall=10.0, dt=1e-3, t_end=12.0, delay=0.0):
    s = scene.load(SCENE)
    t = np.arange(0, t_end + dt / 2, dt)
    base = amp * np.sin(2 * np.pi * F * (t - delay)) + offset
    p = np.stack([base, 0.5 * base, 0.1 * base], axis=1)
    ds = probes.make_dataset(t, p, s, solver=solver, solver_version="0", dim=2, phases=1, resolution_m=res,
                             n_elements=int(round(0.036 / res ** 2)), n_steps=100, wall_time_s=wall, device="cpu")
    probes.write(ds, path)
    return str(path)


def test_compare_known_offset(tmp_path):
    ref = _write(tmp_path / "ref.nc", 100.0)
    cand = _write(tmp_path / "cand.nc", 100.0, offset=5.0, solver="sph", dt=7e-4)
    comp = {"name": "sway", "reference": "ref", "candidates": ["cand"], "window_s": [2.0, 11.0]}
    runs = {"ref": {"scene": SCENE, "solver": "openfoam"}, "cand": {"scene": SCENE, "solver": "sph"}}
    df = campaign.compare(comp, runs, [ref, cand])
    c = df[(df.run == "cand") & (df.probe == "P1")].iloc[0]
    assert c.rmse_pa == pytest.approx(5.0, rel=1e-6)  # a constant offset's RMSE is the offset
    assert c.mean_peak_pa == pytest.approx(105.0, rel=1e-3)  # 9 cycles of a 1 kHz-or-finer sine: peak to 1e-3
    assert c.n_cycles == 9
    assert c.dominant_frequency_hz == pytest.approx(F, abs=0.01 / 9.0)  # sloshing.metrics bound 0.01/T
    assert np.isnan(df[df.run == "ref"].rmse_pa).all()
    sve = campaign.speed_vs_error([df])
    assert set(sve.run) == {"cand"}


def test_compare_reports_the_lag_of_a_late_candidate(tmp_path):
    """A candidate 40 ms late: lag_s = +0.040 s (to the cross-correlation's sub-sample refinement, well under the
    1 ms sample step) and its lag-corrected RMSE ~ 0, while the plain RMSE is that of the shift."""
    ref = _write(tmp_path / "ref.nc", 100.0)
    cand = _write(tmp_path / "cand.nc", 100.0, solver="sph", delay=0.040)
    comp = {"name": "sway", "reference": "ref", "candidates": ["cand"], "window_s": [2.0, 11.0]}
    runs = {"ref": {"scene": SCENE, "solver": "openfoam"}, "cand": {"scene": SCENE, "solver": "sph"}}
    df = campaign.compare(comp, runs, [ref, cand])
    c = df[(df.run == "cand") & (df.probe == "P1")].iloc[0]
    assert c.lag_s == pytest.approx(0.040, abs=1e-3)
    assert c.rmse_pa == pytest.approx(100.0 * np.sqrt(2) * abs(np.sin(np.pi * F * 0.040)), rel=0.02)
    assert c.lag_corrected_rmse_pa < 0.1 * c.rmse_pa


def test_mesh_convergence_recovers_second_order(tmp_path):
    hs = [0.002, 0.004, 0.008]
    paths = [_write(tmp_path / f"m{i}.nc", 100.0 + 2.0e5 * h**2, res=h) for i, h in enumerate(hs)]
    tab = campaign.mesh_convergence(paths[::-1], ["c", "b", "a"])  # any order in; finest first out
    assert list(tab.resolution_m) == hs and list(tab.run) == ["a", "b", "c"]
    assert tab.rmse_to_finest_pa.iloc[0] == 0
    g = campaign.mesh_convergence_gci(paths, ["a", "b", "c"])
    peak = g[(g.probe == "P1") & (g.quantity == "mean_peak")].iloc[0]
    assert peak.status == "ok" and peak.p == pytest.approx(2.0, abs=0.05)  # sampled peaks: not exactly 2
    assert list(g[["run1", "run2", "run3"]].iloc[0]) == ["a", "b", "c"]


def test_mesh_convergence_uses_a_stopped_run_only_when_asked(tmp_path):
    """A finest run that stopped early (complete = 0, as a recorded divergence writes it) is refused unless
    allow_partial, and then used over a window it covers; a window past its end is still refused."""
    hs = [0.002, 0.004, 0.008]
    paths = [_write(tmp_path / f"m{i}.nc", 100.0 + 2.0e5 * h**2, res=h, t_end=12.0 if i else 10.5)
             for i, h in enumerate(hs)]
    ds = probes.open(paths[0])
    ds.attrs["complete"] = 0
    probes.write(ds, tmp_path / "stopped.nc")
    paths[0] = str(tmp_path / "stopped.nc")
    with pytest.raises(Exception, match="partial"):
        campaign.mesh_convergence_gci(paths, ["a", "b", "c"], window_s=[2.0, 10.0])
    g = campaign.mesh_convergence_gci(paths, ["a", "b", "c"], window_s=[2.0, 10.0], allow_partial=True)
    peak = g[(g.probe == "P1") & (g.quantity == "mean_peak")].iloc[0]
    assert peak.status == "ok" and peak.window_end_s == 10.0
    assert campaign.mesh_convergence(paths, ["a", "b", "c"], window_s=[2.0, 10.0], allow_partial=True).run.iloc[0] == "a"
    with pytest.raises(Exception, match="window"):
        campaign.mesh_convergence_gci(paths, ["a", "b", "c"], window_s=[2.0, 11.5], allow_partial=True)


def test_report_builds_from_results(tmp_path):
    ref = _write(tmp_path / "ref" / "probes.nc", 100.0)
    cand = _write(tmp_path / "cand" / "probes.nc", 90.0, solver="sph", wall=3.0)
    comp = {"name": "sway", "reference": "ref", "candidates": ["cand"], "window_s": [2.0, 11.0]}
    df = campaign.compare(comp, {"ref": {"scene": SCENE, "solver": "openfoam"}, "cand": {"scene": SCENE, "solver": "sph"}}, [ref, cand])
    df.to_csv(tmp_path / "m.csv", index=False)
    sve = campaign.speed_vs_error([df])
    sve.to_csv(tmp_path / "sve.csv", index=False)
    plots.speed_vs_error(sve, tmp_path / "sve.png")
    plots.pressure_overlay({"ref": probes.open(ref), "cand": probes.open(cand)}, tmp_path / "p.png", (2.0, 11.0), "ref")
    plots.section(scene.load(SCENE), tmp_path / "s.png")
    out = report.build("test", {"description": "synthetic", "comparisons": [comp]}, [str(tmp_path / "m.csv")],
                       [str(tmp_path / "p.png")], [str(tmp_path / "s.png")], str(tmp_path / "sve.csv"),
                       str(tmp_path / "sve.png"), [], [ref, cand], tmp_path / "r.html")
    html = out.read_text()
    rmse = df[(df.run == "cand") & (df.probe == "P1")].rmse_pa.iloc[0]
    assert "cand" in html and report._fmt(rmse) in html
    assert html.count("data:image/png;base64") == 3  # section, overlay, speed-vs-error


def test_checks_flag_failures():
    m = pd.DataFrame([
        {"comparison": "rest", "run": "a", "probe": "P1", "hydrostatic_pa": 600.0, "max_abs_over_hydrostatic": 0.01, "frequency_error": np.nan},
        {"comparison": "rest", "run": "b", "probe": "P1", "hydrostatic_pa": 600.0, "max_abs_over_hydrostatic": 0.05, "frequency_error": np.nan},
        {"comparison": "pulse", "run": "c", "probe": "P1", "hydrostatic_pa": 0.0, "max_abs_over_hydrostatic": np.nan,
         "frequency_error": 0.08, "natural_frequency_hz": 1.1, "dominant_frequency_hz": 1.19},
    ])
    chk = report.checks(m)
    assert list(chk.passed) == [True, False, False]


def test_compare_refuses_a_run_short_of_the_window(tmp_path):
    """A candidate that stopped at 6 s is not compared over [2, 11] s (issue #10: no silent clipping)."""
    ref = _write(tmp_path / "ref.nc", 100.0)
    cand = _write(tmp_path / "cand.nc", 100.0, solver="sph", t_end=6.0)
    comp = {"name": "sway", "reference": "ref", "candidates": ["cand"], "window_s": [2.0, 11.0]}
    runs = {"ref": {"scene": SCENE, "solver": "openfoam"}, "cand": {"scene": SCENE, "solver": "sph"}}
    with pytest.raises(ValueError, match=r"comparison 'sway': window \[2, 11\] s asked for, but run 'cand' .*cand.nc.* covers only \[0, 6\] s"):
        campaign.compare(comp, runs, [ref, cand])
    ok = campaign.compare(dict(comp, window_s=[2.0, 6.0]), runs, [ref, cand])
    assert (ok.t_start_s == 2.0).all() and (ok.t_end_s == 6.0).all()


def test_compare_pair_and_describe_window_and_period(tmp_path):
    ref = probes.open(_write(tmp_path / "ref.nc", 100.0))
    cand = probes.open(_write(tmp_path / "cand.nc", 100.0, t_end=6.0))
    with pytest.raises(ValueError, match="the candidate covers only"):
        campaign.compare_pair(cand, ref, 2.0, 11.0, 1 / F)
    with pytest.raises(ValueError, match="covers only"):
        campaign.describe(cand, 2.0, 11.0, 1 / F)
    d = campaign.compare_pair(cand, ref, 2.0, 11.0, 1 / F, clip=True)
    assert (d.t_start_s == 2.0).all() and (d.t_end_s == 6.0).all()
    assert (d.n_cycles == 4).all()  # floor(4 s * 1.08 Hz) = 4 whole periods in the clipped window
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="period must be a positive"):
            campaign.describe(ref, 2.0, 11.0, bad)


def test_check_campaign_refuses_before_any_run(tmp_path):
    runs = {"a": {"solver": "openfoam", "scene": SCENE, "dim": 2, "resolution_m": 0.004, "end_time_s": 8.0},
            "b": {"solver": "sph", "scene": "p25-sway-pulse", "dim": 2, "resolution_m": 0.004, "end_time_s": 6.0}}
    camp = {"runs": runs, "comparisons": [{"name": "c", "reference": "a", "candidates": ["b"], "window_s": [3.0, 8.0]}]}
    with pytest.raises(ValueError, match=r"comparison c: window \[3, 8\] s ends after run b's end time 6 s"):
        campaign.check_campaign("x", camp)
    camp["comparisons"][0]["window_s"] = [3.0, 6.0]
    campaign.check_campaign("x", camp)
    runs["b"]["end_time_s"] = 20.0  # the pulse table covers 12 s
    with pytest.raises(ValueError, match="run b: .*covers 0..12 s, the run needs 0..20 s"):
        campaign.check_campaign("x", camp)


def test_prepare_run_writes_both_and_refuses_bad_targets(tmp_path):
    campaign.prepare_run({"scene": SCENE, "end_time_s": 1.0}, tmp_path / "s.yaml", tmp_path / "m.csv")
    assert scene.load(tmp_path / "s.yaml").end_time_s == 1.0 and (tmp_path / "m.csv").is_file()
    (tmp_path / "d").mkdir()
    with pytest.raises(ValueError, match="is a directory"):
        campaign.prepare_run({"scene": SCENE, "end_time_s": 1.0}, tmp_path / "s2.yaml", tmp_path / "d")
    assert not (tmp_path / "s2.yaml").exists()  # refused before anything was written


def _write_column(path, ratio, solver="openfoam", column_m=0.02):
    """A run whose P1 reads ``ratio`` rho g column under a steady column ``column_m`` at W2 (its wave probe; NaN
    column_m: wave probes that never read)."""
    s = scene.load(SCENE)
    t = np.arange(0.0, 4.0 + 5e-4, 1e-3)
    z1 = s.gauge("P1").z_m
    e = np.stack([np.zeros(t.size), np.full(t.size, column_m - (s.fill_depth_m - z1))], axis=1)
    if np.isnan(column_m):
        e[:] = np.nan
    total = np.zeros((t.size, 3))
    total[:, 0] = ratio * s.water.density_kg_m3 * s.gravity_m_s2 * column_m
    ds = probes.make_dataset(t, None, s, total_pressure_pa=total, elevation=e, solver=solver, solver_version="0",
                             dim=2, phases=1, resolution_m=0.003, n_elements=1, n_steps=1, wall_time_s=1.0, device="cpu")
    probes.write(ds, path)
    return str(path)


def test_column_table_reads_each_run_against_its_own_column(tmp_path):
    """Two runs under the same 20 mm column, one reading its hydrostatic pressure, the other 0.6 of it: the table
    gives 1.0 and 0.6 in the 20-30 mm bin, the whole window as its share, and none in the other bins; a run
    without wave probes, or whose column reads nothing in the window, has no rows; the figure is written, also for
    an empty table."""
    comp = {"name": "c", "reference": "ref", "candidates": ["low", "bare", "blind"], "window_s": [1.0, 3.0]}
    paths = [_write_column(tmp_path / "ref.nc", 1.0), _write_column(tmp_path / "low.nc", 0.6, solver="sph"),
             _write(tmp_path / "bare.nc", 100.0),
             _write_column(tmp_path / "blind.nc", 1.0, solver="sph", column_m=np.nan)]
    t = campaign.column_table(comp, paths)
    assert set(t["run"]) == {"ref", "low"} and set(t["wave_probe"]) == {"W2"}
    hit = t[t["column_lo_m"] == 0.020].set_index("run")
    assert hit.loc["ref", "ratio"] == pytest.approx(1.0) and hit.loc["low", "ratio"] == pytest.approx(0.6)
    assert hit.loc["ref", "share"] == pytest.approx(1.0)
    assert t[t["column_lo_m"] != 0.020]["ratio"].isna().all()
    assert plots.column_pressure(t, tmp_path / "c.png", reference="ref").stat().st_size > 0
    assert plots.column_pressure(t.iloc[0:0], tmp_path / "e.png").stat().st_size > 0
    with pytest.raises(ValueError, match="3 probe files"):
        campaign.column_table(comp, paths[:3])
    # the comparison table: the pressure under the same column relative to the reference's, for runs with wave probes
    d = campaign.compare_pair(probes.open(paths[1]), probes.open(paths[0]), 1.0, 3.0, 1 / F).set_index("probe")
    assert float(d.loc["P1", "column_pressure_vs_reference"]) == pytest.approx(0.6)
    assert "column_pressure_vs_reference" not in campaign.compare_pair(probes.open(paths[2]), probes.open(paths[0]),
                                                                      1.0, 3.0, 1 / F)


def test_peaks_cli_gives_the_cycle_peaks_behind_the_mean_peak(tmp_path, capsys):
    """``python -m sloshing peaks``: one row per run and cycle (compare's cycles), whose mean is compare's mean peak;
    one spike in one cycle moves the mean by (spike - peak) / 9 and leaves the median; a window shorter than a
    period or a missing gauge is a one-line error (exit 2) that writes nothing."""
    from sloshing import cli

    ref = _write(tmp_path / "ref.nc", 100.0)
    s = scene.load(SCENE)
    t = np.arange(0, 12.0 + 5e-4, 1e-3)
    base = 100.0 * np.sin(2 * np.pi * F * t)
    base[np.argmin(np.abs(t - 5.1))] = 1000.0                  # one sample of 1 kPa inside the window's cycles
    ds = probes.make_dataset(t, np.stack([base, 0.5 * base, 0.1 * base], axis=1), s, solver="sph", solver_version="0",
                             dim=2, phases=1, resolution_m=0.004, n_elements=2250, n_steps=100, wall_time_s=1.0,
                             device="cpu")
    spiky = str(tmp_path / "spiky.nc")
    probes.write(ds, spiky)
    out = tmp_path / "k.png"
    assert cli.main(["peaks", ref, spiky, "--window", "2", "11", "--out", str(out)]) == 0
    assert out.exists()
    tab = pd.read_csv(tmp_path / "k.csv")
    assert list(tab.groupby("run", sort=False).size()) == [9, 9]
    spk = tab[tab.run == "spiky"]["peak_pa"]
    assert spk.median() == pytest.approx(100.0, rel=1e-3)            # a 1 kHz-sampled sine's peak to 1e-3
    assert spk.mean() == pytest.approx(100.0 + 900.0 / 9, rel=1e-3)
    comp = {"name": "k", "reference": "ref", "candidates": ["spiky"], "window_s": [2.0, 11.0]}
    runs = {"ref": {"scene": SCENE, "solver": "openfoam"}, "spiky": {"scene": SCENE, "solver": "sph"}}
    m = campaign.compare(comp, runs, [ref, spiky])
    assert m[(m.run == "spiky") & (m.probe == "P1")].mean_peak_pa.iloc[0] == pytest.approx(spk.mean(), rel=1e-9)
    assert "spiky: 9 cycles" in capsys.readouterr().out
    for argv, msg in ((["--window", "2", "2.5"], "no whole excitation period"),
                      (["--window", "2", "11", "--probe", "P9"], "no gauge P9")):
        with pytest.raises(SystemExit) as e:
            cli.main(["peaks", ref, spiky, *argv, "--out", str(tmp_path / "bad.png")])
        assert e.value.code == 2 and msg in capsys.readouterr().err
    assert not (tmp_path / "bad.png").exists() and not (tmp_path / "bad.csv").exists()


def test_column_cli_writes_table_and_figure_and_refuses_bad_input(tmp_path, capsys):
    """``python -m sloshing column``: the reference first; a candidate without wave probes is named and left out;
    a reference without them, a non-PNG figure name or a wrong number of names is a one-line error (exit 2) that
    writes nothing."""
    from sloshing import cli

    ref, low = _write_column(tmp_path / "ref.nc", 1.0), _write_column(tmp_path / "low.nc", 0.6, solver="sph")
    bare = _write(tmp_path / "bare.nc", 100.0)
    blind = _write_column(tmp_path / "blind.nc", 1.0, solver="sph", column_m=np.nan)
    out = tmp_path / "c.png"
    assert cli.main(["column", ref, low, bare, blind, "--window", "1", "3", "--out", str(out)]) == 0
    assert ("left out (no wave probes, no gauge P1 or no column reading in the window): bare, blind"
            in capsys.readouterr().out)
    t = pd.read_csv(tmp_path / "c.csv")
    assert t[t.column_lo_m == 0.020].set_index("run").loc["low", "ratio"] == pytest.approx(0.6)
    for argv, msg in (([bare, ref], "the reference"), ([blind, ref], "no column reading in the window"),
                      ([ref, low, "--names", "a"], "--names"),
                      ([ref, low, "--out", str(tmp_path / "x.svg")], "PNG")):
        if "--out" not in argv:
            argv = [*argv, "--out", str(tmp_path / "bad.png")]
        with pytest.raises(SystemExit) as e:
            cli.main(["column", *argv, "--window", "1", "3"])
        assert e.value.code == 2 and msg in capsys.readouterr().err
    assert not (tmp_path / "bad.png").exists() and not (tmp_path / "bad.csv").exists()


def _write_interior(path, amps, solver="openfoam", res=0.003, dry=(), **attrs):
    """A run of the interior scene whose gauges P1, P2, P1_2mm, P1_4mm, P1_10mm read sines of amplitudes ``amps``;
    the gauges in ``dry`` read no pressure at all (total 0: minus their calm pressure)."""
    s = scene.load("p25-sway-1.08hz-6.52mm-interior")
    t = np.arange(0.0, 12.0 + 5e-4, 1e-3)
    p = np.stack([a * np.sin(2 * np.pi * F * t) for a in amps], axis=1)
    for k, g in enumerate(s.gauges):
        if g.name in dry:
            p[:, k] = -s.calm_pressure_pa(g.z_m, 1)
    ds = probes.make_dataset(t, p, s, solver=solver, solver_version="0", dim=2, phases=1, resolution_m=res,
                             n_elements=1, n_steps=1, wall_time_s=1.0, device="cpu", **attrs)
    probes.write(ds, path)
    return str(path)


def test_wall_profile_places_each_reading_where_its_solver_samples(tmp_path):
    """The wall profile (P1 and the interior points at its height): interFoam's P1 at the wall (0 mm), SPH's
    gauge_offset_h h in (1.5 x 2 mm = 3 mm), the points at 2, 4 and 10 mm from P1's wall (the 10 mm point is 8.9 mm
    from the nearer chamfer, which is not the distance drawn); each row carries the comparison table's numbers, a
    point that never reads wet is marked dry; a scene without interior points gives no rows, and both figures
    are written."""
    comp = {"name": "c", "reference": "ref", "candidates": ["sph", "plain"], "window_s": [2.0, 11.0]}
    runs = {"ref": {"scene": "p25-sway-1.08hz-6.52mm-interior"}, "sph": {"scene": "p25-sway-1.08hz-6.52mm-interior"},
            "plain": {"scene": SCENE}}
    paths = [_write_interior(tmp_path / "ref.nc", [300, 0, 290, 280, 250]),
             _write_interior(tmp_path / "sph.nc", [200, 0, 0, 210, 240], solver="sph", res=0.0016, dry=("P1_2mm",),
                             gauge_offset_h=1.5, smoothing_length_m=0.002),
             _write(tmp_path / "plain.nc", 100.0)]
    m = pd.concat([campaign.compare_pair(probes.open(p), probes.open(paths[0]), 2.0, 11.0, 1 / F).assign(run=n)
                   for n, p in zip(["ref", "sph"], paths[:2])])
    t = campaign.wall_profile_table(comp, m, paths)
    assert set(t["run"]) == {"ref", "sph"} and set(t["probe"]) == {"P1", "P1_2mm", "P1_4mm", "P1_10mm"}
    d = t.set_index(["run", "probe"])["distance_m"]
    assert d["ref", "P1"] == 0.0 and d["sph", "P1"] == pytest.approx(0.003)
    assert [d["ref", p] for p in ("P1_2mm", "P1_4mm", "P1_10mm")] == pytest.approx([0.002, 0.004, 0.010])
    assert scene.load("p25-sway-1.08hz-6.52mm-interior").wall_distance_m("P1_10mm") == pytest.approx(0.01 / 5 ** 0.5 * 2)
    row = t.set_index(["run", "probe"]).loc[("sph", "P1_4mm")]
    assert row["mean_peak_pa"] == pytest.approx(float(m[(m.run == "sph") & (m.probe == "P1_4mm")]["mean_peak_pa"].iloc[0]))
    assert bool(t.set_index(["run", "probe"]).loc[("sph", "P1_2mm"), "dry"])
    assert not t.set_index(["run", "probe"]).loc[("sph", "P1_4mm"), "dry"]
    assert campaign.has_interior_profile({"runs": runs}, comp)
    assert not campaign.has_interior_profile({"runs": runs}, {**comp, "reference": "plain"})
    assert plots.wall_profile(t, tmp_path / "w.png", reference="ref").stat().st_size > 0
    assert plots.wall_profile(t.iloc[0:0], tmp_path / "e.png").stat().st_size > 0


def test_compare_takes_a_stopped_run_only_when_asked_and_only_over_a_window_it_covers(tmp_path):
    """A run that stopped early (complete = 0, a recorded divergence) is refused by default; with allow_partial
    it is compared over a window it still covers (column complete = 0), and a window past its end is still
    refused in one line."""
    ref = _write(tmp_path / "ref.nc", 100.0)
    s = scene.load(SCENE)
    t = np.arange(0, 8.0 + 5e-4, 1e-3)
    p = np.stack([80 * np.sin(2 * np.pi * F * t)] * 3, axis=1)
    ds = probes.make_dataset(t, p, s, solver="sph", solver_version="0", dim=2, phases=1, resolution_m=0.004,
                             n_elements=1, n_steps=1, wall_time_s=1.0, device="cpu", complete=False)
    stopped = str(tmp_path / "stopped.nc")
    probes.write(ds, stopped)
    runs = {"ref": {"scene": SCENE, "solver": "openfoam"}, "stopped": {"scene": SCENE, "solver": "sph"}}
    comp = {"name": "c", "reference": "ref", "candidates": ["stopped"], "window_s": [2.0, 7.5]}
    with pytest.raises(probes.ProbeContractError, match="partial"):
        campaign.compare(comp, runs, [ref, stopped])
    df = campaign.compare(comp, runs, [ref, stopped], allow_partial=True).set_index(["run", "probe"])
    assert df.loc[("stopped", "P1"), "complete"] == 0 and df.loc[("ref", "P1"), "complete"] == 1
    assert df.loc[("stopped", "P1"), "mean_peak_pa"] == pytest.approx(80.0, rel=0.01)
    from sloshing.metrics import WindowError
    with pytest.raises(WindowError, match="stopped"):
        campaign.compare({**comp, "window_s": [2.0, 11.0]}, runs, [ref, stopped], allow_partial=True)


def test_wall_cli_writes_table_and_figure_and_refuses_bad_input(tmp_path, capsys):
    """``python -m sloshing wall``: the wall profile of any probe files of one scene with interior gauges; files of
    a scene without them, or of two scenes, are a one-line error (exit 2) that writes nothing."""
    from sloshing import cli

    ref = _write_interior(tmp_path / "ref.nc", [300, 0, 290, 280, 250])
    sph = _write_interior(tmp_path / "sph.nc", [200, 0, 0, 210, 240], solver="sph", res=0.0016, dry=("P1_2mm",),
                          gauge_offset_h=1.5, smoothing_length_m=0.002)
    plain = _write(tmp_path / "plain.nc", 100.0)
    out = tmp_path / "w.png"
    assert cli.main(["wall", ref, sph, "--window", "2", "11", "--out", str(out)]) == 0
    t = pd.read_csv(tmp_path / "w.csv").set_index(["run", "probe"])
    assert t.loc[("sph", "P1"), "distance_m"] == pytest.approx(0.003) and bool(t.loc[("sph", "P1_2mm"), "dry"])
    assert out.stat().st_size > 0
    for files, msg in (([plain, _write(tmp_path / "plain2.nc", 90.0)], "no interior gauges"),
                       ([ref, plain], "2 scenes")):
        bad = tmp_path / "bad.png"
        with pytest.raises(SystemExit) as e:
            cli.main(["wall", *files, "--window", "2", "11", "--out", str(bad)])
        assert e.value.code == 2 and msg in capsys.readouterr().err
        assert not bad.exists() and not bad.with_suffix(".csv").exists()


def test_spectrum_table_finds_a_ripple_and_its_amplitude(tmp_path):
    # a 1.08 Hz slosh of 100 Pa with a 100 Hz ripple of 7 Pa on it in one run, none in the other: the band's peak is
    # the ripple at its frequency and amplitude (7.5 s window: 100 Hz falls on a bin, 1/7.5 Hz apart, so the Hann
    # amplitude reads it to round-off; a whole number of slosh periods is not needed: its leakage at 100 Hz is
    # below 1e-3 Pa), and the band RMS is 7 / sqrt(2) (Parseval; the taper keeps the slosh out of the band)
    s = scene.load(SCENE)
    t = np.arange(0, 12.0 + 5e-4, 1e-3)
    slosh = 100.0 * np.sin(2 * np.pi * F * t)
    dss = {}
    for name, ripple in (("plain", 0.0), ("ripple", 7.0)):
        base = slosh + ripple * np.sin(2 * np.pi * 100.0 * t)
        dss[name] = probes.make_dataset(t, np.stack([base, 0.5 * base, 0.1 * base], axis=1), s, solver="sph",
                                        solver_version="0", dim=2, phases=1, resolution_m=0.004, n_elements=10,
                                        n_steps=10, wall_time_s=1.0, device="cpu", sound_speed_m_s=14.4)
    table, spec = campaign.spectrum_table(dss, 3.0, 10.4995, (20.0, 400.0))     # 7,500 samples
    r = table.set_index("run")
    assert r.loc["ripple", "peak_frequency_hz"] == pytest.approx(100.0, abs=1e-6)
    assert r.loc["ripple", "peak_amplitude_pa"] == pytest.approx(7.0, rel=1e-3)
    assert r.loc["ripple", "band_rms_pa"] == pytest.approx(7.0 / np.sqrt(2), rel=1e-2)
    assert r.loc["plain", "band_rms_pa"] < 0.05
    assert r.loc["ripple", "sound_speed_m_s"] == 14.4
    assert plots.spectra(spec, table, tmp_path / "s.png", reference="plain").stat().st_size > 0
    with pytest.raises(ValueError, match="no gauge"):
        campaign.spectrum_table(dss, 3.0, 10.5, (20.0, 400.0), probe="P9")


def test_spectrum_cli_and_non_uniform_samples(tmp_path, capsys):
    """``python -m sloshing spectrum``: table and figure of a reference sampled at uneven times (as interFoam writes)
    and a candidate with a 100 Hz ripple; the uneven file is interpolated onto a uniform grid first and still shows
    its own 100 Hz line where it has one; a band with lo >= hi is a one-line error (exit 2) that writes nothing."""
    from sloshing import cli

    s = scene.load(SCENE)
    rng = np.random.default_rng(1)
    t_u = np.cumsum(np.r_[0.0, rng.uniform(0.7e-3, 1.3e-3, 12000)])
    t_u = t_u[t_u <= 12.0]
    paths = []
    for name, t, ripple in (("uneven", t_u, 3.0), ("ripple", np.arange(0, 12.0 + 5e-4, 1e-3), 7.0)):
        base = 100.0 * np.sin(2 * np.pi * F * t) + ripple * np.sin(2 * np.pi * 100.0 * t)
        ds = probes.make_dataset(t, np.stack([base, 0.5 * base, 0.1 * base], axis=1), s, solver="sph",
                                 solver_version="0", dim=2, phases=1, resolution_m=0.004, n_elements=10, n_steps=10,
                                 wall_time_s=1.0, device="cpu")
        paths.append(str(tmp_path / f"{name}.nc"))
        probes.write(ds, paths[-1])
    out = tmp_path / "s.png"
    assert cli.main(["spectrum", *paths, "--window", "3", "10.5", "--out", str(out)]) == 0
    tab = pd.read_csv(tmp_path / "s.csv").set_index("run")
    # the uneven grid's bins are 1/T apart, T = 7.5 s: its line lies within one bin of 100 Hz; linear
    # interpolation between samples ~1 ms apart keeps most of a 100 Hz amplitude (it attenuates towards Nyquist)
    assert abs(tab.loc["uneven", "peak_frequency_hz"] - 100.0) <= 1.0 / 7.5
    assert 0.8 * 3.0 < tab.loc["uneven", "peak_amplitude_pa"] <= 3.0 * 1.01
    assert tab.loc["ripple", "peak_frequency_hz"] == pytest.approx(100.0, abs=1.0 / 7.5)
    assert out.exists() and "ripple: c0" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        cli.main(["spectrum", *paths, "--window", "3", "10.5", "--band", "300", "20", "--out", str(tmp_path / "b.png")])
    assert e.value.code == 2 and "band" in capsys.readouterr().err
    assert not (tmp_path / "b.png").exists() and not (tmp_path / "b.csv").exists()

"""The reference's grid-convergence error bar (issue #13 item 3) through the campaign, its CSVs, the
figure and the report, on synthetic probe files with known answers."""

import numpy as np
import pandas as pd
import pytest

from sloshing import campaign, plots, probes, report, scene

SCENE = "p25-sway-1.08hz-6.52mm"
F = 1.08
HS = (0.006, 0.004, 0.003)  # the quick campaign's interFoam series (ratios 1.5 and 1.33)
WINDOW = [3.0, 11.0]
AREA = 0.036  # n_elements = AREA / h^2 exactly (1000, 2250, 4000): Celik's h from cell counts is h itself


def _write(path, amp, offset=0.0, solver="openfoam", res=0.004, t_end=12.0, dt=1e-3):
    s = scene.load(SCENE)
    t = np.arange(0, t_end + dt / 2, dt)
    base = amp * np.sin(2 * np.pi * F * t)
    p = np.stack([base + offset, 0.5 * base + offset, 0.1 * base + offset], axis=1)
    ds = probes.make_dataset(t, p, s, solver=solver, solver_version="0", dim=2, phases=1, resolution_m=res,
                             n_elements=int(round(AREA / res ** 2)), n_steps=100, wall_time_s=10.0, device="cpu")
    probes.write(ds, path)
    return str(path)


def _campaign(tmp_path, amps, offsets, cand_amps):
    """Three interFoam runs (amps/offsets coarse to fine as HS), SPH candidates; the finest is the reference."""
    runs, paths = {}, {}
    for h, a, o in zip(HS, amps, offsets):
        n = f"of-{h * 1e3:.0f}mm"
        runs[n] = {"solver": "openfoam", "scene": SCENE, "dim": 2, "resolution_m": h}
        paths[n] = _write(tmp_path / n / "probes.nc", a, o, res=h)
    for k, (a, o) in enumerate(cand_amps):
        n = f"sph-{k}"
        runs[n] = {"solver": "sph", "scene": SCENE, "dim": 2, "resolution_m": 0.005}
        paths[n] = _write(tmp_path / n / "probes.nc", a, o, solver="sph", res=0.005, dt=7e-4)
    series = [f"of-{h * 1e3:.0f}mm" for h in HS]
    comp = {"name": "sway", "reference": series[-1], "candidates": [*series[:2], *[f"sph-{k}" for k in range(len(cand_amps))]],
            "window_s": WINDOW}
    camp = {"description": "synthetic", "runs": runs, "comparisons": [comp], "mesh_convergence": series}
    return camp, comp, paths, series


def _analyse(tmp_path, camp, comp, paths, series):
    """What the workflow does: the series' tables, the comparison with its bands, both through CSV files."""
    link = campaign.mesh_series_link(camp)
    assert link["comparison"] == "sway" and link["finest"] == series[-1] and link["window_s"] == WINDOW
    sp = [paths[n] for n in series]
    table = campaign.mesh_convergence(sp, series, window_s=link["window_s"])
    campaign.mesh_convergence_gci(sp, series, window_s=link["window_s"], comparison="sway").to_csv(tmp_path / "gci.csv", index=False)
    assert campaign.no_band_reason(camp, comp) is None
    m = campaign.compare(comp, camp["runs"], [paths[n] for n in [comp["reference"], *comp["candidates"]]],
                         gci_table=str(tmp_path / "gci.csv"))
    m.to_csv(tmp_path / "m.csv", index=False)
    return table, pd.read_csv(tmp_path / "gci.csv"), pd.read_csv(tmp_path / "m.csv")


def _row(df, run, probe="P1"):
    return df[(df.run == run) & (df.probe == probe)].iloc[0]


def test_converging_series_gives_the_band_and_the_verdicts(tmp_path):
    """p(t) = (100 + C h^2) sin(2 pi f t) + 5 + D h^2: order 2 exactly at every gauge, the Richardson limit is
    the h -> 0 run, and GCI_fine = 1.25 |phi1 - phi_ext| (Celik eq. 6 with the exact order). A candidate equal to
    the limit lies inside (at -1/1.25 GCI); one at phi1 + 2 GCI lies outside."""
    c, d = 2e5, 1e5
    amps = [100 + c * h ** 2 for h in HS]
    offs = [5 + d * h ** 2 for h in HS]
    h1 = HS[-1]
    far = (100 + c * h1 ** 2 + 2 * 1.25 * c * h1 ** 2, 5 + d * h1 ** 2 + 2 * 1.25 * d * h1 ** 2)
    camp, comp, paths, series = _campaign(tmp_path, amps, offs, [(100.0, 5.0), far])
    _, g, m = _analyse(tmp_path, camp, comp, paths, series)
    assert (g.status == "ok").all(), g.message.tolist()
    assert np.allclose(g.p, 2.0, rtol=1e-6)
    assert np.allclose(g.r21, 4 / 3) and np.allclose(g.r32, 1.5)
    assert list(g[["run1", "run2", "run3"]].iloc[0]) == series[::-1]
    assert np.allclose(g.gci_fine_pa, 1.25 * np.abs(g.phi1_pa - g.phi_ext_pa), rtol=1e-6)
    assert np.allclose(g.band_hi_pa - g.band_lo_pa, 2 * g.gci_fine_pa)
    ref = _row(m, series[-1])
    p1 = g[(g.probe == "P1") & (g.quantity == "mean_peak")].iloc[0]
    assert ref.mean_peak_pa == pytest.approx(p1.phi1_pa, rel=1e-12) and ref.ref_mean_peak_gci_pa == pytest.approx(p1.gci_fine_pa)
    assert ref.mean_peak_vs_ref_band == "reference"
    for probe in ("P1", "P2", "P3"):
        near, out = _row(m, "sph-0", probe), _row(m, "sph-1", probe)
        for q in ("mean", "mean_peak"):
            assert near[f"{q}_vs_ref_band"] == "inside"
            # the candidate is the exact limit: (phi_ext - phi1) / GCI = -1/1.25 to the sampling of the peaks
            assert near[f"{q}_dev_over_ref_u"] == pytest.approx(-0.8, abs=0.02)
            assert out[f"{q}_vs_ref_band"] == "outside"
            assert out[f"{q}_dev_over_ref_u"] == pytest.approx(2.0, abs=0.05)
    # the coarser interFoam meshes are candidates too: 6 mm is outside the finest mesh's band here
    assert _row(m, series[0]).mean_peak_vs_ref_band == "outside"


def test_oscillatory_series_gets_the_half_range_band_in_the_csv_and_the_report(tmp_path):
    """Mean peak 95, 110, 100 Pa of amplitude coarse to fine (P1): the change reverses sign -> no order, no GCI;
    the band is then half the oscillation's range, U = (max - min)/2 (Stern, Wilson, Coleman & Paterson 2001,
    J. Fluids Eng. 123, 793, oscillatory convergence), centred on the finest run. Mean peak = amplitude +
    offset to the 1e-3 sampling of a 1 kHz sine: P1 phi = 103.6, 116.6, 105.9 Pa -> U = 6.5 Pa; a candidate
    at 105 Pa is inside, one at 135 Pa outside."""
    amps = [95.0, 110.0, 100.0]
    offs = [5 + 1e5 * h ** 2 for h in HS]  # the mean still converges monotonically
    camp, comp, paths, series = _campaign(tmp_path, amps, offs, [(100.0, 5.0), (130.0, 5.0)])
    table, g, m = _analyse(tmp_path, camp, comp, paths, series)
    peak = g[(g.quantity == "mean_peak") & g.probe.isin(["P1", "P2"])]
    assert (peak.status == "oscillatory").all() and peak.gci_fine_pa.isna().all()
    assert (peak.u_method == "oscillation half-range").all()
    assert peak.message.str.contains("oscillatory convergence").all() and peak.message.str.contains("Stern").all()
    p1 = peak[peak.probe == "P1"].iloc[0]
    assert p1.u_pa == pytest.approx(0.5 * ((110 + 5 + 1e5 * HS[1] ** 2) - (95 + 5 + 1e5 * HS[0] ** 2)), abs=0.05)
    assert p1.band_lo_pa == pytest.approx(p1.phi1_pa - p1.u_pa) and p1.band_hi_pa == pytest.approx(p1.phi1_pa + p1.u_pa)
    # P3 = 0.1 x amplitude + offset: 18.1, 17.6, 15.9 Pa, monotone but of apparent order far above 2 x 2: no band
    p3 = g[(g.quantity == "mean_peak") & (g.probe == "P3")].iloc[0]
    assert p3.status == "order out of range" and np.isnan(p3.gci_fine_pa) and np.isnan(p3.u_pa) and p3.gci_conservative_pa > 0
    assert _row(m, "sph-0", "P3").mean_peak_vs_ref_band == "no band (order out of range)"
    assert (g[g.quantity == "mean"].status == "ok").all() and (g[g.quantity == "mean"].u_method == "GCI_fine").all()
    near, far = _row(m, "sph-0"), _row(m, "sph-1")
    assert near.mean_peak_vs_ref_band == "inside" and far.mean_peak_vs_ref_band == "outside"
    assert near.ref_mean_peak_u_method == "oscillation half-range" and np.isnan(near.ref_mean_peak_gci_pa)
    assert near.ref_mean_peak_u_pa == pytest.approx(p1.u_pa, rel=1e-12)
    assert far.mean_peak_dev_over_ref_u == pytest.approx((135.0 - p1.phi1_pa) / p1.u_pa, abs=0.02)
    assert near.mean_vs_ref_band in ("inside", "outside")
    plots.mesh_convergence(table, tmp_path / "conv.png", gci=g, metrics=m)
    html = _report(tmp_path, camp, comp, paths, m, table, g)
    ref = _row(m, series[-1])
    assert (f"{report._fmt(ref.mean_peak_pa)} ± {report._fmt(ref.ref_mean_peak_u_pa)} Pa (U, oscillation half-range)"
            in html)
    assert "no error bar</b>: apparent order" in html  # P3's mean peak
    assert f"{report._fmt(ref.mean_pa)} ± {report._fmt(ref.ref_mean_gci_pa)}" in html
    assert '<span class="fail">outside</span>' in html and '<span class="pass">inside</span>' in html


def _report(tmp_path, camp, comp, paths, m, table, g):
    sve = campaign.speed_vs_error([m])
    sve.to_csv(tmp_path / "sve.csv", index=False)
    plots.speed_vs_error(sve, tmp_path / "sve.png")
    plots.pressure_overlay({n: probes.open(paths[n]) for n in [comp["reference"], *comp["candidates"]]},
                           tmp_path / "p.png", tuple(comp["window_s"]), comp["reference"])
    plots.section(scene.load(SCENE), tmp_path / "s.png")
    table.to_csv(tmp_path / "conv.csv", index=False)
    if not (tmp_path / "conv.png").exists():
        plots.mesh_convergence(table, tmp_path / "conv.png", gci=g, metrics=m)
    out = report.build("test", camp, [str(tmp_path / "m.csv")], [str(tmp_path / "p.png")], [str(tmp_path / "s.png")],
                       str(tmp_path / "sve.csv"), str(tmp_path / "sve.png"),
                       [{"name": "mesh", "table": str(tmp_path / "conv.csv"), "gci": str(tmp_path / "gci.csv"),
                         "figure": str(tmp_path / "conv.png")}], list(paths.values()), tmp_path / "r.html")
    return out.read_text()


def test_report_shows_the_bar_and_each_candidates_verdict(tmp_path):
    c, d = 2e5, 1e5
    h1 = HS[-1]
    far = (100 + 3.5 * c * h1 ** 2, 5 + 3.5 * d * h1 ** 2)
    camp, comp, paths, series = _campaign(tmp_path, [100 + c * h ** 2 for h in HS], [5 + d * h ** 2 for h in HS],
                                          [(100.0, 5.0), far])
    table, g, m = _analyse(tmp_path, camp, comp, paths, series)
    html = _report(tmp_path, camp, comp, paths, m, table, g)
    ref = _row(m, series[-1])
    for q in ("mean", "mean_peak"):
        assert f"{report._fmt(ref[f'{q}_pa'])} ± {report._fmt(ref[f'ref_{q}_gci_pa'])}" in html  # table and list
    assert html.count('<span class="pass">inside</span>') == (m.role.eq("candidate") & m.mean_vs_ref_band.eq("inside")).sum() \
        + (m.mean_peak_vs_ref_band == "inside").sum()
    assert html.count('<span class="pass">inside</span>') >= 6  # sph-0: 3 gauges x 2 quantities
    assert html.count('<span class="fail">outside</span>') >= 6  # sph-1 (and the coarse meshes)
    near = _row(m, "sph-0")
    assert f'<span class="pass">inside</span> ({near.mean_peak_dev_over_ref_u:+.2f} U)' in html
    p1 = g[(g.probe == "P1") & (g.quantity == "mean")].iloc[0]
    assert report._fmt(p1.phi_ext_pa) in html and "Grid-convergence index of the finest mesh" in html
    assert html.count("data:image/png;base64") == 4  # section, overlay, speed-vs-error, mesh convergence


def test_no_band_is_said_and_why(tmp_path):
    camp, comp, paths, series = _campaign(tmp_path, [101.0, 100.5, 100.2], [5.0, 5.0, 5.0], [(100.0, 5.0)])
    other = dict(comp, name="coarse", reference=series[0], candidates=["sph-0"])
    assert "not the finest run" in campaign.no_band_reason(camp, other)
    assert "is in none of the campaign's mesh series" in campaign.no_band_reason(camp, dict(other, reference="sph-0", candidates=[]))
    assert "has no mesh series" in campaign.no_band_reason({**camp, "mesh_convergence": []}, comp)
    second = dict(comp, name="second", window_s=[4.0, 11.0])
    assert "comparison sway's window [3, 11] s" in campaign.no_band_reason(dict(camp, comparisons=[comp, second]), second)
    assert campaign.no_band_reason(dict(camp, comparisons=[comp, dict(comp, name="same-window")]), dict(comp, name="same-window")) is None
    why = campaign.no_band_reason(camp, other)
    m = campaign.compare(other, camp["runs"], [paths[series[0]], paths["sph-0"]], no_band=why)
    assert (m.mean_vs_ref_band[m.role == "candidate"] == "no band").all()
    assert (m.ref_mean_band_note == why).all() and m.ref_mean_gci_pa.isna().all()
    text = report.band_statements(m)
    assert "No grid-convergence error bar on the reference: reference of-6mm is not the finest run" in text
    assert "± GCI" not in " ".join(report.comparison_table(m).columns)  # no band columns without a band


def test_a_gci_table_of_another_window_is_refused(tmp_path):
    camp, comp, paths, series = _campaign(tmp_path, [101.0, 100.5, 100.2], [5.0, 5.0, 5.0], [(100.0, 5.0)])
    sp = [paths[n] for n in series]
    g = campaign.mesh_convergence_gci(sp, series, window_s=[4.0, 11.0])
    args = (comp, camp["runs"], [paths[n] for n in [comp["reference"], *comp["candidates"]]])
    with pytest.raises(ValueError, match=r"GCI table is over \[4, 11\] s, the comparison over \[3, 11\] s"):
        campaign.compare(*args, gci_table=g)
    g = campaign.mesh_convergence_gci(sp, series, window_s=WINDOW)
    g.loc[0, "phi1_pa"] += 1.0  # a table from another file
    with pytest.raises(ValueError, match="not the reference's"):
        campaign.compare(*args, gci_table=g)
    with pytest.raises(ValueError, match=r"window \[3, 20\] s asked for"):
        campaign.mesh_convergence(sp, series, window_s=[3.0, 20.0])


def test_two_grid_series_says_not_enough_grids(tmp_path):
    camp, comp, paths, series = _campaign(tmp_path, [101.0, 100.5, 100.2], [5.0, 5.0, 5.0], [])
    g = campaign.mesh_convergence_gci([paths[n] for n in series[1:]], series[1:], window_s=WINDOW)
    assert (g.status == "not enough grids").all() and g.gci_fine_pa.isna().all()
    assert g.message.str.contains("the series has 2 run").all()


def test_a_window_shorter_than_a_period_has_no_mean_peak_gci(tmp_path):
    camp, comp, paths, series = _campaign(tmp_path, [101.0, 100.5, 100.2], [5.0, 5.0, 5.0], [])
    g = campaign.mesh_convergence_gci([paths[n] for n in series], series, window_s=[3.0, 3.5])  # period 0.926 s
    peak = g[g.quantity == "mean_peak"]
    assert len(peak) == 3 and (peak.status == "not enough cycles").all() and peak.gci_fine_pa.isna().all()
    assert (g[g.quantity == "mean"].phi1_pa.notna()).all()


def _prefixed(tmp_path, prefix, amps, offsets, cand_amps):
    camp, comp, paths, series = _campaign(tmp_path / prefix, amps, offsets, cand_amps)
    ren = {n: f"{prefix}-{n}" for n in camp["runs"]}
    comp = dict(comp, name=f"{prefix}-sway", reference=ren[comp["reference"]], candidates=[ren[c] for c in comp["candidates"]])
    return ({ren[n]: s for n, s in camp["runs"].items()}, comp, {ren[n]: p for n, p in paths.items()}, [ren[n] for n in series])


def test_each_reference_gets_the_gci_of_its_own_series(tmp_path):
    """Two comparisons, each with its own mesh series (config {name: [runs]}): series A converges at order 2
    (band, verdicts), series B oscillates in the mean peak (no band, stated). Each comparison's metrics carry
    its own series' band, and the page draws each reference with its own bar."""
    c, d = 2e5, 1e5
    ra, ca, pa, sa = _prefixed(tmp_path, "A", [100 + c * h ** 2 for h in HS], [5 + d * h ** 2 for h in HS], [(100.0, 5.0)])
    rb, cb, pb, sb = _prefixed(tmp_path, "B", [95.0, 110.0, 100.0], [5 + 4 * d * h ** 2 for h in HS], [(100.0, 5.0)])
    camp = {"description": "two series", "runs": {**ra, **rb}, "comparisons": [ca, cb],
            "mesh_convergence": {"sa": sa, "sb": sb}}
    assert campaign.check_mesh_series("t", camp) == {"sa": sa, "sb": sb}
    with pytest.raises(ValueError, match="has 2 mesh series"):
        campaign.mesh_series_link(camp)
    assert campaign.band_series(camp, ca) == ("sa", None) and campaign.band_series(camp, cb) == ("sb", None)
    assert campaign.gci_files("t", camp, cb) == ["results/t/mesh_convergence/sb/gci.csv"]
    assert len(campaign.gci_files("t", camp)) == 2
    paths = {**pa, **pb}
    series, metrics_paths = [], []
    for sname, comp in (("sa", ca), ("sb", cb)):
        link = campaign.mesh_series_link(camp, sname)
        assert link["comparison"] == comp["name"] and link["finest"] == comp["reference"]
        names = camp["mesh_convergence"][sname]
        sp = [paths[n] for n in names]
        files = {k: str(tmp_path / f"{sname}-{k}.{'png' if k == 'figure' else 'csv'}") for k in ("table", "gci", "figure")}
        table = campaign.mesh_convergence(sp, names, window_s=link["window_s"])
        table.to_csv(files["table"], index=False)
        g = campaign.mesh_convergence_gci(sp, names, window_s=link["window_s"], comparison=comp["name"])
        g.to_csv(files["gci"], index=False)
        m = campaign.compare(comp, camp["runs"], [paths[n] for n in [comp["reference"], *comp["candidates"]]],
                             gci_table=files["gci"])
        mp = tmp_path / f"{comp['name']}.csv"
        m.to_csv(mp, index=False)
        metrics_paths.append(str(mp))
        plots.mesh_convergence(table, files["figure"], gci=g, metrics=m)
        series.append({"name": sname, **files})
    ma, mb = (pd.read_csv(p) for p in metrics_paths)
    # A: order 2 exactly, the candidate at the Richardson limit is inside (Celik eq. 6: |dev| = 1/1.25 GCI)
    assert _row(ma, "A-sph-0").mean_peak_vs_ref_band == "inside"
    assert _row(ma, "A-sph-0").mean_peak_dev_over_ref_u == pytest.approx(-1 / 1.25, rel=1e-3)
    # B: oscillatory mean peak at P1, banded by B's own half-range (Stern et al. 2001); its mean's band is B's
    # own GCI, not A's
    b0, gbp = _row(mb, "B-sph-0"), pd.read_csv(series[1]["gci"]).query("probe == 'P1' and quantity == 'mean_peak'").iloc[0]
    assert gbp.status == "oscillatory" and b0.ref_mean_peak_u_method == "oscillation half-range"
    assert b0.ref_mean_peak_u_pa == pytest.approx(0.5 * (max(gbp.phi1_pa, gbp.phi2_pa, gbp.phi3_pa)
                                                         - min(gbp.phi1_pa, gbp.phi2_pa, gbp.phi3_pa)), rel=1e-12)
    assert b0.mean_peak_vs_ref_band == ("inside" if abs(b0.mean_peak_pa - gbp.phi1_pa) <= b0.ref_mean_peak_u_pa else "outside")
    gb, ga = (pd.read_csv(f["gci"]).query("probe == 'P1' and quantity == 'mean'").iloc[0] for f in series[::-1])
    assert _row(mb, sb[-1]).ref_mean_gci_pa == pytest.approx(gb.gci_fine_pa, rel=1e-12)
    assert _row(ma, sa[-1]).ref_mean_gci_pa == pytest.approx(ga.gci_fine_pa, rel=1e-12)
    assert abs(gb.gci_fine_pa - ga.gci_fine_pa) > 0.1 * ga.gci_fine_pa
    for m, comp in ((ma, ca), (mb, cb)):
        plots.pressure_overlay({n: probes.open(paths[n]) for n in [comp["reference"], *comp["candidates"]]},
                               tmp_path / f"{comp['name']}-p.png", tuple(comp["window_s"]), comp["reference"])
    plots.section(scene.load(SCENE), tmp_path / "s.png")
    sve = campaign.speed_vs_error([ma, mb])
    sve.to_csv(tmp_path / "sve.csv", index=False)
    plots.speed_vs_error(sve, tmp_path / "sve.png")
    out = report.build("t", camp, metrics_paths, [str(tmp_path / f"{c_['name']}-p.png") for c_ in (ca, cb)],
                       [str(tmp_path / "s.png")] * 2, str(tmp_path / "sve.csv"), str(tmp_path / "sve.png"),
                       series, list(paths.values()), tmp_path / "r.html")
    html = out.read_text()
    for sname in ("sa", "sb"):
        assert f"The reference's error bar: mesh series <code>{sname}</code>" in html
        assert f"Mesh series <code>{sname}</code>" in html
    assert html.index("mesh series <code>sa</code>") < html.index("Comparison: B-sway") < html.index("mesh series <code>sb</code>")
    assert html.count("data:image/png;base64") == 2 * 3 + 1  # per comparison section, overlay, bar; speed


def test_regrade_gives_a_kept_table_the_grading_of_today(tmp_path):
    """A GCI table written before the oscillatory band existed (no u_pa / u_method, empty band) graded again from
    its own h and phi (sloshing.campaign.regrade_gci, `python -m sloshing gci`) equals today's table of the same
    runs: the oscillatory rows gain U = (max - min)/2, the GCI rows keep GCI_fine."""
    from sloshing import cli

    amps = [95.0, 110.0, 100.0]
    offs = [5 + 1e5 * h ** 2 for h in HS]
    camp, comp, paths, series = _campaign(tmp_path, amps, offs, [])
    _, g, _ = _analyse(tmp_path, camp, comp, paths, series)
    old = g.drop(columns=["u_pa", "u_method"])
    osc = old.status == "oscillatory"
    old.loc[osc, ["band_lo_pa", "band_hi_pa"]] = np.nan
    old.loc[osc, "message"] = old.loc[osc, "message"].str.replace(r"; oscillation bound.*", "", regex=True)
    old.to_csv(tmp_path / "old.csv", index=False)
    assert cli.main(["gci", str(tmp_path / "old.csv"), "--out", str(tmp_path / "new.csv")]) == 0
    new = pd.read_csv(tmp_path / "new.csv")
    assert list(new.columns) == list(g.columns)
    pd.testing.assert_frame_equal(new, g, check_dtype=False, rtol=1e-12)
    with pytest.raises(ValueError, match="lacks column"):
        campaign.regrade_gci(old.drop(columns=["phi2_pa"]))

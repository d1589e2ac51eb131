"""Speed against error (issue #14 item 2): the Pareto front, the table from comparison tables, the figure."""

import numpy as np
import pandas as pd
import pytest

from sloshing import campaign, plots, probes, scene, speed_error

SCENE = "p25-sway-1.08hz-6.52mm"
F = 1.08


def test_pareto_front_known_answer():
    # wall (s), error: a (cheap, bad), b (dominated by a: slower and worse), c, d (front), e (dominated by d),
    # f equals d exactly (both stay), g has a NaN error (never on the front, dominates nothing)
    cost = [1.0, 2.0, 3.0, 10.0, 12.0, 10.0, 0.5]
    err = [50.0, 60.0, 20.0, 5.0, 5.0, 5.0, np.nan]
    assert list(speed_error.pareto_front(cost, err)) == [True, False, True, True, False, True, False]
    # a single point is its own front; a point equal in cost but better in error dominates
    assert list(speed_error.pareto_front([1.0], [1.0])) == [True]
    assert list(speed_error.pareto_front([1.0, 1.0], [2.0, 1.0])) == [False, True]
    with pytest.raises(ValueError, match="1-D of one length"):
        speed_error.pareto_front([1.0, 2.0], [1.0])


def test_pareto_front_matches_brute_force_on_random_points():
    rng = np.random.default_rng(3)
    for _ in range(20):
        c, e = rng.integers(0, 6, 15).astype(float), rng.integers(0, 6, 15).astype(float)
        got = speed_error.pareto_front(c, e)
        want = [not any((c[j] <= c[i] and e[j] <= e[i]) and (c[j] < c[i] or e[j] < e[i]) for j in range(15))
                for i in range(15)]
        assert list(got) == want


def _write(path, amp, solver, wall, device, offset=0.0, res=0.004, dt=1e-3, t_end=12.0):
    s = scene.load(SCENE)
    t = np.arange(0, t_end + dt / 2, dt)
    base = amp * np.sin(2 * np.pi * F * t) + offset
    p = np.stack([base, 0.5 * base, 0.1 * base], axis=1)
    ds = probes.make_dataset(t, p, s, solver=solver, solver_version="0", dim=2, phases=1, resolution_m=res,
                             n_elements=int(round(0.036 / res ** 2)), n_steps=100, wall_time_s=wall, device=device)
    probes.write(ds, path)
    return str(path)


def _campaign_table(tmp_path):
    """Reference interFoam (100 Pa sine) and candidates whose errors are known in closed form."""
    runs = {"ref": ("openfoam", 100.0, 0.0, 500.0, "cpu: 2 cores"),
            "of-coarse": ("openfoam", 100.0, 4.0, 60.0, "cpu: 2 cores"),   # offset 4 Pa: RMSE 4, peak +4
            "sph-fast": ("sph-warp", 80.0, 0.0, 20.0, "cuda:0"),            # 80 % amplitude: peak -20
            "sph-slow": ("sph-warp", 90.0, 0.0, 200.0, "cuda:0"),           # peak -10, slower than of-coarse
            "sph-bad": ("sph-warp", 50.0, 0.0, 300.0, "cuda:0")}            # dominated: slow and bad
    paths = [_write(tmp_path / f"{n}.nc", a, s, w, d, offset=o) for n, (s, a, o, w, d) in runs.items()]
    comp = {"name": "sway", "reference": "ref", "candidates": [n for n in runs if n != "ref"], "window_s": [2.0, 11.0]}
    spec = {n: {"scene": SCENE, "solver": "openfoam" if v[0] == "openfoam" else "sph"} for n, v in runs.items()}
    return campaign.compare(comp, spec, paths)


def test_table_errors_band_and_front_from_comparison_tables(tmp_path):
    df = _campaign_table(tmp_path)
    gci = pd.DataFrame({"probe": ["P1", "P1", "P2", "P2"], "quantity": ["mean", "mean_peak"] * 2,
                        "gci_fine_pa": [1.0, 5.0, 0.5, 2.5]})
    tab = speed_error.table([df], gci_tables={"sway": gci})
    assert set(tab.probe) == {"P1", "P2"} and len(tab) == 10
    p1 = tab[tab.probe == "P1"].set_index("run")
    # mean peak of 9 sampled cycles of a 1 kHz sine: the true peak to 1e-3 (sloshing.metrics tests)
    assert p1.loc["of-coarse", "mean_peak_error_pa"] == pytest.approx(4.0, abs=0.2)
    assert p1.loc["sph-fast", "mean_peak_error_pa"] == pytest.approx(-20.0, abs=0.2)
    assert p1.loc["sph-fast", "mean_peak_rel_error"] == pytest.approx(-0.2, abs=2e-3)
    assert p1.loc["of-coarse", "rmse_pa"] == pytest.approx(4.0, rel=1e-6)  # a constant offset's RMSE is the offset
    assert p1.loc["ref", "rmse_pa"] == 0 and p1.loc["ref", "mean_peak_error_pa"] == 0
    assert p1.loc["sph-fast", "device_kind"] == "GPU" and p1.loc["ref", "device_kind"] == "CPU"
    assert p1.loc["of-coarse", "ref_mean_peak_u_pa"] == 5.0
    assert p1.loc["of-coarse", "mean_peak_within_ref_u"] == True and p1.loc["sph-slow", "mean_peak_within_ref_u"] == False  # noqa: E712
    # fronts: RMSE 4 at 60 s (of-coarse), sph-fast 20 s cheapest; sph-slow (200 s, worse than of-coarse) and
    # sph-bad are dominated; the reference takes no part
    front = p1[p1.pareto_rmse_pa].index
    assert set(front) == {"sph-fast", "of-coarse"}
    assert set(p1[p1.pareto_mean_peak_abs_error_pa].index) == {"sph-fast", "of-coarse"}
    # without a GCI table: the comparison table's band column (NaN here: compare had none)
    assert speed_error.table([df])["ref_mean_peak_u_pa"].isna().all()


def test_table_refuses_tables_it_cannot_use(tmp_path):
    df = _campaign_table(tmp_path)
    with pytest.raises(ValueError, match="lack column"):
        speed_error.table([df.drop(columns=["wall_time_s"])])
    with pytest.raises(ValueError, match="5 reference runs, needs one"):
        speed_error.table([df.assign(role="reference")])
    with pytest.raises(ValueError, match="GCI table of 'sway' lacks column 'gci_fine_pa'"):
        speed_error.table([df], gci_tables={"sway": pd.DataFrame({"probe": ["P1"], "quantity": ["mean_peak"]})})


def test_figure_is_written_from_the_table(tmp_path):
    df = _campaign_table(tmp_path)
    gci = pd.DataFrame({"probe": ["P1", "P2"], "quantity": ["mean_peak"] * 2, "gci_fine_pa": [5.0, 2.5]})
    tab = speed_error.table([df], gci_tables={"sway": gci})
    out = plots.speed_vs_error(tab, tmp_path / "sve.png")
    assert out.is_file() and out.stat().st_size > 10_000
    # the older table (campaign.speed_vs_error: candidates, no reference mean peak) still draws
    plots.speed_vs_error(campaign.speed_vs_error([df]), tmp_path / "old.png")
    plots.speed_vs_error(tab.iloc[0:0], tmp_path / "empty.png")


def test_pressure_overlay_adds_elevation_panels_for_files_that_carry_it(tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    s = scene.load(SCENE)
    t = np.arange(0.0, 4.0, 1e-2)
    kw = dict(solver_version="0", dim=2, phases=1, resolution_m=1e-3, n_elements=1, n_steps=1, wall_time_s=1.0, device="cpu")
    e = np.stack([0.01 * np.sin(t), -0.01 * np.sin(t)], axis=1)
    e[50:60, 0] = np.nan
    with_e = probes.make_dataset(t, np.zeros((t.size, 3)), s, elevation=e, solver="sph-warp", **kw)
    without = probes.make_dataset(t, np.zeros((t.size, 3)), s, solver="interFoam", **kw)
    saved = {}
    real_save = plots._save
    monkeypatch.setattr(plots, "_save", lambda fig, path: saved.setdefault("axes", fig.get_axes()) and real_save(fig, path))
    assert plots.pressure_overlay({"ref": without, "c": with_e}, tmp_path / "p.png", (1.0, 3.0), "ref").is_file()
    labels = [ax.get_ylabel() for ax in saved["axes"]]
    assert labels[:3] == ["P1 (Pa)", "P2 (Pa)", "P3 (Pa)"] and labels[3].startswith("W1 elevation (mm)") and "x = -140 mm" in labels[3]
    assert len(saved["axes"][3].get_lines()) == 1  # only the file with elevation is drawn there
    np.testing.assert_allclose(saved["axes"][4].get_lines()[0].get_ydata(), -10.0 * np.sin(t))  # mm
    plt.close("all")


def test_lag_columns_are_carried_drawn_and_given_a_front(tmp_path):
    """Once the comparison tables carry lag_s / lag_corrected_rmse_pa (metrics.lag_table), the table keeps them,
    flags their Pareto front and the figure gains a panel per gauge."""
    df = _campaign_table(tmp_path).drop(columns=["lag_s", "lag_corrected_rmse_pa"], errors="ignore")
    lagged = df.assign(lag_s=0.01, lag_corrected_rmse_pa=np.where(df.run == "sph-slow", 1.0, 8.0))
    tab = speed_error.table([lagged])
    p1 = tab[tab.probe == "P1"].set_index("run")
    assert p1.loc["ref", "lag_corrected_rmse_pa"] == 0 and p1.loc["sph-fast", "lag_s"] == 0.01
    # lag-corrected: sph-fast (20 s, 8) and sph-slow (200 s, 1) on the front, of-coarse (60 s, 8) dominated
    assert set(p1[p1.pareto_lag_corrected_rmse_pa].index) == {"sph-fast", "sph-slow"}
    assert "pareto_lag_corrected_rmse_pa" not in speed_error.table([df]).columns
    assert plots.speed_vs_error(tab, tmp_path / "lag.png").is_file()


def test_a_batched_run_keeps_its_shared_wall_time_but_leaves_the_front(tmp_path):
    """sph.batch writes the batch's elapsed time into each run's wall_time_s (attribute batch_runs = N): not that
    run's own cost. The table carries batch_runs and keeps such runs out of the Pareto front."""
    df = _campaign_table(tmp_path)
    assert (df["batch_runs"] == 1).all()                       # the files carry no batch_runs: one run each
    batched = df.assign(batch_runs=np.where(df.run == "sph-fast", 10, 1))
    p1 = speed_error.table([batched]).query("probe == 'P1'").set_index("run")
    assert p1.loc["sph-fast", "batch_runs"] == 10 and p1.loc["sph-fast", "wall_time_s"] == 20.0
    # without sph-fast (20 s, peak -20): of-coarse (60 s, RMSE 4) is the front alone
    assert set(p1[p1.pareto_rmse_pa].index) == {"of-coarse"}
    assert plots.speed_vs_error(speed_error.table([batched]), tmp_path / "b.png").is_file()

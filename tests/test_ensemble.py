"""sloshing.ensemble: the scatter of one case over runs that differ in nothing physical, on synthetic probe
files with known answers."""

import math

import numpy as np
import pandas as pd
import pytest

from sloshing import cli, ensemble, probes, scene

SCENE = "p25-sway-1.08hz-6.52mm"
F = 1.08


def _write(path, amp, res=0.004, t_end=12.0, dt=1e-3):
    s = scene.load(SCENE)
    t = np.arange(0, t_end + dt / 2, dt)
    base = amp * np.sin(2 * np.pi * F * t)
    p = np.stack([base + 5.0, 0.5 * base, 0.1 * base], axis=1)
    ds = probes.make_dataset(t, p, s, solver="openfoam", solver_version="0", dim=2, phases=2, resolution_m=res,
                             n_elements=int(round(0.036 / res ** 2)), n_steps=100, wall_time_s=10.0, device="cpu")
    probes.write(ds, path)
    return str(path)


def test_statistics_of_four_members(tmp_path):
    """Amplitudes 100, 104, 96, 100 Pa (P1 offset 5 Pa): mean peak = amplitude + 5 to the 1 kHz sampling of the
    peaks (1e-3 relative); so at P1 mean 105, s = sqrt(32/3) = 3.266, half-range 4 Pa; the mean over whole cycles
    is the offset for every member (s = 0); member 2's RMSE against member 1 is 4/sqrt(2) Pa."""
    files = [_write(tmp_path / f"m{k}.nc", a) for k, a in enumerate((100.0, 104.0, 96.0, 100.0))]
    period = 1 / F
    t0 = 3.0
    tab = ensemble.table([probes.open(f) for f in files], ["a", "b", "c", "d"], t0, t0 + 9 * period, period)
    p1 = tab[tab.probe == "P1"].set_index("quantity")
    assert p1.loc["mean_peak", "n_members"] == 4
    assert p1.loc["mean_peak", "mean_pa"] == pytest.approx(105.0, rel=1e-3)
    assert p1.loc["mean_peak", "std_pa"] == pytest.approx(math.sqrt(32 / 3), rel=2e-2)
    assert p1.loc["mean_peak", "half_range_pa"] == pytest.approx(4.0, rel=2e-2)
    # the window's sample mean of a sine is 0 to ~amplitude / samples per window (8,334): 0.012 Pa
    assert p1.loc["mean", "mean_pa"] == pytest.approx(5.0, abs=0.02) and p1.loc["mean", "std_pa"] < 2e-3
    r = tab[(tab.probe == "P1") & (tab.quantity == "rmse_to_first")].set_index("members")["mean_pa"]
    assert r["a"] == 0.0 and r["b"] == pytest.approx(4 / math.sqrt(2), rel=1e-3)
    member = tab[(tab.probe == "P1") & (tab.quantity == "rmse_to_first")].iloc[1]
    assert member.n_steps == 100 and member.wall_time_s == 10.0 and np.isnan(member.motion_table_dt_s)
    p2 = tab[(tab.probe == "P2") & (tab.quantity == "mean_peak")].iloc[0]
    assert p2.half_range_pa == pytest.approx(2.0, rel=2e-2)


def test_refuses_what_is_not_one_case(tmp_path):
    a, b = _write(tmp_path / "a.nc", 100.0), _write(tmp_path / "b.nc", 100.0, res=0.003)
    with pytest.raises(ValueError, match="differ in resolution_m"):
        ensemble.table([probes.open(a), probes.open(b)], ["a", "b"], 3.0, 11.0, 1 / F)
    with pytest.raises(ValueError, match="at least two runs"):
        ensemble.table([probes.open(a)], ["a"], 3.0, 11.0, 1 / F)


def test_cli_writes_the_table(tmp_path, capsys):
    files = [_write(tmp_path / f"m{k}.nc", a) for k, a in enumerate((100.0, 102.0))]
    out = tmp_path / "ens.csv"
    assert cli.main(["ensemble", *files, "--t-start", "3", "--t-end", "11", "--out", str(out)]) == 0
    tab = pd.read_csv(out)
    assert set(tab.quantity) == {"mean", "mean_peak", "rmse_to_first"} and (tab.scene == SCENE).all()
    assert "wrote" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        cli.main(["ensemble", files[0], "--t-start", "3", "--t-end", "11"])
    assert e.value.code == 2 and "at least two runs" in capsys.readouterr().err

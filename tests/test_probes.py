"""The probe-history contract."""

import dataclasses
import os
import stat

import numpy as np
import pytest
import xarray as xr

from sloshing import outputs, probes, scene
from sloshing.probes import ProbeContractError


def _ds():
    s = scene.load("p25-sway-1.08hz-6.52mm")
    t = np.linspace(0, 1, 101)
    p = np.stack([np.sin(t), np.cos(t), t], axis=1)
    return probes.make_dataset(t, p, s, solver="test", solver_version="0", dim=2, phases=1, resolution_m=1e-3,
                               n_elements=10, n_steps=100, wall_time_s=0.5, device="cpu", extra_note="x")


def test_round_trip(tmp_path):
    ds = _ds()
    probes.write(ds, tmp_path / "p.nc")
    back = probes.open(tmp_path / "p.nc")
    xr.testing.assert_allclose(back["pressure"], ds["pressure"])
    assert list(back["probe"].values) == ["P1", "P2", "P3"]
    for a in probes.REQUIRED_ATTRS:
        assert a in back.attrs
    assert back["pressure"].attrs["units"] == "Pa"
    assert float(back["hydrostatic_pressure"].sel(probe="P1")) > 0


@pytest.mark.parametrize("attr", ["solver", "wall_time_s", "git_commit"])
def test_missing_attribute_is_named(tmp_path, attr):
    ds = _ds()
    del ds.attrs[attr]
    ds.to_netcdf(tmp_path / "bad.nc")
    with pytest.raises(ProbeContractError, match=attr):
        probes.open(tmp_path / "bad.nc")


def test_other_breaches(tmp_path):
    ds = _ds()
    with pytest.raises(ProbeContractError, match="pressure"):
        probes.validate(ds.drop_vars("pressure"))
    with pytest.raises(ProbeContractError, match="'x'"):
        probes.validate(ds.drop_vars("x"))
    bad = ds.copy()
    bad["pressure"].attrs["units"] = "kPa"
    with pytest.raises(ProbeContractError, match="units"):
        probes.validate(bad)
    with pytest.raises(ProbeContractError, match="increasing"):
        probes.validate(ds.isel(time=slice(None, None, -1)))
    with pytest.raises(ProbeContractError, match="not found"):
        probes.open(tmp_path / "none.nc")
    (tmp_path / "junk.nc").write_text("not netcdf")
    with pytest.raises(ProbeContractError, match="not a readable"):
        probes.open(tmp_path / "junk.nc")


def test_shape_mismatch():
    s = scene.load("p25-rest")
    with pytest.raises(ProbeContractError, match="shape"):
        probes.make_dataset(np.arange(3.0), np.zeros((3, 2)), s, solver="x", solver_version="0", dim=2, phases=1,
                            resolution_m=1, n_elements=1, n_steps=1, wall_time_s=1, device="cpu")


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    ds = _ds()

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(OSError):
        probes.write(ds, tmp_path / "p.nc")
    assert list(tmp_path.iterdir()) == []


# --- the calm-tank pressure and the total-pressure contract (issue #11) ------------------

def test_calm_pressure_water_and_air():
    s = scene.load("p25-sway-1.08hz-6.52mm")
    g, d = s.gravity_m_s2, s.fill_depth_m
    rw, ra = s.water.density_kg_m3, s.air.density_kg_m3
    # hydrostatics of a fluid at rest: p(z) = p(d) - rho g (z - d), exact to round-off
    assert s.calm_pressure_pa(0.0, 1) == pytest.approx(rw * g * d, rel=1e-12)
    assert s.calm_pressure_pa(d + 0.1, 2) == pytest.approx(-ra * g * 0.1, rel=1e-12)
    assert s.calm_pressure_pa(d + 0.1, 1) == 0.0 and isinstance(s.calm_pressure_pa(d + 0.1, 1), float)
    z = np.array([0.0, d, d + 0.1])
    np.testing.assert_allclose(s.calm_pressure_pa(z, 2), [rw * g * d, 0.0, -ra * g * 0.1], rtol=1e-12, atol=0)
    with pytest.raises(scene.SceneError, match="phases"):
        s.calm_pressure_pa(0.0, 3)


@pytest.mark.parametrize("phases", [1, 2])
def test_total_pressure_at_rest_reads_zero_at_every_gauge(phases):
    """A calm tank's total pressure (the air column above d for two phases) gives 0 at wet and dry gauges."""
    s = scene.load("p25-sway-1.08hz-6.52mm")  # P1 wet, P2/P3 dry (above d = 52.5 mm)
    t = np.linspace(0, 1, 11)
    total = np.array([s.calm_pressure_pa(g.z_m, phases) for g in s.gauges])[None, :].repeat(t.size, 0)
    ds = probes.make_dataset(t, scene=s, total_pressure_pa=total, solver="t", solver_version="0", dim=2, phases=phases,
                             resolution_m=1e-3, n_elements=1, n_steps=1, wall_time_s=1, device="cpu")
    assert np.all(ds["pressure"].values == 0.0)
    calm = ds["calm_pressure"].values
    assert calm[0] > 0 and (calm[1] < 0 if phases == 2 else calm[1] == 0)
    assert "calm-tank" in ds.attrs["pressure_definition"]


def test_make_dataset_takes_exactly_one_pressure():
    s = scene.load("p25-rest")
    kw = dict(solver="x", solver_version="0", dim=2, phases=1, resolution_m=1, n_elements=1, n_steps=1, wall_time_s=1, device="cpu")
    p = np.zeros((3, 3))
    with pytest.raises(ProbeContractError, match="exactly one"):
        probes.make_dataset(np.arange(3.0), p, s, total_pressure_pa=p, **kw)
    with pytest.raises(ProbeContractError, match="exactly one"):
        probes.make_dataset(np.arange(3.0), scene=s, **kw)
    legacy = probes.make_dataset(np.arange(3.0), p, s, **kw)  # old callers: already hydrodynamic, untouched
    assert np.all(legacy["pressure"].values == 0)
    np.testing.assert_array_equal(legacy["calm_pressure"].values, legacy["hydrostatic_pressure"].values)


# --- complete / partial files (issue #10 item 4) ------------------------------------------

def test_partial_file_refused_unless_asked(tmp_path):
    ds = _ds()
    assert ds.attrs["complete"] == 1
    ds.attrs["complete"] = 0
    probes.write(ds, tmp_path / "p.partial.nc")
    with pytest.raises(ProbeContractError, match="partial"):
        probes.open(tmp_path / "p.partial.nc")
    assert probes.open(tmp_path / "p.partial.nc", allow_partial=True).attrs["complete"] == 0


def test_file_without_complete_attribute_counts_as_complete(tmp_path):
    ds = _ds()
    del ds.attrs["complete"]
    ds.to_netcdf(tmp_path / "old.nc")
    assert probes.is_complete(probes.open(tmp_path / "old.nc"))


# --- output safety (sloshing.outputs) ------------------------------------------------------

def char_device(tmp_path):
    """A copy of /dev/full's device node in tmp_path (never the real one: a regression must not replace it)."""
    dev = tmp_path / "full"
    try:
        os.mknod(dev, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    except (PermissionError, OSError):
        pytest.skip("cannot create a device node here (needs CAP_MKNOD)")
    return dev


def test_write_refuses_non_regular_targets(tmp_path):
    ds = _ds()
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    dev = char_device(tmp_path)
    (tmp_path / "plain").write_text("x")
    for bad, what in [(dev, "character device"), (fifo, "fifo"), (tmp_path, "directory"),
                      (tmp_path / "plain" / "p.nc", "not a directory")]:
        with pytest.raises(outputs.OutputError, match=what):
            probes.write(ds, bad)
    assert dev.is_char_device() and stat.S_ISFIFO(os.stat(fifo).st_mode)  # both left as they were
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "full", "plain"]


def test_check_target_cases(tmp_path):
    (tmp_path / "plain").write_text("x")
    assert outputs.check_target(tmp_path / "new" / "deeper" / "p.nc") == tmp_path / "new" / "deeper" / "p.nc"
    assert not (tmp_path / "new").exists()  # creates nothing
    with pytest.raises(outputs.OutputError, match="not a directory"):
        outputs.check_target(tmp_path / "plain" / "sub" / "p.nc")
    link = tmp_path / "link"
    link.symlink_to("/dev/null")  # check_target only: it creates nothing
    with pytest.raises(outputs.OutputError, match="symlink"):
        outputs.check_target(link)
    with pytest.raises(outputs.OutputError, match="empty"):
        outputs.check_target("")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write to any directory")
def test_check_target_unwritable_directory(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        with pytest.raises(outputs.OutputError, match="not writable"):
            outputs.check_target(ro / "p.nc")
        with pytest.raises(outputs.OutputError, match="not writable"):
            outputs.check_target(ro / "missing" / "p.nc")
    finally:
        ro.chmod(0o700)


def test_replacing_keeps_the_older_file_on_failure(tmp_path, capsys):
    out = tmp_path / "r.txt"
    out.write_text("old")
    with pytest.raises(RuntimeError):
        with outputs.replacing(out) as tmp:
            assert tmp.parent == tmp_path and tmp.name.startswith(".r.txt.") and tmp.name.endswith(".part")
            assert not out.exists()  # moved aside while the work runs: a kill leaves nothing that looks complete
            tmp.write_text("half")
            raise RuntimeError("solver blew up")
    assert not out.exists()
    assert (tmp_path / "r.txt.previous").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.txt.previous"]
    assert "r.txt.previous" in capsys.readouterr().err
    with pytest.raises(KeyboardInterrupt):
        with outputs.replacing(out) as tmp:
            tmp.write_text("x")
            raise KeyboardInterrupt
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.txt.previous"]


def test_replacing_success_and_nothing_written(tmp_path):
    out = tmp_path / "d" / "r.txt"
    with outputs.replacing(out) as tmp:
        tmp.write_text("one")
    out_prev = tmp_path / "d" / "r.txt.previous"
    with outputs.replacing(out) as tmp:
        assert out_prev.read_text() == "one"
        tmp.write_text("two")
    assert out.read_text() == "two" and not out_prev.exists()
    with pytest.raises(outputs.OutputError, match="nothing was written"):
        with outputs.replacing(out):
            pass
    assert out_prev.read_text() == "two" and not out.exists()


def test_replacing_writes_through_a_symlink(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    with outputs.replacing(link) as tmp:
        tmp.write_text("new")
    assert link.is_symlink() and real.read_text() == "new"


# --- the optional wave-probe elevation (contract version 3, issue #14) -------------------

def _kw():
    return dict(solver="t", solver_version="0", dim=2, phases=1, resolution_m=1e-3, n_elements=1, n_steps=1,
                wall_time_s=1.0, device="cpu")


def test_elevation_round_trip_with_nan(tmp_path):
    s = scene.load("p25-sway-1.08hz-6.52mm")  # W1, W2 at x = -/+0.14 m
    t = np.linspace(0, 1, 11)
    e = np.stack([0.01 * np.sin(t), -0.01 * np.sin(t)], axis=1)
    e[3, 0] = np.nan  # a dry line
    ds = probes.make_dataset(t, np.zeros((t.size, 3)), s, elevation=e, **_kw())
    probes.write(ds, tmp_path / "p.nc")
    back = probes.open(tmp_path / "p.nc")
    assert probes.has_elevation(back) and back.attrs["contract_version"] == probes.CONTRACT_VERSION == "4"
    assert list(back["wave_probe"].values) == ["W1", "W2"]
    np.testing.assert_array_equal(back["wave_x_m"].values, [-0.14, 0.14])
    np.testing.assert_array_equal(back["elevation_m"].values, e)  # NaN kept where it was
    assert back["elevation_m"].attrs["units"] == "m"


def test_files_without_elevation_stay_valid():
    ds = _ds()
    assert not probes.has_elevation(ds)
    probes.validate(ds)


def test_elevation_bad_input_is_one_line():
    s = scene.load("p25-rest")
    t = np.arange(3.0)
    p = np.zeros((3, 3))
    cases = [
        (dict(elevation=np.zeros((3, 3))), "shape"),
        (dict(elevation=np.zeros((3, 1)), wave_probes=["W9"]), "no wave probe 'W9'"),
        (dict(elevation=np.full((3, 2), np.inf)), "infinite"),
        (dict(wave_probes=["W1"]), "without elevation"),
    ]
    for kw, msg in cases:
        with pytest.raises(ProbeContractError, match=msg) as e:
            probes.make_dataset(t, p, s, **kw, **_kw())
        assert "\n" not in str(e.value)
    bare = s.with_overrides(tank=dataclasses.replace(s.tank, wave_probes=()))
    with pytest.raises(ProbeContractError, match="has no wave probes"):
        probes.make_dataset(t, p, bare, elevation=np.zeros((3, 0)), **_kw())
    ds = probes.make_dataset(t, p, s, elevation=np.zeros((3, 2)), **_kw())
    bad = ds.copy()
    bad["elevation_m"].attrs["units"] = "mm"
    with pytest.raises(ProbeContractError, match="elevation_m units"):
        probes.validate(bad)
    with pytest.raises(ProbeContractError, match="wave_x_m"):
        probes.validate(ds.drop_vars("wave_x_m"))


def test_surface_z_known_profiles():
    z = np.array([0.0, 1.0, 2.0, 3.0])
    # a sharp surface on the face between samples 1 and 2: linear crossing at mid-way
    assert probes.surface_z_m(z, [1, 1, 0, 0]) == pytest.approx(1.5, abs=1e-15)
    # f = 0.8 at z = 1, 0.2 at z = 2: crossing at 1 + 0.3 / 0.6 = 1.5; f = 0.5 exactly at a sample: that sample
    assert probes.surface_z_m(z, [1, 0.8, 0.2, 0]) == pytest.approx(1.5, abs=1e-15)
    assert probes.surface_z_m(z, [1, 0.5, 0.0, 0]) == pytest.approx(1.0, abs=1e-15)
    # the HIGHEST crossing: water above an air pocket (or a splash) wins
    assert probes.surface_z_m(z, [1, 0, 1, 0]) == pytest.approx(2.5, abs=1e-15)
    # dry and full lines have no surface on them
    assert np.isnan(probes.surface_z_m(z, [0.4, 0, 0, 0])) and np.isnan(probes.surface_z_m(z, [1, 1, 1, 0.6]))
    # leading (time) axis; a NaN sample matters only next to the crossing (there it gives NaN)
    f = np.array([[1, 1, 0, 0], [0, 0, 0, 0], [1, np.nan, 0, 0], [1, 1, 0, np.nan]])
    np.testing.assert_array_equal(probes.surface_z_m(z, f), [1.5, np.nan, np.nan, 1.5])
    with pytest.raises(ProbeContractError, match="increasing"):
        probes.surface_z_m([0, 0, 1], [1, 0, 0])


def test_git_commit_is_the_one_the_process_started_with(monkeypatch):
    """The fingerprint is read when sloshing.probes is imported (a run's start), so a commit made, or
    $SLOSHING_GIT_COMMIT set, while an hour-long run is going does not relabel the file it writes at the end."""
    from sloshing import probes

    first = probes.git_commit()
    monkeypatch.setenv("SLOSHING_GIT_COMMIT", "f" * 40)
    assert probes.git_commit() == first != "f" * 40


def test_git_commit_from_the_environment_must_be_a_commit_id(monkeypatch, capsys):
    """$SLOSHING_GIT_COMMIT names the commit of a tree without its .git; a value that is no commit id (two probe
    files once carried 'ref: refs/he', the first bytes of .git/HEAD) is ignored with a note, not written."""
    from sloshing import probes

    monkeypatch.setenv("SLOSHING_GIT_COMMIT", "ref: refs/he")
    probes.git_commit.cache_clear()
    try:
        got = probes.git_commit()
        assert got != "ref: refs/he" and "not a commit id" in capsys.readouterr().err
        monkeypatch.setenv("SLOSHING_GIT_COMMIT", "0123abc" + "-dirty")
        probes.git_commit.cache_clear()
        assert probes.git_commit() == "0123abc-dirty"
    finally:
        monkeypatch.delenv("SLOSHING_GIT_COMMIT")
        probes.git_commit.cache_clear()
        probes.git_commit()


def test_gauge_column_is_the_surface_at_the_nearest_wave_probe_above_the_gauge():
    """P1 (x = +0.15 m, z = 0.045 m) takes W2 (x = +0.14 m), the line on its side: column = elevation + d - z_P1,
    with d = 0.0525 m the calm level of the 25 % fill; a dry line (NaN) leaves the column NaN."""
    s = scene.load("p25-sway-1.08hz-6.52mm")
    t = np.linspace(0, 1, 5)
    e = np.stack([np.full(t.size, -0.002), np.array([0.0, 0.01, np.nan, 0.02, -0.005])], axis=1)
    ds = probes.make_dataset(t, np.zeros((t.size, 3)), s, elevation=e, **_kw())
    col = probes.gauge_column_m(ds)
    assert col.dims == ("time", "probe") and col.attrs["units"] == "m"
    assert str(col["column_wave_probe"].sel(probe="P1").values) == "W2"
    z1 = float(ds["z"].sel(probe="P1"))
    expect = e[:, 1] + s.fill_depth_m - z1
    np.testing.assert_allclose(col.sel(probe="P1").values, expect)
    assert np.isnan(col.sel(probe="P1").values[2])
    with pytest.raises(ProbeContractError, match="needs elevation_m"):
        probes.gauge_column_m(_ds())

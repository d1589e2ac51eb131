"""Free-surface snapshots of an SPH run (Scene.snapshots_s; probe contract 4 in sloshing/probes.py; issue #12
item 6: the free surface coloured by phase at the paper's Fig. 11 instants). CPU, seconds."""
from __future__ import annotations

import numpy as np
import pytest
import sloshing.scene
from sloshing import probes

import sph
from sph.batch import BatchJob, run_batch
from sph.config import KIND_BOUND
from sph.solver import tank_frame_xz

REST, ROLL = "p25-rest", "p25-roll-1.04hz-8.66deg"


def _cfg(**kw):
    return sph.RunConfig.flat(**{"dim": 2, "dp": 0.01, "device": "cpu", "progress": False, "coefsound": 20, **kw})


def test_two_phase_snapshots_at_rest_separate_the_phases(tmp_path):
    """At rest, t = 0 and two later instants: every water particle at or below the calm level d and every air
    particle above it (the initial lattice; 0.1 s later the interface has moved less than dp/2: the rest test of
    tests/test_sph_two_phase.py holds it within one dp over 2 s). Times at or after the request by less than one
    time step; the file round-trips."""
    scene = sloshing.scene.load(REST).with_overrides(snapshots_s=(0.0, 0.05, 0.1, 9.0))
    s = sph.make_solver(scene, _cfg(end_time=0.1, phases=2, two_phase="riemann"))
    s.run()
    ds = sph.to_dataset(s)
    path = probes.write(ds, tmp_path / "p.nc")
    shots = probes.snapshots(probes.open(path))
    assert [sh.request_s for sh in shots] == [0.0, 0.05, 0.1]          # 9.0 s is after the end: absent
    assert ds.attrs["snapshot_points"] == "particles" and ds.attrs["snapshot_spacing_m"] == 0.01
    d = scene.fill_depth_m
    for sh in shots:
        assert 0.0 <= sh.time_s - sh.request_s < s.dt_nominal * 1.01, sh
        assert len(sh.alpha) == s.n_fluid and sh.alpha.sum() == s.n_water
        water, air = sh.alpha == 1.0, sh.alpha == 0.0
        assert sh.z_m[water].max() < d + 0.5 * s.dp_m and sh.z_m[air].min() > d - 0.5 * s.dp_m


def test_snapshot_positions_are_in_the_tank_frame():
    """In an 8.66 deg roll the wall particles move rigidly with the tank, so the host's inverse motion
    (tank_frame_xz) must bring their world positions back to their tank-frame reference positions to float32
    rounding (1e-6 m at 0.3 m); and the snapshot's fluid points lie inside the tank section."""
    scene = sloshing.scene.load(ROLL).with_overrides(settle_s=0.0, snapshots_s=(0.6,))
    s = sph.make_solver(scene, _cfg(end_time=0.6))
    s.run()
    t = s.time_now()
    P = s.particles()
    P["ref"] = s.state.ref.numpy()
    wall = P["kind"] == KIND_BOUND
    x, z = tank_frame_xz(P["pos"][wall].astype(np.float64), s.case, t)
    theta = np.interp(t, s.case.motion.time_s, s.case.motion.theta_rad)
    assert abs(np.degrees(theta)) > 0.3                            # the tank has turned (ramped roll at 0.6 s)
    world_off = np.abs(P["pos"][wall][:, 0] - P["ref"][wall][:, 0]).max()
    assert world_off > 1e-3                                         # so the check below is not trivial
    np.testing.assert_allclose(x, P["ref"][wall][:, 0], atol=2e-6)
    np.testing.assert_allclose(z, P["ref"][wall][:, 2], atol=2e-6)
    (sh,) = probes.snapshots(sph.to_dataset(s))
    poly = scene.section_polygon()
    inside = [sloshing.scene.point_in_polygon(poly, np.array(p)) for p in zip(sh.x_m, sh.z_m)]
    assert all(inside)


def test_a_batch_records_the_snapshots_of_a_solo_run():
    """The batch loop stops each run at its own instants (sph/batch.py), so its snapshots are the solo run's."""
    a = sloshing.scene.load(REST).with_overrides(snapshots_s=(0.05,))
    b = sloshing.scene.load("p25-sway-1.08hz-6.52mm").with_overrides(settle_s=0.0, snapshots_s=(0.02, 0.08))
    jobs = [BatchJob("a", a, _cfg(end_time=0.1)), BatchJob("b", b, _cfg(end_time=0.1, dp=0.012))]
    for r in run_batch(jobs):
        solo = probes.snapshots(sph.run(r.job.scene, r.job.config))
        mine = probes.snapshots(r.dataset)
        assert [m.time_s for m in mine] == [m.time_s for m in solo] and len(mine) == len(r.job.scene.snapshots_s)
        for m, o in zip(mine, solo):
            np.testing.assert_array_equal(m.x_m, o.x_m)


def test_snapshot_contract_refuses_bad_points():
    ds = sph.to_dataset(sph.make_solver(REST, _cfg(end_time=0.01)))
    bad = probes.Snapshot(0.0, 0.0, np.zeros(3), np.zeros(3), np.array([0.0, 2.0, 1.0]))
    with pytest.raises(probes.ProbeContractError, match="alpha outside"):
        probes.add_snapshots(ds, [bad], "particles", 0.01)
    ok = probes.Snapshot(0.0, 0.0, np.zeros(3), np.zeros(3), np.ones(3))
    with pytest.raises(probes.ProbeContractError, match="snapshot points"):
        probes.add_snapshots(ds, [ok], "voxels", 0.01)
    # VOF round-off (MULES: -4.5e-6 in an interFoam roll) is kept, clipped into [0, 1]
    vof = probes.Snapshot(0.0, 0.0, np.zeros(3), np.zeros(3), np.array([-4.5e-6, 0.5, 1.0 + 2e-6]))
    out = probes.add_snapshots(ds.copy(), [vof], "cells", 0.004)
    assert float(out["snapshot_alpha"].min()) == 0.0 and float(out["snapshot_alpha"].max()) == 1.0


def test_surface_figure_through_the_workflow_into_the_report(tmp_path):
    """A comparison whose reference reaches its scene's snapshot instants gets the free-surface figure (rule
    surface_figure) in its report section; synthetic probe files (no solver rule may run): one SPH file with
    particles, one interFoam-like file with cells."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    sc = sloshing.scene.load(ROLL).with_overrides(end_time_s=16.5)
    t = np.arange(0.0, 16.5 + 5e-4, 1e-2)
    xs, zs = np.meshgrid(np.linspace(-0.25, 0.25, 26), np.linspace(0.01, 0.2, 20))
    x, z = xs.ravel(), zs.ravel()
    for name, solver, points in (("ref", "openfoam", "cells"), ("sph", "sph", "particles")):
        ds = probes.make_dataset(t, np.zeros((len(t), 3)), sc, solver=solver, solver_version="0", dim=2, phases=2,
                                 resolution_m=0.01, n_elements=520, n_steps=10, wall_time_s=1.0, device="cpu")
        shots = [probes.Snapshot(r, r, x, z, (z < sc.fill_depth_m).astype(float)) for r in sc.snapshots_s]
        probes.add_snapshots(ds, shots, points, 0.01)
        out = tmp_path / "results" / "x" / solver / name / "probes.nc"
        out.parent.mkdir(parents=True)
        probes.write(ds, out)
    runs = "".join(f"      {n}: {{solver: {s}, scene: {ROLL}, dim: 2, resolution_m: 0.01, end_time_s: 16.5}}\n"
                   for n, s in (("ref", "openfoam"), ("sph", "sph")))
    cfg = tmp_path / "s.yaml"
    cfg.write_text("campaign: x\ncampaigns:\n  x:\n    description: surface\n    runs:\n" + runs
                   + "    comparisons:\n      - {name: c, reference: ref, candidates: [sph], window_s: [15.0, 16.5]}\n")
    r = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(root / "Snakefile"), "-c1", "--configfile", str(cfg),
                        "-d", str(tmp_path), "--allowed-rules", "prepare_run", "compare", "plot_comparison",
                        "surface_figure", "speed_vs_error", "throughput", "report"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    assert (tmp_path / "results" / "x" / "figures" / "c-surface.png").stat().st_size > 10_000
    html = (tmp_path / "reports" / "x.html").read_text()
    assert "Free surface at the scene's snapshot instants" in html

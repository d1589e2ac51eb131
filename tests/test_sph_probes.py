"""The SPH solver hands the probe contract total pressure and the contract subtracts the calm state once
(issue #11): at rest, gauges above the calm surface read exactly 0 (no fluid, and no air column in a
single-phase run), and a submerged gauge reads its total minus rho g (d - z)."""
import numpy as np
import warp as wp

import sloshing.scene
import sph

wp.config.log_level = wp.LOG_WARNING


def test_dry_and_wet_gauges_at_rest():
    scene = sloshing.scene.load("p25-rest")
    s = sph.make_solver(scene, sph.RunConfig.flat(dim=2, dp=0.004, coefsound=20.0, device="cpu", progress=False,
                                                  end_time=0.01))
    s.run()
    ds = sph.to_dataset(s)
    assert ds.attrs["phases"] == 1 and ds.attrs["complete"] == 1
    t, total = s.gauge_series()
    for k, name in enumerate(ds["probe"].values):
        z = float(ds["z"].sel(probe=name))
        calm = float(ds["calm_pressure"].sel(probe=name))
        assert calm == scene.calm_pressure_pa(z, 1)
        np.testing.assert_allclose(ds["pressure"].sel(probe=name).values, total[:, k] - calm)
        if z > scene.fill_depth_m:      # dry at rest: nothing there, and single phase models no air column
            assert calm == 0.0 and np.all(ds["pressure"].sel(probe=name).values == 0.0)


def test_interior_gauges_are_sampled_at_their_own_point():
    """An interior gauge (sloshing.scene.Gauge.interior) is sampled where it is, a wall gauge gauge_offset_h h in
    along its wall normal (sph/solver.py gauge_points); the probe file says which is which (gauge_kind)."""
    from sph.geometry import case_from_scene
    from sph.solver import gauge_points

    scene = sloshing.scene.load("p25-sway-1.08hz-6.52mm-interior")
    cfg = sph.RunConfig.flat(dim=2, dp=0.004, coefsound=20.0, device="cpu", progress=False, end_time=0.004)
    case = case_from_scene(scene, 2, end_time=0.004)
    h = 0.002
    pts = gauge_points(case, cfg, h)
    by_name = dict(zip([g.name for g in case.gauges], pts))
    for g in scene.gauges:
        want = (g.x_m, 0.0, g.z_m) if g.interior else \
            (g.x_m + 1.5 * h * scene.gauge_normal(g.name)[0], 0.0, g.z_m + 1.5 * h * scene.gauge_normal(g.name)[1])
        np.testing.assert_allclose(by_name[g.name], want, atol=1e-7)   # float32 points
    s = sph.make_solver(scene, cfg)
    s.run()
    ds = sph.to_dataset(s)
    assert ds["gauge_kind"].values.tolist() == ["wall", "wall", "interior", "interior", "interior"]
    assert "gauge_kind" not in sph.to_dataset(_rest_solver()).coords   # wall gauges only: the layout they always had


def _rest_solver():
    s = sph.make_solver(sloshing.scene.load("p25-rest"), sph.RunConfig.flat(
        dim=2, dp=0.008, coefsound=20.0, device="cpu", progress=False, end_time=0.002))
    s.run()
    return s

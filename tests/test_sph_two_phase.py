"""Two-phase (air-water) SPH, issue #12 (docs/TWO_PHASE.md; sph/schemes/twophase.py).

Fast (CPU): the new terms against numpy, pair antisymmetry, the reduction of the two-phase pair loop to the
single-phase one, the initial state, config/CLI/probe plumbing. Slow (CPU, minutes): the closed tank at rest with
air, the two-phase dam break against Martin & Moyce (1952), p25 roll 8.66 deg at coarse dp. GPU: CPU and CUDA agree.
"""
import math
from pathlib import Path

import numpy as np
import pytest
import sloshing.scene
import warp as wp

import sph
from sph import terms
from sph.kernels import alpha_d, wendland_f_np, wendland_w_np
from sph.model import Params

wp.config.log_level = wp.LOG_WARNING
HAS_CUDA = wp.get_cuda_device_count() > 0
RNG = np.random.default_rng(12)


# ------------------------------------------------------------------------------------------------ unit tests
@wp.kernel
def _terms_kernel(prm: Params, r: wp.array(dtype=wp.vec3), va: wp.array(dtype=wp.vec3), vb: wp.array(dtype=wp.vec3),
                  s: wp.array2d(dtype=float), out_v: wp.array2d(dtype=wp.vec3), out_s: wp.array2d(dtype=float)):
    i = wp.tid()
    r_ab = r[i]
    r2 = wp.dot(r_ab, r_ab)
    gw = r_ab * terms.kernel_gradient_factor(prm, r2)
    pa, pb, za, zb, rho_a, vol_b, m_b, a_pr = s[i, 0], s[i, 1], s[i, 2], s[i, 3], s[i, 4], s[i, 5], s[i, 6], s[i, 7]
    pst = terms.interface_pressure(pa, pb, za, zb)
    vst = terms.interface_velocity(va[i], vb[i], za, zb)
    out_s[i, 0] = terms.kernel_value(prm, r2)
    out_s[i, 1] = pst
    out_s[i, 2] = terms.continuity_volume(rho_a, vol_b, (va[i] - vst) * 2.0, gw)
    out_v[i, 0] = vst
    out_v[i, 1] = terms.volume_pressure_acc(pst, 1.0 / rho_a, vol_b, gw)
    out_v[i, 2] = terms.cohesion_acc(a_pr, m_b, gw)


def _params(h, dim=2):
    prm = Params()
    prm.h, prm.inv_h, prm.ad = h, 1.0 / h, alpha_d(dim, h)
    prm.wf_coef = -5.0 * prm.ad / (h * h)
    return prm


def test_two_phase_terms_match_numpy():
    """Each new @wp.func against its formula (docstrings of sph/terms.py; Rezavand et al. 2020 eqs. for p*, v*)."""
    n, h = 64, 2e-3
    prm = _params(h)
    r = RNG.uniform(-1, 1, (n, 3)) * 1.1 * h
    r[:, 1] = 0.0
    va, vb = RNG.normal(size=(n, 3)), RNG.normal(size=(n, 3))
    s = np.stack([RNG.uniform(0, 3e3, n), RNG.uniform(0, 3e3, n), RNG.uniform(1, 1e5, n), RNG.uniform(1, 1e5, n),
                  RNG.uniform(1, 1000, n), RNG.uniform(1e-6, 4e-6, n), RNG.uniform(1e-6, 4e-3, n),
                  RNG.uniform(0, 600, n)], axis=1)
    arr = lambda a, t=wp.vec3: wp.array(a.astype(np.float32), dtype=t, device="cpu")  # noqa: E731
    out_v = wp.zeros((n, 3), dtype=wp.vec3, device="cpu")
    out_s = wp.zeros((n, 3), dtype=float, device="cpu")
    wp.launch(_terms_kernel, n, inputs=[prm, arr(r), arr(va), arr(vb), wp.array(s.astype(np.float32), dtype=float,
                                                                                  device="cpu"), out_v, out_s],
              device="cpu")
    ov, os_ = out_v.numpy().astype(float), out_s.numpy().astype(float)
    pa, pb, za, zb, rho_a, vol_b, m_b, a_pr = s.T
    q = np.linalg.norm(r, axis=1) / h
    gw = r * wendland_f_np(q, prm.ad, h)[:, None]
    pst = (zb * pa + za * pb) / (za + zb)
    vst = (za[:, None] * va + zb[:, None] * vb) / (za + zb)[:, None]
    np.testing.assert_allclose(os_[:, 0], wendland_w_np(q, prm.ad), rtol=2e-5)
    np.testing.assert_allclose(os_[:, 1], pst, rtol=2e-5)
    np.testing.assert_allclose(ov[:, 0], vst, rtol=2e-4, atol=2e-5)
    acc = -2.0 * (pst * vol_b / rho_a)[:, None] * gw
    np.testing.assert_allclose(ov[:, 1], acc, rtol=1e-4, atol=1e-4 * np.abs(acc).max())
    coh = 2.0 * (a_pr * m_b)[:, None] * gw
    np.testing.assert_allclose(ov[:, 2], coh, rtol=1e-4, atol=1e-4 * np.abs(coh).max())
    cont = rho_a * vol_b * np.sum(2.0 * (va - vst) * gw, axis=1)
    np.testing.assert_allclose(os_[:, 2], cont, rtol=1e-3, atol=1e-4 * np.abs(cont).max())
    # identical impedances: p* = (P_a + P_b)/2 and 2 (v_a - v*) = v_ab (R1/R2 reduce to M1/C1a, docs Sec. 2.1)
    np.testing.assert_allclose((1e3 * pa + 1e3 * pb) / 2e3, 0.5 * (pa + pb))
    # cohesion attracts: 2 a' m_b grad_a W_ab points from a to b (r_ab . coh <= 0; docs Sec. 1.3, Q3)
    assert np.all(np.sum(r * coh, axis=1) <= 1e-12)


def test_interface_pair_forces_antisymmetric():
    """m_a dv_a + m_b dv_b = 0 for the Riemann pressure (p* symmetric) and the cohesion (docs Sec. 5.1 a)."""
    h = 2e-3
    for _ in range(20):
        rho_a, rho_b = 998.2 * RNG.uniform(0.99, 1.01), 1.204 * RNG.uniform(0.9, 1.1)
        m_a, m_b = 998.2 * 4e-6, 1.204 * 4e-6
        za, zb = 998.2 * 20.0, 1.204 * 20.0
        pa, pb = RNG.uniform(0, 1e3, 2)
        r = RNG.uniform(-1, 1, 3) * h
        gw = r * wendland_f_np(np.linalg.norm(r) / h, alpha_d(2, h), h)
        p_ab = (zb * pa + za * pb) / (za + zb)
        p_ba = (za * pb + zb * pa) / (zb + za)
        f_a = m_a * (-2.0 * p_ab * (m_b / rho_b) / rho_a) * gw
        f_b = m_b * (-2.0 * p_ba * (m_a / rho_a) / rho_b) * (-gw)
        np.testing.assert_allclose(f_a + f_b, 0.0, atol=1e-12 * np.abs(f_a).max() + 1e-30)
        c_a, c_b = m_a * 2 * 532.0 * m_b * gw, m_b * 2 * 532.0 * m_a * (-gw)
        np.testing.assert_allclose(c_a + c_b, 0.0, atol=1e-12 * np.abs(c_a).max())


def test_air_density_from_pressure():
    """Newton on the full eq.-13 EOS b[(rho/rho0)^1.4 - 1] - a' rho^2 = p (Sec. 1.7)."""
    from sph.eos import density_from_pressure_np

    rho0, c, g = 1.204, 343.0, 1.4
    b = c * c * rho0 / g
    a_pr = 1.5 * 9.81 * 0.0525 * 998.2 / rho0 ** 2
    p = np.linspace(-2.0, 0.0, 5)
    rho = density_from_pressure_np(p, rho0, b, g, a_pr)
    np.testing.assert_allclose(b * ((rho / rho0) ** g - 1) - a_pr * rho ** 2, p, atol=1e-8 * b)
    # bulk air sits at its cohesion equilibrium a' rho0^2 / K_A = 0.55 % above rho0 (docs Sec. 1.3, p25)
    assert 0.0050 < rho[-1] / rho0 - 1 < 0.0060
    np.testing.assert_allclose(density_from_pressure_np(p, rho0, b, g), rho0 * (1 + p / b) ** (1 / g))


def _two_phase_box(**kw):
    a = 0.05
    case = sph.box_case("box2", width=4 * a, height=2 * a, fluid_width=4 * a, fluid_height=a)
    kw = {"device": "cpu", **kw}
    cfg = sph.RunConfig.flat(dim=2, dp=a / 10, progress=False, sort_every=0, phases=2,
                             coefh_two_phase=None, coefsound_two_phase=20.0, **kw)
    return case, sph.Solver(case, cfg)


def test_reduction_to_single_phase():
    """With the air given the water material (rho0, c0, gamma) and X = 0, the two-phase pair loop gives the
    single-phase accelerations (docs Sec. 5.1 b): same-phase pairs are algebraically (M1) = eq. 9, and cross-phase
    pairs with equal impedances reduce to it; continuity to O(rho_a/rho_b - 1) (volume vs mass form)."""
    a = 0.05
    case1 = sph.box_case("box1", width=4 * a, height=2 * a, fluid_width=4 * a, fluid_height=2 * a)
    cfg1 = sph.RunConfig.flat(dim=2, dp=a / 10, sound_speed=20.0, device="cpu", progress=False, sort_every=0,
                              delta=0.0)
    s1 = sph.Solver(case1, cfg1)
    case2, s2 = _two_phase_box(delta=0.0, background_pressure=0.0, air_wall_pressure="air", sound_speed=20.0)
    wat = s2.materials[0]
    s2.model.materials.assign(sph.eos.material_table([wat, wat], s2.dp_m, 2, "cpu").numpy())
    # identical states: s1's densities and random velocities, matched by position
    p1, p2 = s1.state.pos.numpy(), s2.state.pos.numpy()
    key = lambda p: np.round(p[:, [0, 2]] / 1e-4).astype(np.int64)  # noqa: E731
    idx1 = {tuple(k): i for i, k in enumerate(key(p1))}
    perm = np.array([idx1[tuple(k)] for k in key(p2)])
    assert s1.n == s2.n
    rho1 = s1.state.rho.numpy() * (1 + 1e-3 * RNG.normal(size=s1.n)).astype(np.float32)
    vel1 = (0.05 * RNG.normal(size=(s1.n, 3))).astype(np.float32)
    vel1[:, 1] = 0.0
    vel1[s1.n_fluid:] = 0.0
    for s, rho, vel in ((s1, rho1, vel1), (s2, rho1[perm], vel1[perm])):
        s.state.rho.assign(rho)
        s.state.vel.assign(vel)
        wp.launch(sph.integrator.init_pressure, s.n, inputs=[s.model.materials, s.state.particles], device="cpu")
        s.refresh_packed()
        s.rebuild_lists()
        s.interact(1)
    acc1, acc2 = s1.state.acc.numpy()[perm], s2.state.acc.numpy()
    d1, d2 = s1.state.drho.numpy()[perm], s2.state.drho.numpy()
    fl = s2.state.kind.numpy() == 0
    scale = np.abs(acc1[fl]).max()
    np.testing.assert_allclose(acc2[fl], acc1[fl], atol=1e-5 * scale)
    np.testing.assert_allclose(d2, d1, atol=5e-3 * np.abs(d1).max())
    assert s2.scheme_name == "twophase" and s1.scheme_name == "wcsph"


def _box_rates(s, wall_rho_factor=1.0, air_speed=0.0, air_vel=(0.0, 0.0, 0.0)):
    """Accelerations and density rates of the closed air-water box after one interaction pass, from its initial
    state with the walls' densities scaled (a wall memory of water impacts) and random air velocities [m/s] (plus a
    uniform air velocity air_vel [m/s])."""
    kind, mat = s.state.kind.numpy(), s.state.mat.numpy()
    rho = s.state.rho.numpy().copy()
    rho[kind == 1] *= wall_rho_factor
    vel = np.zeros((s.n, 3), dtype=np.float32)
    air = (kind == 0) & (mat == 1)
    vel[air] = (air_speed * np.random.default_rng(7).normal(size=(int(air.sum()), 3))).astype(np.float32)
    vel[air] += np.asarray(air_vel, dtype=np.float32)
    vel[:, 1] = 0.0
    s.state.rho.assign(rho.astype(np.float32))
    s.state.vel.assign(vel)
    wp.launch(sph.integrator.init_pressure, s.n, inputs=[s.model.materials, s.state.particles], device="cpu")
    s.refresh_packed()
    s.rebuild_lists()
    s.interact(1)
    return s.state.acc.numpy().copy(), s.state.drho.numpy().copy(), air, kind == 1


@pytest.mark.parametrize("mode", ["self", "self-linear", "wall"])
def test_self_walls_show_air_its_own_state(mode):
    """'self' walls (docs Sec. 6.6): the air reads no wall state, so its accelerations do not change when the walls
    carry a memory of 5 % compression (with 'wall' walls they do: the cushion of Sec. 6.2), and air does not compress
    walls (B1 over water only: with everything else at rest, moving air leaves the walls' density rates at 0)."""
    _, s = _two_phase_box(delta=0.0, air_wall_pressure=mode)
    acc0, _, air, wall = _box_rates(s)
    acc1, _, _, _ = _box_rates(s, wall_rho_factor=1.05)
    _, drho, _, _ = _box_rates(s, air_speed=0.05)
    scale = np.abs(acc1[air]).max()
    changed = np.abs(acc1[air] - acc0[air]).max() > 1e-3 * scale
    compressed = np.abs(drho[wall]).max() > 0.0
    assert changed == (mode == "wall") and compressed == (mode == "wall")


def test_self_linear_walls_differ_from_self_on_recession_only():
    """'self-linear' (self_wall_pressure, air_wall_mode 3) adds the mirror's impedance term -2 rho_a c_a vn on
    recession too: with the air moving at +0.05 m/s (away from the left wall, towards the right one), air next to
    the right wall and in the middle is pushed as with 'self', and air next to the left wall is pushed less to +x
    (the receding wall shows it a lower pressure), by about 2 rho_a c_a |v| / (rho_a dp) per wall row."""
    acc = {}
    for mode in ("self", "self-linear"):
        _, s = _two_phase_box(delta=0.0, air_wall_pressure=mode)
        acc[mode], _, air, _ = _box_rates(s, air_vel=(0.05, 0.0, 0.0))
    x, z = s.state.pos.numpy()[:, 0], s.state.pos.numpy()[:, 2]
    d = acc["self-linear"][:, 0] - acc["self"][:, 0]
    below_roof = air & (z < 0.1 - 2 * s.h)   # the roof's oblique pairs see both signs of vn (roof at z = 2a = 0.1 m)
    near_left, near_right = below_roof & (x < -0.1 + 2 * s.h), below_roof & (x > 0.1 - 2 * s.h)
    middle = below_roof & ~near_left & ~near_right
    scale = np.abs(acc["self"][air]).max()
    assert np.abs(d[near_right | middle]).max() <= 1e-6 * scale
    # the term's scale: 2 rho c v / (rho dp) = 2 * 20.3 * 0.05 / 0.005 = 406 m/s^2 (measured: -91 m/s^2 on the first
    # air column, the kernel weights of the wall rows included)
    assert d[near_left].min() < -10.0 and d[near_left].max() <= 1e-6 * scale
    assert middle.sum() > 0 and near_right.sum() > 0


def test_initial_state_two_phase():
    """Water below the calm level and air above it, hydrostatic with X removed (docs Sec. 1.7); the gauges read
    the mixture pressure with X removed."""
    scene = sloshing.scene.load("p50-rest")
    cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=0.01, phases=2,
                             two_phase="mokos")
    s = sph.make_solver(scene, cfg)
    P = s.particles()
    d = scene.fill_depth_m
    fl = P["kind"] == 0
    w, ai = fl & (P["mat"] == 0), fl & (P["mat"] == 1)
    assert w.sum() == s.n_water and ai.sum() == s.n_air and s.n_air > s.n_water // 2
    assert P["pos"][w, 2].max() < d < P["pos"][ai, 2].min()
    X = s.materials[1].background_pa
    assert X == 0.0          # no background pressure by default (docs Sec. 6.5: X = rho_W g H_tank froze the slosh)
    zw = P["pos"][w, 2]
    # float32 densities resolve P to K_W 2^-24 = 0.26 Pa (K_W = rho_W c_W^2 = 4.3 MPa)
    np.testing.assert_allclose(P["prs"][w] - X, 998.2 * 9.81 * (d - zw), rtol=1e-3, atol=0.6)
    # mokos air: full eq.-13 pressure minus X = -rho_A g (z - d), so the mechanical part is a' rho^2 above that
    za, rho_a = P["pos"][ai, 2], P["rho"][ai].astype(float)
    # air: K_A 2^-24 = 0.01 Pa; the float32 rho^2 of the cohesion 771 Pa x 1.2e-7
    np.testing.assert_allclose(P["prs"][ai] - X - s.air_cohesion * rho_a ** 2, -1.204 * 9.81 * (za - d), atol=0.3)
    # Table 6: c_A = 478 sqrt(g d), c_W = 65 sqrt(g d); h = 0.95 sqrt(2) dp
    assert s.materials[1].c0_m_s == pytest.approx(478 * math.sqrt(9.81 * d))
    assert s.c0 == pytest.approx(65 * math.sqrt(9.81 * d))
    assert s.h == pytest.approx(0.95 * math.sqrt(2) * 0.005)
    ds = sph.to_dataset(s)
    assert ds.attrs["phases"] == 2 and ds.attrs["two_phase_model"] == "mokos"
    i = list(ds["probe"].values).index("P1")
    assert abs(ds["pressure"].values[0, i]) < 0.02 * scene.hydrostatic_pressure_pa("P1")
    # P2, P3 lie in the air: the gauge reads mokos air at its full eq.-13 pressure (sph/gauges.py), the calm air
    # column, so 0 after the calm state is subtracted; 1 Pa: the float32 air pressures above (0.3 Pa) plus the
    # air column's rho_A g 2h = 0.2 Pa across the kernel. Before, the gauge read the mechanical P - X, +a' rho^2
    # (~1,545 Pa here).
    for g in ("P2", "P3"):
        assert abs(ds["pressure"].values[0, list(ds["probe"].values).index(g)]) < 1.0, g


def test_config_and_cli_two_phase():
    with pytest.raises(ValueError, match="air_cohesion"):
        sph.RunConfig.flat(phases=2, two_phase="riemann", air_cohesion=5.0).validate()
    with pytest.raises(ValueError, match="dbc"):
        sph.RunConfig.flat(phases=2, boundary="mdbc").validate()
    for bad in (dict(phases=3), dict(two_phase="vof"), dict(gamma_air=0.5), dict(rho_band_air=1.5),
                dict(background_pressure=-1.0), dict(air_isolated_phi=0.0), dict(coefh_two_phase=-1.0)):
        with pytest.raises(ValueError):
            sph.RunConfig.flat(**bad).validate()
    import tyro

    from sph.cli import RunArgs

    a = tyro.cli(RunArgs, args=["p25-rest", "--phases", "2", "--two-phase", "mokos"],
                 config=(tyro.conf.OmitArgPrefixes,))
    assert a.config.two_phase.phases == 2 and a.config.two_phase.two_phase == "mokos"


def test_riemann_dt_equals_single_phase():
    """The cheap variant runs at the single-phase dt at the same h and coefsound (docs Sec. 2.2); mokos' air sets
    dt = CFL h / c_A (eq. 18-20, Table 6 sound speeds 478 vs 65 sqrt(g d))."""
    scene = sloshing.scene.load("p25-sway-1.08hz-6.52mm")
    base = dict(dim=2, dp=0.005, device="cpu", progress=False, end_time=0.01)
    s1 = sph.make_solver(scene, sph.RunConfig.flat(coefh=0.95, coefsound=65.0, **base))
    s2 = sph.make_solver(scene, sph.RunConfig.flat(phases=2, two_phase="riemann", **base))
    s3 = sph.make_solver(scene, sph.RunConfig.flat(phases=2, two_phase="mokos", **base))
    dts = []
    for s in (s1, s2, s3):
        s.run_steps(3)
        dts.append(float(s.state.dt.numpy()[0]))
    print("dt single / riemann / mokos [us]:", np.round(np.array(dts) * 1e6, 3))
    assert dts[1] == pytest.approx(dts[0], rel=0.02)
    assert dts[2] == pytest.approx(dts[0] * 65 / 478, rel=0.05)


def test_mokos_initial_state_is_an_equilibrium():
    """The faithful model's initial state (air at its full eq.-13 pressure, hydrostatic with X removed) is a discrete
    equilibrium at the interface (docs Sec. 6.3): an air particle enters cross-phase and wall pairs with its full
    pressure, so a uniform air at the water's surface pressure feels no net pull from the cohesion. Before that fix
    the first air row above the water started at |dv/dt| = 1.2e5 m/s^2 (the cohesion edge pull 2 a' rho_A sum
    grad W, unbalanced by the water at X), about 0.3 of the scale 2 a' rho_A / h = 3.8e5 m/s^2 at p50, dp 5 mm; what
    is left is the X term on the air's 0.55 % smaller volume (a' rho_A^2 / K_A), which the bound 0.02 of the scale
    (7.6e3 m/s^2) allows."""
    scene = sloshing.scene.load("p50-rest")
    cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=0.01, phases=2,
                             two_phase="mokos")
    s = sph.make_solver(scene, cfg)
    s.interact(1)
    P, w, ai = _phase_masks(s)
    acc = np.linalg.norm(s.state.acc.numpy(), axis=1)
    scale = 2.0 * s.air_cohesion * s.materials[1].rho0_kg_m3 / s.h
    print(f"mokos t = 0: max |dv/dt| air {acc[ai].max():.4g}, water {acc[w].max():.4g} m/s^2; scale {scale:.4g}")
    assert acc[ai].max() < 0.02 * scale
    # water: before the fix the top water row felt the air's cohesion pressure a' rho_A^2 = 1.5 kPa as an
    # overpressure, 14 g (-139 m/s^2). Left: the top row's start-up error, 0.28 g (downward) without background
    # pressure: its pressure sum averages the water's P with the air's full pressure (about 0) over the half of
    # its kernel that lies in air, where the mixture pressure's slope drops from rho_W g to rho_A g (single phase
    # and riemann, whose interface state mirrors the water's pressure: 0.13 g at the walls, 0.06 g mid-tank).
    # With X = rho_W g H_tank it was 0.14 g, the X term on the air's 0.55 % smaller volume lifting the row by
    # 0.2 g; X is 0 since it froze the slosh (docs Sec. 6.5). 0.3 g bounds the former, far below the 14 g defect.
    assert acc[w].max() < 0.3 * 9.81


@pytest.mark.parametrize("wall", ["air", pytest.param("wall", marks=pytest.mark.slow)])
def test_mokos_short_run_stays_at_rest(wall):
    """The faithful model (Table 6 constants, X = rho_W g H, cohesion) for 2000 steps (5.5 ms, about 25 air acoustic
    times of the 0.105 m air column at c_A = 485 m/s) of p50-rest at dp 5 mm: no guard error, water and air
    velocities below 1 % of their sound speeds (an initial state in equilibrium to the lattice error), air densities
    within the cohesion offset a' rho0_A^2 / K_A of the initial ones. Before the fixes of docs Sec. 6.3 this case
    blew up at 4.1 ms, step 1566 (wall mode 'air', then the default; ~17 s here) and 5.0 ms, step 1897 ('wall', slow),
    water at 2-4 m/s from 2.5 ms on."""
    scene = sloshing.scene.load("p50-rest")
    cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=0.01, phases=2,
                             two_phase="mokos", air_wall_pressure=wall)
    s = sph.make_solver(scene, cfg)
    rho0 = s.particles()["rho"].astype(float)
    s.run_steps(2000)
    P, w, ai = _phase_masks(s)
    vw, va = np.linalg.norm(P["vel"][w], axis=1).max(), np.linalg.norm(P["vel"][ai], axis=1).max()
    drho_air = np.abs(P["rho"][ai] / rho0[ai] - 1).max()
    air = s.materials[1]
    print(f"mokos ({wall}) 2000 steps, t {s.time_now() * 1e3:.2f} ms, dt {float(s.state.dt.numpy()[0]) * 1e6:.2f} us:"
          f" max |v| water {vw:.4f} m/s, air {va:.4f} m/s, max |rho_air/rho_air(0) - 1| {drho_air:.2e}")
    assert s.steps_done() == 2000
    assert vw < 0.01 * s.c0 and va < 0.01 * air.c0_m_s
    assert drho_air < s.air_cohesion * air.rho0_kg_m3 ** 2 / (air.rho0_kg_m3 * air.c0_m_s ** 2)


@pytest.mark.parametrize("model", ["riemann", "mokos"])
def test_3d_two_phase_smoke(model):
    """Same code path in 3D (issue #12 item 4): a closed two-phase box, 30 steps, no guard error, y stays inside
    the tank, both phases present and in band."""
    a = 0.05
    case = sph.box_case("box3", width=2 * a, height=2 * a, fluid_width=2 * a, fluid_height=a, length=a)
    s = sph.Solver(case, sph.RunConfig.flat(dim=3, dp=a / 5, device="cpu", progress=False, phases=2,
                                            two_phase=model, coefsound_two_phase=20.0))
    s.run_steps(30)
    P, w, ai = _phase_masks(s)
    assert w.sum() == 250 and ai.sum() == 250          # 10 x 5 x 5 lattice points per phase
    assert np.all(np.abs(P["pos"][w | ai, 1]) < 0.5 * a)
    rw, ra = s.materials[0].rho0_kg_m3, s.materials[1].rho0_kg_m3
    assert np.all(np.abs(P["rho"][w] / rw - 1) < 0.2) and np.all(np.abs(P["rho"][ai] / ra - 1) < 0.5)


def _phase_masks(s):
    P = s.particles()
    fl = P["kind"] == 0
    return P, fl & (P["mat"] == 0), fl & (P["mat"] == 1)


# ------------------------------------------------------------------------------------------------ slow runs

@pytest.fixture(scope="module")
def rest_with_air():
    """p50-rest with air (docs Sec. 5.2), riemann with air_delta_interface (without it air creeps into the top water
    row, docs Sec. 6.1), dp 5 mm, coefsound 20 (as test_sph_hydrostatic.py), 1.5 s settle + 2 s record (~4.5 min):
    P1 window means of the hydrodynamic record and the closed air's mean gauge pressure (its cushion) per 0.2 s
    window, in units of rho g depth; interface, crossing and isolated-air numbers at every 0.1 s sample."""
    return _rest_with_air(air_delta_interface=True)


@pytest.fixture(scope="module", params=["self", pytest.param("self-linear", marks=pytest.mark.xfail(
    strict=True, reason="'self-linear' at rest (2026-12-25, the 2-core box): P1 +0.97 ... +1.87 % and the air at "
    "0.4-0.6 Pa pass, but the column interface strays 1.19 dp from the calm level against the bound < 1 dp "
    "('self': 1.00); strict: passing means this mark must go"))])
def rest_with_air_self(request):
    """The same case with the air reading walls as itself ('self', docs Sec. 6.6; 'self-linear', Sec. 6.8) and no
    air_delta_interface (whose one-sided delta sum makes a cushion of its own, Sec. 6.2 item 2)."""
    return _rest_with_air(air_wall_pressure=request.param)


def _rest_with_air(**opts):
    scene = sloshing.scene.load("p50-rest")
    dp, settle, window = 0.005, 1.5, 2.0
    cfg = sph.RunConfig.flat(dim=2, dp=dp, device="cpu", progress=False, end_time=settle + window, phases=2,
                             two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=20.0, **opts)
    s = sph.make_solver(scene, cfg)
    d = scene.fill_depth_m
    worst = []
    for t in np.arange(0.1, settle + window + 1e-9, 0.1):
        s.advance_to(t)
        P, w, ai = _phase_masks(s)
        x, z = P["pos"][:, 0], P["pos"][:, 2]
        zw, za = z[w].max(), z[ai].min()
        # interface per 2dp column farther than 2h from the walls: (max z water + min z air)/2
        inner = np.abs(x) < 0.15 - 2 * s.h
        zi = []
        for c0 in np.arange(-0.15, 0.15, 2 * dp):
            cw, ca = w & inner & (x >= c0) & (x < c0 + 2 * dp), ai & inner & (x >= c0) & (x < c0 + 2 * dp)
            if cw.any() and ca.any():
                zi.append(0.5 * (z[cw].max() + z[ca].min()))
        rho_air = P["rho"][ai].astype(float)
        air = s.materials[1]
        p_air = air.b_pa * ((rho_air / air.rho0_kg_m3) ** air.gamma - 1.0)
        worst.append((s.time_now(), np.abs(np.array(zi) - d).max() / dp, (zw - d) / dp, (d - za) / dp, p_air.mean(),
                      np.sum(z[ai] < d - dp)))
    worst = np.array(worst)
    ds = sph.to_dataset(s)
    t, p = ds["time"].values, ds["pressure"].values
    i = list(ds["probe"].values).index("P1")
    p_hs = scene.hydrostatic_pressure_pa("P1")
    nwin = int(round(window / 0.2))
    means = np.array([c.mean() for c in np.array_split(p[t >= settle, i], nwin)]) / p_hs
    ts, cushion = worst[:, 0], worst[:, 4]
    cush = np.array([cushion[(ts > settle + 0.2 * k + 1e-6) & (ts <= settle + 0.2 * (k + 1) + 1e-6)].mean()
                     for k in range(nwin)]) / p_hs
    print(f"P1 / (rho g d) per 0.2 s window: {np.round(100 * means, 2)} %; air cushion / (rho g d) "
          f"{np.round(100 * cush, 2)} %; P1 minus cushion {np.round(100 * (means - cush), 2)} %; max |z_int - d| / dp "
          f"{worst[:, 1].max():.2f}; max (z_water - d)/dp {worst[:, 2].max():.2f}; max (d - z_air)/dp "
          f"{worst[:, 3].max():.2f}; air particles below d - dp at the 0.5 s marks {worst[4::5, 5].astype(int)}; "
          f"mean air gauge pressure [Pa] at the 0.5 s marks {np.round(worst[4::5, 4], 2)}; {s.summary()}")
    return dict(means=means, cush=cush, worst=worst, isolated=s.air_isolated_count())


@pytest.mark.slow
def test_closed_tank_at_rest_with_air(rest_with_air):
    """The water's hydrostatics under the closed air and the interface (issue #12 item 5): P1 window means minus
    the air cushion within +-2 % of rho g depth (issue #3's tolerance), drift < 1 %; at every 0.1 s sample from the
    start the interface within one dp of the calm level, no water particle above d + dp and no air below d - dp; no
    isolated air."""
    r = rest_with_air
    means, cush, worst = r["means"], r["cush"], r["worst"]
    assert np.all(np.abs(means - cush) < 0.02)
    assert abs((means - cush)[-1] - (means - cush)[0]) < 0.01        # no drift
    assert worst[:, 1].max() < 1.0                  # interface within one dp of the calm level (issue #12)
    assert worst[:, 2].max() < 1.0 and worst[:, 3].max() < 1.0   # no water above d + dp, no air below d - dp
    assert r["isolated"] == 0


@pytest.mark.slow
def test_closed_tank_at_rest_self_walls(rest_with_air_self):
    """Issue #12 item 5 as written, with the air reading walls as itself (`air_wall_pressure: self`, an option, not
    the default: in the p25 sway it raised the air gauge at dp 5 mm and let air through a wall at dp 0.8 mm, docs
    Sec. 6.6): raw P1 window means within +-2 % of rho g depth (2026-12-25: +0.98 ... +1.75 %, the air at 0.5-1.4 Pa),
    the interface and crossing bounds of test_closed_tank_at_rest_with_air, no isolated air."""
    r = rest_with_air_self
    assert np.all(np.abs(r["means"]) < 0.02)
    assert r["worst"][:, 1].max() < 1.0                  # interface within one dp of the calm level (issue #12)
    assert r["worst"][:, 2].max() < 1.0 and r["worst"][:, 3].max() < 1.0
    assert r["isolated"] == 0


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="riemann at dp 5 mm: the closed air carries a spurious gauge pressure of "
                   "3.4-4.0 % of rho g depth (DBC wall memory read by the air, docs Sec. 6.2), so raw P1 reads "
                   "+4.2 ... +4.6 % ('self' walls meet it at rest, test above, but are not the default); strict: passing "
                   "means the cause is fixed and this mark must go")
def test_closed_tank_at_rest_p1_issue_criterion(rest_with_air):
    """Issue #12 item 5, as written: P1 within +-2 % of rho g depth with the mixture pressure, X removed. What the
    gauge must read: the probe contract subtracts the calm state (sloshing.probes.CALM_DEFINITION; for phases 2
    Scene.calm_pressure_pa = rho_W g (d - z) below the surface, the air column above it), and the air of a closed tank
    at rest keeps the pressure it was closed with (its mass and volume do not change), so the record must read 0:
    every 0.2 s window mean within +-0.02 rho g depth, the raw record with no correction for the air."""
    assert np.all(np.abs(rest_with_air["means"]) < 0.02)


DATA = Path(__file__).resolve().parent.parent / "data" / "reference" / "dambreak" / "martin_moyce_1952_a2.25in.csv"
A_MM = 2.25 * 0.0254


def _martin_moyce_dambreak():
    """Martin & Moyce (1952) data for T* <= 3, g, the time scale sqrt(2 g / a) and the closed 6a x 3a box case."""
    rows = [r for r in DATA.read_text().splitlines() if r.strip() and not r.startswith("#")][1:]
    data = np.array([[float(v) for v in r.split(",")] for r in rows])
    data = data[data[:, 0] <= 3.0]
    g = 9.81
    ts = math.sqrt(2 * g / A_MM)
    case = sph.box_case("dambreak", width=6 * A_MM, height=3 * A_MM, fluid_width=A_MM, fluid_height=2 * A_MM,
                        g=g, end_time=3.05 / ts)
    return data, g, ts, case


@pytest.mark.slow
def test_two_phase_dambreak_front():
    """Dam break with the box filled with air (docs Sec. 5.3), riemann, a/dp = 20, coefsound 20, coefh 1.2 as
    tests/test_sph_dambreak.py: front within 10 % of Martin & Moyce (1952) for T* <= 3 (issue #3); the air's effect
    against the single-phase front at the same dp is stated (expected < 2 %: the air's dynamic pressure rho_A U^2
    ~ 5 Pa against rho_W g 2a ~ 1.1 kPa) and asserted < 5 %."""
    data, g, ts, case = _martin_moyce_dambreak()
    fronts = {}
    for phases in (1, 2):
        kw = dict(phases=2, two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=None,
                  air_isolated="count") if phases == 2 else {}
        s = sph.Solver(case, sph.RunConfig.flat(dim=2, dp=A_MM / 20, coefsound=20.0, device="cpu", progress=False,
                                                **kw))
        zs = []
        for T, _ in data:
            s.advance_to(T / ts)
            P = s.particles()
            w = (P["kind"] == 0) & (P["mat"] == 0)
            zs.append((P["pos"][w, 0].max() + 0.5 * s.model.dp + 3 * A_MM) / A_MM)
        fronts[phases] = np.array(zs)
        if phases == 2:
            summary = s.summary()
    err = fronts[2] / data[:, 1] - 1
    air = fronts[2] / fronts[1] - 1
    print("two-phase front error vs Martin & Moyce [%]:", np.round(100 * err, 1), "; air effect (2ph/1ph - 1) [%]:",
          np.round(100 * air, 2), ";", summary)
    assert np.all(np.abs(err) < 0.10)
    assert np.all(np.abs(air) < 0.05)


@pytest.mark.slow
def test_mokos_dambreak_front():
    """The faithful model on the dam break (docs Sec. 6.3; ~2 min): a/dp = 10, coefsound 20, coefh 1.2, c_A = 7.35
    c_W (Table 6's ratio 478/65), to T* = 3 without a guard error, front within 10 % of Martin & Moyce (1952) for
    T* <= 3 (issue #3). The air's effect against single phase at the same dp is printed, not asserted: measured
    +0.7 ... +4.1 % (faster), against the physical expectation of a < 2 % slow-down (docs Sec. 5.3), not explained
    yet (docs Sec. 6.3)."""
    data, g, ts, case = _martin_moyce_dambreak()
    c_w = 20.0 * math.sqrt(g * 2 * A_MM)
    fronts = {}
    for phases in (1, 2):
        kw = dict(phases=2, two_phase="mokos", coefh_two_phase=None, coefsound_two_phase=None,
                  sound_speed_air=478.0 / 65.0 * c_w, air_isolated="count") if phases == 2 else {}
        s = sph.Solver(case, sph.RunConfig.flat(dim=2, dp=A_MM / 10, coefsound=20.0, device="cpu", progress=False,
                                                **kw))
        zs = []
        for T, _ in data:
            s.advance_to(T / ts)                # raises SimulationError on a blow-up
            P = s.particles()
            w = (P["kind"] == 0) & (P["mat"] == 0)
            zs.append((P["pos"][w, 0].max() + 0.5 * s.model.dp + 3 * A_MM) / A_MM)
        fronts[phases] = np.array(zs)
    err = fronts[2] / data[:, 1] - 1
    print("mokos front error vs Martin & Moyce [%]:", np.round(100 * err, 1), "; air effect (2ph/1ph - 1) [%]:",
          np.round(100 * (fronts[2] / fronts[1] - 1), 2))
    assert np.all(np.abs(err) < 0.10)


@pytest.mark.slow
def test_mokos_p25_sway_runs():
    """The case that blew up at 4.1 ms before docs Sec. 6.3: p25 sway 1.08 Hz 6.52 mm, faithful model with Table 6
    constants, dp 5 mm, its first 0.05 s (12,800 steps, ~1 min; the tank is still in the scene's 5 s settle, so this
    is p25 at rest with the sway scene's set-up): no guard error (NaN, density band, left tank, dt collapse), no
    isolated air, the last dt within 10 % of the first (CFL h / c_A; no dt collapse)."""
    scene = sloshing.scene.load("p25-sway-1.08hz-6.52mm")
    cfg = sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, end_time=0.05, phases=2,
                             two_phase="mokos")
    s = sph.make_solver(scene, cfg)
    s.run_steps(1)
    dt0 = float(s.state.dt.numpy()[0])
    s.run()
    dt = float(s.state.dt.numpy()[0])
    P, w, ai = _phase_masks(s)
    print(f"mokos p25 sway: {s.summary()}; dt first {dt0 * 1e6:.3f} us, last {dt * 1e6:.3f} us; max |v| water "
          f"{np.linalg.norm(P['vel'][w], axis=1).max():.4f}, air {np.linalg.norm(P['vel'][ai], axis=1).max():.4f} m/s")
    assert s.time_now() >= 0.05 - 1e-9
    assert s.air_isolated_count() == 0
    assert dt > 0.9 * dt0


def _violent_roll_survives(label: str, dp: float, **two_phase):
    """p25 roll 8.66 deg (docs Sec. 5.4) with air: settle 0.2 s, ramp 0.3 s, 2 s at full amplitude. Passes when the
    run's guard raises nothing (NaN, a particle leaving the tank, a density out of band, dt collapse), both phases
    keep their particle counts, the gauges are finite and the last dt is within a factor 5 of nominal."""
    import dataclasses

    scene = sloshing.scene.load("p25-roll-1.04hz-8.66deg")
    scene = scene.with_overrides(settle_s=0.2, motion=dataclasses.replace(scene.motion, ramp_s=0.3), end_time_s=2.5)
    cfg = sph.RunConfig.flat(dim=2, dp=dp, device="cpu", progress=False, end_time=2.5, phases=2,
                             air_isolated="count", **two_phase)
    s = sph.make_solver(scene, cfg)
    s.run()                                   # raises SimulationError on NaN, escape, band or dt collapse
    P, w, ai = _phase_masks(s)
    ds = sph.to_dataset(s)
    dt = float(s.state.dt.numpy()[0])
    print(f"roll 8.66 deg {label}: {s.summary()}; final dt {dt * 1e6:.2f} us (nominal {s.dt_nominal * 1e6:.2f}); "
          f"rho water [{P['rho'][w].min():.1f}, {P['rho'][w].max():.1f}], air [{P['rho'][ai].min():.3f}, "
          f"{P['rho'][ai].max():.3f}]; isolated air {s.air_isolated_count()}")
    assert s.time_now() >= 2.5 - 1e-9
    assert w.sum() == s.n_water and ai.sum() == s.n_air
    assert np.all(np.isfinite(ds["pressure"].values))
    assert dt > 0.2 * s.dt_nominal


@pytest.mark.slow
def test_p25_roll_survives_with_air():
    """Density ratio 829 in the violent roll (_violent_roll_survives): riemann, dp 5 mm, coefsound 20."""
    _violent_roll_survives("riemann", 0.005, two_phase="riemann", coefh_two_phase=None, coefsound_two_phase=20.0)


@pytest.mark.slow
def test_p25_roll_survives_with_air_mokos():
    """The faithful model (Table 6 constants: c_W 46.5, c_A 343 m/s, X, cohesion; eqs. 10, 13) in the same roll at
    dp 10 mm (110 water and 450 air particles: a stability check, not an accuracy one), because its dt (CFL h / c_A)
    is 7x riemann's. 2026-12-22 on the shared 2-core box: passed, 321,856 steps in 606 s, final dt 7.80 us
    (nominal 7.83), water 996.8-999.8, air 1.209-1.229 kg/m^3, no isolated air."""
    _violent_roll_survives("mokos", 0.01, two_phase="mokos")


# ------------------------------------------------------------------------------------------------ GPU
@pytest.mark.gpu
@pytest.mark.skipif(not HAS_CUDA, reason="needs a CUDA device")
@pytest.mark.parametrize("model", ["riemann", "mokos"])
def test_two_phase_cpu_and_cuda_agree(model):
    """Closed two-phase box, sort_every 0, graphs of 50 steps (docs Sec. 5.5; as tests/test_sph_devices.py), at
    the single-phase tolerance. mokos after 100 steps; riemann after 50: its air next to a DBC wall amplifies
    round-off about 10x per 15 steps (docs Sec. 6.2: two CPU runs that differ only in summation order, 1 lane
    against 4, differ in velocity by 1.2e-6 m/s after 50 steps and 9.3e-3 m/s after 100), so at 100 steps no
    device can agree with the CPU better than the CPU agrees with itself; 50 steps test the kernels."""
    steps = 50 if model == "riemann" else 100
    out = {}
    for dev in ("cpu", "cuda:0"):
        case, s = _two_phase_box(device=dev, two_phase=model, steps_per_graph=50)
        s.run_steps(steps)
        out[dev] = (s.time_now(), s.steps_done(), s.particles())
    (tc, nc, Pc), (tg, ng, Pg) = out["cpu"], out["cuda:0"]
    assert nc == ng == steps and abs(tc - tg) < 1e-6 * tc
    np.testing.assert_allclose(Pg["pos"], Pc["pos"], atol=2e-6)
    for m, rho0 in ((0, 998.2), (1, 1.204)):
        sel = Pc["mat"] == m
        np.testing.assert_allclose(Pg["rho"][sel], Pc["rho"][sel], atol=1e-5 * rho0 * 10)
    np.testing.assert_allclose(Pg["vel"], Pc["vel"], atol=1e-3)


def test_isolated_air_policy_follows_the_motion():
    """air_isolated 'auto' (the default): abort in a tank at rest, count in a moving tank (sph/config.py); the
    policy the run used is in the probe file beside the count (the sway's motion starts after its 5 s settle, so
    the run spans 6 s). An explicit mode wins."""
    cases = [("p50-rest", {}, "abort", 2), ("p25-sway-1.08hz-6.52mm", {}, "count", 1),
             ("p25-sway-1.08hz-6.52mm", dict(air_isolated="abort"), "abort", 2),
             ("p50-rest", dict(air_isolated="off"), "off", 0)]
    for name, extra, policy, mode in cases:
        cfg = sph.RunConfig.flat(dim=2, dp=0.01, device="cpu", progress=False, end_time=6.0, phases=2,
                                 two_phase="riemann", **extra)
        s = sph.make_solver(sloshing.scene.load(name), cfg)
        assert s.model.params.air_isolated_mode == mode, (name, extra)
        assert sph.to_dataset(s).attrs["air_isolated_policy"] == policy, (name, extra)

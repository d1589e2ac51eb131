"""Verlet neighbour lists built on the solver's cell list (sph/cells.py) equal brute force (2D and 3D)."""
import numpy as np
import pytest
import warp as wp

import sph
from sph.cells import CellGrid, CellList, box_cell_slots, query_box
from sph.neighbours import brute_force_pairs, lists_to_pairs

wp.config.log_level = wp.LOG_WARNING


@pytest.mark.parametrize("lanes,cell", [(1, 1.0), (16, 1.0), (1, 0.5)])   # both list layouts; half-size cells
@pytest.mark.parametrize("dim", [2, 3])
def test_lists_equal_brute_force(dim, lanes, cell):
    case = sph.box_case("box", 0.1, 0.06, 0.05, 0.04, length=0.04)
    s = sph.Solver(case, sph.RunConfig.flat(dim=dim, dp=0.005 if dim == 2 else 0.008, device="cpu", progress=False,
                                       lanes=lanes, grid_cell_factor=cell))
    rng = np.random.default_rng(1)
    pos = s.state.pos.numpy()
    # disorder the fluid so that distances are not lattice values
    jitter = rng.normal(scale=0.3 * s.model.dp, size=pos.shape).astype(np.float32)
    if dim == 2:
        jitter[:, 1] = 0
    kind = s.state.kind.numpy()
    pos[kind == 0] += jitter[kind == 0]
    s.state.pos.assign(pos)
    s.refresh_packed()
    s.rebuild_lists()
    prm = s.model.params
    got = lists_to_pairs(s.state.nbr.numpy(), s.state.n_fluid.numpy(), s.state.n_bound.numpy(), bool(prm.nbr_transposed))
    ref = brute_force_pairs(pos.astype(np.float64), kind, s.model.params.r_list)
    # pairs within r_list * (1 -+ 1e-6) may differ by float32 rounding only
    d = lambda p: np.linalg.norm(pos[p[0]].astype(np.float64) - pos[p[1]])  # noqa: E731
    diff = [p for p in got ^ ref if abs(d(p) - s.model.params.r_list) > 1e-6 * s.model.params.r_list]
    assert len(ref) > 5 * s.n    # non-trivial: several neighbours per particle
    assert diff == []
    assert int(s.state.n_fluid.numpy().sum() + s.state.n_bound.numpy().sum()) == len(got)     # no particle listed twice


@wp.kernel
def _count_within(G: CellGrid, pos: wp.array(dtype=wp.vec3), r: float, count: wp.array(dtype=int)):
    """Neighbours of each point closer than r, found through the cell queries the solver's kernels use."""
    i = wp.tid()
    p = pos[i]
    n = int(0)
    c_lo, c_n = query_box(G, p, r)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        for s in range(s0, s1):
            j = G.ids[s]
            if j != i:
                d = p - pos[j]
                if wp.dot(d, d) < r * r:
                    n += 1
    count[i] = n


@pytest.mark.parametrize("device", ["cpu", pytest.param("cuda:0", marks=[pytest.mark.gpu, pytest.mark.skipif(
    wp.get_cuda_device_count() == 0, reason="no CUDA device")])])
def test_cell_list_is_a_stable_sort_and_finds_every_pair(device):
    """Points on both sides of the origin in a box wider than the hashed cells (so cells wrap): ids is a
    permutation in the order of a stable sort by hashed cell, the slot ranges hold exactly each cell's points, and
    the cell queries (query_box, box_cell_slots) find each brute-force neighbour once (up to float32 rounding at
    the radius). Two lists built one after the other keep their own answers (nothing shared: sph/cells.py)."""
    rng = np.random.default_rng(7)
    r, cell = 0.03, 0.03
    pos = rng.uniform(-0.2, 0.25, size=(600, 3)).astype(np.float32)
    other = rng.uniform(0.0, 0.1, size=(50, 3)).astype(np.float32)
    a = CellList((6, 5, 4), cell, len(pos), device)         # 0.45 m / 0.03 m = 15 cells per axis > dims: wraps
    b = CellList((4, 4, 4), cell, len(other), device)
    pos_d = wp.array(pos, dtype=wp.vec3, device=device)
    a.build(pos_d)
    b.build(wp.array(other, dtype=wp.vec3, device=device))
    ids, start, c = a.grid.ids.numpy(), a.grid.start.numpy(), a.grid.cell.numpy()
    assert sorted(ids) == list(range(len(pos)))
    np.testing.assert_array_equal(ids, np.argsort(c, kind="stable"))
    np.testing.assert_array_equal(np.diff(start), np.bincount(c, minlength=a.n_cells))
    assert sorted(b.grid.ids.numpy()) == list(range(len(other)))
    count = wp.zeros(len(pos), dtype=int, device=device)
    wp.launch(_count_within, len(pos), inputs=[a.grid, pos_d, r, count], device=device)
    got = count.numpy()
    d = np.linalg.norm(pos.astype(np.float64)[:, None, :] - pos[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    lo, hi = (d < r * (1 - 1e-6)).sum(axis=1), (d < r * (1 + 1e-6)).sum(axis=1)   # float32 rounding at r
    assert lo.sum() > 100
    assert np.all((lo <= got) & (got <= hi))      # none missed, none found twice


def test_list_rebuild_follows_displacement():
    # a particle displaced by more than 0.4 skin must trigger a rebuild (device flag)
    case = sph.box_case("box", 0.1, 0.06, 0.05, 0.03)
    s = sph.Solver(case, sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False))
    assert s.state.rebuild_flag.numpy()[0] == 0
    n0 = int(s.state.n_rebuilds.numpy()[0])
    s.run_steps(3)
    assert int(s.state.n_rebuilds.numpy()[0]) == n0      # at rest: no rebuild needed
    pos = s.state.pos.numpy()
    pos[0, 0] += 0.6 * s.skin_h * s.h
    s.state.pos.assign(pos)
    s.refresh_packed()
    s.run_steps(2)
    assert int(s.state.n_rebuilds.numpy()[0]) == n0 + 1


def _dam(rebuild, **kw):
    a = 0.05
    case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    return sph.Solver(case, sph.RunConfig.flat(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False,
                                          rebuild=rebuild, sort_every=0, **kw))


def test_fixed_interval_rebuild_matches_adaptive():
    # the CUDA-graph policy (rebuild every K steps + skin guard) gives the same flow as the adaptive one
    s1, s2 = _dam("auto"), _dam(10)
    s1.run_steps(200)
    s2.run_steps(200)
    assert s1.steps_done() == s2.steps_done() == 200
    np.testing.assert_allclose(s1.state.pos.numpy(), s2.state.pos.numpy(), atol=1e-5)


def test_skin_guard_stops_a_stale_list():
    # with a fixed interval, a particle past half the skin before the rebuild (a pair may be missing) is a
    # blow-up, not silence, whatever skin_overrun says
    s = _dam(1000)
    s.run_steps(2)
    pos = s.state.pos.numpy()
    pos[0, 0] += 0.6 * s.skin_h * s.h
    s.state.pos.assign(pos)
    s.refresh_packed()
    with pytest.raises(sph.SimulationError, match="skin"):
        s.run_steps(3)


def test_collapsed_time_step_stops_the_run_where_it_happened():
    # dt_collapse just under 1: the hydrostatically compressed fluid has a local sound speed above c0
    # (eq. 20: c_a = c0 (rho_a/rho0)^3), so the first dt is below 0.999 CFL h / c0 and must stop the run
    # at step 0 with the dt in the message (the predictor finalises dt; nothing may advance)
    case = sph.box_case("box", 0.1, 0.06, 0.05, 0.03)
    s = sph.Solver(case, sph.RunConfig.flat(dim=2, dp=0.005, device="cpu", progress=False, dt_collapse=0.999))
    pos0 = s.state.pos.numpy().copy()
    with pytest.raises(sph.SimulationError, match=r"step 0: time step collapsed; dt = "):
        s.run_steps(2)
    assert s.time_now() == 0.0
    np.testing.assert_array_equal(s.state.pos.numpy(), pos0)


def test_skin_guard_names_the_particle_that_moved_past_the_skin():
    """Fixed-interval rebuilds (the CUDA-graph mode) with a skin too thin for them and skin_overrun 'abort': the
    guard stops the run and says where (a particle and its position), not only when (the hard campaign's mDBC rolls on CUDA stopped
    with 'global')."""
    import re

    import pytest

    a = 0.05
    case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    cfg = sph.RunConfig.flat(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False, rebuild="40",
                             skin_h=0.01, skin_overrun="abort")
    s = sph.Solver(case, cfg)
    with pytest.raises(sph.SimulationError, match="skin before the scheduled rebuild") as e:
        s.advance_to(0.05)
    assert re.search(r"particle \d+ at \(x, y, z\) = \(", str(e.value)), str(e.value)


def test_skin_overrun_is_repaired_with_the_flow_of_timely_rebuilds():
    """Fixed-interval rebuilds far too rare for the flow (every 40 steps: a particle may move 0.4 skin_h h = 0.12 h
    in 39 steps of dt <= 0.2 h / c0 only below 0.015 c0 = 0.2 m/s here, and the dam-break front runs at ~1 m/s):
    each overrun is caught while no particle has moved half the skin, so the list still holds every pair; the
    lists are rebuilt, the interval halved and the run goes on. The flow must be the adaptive run's to round-off
    (same tolerance as the fixed-interval test above), and the overruns are counted. With skin_overrun =
    'abort' the first overrun stops the run and says so."""
    t_end = 0.06
    s1, s2 = _dam("auto"), _dam(40)
    s1.advance_to(t_end)
    s2.advance_to(t_end)
    assert s2.skin_overruns >= 1 and s2.rebuild_every < 40
    assert s1.steps_done() == s2.steps_done()
    np.testing.assert_allclose(s1.state.pos.numpy(), s2.state.pos.numpy(), atol=1e-5)
    a = 0.05
    case = sph.box_case("dam", width=4 * a, height=2 * a, fluid_width=a, fluid_height=a)
    s3 = sph.Solver(case, sph.RunConfig.flat(dim=2, dp=a / 10, coefsound=20.0, device="cpu", progress=False,
                                             rebuild=40, sort_every=0, skin_overrun="abort"))
    with pytest.raises(sph.SimulationError, match="moved past 0.4 of the Verlet skin before the scheduled rebuild"):
        s3.advance_to(t_end)


def test_skin_overrun_state_survives_a_restart(tmp_path):
    """The interval an overrun left and the overrun count travel in the restart file, so that a resumed run
    rebuilds when the uninterrupted one does (CPU: bit for bit)."""
    f = str(tmp_path / "r.npz")
    s1 = _dam(40)
    s1.advance_to(0.03)
    assert s1.skin_overruns >= 1
    s1.save_checkpoint(f)
    s1.advance_to(0.05)
    s2 = _dam(40)
    s2.load_checkpoint(f)
    assert (s2.rebuild_every, s2.skin_overruns) != (40, 0)
    s2.advance_to(0.05)
    assert (s2.rebuild_every, s2.skin_overruns) == (s1.rebuild_every, s1.skin_overruns)
    np.testing.assert_array_equal(s1.state.pos.numpy(), s2.state.pos.numpy())


def test_shortened_interval_relaxes_and_the_flow_stays_that_of_timely_rebuilds(tmp_path):
    """Numerics.skin_relax_steps: after an overrun halved the interval, the configured one comes back once that
    many steps pass without another, and a later overrun is repaired again. Each return is a rebuild at the
    current positions, so the flow is still the adaptive run's to round-off (the tolerance of the tests above),
    and a restart in the middle repeats the uninterrupted run bit for bit (the schedule travels in the file)."""
    t_end = 0.06
    s1, s2 = _dam("auto"), _dam(40, skin_relax_steps=30)
    s1.advance_to(t_end)
    s2.advance_to(t_end)
    assert s2.relaxations >= 1 and s2.skin_overruns > s2.relaxations - 1
    assert s1.steps_done() == s2.steps_done()
    np.testing.assert_allclose(s1.state.pos.numpy(), s2.state.pos.numpy(), atol=1e-5)
    f = str(tmp_path / "r.npz")
    s3 = _dam(40, skin_relax_steps=30)
    s3.advance_to(0.03)
    s3.save_checkpoint(f)
    s4 = _dam(40, skin_relax_steps=30)
    s4.load_checkpoint(f)
    s4.advance_to(t_end)
    assert (s4.rebuild_every, s4.skin_overruns, s4.relaxations) == (s2.rebuild_every, s2.skin_overruns, s2.relaxations)
    np.testing.assert_array_equal(s2.state.pos.numpy(), s4.state.pos.numpy())

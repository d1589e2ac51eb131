"""The interaction pass of a scheme (sph/schemes/): its neighbour sums and particle rates, launched one
of three ways (Tuning.lanes, Tuning.lane_sums):

* ``interact``        one thread per particle (lanes = 1): the whole list in one loop;
* ``interact_tiled``  one block of `lanes` threads per particle; tile reductions combine the lanes;
* ``interact_lanes`` + ``combine_lanes``  n x lanes threads in an ordinary launch (full blocks); lane l
  sums entries l, l + lanes, ... into a scratch row, and a second kernel adds the rows in lane order
  (deterministic, no atomics). ``combine_correct`` is ``combine_lanes`` followed by the corrector of the same
  particle (sph/integrator.py correct) in one kernel, for the step's second pass: the sums are done by then, so
  no thread reads a neighbour that another thread is moving (Tuning.fuse_corrector); one launch less per step.

All three give the same sums up to the order of the additions (float round-off).
"""


import warp as wp

from .eos import Material
from .integrator import correct
from .model import Clock, Lists, Params, Particles, Rates
from .motion import Motion

_CACHE = {}


def kernels(scheme):
    """The four interaction kernels of a scheme module, built once per scheme (Warp closures)."""
    if scheme in _CACHE:
        return _CACHE[scheme]
    sums_of, rates_of = scheme.neighbour_sums, scheme.particle_rates
    to_vec, from_vec, vec_t = scheme.sums_to_vec, scheme.sums_from_vec, scheme.vec_sums
    n_sums = scheme.SUMS_LEN
    max_idx = scheme.SUMS_MAX[0]            # one max-combined entry (visc_max) in the current schemes

    @wp.kernel(module="unique")
    def interact(prm: Params, mats: wp.array(dtype=Material), P: Particles, L: Lists, R: Rates, C: Clock,
                 want_dt: int, want_shift: int):
        i = wp.tid()
        rates_of(prm, mats, P, R, C, i, sums_of(prm, mats, P, L, i, 0, 1, want_shift), want_dt, want_shift)

    @wp.kernel(module="unique")
    def interact_tiled(prm: Params, mats: wp.array(dtype=Material), P: Particles, L: Lists, R: Rates, C: Clock,
                       want_dt: int, want_shift: int):
        i, lane = wp.tid()
        v = to_vec(sums_of(prm, mats, P, L, i, lane, wp.block_dim(), want_shift))
        tot = wp.tile_sum(wp.tile(v, preserve_type=True))[0]
        vmax = wp.tile_max(wp.tile(v[max_idx]))[0]
        if lane == 0:
            tot[max_idx] = vmax
            rates_of(prm, mats, P, R, C, i, from_vec(tot), want_dt, want_shift)

    @wp.kernel(module="unique")
    def interact_lanes(prm: Params, mats: wp.array(dtype=Material), P: Particles, L: Lists, lanes: int,
                       want_shift: int, part: wp.array(dtype=vec_t)):
        t = wp.tid()
        i = t // lanes
        part[t] = to_vec(sums_of(prm, mats, P, L, i, t - i * lanes, lanes, want_shift))

    @wp.func
    def lane_total(part: wp.array(dtype=vec_t), i: int, lanes: int):
        """Particle i's sums: its lanes' rows added in lane order (the max-combined entry by a max)."""
        tot = vec_t()
        vmax = float(0.0)
        for lane in range(lanes):
            q = part[i * lanes + lane]
            tot += q
            vmax = wp.max(vmax, q[max_idx])
        tot[max_idx] = vmax
        return from_vec(tot)

    @wp.kernel(module="unique")
    def combine_lanes(prm: Params, mats: wp.array(dtype=Material), P: Particles, R: Rates, C: Clock, lanes: int,
                      part: wp.array(dtype=vec_t), want_dt: int, want_shift: int):
        i = wp.tid()
        rates_of(prm, mats, P, R, C, i, lane_total(part, i, lanes), want_dt, want_shift)

    @wp.kernel(module="unique")
    def combine_correct(prm: Params, mats: wp.array(dtype=Material), P: Particles, R: Rates, C: Clock, lanes: int,
                        part: wp.array(dtype=vec_t), want_shift: int, mo: Motion, planes: wp.array(dtype=wp.vec3),
                        L: Lists):
        i = wp.tid()
        rates_of(prm, mats, P, R, C, i, lane_total(part, i, lanes), 0, want_shift)
        correct(prm, mats, mo, planes, P, R, L, C, i)

    _CACHE[scheme] = out = {"interact": interact, "interact_tiled": interact_tiled,
                            "interact_lanes": interact_lanes, "combine_lanes": combine_lanes,
                            "combine_correct": combine_correct, "n_sums": n_sums}
    return out

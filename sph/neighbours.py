"""Neighbour search: Verlet lists built from a wp.HashGrid, and a brute-force reference.

The list of particle i holds every j != i with |r_i - r_j| < r_list = 2h + skin at build time
(boundary particles keep fluid neighbours only, since DBC boundary particles interact with fluid
only). Entry k of particle i sits at nbr[k, i] (transposed, Params.nbr_transposed = 1) for the
thread-per-particle interaction, so consecutive threads read consecutive words, and at nbr[i, k]
(row-major) for the tiled one, so consecutive lanes of one particle's block do. The list stays valid while every particle has moved less than skin/2 since the build
(then no pair can have closed from >= r_list to < 2h); the integrator flags a rebuild on device
once any particle has moved more than `disp_rebuild` = 0.4 skin, leaving 0.1 skin for the motion
within one step (CFL-limited to ~0.2 h Ma << 0.1 skin).
"""
from __future__ import annotations

import numpy as np
import warp as wp

from .model import ERR_NBR_OVERFLOW, Params, raise_error


@wp.func
def nbr_at(prm: Params, nbr: wp.array2d(dtype=int), i: int, k: int):
    """Entry k of particle i's list, in the layout of Params.nbr_transposed."""
    if prm.nbr_transposed != 0:
        return nbr[k, i]
    return nbr[i, k]


@wp.func
def nbr_put(prm: Params, nbr: wp.array2d(dtype=int), i: int, k: int, j: int):
    """Store j as entry k of particle i's list (the layout of nbr_at)."""
    if prm.nbr_transposed != 0:
        nbr[k, i] = j
    else:
        nbr[i, k] = j


@wp.kernel
def build_lists(
    prm: Params,
    grid: wp.uint64,
    pos: wp.array(dtype=wp.vec3),
    kind: wp.array(dtype=int),
    nbr: wp.array2d(dtype=int),
    nbr_count: wp.array(dtype=int),
    pos_build: wp.array(dtype=wp.vec3),
    rebuild_flag: wp.array(dtype=int),
    n_rebuilds: wp.array(dtype=int),
    err: wp.array(dtype=int),
    err_pos: wp.array(dtype=wp.vec3),
    err_time: wp.array(dtype=wp.float64),
    time: wp.array(dtype=wp.float64),
    step: wp.array(dtype=int),
):
    tid = wp.tid()
    i = wp.hash_grid_point_id(grid, tid)     # visit particles in cell order (coherent queries)
    n = pos.shape[0]
    p = pos[i]
    bound_i = kind[i] != 0
    r2max = prm.r_list * prm.r_list
    cnt = int(0)
    over = int(0)
    for j in wp.hash_grid_query(grid, p, prm.r_list):
        if j != i:
            if not (bound_i and kind[j] != 0):
                d = p - pos[j]
                if wp.dot(d, d) < r2max:
                    if cnt < prm.max_nbr:
                        nbr_put(prm, nbr, i, cnt, j)
                        cnt += 1
                    else:
                        over = 1
    nbr_count[i] = cnt
    pos_build[i] = p
    if over != 0:
        raise_error(err, err_pos, err_time, time, step, ERR_NBR_OVERFLOW, i, p)
    if tid == 0:
        rebuild_flag[0] = 0
        n_rebuilds[0] = n_rebuilds[0] + 1


def brute_force_pairs(pos: np.ndarray, kind: np.ndarray, radius: float) -> set:
    """Reference: set of (i, j) pairs with |r_i - r_j| < radius, same kind rule as build_lists."""
    d = pos[:, None, :] - pos[None, :, :]
    r2 = np.einsum("ijk,ijk->ij", d, d)
    ok = r2 < radius * radius
    np.fill_diagonal(ok, False)
    bb = (kind[:, None] != 0) & (kind[None, :] != 0)
    ok &= ~bb
    i, j = np.nonzero(ok)
    return set(zip(i.tolist(), j.tolist()))


def lists_to_pairs(nbr: np.ndarray, nbr_count: np.ndarray, transposed: bool = True) -> set:
    """(i, j) pairs of the device lists (2D array in either layout, see the module doc)."""
    rows = nbr.T if transposed else nbr
    out = set()
    for i in range(nbr_count.shape[0]):
        out.update((i, int(j)) for j in rows[i, : int(nbr_count[i])])
    return out


@wp.kernel
def cell_order(grid: wp.uint64, perm: wp.array(dtype=int)):
    tid = wp.tid()
    perm[tid] = wp.hash_grid_point_id(grid, tid)


@wp.kernel
def gather_vec3(src: wp.array(dtype=wp.vec3), perm: wp.array(dtype=int), dst: wp.array(dtype=wp.vec3)):
    i = wp.tid()
    dst[i] = src[perm[i]]


@wp.kernel
def gather_float(src: wp.array(dtype=float), perm: wp.array(dtype=int), dst: wp.array(dtype=float)):
    i = wp.tid()
    dst[i] = src[perm[i]]


@wp.kernel
def gather_int(src: wp.array(dtype=int), perm: wp.array(dtype=int), dst: wp.array(dtype=int)):
    i = wp.tid()
    dst[i] = src[perm[i]]

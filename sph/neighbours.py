"""Neighbour search: Verlet lists built from the solver's cell list (sph/cells.py), and a brute-force reference.

The list of particle i holds every j != i with |r_i - r_j| < r_list = 2h + skin at build time (wall
particles keep fluid neighbours only, since DBC wall particles interact with fluid only). Fluid
neighbours fill the list from the front (entries 0 .. n_fluid-1) and wall neighbours from the back
(entries max_nbr-1 down to max_nbr-n_bound), so the pair loop knows a neighbour's kind from where it
sits and loads no kind per pair. Entry k of particle i sits at nbr[k, i] (transposed,
Params.nbr_transposed = 1) for the thread-per-particle interaction, so consecutive threads read
consecutive words, and at nbr[i, k] (row-major) for lanes, so consecutive lanes of one particle do.
The list stays valid while every particle has moved less than skin/2 since the build (then no pair
can have closed from >= r_list to < 2h); the integrator flags a rebuild on device once any particle
has moved more than `disp_rebuild` = 0.4 skin, leaving 0.1 skin for the motion within one step
(CFL-limited to ~0.2 h Ma << 0.1 skin).
"""
from __future__ import annotations

import numpy as np
import warp as wp

from .cells import CellGrid, box_cell_slots, query_box
from .model import ERR_NBR_OVERFLOW, Clock, Lists, Params, Particles, raise_error


@wp.func
def nbr_at(prm: Params, L: Lists, i: int, k: int):
    """Entry k of particle i's list, in the layout of Params.nbr_transposed."""
    if prm.nbr_transposed != 0:
        return L.nbr[k, i]
    return L.nbr[i, k]


@wp.func
def nbr_put(prm: Params, L: Lists, i: int, k: int, j: int):
    """Store j as entry k of particle i's list (the layout of nbr_at)."""
    if prm.nbr_transposed != 0:
        L.nbr[k, i] = j
    else:
        L.nbr[i, k] = j


@wp.func
def list_length(L: Lists, i: int):
    """Entries of particle i's list, fluid and wall together (iterate k < list_length with list_entry)."""
    return L.n_fluid[i] + L.n_bound[i]


@wp.func
def list_entry(prm: Params, L: Lists, i: int, k: int, n_fluid_i: int):
    """The k-th entry of particle i's list in one index range: fluid neighbours for k < n_fluid_i, then wall
    neighbours (stored from the back). Returns (neighbour index, 1 for a wall neighbour). One loop over both
    parts keeps one call site of the pair terms (smaller kernels) and the lanes' work balanced."""
    if k < n_fluid_i:
        return nbr_at(prm, L, i, k), 0
    return nbr_at(prm, L, i, prm.max_nbr - 1 - (k - n_fluid_i)), 1


@wp.kernel
def build_lists(prm: Params, G: CellGrid, pos: wp.array(dtype=wp.vec3), P: Particles, L: Lists, C: Clock):
    """Lists of all particles from the cell list (sph/cells.py), for the positions `pos` (Particles.pos, or the
    positions of the last build when a restart rebuilds them exactly); records the build positions."""
    tid = wp.tid()
    i = G.ids[tid]                            # visit particles in cell order (coherent queries)
    p = pos[i]
    bound_i = P.kind[i] != 0
    r2max = prm.r_list * prm.r_list
    nf = int(0)
    nb = int(0)
    over = int(0)
    aside_i = P.kind[i] == 2                  # KIND_ASIDE (integrator.py): in no list
    c_lo, c_n = query_box(G, p, prm.r_list)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        for s in range(s0, s1):
            j = G.ids[s]
            if j != i and not aside_i and P.kind[j] != 2:
                bound_j = P.kind[j] != 0
                if not (bound_i and bound_j):
                    d = p - pos[j]
                    if wp.dot(d, d) < r2max:
                        if nf + nb < prm.max_nbr:
                            if bound_j:
                                nbr_put(prm, L, i, prm.max_nbr - 1 - nb, j)
                                nb += 1
                            else:
                                nbr_put(prm, L, i, nf, j)
                                nf += 1
                        else:
                            over = 1
    L.n_fluid[i] = nf
    L.n_bound[i] = nb
    L.pos_build[i] = p
    if over != 0:
        raise_error(C, ERR_NBR_OVERFLOW, i, p)
    if tid == 0:
        C.rebuild_flag[0] = 0
        C.n_rebuilds[0] = C.n_rebuilds[0] + 1


@wp.func
def _box_candidates(G: CellGrid, c_lo: wp.vec3i, c_n: wp.vec3i):
    """Candidates (slots) of a query box: the particles of all its cells, in visiting order."""
    total = int(0)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        total += s1 - s0
    return total


@wp.func
def _lane_span(total: int, lanes: int, lane: int):
    """The candidates [lo, hi) of one lane: equal contiguous shares of the box's candidate sequence, so that the
    lanes' matches, put one after the other in lane order, are the one-thread build's list (same order)."""
    share = (total + lanes - 1) // lanes
    lo = wp.min(lane * share, total)
    return lo, wp.min(lo + share, total)


@wp.func
def _scan_span(prm: Params, G: CellGrid, pos: wp.array(dtype=wp.vec3), P: Particles, L: Lists, i: int, p: wp.vec3,
               bound_i: bool, c_lo: wp.vec3i, c_n: wp.vec3i, lo: int, hi: int, write: int, off_f: int, off_b: int):
    """Matches among candidates [lo, hi) of particle i's box (build_lists' pair rule): counts of fluid and wall
    neighbours; with ``write``, also stores them from entry off_f (fluid, forwards) and off_b (wall, from the
    back). One flat loop over the span, a cursor stepping through the cells: every lane of a warp runs the same
    number of iterations (a loop per cell would run each cell's whole length in any lane that has a part of it)."""
    r2max = prm.r_list * prm.r_list
    nf = int(0)
    nb = int(0)
    kc = int(0)
    s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
    base = int(0)                              # candidate index of slot s0
    for c in range(lo, hi):
        while c - base >= s1 - s0:
            base += s1 - s0
            kc += 1
            s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        j = G.ids[s0 + c - base]
        if j != i and P.kind[j] != 2:
            bound_j = P.kind[j] != 0
            if not (bound_i and bound_j):
                d = p - pos[j]
                if wp.dot(d, d) < r2max:
                    if bound_j:
                        if write != 0:
                            nbr_put(prm, L, i, prm.max_nbr - 1 - (off_b + nb), j)
                        nb += 1
                    else:
                        if write != 0:
                            nbr_put(prm, L, i, off_f + nf, j)
                        nf += 1
    return nf, nb


@wp.kernel
def count_list_lanes(prm: Params, G: CellGrid, pos: wp.array(dtype=wp.vec3), P: Particles, L: Lists, lanes: int,
                     counts: wp.array(dtype=wp.vec2i)):
    """The list build split over `lanes` threads per particle, first pass: each lane counts the fluid and wall
    matches in its share of the candidates (_lane_span) into counts[q lanes + lane] (q: the particle's place in
    cell order)."""
    t = wp.tid()
    q = t // lanes
    lane = t - q * lanes
    i = G.ids[q]
    nf = int(0)
    nb = int(0)
    if P.kind[i] != 2:                          # KIND_ASIDE: in no list
        p = pos[i]
        c_lo, c_n = query_box(G, p, prm.r_list)
        lo, hi = _lane_span(_box_candidates(G, c_lo, c_n), lanes, lane)
        nf, nb = _scan_span(prm, G, pos, P, L, i, p, P.kind[i] != 0, c_lo, c_n, lo, hi, 0, 0, 0)
    counts[t] = wp.vec2i(nf, nb)


@wp.kernel
def fill_list_lanes(prm: Params, G: CellGrid, pos: wp.array(dtype=wp.vec3), P: Particles, L: Lists, C: Clock,
                    lanes: int, counts: wp.array(dtype=wp.vec2i)):
    """Second pass: each lane writes its matches after those of the lanes before it (the one-thread build's
    entries, in its order); lane 0 writes the counts and the build position. An overflowing list writes no
    entries (the run stops on ERR_NBR_OVERFLOW)."""
    t = wp.tid()
    q = t // lanes
    lane = t - q * lanes
    i = G.ids[q]
    p = pos[i]
    off_f = int(0)
    off_b = int(0)
    tot_f = int(0)
    tot_b = int(0)
    for k in range(lanes):
        c = counts[q * lanes + k]
        if k < lane:
            off_f += c[0]
            off_b += c[1]
        tot_f += c[0]
        tot_b += c[1]
    over = tot_f + tot_b > prm.max_nbr
    if not over and P.kind[i] != 2:
        c_lo, c_n = query_box(G, p, prm.r_list)
        lo, hi = _lane_span(_box_candidates(G, c_lo, c_n), lanes, lane)
        _scan_span(prm, G, pos, P, L, i, p, P.kind[i] != 0, c_lo, c_n, lo, hi, 1, off_f, off_b)
    if lane == 0:
        if over:
            L.n_fluid[i] = 0
            L.n_bound[i] = 0
            raise_error(C, ERR_NBR_OVERFLOW, i, p)
        else:
            L.n_fluid[i] = tot_f
            L.n_bound[i] = tot_b
        L.pos_build[i] = p
    if t == 0:
        C.rebuild_flag[0] = 0
        C.n_rebuilds[0] = C.n_rebuilds[0] + 1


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


def lists_to_pairs(nbr: np.ndarray, n_fluid: np.ndarray, n_bound: np.ndarray, transposed: bool = True) -> set:
    """(i, j) pairs of the device lists (2D array in either layout, fluid entries at the front and wall
    entries at the back, see the module doc)."""
    rows = nbr.T if transposed else nbr
    width = rows.shape[1]
    out = set()
    for i in range(n_fluid.shape[0]):
        out.update((i, int(j)) for j in rows[i, : int(n_fluid[i])])
        out.update((i, int(j)) for j in rows[i, width - int(n_bound[i]):])
    return out


@wp.kernel
def cell_order(G: CellGrid, perm: wp.array(dtype=int)):
    tid = wp.tid()
    perm[tid] = G.ids[tid]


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

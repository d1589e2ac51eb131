"""Modified dynamic boundary conditions, mDBC (English et al. 2022, Comp. Part. Mech. 9:911-925,
doi:10.1007/s40571-021-00403-3), as an option beside plain DBC (Crespo et al. 2007).

Each boundary particle b has a ghost node g, its mirror image across the wall into the fluid
(`ghost_nodes`, tank frame; it moves rigidly with the tank). At the start of every step (and,
with `mdbc_corrector`, again at the half step, DualSPHysics' MdbcCorrector) the fluid density
around g is fitted to first order (Liu & Liu 2006 kernel-gradient correction):

    [ rho_g, grad rho_g ] = A^-1 [ sum_j m_j W_gj,  sum_j m_j grad_g W_gj ],
                          (solved for rho - rho0, i.e. with (rho_j - rho0) V_j in place of m_j,
                           which is the same in exact arithmetic and keeps float32 digits)
    A = sum_j V_j [ W_gj            (r_j - r_g) W_gj           ]
                  [ grad_g W_gj     (r_j - r_g) (x) grad_g W_gj ],   V_j = m_j / rho_j,

over fluid particles j within 2h of g, and extrapolated back to the particle:

    rho_b = rho_g + (r_b - r_g) . grad rho_g.

If |det A| < 1e-3 (too few fluid neighbours for a gradient, e.g. near the free surface) the
zeroth-order Shepard value rho_b = sum m_j W_gj / sum V_j W_gj is used; with no fluid at all
rho_b = rho0. These are DualSPHysics' choices (JSphGpu_mdbc, "DBC vel=0" slip mode: boundary
velocity stays the wall velocity). The boundary pressure then follows from the Tait EOS; the
boundary's own continuity equation is not used.

The result is clamped to the density band the fluid itself must stay in ([(1 - rho_band), (1 + rho_band)]
rho0, Numerics.rho_band; the air's band for air walls): the fit is a first-order extrapolation of fluid
densities, so a value beyond the fluid's own band carries no state of the fluid, only the conditioning of
a one-sided, sparse ghost neighbourhood. Unclamped, such a fit stopped a 2D p25 sway (dp 5 mm, coefsound 20,
mDBC) at t = 10.84 s with a negative time-step bound, -4.6e-12 s, which a local sound speed c0 (rho/rho0)^3
(eq. 20) gives for a wall density near -500 rho0, 45 ms after a fluid particle of the run-up sheet at the
right wall had left its band.

The floor of that clamp is a choice (Physics.mdbc_density_floor). 'band' (default) keeps the band's lower edge,
so a wall can read below rho0, i.e. a negative Tait pressure that pulls fluid towards it. 'rho0' is DualSPHysics'
own mDBC floor (v5.0, English et al. 2022: the wall density is kept at max(rho, rho0) "to prevent absorption of
fluid particles by boundaries", JSphCpu::ComputeVelrhoBound; v5.4's mDBC2 keeps it for sparse support): a wall
pushes, never pulls. In the violent rolls at dp 5 mm a thin run-up jet leaves the ghost neighbourhood sparse, the
fit reads low, and with 'band' a jet particle is squeezed out of its density band against the wall (p25 8.66 deg
roll: the first stray at 8.365 s); with 'rho0' that roll runs 35 s (docs/results/hard/README.md). At rest (p50,
dp 5 mm, 5 s; docs/results/hard/floor/rest-p50-mdbc-*.txt) 'rho0' reads P1 within -0.75 ... +0.57 % of rho g d in
a slow swing (first to last 0.2 s window -1.27 points; its first 2 s -1.07) against -0.07 ... +0.72 % (+0.26) for
'band'; tests/test_sph_hydrostatic.py's drift bound is 1 point. So 'band' stays the default (it keeps a tank at rest
still) and a violent case names 'rho0' (the hard campaign runs both: mDBC with 'band' stops at 9.8 / 10.4 s, with
'rho0' it runs 35 s, on CUDA as on the CPU).

In 2D (x-z plane, y = 0) the y row and column of A are replaced by identity, so the same 4 x 4
solve gives the 3 x 3 result.
"""
from __future__ import annotations

import numpy as np
import warp as wp

from .cells import CellGrid, box_cell_slots, query_box
from .eos import Material, tait_pressure
from .geometry import inward_planes, wall_distance
from .kernels import wendland_f, wendland_w
from .model import Clock, Params, Particles, density_band, pack_pr
from .motion import Motion, motion_sample_q, rigid_pos


def ghost_nodes(bound_xyz: np.ndarray, polygon: np.ndarray, length_m: float, dim: int, dp: float) -> np.ndarray:
    """Tank-frame ghost node of each boundary particle: its mirror through the nearest wall point.

    The wall is the section polygon (and the end walls y = +-L/2 in 3D). A particle outside the
    polygon is mirrored through its nearest boundary point (an edge point, or the vertex at a
    corner, as for DualSPHysics' corner normals). Staircase particles of sloped walls can lie just
    inside the polygon or on it (wall distance in [0, dp/2)); their ghost is put one dp further in along
    the nearest edge's inward normal, so that it sits in the fluid.
    """
    poly = np.asarray(polygon, dtype=float)
    b = np.asarray(bound_xyz, dtype=float)
    xz = b[:, [0, 2]]
    p0 = poly
    e = np.roll(poly, -1, axis=0) - p0
    ee = np.sum(e * e, axis=1)
    normals = inward_planes(poly)[:, :2]
    ghost = b.copy()
    chunk = 200_000
    for s in range(0, len(b), chunk):
        q = xz[s:s + chunk]
        t = np.clip(np.einsum("pkc,kc->pk", q[:, None, :] - p0[None], e) / ee[None], 0.0, 1.0)
        proj = p0[None] + t[..., None] * e[None]
        d2 = np.sum((q[:, None, :] - proj) ** 2, axis=2)
        k = np.argmin(d2, axis=1)
        pw = proj[np.arange(len(q)), k]
        inside = wall_distance(q, poly) >= -1e-6 * dp     # on or just inside the wall
        g = np.where(inside[:, None], q + dp * normals[k], 2.0 * pw - q)
        ghost[s:s + chunk, 0] = g[:, 0]
        ghost[s:s + chunk, 2] = g[:, 1]
    if dim == 3:
        half = 0.5 * length_m
        y = b[:, 1]
        ghost[:, 1] = np.where(np.abs(y) > half, np.sign(y) * 2.0 * half - y, y)
    else:
        ghost[:, 1] = 0.0
    return ghost


@wp.kernel
def mdbc_density(prm: Params, mats: wp.array(dtype=Material), mo: Motion, G: CellGrid, P: Particles, C: Clock,
                 dt_fraction: float):
    """Boundary density and pressure from the ghost-node fit (module doc), at t + dt_fraction dt."""
    i = wp.tid()
    if P.kind[i] == 0:
        return
    q = motion_sample_q(mo, C.time[0] + wp.float64(dt_fraction * C.dt[0]))
    g = rigid_pos(P.ghost[i], q, mo.axis_z)
    h = prm.h
    mat = mats[P.mat[i]]
    rho_ref = mat.rho0
    A = wp.mat44(0.0)
    rhs = wp.vec4(0.0)
    c_lo, c_n = query_box(G, g, prm.r_list)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        for s in range(s0, s1):
            j = G.ids[s]
            if P.kind[j] == 0:
                dgj = g - P.pos[j]
                r2 = wp.dot(dgj, dgj)
                if r2 < 4.0 * h * h:
                    qq = wp.sqrt(r2) / h
                    w = wendland_w(qq, prm.ad)
                    gw = dgj * wendland_f(qq, prm.ad, h)        # grad_g W_gj
                    rhoj = P.rho[j]
                    vj = mats[P.mat[j]].mass / rhoj
                    x = -dgj                                     # r_j - r_g
                    test = wp.vec4(w, gw[0], gw[1], gw[2])
                    basis = wp.vec4(1.0, x[0], x[1], x[2])
                    A += wp.outer(test, basis) * vj
                    rhs += test * ((rhoj - rho_ref) * vj)   # fit rho - rho0: float32 keeps the small part
    r = rho_ref
    if prm.dim == 2:
        A[2, 2] = 1.0
        rhs[2] = 0.0
    det = wp.determinant(A)
    if wp.abs(det) >= prm.mdbc_det_min:
        sol = wp.inverse(A) * rhs                            # (rho_g - rho0, grad rho_g)
        r = rho_ref + sol[0] + wp.dot(P.pos[i] - g, wp.vec3(sol[1], sol[2], sol[3]))
    elif A[0, 0] > 0.0:
        r = rho_ref + rhs[0] / A[0, 0]
    lo, hi = density_band(prm, P.mat[i])
    floor = (1.0 - lo) * rho_ref
    if prm.mdbc_floor_rho0 == 1:
        floor = rho_ref                                      # module doc: no suction from a wall
    r = wp.clamp(r, floor, (1.0 + hi) * rho_ref)           # module doc: the fit is bounded by the fluid's band
    prs = tait_pressure(r, mat)
    P.rho[i] = r
    P.prs[i] = prs
    P.pr[i] = pack_pr(P.pos[i], r)
    vv = P.vp[i]
    vv[3] = prs
    P.vp[i] = vv

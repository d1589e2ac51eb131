"""Particle interactions: continuity (eq. 11), momentum (eq. 9), time-step bound (eqs. 18-20).

For a fluid particle a (sum over list neighbours b within 2h, r_ab = r_a - r_b, v_ab = v_a - v_b,
grad_a W_ab = F_ab r_ab, F_ab <= 0, see kernels.py):

  momentum (eq. 9):   dv_a/dt = - sum_b m_b ( (P_a + P_b)/(rho_a rho_b) + Pi_ab ) grad_a W_ab + g
  viscosity (Monaghan 1992):  Pi_ab = -alpha cbar mu_ab / rhobar  if v_ab.r_ab < 0 else 0,
                              mu_ab = h v_ab.r_ab / (r_ab^2 + 0.01 h^2)
  continuity (eq. 11): drho_a/dt = sum_b m_b v_ab.grad_a W_ab
                       + 2 delta h c0 sum_b psi_ab (r_ba . grad_a W_ab)/|r_ab|^2 m_b/rho_b   (fluid b only)

  SIGN: the diffusive (stable) form uses r_ba = r_b - r_a, i.e. (r_ba . grad_a W_ab)/|r_ab|^2 = -F_ab >= 0,
  so a particle denser than its neighbours loses density. The paper prints r_ab, which is
  anti-diffusive with its (rho_b - rho_a) (a prototype blew up in ~200 steps);
  tests/test_sph_physics.py::test_delta_term_diffuses pins the sign.
  psi_ab = rho_b - rho_a                          (Molteni & Colagrossi 2009, doi:10.1016/j.cpc.2008.12.004)
  psi_ab = (rho_b - rho_a) - rho^H_ba,            (Fourtakas et al. 2019, doi:10.1016/j.compfluid.2019.06.009)
           rho^H_ba = rho0 [ (1 + rho0 g z_ab / b)^(1/gamma) - 1 ],  z_ab = z_a - z_b (hydrostatic part removed)

Near walls (DualSPHysics `DELTA_Dynamic`, the default with DBC): the delta term is dropped for
fluid particles that have boundary neighbours, since its fluid-only sum is truncated there and
drives a steady density (pressure) drift next to the wall; `delta_near_boundary=True` keeps it
(DualSPHysics `DELTA_DynamicExt`).

Boundary (DBC, Crespo et al. 2007): a boundary particle evolves its density by the continuity
sum over fluid neighbours only (its list holds fluid particles only); its position is prescribed.

Time step (eqs. 18-20, Monaghan & Kos 1999): dt = CFL min(dt_f, dt_cv),
  dt_f = min_a sqrt(h/|f_a|),  dt_cv = min_a h / (c_a + max_b |h v_ab.r_ab/(r_ab^2 + eta^2)|),
with c_a the local Tait sound speed. Reduced on device with atomic_min into dt_min[0].

Shifting (Lind et al. 2012, DualSPHysics form): grad C_a = sum_b (m_b/rho_b) grad_a W_ab, with
div r_a = -sum_b (m_b/rho_b) r_ab.grad_a W_ab for the free-surface test; the integrator applies
dr = -A h |v_a| dt grad C_a away from the free surface.
"""
from __future__ import annotations

import warp as wp

from .eos import sound_speed
from .model import Params, pack_pr, pack_vp, unpack_xyz
from .neighbours import nbr_at


vec11 = wp.types.vector(length=11, dtype=float)


@wp.struct
class PairSums:
    """Per-particle partial sums over neighbours (one set per thread; lanes are combined by interact_tiled or combine_lanes)."""

    acc: wp.vec3        # pressure + viscous acceleration [m/s^2]
    drho: float         # continuity sum [kg/m^3/s]
    ddiff: float        # delta-SPH sum over fluid neighbours [kg/m^3/s]
    gradc: wp.vec3      # shifting: grad C [1/m]
    divr: float         # shifting: div r [-]
    near_bound: float   # boundary neighbours seen (count)
    visc_max: float     # max_b |h v_ab.r_ab / (r_ab^2 + eta^2)| [m/s]


@wp.func
def pair_sums(prm: Params, s: PairSums, j: int, pi: wp.vec3, vi: wp.vec3, rhoi: float, inv_rhoi: float, pri: float,
              c0i: float, rho0i: float, bi: float, gammai: float, dcoef: float, fluid_i: bool, want_shift: int,
              pr: wp.array(dtype=wp.vec4), vp: wp.array(dtype=wp.vec4), mass: wp.array(dtype=float),
              mat: wp.array(dtype=int), mat_c0: wp.array(dtype=float)):
    """Add neighbour j's terms of eqs. 9, 11 (and shifting) for particle i (module doc).
    dcoef = 2 delta h c0_i (eq. 11); inv_rhoi = 1 / rho_i; one reciprocal of rho_j per pair."""
    out = s
    h = prm.h
    prj = pr[j]
    rij = pi - unpack_xyz(prj)
    r2 = wp.dot(rij, rij)
    if r2 >= 4.0 * h * h or r2 < 1.0e-18:
        return out
    t = 1.0 - 0.5 * wp.sqrt(r2) * prm.inv_h
    fac = prm.wf_coef * t * t * t              # = wendland_f(r / h): -5 alpha_D (1 - q/2)^3 / h^2
    gw = rij * fac
    vpj = vp[j]
    vij = vi - unpack_xyz(vpj)
    rhoj = wp.abs(prj[3])
    inv_rhoj = 1.0 / rhoj
    mj = prm.mass0
    c0j = c0i
    if prm.uniform_mat == 0:
        mj = mass[j]
        c0j = mat_c0[mat[j]]
    out.drho += mj * wp.dot(vij, gw)
    if fluid_i:
        vr = wp.dot(vij, rij)
        mu = h * vr / (r2 + prm.eta2)
        out.visc_max = wp.max(out.visc_max, wp.abs(mu))
        pterm = (pri + vpj[3]) * inv_rhoi * inv_rhoj
        if vr < 0.0:
            cbar = 0.5 * (c0i + c0j)
            pterm += -prm.visc_alpha * cbar * mu / (0.5 * (rhoi + rhoj))
        out.acc -= mj * pterm * gw
        if prj[3] < 0.0:
            out.near_bound += 1.0
        elif prm.delta_mode > 0:
            psi = rhoj - rhoi
            if prm.delta_mode == 2:
                # hydrostatic density difference rho^H_b - rho^H_a (Fourtakas et al. 2019)
                zab = rij[2]
                psi -= rho0i * (wp.pow(1.0 + rho0i * (-prm.gravity[2]) * zab / bi, 1.0 / gammai) - 1.0)
            # (r_ba . grad_a W_ab)/|r_ab|^2 = -fac   (diffusive sign, see module doc)
            out.ddiff += dcoef * psi * (-fac) * mj * inv_rhoj
        if want_shift != 0:
            vj = mj * inv_rhoj
            out.gradc += gw * vj
            out.divr -= vj * wp.dot(rij, gw)
    return out


@wp.func
def neighbour_sums(prm: Params, i: int, first: int, stride: int,
                   pr: wp.array(dtype=wp.vec4), vp: wp.array(dtype=wp.vec4), mass: wp.array(dtype=float),
                   mat: wp.array(dtype=int), mat_rho0: wp.array(dtype=float), mat_c0: wp.array(dtype=float),
                   mat_b: wp.array(dtype=float), mat_gamma: wp.array(dtype=float),
                   nbr: wp.array2d(dtype=int), nbr_count: wp.array(dtype=int), want_shift: int):
    """pair_sums over list entries first, first + stride, ... of particle i."""
    m = mat[i]
    pri4, vpi4 = pr[i], vp[i]
    pi, vi, rhoi, pri = unpack_xyz(pri4), unpack_xyz(vpi4), wp.abs(pri4[3]), vpi4[3]
    c0i, rho0i, bi, gammai = mat_c0[m], mat_rho0[m], mat_b[m], mat_gamma[m]
    inv_rhoi = 1.0 / rhoi
    dcoef = 2.0 * prm.delta * prm.h * c0i
    fluid_i = pri4[3] > 0.0
    s = PairSums()
    for k in range(first, nbr_count[i], stride):
        s = pair_sums(prm, s, nbr_at(prm, nbr, i, k), pi, vi, rhoi, inv_rhoi, pri, c0i, rho0i, bi, gammai, dcoef,
                      fluid_i, want_shift, pr, vp, mass, mat, mat_c0)
    return s


@wp.func
def sums_to_vec(s: PairSums):
    """A lane's partial sums as one vector (combined across lanes by a sum, visc_max by a max)."""
    return vec11(s.acc[0], s.acc[1], s.acc[2], s.drho, s.ddiff, s.gradc[0], s.gradc[1], s.gradc[2], s.divr,
                 s.near_bound, s.visc_max)


@wp.func
def sums_from_vec(tot: vec11, visc_max: float):
    """PairSums from the lane total of sums_to_vec, with the lanes' max of visc_max."""
    t = PairSums()
    t.acc = wp.vec3(tot[0], tot[1], tot[2])
    t.drho = tot[3]
    t.ddiff = tot[4]
    t.gradc = wp.vec3(tot[5], tot[6], tot[7])
    t.divr = tot[8]
    t.near_bound = tot[9]
    t.visc_max = visc_max
    return t


@wp.func
def particle_rates(prm: Params, i: int, s: PairSums, pr: wp.array(dtype=wp.vec4), mat: wp.array(dtype=int),
                   mat_rho0: wp.array(dtype=float), mat_c0: wp.array(dtype=float), mat_gamma: wp.array(dtype=float),
                   want_dt: int, want_shift: int,
                   acc: wp.array(dtype=wp.vec3), drho: wp.array(dtype=float), shift: wp.array(dtype=wp.vec3),
                   dt_min: wp.array(dtype=float)):
    """Write dv/dt, drho/dt (and shifting) of particle i from its neighbour sums s; fold its dt bound
    (eqs. 18-20) into dt_min."""
    w = pr[i][3]
    fluid_i = w > 0.0
    dr = s.drho
    a = wp.vec3(0.0, 0.0, 0.0)
    if fluid_i:
        # DualSPHysics DELTA_Dynamic: no density diffusion for fluid particles with boundary neighbours
        if s.near_bound == 0.0 or prm.delta_near_bound != 0:
            dr += s.ddiff
        a = s.acc + prm.gravity
        if want_shift != 0:
            gradc = s.gradc
            if s.divr < prm.shift_fs:
                gradc = wp.vec3(0.0, 0.0, 0.0)
            shift[i] = gradc
    acc[i] = a
    drho[i] = dr
    if want_dt != 0:
        m = mat[i]
        cand = prm.h / (sound_speed(wp.abs(w), mat_rho0[m], mat_c0[m], mat_gamma[m]) + s.visc_max)
        if fluid_i:
            fa = wp.length(a)
            if fa > 0.0:
                cand = wp.min(cand, wp.sqrt(prm.h / fa))
        if cand < dt_min[0]:
            wp.atomic_min(dt_min, 0, cand)


@wp.kernel
def pack_state(pos: wp.array(dtype=wp.vec3), vel: wp.array(dtype=wp.vec3), rho: wp.array(dtype=float),
               prs: wp.array(dtype=float), kind: wp.array(dtype=int),
               pr: wp.array(dtype=wp.vec4), vp: wp.array(dtype=wp.vec4)):
    """Refresh the packed neighbour records (State.pr, State.vp) from the state arrays."""
    i = wp.tid()
    pr[i] = pack_pr(pos[i], rho[i], kind[i] == 0)
    vp[i] = pack_vp(vel[i], prs[i])


@wp.kernel
def interact(
    prm: Params,
    pr: wp.array(dtype=wp.vec4),
    vp: wp.array(dtype=wp.vec4),
    mass: wp.array(dtype=float),
    mat: wp.array(dtype=int),
    mat_rho0: wp.array(dtype=float),
    mat_c0: wp.array(dtype=float),
    mat_b: wp.array(dtype=float),
    mat_gamma: wp.array(dtype=float),
    nbr: wp.array2d(dtype=int),
    nbr_count: wp.array(dtype=int),
    want_dt: int,
    want_shift: int,
    acc: wp.array(dtype=wp.vec3),
    drho: wp.array(dtype=float),
    shift: wp.array(dtype=wp.vec3),
    dt_min: wp.array(dtype=float),
):
    """One thread per particle (lanes = 1): its whole neighbour list in one loop."""
    i = wp.tid()
    s = neighbour_sums(prm, i, 0, 1, pr, vp, mass, mat, mat_rho0, mat_c0, mat_b, mat_gamma,
                       nbr, nbr_count, want_shift)
    particle_rates(prm, i, s, pr, mat, mat_rho0, mat_c0, mat_gamma, want_dt, want_shift, acc, drho, shift, dt_min)


@wp.kernel
def interact_tiled(
    prm: Params,
    pr: wp.array(dtype=wp.vec4),
    vp: wp.array(dtype=wp.vec4),
    mass: wp.array(dtype=float),
    mat: wp.array(dtype=int),
    mat_rho0: wp.array(dtype=float),
    mat_c0: wp.array(dtype=float),
    mat_b: wp.array(dtype=float),
    mat_gamma: wp.array(dtype=float),
    nbr: wp.array2d(dtype=int),
    nbr_count: wp.array(dtype=int),
    want_dt: int,
    want_shift: int,
    acc: wp.array(dtype=wp.vec3),
    drho: wp.array(dtype=float),
    shift: wp.array(dtype=wp.vec3),
    dt_min: wp.array(dtype=float),
):
    """One block per particle (launch_tiled, block_dim = lanes): lane l takes list entries l, l + L, ...;
    the partial sums are combined with tile reductions. On the CPU the block is one lane wide."""
    i, lane = wp.tid()
    s = neighbour_sums(prm, i, lane, wp.block_dim(), pr, vp, mass, mat, mat_rho0, mat_c0,
                       mat_b, mat_gamma, nbr, nbr_count, want_shift)
    tot = wp.tile_sum(wp.tile(sums_to_vec(s), preserve_type=True))[0]
    vmax_lane = s.visc_max + 0.0       # a value, not a struct-field reference, for wp.tile
    vmax = wp.tile_max(wp.tile(vmax_lane))[0]
    if lane == 0:
        particle_rates(prm, i, sums_from_vec(tot, vmax), pr, mat, mat_rho0, mat_c0, mat_gamma, want_dt, want_shift,
                       acc, drho, shift, dt_min)


@wp.kernel
def interact_lanes(
    prm: Params,
    lanes: int,
    pr: wp.array(dtype=wp.vec4),
    vp: wp.array(dtype=wp.vec4),
    mass: wp.array(dtype=float),
    mat: wp.array(dtype=int),
    mat_rho0: wp.array(dtype=float),
    mat_c0: wp.array(dtype=float),
    mat_b: wp.array(dtype=float),
    mat_gamma: wp.array(dtype=float),
    nbr: wp.array2d(dtype=int),
    nbr_count: wp.array(dtype=int),
    want_shift: int,
    part: wp.array(dtype=vec11),
):
    """`lanes` threads per particle in an ordinary launch (n x lanes threads, full blocks): lane l of
    particle i sums list entries l, l + lanes, ... and stores its partial sums in part[i lanes + l];
    combine_lanes adds them in lane order (deterministic, no atomics)."""
    t = wp.tid()
    i = t // lanes
    lane = t - i * lanes
    s = neighbour_sums(prm, i, lane, lanes, pr, vp, mass, mat, mat_rho0, mat_c0, mat_b, mat_gamma,
                       nbr, nbr_count, want_shift)
    part[t] = sums_to_vec(s)


@wp.kernel
def combine_lanes(
    prm: Params,
    lanes: int,
    part: wp.array(dtype=vec11),
    pr: wp.array(dtype=wp.vec4),
    mat: wp.array(dtype=int),
    mat_rho0: wp.array(dtype=float),
    mat_c0: wp.array(dtype=float),
    mat_gamma: wp.array(dtype=float),
    want_dt: int,
    want_shift: int,
    acc: wp.array(dtype=wp.vec3),
    drho: wp.array(dtype=float),
    shift: wp.array(dtype=wp.vec3),
    dt_min: wp.array(dtype=float),
):
    """Per particle: the lanes' partial sums of interact_lanes, then particle_rates."""
    i = wp.tid()
    tot = vec11()
    vmax = float(0.0)
    for lane in range(lanes):
        q = part[i * lanes + lane]
        tot += q
        vmax = wp.max(vmax, q[10])
    particle_rates(prm, i, sums_from_vec(tot, vmax), pr, mat, mat_rho0, mat_c0, mat_gamma, want_dt, want_shift,
                   acc, drho, shift, dt_min)

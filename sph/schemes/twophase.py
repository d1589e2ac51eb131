"""Two-phase (air-water) weakly compressible SPH, two models behind one switch (Params.two_phase):

* ``mokos`` (1): the model of Trimulyono, Hashimoto & Matsuda (2019) Table 6 / eqs. 9-13, after Mokos et al. 2015
  (doi:10.1016/j.cpc.2015.06.020): per-phase rho0, gamma and sound speed (air c_A ~ 343 m/s), background pressure X
  in both EOS, air cohesion 2 a' sum_{b in air} m_b grad_a W_ab (eq. 13);
* ``riemann`` (2): the cheap variant after Rezavand, Zhang & Hu 2020 (doi:10.1016/j.jcp.2019.109092): one
  artificial sound speed for both phases, the acoustic Riemann interface state (impedance-weighted pressure and
  velocity) for cross-phase pairs, no cohesion; dt is single-phase's at the same h.

Material rows: 0 water, 1 air (sph/eos.py; Params.uniform_mat = 0). Walls (DBC) store their compression in water
units (rho = rho_hat rho0_W). For a fluid particle a (k(a) its phase) and a neighbour b (docs/TWO_PHASE.md):

  momentum (M1/R1): dv_a/dt = -(2/rho_a) sum_b V_b p~_ab grad_a W_ab - sum_b m_b Pi_ab grad_a W_ab
                              + [mokos, a and b air] 2 a' sum_b m_b grad_a W_ab + g,
      p~ = (P_a + P_b)/2 within a phase, for walls and in mokos; p* = (Z_b P_a + Z_a P_b)/(Z_a + Z_b) across the
      interface in riemann; Pi with c_bar = (c0_k(a) + c0_k(b))/2, rho_bar = (rho_a + rho_b)/2 (eq. 9). mokos:
      outside air-air pairs an air particle enters with its full eq.-13 pressure P - a' rho^2 (full_pressure),
      so that the cohesion is balanced at the interface and at walls (docs Sec. 6.3, change 2).
  continuity: water a with water b (C1w) sum_b m_b v_ab . grad_a W_ab (the single-phase form), air a (C1a)
      rho_a sum_b V_b v_ab . grad_a W_ab; across the interface the volume form for both phases: mokos with v_ab
      (energy-consistent with the volume-form pressure force, docs Sec. 6.3, change 3), riemann (R2)
      rho_a V_b 2 (v_a - v*_ab) . grad W;
      delta-SPH (eq. 11) over same-phase fluid neighbours only (a density jump of 829 is not an error to diffuse),
      dropped for particles with wall neighbours (DualSPHysics DELTA_Dynamic, as single phase) and, with
      Params.air_delta_interface, for air particles with water neighbours: the interface truncates the air's
      same-phase sum as a wall does (without it riemann air creeps into the top water row at rest; with it the
      p25 8.66 deg roll at dp 5 mm blew up; water keeps delta at the interface as at a single-phase free surface,
      docs/TWO_PHASE.md Sec. 6.1).
  walls read by a: a wall particle of compression rho_hat looks like a particle of a's phase:
      rho_seen = rho_hat rho0_k(a), V_seen = dp^dim / rho_hat, m_seen = rho0_k(a) dp^dim, and
      P_seen = P_k(a)(rho_seen) (Params.air_wall_mode 0, docs Sec. 1.5), or, for air, the wall's own pressure
      P_W(rho_hat rho0_W) (mode 1, the riemann default: with mode 0 air at c_A = c_W crept down the DBC seam
      between wall and water, docs Sec. 6.1), or, for air, its own state (mode 2, 'self': rho_seen = rho_a,
      P_seen = P_a + rho_a g . r_ba, self_wall_pressure; such walls are compressed by water only; mode 3,
      'self-linear': the same with the impedance term both ways).
  walls (B1): drho_w/dt = rho_w sum_{b fluid} V_b v_wb . grad_w W_wb (volume form: air compresses walls too); in
      mokos with air_wall_mode 1 each term weighted by K_k(b)/K_W (wall_weight: a wall gains the pressure b's own
      phase would, docs Sec. 6.3, change 1).
  shifting (Lind et al. 2012): grad C over water and walls for water, over everything for air (Sec. 1.10).
  isolated air (guard, Sec. 1.9): phi_a = sum_{b water} W_ab V_b / sum_{b fluid} W_ab V_b for air a.
"""
from __future__ import annotations

import warp as wp

from ..eos import Material, tait_pressure
from ..model import ERR_AIR_ISOLATED, Clock, Lists, Params, Particles, Rates, raise_error, unpack_xyz
from ..neighbours import list_entry, list_length
from .common import density_rate, fold_dt_bound, particle_state
from ..terms import (cohesion_acc, continuity, continuity_volume, density_diffusion, fourtakas_psi,
                     interface_pressure, interface_velocity, kernel_gradient_factor, kernel_value, molteni_psi,
                     monaghan_viscosity, shifting_divergence, shifting_gradient, viscous_mu,
                     volume_pressure_acc)

SUMS_LEN = 13
SUMS_MAX = (12,)
vec_sums = wp.types.vector(length=SUMS_LEN, dtype=float)

WATER = 0
AIR = 1


@wp.struct
class PairSums:
    """Per-particle partial sums over neighbours (one set per thread; lanes are combined by the kernels)."""

    acc: wp.vec3
    """pressure + viscous (+ cohesion) acceleration [m/s^2]"""
    drho: float
    """continuity sum [kg/m^3/s]"""
    ddiff: float
    """delta-SPH sum over same-phase fluid neighbours [kg/m^3/s]"""
    gradc: wp.vec3
    """shifting: grad C [1/m]"""
    divr: float
    """shifting: div r [-]"""
    near_bound: float
    """wall neighbours seen, plus water neighbours of an air particle with Params.air_delta_interface (count):
    delta-SPH is dropped for such particles"""
    wsum: float
    """sum_{b fluid} W_ab V_b [-]"""
    wsum_water: float
    """sum_{b water} W_ab V_b [-]"""
    visc_max: float
    """max_b |mu_ab| [m/s]"""


@wp.func
def _pair(prm: Params, s: PairSums, wall_b: bool, same: bool, r_ab: wp.vec3, r2: float, v_a: wp.vec3,
          v_b: wp.vec3, rho_a: float, inv_rho_a: float, p_a: float, rho_b: float, p_b: float, m_b: float,
          vol_b: float, mat_a: Material, c0_b: float, z_b: float, water_b: bool, d_coef: float, air_a: bool,
          want_shift: int):
    """Neighbour b's terms for fluid particle a (module doc). rho_b, p_b, m_b, vol_b are as a sees b (walls:
    seen in a's phase)."""
    out = s
    f_ab = kernel_gradient_factor(prm, r2)
    gw = r_ab * f_ab
    v_ab = v_a - v_b
    z_a = mat_a.rho0 * mat_a.c0
    p_t = 0.5 * (p_a + p_b)
    if prm.two_phase == 1 and not (air_a and same and (not wall_b)):
        # mokos outside air-air pairs: an air particle enters with its full eq.-13 pressure (cohesion included)
        p_t = 0.5 * (full_pressure(prm, p_a, rho_a, air_a) + full_pressure(prm, p_b, rho_b, (not wall_b) and (not water_b)))
    v_rel = v_ab
    if (not same) and prm.two_phase == 2:
        p_t = interface_pressure(p_a, p_b, z_a, z_b)
        v_rel = (v_a - interface_velocity(v_a, v_b, z_a, z_b)) * 2.0
    if air_a or (not same):
        # (C1a), (R2); mokos water next to air too: its pressure does work on the pair's relative motion, so its
        # continuity must see the air's volume (with the mass form the X part of that work went unaccounted)
        out.drho += continuity_volume(rho_a, vol_b, v_rel, gw)
    else:
        out.drho += continuity(m_b, v_ab, gw)                        # (C1w): water keeps the mass form
    vr = wp.dot(v_ab, r_ab)
    mu = viscous_mu(prm, vr, r2)
    out.visc_max = wp.max(out.visc_max, wp.abs(mu))
    acc = volume_pressure_acc(p_t, inv_rho_a, vol_b, gw)
    if vr < 0.0:
        acc -= gw * (m_b * monaghan_viscosity(prm, mu, 0.5 * (mat_a.c0 + c0_b), rho_a, rho_b))
    if air_a and same and (not wall_b) and prm.two_phase == 1:
        acc += cohesion_acc(prm.air_cohesion, m_b, gw)
    out.acc += acc
    if wall_b:
        out.near_bound += 1.0
    else:
        if air_a and (not same) and prm.air_delta_interface != 0:
            out.near_bound += 1.0        # the interface truncates the air's delta support as a wall does
        w = kernel_value(prm, r2) * vol_b
        out.wsum += w
        if water_b:
            out.wsum_water += w
        if same and prm.delta_mode > 0:
            psi = molteni_psi(rho_a, rho_b)
            if prm.delta_mode == 2:
                psi = fourtakas_psi(prm, rho_a, rho_b, r_ab[2], mat_a)
            out.ddiff += density_diffusion(d_coef, psi, f_ab, m_b, 1.0 / rho_b)
    if want_shift != 0 and (air_a or same or wall_b):
        out.gradc += shifting_gradient(vol_b, 1.0, gw)
        out.divr += shifting_divergence(vol_b, 1.0, r_ab, gw)
    return out


@wp.func
def full_pressure(prm: Params, p: float, rho: float, air: bool) -> float:
    """The full eq.-13 pressure P - a' rho^2 of an air particle (its stored mechanical pressure p less the
    cohesion part), p itself for water and walls [Pa]. mokos uses it in every pair but air-air ones: the
    air-air pairs carry the cohesion explicitly (2 a' m_b grad W), so a uniform air at rest next to water or a
    wall at the same full pressure is in discrete equilibrium (docs/TWO_PHASE.md Sec. 6.1, mokos diagnosis)."""
    if air:
        return p - prm.air_cohesion * rho * rho
    return p


@wp.func
def self_wall_pressure(prm: Params, p_a: float, rho_a: float, c_a: float, r_ab: wp.vec3, vn_ab: float) -> float:
    """'self' walls (Params.air_wall_mode 2): the pressure a wall particle b shows air particle a,
    P_b = P_a + rho_a g . (r_b - r_a) - 2 rho_a c_a min(vn_ab, 0) [Pa], vn_ab = (v_a - v_b) . r_ab / |r_ab| [m/s]:
    a's own pressure carried to b by the hydrostatic head (Adami et al. 2012 eq. 27 for one fluid neighbour,
    doi:10.1016/j.jcp.2012.05.005; the tank's acceleration left out, rho_A a_tank dp ~ 1e-3 Pa), and the mirror's
    impedance term on approach only, which makes the pair's (P_a + P_b)/2 the acoustic Riemann state of a against
    its mirror image in the wall (Zhang, Hu & Adams 2017, doi:10.1016/j.jcp.2017.02.016, wall state
    u_w = 2 u_wall - u_a, dissipation limiter 1 on compression and 0 on expansion). Without that term the air next to
    the walls of p50-rest ran away within 0.4 s (docs/TWO_PHASE.md Sec. 6.6). mokos: a's full eq.-13 pressure, since
    walls enter the pair with their pressure as it stands (full_pressure). The contact is then as stiff as the air,
    where 'wall' mode shows air a wall of the water's stiffness (K_W / K_A = 829 in riemann, Sec. 6.2).
    air_wall_mode 3 ('self-linear'): the impedance term on recession too (vn_ab > 0 lowers P_b), the linear
    acoustic state without the limiter, so that a wall pushes an approaching particle back as much as it holds a
    receding one. It does not stop the closed air's pressure from climbing in a long sway (docs/TWO_PHASE.md
    Sec. 6.8: P2 15.7 Pa over 10.5-18 s of the p25 sway at dp 5 mm, 'self' 18.0, 'wall' 2.0)."""
    p = full_pressure(prm, p_a, rho_a, True) - rho_a * wp.dot(prm.gravity, r_ab)
    if vn_ab < 0.0 or prm.air_wall_mode == 3:
        p -= 2.0 * rho_a * c_a * vn_ab
    return p


@wp.func
def wall_weight(mat_b: Material, mat_w: Material) -> float:
    """K_k(b) / K_W, K = rho0 c0^2: the weight of fluid b's compression of a wall in (B1) for mokos, so that a wall
    stored in water units gains the pressure b's own phase would (air compresses a wall as air, 15x softer than
    water; docs/TWO_PHASE.md Sec. 6.1, mokos diagnosis) [-]."""
    return (mat_b.rho0 * mat_b.c0 * mat_b.c0) / (mat_w.rho0 * mat_w.c0 * mat_w.c0)


@wp.func
def _visit(prm: Params, mats: wp.array(dtype=Material), P: Particles, s: PairSums, j: int, wall_b: bool,
           p_a: wp.vec3, v_a: wp.vec3, rho_a: float, inv_rho_a: float, prs_a: float, mat_a: Material,
           phase_a: int, d_coef: float, fluid_a: bool, want_shift: int):
    """Load neighbour j's packed records and add its terms (nothing beyond 2h)."""
    prj = P.pr[j]
    r_ab = p_a - unpack_xyz(prj)
    r2 = wp.dot(r_ab, r_ab)
    if r2 >= 4.0 * prm.h * prm.h or r2 < 1.0e-18:
        return s
    vpj = P.vp[j]
    rho_b = prj[3]
    v_b = unpack_xyz(vpj)
    out = s
    if not fluid_a:
        # wall a, fluid b (B1): volume form over both phases (rho_a is the wall's water-unit density)
        if prm.air_wall_mode >= 2 and P.mat[j] != WATER:
            return out               # 'self': the air reads no wall state, so it does not compress walls either
        mat_b = mats[P.mat[j]]
        drho_w = continuity_volume(rho_a, mat_b.mass / rho_b, v_a - v_b, r_ab * kernel_gradient_factor(prm, r2))
        if prm.two_phase == 1 and prm.air_wall_mode == 1:
            drho_w *= wall_weight(mat_b, mats[WATER])
        out.drho += drho_w
        return out
    if wall_b:
        rho_hat = rho_b / mats[WATER].rho0
        rho_seen = rho_hat * mat_a.rho0
        p_b = vpj[3]
        if phase_a != WATER and prm.air_wall_mode == 0:
            p_b = tait_pressure(rho_seen, mat_a)
        if phase_a != WATER and prm.air_wall_mode >= 2:
            rho_hat = rho_a / mat_a.rho0
            rho_seen = rho_a
            p_b = self_wall_pressure(prm, prs_a, rho_a, mat_a.c0, r_ab, wp.dot(v_a - v_b, r_ab) / wp.sqrt(r2))
        return _pair(prm, out, True, True, r_ab, r2, v_a, v_b, rho_a, inv_rho_a, prs_a, rho_seen, p_b, mat_a.mass,
                     prm.vol0 / rho_hat, mat_a, mat_a.c0, mat_a.rho0 * mat_a.c0, False, d_coef, phase_a != WATER,
                     want_shift)
    phase_b = P.mat[j]
    mat_b = mats[phase_b]
    return _pair(prm, out, False, phase_b == phase_a, r_ab, r2, v_a, v_b, rho_a, inv_rho_a, prs_a, rho_b, vpj[3],
                 mat_b.mass, mat_b.mass / rho_b, mat_a, mat_b.c0, mat_b.rho0 * mat_b.c0, phase_b == WATER, d_coef,
                 phase_a != WATER, want_shift)


@wp.func
def neighbour_sums(prm: Params, mats: wp.array(dtype=Material), P: Particles, L: Lists, i: int, first: int,
                   stride: int, want_shift: int):
    """PairSums of particle i over its list entries first, first + stride, ... (fluid, then wall entries)."""
    phase_a = P.mat[i]
    p_a, v_a, rho_a, prs_a, inv_rho_a, mat_a, d_coef, fluid_a = particle_state(prm, mats, P, i)
    s = PairSums()
    nf = L.n_fluid[i]
    for k in range(first, list_length(L, i), stride):
        j, wall = list_entry(prm, L, i, k, nf)
        s = _visit(prm, mats, P, s, j, wall != 0, p_a, v_a, rho_a, inv_rho_a, prs_a, mat_a, phase_a, d_coef, fluid_a,
                   want_shift)
    return s


@wp.func
def sums_to_vec(s: PairSums):
    """A lane's partial sums as one vector (combined across lanes by a sum, SUMS_MAX entries by a max)."""
    return vec_sums(s.acc[0], s.acc[1], s.acc[2], s.drho, s.ddiff, s.gradc[0], s.gradc[1], s.gradc[2], s.divr,
                    s.near_bound, s.wsum, s.wsum_water, s.visc_max)


@wp.func
def sums_from_vec(tot: vec_sums):
    """PairSums from the lanes' combined vector of sums_to_vec."""
    t = PairSums()
    t.acc = wp.vec3(tot[0], tot[1], tot[2])
    t.drho = tot[3]
    t.ddiff = tot[4]
    t.gradc = wp.vec3(tot[5], tot[6], tot[7])
    t.divr = tot[8]
    t.near_bound = tot[9]
    t.wsum = tot[10]
    t.wsum_water = tot[11]
    t.visc_max = tot[12]
    return t


@wp.func
def particle_rates(prm: Params, mats: wp.array(dtype=Material), P: Particles, R: Rates, C: Clock, i: int,
                   s: PairSums, want_dt: int, want_shift: int):
    """Write dv/dt, drho/dt (and the shifting direction) of particle i from its sums; fold its dt bound (with its
    own phase's sound speed, eq. 20) into Clock.dt_min; with want_dt (the first pass of a step), the isolated-air
    check (Params.air_isolated_mode)."""
    fluid_a = P.kind[i] == 0
    dr = s.drho
    a = wp.vec3(0.0, 0.0, 0.0)
    if fluid_a:
        dr = density_rate(prm, s.drho, s.ddiff, s.near_bound)
        a = s.acc + prm.gravity
        if want_shift != 0:
            gradc = s.gradc
            if P.mat[i] == WATER and s.divr < prm.shift_fs:
                gradc = wp.vec3(0.0, 0.0, 0.0)
            R.shift[i] = gradc
        if want_dt != 0 and prm.air_isolated_mode != 0 and P.mat[i] != WATER and s.wsum > 0.0:
            if s.wsum_water > prm.air_phi_max * s.wsum:
                if prm.air_isolated_mode == 2:
                    raise_error(C, ERR_AIR_ISOLATED, i, P.pos[i])
                else:
                    wp.atomic_add(C.n_air_isolated, 0, 1)
    R.acc[i] = a
    R.drho[i] = dr
    if want_dt != 0:
        fold_dt_bound(prm, mats, P, C, i, s.visc_max, a, fluid_a)

"""Single-phase weakly compressible SPH of the paper (Table 3; DualSPHysics' defaults).

For a fluid particle a (sums over list neighbours b within 2h, sph/terms.py):

  momentum (eq. 9):   dv_a/dt = - sum_b m_b ( (P_a + P_b)/(rho_a rho_b) + Pi_ab ) grad_a W_ab + g
  continuity (eq. 11): drho_a/dt = sum_b m_b v_ab.grad_a W_ab + delta-SPH over fluid neighbours b
  shifting (Lind et al. 2012): grad C_a = sum_b (m_b/rho_b) grad_a W_ab, div r_a for the free-surface test
  time step (eqs. 18-20): folded into Clock.dt_min

Near walls (DualSPHysics ``DELTA_Dynamic``, the default with DBC): the delta term is dropped for fluid
particles that have wall neighbours, since its fluid-only sum is truncated there and drives a steady
density (pressure) drift next to the wall; ``delta_near_boundary`` keeps it (``DELTA_DynamicExt``).

Wall particles (DBC, Crespo et al. 2007) evolve their density by the continuity sum over fluid
neighbours only (their lists hold fluid particles only); their positions are prescribed.
"""
from __future__ import annotations

import warp as wp

from ..eos import Material
from ..model import Clock, Lists, Params, Particles, Rates, unpack_xyz
from ..neighbours import list_entry, list_length
from .common import density_rate, fold_dt_bound, particle_state
from ..terms import (continuity, density_diffusion, fourtakas_psi, kernel_gradient_factor, molteni_psi,
                     monaghan_viscosity, pressure_gradient, shifting_divergence, shifting_gradient, viscous_mu)

SUMS_LEN = 11
SUMS_MAX = (10,)
vec_sums = wp.types.vector(length=SUMS_LEN, dtype=float)


@wp.struct
class PairSums:
    """Per-particle partial sums over neighbours (one set per thread; lanes are combined by the kernels)."""

    acc: wp.vec3
    """pressure + viscous acceleration [m/s^2]"""
    drho: float
    """continuity sum [kg/m^3/s]"""
    ddiff: float
    """delta-SPH sum over fluid neighbours [kg/m^3/s]"""
    gradc: wp.vec3
    """shifting: grad C [1/m]"""
    divr: float
    """shifting: div r [-]"""
    near_bound: float
    """wall neighbours seen (count)"""
    visc_max: float
    """max_b |mu_ab| [m/s]"""


@wp.func
def _pair(prm: Params, s: PairSums, wall_b: bool, r_ab: wp.vec3, r2: float, v_ab: wp.vec3, rho_a: float,
          inv_rho_a: float, p_a: float, rho_b: float, p_b: float, m_b: float, c_bar: float, d_coef: float,
          fluid_a: bool, want_shift: int, mat_a: Material):
    """Neighbour b's terms for particle a (module doc)."""
    out = s
    f_ab = kernel_gradient_factor(prm, r2)
    gw = r_ab * f_ab
    inv_rho_b = 1.0 / rho_b
    out.drho += continuity(m_b, v_ab, gw)
    if fluid_a:
        vr = wp.dot(v_ab, r_ab)
        mu = viscous_mu(prm, vr, r2)
        out.visc_max = wp.max(out.visc_max, wp.abs(mu))
        pterm = pressure_gradient(p_a, p_b, inv_rho_a, inv_rho_b)
        if vr < 0.0:
            pterm += monaghan_viscosity(prm, mu, c_bar, rho_a, rho_b)
        out.acc -= m_b * pterm * gw
        if wall_b:
            out.near_bound += 1.0
        elif prm.delta_mode > 0:
            psi = molteni_psi(rho_a, rho_b)
            if prm.delta_mode == 2:
                psi = fourtakas_psi(prm, rho_a, rho_b, r_ab[2], mat_a)
            out.ddiff += density_diffusion(d_coef, psi, f_ab, m_b, inv_rho_b)
        if want_shift != 0:
            out.gradc += shifting_gradient(m_b, inv_rho_b, gw)
            out.divr += shifting_divergence(m_b, inv_rho_b, r_ab, gw)
    return out


@wp.func
def _visit(prm: Params, mats: wp.array(dtype=Material), P: Particles, s: PairSums, j: int, wall_b: bool,
           p_a: wp.vec3, v_a: wp.vec3, rho_a: float, inv_rho_a: float, prs_a: float, mat_a: Material,
           d_coef: float, fluid_a: bool, want_shift: int):
    """Load neighbour j's packed records and add its terms (nothing beyond 2h)."""
    prj = P.pr[j]
    r_ab = p_a - unpack_xyz(prj)
    r2 = wp.dot(r_ab, r_ab)
    if r2 >= 4.0 * prm.h * prm.h or r2 < 1.0e-18:
        return s
    vpj = P.vp[j]
    m_b = mat_a.mass
    c_b = mat_a.c0
    if prm.uniform_mat == 0:
        mat_b = mats[P.mat[j]]
        m_b = mat_b.mass
        c_b = mat_b.c0
    return _pair(prm, s, wall_b, r_ab, r2, v_a - unpack_xyz(vpj), rho_a, inv_rho_a, prs_a, prj[3], vpj[3], m_b,
                 0.5 * (mat_a.c0 + c_b), d_coef, fluid_a, want_shift, mat_a)


@wp.func
def neighbour_sums(prm: Params, mats: wp.array(dtype=Material), P: Particles, L: Lists, i: int, first: int,
                   stride: int, want_shift: int):
    """PairSums of particle i over its list entries first, first + stride, ... (fluid, then wall entries)."""
    p_a, v_a, rho_a, prs_a, inv_rho_a, mat_a, d_coef, fluid_a = particle_state(prm, mats, P, i)
    s = PairSums()
    nf = L.n_fluid[i]
    for k in range(first, list_length(L, i), stride):
        j, wall = list_entry(prm, L, i, k, nf)
        s = _visit(prm, mats, P, s, j, wall != 0, p_a, v_a, rho_a, inv_rho_a, prs_a, mat_a, d_coef, fluid_a,
                   want_shift)
    return s


@wp.func
def sums_to_vec(s: PairSums):
    """A lane's partial sums as one vector (combined across lanes by a sum, SUMS_MAX entries by a max)."""
    return vec_sums(s.acc[0], s.acc[1], s.acc[2], s.drho, s.ddiff, s.gradc[0], s.gradc[1], s.gradc[2], s.divr,
                    s.near_bound, s.visc_max)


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
    t.visc_max = tot[10]
    return t


@wp.func
def particle_rates(prm: Params, mats: wp.array(dtype=Material), P: Particles, R: Rates, C: Clock, i: int,
                   s: PairSums, want_dt: int, want_shift: int):
    """Write dv/dt, drho/dt (and the shifting direction) of particle i from its sums; fold its dt bound into
    Clock.dt_min (atomic min)."""
    fluid_a = P.kind[i] == 0
    dr = s.drho
    a = wp.vec3(0.0, 0.0, 0.0)
    if fluid_a:
        dr = density_rate(prm, s.drho, s.ddiff, s.near_bound)
        a = s.acc + prm.gravity
        if want_shift != 0:
            gradc = s.gradc
            if s.divr < prm.shift_fs:
                gradc = wp.vec3(0.0, 0.0, 0.0)
            R.shift[i] = gradc
    R.acc[i] = a
    R.drho[i] = dr
    if want_dt != 0:
        fold_dt_bound(prm, mats, P, C, i, s.visc_max, a, fluid_a)

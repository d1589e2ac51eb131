"""Pressure gauges sampled on device (paper Sec. 4: probe 1.5 h off the wall, DualSPHysics
MeasureTool practice).

Each gauge has a tank-frame position g = wall point + gauge_offset_h * h * n (n = inward wall
normal, scene.gauge_normal); it moves rigidly with the tank. At every sample time
t_k = k / rate (default 1 kHz) the total pressure is the Shepard-normalised kernel interpolation

    p(g) = sum_b (P~_b - X_b) W(g - r_b) m_b/rho_b / sum_b W(g - r_b) m_b/rho_b

over fluid particles of every phase (two-phase: water and air, the background pressure X of each
particle's material removed, so that p is the mixture pressure of docs/TWO_PHASE.md Sec. 1.8; X = 0 single
phase), taken at the first step with t >= t_k (time offset < dt ~ 6 us, stored at the nominal t_k). P~ is the
pressure continuous across the interface: the EOS pressure, and for mokos air its full eq.-13 pressure
P - a' rho^2 (schemes.twophase.full_pressure; the Newton initial state compresses the air by a' rho^2 to carry
the cohesion, which the gauges in the air of p50-rest read as +1,575 Pa before 2026-12-24).
If the kernel sum sum_b W m_b/rho_b is below `gauge_min_kernel_sum` (0.5, DualSPHysics'
MeasureTool default) the gauge is dry: total p = 0. The probe contract (sloshing.probes) subtracts the
calm state once, so such a gauge reads minus its calm-water hydrostatic pressure when it is submerged at
rest and 0 when it lies above the calm surface.

Wave probes (scene ``wave_probes``; the probe contract's optional ``elevation_m``, sloshing/probes.py): each
is a tank-frame vertical line x = x_w (3D: at y = 0, the tank's mid-length) sampled every dp/2 from the
section's bottom to its top. At each sample time the water volume fraction

    f(z) = sum_b W(|g(z) - r_b|, h) m_b/rho_b      (water particles b only; Monaghan 1992, ARAA 30:543)

is evaluated at every line point (the same launch as the gauges: threads past the gauges), then one thread per
run scans each line from the top for the highest point where f reaches 0.5 (linear between samples) and stores
z* - d, or NaN where the line is dry or full: the definition of sloshing.probes.surface_z_m.
"""
from __future__ import annotations

import warp as wp

from .cells import CellGrid, box_cell_slots, query_box
from .eos import Material
from .kernels import wendland_w
from .model import Clock, Params, Particles, advance_clock, time_after_step
from .motion import Motion, motion_sample_q, rigid_pos
from .schemes.twophase import WATER, full_pressure


@wp.func
def sample_due(prm: Params, k: int, t: wp.float64):
    """Sample k (time k / rate) is due at device time t: it exists and t has reached it."""
    return k < prm.n_samples and wp.float64(k) * prm.sample_dt <= t + wp.float64(1.0e-12)


@wp.func
def water_fraction(prm: Params, mats: wp.array(dtype=Material), G: CellGrid, gp: wp.vec3, P: Particles):
    """f = sum_b W(|g - r_b|, h) m_b/rho_b over water particles b (material 0) [-] (module doc)."""
    h = prm.h
    f = float(0.0)
    c_lo, c_n = query_box(G, gp, prm.r_list)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        for s in range(s0, s1):
            j = G.ids[s]
            if P.kind[j] == 0 and P.mat[j] == 0:
                r = wp.length(gp - P.pos[j])
                if r < 2.0 * h:
                    f += wendland_w(r / h, prm.ad) * mats[0].mass / P.rho[j]
    return f


@wp.kernel
def sample_gauges(prm: Params, mats: wp.array(dtype=Material), mo: Motion, G: CellGrid,
                  gauge_ref: wp.array(dtype=wp.vec3), P: Particles, C: Clock, gauge_next: wp.array(dtype=int),
                  buf: wp.array2d(dtype=float), n_gauges: int, wave_ref: wp.array(dtype=wp.vec3),
                  wave_next: wp.array(dtype=int), wave_frac: wp.array(dtype=float)):
    """Total pressure at each gauge (module doc) for every sample time passed by the current step; threads
    n_gauges.. evaluate the water fraction at the wave-probe line points (wave_surface finishes them)."""
    g = wp.tid()
    t = time_after_step(C)            # launched before the clock moves (Solver.sample_gauges)
    if g >= n_gauges:
        kw = wave_next[0]
        if sample_due(prm, kw, t):
            i = g - n_gauges
            q = motion_sample_q(mo, t)
            wave_frac[i] = water_fraction(prm, mats, G, rigid_pos(wave_ref[i], q, mo.axis_z), P)
        return
    k = gauge_next[g]
    if not sample_due(prm, k, t):
        return
    q = motion_sample_q(mo, t)
    gp = rigid_pos(gauge_ref[g], q, mo.axis_z)
    h = prm.h
    num = float(0.0)
    den = float(0.0)
    c_lo, c_n = query_box(G, gp, prm.r_list)
    for kc in range(c_n[0] * c_n[1] * c_n[2]):
        s0, s1 = box_cell_slots(G, c_lo, c_n, kc)
        for s in range(s0, s1):
            j = G.ids[s]
            if P.kind[j] == 0:
                d = gp - P.pos[j]
                r = wp.length(d)
                if r < 2.0 * h:
                    mat = mats[P.mat[j]]
                    w = wendland_w(r / h, prm.ad) * mat.mass / P.rho[j]
                    num += w * (full_pressure(prm, P.prs[j], P.rho[j], P.mat[j] != WATER) - mat.background)
                    den += w
    p = float(0.0)
    if den >= prm.gauge_min_ksum:
        p = num / den
    # one step may pass several sample times only if dt > 1/rate (not the case for SPH dt ~ 1e-5 s)
    while sample_due(prm, k, t):
        buf[k, g] = p
        k += 1
    gauge_next[g] = k


@wp.func
def wave_lines(prm: Params, C: Clock, n_lines: int, line_start: wp.array(dtype=int),
               line_z: wp.array(dtype=float), d_swl: float, wave_frac: wp.array(dtype=float),
               wave_next: wp.array(dtype=int), wave_buf: wp.array2d(dtype=float)):
    t = time_after_step(C)
    k = wave_next[0]
    if not sample_due(prm, k, t):
        return
    k0 = k
    for w in range(n_lines):
        a = line_start[w]
        b = line_start[w + 1]
        e = wp.nan
        top = b - 1
        i = top
        while i >= a and wave_frac[i] < 0.5:
            i -= 1
        if i >= a and i < top:
            s = (wave_frac[i] - 0.5) / (wave_frac[i] - wave_frac[i + 1])
            e = line_z[i] + s * (line_z[i + 1] - line_z[i]) - d_swl
        k = k0
        while sample_due(prm, k, t):
            wave_buf[k, w] = e
            k += 1
    wave_next[0] = k


@wp.kernel
def wave_surface(prm: Params, C: Clock, n_lines: int, line_start: wp.array(dtype=int),
                 line_z: wp.array(dtype=float), d_swl: float, wave_frac: wp.array(dtype=float),
                 wave_next: wp.array(dtype=int), wave_buf: wp.array2d(dtype=float)):
    """One thread: for every sample time passed by the current step, each line's highest 0.5 crossing of the
    water fraction minus d (m), NaN where the line is dry or full (module doc); then the end of the step
    (advance_clock: a single-thread kernel of its own would cost the step one more launch)."""
    wave_lines(prm, C, n_lines, line_start, line_z, d_swl, wave_frac, wave_next, wave_buf)
    advance_clock(C)

"""Symplectic predictor-corrector (paper eqs. 14-17, Leimkuhler et al. 1996) with variable dt
(eqs. 18-20). Everything stays on the device: dt is reduced into dt_min[0] by the first
interaction pass, finalised by the predictor (step_dt) into dt[0], and read by later kernels; the time
t (float64, so that 35 s / 6 us steps do not lose precision) and the step counter live on device.

  predictor:  r^{n+1/2} = r^n + dt/2 v^n,   v^{n+1/2} = v^n + dt/2 F^n,   rho^{n+1/2} = rho^n + dt/2 D^n
  corrector:  v^{n+1} = v^n + dt F^{n+1/2},  r^{n+1} = r^n + dt/2 (v^n + v^{n+1})  (= eq. 17),
              rho^{n+1} = rho^n + dt D^{n+1/2}
Boundary particles: positions/velocities from the rigid tank motion at t^{n+1/2} and t^{n+1};
DBC: density as above but clamped to >= rho0 (DualSPHysics DBC, prevents fluid sticking to walls);
mDBC: density set by the ghost-node fit at the start of the step and held (boundary.py).

Blow-up checks in the corrector (first error recorded, see model.raise_error): non-finite values;
fluid density outside [(1 - band), (1 + band)] rho0 (band 0.2 default: a WCSPH run at Ma ~ 0.1
keeps |rho/rho0 - 1| ~ 1 %; 20 % means P ~ 2.6 b, a solver failure, not physics); a fluid
particle more than 2h outside the section polygon (tank frame) or outside the tank length in 3D.
"""
from __future__ import annotations

import warp as wp

from .eos import tait_pressure
from .model import ERR_DENSITY, ERR_DT, ERR_LEFT_TANK, ERR_NAN, ERR_SKIN, Params, pack_pr, pack_vp, raise_error
from .motion import Motion, motion_sample_dq, motion_sample_q, rigid_inv, rigid_pos, rigid_vel


@wp.func
def step_dt(prm: Params, dt_min: float, t: wp.float64, err0: int, stale_list: int):
    """dt = CFL min(dt_f, dt_cv) (eqs. 18-20) from the reduced bound; 0 once finished or failed, on a
    collapsed dt, or on a stale list (the caller records those errors). A pure function of values no
    thread changes during the predictor, so every thread gets the same dt."""
    d = prm.cfl * dt_min
    if t >= prm.end_time or err0 != 0 or stale_list != 0:
        return 0.0
    if d < prm.dt_floor or not wp.isfinite(d):
        return 0.0
    return d


@wp.kernel
def predictor(prm: Params, mo: Motion, time: wp.array(dtype=wp.float64), dt: wp.array(dtype=float),
              kind: wp.array(dtype=int), mat: wp.array(dtype=int), ref: wp.array(dtype=wp.vec3),
              mat_rho0: wp.array(dtype=float), mat_b: wp.array(dtype=float), mat_gamma: wp.array(dtype=float),
              acc: wp.array(dtype=wp.vec3), drho: wp.array(dtype=float),
              pos: wp.array(dtype=wp.vec3), vel: wp.array(dtype=wp.vec3), rho: wp.array(dtype=float),
              prs: wp.array(dtype=float),
              pos0: wp.array(dtype=wp.vec3), vel0: wp.array(dtype=wp.vec3), rho0: wp.array(dtype=float),
              pr: wp.array(dtype=wp.vec4), vp: wp.array(dtype=wp.vec4),
              dt_min: wp.array(dtype=float), check_skin: int, rebuild_flag: wp.array(dtype=int),
              step: wp.array(dtype=int),
              err: wp.array(dtype=int), err_pos: wp.array(dtype=wp.vec3), err_time: wp.array(dtype=wp.float64)):
    """Half step (module doc). Also finalises dt (every thread evaluates step_dt; thread 0 stores it and
    records a collapsed dt, or, with check_skin in fixed-interval rebuild mode, a particle that moved
    beyond the skin before its scheduled rebuild)."""
    i = wp.tid()
    stale = int(0)
    if check_skin != 0 and rebuild_flag[0] != 0:
        stale = 1
    t0 = time[0]
    d = step_dt(prm, dt_min[0], t0, err[0], stale)
    if i == 0:
        dt[0] = d
        dc = prm.cfl * dt_min[0]
        if stale != 0 and err[0] == 0 and t0 < prm.end_time:
            raise_error(err, err_pos, err_time, time, step, ERR_SKIN, -1, wp.vec3(0.0, 0.0, 0.0))
        elif d == 0.0 and err[0] == 0 and t0 < prm.end_time:
            raise_error(err, err_pos, err_time, time, step, ERR_DT, -1, wp.vec3(dc, 0.0, 0.0))
    if d == 0.0:
        return
    hd = 0.5 * d
    m = mat[i]
    r = rho[i]
    rho0[i] = r
    fluid = kind[i] == 0
    p1 = wp.vec3(0.0)
    v1 = wp.vec3(0.0)
    if fluid:
        p = pos[i]
        v = vel[i]
        pos0[i] = p
        vel0[i] = v
        p1 = p + v * hd
        v1 = v + acc[i] * hd
        r = r + drho[i] * hd
    else:
        th = time[0] + wp.float64(hd)
        q = motion_sample_q(mo, th)
        dq = motion_sample_dq(mo, th)
        p1 = rigid_pos(ref[i], q, mo.axis_z)
        v1 = rigid_vel(ref[i], q, dq, mo.axis_z)
        if prm.mdbc == 0:
            r = wp.max(r + drho[i] * hd, mat_rho0[m])
    P = tait_pressure(r, mat_rho0[m], mat_b[m], mat_gamma[m])
    pos[i] = p1
    vel[i] = v1
    rho[i] = r
    prs[i] = P
    pr[i] = pack_pr(p1, r, fluid)
    vp[i] = pack_vp(v1, P)


@wp.kernel
def corrector(prm: Params, mo: Motion, time: wp.array(dtype=wp.float64), dt: wp.array(dtype=float),
              kind: wp.array(dtype=int), mat: wp.array(dtype=int), ref: wp.array(dtype=wp.vec3),
              mat_rho0: wp.array(dtype=float), mat_b: wp.array(dtype=float), mat_gamma: wp.array(dtype=float),
              acc: wp.array(dtype=wp.vec3), drho: wp.array(dtype=float), shift: wp.array(dtype=wp.vec3),
              planes: wp.array(dtype=wp.vec3), half_length: float,
              pos: wp.array(dtype=wp.vec3), vel: wp.array(dtype=wp.vec3), rho: wp.array(dtype=float),
              prs: wp.array(dtype=float),
              pos0: wp.array(dtype=wp.vec3), vel0: wp.array(dtype=wp.vec3), rho0: wp.array(dtype=float),
              pos_build: wp.array(dtype=wp.vec3), rebuild_flag: wp.array(dtype=int),
              step: wp.array(dtype=int),
              err: wp.array(dtype=int), err_pos: wp.array(dtype=wp.vec3), err_time: wp.array(dtype=wp.float64),
              pr: wp.array(dtype=wp.vec4), vp: wp.array(dtype=wp.vec4), dt_min: wp.array(dtype=float)):
    i = wp.tid()
    if i == 0:
        dt_min[0] = 1.0e30          # the predictor has read it: open the next step's reduction
    d = dt[0]
    if d == 0.0:
        return
    m = mat[i]
    r = rho0[i] + drho[i] * d
    t1 = time[0] + wp.float64(d)
    q = motion_sample_q(mo, t1)
    fluid = kind[i] == 0
    p = wp.vec3(0.0)
    v1 = wp.vec3(0.0)
    if fluid:
        v0 = vel0[i]
        v1 = v0 + acc[i] * d
        p = pos0[i] + (v0 + v1) * (0.5 * d)
        if prm.shift_a > 0.0:
            p = p - shift[i] * (prm.shift_a * prm.h * wp.length(v1) * d)
        rho0i = mat_rho0[m]
        if not (wp.isfinite(p) and wp.isfinite(v1) and wp.isfinite(r)):
            raise_error(err, err_pos, err_time, time, step, ERR_NAN, i, p)
        elif r < (1.0 - prm.rho_lo) * rho0i or r > (1.0 + prm.rho_hi) * rho0i:
            raise_error(err, err_pos, err_time, time, step, ERR_DENSITY, i, p)
        else:
            pt = rigid_inv(p, q, mo.axis_z)
            out = int(0)
            margin = 2.0 * prm.h
            for k in range(prm.n_planes):
                pl = planes[k]
                if pl[0] * pt[0] + pl[1] * pt[2] + pl[2] < -margin:
                    out = 1
            if prm.dim == 3 and wp.abs(pt[1]) > half_length + margin:
                out = 1
            if out != 0:
                raise_error(err, err_pos, err_time, time, step, ERR_LEFT_TANK, i, p)
    else:
        dq = motion_sample_dq(mo, t1)
        p = rigid_pos(ref[i], q, mo.axis_z)
        v1 = rigid_vel(ref[i], q, dq, mo.axis_z)
        if prm.mdbc == 0:
            r = wp.max(r, mat_rho0[m])
        else:
            r = rho0[i]        # mDBC: the fitted density holds through the step (refit at the next step)
    P = tait_pressure(r, mat_rho0[m], mat_b[m], mat_gamma[m])
    pos[i] = p
    vel[i] = v1
    rho[i] = r
    prs[i] = P
    pr[i] = pack_pr(p, r, fluid)
    vp[i] = pack_vp(v1, P)
    dx = p - pos_build[i]
    if wp.dot(dx, dx) > prm.disp_rebuild * prm.disp_rebuild:
        rebuild_flag[0] = 1


@wp.kernel
def advance_time(time: wp.array(dtype=wp.float64), dt: wp.array(dtype=float), step: wp.array(dtype=int)):
    d = dt[0]
    if d > 0.0:
        time[0] = time[0] + wp.float64(d)
        step[0] = step[0] + 1


@wp.kernel
def init_pressure(kind: wp.array(dtype=int), mat: wp.array(dtype=int), rho: wp.array(dtype=float),
                  mat_rho0: wp.array(dtype=float), mat_b: wp.array(dtype=float), mat_gamma: wp.array(dtype=float),
                  prs: wp.array(dtype=float)):
    i = wp.tid()
    m = mat[i]
    prs[i] = tait_pressure(rho[i], mat_rho0[m], mat_b[m], mat_gamma[m])


@wp.kernel
def max_speed(kind: wp.array(dtype=int), vel: wp.array(dtype=wp.vec3), vmax: wp.array(dtype=float)):
    i = wp.tid()
    if kind[i] == 0:
        s = wp.length(vel[i])
        if s > vmax[0]:
            wp.atomic_max(vmax, 0, s)

"""Model (fixed: parameters, materials, motion, walls, gauges) and State (evolving arrays), as Warp structs.

Kernels take a handful of structs instead of dozens of arrays (the Model/State split of NVIDIA Newton):

* :class:`Params`    scalar constants of the run (smoothing length, CFL, switches);
* :class:`Particles` per-particle state (positions, velocities, densities, kinds, materials);
* :class:`Rates`     time derivatives written by the interaction pass;
* :class:`Lists`     Verlet neighbour lists (fluid neighbours first, wall neighbours from the back);
* :class:`Clock`     device scalars: time, dt, step, the rebuild flag and the first error.

Layout choice: positions and velocities are always `wp.vec3`, also in 2D, where the model lives in the
x-z plane and y == 0 for every particle (gravity, tank motion and all forces have no y component, so y
stays exactly 0). One code path and one set of compiled kernels for both dims; the cell list (sph/cells.py) takes vec3
points anyway. The dimension enters only through runtime constants (alpha_D, h = coefh sqrt(dim) dp).

A particle's kind (fluid / boundary) is the field ``Particles.kind``; its material is ``Particles.mat``,
a row of the material table (sph/eos.py). The pair loop knows a neighbour's kind from where it sits in
the list (sph/neighbours.py), so it loads no kind per pair.
"""
from __future__ import annotations

from dataclasses import dataclass

import warp as wp

from .config import KIND_ASIDE as _KIND_ASIDE
from .motion import Motion


@wp.struct
class Params:
    """Scalar constants of a run (device)."""

    dim: int
    h: float
    """smoothing length [m]"""
    ad: float
    """Wendland alpha_D [1/m^dim]"""
    inv_h: float
    """1 / h [1/m]"""
    wf_coef: float
    """-5 alpha_D / h^2: grad W = wf_coef (1 - q/2)^3 r_ab (kernels.py) [1/m^(dim+2)]"""
    cfl: float
    """CFL number [-]"""
    visc_alpha: float
    """Monaghan alpha [-]"""
    eta2: float
    """0.01 h^2 [m^2]"""
    delta: float
    """delta-SPH coefficient [-]"""
    delta_mode: int
    """0 none, 1 Molteni-Colagrossi, 2 Fourtakas et al. 2019"""
    delta_near_bound: int
    """1: delta term also for fluid particles with wall neighbours"""
    gravity: wp.vec3
    """world frame [m/s^2]"""
    r_list: float
    """Verlet list radius 2h + skin [m]"""
    disp_rebuild: float
    """rebuild once a particle moved more than this since the last build [m]"""
    disp_exact: float
    """half the skin: while every particle moved less than this since the build, no pair is missing [m]"""
    max_nbr: int
    """list capacity per particle"""
    nbr_transposed: int
    """1: entry k of particle i at nbr[k, i] (max_nbr x n); 0: nbr[i, k] (n x max_nbr)"""
    rho_lo: float
    """allowed fluid density band below rho0, relative [-]"""
    rho_hi: float
    """allowed fluid density band above rho0, relative [-]"""
    shift_a: float
    """particle shifting coefficient A (0 = off) [-]"""
    shift_fs: float
    """free-surface threshold on div(r) [-]"""
    dt_floor: float
    """dt below this: time step collapsed [s]"""
    end_time: wp.float64
    """[s]"""
    sample_dt: wp.float64
    """gauge sampling interval [s]"""
    n_samples: int
    gauge_min_ksum: float
    """Shepard sum below which a gauge is dry [-]"""
    n_planes: int
    """half-planes of the section polygon"""
    half_length: float
    """half tank length along y (3D escape test) [m]"""
    mdbc_det_min: float
    """mDBC: first-order fit when |det A| >= this, else Shepard (boundary.py)"""
    mdbc: int
    """1: boundary density from mDBC ghost nodes (no boundary continuity update)"""
    mdbc_floor_rho0: int
    """mDBC: 1 = wall density >= rho0 (no suction), 0 = the fluid's density band (boundary.py)"""
    uniform_mat: int
    """1: every particle is material 0 (the pair loop reads the material table once per particle)"""
    two_phase: int
    """two-phase model (sph/schemes/twophase.py): 0 single phase, 1 mokos (T19 Table 6), 2 riemann (R20)"""
    air_cohesion: float
    """a' of the air cohesion (T19 eq. 13 with DualSPHysics issue #441's rho_A^2) [m^5/(kg s^2)]"""
    air_phi_max: float
    """an air particle whose neighbourhood water fraction exceeds this is isolated in the water [-]"""
    air_isolated_mode: int
    """0 off, 1 count (Clock.n_air_isolated), 2 abort (ERR_AIR_ISOLATED)"""
    rho_lo_air: float
    """allowed air density band below rho0_air, relative [-]"""
    rho_hi_air: float
    """allowed air density band above rho0_air, relative [-]"""
    vol0: float
    """dp^dim, the volume of a wall particle at its rest density [m^dim]"""
    stray_mode: int
    """0: a stray fluid particle stops the run; 1: it is set aside (kind 2, parked) and counted"""
    stray_max: int
    """more set-aside particles than this stop the run (ERR_STRAYS)"""
    air_wall_mode: int
    """two-phase walls read by air: 0 pressure of the air EOS at the wall's compression, 1 the wall's (water) pressure,
    2 the air particle's own state carried to the wall by the hydrostatic head (walls then compressed by water only)"""
    air_delta_interface: int
    """two-phase: 1 drops delta-SPH for air particles with water neighbours (as for wall neighbours)"""


@wp.struct
class Particles:
    """Per-particle state (device arrays of length n)."""

    pos: wp.array(dtype=wp.vec3)
    """world position [m]"""
    vel: wp.array(dtype=wp.vec3)
    """velocity [m/s]"""
    rho: wp.array(dtype=float)
    """density [kg/m^3]"""
    prs: wp.array(dtype=float)
    """pressure [Pa]"""
    kind: wp.array(dtype=int)
    """KIND_FLUID (0) or KIND_BOUND (1)"""
    mat: wp.array(dtype=int)
    """material row (sph/eos.py)"""
    ref: wp.array(dtype=wp.vec3)
    """tank-frame reference position (boundary particles) [m]"""
    ghost: wp.array(dtype=wp.vec3)
    """tank-frame mDBC ghost node (boundary particles) [m]"""
    pos_n: wp.array(dtype=wp.vec3)
    """position at the start of the step (predictor-corrector) [m]"""
    vel_n: wp.array(dtype=wp.vec3)
    """velocity at the start of the step [m/s]"""
    rho_n: wp.array(dtype=float)
    """density at the start of the step [kg/m^3]"""
    pr: wp.array(dtype=wp.vec4)
    """packed (x, y, z, rho) read per neighbour: one 16-byte record [m, kg/m^3]"""
    vp: wp.array(dtype=wp.vec4)
    """packed (vx, vy, vz, P) read per neighbour [m/s, Pa]"""


@wp.struct
class Rates:
    """Time derivatives of the interaction pass (device arrays of length n)."""

    acc: wp.array(dtype=wp.vec3)
    """dv/dt [m/s^2]"""
    drho: wp.array(dtype=float)
    """drho/dt [kg/m^3/s]"""
    shift: wp.array(dtype=wp.vec3)
    """shifting direction grad C [1/m]"""


@wp.struct
class Lists:
    """Verlet neighbour lists (sph/neighbours.py)."""

    nbr: wp.array2d(dtype=int)
    """entries: fluid neighbours at 0 .. n_fluid-1, wall neighbours at max_nbr-1 down to max_nbr-n_bound"""
    n_fluid: wp.array(dtype=int)
    """fluid neighbours per particle"""
    n_bound: wp.array(dtype=int)
    """wall neighbours per particle"""
    pos_build: wp.array(dtype=wp.vec3)
    """positions at the last build [m]"""


@wp.struct
class Clock:
    """Device scalars of the run: time, step, dt and the error record."""

    time: wp.array(dtype=wp.float64)
    """[1] simulated time [s]"""
    dt: wp.array(dtype=float)
    """[1] this step's dt [s]"""
    dt_min: wp.array(dtype=float)
    """[1] the running min of the per-particle dt bounds [s]"""
    step: wp.array(dtype=int)
    """[1] steps done"""
    rebuild_flag: wp.array(dtype=int)
    """[1] nonzero: the lists must be rebuilt (i + 2: particle i moved past Params.disp_rebuild, + SKIN_BROKEN once
    one moved past Params.disp_exact; 1: no particle named)"""
    n_rebuilds: wp.array(dtype=int)
    """[1] list builds so far"""
    err: wp.array(dtype=int)
    """[4] error count, code, particle, step"""
    err_pos: wp.array(dtype=wp.vec3)
    """[1] where the first error happened [m] (for ERR_DT: (dt, 0, 0))"""
    err_time: wp.array(dtype=wp.float64)
    """[1] when the first error happened [s]"""
    n_air_isolated: wp.array(dtype=int)
    """[1] two-phase: (particle, step) events of an air particle isolated in the water (Params.air_phi_max)"""
    aside: wp.array(dtype=int)
    """[4] stray fluid particles set aside so far (Params.stray_mode 1), and the first one's reason (ERR_DENSITY
    or ERR_LEFT_TANK), particle and step (the layout of err)"""
    aside_pos: wp.array(dtype=wp.vec3)
    """[1] where the first set-aside particle was [m]"""
    aside_time: wp.array(dtype=wp.float64)
    """[1] when the first particle was set aside [s]"""


@dataclass
class Model:
    """Fixed description of a run (device arrays read-only during the run)."""

    params: Params
    materials: wp.array       # (M,) Material rows
    motion: Motion
    planes: wp.array          # (P,) vec3 (nx, nz, c): inward half-planes of the section, tank frame
    gauge_ref: wp.array       # (G,) vec3 gauge positions in the tank frame (already offset into the fluid)
    n: int                    # particles
    n_fluid: int
    dim: int
    dp: float                 # [m]
    h: float                  # [m]
    c0: float                 # water's reference speed of sound [m/s]
    device: object


class State:
    """The evolving arrays (host handles) and the structs that kernels take (same arrays)."""

    CHECKPOINT = ("pos", "vel", "rho", "prs", "kind", "mat", "ref", "ghost", "pos_n", "vel_n", "rho_n",
                  "pos_build",
                  "time", "dt", "dt_min", "step", "rebuild_flag", "n_rebuilds", "err", "err_pos", "err_time",
                  "n_air_isolated", "aside", "aside_pos", "aside_time",
                  "gauge_next", "gauge_buf", "wave_next", "wave_buf")

    def __init__(self, n: int, n_gauges: int, n_samples: int, max_nbr: int, device, nbr_transposed: bool = True,
                 n_wave_lines: int = 0, n_wave_points: int = 0):
        z = lambda dt, shape=n: wp.zeros(shape, dtype=dt, device=device)  # noqa: E731
        P = self.particles = Particles()
        for name, dt in (("pos", wp.vec3), ("vel", wp.vec3), ("rho", float), ("prs", float), ("kind", int),
                         ("mat", int), ("ref", wp.vec3), ("ghost", wp.vec3), ("pos_n", wp.vec3),
                         ("vel_n", wp.vec3), ("rho_n", float), ("pr", wp.vec4), ("vp", wp.vec4)):
            setattr(P, name, z(dt))
        R = self.rates = Rates()
        R.acc, R.drho, R.shift = z(wp.vec3), z(float), z(wp.vec3)
        L = self.lists = Lists()
        # 2D, so that a list of more than 2^31 entries (3D, >= 5 M particles) stays addressable: Warp checks
        # each dimension against int32 and forms byte offsets in size_t (see Params.nbr_transposed)
        L.nbr = wp.zeros((max_nbr, n) if nbr_transposed else (n, max_nbr), dtype=int, device=device)
        L.n_fluid, L.n_bound, L.pos_build = z(int), z(int), z(wp.vec3)
        C = self.clock = Clock()
        C.time = wp.zeros(1, dtype=wp.float64, device=device)
        C.dt = wp.zeros(1, dtype=float, device=device)
        C.dt_min = wp.full(1, 1e30, dtype=float, device=device)
        C.step = wp.zeros(1, dtype=int, device=device)
        C.rebuild_flag = wp.ones(1, dtype=int, device=device)
        C.n_rebuilds = wp.zeros(1, dtype=int, device=device)
        C.err = wp.zeros(4, dtype=int, device=device)
        C.err_pos = wp.zeros(1, dtype=wp.vec3, device=device)
        C.err_time = wp.zeros(1, dtype=wp.float64, device=device)
        C.n_air_isolated = wp.zeros(1, dtype=int, device=device)
        C.aside = wp.zeros(4, dtype=int, device=device)
        C.aside_pos = wp.zeros(1, dtype=wp.vec3, device=device)
        C.aside_time = wp.zeros(1, dtype=wp.float64, device=device)
        self.gauge_next = wp.zeros(max(n_gauges, 1), dtype=int, device=device)
        self.gauge_buf = wp.zeros((max(n_samples, 1), max(n_gauges, 1)), dtype=float, device=device)
        # wave probes (sph/gauges.py): elevation [m] per sample and line; water fraction at the line points
        self.wave_next = wp.zeros(1, dtype=int, device=device)
        self.wave_buf = wp.zeros((max(n_samples, 1), max(n_wave_lines, 1)), dtype=float, device=device)
        self.wave_frac = wp.zeros(max(n_wave_points, 1), dtype=float, device=device)

    def __getattr__(self, name):
        # host access by field name (state.pos, state.time, ...) to the struct-held arrays
        for part in ("particles", "rates", "lists", "clock"):
            s = self.__dict__.get(part)
            if s is not None and name in s._cls.vars:
                return getattr(s, name)
        raise AttributeError(name)


# Particles.kind of a stray set aside (sph/config.py, sph/integrator.py): parked, in no list, frozen
KIND_ASIDE = wp.constant(_KIND_ASIDE)

# error codes (Clock.err[1])
ERR_NAN = 1
ERR_DENSITY = 2
ERR_LEFT_TANK = 3
ERR_DT = 4
ERR_NBR_OVERFLOW = 5
ERR_SKIN = 6
ERR_AIR_ISOLATED = 7
ERR_STRAYS = 8
ERR_SKIN_OVERRUN = 9      # recoverable (Numerics.skin_overrun): the lists are stale but still hold every pair
SKIN_BROKEN = 1 << 30     # added to Clock.rebuild_flag once a particle moved past disp_exact (a pair may be missing)
ERR_TEXT = {
    ERR_NAN: "non-finite position/velocity/density",
    ERR_DENSITY: "fluid density outside the allowed band",
    ERR_LEFT_TANK: "a fluid particle left the tank",
    ERR_DT: "time step collapsed",
    ERR_NBR_OVERFLOW: "neighbour list overflow (raise max_neighbours)",
    ERR_SKIN: "a particle moved more than half the Verlet skin between scheduled rebuilds (a pair may be missing)",
    ERR_AIR_ISOLATED: "an air particle entered the water body (two-phase: no air neighbour within 2h)",
    ERR_SKIN_OVERRUN: "a particle moved past 0.4 of the Verlet skin before the scheduled rebuild (no pair missed)",
    ERR_STRAYS: "more stray fluid particles set aside than stray_max_fraction allows (a blow-up, not a stray); "
                "the last",
}


@wp.func
def record_event(C: Clock, rec: wp.array(dtype=int), rec_pos: wp.array(dtype=wp.vec3),
                 rec_time: wp.array(dtype=wp.float64), code: int, idx: int, p: wp.vec3):
    """Count an event in rec[0] (atomic) and keep the first one's code, particle, step (rec[1:4]), position and
    time; returns the count before this one."""
    old = wp.atomic_add(rec, 0, 1)
    if old == 0:
        rec[1] = code
        rec[2] = idx
        rec[3] = C.step[0]
        rec_pos[0] = p
        rec_time[0] = C.time[0]
    return old


@wp.func
def time_after_step(C: Clock):
    """The time this step ends at, t + dt (t itself once dt is 0: finished or failed) [s]; what advance_clock will
    store, for kernels that run after the corrector but before the clock moves (the gauges)."""
    d = C.dt[0]
    if d > 0.0:
        return C.time[0] + wp.float64(d)
    return C.time[0]


@wp.func
def advance_clock(C: Clock):
    """End of the step: time += dt, step += 1 (nothing once dt is 0). One thread only."""
    d = C.dt[0]
    if d > 0.0:
        C.time[0] = C.time[0] + wp.float64(d)
        C.step[0] = C.step[0] + 1


@wp.func
def raise_error(C: Clock, code: int, idx: int, p: wp.vec3):
    """Record the first error only (atomic counter); read by the host once per chunk of steps."""
    record_event(C, C.err, C.err_pos, C.err_time, code, idx, p)


@wp.func
def density_band(prm: Params, mat_id: int):
    """(lo, hi): the allowed density band [(1 - lo), (1 + hi)] rho0 of material mat_id, relative: water (0) rho_lo,
    rho_hi (Numerics.rho_band); air (two-phase) rho_lo_air, rho_hi_air (docs/TWO_PHASE.md Sec. 1.9) [-]."""
    if mat_id != 0:
        return prm.rho_lo_air, prm.rho_hi_air
    return prm.rho_lo, prm.rho_hi


@wp.func
def unpack_xyz(a: wp.vec4):
    return wp.vec3(a[0], a[1], a[2])


@wp.func
def pack_pr(p: wp.vec3, rho: float):
    """The pr record of Particles (position, density)."""
    return wp.vec4(p[0], p[1], p[2], rho)


@wp.func
def pack_vp(v: wp.vec3, prs: float):
    """The vp record of Particles (velocity, pressure)."""
    return wp.vec4(v[0], v[1], v[2], prs)

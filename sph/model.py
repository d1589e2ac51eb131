"""Model (fixed: parameters, geometry, motion table, materials on device) and State (arrays).

Layout choice: positions and velocities are always `wp.vec3`, also in 2D, where the model lives
in the x-z plane and y == 0 for every particle (gravity, tank motion and all forces have no y
component, so y stays exactly 0). One code path, one set of compiled kernels for both dims
(keeps Warp's CPU compile time down), and wp.HashGrid needs vec3 points anyway. The dimension
enters only through runtime constants (alpha_D of the kernel, h = coefh sqrt(dim) dp). Cost: 1/3
more position/velocity traffic in 2D.

Per-particle `kind` (0 fluid, 1 boundary) and `mat` (material id, 0 = water) with per-material
arrays (rho0, c0, Tait b, gamma) so that a second phase (air, eq. 13) can be added as material 1.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from .motion import Motion


@wp.struct
class Params:
    dim: int
    h: float                 # smoothing length [m]
    ad: float                # Wendland alpha_D [1/m^dim]
    inv_h: float             # 1 / h [1/m]
    wf_coef: float           # -5 alpha_D / h^2: grad W = wf_coef (1 - q/2)^3 r_ab (kernels.py) [1/m^(dim+2)]
    cfl: float
    visc_alpha: float        # Monaghan alpha
    eta2: float              # 0.01 h^2
    delta: float             # delta-SPH coefficient
    delta_mode: int          # 0 none, 1 Molteni-Colagrossi, 2 Fourtakas et al. 2019
    delta_near_bound: int    # 1: apply delta also to fluid particles with boundary neighbours
    gravity: wp.vec3         # world frame [m/s^2]
    r_list: float            # Verlet list radius 2h + skin [m]
    disp_rebuild: float      # rebuild when a particle moved more than this since the last build [m]
    max_nbr: int
    nbr_transposed: int      # 1: entry k of particle i at nbr[k, i] (shape max_nbr x n); 0: nbr[i, k] (n x max_nbr)
    rho_lo: float            # allowed fluid density band, relative to rho0
    rho_hi: float
    shift_a: float           # particle shifting coefficient A (0 = off)
    shift_fs: float          # free-surface threshold on div(r)
    dt_floor: float          # dt below this -> "time step collapsed" [s]
    end_time: wp.float64     # [s]
    sample_dt: wp.float64    # gauge sampling interval [s]
    n_samples: int
    gauge_min_ksum: float
    n_planes: int
    mdbc_det_min: float      # mDBC: first-order fit when |det A| >= this, else Shepard (boundary.py)
    mdbc: int                # 1: boundary density from mDBC ghost nodes (no boundary continuity update)
    uniform_mat: int         # 1: every particle is material 0 with mass mass0 (the pair loop skips mass/mat loads)
    mass0: float             # particle mass when uniform_mat [kg]


@dataclass
class Model:
    """Fixed description of a run (device arrays are read-only during the run)."""

    params: Params
    motion: Motion
    planes: wp.array          # (P,) vec3 (nx, nz, c): inward half-planes of the section, tank frame
    mat_rho0: wp.array        # per material
    mat_c0: wp.array
    mat_b: wp.array
    mat_gamma: wp.array
    gauge_ref: wp.array       # (G,) vec3 gauge positions in the tank frame (already offset into the fluid)
    n: int                    # particles
    n_fluid: int
    dim: int
    dp: float
    h: float
    c0: float
    device: object


class State:
    """All per-particle arrays plus device-side scalars (time, dt, step, flags)."""

    FIELDS_VEC = ("pos", "vel", "ref")
    FIELDS_FLT = ("rho", "mass")
    FIELDS_INT = ("kind", "mat")

    def __init__(self, n: int, n_gauges: int, n_samples: int, max_nbr: int, device, nbr_transposed: bool = True):
        z = lambda dt, shape=n: wp.zeros(shape, dtype=dt, device=device)  # noqa: E731
        self.pos = z(wp.vec3)          # world position [m]
        self.vel = z(wp.vec3)          # [m/s]
        self.rho = z(float)            # [kg/m^3]
        self.prs = z(float)            # [Pa]
        self.mass = z(float)           # [kg]
        self.kind = z(int)
        self.mat = z(int)
        self.ref = z(wp.vec3)          # tank-frame reference position (boundary particles)
        self.ghost = z(wp.vec3)        # tank-frame mDBC ghost node (boundary particles)
        self.pos0 = z(wp.vec3)         # step start (symplectic predictor-corrector)
        self.vel0 = z(wp.vec3)
        self.rho0 = z(float)
        self.acc = z(wp.vec3)          # dv/dt [m/s^2]
        self.drho = z(float)           # drho/dt [kg/m^3/s]
        self.shift = z(wp.vec3)        # shifting displacement direction (grad C)
        self.pos_build = z(wp.vec3)    # positions at the last neighbour build
        # what the interaction reads of a neighbour, packed into two 16-byte records (two cache sectors per
        # neighbour instead of eight arrays): pr = (x, y, z, +rho fluid / -rho boundary), vp = (vx, vy, vz, P).
        # Mirrors of pos/rho/kind and vel/prs, written by the predictor, corrector and mDBC kernels;
        # Solver.refresh_packed() after any other change of those arrays
        self.pr = z(wp.vec4)
        self.vp = z(wp.vec4)
        # 2D, so that a list of more than 2^31 entries (3D, >= 5 M particles) stays addressable: Warp
        # checks each dimension against int32 and forms byte offsets in size_t (see Params.nbr_transposed)
        self.nbr = wp.zeros((max_nbr, n) if nbr_transposed else (n, max_nbr), dtype=int, device=device)
        self.nbr_count = z(int)
        self.time = wp.zeros(1, dtype=wp.float64, device=device)
        self.dt = wp.zeros(1, dtype=float, device=device)
        self.dt_min = wp.full(1, 1e30, dtype=float, device=device)
        self.step = wp.zeros(1, dtype=int, device=device)
        self.rebuild_flag = wp.ones(1, dtype=int, device=device)
        self.n_rebuilds = wp.zeros(1, dtype=int, device=device)
        self.err = wp.zeros(4, dtype=int, device=device)     # [count, code, particle, step]
        self.err_pos = wp.zeros(1, dtype=wp.vec3, device=device)
        self.err_time = wp.zeros(1, dtype=wp.float64, device=device)
        self.gauge_next = wp.zeros(max(n_gauges, 1), dtype=int, device=device)
        self.gauge_buf = wp.zeros((max(n_samples, 1), max(n_gauges, 1)), dtype=float, device=device)
        self.vmax = wp.zeros(1, dtype=float, device=device)


# error codes (err[1])
ERR_NAN = 1
ERR_DENSITY = 2
ERR_LEFT_TANK = 3
ERR_DT = 4
ERR_NBR_OVERFLOW = 5
ERR_SKIN = 6
ERR_TEXT = {
    ERR_NAN: "non-finite position/velocity/density",
    ERR_DENSITY: "fluid density outside the allowed band",
    ERR_LEFT_TANK: "a fluid particle left the tank",
    ERR_DT: "time step collapsed",
    ERR_NBR_OVERFLOW: "neighbour list overflow (raise max_neighbours)",
    ERR_SKIN: "a particle moved more than the Verlet skin between scheduled rebuilds",
}


@wp.func
def raise_error(err: wp.array(dtype=int), err_pos: wp.array(dtype=wp.vec3), err_time: wp.array(dtype=wp.float64),
                time: wp.array(dtype=wp.float64), step: wp.array(dtype=int), code: int, idx: int, p: wp.vec3):
    """Record the first error only (atomic counter); read by the host once per chunk of steps."""
    old = wp.atomic_add(err, 0, 1)
    if old == 0:
        err[1] = code
        err[2] = idx
        err[3] = step[0]
        err_pos[0] = p
        err_time[0] = time[0]


@wp.func
def unpack_xyz(a: wp.vec4):
    return wp.vec3(a[0], a[1], a[2])


@wp.func
def pack_pr(p: wp.vec3, rho: float, fluid: bool):
    """The pr record of State (position, density signed by kind: > 0 fluid, < 0 boundary)."""
    w = rho
    if not fluid:
        w = -wp.max(rho, 1.0e-30)     # a non-positive boundary density still reads as boundary (and blows up)
    return wp.vec4(p[0], p[1], p[2], w)


@wp.func
def pack_vp(v: wp.vec3, prs: float):
    """The vp record of State (velocity, pressure)."""
    return wp.vec4(v[0], v[1], v[2], prs)

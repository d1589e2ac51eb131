"""Geometry of a case and particle generation (host side, numpy).

A `Case` is the solver's view of a scene: a convex section polygon in the tank frame (x-z,
counter-clockwise), a tank length (3D extrusion along y), an axis-aligned fluid box clipped by
the polygon, the still-water depth used for c0, gauges and the motion table.
`case_from_scene` builds it from a sloshing.scene.Scene; `box_case` builds non-tank cases
(e.g. the Martin & Moyce dam break) through the same API.

Particles (all on the device later as flat arrays):
  * fluid: lattice (i + 1/2) dp from the polygon's lower-left corner, inside the polygon with a
    wall distance >= dp/2 and inside the fluid box; 3D: the same section lattice at
    y = -L/2 + (j + 1/2) dp.
  * boundary (DBC, Crespo et al. 2007): the points of the same lattice, extended beyond the
    polygon, whose signed wall distance d is in [-n_layers dp, dp/2) (i.e. not fluid), so
    n_layers >= ceil(2h/dp) layers cover the kernel support outside every wall, chamfers and
    lid included. Sloped walls (chamfers) are staircases of lattice points, as DualSPHysics'
    GenCase builds them: fluid and boundary then share one uniform lattice, so the initial
    state is in force balance (a first version with boundary rings parallel to the chamfers
    left a lattice mismatch that over-pressured the chamfer-adjacent fluid by ~20 % of
    rho g d at rest). 3D: the section boundary extruded over y in [-L/2 - n_layers dp,
    L/2 + n_layers dp] plus n_layers end-wall layers filled with the section lattice.
The physical wall is the polygon edge: on axis-aligned walls fluid and boundary particles sit
dp/2 on either side.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


class InputError(ValueError):
    """Bad user input (CLI exit code 2)."""


@dataclass
class GaugeSpec:
    name: str
    wall_xyz: tuple          # gauge point on the wall (tank frame; an interior gauge's own point) [m]
    normal_xz: tuple         # inward unit normal of the wall edge ((0, 0) for an interior gauge)


@dataclass
class Case:
    name: str
    polygon: np.ndarray              # (N, 2) tank-frame section (x, z), CCW, convex
    length_m: float                  # extrusion length along y (3D)
    fluid_box: tuple                 # (x0, x1, z0, z1) fluid region, clipped by the polygon
    d_swl: float                     # still-water depth for c0 = coefsound sqrt(g d_swl) [m]
    free_surface_z: float            # z of the initial free surface (hydrostatic initial density) [m]
    rho0: float = 1000.0
    gravity: float = 9.81
    rho_air: float = 1.204           # air density of the scene's air block (phases = 2) [kg/m^3]
    gauges: list = field(default_factory=list)
    motion: object = None            # object with time_s, x_m, z_m, theta_rad, dx_m_s, dz_m_s, dtheta_rad_s, axis_z_m
    axis_z: float = 0.0
    end_time: float = 1.0
    scene: object = None             # the originating sloshing scene, if any
    snapshots_s: tuple = ()          # instants at which the run records the free surface (Scene.snapshots_s) [s]


def _polygon_area(poly):
    x, z = poly[:, 0], poly[:, 1]
    return 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z)


def _check_convex_ccw(poly):
    if _polygon_area(poly) <= 0:
        raise InputError("section polygon must be counter-clockwise")
    e = np.roll(poly, -1, axis=0) - poly
    cross = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    if np.any(cross < -1e-12):
        raise InputError("section polygon must be convex")


def inward_planes(poly):
    """Half-planes n.x + c >= 0 (n inward unit normal) of a convex CCW polygon: (N, 3) [nx, nz, c]."""
    p0 = poly
    p1 = np.roll(poly, -1, axis=0)
    e = p1 - p0
    ln = np.linalg.norm(e, axis=1)
    n = np.stack([-e[:, 1], e[:, 0]], axis=1) / ln[:, None]    # left of edge = inside for CCW
    c = -np.sum(n * p0, axis=1)
    return np.concatenate([n, c[:, None]], axis=1)


def wall_distance(points_xz, poly):
    """Signed distance to the polygon boundary (positive inside), convex polygon."""
    pl = inward_planes(poly)
    d = points_xz @ pl[:, :2].T + pl[:, 2][None, :]
    return d.min(axis=1)


def _section_lattice(poly, dp):
    xmin, zmin = poly.min(axis=0)
    xmax, zmax = poly.max(axis=0)
    nx = int(math.floor((xmax - xmin) / dp + 1e-9))
    nz = int(math.floor((zmax - zmin) / dp + 1e-9))
    xs = xmin + (np.arange(nx) + 0.5) * dp
    zs = zmin + (np.arange(nz) + 0.5) * dp
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    pts = np.stack([X.ravel(), Z.ravel()], axis=1)
    keep = wall_distance(pts, poly) >= 0.5 * dp * (1.0 - 1e-6)
    return pts[keep]


def _boundary_lattice(poly, dp, n_layers):
    """Lattice points (same lattice as the fluid) with wall distance in [-n_layers dp, dp/2)."""
    xmin, zmin = poly.min(axis=0)
    xmax, zmax = poly.max(axis=0)
    pad = n_layers + 1
    i = np.arange(-pad, int(math.ceil((xmax - xmin) / dp)) + pad)
    k = np.arange(-pad, int(math.ceil((zmax - zmin) / dp)) + pad)
    X, Z = np.meshgrid(xmin + (i + 0.5) * dp, zmin + (k + 0.5) * dp, indexing="ij")
    pts = np.stack([X.ravel(), Z.ravel()], axis=1)
    d = wall_distance(pts, poly)
    keep = (d < 0.5 * dp * (1.0 - 1e-6)) & (d >= -n_layers * dp * (1.0 + 1e-6))
    return pts[keep]


def n_boundary_layers(dim, dp, coefh, layers=None):
    if layers is not None:
        return int(layers)
    h = coefh * math.sqrt(dim) * dp
    return int(math.ceil(2.0 * h / dp - 1e-9))


def generate_particles(case: Case, dim: int, dp: float, coefh: float, layers=None, air: bool = False):
    """Return (fluid_xyz (Nf,3), bound_xyz (Nb,3)) in the tank frame; with `air`, (water, bound, air): the air
    fills every lattice point of the section outside the fluid box (closed tank, docs/TWO_PHASE.md Sec. 1.7)."""
    poly = np.asarray(case.polygon, dtype=float)
    _check_convex_ccw(poly)
    nl = n_boundary_layers(dim, dp, coefh, layers)
    lat = _section_lattice(poly, dp)
    x0, x1, z0, z1 = case.fluid_box
    eps = 1e-9 * dp
    in_box = (lat[:, 0] > x0 - eps) & (lat[:, 0] < x1 + eps) & (lat[:, 1] > z0 - eps) & (lat[:, 1] < z1 + eps)
    fl = lat[in_box]
    gas = lat[~in_box]
    ring = _boundary_lattice(poly, dp, nl)
    if dim == 2:
        f3 = np.stack([fl[:, 0], np.zeros(len(fl)), fl[:, 1]], axis=1)
        b3 = np.stack([ring[:, 0], np.zeros(len(ring)), ring[:, 1]], axis=1)
        a3 = np.stack([gas[:, 0], np.zeros(len(gas)), gas[:, 1]], axis=1)
        return (f3, b3, a3) if air else (f3, b3)
    L = case.length_m
    ny = int(round(L / dp))
    if ny < 1:
        raise InputError(f"dp={dp} m is too large for the tank length {L} m")
    ys_f = -0.5 * L + (np.arange(ny) + 0.5) * dp
    ys_all = -0.5 * L + (np.arange(-nl, ny + nl) + 0.5) * dp

    def extrude(pts, ys):
        if len(pts) == 0:
            return np.zeros((0, 3))
        return np.concatenate([np.stack([pts[:, 0], np.full(len(pts), y), pts[:, 1]], axis=1) for y in ys])

    f3 = extrude(fl, ys_f)
    rings3 = extrude(ring, ys_all)
    ys_end = np.concatenate([ys_all[:nl], ys_all[-nl:]])
    ends = extrude(lat, ys_end)
    b3 = np.concatenate([rings3, ends])
    return (f3, b3, extrude(gas, ys_f)) if air else (f3, b3)


def particle_counts(case: Case, dim: int, dp: float, coefh: float = 1.2, layers=None):
    f, b = generate_particles(case, dim, dp, coefh, layers)
    return {"fluid": len(f), "boundary": len(b), "total": len(f) + len(b)}


def check_resolution(case: Case, dp: float):
    """Bad input: dp too large for the tank (fewer than 4 particles over depth or width)."""
    poly = np.asarray(case.polygon)
    width = poly[:, 0].max() - poly[:, 0].min()
    if case.d_swl / dp < 4 or width / dp < 8:
        raise InputError(
            f"dp={dp} m is too large for this tank (fill depth {case.d_swl} m, width {width} m): "
            "need >= 4 particles over the depth and >= 8 over the width"
        )


# ----------------------------------------------------------------------------------- cases
def case_from_scene(scene, dim: int, end_time=None, motion_dt=1e-3, motion=None) -> Case:
    """Build a Case from a sloshing.scene.Scene (docs/INTERFACES.md).

    `motion` is the shared sloshing.motion.MotionSeries (the one interFoam also reads); None
    samples the scene's motion every `motion_dt` s. A non-uniform table is resampled onto a
    uniform grid of its smallest step (the device interpolates a uniform table).
    Wall gauges are the wall points; the Solver offsets them by Gauges.gauge_offset_h * h along
    scene.gauge_normal. An interior gauge (sloshing.scene.Gauge.interior) gets the normal (0, 0): it is
    sampled at its own point, with no offset.
    """
    import sloshing.motion

    poly = np.asarray(scene.section_polygon(), dtype=float)
    gauges = []
    for g in scene.gauges:
        normal = (0.0, 0.0) if g.interior else tuple(scene.gauge_normal(g.name))
        gauges.append(GaugeSpec(g.name, (g.x_m, g.y_m if dim == 3 else 0.0, g.z_m), normal))
    end = float(scene.end_time_s if end_time is None else end_time)
    try:   # a prescribed motion extends to any end; a table must cover the run (sloshing.motion refuses)
        ms = sloshing.motion.series(scene, dt_s=motion_dt, end_time_s=end) if motion is None else _uniform(motion)
        ms.require(0.0, end, f"the motion of {scene.name}")
    except ValueError as e:
        raise InputError(str(e)) from None
    x0, x1 = poly[:, 0].min(), poly[:, 0].max()
    return Case(
        name=scene.name,
        polygon=poly,
        length_m=float(scene.tank.length_m),
        fluid_box=(x0, x1, poly[:, 1].min(), float(scene.fill_depth_m)),
        d_swl=float(scene.fill_depth_m),
        free_surface_z=float(scene.fill_depth_m),
        rho0=float(scene.water.density_kg_m3),
        rho_air=float(scene.air.density_kg_m3),
        gravity=float(scene.gravity_m_s2),
        gauges=gauges,
        motion=ms,
        axis_z=float(ms.axis_z_m),
        end_time=end,
        scene=scene,
        snapshots_s=tuple(float(t) for t in getattr(scene, "snapshots_s", ())),
    )


def _uniform(ms):
    import sloshing.motion

    t = ms.time_s
    dt = np.diff(t)
    if np.allclose(dt, dt[0], rtol=1e-6, atol=1e-12):
        return ms
    n = int(np.ceil((t[-1] - t[0]) / dt.min())) + 1
    tu = np.linspace(t[0], t[-1], n)
    cols = {c: np.interp(tu, t, getattr(ms, c)) for c in sloshing.motion.COLUMNS[1:]}
    return sloshing.motion.MotionSeries(time_s=tu, axis_z_m=ms.axis_z_m, **cols)


def box_case(name, width, height, fluid_width, fluid_height, length=0.1, rho0=1000.0, g=9.81,
             end_time=1.0, gauges=(), rho_air=1.204):
    """Rectangular box [-width/2, width/2] x [0, height]; fluid column at the left wall."""
    w2 = 0.5 * width
    poly = np.array([[-w2, 0.0], [w2, 0.0], [w2, height], [-w2, height]])
    return Case(name=name, polygon=poly, length_m=length,
                fluid_box=(-w2, -w2 + fluid_width, 0.0, fluid_height),
                d_swl=fluid_height, free_surface_z=fluid_height, rho0=rho0, gravity=g, rho_air=rho_air,
                gauges=list(gauges), motion=None, axis_z=0.0, end_time=end_time)

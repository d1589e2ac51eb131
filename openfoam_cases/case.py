"""Generate an interFoam / interIsoFoam case directory from a scene (never hand-edited).

Structure: :func:`plan_case` validates every input and derives the geometry (no I/O); one
builder per dictionary (:func:`block_mesh_dict`, :func:`control_dict`, :func:`fv_schemes`,
:func:`fv_solution`, :func:`decompose_par_dict`, :func:`gravity`, :func:`h_ref`,
:func:`transport_properties`, :func:`turbulence_properties`, :func:`dynamic_mesh_dict`,
:func:`initial_fields`) returns plain data from the plan; :func:`case_files` collects them and
:func:`write_case` writes them with foamlib (``FoamFile`` / ``FoamFieldFile``), except the
motion table (a bare OpenFOAM list, ``motion.table_text``). Settings are a frozen dataclass:
keyword overrides make a new one (``dataclasses.replace``), never change the caller's.

Safety (issue #10): a case directory is replaced only if it carries our marker
(``openfoam_cases.json`` with ``"generator": "openfoam_cases"``, or an older file of ours) and
only after the new case has been planned and written completely into a sibling temporary
directory (then swapped in by two renames); anything else at the path is refused, untouched.
:func:`case_lock` holds an OS lock (``fcntl.flock`` on ``<parent>/.<name>.lock``, released when
the process dies) for the lifetime of a write or a run, so a second run on the same case
directory is refused at once (:class:`CaseBusyError`) instead of deleting the first one's case.

Sources for the settings:

* mesh: ``mesh.py`` (default layout ``hybrid``, written as ``constant/polyMesh`` by :func:`write_case`;
  the blockMesh layouts ``rows``, ``cgrid``, ``cgrid-fill`` as ``system/blockMeshDict``);
* layout, BCs, ``dynamicMotionSolverFvMesh`` + ``solidBody``: v1912 tutorials
  ``multiphase/interFoam/laminar/sloshingTank2D`` and ``sloshingTank3D6DoF``
  (``tabulated6DoFMotion``, ``timeDataFileName "<constant>/6DoF.dat"``);
* schemes and alpha controls (MULES, ``cAlpha 1``, ``MULESCorr yes``): v1912 tutorial
  ``multiphase/interFoam/laminar/damBreak``, except ``div(rhoPhi,U) Gauss vanLeerV`` from
  ``sloshingTank2D`` (damBreak's ``linearUpwind grad(U)`` made the paper's 35 s sway run
  diverge: package docstring, "Robustness");
* interIsoFoam alpha controls (``isoFaceTol``, ``surfCellTol``, ``snapTol``): v1912 tutorial
  ``multiphase/interIsoFoam/sloshingTank2D``;
* decomposition: ``scotch`` (graph partitioning, no geometric input; v1912
  ``decomposeParDict`` default in the tutorials' ``Allrun-parallel``) for any rank count and
  dimension, with ``hierarchicalCoeffs`` for the same rank count factorised over the mesh's
  directions (:func:`hierarchical_n`: fewest cut faces). Debian's v1912 package ships only the
  dummy scotch library (``decomposePar`` stops with "dummy scotchDecomp stub"), so
  ``run.prepare`` falls back to ``hierarchical`` there and records it in the case metadata.

Snapshots (probe contract 4, ``Scene.snapshots_s``): for every instant t_k within the end time the
controlDict has a ``writeObjects`` function object (:func:`_snapshot_objects`; v1912
``src/functionObjects/utilities/writeObjects``) that writes ``alpha.water`` alone into the time
directory ``<t_k>/`` (nothing else: the regular write of every field stays at ``write_interval_s``,
by default the end time only). Its ``writeControl adjustableRunTime`` with ``writeInterval t_k``
(v1912 ``timeControlFunctionObject::adjustTimeStep``, called from ``Time::adjustDeltaT``) trims the
last ~3 time steps before t_k so that one lands on t_k (within round-off; OpenFOAM's own rule, as for
the regular ``adjustable`` write: the steps are split evenly, so one may be up to 1.5x the Courant
step, and a step changes by at most 2x), and it writes at the first
step with t >= t_k - deltaT/2, i.e. at t_k; ``timeEnd t_k + min(max_dt_s, t_k/2)`` stops it writing
again at 2 t_k, 3 t_k. An instant t_k = 0 is the initial ``0/alpha.water`` (no function object). ``run``
reads them back (``probes.read_snapshots``).

Pressure reference: the case writes ``constant/hRef`` = fill depth, so interFoam's
``gh = g.(C) - ghRef`` is zero on the calm free surface (v1912 ``readhRef.H``/``gh.H``) and the
initial ``p_rgh = 0`` field is exactly hydrostatic: ``p = p_rgh + rho gh = rho g (d - z)`` in
the water. The tank is closed, so ``p_rgh`` needs a reference: ``pRefPoint`` in the ullage
near the roof centre with ``pRefValue = rho_air g (d - z_ref)``, i.e. zero pressure on the
calm free surface. At rest interFoam's ``p`` at a wall face centred at height z is then
``rho_w g (d - z)`` below the surface (tests: within 2 % of rho g depth; measured at 4 mm
over 1 s: |p - rho g (d - z)| <= 2.5e-4 Pa at P1, 25 % fill, of 73.44 Pa, and 1.6e-4 Pa at
50 %) and ``-rho_air g (z - d)`` (about -1.5 Pa at the roof) above it.

The pinned point is in the ullage only while the water stays off the roof. When a wave reaches the roof centre,
interFoam still pins the wet cell's pressure to ``pRefValue`` and so shifts the whole tank's pressure by minus the
water's pressure there (2026-12-22, p50 sway at 3 mm: alpha 0.33 at pRefPoint at 16.5 s, water on the roof at
x = +100 mm with alpha 0.91). The ``pressureLevel`` probes sample ``p`` and ``alpha.water`` at pRefPoint and at
``LEVEL_FRACTIONS`` of the top cell row's width, every time step; ``probes.level_offset_pa`` takes the level
from pRefPoint while it is dry (alpha < ``probes.LEVEL_DRY_ALPHA``) and else from the driest of the others
(its calm air pressure, the same ``pRefValue`` at the same height), and ``run.to_dataset`` adds that offset to
every gauge, so the gauges keep the ullage at its calm pressure wherever the roof is dry.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import json
import math
import os
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from foamlib import DimensionSet, FoamFieldFile, FoamFile

from sloshing.scene import Scene

from . import mesh as omesh
from . import motion as omotion

__all__ = ["CaseError", "CaseBusyError", "CaseSettings", "CasePlan", "settings_with", "plan_case", "block_mesh_dict",
           "control_dict", "fv_schemes", "fv_solution", "decompose_par_dict", "hierarchical_n", "gravity", "h_ref",
           "transport_properties", "turbulence_properties", "fv_options", "dynamic_mesh_dict", "initial_fields", "case_files",
           "write_case", "initial_alpha", "wave_lines", "snapshot_name", "load_meta", "is_ours", "case_lock", "check_case_dir", "META_NAME", "GENERATOR"]

META_NAME = "openfoam_cases.json"
GENERATOR = "openfoam_cases"  # the marker in META_NAME that says a directory is ours
SOLVERS = ("interFoam", "interIsoFoam")
DECOMPOSITIONS = ("scotch", "hierarchical")
# the longest unbroken hold of the velocity cap (simulated s) before the watch (run.LogWatch) calls the run
# diverged: half the slowest paper case's sloshing period (1/1.04 Hz = 0.96 s). An impact's air jet is a transient
# of one wave crest; a hold past half a period is the flow itself running at the cap. Measured with the 10 m/s cap
# (TIMINGS.md, Run L): runs that agree with their uncapped or finer neighbours hold it for at most ~0.2 s at a
# time; the SI case at rest holds it from its first steps on
CAP_HOLD_S = 0.5
# the pressure-level probes beside pRefPoint, as fractions of the top cell row's width (module doc)
LEVEL_FRACTIONS = (0.12, 0.32, 0.68, 0.88)


class CaseError(ValueError):
    """Bad input for a case (one-line message)."""


class CaseBusyError(CaseError):
    """Another process holds the case directory's lock (one-line message)."""


@dataclass(frozen=True)
class CaseSettings:
    """Numerical settings (defaults: see module docstring for their sources). Frozen: use
    :func:`settings_with` (``dataclasses.replace``) for a changed copy."""

    dim: int = 2
    cell_m: float = 0.004
    end_time_s: float | None = None  # None: the scene's end time
    threads: int = 1
    solver: str = "interFoam"
    max_co: float = 0.5  # v1912 damBreak / sloshingTank2D: maxCo 0.5 (1 for damBreak)
    max_alpha_co: float = 0.5
    max_dt_s: float = 5e-3
    initial_dt_s: float = 1e-4
    motion_dt_s: float = 2e-3  # sampling of the tabulated6DoFMotion table
    write_interval_s: float | None = None  # None: fields only at the end
    n_correctors: int = 3
    n_non_orth_correctors: int = 1  # chamfer cells are ~45 deg non-orthogonal
    p_tolerance: float = 1e-7
    p_solver: str = "PCG"  # "PCG" (DIC) or "GAMG" (DIC smoother; v1912 sloshingTank2D uses GAMG)
    elevation_probes: bool = True
    elevation_dt_s: float = 5e-3  # sampling of the wall-column alpha probes
    length_scale: float = 1000.0  # 1000: the case runs in millimetres (package docstring)
    # momentum convection: bounded TVD vanLeerV (v1912 interFoam sloshingTank2D tutorial); the
    # damBreak tutorial's "Gauss linearUpwind grad(U)" pumps spurious air velocity in violent
    # sloshing until deltaT collapses (package docstring, "Robustness")
    div_rho_phi_u: str = "Gauss vanLeerV"
    # mesh layout of the section (openfoam_cases.mesh): "hybrid" (default: rows over the floor and
    # walls, columns with hanging nodes over the bottom chamfers, written as a polyMesh; exact at rest
    # like "rows" and no sheared knuckle cells; issue #13 item 1, TIMINGS.md Run H), "rows" (fanned
    # rows; exact at rest, but the 8.66 deg rolls diverge at 10-12 s at 4 mm: Run C), "cgrid" (no
    # sheared cells at the bottom-chamfer knuckle, but the calm surface cuts tilted cells, |P1| ~ 11 %
    # of rho g depth at rest; Run D) or "cgrid-fill" (the C-grid up to the fill depth; mesh.py)
    mesh_layout: str = "hybrid"
    # non-orthogonal correction limiter of the laplacian and snGrad schemes (1 = "corrected",
    # 0 = "uncorrected", else "limited corrected psi"). 0.33 delays but does not cure the roll
    # divergence and changes the roll response a lot, so the default stays 1 (package docstring)
    non_orth_limiter: float = 1.0
    # decomposePar method for threads > 1 (module docstring): "scotch" or "hierarchical"
    decomposition: str = "scotch"
    # scheme of snGrad(rho) in interFoam's gravity flux -ghf snGrad(rho) (v1912 pEqn.H): "default"
    # (no entry: the snGradSchemes default, as the laplacian) or "corrected" / "uncorrected".
    # "uncorrected" makes the cgrid-fill layout exactly still at rest (P1 0.000 Pa over 4 s, p25)
    # but is inconsistent with the corrected p_rgh laplacian once the surface crosses
    # non-orthogonal cells: in a ramped sway P1 peaks at 534-575 Pa against 368-386 Pa for the
    # rows, cgrid and cgrid-fill layouts with the default (TIMINGS.md, Run E). Experiments only.
    sn_grad_rho: str = "default"
    # a cap on |U| in every cell (m/s), v1912 fvOption ``limitVelocity`` (constant/fvOptions; :func:`fv_options`)
    # against the 100-400 m/s air jets that collapse deltaT in the finer violent runs: at 10 m/s (4x the fastest
    # water) the 3 mm p25 roll runs 35 s (uncapped: stopped at 15.6 s), and a run without jets is bit for bit the
    # uncapped one (4 mm p25 roll: for 32 s; TIMINGS.md, Run K). Not the default (None: no cap, no fvOptions file):
    # it also hides a real divergence from the watchdog, e.g. the SI case at rest then "completes" reading tens of
    # kPa at P1 (tests/test_openfoam.py::test_velocity_limit_hides_a_divergence)
    velocity_limit_m_s: float | None = None
    # the watch on the cap (run.LogWatch): the run is stopped as diverged when the cap holds without a break for
    # longer than this (simulated s; :data:`CAP_HOLD_S`)
    velocity_cap_hold_s: float = CAP_HOLD_S

    def validate(self) -> "CaseSettings":
        """Raise :class:`CaseError` (one line) for a value that cannot make a case; return self."""
        if self.solver not in SOLVERS:
            raise CaseError(f"solver must be one of {SOLVERS}, got {self.solver!r}")
        if self.dim not in (2, 3) or isinstance(self.dim, bool):
            raise CaseError(f"dim must be 2 or 3, got {self.dim!r}")
        if not (isinstance(self.threads, int) and not isinstance(self.threads, bool) and self.threads >= 1):
            raise CaseError(f"threads must be a positive integer, got {self.threads!r}")
        for name in ("max_co", "max_alpha_co", "max_dt_s", "initial_dt_s", "motion_dt_s", "p_tolerance",
                     "elevation_dt_s", "length_scale", "velocity_cap_hold_s"):
            _positive(name, getattr(self, name))
        for name in ("end_time_s", "write_interval_s", "velocity_limit_m_s"):
            if getattr(self, name) is not None:
                _positive(name, getattr(self, name))
        for name in ("n_correctors", "n_non_orth_correctors"):
            v = getattr(self, name)
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= (1 if name == "n_correctors" else 0)):
                raise CaseError(f"{name} must be a non-negative integer (n_correctors >= 1), got {v!r}")
        if self.p_solver not in ("PCG", "GAMG"):
            raise CaseError(f"p_solver must be PCG or GAMG, got {self.p_solver!r}")
        psi = self.non_orth_limiter
        if not (isinstance(psi, (int, float)) and 0.0 <= psi <= 1.0):
            raise CaseError(f"non_orth_limiter must be in [0, 1], got {psi!r}")
        if self.sn_grad_rho not in ("default", "corrected", "uncorrected"):
            raise CaseError(f"sn_grad_rho must be default, corrected or uncorrected, got {self.sn_grad_rho!r}")
        if self.mesh_layout not in omesh.LAYOUTS:
            raise CaseError(f"mesh_layout must be one of {omesh.LAYOUTS}, got {self.mesh_layout!r}")
        if self.decomposition not in DECOMPOSITIONS:
            raise CaseError(f"decomposition must be one of {DECOMPOSITIONS}, got {self.decomposition!r}")
        return self


def _positive(name: str, v) -> None:
    ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
    if not (ok and math.isfinite(float(v)) and float(v) > 0):
        raise CaseError(f"{name} must be a positive finite number, got {v!r}")


def settings_with(settings: CaseSettings | None = None, **overrides) -> CaseSettings:
    """A validated copy of ``settings`` (default: the defaults) with ``overrides``; the argument is
    never changed. An unknown name is a :class:`CaseError`."""
    base = settings if settings is not None else CaseSettings()
    if not isinstance(base, CaseSettings):
        raise CaseError(f"settings must be a CaseSettings, got {type(base).__name__}")
    names = {f.name for f in dataclasses.fields(CaseSettings)}
    for k in overrides:
        if k not in names:
            raise CaseError(f"unknown case setting {k!r}")
    return dataclasses.replace(base, **overrides).validate()


@dataclass(frozen=True)
class CasePlan:
    """Everything the dictionary builders need, derived and validated once (no I/O)."""

    scene: Scene
    settings: CaseSettings
    end_time_s: float
    poly: np.ndarray  # section polygon (m)
    mesh: omesh.MeshPlan
    gauge_names: tuple
    gauge_points: tuple  # (x, y, z) m, y = 0 in 2D
    elevation: dict  # wall-column alpha probes (_elevation_columns), {} if none
    wave_lines: dict  # the scene's wave probes: {name: {"x_m", "z_m": [...], "points": [...]}} (wave_lines)
    z_ref_m: float  # pRefPoint height: centre of the top cell row, in the ullage
    x_ref_m: float
    y_ref_m: float
    p_ref_pa: float
    motion: object  # sloshing.motion.MotionSeries driving the mesh
    level_points: tuple = ()  # (x, y, z) m: the pressure-level probes in the top cell row, pRefPoint first
    snapshots_s: tuple = ()  # the scene's snapshot instants (s) within the end time, sorted (module docstring)
    interior_gauges: tuple = ()  # names of the gauges that are points in the water (cell probes, not wall faces)

    @property
    def L(self) -> float:
        return float(self.settings.length_scale)


def plan_case(scene: Scene, settings: CaseSettings | None = None, *, motion=None) -> CasePlan:
    """Validate the inputs and derive the case geometry. Raises CaseError / MeshError /
    SceneError (one line) before anything is written."""
    s = (settings if settings is not None else CaseSettings()).validate()
    end = float(scene.end_time_s if s.end_time_s is None else s.end_time_s)
    if not (end > 0 and math.isfinite(end)):
        raise CaseError(f"end time must be positive, got {end} s")
    poly = np.asarray(scene.section_polygon(), float)
    d = float(scene.fill_depth_m)
    # wall gauges must be on the wall (scene.gauge_normal raises a one-line SceneError otherwise)
    for g in scene.gauges:
        if not g.interior:
            scene.gauge_normal(g.name)
        if s.dim == 3 and abs(g.y_m) > scene.tank.length_m / 2 + 1e-9:
            raise CaseError(f"gauge {g.name} at y={g.y_m} m is outside the tank length {scene.tank.length_m} m")
    mp = omesh.plan(
        poly, s.cell_m, fill_depth_m=d, gauges_xz=[(g.x_m, g.z_m) for g in scene.gauges if not g.interior], dim=s.dim,
        length_m=scene.tank.length_m, layout=s.mesh_layout,
    )
    if mp.n_cells in (3, 6, 9):
        raise CaseError("a mesh of 3, 6 or 9 cells is too small (ambiguous field file)")
    zf = mp.z_faces_m()
    z_ref = float((zf[-1] + zf[-2]) / 2)  # centre of the top cell row, in the ullage
    xl_ref, xr_ref = omesh.x_extent_at(poly, z_ref)
    # a cell centre (never a face: a processor boundary may run along a face)
    if mp.x_frac:  # hybrid: piecewise-uniform nodes (mesh.py)
        fr = mp.fractions()
        x_ref = float(xl_ref + 0.5 * (fr[mp.nx // 2] + fr[mp.nx // 2 + 1]) * (xr_ref - xl_ref))
    else:
        x_ref = float(xl_ref + (mp.nx // 2 + 0.5) * (xr_ref - xl_ref) / mp.nx)
    # 3D: also a cell centre along y (y = 0 is a face for an even cell count; a y-split puts a
    # processor boundary there and interFoam then finds pRefPoint "on 2 domains")
    y_ref = float(-scene.tank.length_m / 2 + (mp.ny // 2 + 0.5) * scene.tank.length_m / mp.ny) if s.dim == 3 else 0.0
    p_ref = scene.air.density_kg_m3 * float(scene.gravity_m_s2) * (d - z_ref)
    # the pressure-level probes: pRefPoint, then points across the same (top) cell row (module doc, "Pressure reference")
    level_points = ((x_ref, y_ref, z_ref),) + tuple(
        (float(xl_ref + f * (xr_ref - xl_ref)), y_ref, z_ref) for f in LEVEL_FRACTIONS)
    ms = motion if motion is not None else omotion.motion_series(scene, end, dt_s=s.motion_dt_s)
    if abs(float(ms.axis_z_m) - float(scene.roll_axis_z_m)) > 1e-9:
        raise CaseError(f"motion series roll axis z={ms.axis_z_m} m differs from the scene's {scene.roll_axis_z_m} m")
    snaps = [float(t) for t in getattr(scene, "snapshots_s", ())]
    if not all(math.isfinite(t) and t >= 0 for t in snaps):
        raise CaseError(f"snapshot instants must be finite and >= 0 s, got {snaps}")
    return CasePlan(
        scene=scene, settings=s, end_time_s=end, poly=poly, mesh=mp,
        gauge_names=tuple(g.name for g in scene.gauges),
        gauge_points=tuple((g.x_m, g.y_m if s.dim == 3 else 0.0, g.z_m) for g in scene.gauges),
        elevation=_elevation_columns(poly, mp) if s.elevation_probes else {},
        wave_lines=wave_lines(scene, poly, mp, y_ref),
        z_ref_m=z_ref, x_ref_m=x_ref, y_ref_m=y_ref, p_ref_pa=p_ref, motion=ms, level_points=level_points,
        snapshots_s=tuple(sorted({t for t in snaps if t <= end * (1 + 1e-12)})),  # later ones: never reached
        interior_gauges=tuple(g.name for g in scene.gauges if g.interior),
    )


# --- system ---------------------------------------------------------------------------

def block_mesh_dict(cp: CasePlan) -> dict:
    """system/blockMeshDict: the section's blocks (``mesh.block_mesh_dict``), vertices in metres, ``scale L``."""
    bmd = omesh.block_mesh_dict(cp.poly, cp.mesh)
    bmd["scale"] = cp.L
    return bmd


def _cell_probes(L: float, points, fields: list[str], every_s: float | None = None) -> dict:
    """A ``probes`` function object (cell values; ``fixedLocations false``: the cells found at t = 0 are kept
    while the mesh moves) at ``points`` (m, scaled by L), written every time step or every ``every_s``
    (``runTime``: the first step after each interval; it does not shorten steps)."""
    return {
        "type": "probes",
        "libs": ['"libsampling.so"'],
        "fixedLocations": False,
        "fields": fields,
        "probeLocations": [[L * c for c in pt] for pt in points],
        "writeControl": "timeStep" if every_s is None else "runTime",
        "writeInterval": 1 if every_s is None else every_s,
    }


def _function_objects(cp: CasePlan) -> dict:
    L = cp.L
    wall = [pt for n, pt in zip(cp.gauge_names, cp.gauge_points) if n not in cp.interior_gauges]
    inner = [pt for n, pt in zip(cp.gauge_names, cp.gauge_points) if n in cp.interior_gauges]
    functions: dict = {}
    if wall:
        functions["gaugePressure"] = {
            "type": "patchProbes",
            "libs": ['"libsampling.so"'],
            "patches": ["walls"],
            "fixedLocations": False,
            # alpha.water on the same faces (zeroGradient: the wall cell's value): the gauge's wet fraction
            "fields": ["p", "alpha.water"],
            "probeLocations": [[L * c for c in pt] for pt in wall],
            "writeControl": "timeStep",
            "writeInterval": 1,
        }
    if inner:                # points in the water: the value of the cell holding each (probes module doc)
        functions["interiorPressure"] = _cell_probes(L, inner, ["p", "alpha.water"])
    if cp.level_points:      # module doc, "Pressure reference"
        functions["pressureLevel"] = _cell_probes(L, cp.level_points, ["p", "alpha.water"])
    cols = cp.elevation
    if cols:
        # every ~5 ms: 2 x 30-60 probes every step would be ~100 MB over a 30 s run
        functions["wallAlpha"] = _cell_probes(L, cols["left"] + cols["right"], ["alpha.water"],
                                              cp.settings.elevation_dt_s)
    if cp.wave_lines:        # the lines move with the tank (fixedLocations false)
        functions["waveAlpha"] = _cell_probes(L, [pt for w in cp.wave_lines.values() for pt in w["points"]],
                                              ["alpha.water"], cp.settings.elevation_dt_s)
    if cp.settings.velocity_limit_m_s is not None:
        functions["velocityCapWatch"] = velocity_cap_watch(cp)
    return functions | _snapshot_objects(cp)


def velocity_cap_watch(cp: CasePlan) -> dict:
    """The watch on the velocity cap (``CaseSettings.velocity_limit_m_s``): v1912 ``fieldMinMax`` of |U| after
    every time step, logged (``max(mag(U)) = ...`` in the solver log, which ``run.LogWatch`` follows) and written
    (``postProcessing/velocityCapWatch``). interFoam applies the cap after the pressure correction (``pEqn.H``:
    ``fvOptions.correct(U)``), so the step's max |U| equals the cap exactly when the cap acted on some cell."""
    return {"type": "fieldMinMax", "libs": ['"libfieldFunctionObjects.so"'], "fields": ["U"], "mode": "magnitude",
            "location": False, "log": True, "writeControl": "timeStep", "writeInterval": 1}


def snapshot_name(k: int) -> str:
    """The function object of the plan's k-th snapshot instant (``CasePlan.snapshots_s``)."""
    return f"snapshot{k}"


def _snapshot_objects(cp: CasePlan) -> dict:
    """One ``writeObjects`` per snapshot instant t > 0: ``alpha.water`` into ``<t>/`` once, at t
    (module docstring, "Snapshots"); times in s."""
    out = {}
    for k, t in enumerate(cp.snapshots_s):
        if t <= 0:
            continue  # the initial field 0/alpha.water
        out[snapshot_name(k)] = {
            "type": "writeObjects",
            "libs": ['"libutilityFunctionObjects.so"'],
            "objects": ["alpha.water"],
            "writeOption": "anyWrite",
            "writeControl": "adjustableRunTime",  # lands a step on t (timeControlFunctionObject::adjustTimeStep)
            "writeInterval": t,
            "timeEnd": t + min(cp.settings.max_dt_s, t / 2),  # not again at 2t, 3t, ...
        }
    return out


def control_dict(cp: CasePlan) -> dict:
    """system/controlDict: adjustable time step (maxCo, maxAlphaCo), probes every step."""
    s = cp.settings
    return {
        "application": s.solver,
        "startFrom": "latestTime",
        "startTime": 0,
        "stopAt": "endTime",
        "endTime": cp.end_time_s,
        "deltaT": s.initial_dt_s,
        "writeControl": "adjustable",
        "writeInterval": s.write_interval_s if s.write_interval_s else cp.end_time_s,
        "purgeWrite": 0,
        "writeFormat": "binary",
        "writePrecision": 10,
        "writeCompression": False,
        "timeFormat": "general",
        "timePrecision": 10,
        "runTimeModifiable": False,
        "adjustTimeStep": True,
        "maxCo": s.max_co,
        "maxAlphaCo": s.max_alpha_co,
        "maxDeltaT": s.max_dt_s,
        "functions": _function_objects(cp),
    }


def _sn_grad(psi: float) -> tuple:
    return ("corrected",) if psi == 1.0 else (("uncorrected",) if psi == 0.0 else ("limited", "corrected", psi))


def fv_schemes(cp: CasePlan) -> dict:
    """system/fvSchemes (damBreak, with sloshingTank2D's vanLeerV for U; module docstring)."""
    s = cp.settings
    sn_grad = _sn_grad(float(s.non_orth_limiter))
    sn_schemes = {"default": sn_grad if len(sn_grad) > 1 else sn_grad[0]}
    if s.sn_grad_rho != "default":
        sn_schemes["snGrad(rho)"] = s.sn_grad_rho
    return {
        "ddtSchemes": {"default": "Euler"},
        "gradSchemes": {"default": "Gauss linear"},
        "divSchemes": {
            "div(rhoPhi,U)": s.div_rho_phi_u,
            "div(phi,alpha)": "Gauss vanLeer",
            "div(phirb,alpha)": "Gauss linear",
            "div(((rho*nuEff)*dev2(T(grad(U)))))": "Gauss linear",
        },
        "laplacianSchemes": {"default": ("Gauss", "linear", *sn_grad)},
        "interpolationSchemes": {"default": "linear"},
        "snGradSchemes": sn_schemes,
    }


def fv_solution(cp: CasePlan) -> dict:
    """system/fvSolution: MULES (interFoam) or isoAdvector (interIsoFoam) controls, PIMPLE, pRef."""
    s, L = cp.settings, cp.L
    if s.solver == "interFoam":
        alpha_ctl = {"nAlphaCorr": 2, "nAlphaSubCycles": 1, "cAlpha": 1, "MULESCorr": True, "nLimiterIter": 3,
                     "solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-8, "relTol": 0}
    else:
        alpha_ctl = {"isoFaceTol": 1e-10, "surfCellTol": 1e-6, "nAlphaBounds": 3, "snapTol": 1e-12,
                     "clip": True, "cAlpha": 1.5, "nAlphaCorr": 1, "nAlphaSubCycles": 3}  # v1912 interIsoFoam/sloshingTank2D
    if s.p_solver == "PCG":
        psolver = {"solver": "PCG", "preconditioner": "DIC"}
    else:
        psolver = {"solver": "GAMG", "smoother": "DIC", "nCellsInCoarsestLevel": 10, "cacheAgglomeration": True}
    ptol = s.p_tolerance
    return {
        "solvers": {
            '"alpha.water.*"': alpha_ctl,
            '"pcorr.*"': {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-5, "relTol": 0},
            "p_rgh": {**psolver, "tolerance": ptol, "relTol": 0.05},
            "p_rghFinal": {**psolver, "tolerance": ptol, "relTol": 0},
            '"U.*"': {"solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-6, "relTol": 0},
        },
        "PIMPLE": {
            "momentumPredictor": False,
            "nOuterCorrectors": 1,
            "nCorrectors": s.n_correctors,
            "nNonOrthogonalCorrectors": s.n_non_orth_correctors,
            "correctPhi": False,
            "moveMeshOuterCorrectors": False,
            "pRefPoint": [L * cp.x_ref_m, L * cp.y_ref_m, L * cp.z_ref_m],
            "pRefValue": cp.p_ref_pa * L * L,
        },
        "relaxationFactors": {"equations": {'".*"': 1}},
    }


def hierarchical_n(n_ranks: int, cells_xyz: tuple[int, int, int]) -> list[int]:
    """Split ``n_ranks`` into (nx, ny, nz) subdomain counts, nx*ny*nz = n_ranks, with the fewest
    cut faces for a mesh of ``cells_xyz`` cells (a direction with one cell is never cut, so a 2D
    case stays one cell thick). Ties go to x, then y."""
    cx, cy, cz = (int(c) for c in cells_xyz)
    best = None
    for a in range(1, n_ranks + 1):
        if n_ranks % a:
            continue
        for b in range(1, n_ranks // a + 1):
            if (n_ranks // a) % b:
                continue
            c = n_ranks // a // b
            if (b > 1 and cy == 1) or a > cx or b > cy or c > cz:
                continue
            cut = (a - 1) * cy * cz + (b - 1) * cx * cz + (c - 1) * cx * cy
            key = (cut, -a, -b)
            if best is None or key < best[0]:
                best = (key, [a, b, c])
    if best is None:
        raise CaseError(f"{n_ranks} ranks cannot split a mesh of {cx} x {cy} x {cz} cells")
    return best[1]


def decompose_par_dict(cp: CasePlan) -> dict:
    """system/decomposeParDict: ``scotch`` (or ``hierarchical``) for ``threads`` ranks, any dimension;
    ``hierarchicalCoeffs`` is always written (the fallback where scotch is a stub)."""
    n = cp.settings.threads
    mp = cp.mesh
    cells = (mp.nx, mp.ny if cp.settings.dim == 3 else 1, sum(mp.nz))
    return {
        "numberOfSubdomains": n,
        "method": cp.settings.decomposition,
        "hierarchicalCoeffs": {"n": hierarchical_n(n, cells), "order": "xyz"},
    }


# --- constant -------------------------------------------------------------------------

def gravity(cp: CasePlan) -> dict:
    """constant/g in case length units per s^2."""
    return {"dimensions": DimensionSet(length=1, time=-2), "value": [0.0, 0.0, -float(cp.scene.gravity_m_s2) * cp.L]}


def h_ref(cp: CasePlan) -> dict:
    """constant/hRef = fill depth: gh = 0 on the calm free surface (module docstring)."""
    return {"dimensions": DimensionSet(length=1), "value": float(cp.scene.fill_depth_m) * cp.L}


def transport_properties(cp: CasePlan) -> dict:
    L, sc = cp.L, cp.scene
    return {
        "phases": ["water", "air"],
        "water": {"transportModel": "Newtonian", "nu": sc.water.kinematic_viscosity_m2_s * L * L,
                  "rho": sc.water.density_kg_m3},
        "air": {"transportModel": "Newtonian", "nu": sc.air.kinematic_viscosity_m2_s * L * L,
                "rho": sc.air.density_kg_m3},
        "sigma": 0.0,
    }


def turbulence_properties(cp: CasePlan) -> dict:
    return {"simulationType": "laminar"}


def fv_options(cp: CasePlan) -> dict:
    """constant/fvOptions: the ``limitVelocity`` constraint (v1912 ``src/fvOptions/corrections/limitVelocity``:
    after each momentum solve and pressure correction, ``fvOptions.correct(U)`` scales U down to ``max`` in every
    selected cell where |U| > max; the face flux phi is not touched). Written only with
    ``CaseSettings.velocity_limit_m_s``; ``max`` in case length units per second."""
    return {"velocityCap": {"type": "limitVelocity", "active": True, "selectionMode": "all",
                            "max": float(cp.settings.velocity_limit_m_s) * cp.L}}


def dynamic_mesh_dict(cp: CasePlan) -> dict:
    """constant/dynamicMeshDict: solidBody motion from the tabulated6DoFMotion table about the roll axis."""
    return {
        "dynamicFvMesh": "dynamicMotionSolverFvMesh",
        "motionSolverLibs": ['"libfvMotionSolvers.so"'],
        "motionSolver": "solidBody",
        "solidBodyMotionFunction": "tabulated6DoFMotion",
        "CofG": [0.0, 0.0, cp.L * float(cp.scene.roll_axis_z_m)],
        "timeDataFileName": '"<constant>/6DoF.dat"',
    }


# --- 0 --------------------------------------------------------------------------------

def initial_fields(cp: CasePlan) -> dict:
    """0/alpha.water, 0/U, 0/p_rgh as {name: (class, dimensions, internalField, boundaryField)}."""
    side = {"type": "empty"} if cp.settings.dim == 2 else None

    def bnd(wall: dict) -> dict:
        b = {"walls": wall}
        b['"(front|back)"'] = side if side else wall
        return b

    d = float(cp.scene.fill_depth_m)
    alpha = initial_alpha(cp.poly, cp.mesh, d) if cp.mesh.layout == "rows" \
        else omesh.water_fraction(cp.poly, cp.mesh, d)
    return {
        "alpha.water": ("volScalarField", DimensionSet(), alpha, bnd({"type": "zeroGradient"})),
        "U": ("volVectorField", DimensionSet(length=1, time=-1), [0.0, 0.0, 0.0],
              bnd({"type": "movingWallVelocity", "value": [0.0, 0.0, 0.0]})),
        "p_rgh": ("volScalarField", DimensionSet(mass=1, length=-1, time=-2), 0.0,
                  bnd({"type": "fixedFluxPressure", "value": 0.0})),
    }


def case_files(cp: CasePlan) -> dict:
    """Every dictionary of the case: {relative path: (class, object, location, entries)}."""
    files = {
        "system/blockMeshDict": ("dictionary", "blockMeshDict", "system", block_mesh_dict(cp)),
    } if cp.mesh.layout != "hybrid" else {}  # hybrid: constant/polyMesh, written by write_case (mesh.write_poly_mesh)
    return files | {
        "system/controlDict": ("dictionary", "controlDict", "system", control_dict(cp)),
        "system/fvSchemes": ("dictionary", "fvSchemes", "system", fv_schemes(cp)),
        "system/fvSolution": ("dictionary", "fvSolution", "system", fv_solution(cp)),
        "system/decomposeParDict": ("dictionary", "decomposeParDict", "system", decompose_par_dict(cp)),
        "constant/g": ("uniformDimensionedVectorField", "g", "constant", gravity(cp)),
        "constant/hRef": ("uniformDimensionedScalarField", "hRef", "constant", h_ref(cp)),
        "constant/transportProperties": ("dictionary", "transportProperties", "constant", transport_properties(cp)),
        "constant/turbulenceProperties": ("dictionary", "turbulenceProperties", "constant", turbulence_properties(cp)),
        "constant/dynamicMeshDict": ("dictionary", "dynamicMeshDict", "constant", dynamic_mesh_dict(cp)),
    } | ({"constant/fvOptions": ("dictionary", "fvOptions", "constant", fv_options(cp))}
         if cp.settings.velocity_limit_m_s is not None else {})


def case_meta(cp: CasePlan) -> dict:
    """What ``openfoam_cases.json`` records (read back by ``run`` and ``probes``)."""
    mp = cp.mesh
    return {
        "generator": GENERATOR,
        "scene": cp.scene.name,
        "scene_dict": cp.scene.to_dict(),
        "settings": asdict(cp.settings),
        "end_time_s": cp.end_time_s,
        "n_cells": mp.n_cells,
        "mesh": {"levels_m": list(mp.levels_m), "nz": list(mp.nz), "nx": mp.nx, "ny": mp.ny, "layout": mp.layout,
                 # who makes constant/polyMesh: blockMesh (run.prepare) or this package (write_case)
                 "generator": "openfoam_cases" if mp.layout == "hybrid" else "blockMesh"},
        "gauges": list(cp.gauge_names),
        "gauge_points": [list(p) for p in cp.gauge_points],
        # only where the scene has some: a case without keeps the metadata it always had
        **({"interior_gauges": list(cp.interior_gauges)} if cp.interior_gauges else {}),
        "elevation": cp.elevation,
        "wave_lines": cp.wave_lines,
        "p_ref_pa": cp.p_ref_pa,
        "z_ref_m": cp.z_ref_m,
        "level_points": [list(p) for p in cp.level_points],
        "fill_depth_m": float(cp.scene.fill_depth_m),
        "height_m": float(cp.poly[:, 1].max()),
        "snapshots_s": list(cp.snapshots_s),
        # the motion table's step as written (the given series' or settings.motion_dt_s): a run's input fingerprint
        "motion_table_dt_s": float(np.median(np.diff(cp.motion.time_s))) if len(cp.motion.time_s) > 1 else 0.0,
    }


# --- writing --------------------------------------------------------------------------

def _tok(v):
    """foamlib wants multi-token entries as tuples: 'Gauss linear' -> ('Gauss', 'linear')."""
    if isinstance(v, dict):
        return {k: _tok(x) for k, x in v.items()}
    if isinstance(v, str) and " " in v and not v.startswith('"'):
        return tuple(v.split())
    return v


def _foam(path: Path, cls: str, obj: str, entries: dict, location: str | None = None) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        path.unlink()
    f = FoamFile(path)
    with f:
        hdr = {"version": 2.0, "format": "ascii", "class": cls, "object": obj}
        if location:
            hdr["location"] = f'"{location}"'
        f["FoamFile"] = hdr
        for k, v in entries.items():
            f[k] = _tok(v)


def _field(path: Path, cls: str, obj: str, dims: DimensionSet, internal, boundary: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        path.unlink()
    f = FoamFieldFile(path)
    with f:
        f["FoamFile"] = {"version": 2.0, "format": "ascii", "class": cls, "object": obj}
        f.dimensions = dims
        f.internal_field = internal
        f["boundaryField"] = _tok(boundary)


def is_ours(case_dir: str | Path) -> bool:
    """True when ``case_dir`` carries our generator's marker (META_NAME with ``generator``, or a
    complete older file of ours with ``settings`` and ``n_cells``)."""
    p = Path(case_dir) / META_NAME
    try:
        meta = json.loads(p.read_text())
    except (OSError, ValueError):
        return False
    return isinstance(meta, dict) and (meta.get("generator") == GENERATOR or {"settings", "n_cells"} <= meta.keys())


_HELD_LOCKS: dict[str, list] = {}  # lock path -> [fd, depth]: re-entrant within one process


@contextlib.contextmanager
def case_lock(case_dir: str | Path):
    """Hold an exclusive OS lock on ``case_dir`` (``fcntl.flock`` on ``<parent>/.<name>.lock``,
    released by the kernel when the process dies). Refuses at once with :class:`CaseBusyError`
    if another process holds it; re-entrant within one process."""
    case = Path(case_dir).absolute()
    lock = case.parent / f".{case.name}.lock"
    key = str(lock)
    if key in _HELD_LOCKS:
        _HELD_LOCKS[key][1] += 1
        try:
            yield lock
        finally:
            _HELD_LOCKS[key][1] -= 1
        return
    try:
        case.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise CaseError(f"case directory {case}: cannot create its lock file {lock}: {exc.strerror}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        holder = os.pread(fd, 64, 0).decode(errors="replace").strip()
        os.close(fd)
        raise CaseBusyError(f"case directory {case} is in use by another run (pid {holder or '?'} holds {lock})") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    _HELD_LOCKS[key] = [fd, 1]
    try:
        yield lock
    finally:
        del _HELD_LOCKS[key]
        os.close(fd)  # releases the flock


def check_case_dir(case_dir: str | Path) -> None:
    """Raise :class:`CaseError` unless ``case_dir`` is absent, empty or ours, and can be created."""
    case = Path(case_dir)
    if case.exists() or case.is_symlink():
        if not case.is_dir():
            raise CaseError(f"case directory {case} exists and is not a directory")
        if any(case.iterdir()) and not is_ours(case):
            raise CaseError(f"case directory {case} exists, is not empty and was not made by openfoam_cases")
    anc = case.parent
    while not anc.exists():
        anc = anc.parent
    if not (anc.is_dir() and os.access(anc, os.W_OK | os.X_OK)):
        raise CaseError(f"case directory {case}: {anc} is not a writable directory")


def write_case(scene: Scene, case_dir: str | Path, settings: CaseSettings | None = None, *, motion=None, **kw) -> dict:
    """Write a complete case for ``scene`` into ``case_dir`` (created; must be empty or ours).

    ``settings`` is never changed: ``kw`` (any :class:`CaseSettings` field) makes a copy.
    ``motion``: a ``sloshing.motion.MotionSeries`` to drive the mesh (default: the scene's own
    series, ``sloshing.motion.series``); it is held at its last state past its end.
    Every input is validated and the new case written into a sibling temporary directory
    before an existing case of ours at ``case_dir`` is replaced (module docstring, "Safety").
    Returns the case metadata (also saved as ``case_dir/openfoam_cases.json``).
    """
    cp = plan_case(scene, settings_with(settings, **kw), motion=motion)
    files = case_files(cp)
    fields = initial_fields(cp)
    table = omotion.table_text(cp.motion, cp.end_time_s, length_scale=cp.L)
    meta = case_meta(cp)
    case = Path(case_dir)
    check_case_dir(case)
    with case_lock(case):
        check_case_dir(case)  # again, now that nobody else can change it
        new = case.parent / f".{case.name}.new-{os.getpid()}"
        shutil.rmtree(new, ignore_errors=True)
        try:
            new.mkdir(parents=True)
            for rel, (cls, obj, loc, entries) in files.items():
                _foam(new / rel, cls, obj, entries, loc)
            (new / "constant/6DoF.dat").write_text(table)
            if cp.mesh.layout == "hybrid":
                omesh.write_poly_mesh(new / "constant/polyMesh", cp.poly, cp.mesh, scale=cp.L)
            for name, (cls, dims, internal, boundary) in fields.items():
                _field(new / "0" / name, cls, name, dims, internal, boundary)
            (new / META_NAME).write_text(json.dumps(meta, indent=1))
        except BaseException:
            shutil.rmtree(new, ignore_errors=True)
            raise
        if case.exists():
            old = case.parent / f".{case.name}.old-{os.getpid()}"
            shutil.rmtree(old, ignore_errors=True)
            os.rename(case, old)
            os.rename(new, case)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(new, case)
    return meta


def initial_alpha(poly: np.ndarray, mp: omesh.MeshPlan, fill_depth_m: float) -> np.ndarray:
    """Exact water volume fraction of every cell for a calm surface at ``fill_depth_m``.

    Relies on blockMesh's cell order (blocks in order; inside a block x1 fastest, then x2,
    then x3; v1912 ``blockDescriptor``), checked against ``writeCellCentres`` in the tests.
    Cells have horizontal top/bottom faces (``mesh.py``), widths varying linearly with z,
    so the fraction below z = d of a trapezoidal cell is exact.
    """
    out = []
    for k, n in enumerate(mp.nz):
        a, b = mp.levels_m[k], mp.levels_m[k + 1]
        block = np.empty((mp.ny, n, mp.nx))
        for j in range(n):
            z0, z1 = a + (b - a) * j / n, a + (b - a) * (j + 1) / n
            w0 = np.diff(omesh.x_extent_at(poly, z0))[0]
            w1 = np.diff(omesh.x_extent_at(poly, z1))[0]
            s = min(max((fill_depth_m - z0) / (z1 - z0), 0.0), 1.0)
            ws = w0 + s * (w1 - w0)
            frac = s * (w0 + ws) / (w0 + w1)
            block[:, j, :] = frac
        out.append(block.reshape(-1))
    return np.concatenate(out)


def _elevation_columns(poly: np.ndarray, mp: omesh.MeshPlan) -> dict:
    """Cell-centre probe columns next to the left and right walls, over the vertical-wall rows.

    The liquid height in a column is z_lo + sum(alpha_i dz_i) (cell-valued probes), valid
    while the surface stays inside [z_lo, z_hi] of the vertical wall.
    """
    zf = mp.z_faces_m()
    xs_lo, xs_hi = omesh.x_extent_at(poly, float(np.median(poly[:, 1])))
    # rows whose side edges are vertical at both ends (hybrid: and above the chamfer columns' bottom cells)
    rows = []
    for j in range(len(zf) - 1):
        if zf[j] < mp.z_full_m - 1e-12:
            continue
        l0, r0 = omesh.x_extent_at(poly, zf[j])
        l1, r1 = omesh.x_extent_at(poly, zf[j + 1])
        if abs(l0 - xs_lo) < 1e-9 and abs(l1 - xs_lo) < 1e-9 and abs(r0 - xs_hi) < 1e-9 and abs(r1 - xs_hi) < 1e-9:
            rows.append(j)
    if not rows:
        return {}
    fr = mp.fractions()
    dx_l, dx_r = (fr[1] - fr[0]) * (xs_hi - xs_lo), (fr[-1] - fr[-2]) * (xs_hi - xs_lo)
    zc = [(zf[j] + zf[j + 1]) / 2 for j in rows]
    dz = [zf[j + 1] - zf[j] for j in rows]
    return {
        "z_lo_m": float(zf[rows[0]]),
        "z_hi_m": float(zf[rows[-1] + 1]),
        "dz_m": dz,
        "left": [[xs_lo + dx_l / 2, 0.0, z] for z in zc],
        "right": [[xs_hi - dx_r / 2, 0.0, z] for z in zc],
        "x_left_m": xs_lo + dx_l / 2,
        "x_right_m": xs_hi - dx_r / 2,
    }


def wave_lines(scene: Scene, poly: np.ndarray, mp: omesh.MeshPlan, y_m: float = 0.0) -> dict:
    """Sample points of the scene's wave probes: one per cell that the vertical line x = x_w crosses.

    For each cell (``mesh.cell_polygons``, either layout) the line's stretch inside it is
    [z_in, z_out]; its middle is the probe point, so a cell-valued ``probes`` sample there is
    that cell's ``alpha.water`` (no interpolation). The probes use ``fixedLocations false``
    (v1912 ``probes.H``): the cells found at t = 0, when the tank is at its rest position (tank
    frame = world frame), are kept as the mesh moves rigidly (solidBody), so each line is the
    tank's own vertical at x_w throughout. (A run restarted from a moved mesh would find other
    cells; the cases are never restarted.) Points are sorted by z; ``y_m``: 0 in 2D, the
    mid-length cell centre in 3D. The elevation is ``sloshing.probes.surface_z_m`` of these
    samples minus d (``probes.read_case_probes``).
    """
    out = {}
    if not scene.wave_probes:
        return out
    cells = omesh.cell_polygons(poly, mp)  # (n, 4, 2)
    a, b = cells, np.roll(cells, -1, axis=1)
    for w in scene.wave_probes:
        xw = float(w.x_m)
        ax, az, bx, bz = a[..., 0], a[..., 1], b[..., 0], b[..., 1]
        crosses = (np.minimum(ax, bx) <= xw) & (xw <= np.maximum(ax, bx)) & (np.abs(bx - ax) > 1e-15)
        with np.errstate(invalid="ignore", divide="ignore"):
            zc = np.where(crosses, az + (xw - ax) / (bx - ax) * (bz - az), np.nan)
        on_edge = (np.abs(ax - xw) < 1e-12) & (np.abs(bx - xw) < 1e-12)  # a vertical cell edge on the line
        zs = np.concatenate([zc, np.where(on_edge, az, np.nan), np.where(on_edge, bz, np.nan)], axis=1)
        with np.errstate(invalid="ignore"):
            z_in, z_out = np.nanmin(zs, axis=1, initial=np.inf), np.nanmax(zs, axis=1, initial=-np.inf)
        keep = np.isfinite(z_in) & (z_out - z_in > 1e-9)
        zm = np.unique(np.round(0.5 * (z_in[keep] + z_out[keep]), 12))  # sorted; a line on a cell edge: once
        if zm.size < 2:
            raise CaseError(f"wave probe {w.name} at x={xw} m crosses {zm.size} cell(s); need at least 2")
        out[w.name] = {"x_m": xw, "z_m": [float(z) for z in zm], "points": [[xw, float(y_m), float(z)] for z in zm]}
    return out


def load_meta(case_dir: str | Path) -> dict:
    p = Path(case_dir) / META_NAME
    if not p.is_file():
        raise CaseError(f"{case_dir} is not an openfoam_cases case (no {META_NAME})")
    return json.loads(p.read_text())

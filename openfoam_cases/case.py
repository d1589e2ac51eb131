"""Generate an interFoam / interIsoFoam case directory from a scene (never hand-edited).

Everything is written with foamlib (``FoamFile`` / ``FoamFieldFile``) except the motion
table (a bare OpenFOAM list, ``motion.write_table``). Sources for the settings:

* layout, BCs, ``dynamicMotionSolverFvMesh`` + ``solidBody``: v1912 tutorials
  ``multiphase/interFoam/laminar/sloshingTank2D`` and ``sloshingTank3D6DoF``
  (``tabulated6DoFMotion``, ``timeDataFileName "<constant>/6DoF.dat"``);
* schemes and alpha controls (MULES, ``cAlpha 1``, ``MULESCorr yes``): v1912 tutorial
  ``multiphase/interFoam/laminar/damBreak``, except ``div(rhoPhi,U) Gauss vanLeerV`` from
  ``sloshingTank2D`` (damBreak's ``linearUpwind grad(U)`` made the paper's 35 s sway run
  diverge: package docstring, "Robustness");
* interIsoFoam alpha controls (``isoFaceTol``, ``surfCellTol``, ``snapTol``): v1912 tutorial
  ``multiphase/interIsoFoam/sloshingTank2D``.

Pressure reference: the case writes ``constant/hRef`` = fill depth, so interFoam's
``gh = g.(C) - ghRef`` is zero on the calm free surface (v1912 ``readhRef.H``/``gh.H``) and the
initial ``p_rgh = 0`` field is exactly hydrostatic: ``p = p_rgh + rho gh = rho g (d - z)`` in
the water. The tank is closed, so ``p_rgh`` needs a reference: ``pRefPoint`` in the ullage
near the roof centre with ``pRefValue = rho_air g (d - z_ref)``, i.e. zero pressure on the
calm free surface. At rest interFoam's ``p`` at a wall face centred at height z is then
``rho_w g (d - z)`` below the surface (tests: within 2 % of rho g depth; measured at 4 mm
over 1 s: |p - rho g (d - z)| <= 2.5e-4 Pa at P1, 25 % fill, of 73.44 Pa, and 1.6e-4 Pa at
50 %) and ``-rho_air g (z - d)`` (about -1.5 Pa at the roof) above it.
"""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from foamlib import DimensionSet, FoamFieldFile, FoamFile

from sloshing.scene import Scene

from . import mesh as omesh
from . import motion as omotion

__all__ = ["CaseError", "CaseSettings", "write_case", "initial_alpha", "load_meta", "META_NAME"]

META_NAME = "openfoam_cases.json"
SOLVERS = ("interFoam", "interIsoFoam")


class CaseError(ValueError):
    """Bad input for a case (one-line message)."""


@dataclass
class CaseSettings:
    """Numerical settings (defaults: see module docstring for their sources)."""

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
    # block layout of the section (openfoam_cases.mesh): "rows" (default; quiet at rest) or "cgrid"
    # (no sheared cells at the bottom-chamfer knuckle: the 8.66 deg roll runs 35 s at 4 mm, but the
    # calm surface cuts tilted cells, |P1| ~ 11 % of rho g depth at rest; TIMINGS.md, Run D)
    mesh_layout: str = "rows"
    # non-orthogonal correction limiter of the laplacian and snGrad schemes (1 = "corrected",
    # 0 = "uncorrected", else "limited corrected psi"). 0.33 delays but does not cure the roll
    # divergence and changes the roll response a lot, so the default stays 1 (package docstring)
    non_orth_limiter: float = 1.0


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
        if isinstance(internal, np.ndarray) and internal.ndim == 1 and internal.size in (3, 6, 9):
            raise CaseError("a mesh of 3, 6 or 9 cells is too small (ambiguous field file)")
        f.internal_field = internal
        f["boundaryField"] = _tok(boundary)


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
    # rows whose side edges are vertical at both ends
    rows = []
    for j in range(len(zf) - 1):
        l0, r0 = omesh.x_extent_at(poly, zf[j])
        l1, r1 = omesh.x_extent_at(poly, zf[j + 1])
        if abs(l0 - xs_lo) < 1e-9 and abs(l1 - xs_lo) < 1e-9 and abs(r0 - xs_hi) < 1e-9 and abs(r1 - xs_hi) < 1e-9:
            rows.append(j)
    if not rows:
        return {}
    dx = (xs_hi - xs_lo) / mp.nx
    zc = [(zf[j] + zf[j + 1]) / 2 for j in rows]
    dz = [zf[j + 1] - zf[j] for j in rows]
    return {
        "z_lo_m": float(zf[rows[0]]),
        "z_hi_m": float(zf[rows[-1] + 1]),
        "dz_m": dz,
        "left": [[xs_lo + dx / 2, 0.0, z] for z in zc],
        "right": [[xs_hi - dx / 2, 0.0, z] for z in zc],
        "x_left_m": xs_lo + dx / 2,
        "x_right_m": xs_hi - dx / 2,
    }


def write_case(scene: Scene, case_dir: str | Path, settings: CaseSettings | None = None, *, motion=None, **kw) -> dict:
    """Write a complete case for ``scene`` into ``case_dir`` (created; must be empty or ours).

    ``motion``: a ``sloshing.motion.MotionSeries`` to drive the mesh (default: the scene's own
    series, ``sloshing.motion.series``); it is held at its last state past its end.
    Returns the case metadata (also saved as ``case_dir/openfoam_cases.json``).
    """
    s = settings or CaseSettings()
    for k, v in kw.items():
        if not hasattr(s, k):
            raise CaseError(f"unknown case setting {k!r}")
        setattr(s, k, v)
    if s.solver not in SOLVERS:
        raise CaseError(f"solver must be one of {SOLVERS}, got {s.solver!r}")
    if s.dim not in (2, 3):
        raise CaseError(f"dim must be 2 or 3, got {s.dim!r}")
    if not (isinstance(s.threads, int) and s.threads >= 1):
        raise CaseError(f"threads must be a positive integer, got {s.threads!r}")
    end = float(scene.end_time_s if s.end_time_s is None else s.end_time_s)
    if not (end > 0 and math.isfinite(end)):
        raise CaseError(f"end time must be positive, got {end} s")
    case = Path(case_dir)
    if case.exists() and any(case.iterdir()) and not (case / META_NAME).exists():
        raise CaseError(f"case directory {case} exists, is not empty and was not made by openfoam_cases")
    if case.exists():
        shutil.rmtree(case)
    case.mkdir(parents=True)
    (case / META_NAME).write_text("{}")  # claims the directory before anything else

    poly = np.asarray(scene.section_polygon(), float)
    H = float(poly[:, 1].max())
    d = float(scene.fill_depth_m)
    # gauges must be on the wall (scene.gauge_normal raises a one-line SceneError otherwise)
    for g in scene.gauges:
        scene.gauge_normal(g.name)
        if s.dim == 3 and abs(g.y_m) > scene.tank.length_m / 2 + 1e-9:
            raise CaseError(f"gauge {g.name} at y={g.y_m} m is outside the tank length {scene.tank.length_m} m")
    mp = omesh.plan(
        poly, s.cell_m, fill_depth_m=d, gauges_xz=[(g.x_m, g.z_m) for g in scene.gauges], dim=s.dim,
        length_m=scene.tank.length_m, layout=s.mesh_layout,
    )
    g_m_s2 = float(scene.gravity_m_s2)
    rho_w, rho_a = scene.water.density_kg_m3, scene.air.density_kg_m3
    nu_w, nu_a = scene.water.kinematic_viscosity_m2_s, scene.air.kinematic_viscosity_m2_s

    # --- system ----------------------------------------------------------------------
    L = float(s.length_scale)
    if not (L > 0 and math.isfinite(L)):
        raise CaseError(f"length_scale must be positive, got {L!r}")
    bmd = omesh.block_mesh_dict(poly, mp)
    bmd["scale"] = L  # vertices in metres, mesh in metres * L
    _foam(case / "system/blockMeshDict", "dictionary", "blockMeshDict", bmd, "system")
    zf = mp.z_faces_m()
    z_ref = float((zf[-1] + zf[-2]) / 2)  # centre of the top cell row, in the ullage
    xl_ref, xr_ref = omesh.x_extent_at(poly, z_ref)
    # a cell centre (never a face: with an x-split decomposition x = 0 can be a processor face)
    x_ref = float(xl_ref + (mp.nx // 2 + 0.5) * (xr_ref - xl_ref) / mp.nx)
    p_ref = rho_a * g_m_s2 * (d - z_ref)
    gauge_names = [g.name for g in scene.gauges]
    gauge_pts = [[g.x_m, g.y_m if s.dim == 3 else 0.0, g.z_m] for g in scene.gauges]
    functions: dict = {
        "gaugePressure": {
            "type": "patchProbes",
            "libs": ['"libsampling.so"'],
            "patches": ["walls"],
            "fixedLocations": False,
            "fields": ["p"],
            "probeLocations": [[L * c for c in pt] for pt in gauge_pts],
            "writeControl": "timeStep",
            "writeInterval": 1,
        }
    }
    cols = _elevation_columns(poly, mp) if s.elevation_probes else {}
    if cols:
        functions["wallAlpha"] = {
            "type": "probes",
            "libs": ['"libsampling.so"'],
            "fixedLocations": False,
            "fields": ["alpha.water"],
            "probeLocations": [[L * c for c in pt] for pt in cols["left"] + cols["right"]],
            # every ~5 ms (first step after each interval; runTime does not shorten steps):
            # 2 x 30-60 probes every step would be ~100 MB over a 30 s run
            "writeControl": "runTime",
            "writeInterval": s.elevation_dt_s,
        }
    write_interval = s.write_interval_s if s.write_interval_s else end
    _foam(case / "system/controlDict", "dictionary", "controlDict", {
        "application": s.solver,
        "startFrom": "latestTime",
        "startTime": 0,
        "stopAt": "endTime",
        "endTime": end,
        "deltaT": s.initial_dt_s,
        "writeControl": "adjustable",
        "writeInterval": write_interval,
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
        "functions": functions,
    }, "system")
    psi = float(s.non_orth_limiter)
    if not 0.0 <= psi <= 1.0:
        raise CaseError(f"non_orth_limiter must be in [0, 1], got {psi!r}")
    sn_grad = ("corrected",) if psi == 1.0 else (("uncorrected",) if psi == 0.0 else ("limited", "corrected", psi))
    _foam(case / "system/fvSchemes", "dictionary", "fvSchemes", {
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
        "snGradSchemes": {"default": sn_grad if len(sn_grad) > 1 else sn_grad[0]},
    }, "system")
    if s.solver == "interFoam":
        alpha_ctl = {"nAlphaCorr": 2, "nAlphaSubCycles": 1, "cAlpha": 1, "MULESCorr": True, "nLimiterIter": 3,
                     "solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-8, "relTol": 0}
    else:
        alpha_ctl = {"isoFaceTol": 1e-10, "surfCellTol": 1e-6, "nAlphaBounds": 3, "snapTol": 1e-12,
                     "clip": True, "cAlpha": 1.5, "nAlphaCorr": 1, "nAlphaSubCycles": 3}  # v1912 interIsoFoam/sloshingTank2D
    ptol = s.p_tolerance
    if s.p_solver == "PCG":
        psolver = {"solver": "PCG", "preconditioner": "DIC"}
    elif s.p_solver == "GAMG":
        psolver = {"solver": "GAMG", "smoother": "DIC", "nCellsInCoarsestLevel": 10, "cacheAgglomeration": True}
    else:
        raise CaseError(f"p_solver must be PCG or GAMG, got {s.p_solver!r}")
    _foam(case / "system/fvSolution", "dictionary", "fvSolution", {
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
            "pRefPoint": [L * x_ref, 0.0, L * z_ref],
            "pRefValue": p_ref * L * L,
        },
        "relaxationFactors": {"equations": {'".*"': 1}},
    }, "system")
    n = s.threads
    _foam(case / "system/decomposeParDict", "dictionary", "decomposeParDict", {
        "numberOfSubdomains": n,
        "method": "hierarchical",
        "coeffs": {"n": [n, 1, 1], "order": "xyz"},
        "hierarchicalCoeffs": {"n": [n, 1, 1], "order": "xyz"},
    }, "system")

    # --- constant --------------------------------------------------------------------
    _foam(case / "constant/g", "uniformDimensionedVectorField", "g",
          {"dimensions": DimensionSet(length=1, time=-2), "value": [0.0, 0.0, -g_m_s2 * L]}, "constant")
    _foam(case / "constant/hRef", "uniformDimensionedScalarField", "hRef",
          {"dimensions": DimensionSet(length=1), "value": d * L}, "constant")
    _foam(case / "constant/transportProperties", "dictionary", "transportProperties", {
        "phases": ["water", "air"],
        "water": {"transportModel": "Newtonian", "nu": nu_w * L * L, "rho": rho_w},
        "air": {"transportModel": "Newtonian", "nu": nu_a * L * L, "rho": rho_a},
        "sigma": 0.0,
    }, "constant")
    _foam(case / "constant/turbulenceProperties", "dictionary", "turbulenceProperties",
          {"simulationType": "laminar"}, "constant")
    ms = motion if motion is not None else omotion.motion_series(scene, end, dt_s=s.motion_dt_s)
    if abs(float(ms.axis_z_m) - float(scene.roll_axis_z_m)) > 1e-9:
        raise CaseError(f"motion series roll axis z={ms.axis_z_m} m differs from the scene's {scene.roll_axis_z_m} m")
    omotion.write_table(case / "constant/6DoF.dat", ms, end, length_scale=L)
    _foam(case / "constant/dynamicMeshDict", "dictionary", "dynamicMeshDict", {
        "dynamicFvMesh": "dynamicMotionSolverFvMesh",
        "motionSolverLibs": ['"libfvMotionSolvers.so"'],
        "motionSolver": "solidBody",
        "solidBodyMotionFunction": "tabulated6DoFMotion",
        "CofG": [0.0, 0.0, L * float(scene.roll_axis_z_m)],
        "timeDataFileName": '"<constant>/6DoF.dat"',
    }, "constant")

    # --- 0 -----------------------------------------------------------------------------
    side = {"type": "empty"} if s.dim == 2 else None
    def bnd(wall: dict) -> dict:
        b = {"walls": wall}
        b['"(front|back)"'] = side if side else wall
        return b
    alpha = initial_alpha(poly, mp, d) if s.mesh_layout == "rows" else omesh.water_fraction(poly, mp, d)
    _field(case / "0/alpha.water", "volScalarField", "alpha.water", DimensionSet(), alpha,
           bnd({"type": "zeroGradient"}))
    _field(case / "0/U", "volVectorField", "U", DimensionSet(length=1, time=-1), [0.0, 0.0, 0.0],
           bnd({"type": "movingWallVelocity", "value": [0.0, 0.0, 0.0]}))
    _field(case / "0/p_rgh", "volScalarField", "p_rgh", DimensionSet(mass=1, length=-1, time=-2), 0.0,
           bnd({"type": "fixedFluxPressure", "value": 0.0}))

    meta = {
        "scene": scene.name,
        "scene_dict": scene.to_dict(),
        "settings": asdict(s),
        "end_time_s": end,
        "n_cells": mp.n_cells,
        "mesh": {"levels_m": list(mp.levels_m), "nz": list(mp.nz), "nx": mp.nx, "ny": mp.ny},
        "gauges": gauge_names,
        "gauge_points": gauge_pts,
        "elevation": cols,
        "p_ref_pa": p_ref,
        "z_ref_m": z_ref,
        "fill_depth_m": d,
        "height_m": H,
    }
    (case / META_NAME).write_text(json.dumps(meta, indent=1))
    return meta


def load_meta(case_dir: str | Path) -> dict:
    p = Path(case_dir) / META_NAME
    if not p.is_file():
        raise CaseError(f"{case_dir} is not an openfoam_cases case (no {META_NAME})")
    return json.loads(p.read_text())

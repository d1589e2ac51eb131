"""Probe histories: the NetCDF contract every solver writes.

Dimensions ``time`` and ``probe``; coordinates ``time`` (s) and ``probe`` (gauge names);
variable ``pressure(time, probe)`` in Pa, the hydrodynamic pressure (total pressure at the
gauge minus the calm-tank pressure there, as Trimulyono et al. 2019 define it, §3, recorded
as ``calm_pressure(probe)``; see :func:`make_dataset` and ``Scene.calm_pressure_pa``); gauge
positions ``x, y, z (probe)`` in the tank frame (m); global attributes listed in
:data:`REQUIRED_ATTRS`, and ``complete`` (1 = a finished run, 0 = a partial result, which
:func:`open` refuses unless asked).

Optional (contract version 3; files without it stay valid): ``elevation_m(time, wave_probe)``,
the free-surface elevation (m, positive up) above the calm water level z = d, measured along
the tank's own vertical line x = ``wave_x_m(wave_probe)`` (tank frame: the line rolls and sways
with the tank; ``Scene.wave_probes``), on the same ``time`` as the pressure. Definition: with
f(z) the water fraction on the line, the elevation is z* - d where z* is the HIGHEST point of
the line at which f reaches 0.5 (f >= 0.5 just below z*, < 0.5 just above); NaN where the line
has no such point inside the tank (f < 0.5 all along it: dry; f >= 0.5 up to the line's top:
full). What a solver computes as f:

* SPH (``sph/``): the kernel-interpolated water volume fraction f(z) = sum_j V_j W(|x - x_j|, h)
  over the water particles j (the SPH summation interpolant of the field 1; Monaghan 1992,
  Annu. Rev. Astron. Astrophys. 30:543): ~1 inside the water, 0 outside, ~1/2 at a flat surface,
  below 1 where the kernel is cut by a wall (the line should lie more than 2h from it);
* interFoam (``openfoam_cases``): ``alpha.water`` of the cells the line crosses, sampled at the
  middle of the line's stretch through each cell and linear between those points; the highest
  0.5 crossing (alpha = 0.5 is the VOF interface's usual position).

A calm tank reads 0 within the solver's resolution (a particle spacing, a cell height).

Optional: coordinate ``gauge_kind(probe)``, ``wall`` or ``interior`` (``sloshing.scene.Gauge.interior``: a point
in the water, which both solvers sample where it is), present only when the scene has interior gauges.

Optional (contract version 4): free-surface snapshots at the scene's ``snapshots_s`` instants that
the run reached (the paper's Figs. 8 and 11: the free surface coloured by phase). Dimensions
``snapshot`` and ``point``; coordinate ``snapshot_time(snapshot)`` (s, the time the solver recorded,
at or within one step or output chunk after the requested ``snapshot_request_s(snapshot)``);
variables ``snapshot_x_m``, ``snapshot_z_m`` (tank frame, m) and ``snapshot_alpha`` (water fraction
0..1) on (snapshot, point), NaN-padded; attribute ``snapshot_points``: ``particles`` (SPH: every
fluid particle, alpha 1 for water and 0 for air) or ``cells`` (interFoam: cell centres and
``alpha.water``), and ``snapshot_spacing_m`` (dp or cell size, for drawing). In 3D only the points
within ``snapshot_spacing_m`` of the mid-plane y = 0 are stored (a side view, as the paper's photographs).
"""

from __future__ import annotations

import functools
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from sloshing import outputs
from sloshing.scene import Scene

__all__ = ["ProbeContractError", "REQUIRED_ATTRS", "make_dataset", "add_elevation", "has_elevation", "surface_z_m", "validate", "write", "open",
           "is_complete", "git_commit", "Snapshot", "add_snapshots", "has_snapshots", "snapshots", "gauge_column_m",
           "sample_wall_distance_m"]

REQUIRED_ATTRS = (
    "solver",
    "solver_version",
    "scene",
    "dim",
    "phases",
    "resolution_m",
    "n_elements",
    "n_steps",
    "wall_time_s",
    "device",
    "git_commit",
)
REQUIRED_COORDS = ("x", "y", "z")
CONTRACT_VERSION = "4"  # 2: attribute ``complete``, coordinate ``calm_pressure``; 3: optional ``elevation_m``; 4: snapshot_*
ELEVATION_DEFINITION = ("free-surface elevation above the calm level d along the tank-frame vertical line x = wave_x_m: "
                        "the highest point where the water fraction reaches 0.5, minus d; NaN where the line is dry or full")
CALM_DEFINITION = ("hydrodynamic: total pressure minus the calm-tank pressure calm_pressure(probe): rho_w g (d - z) "
                   "below the calm surface z = d; above it -rho_a g (z - d) when the air is modelled (phases 2), else 0")
LEGACY_DEFINITION = "hydrodynamic: total pressure minus calm-water hydrostatic rho_w g max(d - z, 0) (subtracted by the solver)"


class ProbeContractError(ValueError):
    """A probe dataset or file that does not meet the contract (message names what is wrong)."""


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """The repository's HEAD commit (with ``-dirty`` when the tree has changes), or 'unknown'; a tree exported
    without its .git (``git archive``, e.g. for a GPU machine) names its commit in $SLOSHING_GIT_COMMIT.
    Read once per process, when this module is imported: an hour-long run that spans a commit or an edit is
    labelled with the code it started from, not with the HEAD at the time it writes its file."""
    named = os.environ.get("SLOSHING_GIT_COMMIT")
    if named:
        if re.fullmatch(r"[0-9a-f]{7,40}(-dirty)?", named):
            return named
        # a value that is no commit (the first bytes of .git/HEAD, "ref: refs/he", labelled two probe files on
        # 2026-12-24): not written into a file; git is asked instead
        print(f"sloshing: note: SLOSHING_GIT_COMMIT={named!r} is not a commit id (7-40 hex digits); ignored",
              file=sys.stderr)
    root = Path(__file__).resolve().parent.parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if sha.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True, timeout=10)
        return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


git_commit()    # the run's fingerprint as the process starts (docstring)


def make_dataset(
    time_s: np.ndarray,
    pressure_pa: np.ndarray | None = None,
    scene: Scene | None = None,
    *,
    total_pressure_pa: np.ndarray | None = None,
    solver: str,
    solver_version: str,
    dim: int,
    phases: int,
    resolution_m: float,
    n_elements: int,
    n_steps: int,
    wall_time_s: float,
    device: str,
    probes: list[str] | None = None,
    complete: bool = True,
    elevation: np.ndarray | None = None,
    wave_probes: list[str] | None = None,
    **extra_attrs: Any,
) -> xr.Dataset:
    """Build a contract dataset from the gauge pressures of a run.

    Give exactly one of

    * ``total_pressure_pa`` (time, probe): the TOTAL pressure at each gauge in Pa, relative to
      the pressure at the calm free surface (a weakly compressible model's background pressure
      removed). The calm-tank pressure ``scene.calm_pressure_pa(z_gauge, phases)`` is
      subtracted here, once, and recorded as the coordinate ``calm_pressure(probe)``; a gauge
      that is dry at rest reads 0 at rest whether or not the run models the air;
    * ``pressure_pa`` (time, probe): pressure that is already hydrodynamic (the solver
      subtracted ``scene.hydrostatic_pressure_pa``; kept while solvers move to
      ``total_pressure_pa``). ``calm_pressure`` then records what the solver subtracted.

    ``complete`` is False for a partial result (a run stopped at a wall-clock budget); it is
    stored as the global attribute ``complete`` (1/0) that :func:`open` checks.

    ``elevation`` (time, wave_probe), optional: the free-surface elevation in m above the calm
    level at the wave probes ``wave_probes`` (names; default all of ``scene.wave_probes``), as the
    module docstring defines it (NaN where the line is dry or full); stored as ``elevation_m``.
    """
    if scene is None:
        raise ProbeContractError("make_dataset needs the run's scene")
    if (pressure_pa is None) == (total_pressure_pa is None):
        raise ProbeContractError("make_dataset takes exactly one of total_pressure_pa= (total) and pressure_pa= (hydrodynamic)")
    names = list(probes) if probes is not None else [g.name for g in scene.gauges]
    gauges = [scene.gauge(n) for n in names]
    t = np.asarray(time_s, dtype=np.float64)
    given = total_pressure_pa if total_pressure_pa is not None else pressure_pa
    p = np.asarray(given, dtype=np.float64)
    if p.shape != (t.shape[0], len(names)):
        raise ProbeContractError(f"pressure has shape {p.shape}, expected (time={t.shape[0]}, probe={len(names)})")
    if int(phases) not in (1, 2):
        raise ProbeContractError(f"phases must be 1 or 2, got {phases!r}")
    z = np.array([g.z_m for g in gauges], dtype=np.float64)
    if total_pressure_pa is not None:
        calm = np.asarray(scene.calm_pressure_pa(z, int(phases)), dtype=np.float64).reshape(len(names))
        p = p - calm[None, :]
        definition = CALM_DEFINITION
    else:
        calm = np.array([scene.hydrostatic_pressure_pa(n) for n in names], dtype=np.float64)
        definition = LEGACY_DEFINITION
    attrs = {
        "solver": solver,
        "solver_version": str(solver_version),
        "scene": scene.name,
        "dim": int(dim),
        "phases": int(phases),
        "resolution_m": float(resolution_m),
        "n_elements": int(n_elements),
        "n_steps": int(n_steps),
        "wall_time_s": float(wall_time_s),
        "device": str(device),
        "git_commit": git_commit(),
        "contract_version": CONTRACT_VERSION,
        "complete": int(bool(complete)),
        "fill_depth_m": float(scene.fill_depth_m),
        "motion_kind": scene.motion.kind,
        "motion_frequency_hz": float(scene.motion.frequency_hz),
        "settle_s": float(scene.settle_s),
        "pressure_definition": definition,
    }
    for k, v in extra_attrs.items():
        attrs[k] = v if isinstance(v, (int, float, str, np.integer, np.floating)) else str(v)
    ds = xr.Dataset(
        {"pressure": (("time", "probe"), p, {"units": "Pa", "long_name": "hydrodynamic pressure"})},
        coords={
            "time": ("time", t, {"units": "s"}),
            "probe": ("probe", names),
            "x": ("probe", [g.x_m for g in gauges], {"units": "m", "long_name": "gauge x, tank frame"}),
            "y": ("probe", [g.y_m for g in gauges], {"units": "m", "long_name": "gauge y, tank frame"}),
            "z": ("probe", z, {"units": "m", "long_name": "gauge z, tank frame"}),
            "hydrostatic_pressure": ("probe", [scene.hydrostatic_pressure_pa(n) for n in names],
                                     {"units": "Pa", "long_name": "calm-water hydrostatic rho_w g max(d - z, 0)"}),
            "calm_pressure": ("probe", calm, {"units": "Pa", "long_name": "calm-tank pressure subtracted from the total"}),
        },
        attrs=attrs,
    )
    if any(g.interior for g in gauges):   # only then: files of wall gauges alone keep their layout
        ds.coords["gauge_kind"] = ("probe", ["interior" if g.interior else "wall" for g in gauges],
                                   {"long_name": "wall: a gauge on the wall (SPH samples it gauge_offset_h h in); "
                                                 "interior: a point in the water, sampled where it is"})
    if elevation is not None:
        add_elevation(ds, elevation, scene, wave_probes)
    elif wave_probes is not None:
        raise ProbeContractError("make_dataset: wave_probes= given without elevation=")
    validate(ds)
    return ds


def sample_wall_distance_m(ds: xr.Dataset, scene: Scene, wall_of: str | None = None) -> xr.DataArray:
    """Per probe, how far from the wall (m) the solver samples the pressure: a wall gauge's ``gauge_offset_h``
    smoothing lengths where the file records them (SPH: attributes ``gauge_offset_h``, ``smoothing_length_m``), else
    0 (a wall-face reading: interFoam); an interior gauge's distance to the nearest wall
    (``Scene.wall_distance_m``), or with ``wall_of`` (a wall gauge's name) its distance from that gauge's wall line
    along the wall's inward normal."""
    off = float(ds.attrs.get("gauge_offset_h", 0.0)) * float(ds.attrs.get("smoothing_length_m", 0.0))
    names = [str(n) for n in ds["probe"].values]
    if wall_of is not None:
        w, nrm = scene.gauge(wall_of), np.asarray(scene.gauge_normal(wall_of))

        def inner(n):
            g = scene.gauge(n)
            return float(np.dot([g.x_m - w.x_m, g.z_m - w.z_m], nrm))
    else:
        inner = scene.wall_distance_m
    d = [inner(n) if scene.gauge(n).interior else off for n in names]
    return xr.DataArray(np.array(d, dtype=float), coords={"probe": names}, dims="probe",
                        attrs={"units": "m", "long_name": "distance from the wall where the pressure is sampled"})


def add_elevation(ds: xr.Dataset, elevation: np.ndarray, scene: Scene, wave_probes: list[str] | None = None) -> xr.Dataset:
    """Put ``elevation_m(time, wave_probe)`` (m; module docstring) and ``wave_x_m`` into ``ds`` (in place; returned)."""
    names = list(wave_probes) if wave_probes is not None else [w.name for w in scene.wave_probes]
    if not names:
        raise ProbeContractError(f"elevation given but scene {scene.name!r} has no wave probes")
    try:
        wps = [scene.wave_probe(n) for n in names]
    except ValueError as exc:
        raise ProbeContractError(str(exc)) from None
    e = np.asarray(elevation, dtype=np.float64)
    nt = ds.sizes["time"]
    if e.shape != (nt, len(names)):
        raise ProbeContractError(f"elevation has shape {e.shape}, expected (time={nt}, wave_probe={len(names)})")
    if np.isinf(e).any():
        raise ProbeContractError("elevation holds infinite values (NaN marks a dry or full line)")
    ds["elevation_m"] = (("time", "wave_probe"), e, {"units": "m", "long_name": "free-surface elevation above the calm level",
                                                     "definition": ELEVATION_DEFINITION})
    ds.coords["wave_probe"] = ("wave_probe", names)
    ds.coords["wave_x_m"] = ("wave_probe", np.array([w.x_m for w in wps], dtype=np.float64),
                             {"units": "m", "long_name": "wave probe x, tank frame"})
    return ds


SNAPSHOT_POINTS = ("particles", "cells")
# A VOF volume fraction overshoots [0, 1] by round-off of its bounded advection (interFoam's MULES limiter holds it
# to about its solver tolerance: -4.5e-6 seen in the fig11 4 mm roll at 16 s); beyond this a field is broken.
SNAPSHOT_ALPHA_TOLERANCE = 1e-3


@dataclass(frozen=True)
class Snapshot:
    """One free-surface snapshot (module docstring): tank-frame points (m) and their water fraction (0..1)."""

    request_s: float
    time_s: float
    x_m: np.ndarray
    z_m: np.ndarray
    alpha: np.ndarray


def add_snapshots(ds: xr.Dataset, shots: list[Snapshot], points: str, spacing_m: float) -> xr.Dataset:
    """Put the snapshot_* variables (module docstring) into ``ds`` (in place; returned); nothing when ``shots`` is empty."""
    if not shots:
        return ds
    if points not in SNAPSHOT_POINTS:
        raise ProbeContractError(f"snapshot points must be one of {SNAPSHOT_POINTS}, got {points!r}")
    if not (np.isfinite(spacing_m) and spacing_m > 0):
        raise ProbeContractError(f"snapshot spacing must be a positive length in m, got {spacing_m!r}")
    n = max(len(s.x_m) for s in shots)
    grid = {k: np.full((len(shots), n), np.nan) for k in ("x", "z", "alpha")}
    for i, s in enumerate(shots):
        x, z, a = (np.asarray(v, dtype=np.float64).ravel() for v in (s.x_m, s.z_m, s.alpha))
        if not (x.shape == z.shape == a.shape):
            raise ProbeContractError(f"snapshot at {s.time_s} s: x, z and alpha differ in length ({len(x)}, {len(z)}, {len(a)})")
        if not (np.isfinite(x).all() and np.isfinite(z).all() and np.isfinite(a).all()):
            raise ProbeContractError(f"snapshot at {s.time_s} s holds non-finite values")
        if a.size and (a.min() < -SNAPSHOT_ALPHA_TOLERANCE or a.max() > 1 + SNAPSHOT_ALPHA_TOLERANCE):
            raise ProbeContractError(f"snapshot at {s.time_s} s: alpha outside 0..1 ({a.min():.3g} .. {a.max():.3g})")
        grid["x"][i, : len(x)], grid["z"][i, : len(x)], grid["alpha"][i, : len(x)] = x, z, np.clip(a, 0.0, 1.0)
    t = np.array([s.time_s for s in shots], dtype=np.float64)
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        raise ProbeContractError("snapshot times are not strictly increasing")
    ds.coords["snapshot_time"] = ("snapshot", t, {"units": "s", "long_name": "time of the snapshot"})
    ds.coords["snapshot_request_s"] = ("snapshot", np.array([s.request_s for s in shots], dtype=np.float64),
                                       {"units": "s", "long_name": "requested instant (scene snapshots_s)"})
    ds["snapshot_x_m"] = (("snapshot", "point"), grid["x"], {"units": "m", "long_name": "point x, tank frame"})
    ds["snapshot_z_m"] = (("snapshot", "point"), grid["z"], {"units": "m", "long_name": "point z, tank frame"})
    ds["snapshot_alpha"] = (("snapshot", "point"), grid["alpha"], {"units": "1", "long_name": "water fraction"})
    ds.attrs["snapshot_points"] = points
    ds.attrs["snapshot_spacing_m"] = float(spacing_m)
    return ds


def has_snapshots(ds: xr.Dataset) -> bool:
    """True when the dataset carries free-surface snapshots (contract version 4)."""
    return "snapshot_alpha" in ds.data_vars


def snapshots(ds: xr.Dataset) -> list[Snapshot]:
    """The dataset's snapshots, padding removed ([] without any)."""
    if not has_snapshots(ds):
        return []
    out = []
    for i in range(ds.sizes["snapshot"]):
        x = ds["snapshot_x_m"].values[i]
        keep = np.isfinite(x)
        out.append(Snapshot(float(ds["snapshot_request_s"].values[i]), float(ds["snapshot_time"].values[i]), x[keep],
                            ds["snapshot_z_m"].values[i][keep], ds["snapshot_alpha"].values[i][keep]))
    return out


def validate(ds: xr.Dataset, where: str = "probe dataset") -> xr.Dataset:
    """Raise :class:`ProbeContractError` naming the first thing that breaks the contract."""
    missing = [a for a in REQUIRED_ATTRS if a not in ds.attrs]
    if missing:
        raise ProbeContractError(f"{where}: missing global attribute(s): {', '.join(missing)}")
    if "pressure" not in ds.data_vars:
        raise ProbeContractError(f"{where}: missing variable 'pressure'")
    if tuple(ds["pressure"].dims) != ("time", "probe"):
        raise ProbeContractError(f"{where}: pressure has dims {tuple(ds['pressure'].dims)}, expected ('time', 'probe')")
    for c in ("time", "probe", *REQUIRED_COORDS):
        if c not in ds.coords:
            raise ProbeContractError(f"{where}: missing coordinate '{c}'")
    for c in REQUIRED_COORDS:
        if ds[c].dims != ("probe",):
            raise ProbeContractError(f"{where}: coordinate '{c}' must be along 'probe'")
    units = ds["pressure"].attrs.get("units")
    if units != "Pa":
        raise ProbeContractError(f"{where}: pressure units are {units!r}, expected 'Pa'")
    t = ds["time"].values
    if t.size < 1:
        raise ProbeContractError(f"{where}: no time samples")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise ProbeContractError(f"{where}: time is not strictly increasing")
    if "complete" in ds.attrs and ds.attrs["complete"] not in (0, 1):
        raise ProbeContractError(f"{where}: attribute complete must be 0 or 1, got {ds.attrs['complete']!r}")
    if ds.attrs["dim"] not in (2, 3):
        raise ProbeContractError(f"{where}: dim must be 2 or 3, got {ds.attrs['dim']}")
    if "elevation_m" in ds.data_vars:
        e = ds["elevation_m"]
        if tuple(e.dims) != ("time", "wave_probe"):
            raise ProbeContractError(f"{where}: elevation_m has dims {tuple(e.dims)}, expected ('time', 'wave_probe')")
        if e.attrs.get("units") != "m":
            raise ProbeContractError(f"{where}: elevation_m units are {e.attrs.get('units')!r}, expected 'm'")
        for c in ("wave_probe", "wave_x_m"):
            if c not in ds.coords:
                raise ProbeContractError(f"{where}: elevation_m without coordinate '{c}'")
        if ds["wave_x_m"].dims != ("wave_probe",):
            raise ProbeContractError(f"{where}: coordinate 'wave_x_m' must be along 'wave_probe'")
    snap = [v for v in ("snapshot_x_m", "snapshot_z_m", "snapshot_alpha") if v in ds.data_vars]
    if snap:
        if len(snap) < 3 or "snapshot_time" not in ds.coords:
            raise ProbeContractError(f"{where}: snapshots need snapshot_x_m, snapshot_z_m, snapshot_alpha and snapshot_time")
        for v in snap:
            if tuple(ds[v].dims) != ("snapshot", "point"):
                raise ProbeContractError(f"{where}: {v} has dims {tuple(ds[v].dims)}, expected ('snapshot', 'point')")
        if ds.attrs.get("snapshot_points") not in SNAPSHOT_POINTS:
            raise ProbeContractError(f"{where}: attribute snapshot_points must be one of {SNAPSHOT_POINTS}")
    return ds


def surface_z_m(z_m: np.ndarray, fraction: np.ndarray, level: float = 0.5) -> np.ndarray:
    """Height (m) of the highest ``level`` crossing of a water fraction sampled along a line.

    ``z_m`` (n,) strictly increasing sample heights; ``fraction`` (..., n) the water fraction
    there (any leading shape, e.g. time). The crossing is linear between the highest sample
    with f >= level and the one above it (module docstring); NaN where no sample reaches
    ``level`` (dry line) or the top sample does (full line), and where a sample next to the
    crossing is NaN. Subtract d for the elevation.
    """
    z = np.asarray(z_m, dtype=np.float64)
    f = np.asarray(fraction, dtype=np.float64)
    if z.ndim != 1 or z.size < 2 or not np.all(np.diff(z) > 0):
        raise ProbeContractError("surface_z_m: z_m must be 1-D, at least 2 points, strictly increasing")
    if f.shape[-1] != z.size:
        raise ProbeContractError(f"surface_z_m: fraction has {f.shape[-1]} points along the line, z_m has {z.size}")
    wet = f >= level
    n = z.size
    k = n - 1 - np.argmax(wet[..., ::-1], axis=-1)  # highest wet sample (k = n - 1 when none is wet: masked below)
    ok = wet.any(axis=-1) & (k < n - 1)
    kk = np.minimum(k, n - 2)
    f0 = np.take_along_axis(f, kk[..., None], -1)[..., 0]
    f1 = np.take_along_axis(f, kk[..., None] + 1, -1)[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        s = (f0 - level) / (f0 - f1)
    out = z[kk] + s * (z[kk + 1] - z[kk])
    return np.where(ok, out, np.nan)


def total_pressure(ds: xr.Dataset) -> xr.DataArray:
    """The gauges' total pressure [Pa]: the stored hydrodynamic ``pressure`` plus the ``calm_pressure`` that
    :func:`make_dataset` subtracted (so a dry gauge reads about 0 in every solver)."""
    return (ds["pressure"] + ds["calm_pressure"]).assign_attrs(units="Pa", long_name="total gauge pressure")


def has_elevation(ds: xr.Dataset) -> bool:
    """True when the dataset carries the optional ``elevation_m`` (contract version 3)."""
    return "elevation_m" in ds.data_vars


def gauge_column_m(ds: xr.Dataset) -> xr.DataArray:
    """The water column above each gauge [m] (time, probe): the free surface at the wave probe nearest the gauge
    in x on the gauge's side of the tank (``elevation_m`` + the calm level ``fill_depth_m``; tank frame) minus the
    gauge's ``z``. NaN where that line is dry or full, or for a gauge with no wave probe on its side. The
    coordinate ``column_wave_probe(probe)`` names the line used ("" for none). ``sloshing.metrics
    .column_pressure_ratio`` reads the gauge's pressure against it."""
    if not has_elevation(ds):
        raise ProbeContractError("gauge_column_m needs elevation_m (contract version 3: a run with wave probes)")
    wx = ds["wave_x_m"].values
    names, cols = [], []
    for g, xg in zip(ds["probe"].values, ds["x"].values):
        side = np.flatnonzero(np.sign(wx) == np.sign(xg)) if xg != 0 else np.arange(wx.size)
        if side.size == 0:
            names.append("")
            cols.append(np.full(ds.sizes["time"], np.nan))
            continue
        k = side[np.argmin(np.abs(wx[side] - xg))]
        names.append(str(ds["wave_probe"].values[k]))
        cols.append(ds["elevation_m"].isel(wave_probe=k).values + float(ds.attrs["fill_depth_m"]) - float(ds["z"].sel(probe=g)))
    return xr.DataArray(np.stack(cols, axis=-1), dims=("time", "probe"),
                        coords={"time": ds["time"], "probe": ds["probe"], "column_wave_probe": ("probe", names)},
                        attrs={"units": "m", "long_name": "water column above the gauge at the nearest wave probe"})


def write(ds: xr.Dataset, path: str | Path) -> Path:
    """Validate and write NetCDF4 atomically through :func:`sloshing.outputs.replacing`.

    Refuses a target that is not a regular file (``/dev/full``, a directory, a fifo) before
    writing; an older file at ``path`` survives a failed write as ``<path>.previous``.
    """
    validate(ds)
    target = outputs.check_target(path)
    with outputs.replacing(target) as tmp:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4")
    return target


def open(path: str | Path, *, allow_partial: bool = False) -> xr.Dataset:  # noqa: A001 - mirrors xarray.open_dataset
    """Open and validate a probe file; the data are loaded and the file closed.

    A file whose global attribute ``complete`` is 0 (a partial result, e.g. the
    ``<out>.partial.nc`` of ``benchmarks/paper_run.py``) is refused unless ``allow_partial``;
    files without the attribute (written before contract version 2) count as complete.
    """
    path = Path(path)
    if not path.is_file():
        raise ProbeContractError(f"probe file not found: {path}")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise ProbeContractError(f"{path}: not a readable NetCDF file ({str(exc).splitlines()[0]})") from None
    validate(ds, where=str(path))
    if not allow_partial and not is_complete(ds):
        reached = ds.attrs.get("sim_time_reached_s", float(ds["time"].values[-1]))
        raise ProbeContractError(f"{path}: a partial result (complete = 0, ends at t = {float(reached):g} s); "
                                 "refused unless partial results are asked for (allow_partial=True; the "
                                 "CLI's --allow-partial where a command has it)")
    return ds


def is_complete(ds: xr.Dataset) -> bool:
    """True unless the dataset says it is partial (``complete`` = 0); a missing attribute counts as complete."""
    return int(ds.attrs.get("complete", 1)) != 0

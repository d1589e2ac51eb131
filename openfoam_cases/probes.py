"""Read OpenFOAM probe output and convert it to the ``sloshing.probes`` contract.

Wall pressure: a ``patchProbes`` function object (v1912 ``src/sampling/probes/patchProbes``)
samples ``p`` on the ``walls`` patch face nearest to each gauge, with ``fixedLocations
false`` so that the face found at t = 0 is kept while the mesh moves (v1912 ``probes.H``:
"fixedLocations: do not recalculate cells if mesh moves"). Why a wall face rather than a
cell probe offset along ``scene.gauge_normal``:

* the gauge is a flush wall transducer; the face value of ``p`` is what interFoam
  imposes on the wall (``p = p_rgh + rho gh`` on the boundary, with ``gh`` at the face
  centre), so there is no interpolation and no choice of offset;
* ``mesh.py`` puts a grid line at ``z_gauge -/+ cell/2`` for gauges on the side wall and on
  chamfers, so the face is centred on the gauge: no hydrostatic offset at rest (a cell
  probe returns the cell-centre value, up to cell/2 lower or higher: rho g cell/2 = 20 Pa at
  4 mm, i.e. 27 % of P1's 73.5 Pa at 25 % fill);
* gauges on the floor or roof have every face centre at their height.

Output file (v1912): ``postProcessing/<name>/<startTime>/p``, comment lines starting with
``#`` and then ``time v0 v1 ...``; restarts add another ``<startTime>`` directory, so all
are merged and duplicate times dropped (later directory wins).

Conversion: ``p_Pa = p_foam / length_scale**2`` (the case may run in millimetres, see the
package docstring): the total pressure relative to the calm free-surface pressure (what it is
relative to: ``run.to_dataset``), which ``sloshing.probes.make_dataset`` turns into the
hydrodynamic pressure by subtracting ``scene.calm_pressure_pa(z_gauge, phases=2)``.

Interior gauges (``sloshing.scene.Gauge.interior``: points in the water, off the walls): a cell ``probes``
function object ``interiorPressure`` samples ``p`` and ``alpha.water`` of the cell holding each point (v1912
``probes``: the cell value, no interpolation), written every time step like the wall gauges; its columns go back
into the scene's gauge order. The cell centre lies up to half a cell from the point: at rest that is up to
rho g cell/2 (15 Pa at 3 mm) vertically, unless the point's height is a cell-row centre (a wall gauge at the same
height puts a one-cell band there, ``mesh.py``).

The same ``patchProbes`` also samples ``alpha.water`` on the gauge faces (``zeroGradient`` on the
walls, so the wall cell's volume fraction): ``gauge_alpha(time, probe)`` in the dataset, the
gauge's wet fraction (0 dry, 1 wet), an interFoam extra beside the contract.

Wave probes (``case.wave_lines``): ``postProcessing/waveAlpha/<t>/alpha.water``, one cell-valued
``alpha.water`` per cell that each tank-frame vertical line crosses (the cells move with the
tank); the elevation is ``sloshing.probes.surface_z_m`` (highest alpha = 0.5 crossing, linear
between the samples' heights) minus the fill depth, NaN where the line is dry or full.

Velocity cap (``CaseSettings.velocity_limit_m_s``): ``postProcessing/velocityCapWatch/<t>/fieldMinMax.dat``
(``case.velocity_cap_watch``), ``time min|U| max|U|`` after every step, in case units; a step whose max is
the cap is one the cap acted in (:func:`velocity_cap_counts`).

Snapshots (probe contract 4; ``case`` module docstring, "Snapshots"): ``<t>/alpha.water`` written by the
case's ``writeObjects`` at each instant of ``meta["snapshots_s"]`` (``0/alpha.water`` for t = 0), and the
cell centres ``0/C`` (``postProcess -func writeCellCentres -time 0``, made by ``run``). The mesh moves as
a solid body and is at its rest position at t = 0, so ``0/C`` divided by ``length_scale`` is every cell's
tank-frame position in m at every time; cell order is the same in every field file. Decomposed runs are
read after ``run`` has reconstructed ``alpha.water`` at those times (:func:`read_snapshots` reads the
top-level case only). Each request is served by the earliest time directory at or after it (10^-9 s
relative slack for the directory name's 10 digits), and only within :func:`snapshot_lag_s` of it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foamlib import FoamFieldFile, FoamFile

from sloshing.probes import Snapshot, surface_z_m

from . import case as ocase

__all__ = ["ProbeReadError", "read_probe_dir", "read_case_probes", "field_times", "match_snapshot_times",
           "snapshot_lag_s", "read_snapshots", "level_offset_pa", "case_level_offset_pa", "on_times",
           "LEVEL_DRY_ALPHA", "at_cap", "velocity_cap_counts", "read_velocity_cap"]

# pRefPoint's cell counts as air below this water fraction (VOF droplets smear to alpha ~ 1e-3; an interface
# cell is 0.5): above it the pressure level comes from the driest other roof probe (case module doc)
LEVEL_DRY_ALPHA = 0.1


def level_offset_pa(p_level_pa: np.ndarray, alpha_level: np.ndarray, p_calm_pa: float,
                    dry_alpha: float = LEVEL_DRY_ALPHA) -> tuple[np.ndarray, np.ndarray]:
    """The correction of interFoam's pressure level at each time (case module doc, "Pressure reference").

    ``p_level_pa`` and ``alpha_level`` (n_times, n_points): p [Pa] and alpha.water at the pressure-level probes,
    column 0 at pRefPoint, where interFoam pins p to ``p_calm_pa`` (the calm air pressure at that height, the same
    for every column: one cell row). Returns (offset [Pa], source column) per time: 0 and column 0 while
    pRefPoint is dry (alpha < dry_alpha), else ``p_calm_pa - p`` at the driest column (the ullage there read back
    to its calm pressure). Add the offset to every p of that time."""
    p = np.asarray(p_level_pa, float)
    a = np.asarray(alpha_level, float)
    if p.shape != a.shape or p.ndim != 2 or p.shape[1] < 1:
        raise ValueError(f"pressure-level samples: p {p.shape} and alpha {a.shape} must be (times, points)")
    src = np.where(a[:, 0] < dry_alpha, 0, np.argmin(a, axis=1))
    rows = np.arange(len(p))
    off = np.where(src == 0, 0.0, p_calm_pa - p[rows, src])
    return off, src


class ProbeReadError(RuntimeError):
    """Probe output missing or unreadable (one-line message)."""


def _read_one(path: Path, n_expected: int | None) -> np.ndarray:
    rows = []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            s = s.replace("(", " ").replace(")", " ")
            try:
                rows.append([float(v) for v in s.split()])
            except ValueError:
                raise ProbeReadError(f"{path}: cannot parse line {line.strip()[:60]!r}") from None
    if not rows:
        return np.zeros((0, (n_expected or 0) + 1))
    width = len(rows[0])
    rows = [r for r in rows if len(r) == width]  # a line cut by a kill is dropped
    a = np.array(rows, dtype=float)
    if n_expected is not None and a.shape[1] != n_expected + 1:
        raise ProbeReadError(f"{path}: {a.shape[1] - 1} probe columns, expected {n_expected}")
    return a


def read_probe_dir(case_dir: str | Path, name: str, field: str, n_expected: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(time (n,), values (n, n_probes)) from ``postProcessing/<name>/*/<field>``."""
    base = Path(case_dir) / "postProcessing" / name
    if not base.is_dir():
        raise ProbeReadError(f"no probe output {base} (did the solver run the '{name}' function object?)")
    dirs = []
    for d in base.iterdir():
        try:
            dirs.append((float(d.name), d))
        except ValueError:
            continue
    if not dirs:
        raise ProbeReadError(f"no time directories in {base}")
    parts = []
    for _, d in sorted(dirs):
        f = d / field
        if f.is_file():
            parts.append(_read_one(f, n_expected))
    if not parts or sum(len(p) for p in parts) == 0:
        raise ProbeReadError(f"probe output {base}/*/{field} holds no samples")
    a = np.vstack([p for p in parts if len(p)])
    # keep the last occurrence of each time (a restart rewrites from its start time)
    t = a[:, 0]
    order = np.argsort(t, kind="stable")
    t_sorted = t[order]
    keep_last = np.append(np.diff(t_sorted) > 0, True)
    idx = order[keep_last]
    return a[idx, 0], a[idx, 1:]


def at_cap(umax, cap: float):
    """Whether a step's max |U| is at the velocity cap (``limitVelocity`` rescales to exactly ``max``: 1e-6
    relative slack for the printed digits); nan counts as at the cap. Same units for both."""
    return ~(np.asarray(umax, dtype=float) < cap * (1.0 - 1e-6))


def velocity_cap_counts(t_s: np.ndarray, umax: np.ndarray, cap: float) -> dict:
    """What the cap did over a run, from each step's end time ``t_s`` (s) and max |U| ``umax`` (units of
    ``cap``), as probe-file attributes: steps at the cap and their share, the simulated time they span
    (their time steps summed), and the longest unbroken hold (s) with its start time (-1 without one)."""
    t = np.asarray(t_s, dtype=float)
    dt = np.diff(t, prepend=0.0)  # the first step starts at 0 (a restart's first hold is counted from 0 too)
    hit = at_cap(umax, cap)
    longest, start, i = 0.0, -1.0, 0
    while i < len(t):
        if hit[i]:
            j = i
            while j + 1 < len(t) and hit[j + 1]:
                j += 1
            held = t[j] - (t[i] - dt[i])
            if held > longest:
                longest, start = float(held), float(t[i] - dt[i])
            i = j + 1
        else:
            i += 1
    n = int(len(t))
    return {"velocity_cap_steps": int(hit.sum()), "velocity_cap_watched_steps": n,
            "velocity_cap_step_share": float(hit.sum() / n) if n else 0.0,
            "velocity_cap_time_s": float(dt[hit].sum()), "velocity_cap_longest_hold_s": longest,
            "velocity_cap_longest_hold_start_s": start}


def read_velocity_cap(case_dir: str | Path, meta: dict) -> dict:
    """:func:`velocity_cap_counts` of a capped case's watch file, with the cap itself (m/s) and the watch's
    hold limit as attributes; {} for a case without a cap."""
    s = meta["settings"]
    if s.get("velocity_limit_m_s") is None:
        return {}
    t, v = read_probe_dir(case_dir, "velocityCapWatch", "fieldMinMax.dat", n_expected=2)
    out = velocity_cap_counts(t, v[:, 1], float(s["velocity_limit_m_s"]) * float(s["length_scale"]))
    return {"velocity_limit_m_s": float(s["velocity_limit_m_s"]),
            "velocity_cap_hold_s": float(s.get("velocity_cap_hold_s", ocase.CAP_HOLD_S))} | out


def on_times(t: np.ndarray, t_samples: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Samples ``v`` (n_samples, columns) of another probe file at the times ``t``: as they are when that file has
    the same times, else linear per column (a line cut by a kill in one file only)."""
    if t_samples.shape == t.shape and np.array_equal(t_samples, t):
        return v
    return np.stack([np.interp(t, t_samples, col) for col in v.T], axis=1)


def case_level_offset_pa(case_dir: str | Path, meta: dict, t: np.ndarray, name: str = "pressureLevel",
                         n_points: int | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """:func:`level_offset_pa` at the times ``t`` from a case's pressure-level probes (function object ``name``,
    pRefPoint first; ``p`` in case units, converted with ``length_scale``): (offset [Pa], source column, number
    of probes). Raises :class:`ProbeReadError` when the samples are missing."""
    L = float(meta["settings"].get("length_scale", 1.0))
    tp, p = read_probe_dir(case_dir, name, "p", n_points)
    ta, a = read_probe_dir(case_dir, name, "alpha.water", n_points)
    off, src = level_offset_pa(on_times(t, tp, p) / (L * L), np.clip(on_times(t, ta, a), 0.0, 1.0),
                               float(meta["p_ref_pa"]))
    return off, src, p.shape[1]


def _gauge_samples(case_dir: str | Path, meta: dict, field: str) -> tuple[np.ndarray, np.ndarray]:
    """(time, values (n, gauges)) of ``field`` at every gauge in ``meta["gauges"]`` order: the wall gauges from
    ``gaugePressure`` (patchProbes), the interior ones from ``interiorPressure`` (cell probes), the latter on the
    former's times (module doc)."""
    names = list(meta["gauges"])
    inner = set(meta.get("interior_gauges", ()))
    wall_cols = [i for i, n in enumerate(names) if n not in inner]
    inner_cols = [i for i, n in enumerate(names) if n in inner]
    parts = []
    if wall_cols:
        parts.append((wall_cols, *read_probe_dir(case_dir, "gaugePressure", field, len(wall_cols))))
    if inner_cols:
        parts.append((inner_cols, *read_probe_dir(case_dir, "interiorPressure", field, len(inner_cols))))
    t = parts[0][1]
    out = np.empty((len(t), len(names)))
    for cols, tk, vk in parts:
        out[:, cols] = on_times(t, tk, vk)
    return t, out


def read_case_probes(case_dir: str | Path, meta: dict, *, require_waves: bool = True) -> dict:
    """Gauge pressure (Pa, total: p at the face, with the pressure level corrected while pRefPoint is wet:
    ``level_offset_pa``), wall-column and wave-probe elevations (m) from a case.

    A case whose metadata lists wave lines or pressure-level points but has no ``waveAlpha`` or
    ``pressureLevel`` samples raises :class:`ProbeReadError` (they are part of such a case), unless
    ``require_waves`` is False (a run stopped before its first sample: ``run.partial_dataset``).
    """
    L = float(meta["settings"].get("length_scale", 1.0))
    t, p = _gauge_samples(case_dir, meta, "p")
    out = {"time_s": t, "p_total_pa": p / (L * L)}
    if meta.get("level_points"):       # cases written before 2026-12-22 have none: interFoam's level as it stands
        try:
            off, src, _ = case_level_offset_pa(case_dir, meta, t, n_points=len(meta["level_points"]))
        except ProbeReadError:
            if require_waves:          # a finished case must have them; a stopped one keeps its raw gauges
                raise
        else:
            out.update(level_offset_pa=off, level_source=src)
            out["p_total_pa"] = out["p_total_pa"] + off[:, None]
    try:  # cases written before the gauges sampled alpha.water have no such file
        ta, a = _gauge_samples(case_dir, meta, "alpha.water")
        out["gauge_alpha"] = np.clip(on_times(t, ta, a), 0.0, 1.0)
    except ProbeReadError:
        pass
    el = meta.get("elevation") or {}
    if el:
        n = len(el["dz_m"])
        try:
            ta, a = read_probe_dir(case_dir, "wallAlpha", "alpha.water", 2 * n)
        except ProbeReadError:  # the wall columns stay optional, as before the wave probes
            ta = None
        if ta is not None:
            dz = np.asarray(el["dz_m"], float)
            a = np.clip(a, 0.0, 1.0)
            left = el["z_lo_m"] + a[:, :n] @ dz - meta["fill_depth_m"]
            right = el["z_lo_m"] + a[:, n:] @ dz - meta["fill_depth_m"]
            out.update(eta_time_s=ta, eta_left_m=left, eta_right_m=right)
    lines = meta.get("wave_lines") or {}
    if lines:
        counts = [len(w["z_m"]) for w in lines.values()]
        try:
            tw, a = read_probe_dir(case_dir, "waveAlpha", "alpha.water", sum(counts))
        except ProbeReadError:
            if require_waves:
                raise
            return out
        cols = np.cumsum([0] + counts)
        el = np.stack([surface_z_m(w["z_m"], a[:, cols[i]:cols[i + 1]]) - meta["fill_depth_m"]
                       for i, w in enumerate(lines.values())], axis=1)
        out.update(wave_time_s=tw, wave_probes=list(lines), wave_elevation_m=el)
    return out


def field_times(root: str | Path, field: str = "alpha.water") -> list[tuple[float, str]]:
    """(time in s, directory name) of every time directory under ``root`` that holds ``field``, sorted."""
    out = []
    for d in Path(root).iterdir():
        try:
            t = float(d.name)
        except ValueError:
            continue
        if (d / field).is_file():
            out.append((t, d.name))
    return sorted(out)


def snapshot_lag_s(meta: dict) -> float:
    """Latest a snapshot may come after its request (s): two of the longest time steps (``max_dt_s``; OpenFOAM's
    write-time adjustment may stretch one step up to 2x, v1912 ``Time::adjustDeltaT``)."""
    return 2.0 * float(meta["settings"]["max_dt_s"])


def match_snapshot_times(requests: list[float], times: list[tuple[float, str]], lag_s: float) -> dict[float, str]:
    """{request (s): directory name}: the earliest of ``times`` (``field_times``) at or after each request, if it
    is within ``lag_s``; a request without one is left out. A directory serves one request (the first)."""
    out, used = {}, set()
    for r in sorted(requests):
        tol = 1e-9 * max(1.0, abs(r))
        after = [(t, n) for t, n in times if t >= r - tol]
        if after and after[0][0] - r <= lag_s and after[0][1] not in used:
            out[r] = after[0][1]
            used.add(after[0][1])
    return out


def _time_of(d: Path) -> float:
    """The time (s) of a written time directory: ``uniform/time``'s ``value`` (full precision), else its name."""
    try:
        return float(FoamFile(d / "uniform/time")["value"])
    except Exception:  # noqa: BLE001 - a directory without uniform/time (reconstructed, or cut by a kill)
        return float(d.name)


def read_snapshots(case_dir: str | Path, meta: dict, *, complete: bool = True) -> list[Snapshot]:
    """The case's free-surface snapshots (module docstring) as ``sloshing.probes.Snapshot`` (x, z in m, tank frame).

    Needs ``0/C`` (``run`` writes it). 3D: only the cells whose centre is within one cell size (``cell_m``) of
    the mid-plane y = 0. A finished run (``complete``) must have every instant of ``meta["snapshots_s"]``: one
    missing raises :class:`ProbeReadError`; a partial run gives the instants it reached.
    """
    case = Path(case_dir)
    requests = [float(t) for t in meta.get("snapshots_s") or []]
    if not requests:
        return []
    s = meta["settings"]
    L, cell = float(s.get("length_scale", 1.0)), float(s["cell_m"])
    cfile = case / "0" / "C"
    if not cfile.is_file():
        raise ProbeReadError(f"no cell centres {cfile} (postProcess -func writeCellCentres -time 0)")
    c = np.asarray(FoamFieldFile(cfile).internal_field, dtype=float).reshape(-1, 3) / L
    keep = np.abs(c[:, 1]) <= cell if int(s["dim"]) == 3 else np.ones(len(c), bool)
    found = match_snapshot_times(requests, field_times(case), snapshot_lag_s(meta))
    missing = [r for r in requests if r not in found]
    if complete and missing:
        raise ProbeReadError(f"{case}: no alpha.water written at or within {snapshot_lag_s(meta):g} s after the snapshot "
                             f"instant(s) {missing} s of a finished run (the case's writeObjects snapshot* function objects)")
    shots = []
    for r, name in sorted(found.items()):
        f = case / name / "alpha.water"
        try:
            a = np.asarray(FoamFieldFile(f).internal_field, dtype=float)
        except Exception as exc:  # noqa: BLE001 - foamlib raises several kinds for a cut file
            if not complete:
                continue  # a partial run: the file a kill cut is left out
            raise ProbeReadError(f"{f}: unreadable ({type(exc).__name__}: {str(exc).splitlines()[0][:80] if str(exc) else ''})") from None
        if a.ndim == 0:  # "uniform v"
            a = np.full(len(c), float(a))
        if a.shape != (len(c),):
            raise ProbeReadError(f"{f}: {a.size} values for {len(c)} cells")
        shots.append(Snapshot(request_s=r, time_s=_time_of(case / name), x_m=c[keep, 0], z_m=c[keep, 2], alpha=a[keep]))
    return shots

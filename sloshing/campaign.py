"""Campaign logic behind the workflow: run preparation, comparisons, speed against error,
mesh convergence. The Snakemake adapters in ``workflow/scripts/`` only call these.

Metrics follow Trimulyono et al. (2019), doi:10.3390/jmse7080247, §5: arithmetic mean
pressure, mean of the per-cycle peak pressure over nine excitation cycles, and RMSE of a
candidate against a reference on the reference's time samples (``sloshing.metrics``).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
import yaml

from sloshing import metrics, motion, outputs, probes, scene
from sloshing.factors import artificial_viscosity_m2_s

log = logging.getLogger(__name__)

PAPER_N_CYCLES = 9  # Trimulyono et al. 2019, §5.1: mean of peaks "over nine cycles"
HYDROSTATIC_TOLERANCE = 0.02  # issue #2/#3: |p_hydrodynamic| within 2 % of rho g depth at rest


def resolve_scene(spec: dict) -> scene.Scene:
    """The run's scene: the named scene with the run's ``end_time_s`` / ``settle_s``."""
    s = scene.load(spec["scene"])
    changes = {}
    if "settle_s" in spec:
        changes["settle_s"] = float(spec["settle_s"])
    if changes:
        s = s.with_overrides(**changes)
    if "end_time_s" in spec:
        s = s.with_overrides(end_time_s=float(spec["end_time_s"]))
    return s


def snapshot_instants(camp: dict, comparison: dict) -> tuple[float, ...]:
    """The free-surface snapshot instants (Scene.snapshots_s) that the comparison's reference run reaches, () without."""
    s = resolve_scene(camp["runs"][comparison["reference"]])
    return tuple(t for t in s.snapshots_s if t <= s.end_time_s)


def has_interior_profile(camp: dict, comparison: dict, probe: str = "P1") -> bool:
    """Whether the comparison's reference scene has interior gauges at gauge ``probe``'s height
    (:func:`wall_profile_table` then has rows)."""
    return bool(resolve_scene(camp["runs"][comparison["reference"]]).interior_at_height_of(probe))


def check_campaign(name: str, camp: dict) -> None:
    """What a campaign asks for that no run could deliver, refused before any run starts.

    Every run's scene resolves (schema, finite numbers, a motion table covering the run's end
    time); every comparison's window lies inside ``[0, end]`` of each of its runs (the
    compare step would refuse it after the runs otherwise). Raises ``ValueError`` in one line.
    """
    ends = {}
    for r, spec in camp["runs"].items():
        try:
            ends[r] = resolve_scene(spec).end_time_s
        except scene.SceneError as exc:
            raise ValueError(f"config: campaign {name}: run {r}: {exc}") from None
    for comp in camp.get("comparisons", []):
        t0, t1 = (float(v) for v in comp["window_s"])
        if not t1 > t0:
            raise ValueError(f"config: campaign {name}: comparison {comp['name']}: window [{t0:g}, {t1:g}] s is empty")
        for r in [comp["reference"], *comp["candidates"]]:
            if r in ends and t1 > ends[r] + 1e-9:
                raise ValueError(f"config: campaign {name}: comparison {comp['name']}: window [{t0:g}, {t1:g}] s "
                                 f"ends after run {r}'s end time {ends[r]:g} s")


def check_sph_batches(name: str, camp: dict) -> dict[str, list[str]]:
    """The campaign's ``sph_batches`` (batch name -> runs), checked; {} when it has none.

    Each named run must be an SPH run of the campaign, the runs of a batch must share ``dim``
    (one solver call builds one kind of domain), and no run may be in two batches (two jobs
    would write its probes). Raises ``ValueError`` in one line.
    """
    batches = camp.get("sph_batches") or {}
    owner: dict[str, str] = {}
    for b, runs in batches.items():
        if not runs:
            raise ValueError(f"config: campaign {name}: sph_batches {b} is empty")
        for r in runs:
            if r not in camp["runs"]:
                raise ValueError(f"config: campaign {name}: sph_batches {b} names unknown run {r!r}")
            if camp["runs"][r]["solver"] != "sph":
                raise ValueError(f"config: campaign {name}: sph_batches {b}: run {r} has solver "
                                 f"{camp['runs'][r]['solver']}, not sph")
            if r in owner:
                raise ValueError(f"config: campaign {name}: run {r} is in two sph_batches ({owner[r]} and {b})")
            owner[r] = b
        dims = sorted({int(camp["runs"][r]["dim"]) for r in runs})
        if len(dims) > 1:
            raise ValueError(f"config: campaign {name}: sph_batches {b} mixes dim {' and '.join(map(str, dims))}: "
                             "one batch is one kind of domain")
    return {b: list(runs) for b, runs in batches.items()}


def sph_batch_of(camp: dict, run: str) -> str | None:
    """The name of the SPH batch that ``run`` belongs to, or None."""
    for b, runs in (camp.get("sph_batches") or {}).items():
        if run in runs:
            return b
    return None


def prepare_run(spec: dict, scene_out: str | Path, motion_out: str | Path) -> scene.Scene:
    """Write the resolved scene (YAML, inline tank) and its motion series (CSV), each atomically.

    Both targets are checked (``sloshing.outputs.check_target``) before any work.
    """
    outputs.check_target(scene_out)
    outputs.check_target(motion_out)
    s = resolve_scene(spec)
    ms = motion.series(s, dt_s=1e-3)
    doc = s.to_dict()
    with outputs.replacing(scene_out) as tmp:
        tmp.write_text(yaml.safe_dump(doc, sort_keys=False))
        # the written scene must read back (tmp's name does not end in .yaml, so from its text)
        scene.from_dict(scene.load_yaml(tmp.read_text()), where=str(scene_out), base_dir=Path(scene_out).parent)
    ms.to_csv(motion_out)
    log.info("prepared %s: end time %.3f s, %d motion samples", s.name, s.end_time_s, len(ms.time_s))
    return s


def _period(ds: xr.Dataset) -> float | None:
    f = float(ds.attrs.get("motion_frequency_hz", 0.0) or 0.0)
    return 1.0 / f if f > 0 else None


def _n_cycles(period: float | None, t_start: float, t_end: float) -> int:
    if period is None:
        return 0
    return min(PAPER_N_CYCLES, int(math.floor((t_end - t_start) / period + 1e-9)))


def run_row(ds: xr.Dataset) -> dict:
    a = ds.attrs
    sim = float(ds["time"].values[-1] - ds["time"].values[0]) if ds.sizes["time"] > 1 else 0.0
    return {
        "solver": a["solver"],
        "dim": int(a["dim"]),
        "phases": int(a["phases"]),
        "resolution_m": float(a["resolution_m"]),
        "n_elements": int(a["n_elements"]),
        "n_steps": int(a["n_steps"]),
        "wall_time_s": float(a["wall_time_s"]),
        "simulated_s": sim,
        "wall_per_simulated_s": float(a["wall_time_s"]) / sim if sim > 0 else float("nan"),
        "device": a["device"],
        "git_commit": a["git_commit"],
        "batch_runs": int(a.get("batch_runs", 1)),    # > 1: wall_time_s is a shared batch's (sph.batch)
        "artificial_viscosity_m2_s": artificial_viscosity_m2_s(a),
    }


def describe(ds: xr.Dataset, t_start: float, t_end: float, period: float | None, *, clip: bool = False,
             name: str = "the data") -> pd.DataFrame:
    """Per probe: mean, mean peak (``n`` cycles), max |p|, hydrostatic ratio, dominant frequency.

    The window ``[t_start, t_end]`` (s) must lie inside the data (``sloshing.metrics.data_window``;
    ``name`` is used in the message) unless ``clip``; the window used is in the columns
    ``t_start_s``, ``t_end_s``. ``period`` (s) must be positive or ``None`` (no mean peak).
    """
    period = metrics.check_period(period)
    t_start, t_end = metrics.data_window({name: ds["time"].values}, t_start, t_end, clip=clip)
    return _describe(ds, t_start, t_end, period)


def _rho_g(ds: xr.Dataset) -> float:
    """rho_w g of the run's scene [Pa/m]."""
    try:
        s = scene.load(ds.attrs["scene"])
        rho, g = s.water.density_kg_m3, s.gravity_m_s2
    except (KeyError, scene.SceneError):   # a file of no known scene: the default fluids
        rho, g = scene.WATER.density_kg_m3, 9.81
    return rho * g


def _wet_threshold_pa(ds: xr.Dataset) -> float:
    """rho_w g WET_DEPTH_M of the run's scene (``sloshing.metrics.WET_DEPTH_M``) [Pa]."""
    return _rho_g(ds) * metrics.WET_DEPTH_M


def _describe(ds: xr.Dataset, t_start: float, t_end: float, period: float | None) -> pd.DataFrame:
    p = ds["pressure"]
    out = pd.DataFrame({"probe": ds["probe"].values})
    out["t_start_s"], out["t_end_s"] = t_start, t_end
    out["mean_pa"] = metrics.mean_pressure(p, t_start, t_end).values
    n = _n_cycles(period, t_start, t_end)
    out["n_cycles"] = n
    out["mean_peak_pa"] = metrics.mean_peak_pressure(p, period, t_start, n).values if n >= 1 else np.nan
    win = p.sel(time=slice(t_start, t_end))
    out["max_abs_pa"] = np.abs(win).max("time").values
    p_hs = ds["hydrostatic_pressure"].values if "hydrostatic_pressure" in ds.coords else np.full(len(out), np.nan)
    out["hydrostatic_pa"] = p_hs
    with np.errstate(divide="ignore", invalid="ignore"):
        out["max_abs_over_hydrostatic"] = np.where(p_hs > 0, out["max_abs_pa"] / p_hs, np.nan)
    # the share of the window each gauge is under water (issue #14 item 3), by total pressure for every solver,
    # and by the volume fraction where a VOF solver records it (openfoam_cases: gauge_alpha)
    p_total, wet_pa = probes.total_pressure(ds), _wet_threshold_pa(ds)
    out["wet_fraction"] = metrics.wet_fraction(p_total, t_start, t_end, wet_pa).values
    out["alpha_wet_fraction"] = (metrics.wet_fraction(ds["gauge_alpha"], t_start, t_end, 0.5).values
                                 if "gauge_alpha" in ds.data_vars else np.nan)
    # what each gauge reads while wet and while dry: mean = wet_fraction wet_mean + (1 - wet_fraction) dry_mean
    for key, wet in (("wet_mean_pa", True), ("dry_mean_pa", False)):
        out[key] = metrics.split_mean_pressure(p, p_total, t_start, t_end, wet_pa, wet=wet).values
    if probes.has_elevation(ds):
        # the wave's size at each wall vertical (the same in every row of the run: it is not a gauge's)
        for w, sd in metrics.elevation_std(ds, t_start, t_end).items():
            out[f"elevation_std_{w}_m"] = sd
    try:
        out["dominant_frequency_hz"] = metrics.dominant_frequency(p, t_start, t_end).values
    except ValueError:  # too few samples for a spectrum in a short window: no frequency, not an error
        out["dominant_frequency_hz"] = np.nan
    return out


def column_table(comparison: dict, paths: list[str], probe: str = "P1", allow_partial: bool = False) -> pd.DataFrame:
    """Per run of a comparison (the reference first, then its candidates, in the order of ``paths``) and column bin:
    the gauge ``probe``'s total pressure over the hydrostatic pressure of the water column above it at the nearest
    wave probe, and the share of the window the column spends in the bin (``sloshing.metrics
    .column_pressure_profile``, over the comparison's window). A run without wave probes or the gauge, or whose
    column reads nothing in the window (every bin's ratio NaN), has no rows. ``allow_partial``: as in :func:`compare`."""
    names = [comparison["reference"], *comparison["candidates"]]
    if len(names) != len(paths):
        raise ValueError(f"comparison {comparison['name']!r}: {len(names)} runs but {len(paths)} probe files")
    t0, t1 = comparison["window_s"]
    rows = []
    for n, path in zip(names, paths):
        ds = probes.open(path, allow_partial=allow_partial)
        if not probes.has_elevation(ds) or probe not in ds["probe"].values:
            continue
        col = probes.gauge_column_m(ds).sel(probe=probe)
        prof = metrics.column_pressure_profile(probes.total_pressure(ds).sel(probe=probe), col, t0, t1, _rho_g(ds))
        if bool(np.isnan(prof["ratio"].values).all()):
            continue
        for k in range(prof.sizes["column_bin"]):
            rows.append({"comparison": comparison["name"], "run": n, "solver": ds.attrs["solver"],
                         "resolution_m": float(ds.attrs["resolution_m"]), "probe": probe,
                         "wave_probe": str(col["column_wave_probe"].values),
                         "column_lo_m": float(prof["column_lo_m"][k]), "column_hi_m": float(prof["column_hi_m"][k]),
                         "ratio": float(prof["ratio"][k]), "share": float(prof["share"][k]),
                         "t_start_s": float(t0), "t_end_s": float(t1)})
    return pd.DataFrame(rows, columns=["comparison", "run", "solver", "resolution_m", "probe", "wave_probe",
                                       "column_lo_m", "column_hi_m", "ratio", "share", "t_start_s", "t_end_s"])


def _gauge_pressure(name: str, ds: xr.Dataset, probe: str) -> xr.DataArray:
    """Run ``name``'s pressure history at gauge ``probe``; a run without it is refused in one line."""
    if probe not in ds["probe"].values:
        raise ValueError(f"{name}: no gauge {probe} (gauges: {', '.join(map(str, ds['probe'].values))})")
    return ds["pressure"].sel(probe=probe)


CYCLE_PEAK_COLUMNS = ["run", "solver", "resolution_m", "probe", "cycle", "cycle_start_s", "peak_pa"]


def cycle_peak_table(datasets: dict[str, xr.Dataset], t_start: float, t_end: float, period: float,
                     probe: str = "P1") -> pd.DataFrame:
    """The per-cycle maxima behind the mean peak (``sloshing.metrics.cycle_peaks``, the cycles of :func:`compare`:
    at most the paper's nine from ``t_start``) of gauge ``probe`` in each run (name -> probe dataset), one row per
    run and cycle [Pa]. A run without the gauge is refused in one line."""
    n = _n_cycles(period, t_start, t_end)
    if n < 1:
        raise ValueError(f"the window [{t_start:g}, {t_end:g}] s holds no whole excitation period ({period} s)")
    rows = []
    for name, ds in datasets.items():
        metrics.data_window({name: ds["time"].values}, t_start, t_start + n * period)
        pk = metrics.cycle_peaks(_gauge_pressure(name, ds, probe), period, t_start, n)
        for k in range(n):
            rows.append({"run": name, "solver": ds.attrs["solver"], "resolution_m": float(ds.attrs["resolution_m"]),
                         "probe": probe, "cycle": k, "cycle_start_s": float(pk["cycle_start"][k]),
                         "peak_pa": float(pk[k])})
    return pd.DataFrame(rows, columns=CYCLE_PEAK_COLUMNS)


SPECTRUM_COLUMNS = ["run", "solver", "resolution_m", "sound_speed_m_s", "probe", "t_start_s", "t_end_s", "band_lo_hz",
                    "band_hi_hz", "peak_frequency_hz", "peak_amplitude_pa", "band_rms_pa"]


def spectrum_table(datasets: dict[str, xr.Dataset], t_start: float, t_end: float, band: tuple[float, float],
                   probe: str = "P1") -> tuple[pd.DataFrame, dict]:
    """The high-frequency content of gauge ``probe`` per run (name -> probe dataset) over ``[t_start, t_end]``: the
    largest peak of its amplitude spectrum (``sloshing.metrics.amplitude_spectrum``) between ``band`` = (lo, hi) Hz,
    and the RMS of the signal in that band (``metrics.band_rms``) [Pa], beside the run's sound speed (SPH's c0,
    probe attribute ``sound_speed_m_s``; NaN for interFoam): a ripple whose frequency follows c0 is acoustic. Also
    each run's whole spectrum (name -> (frequency Hz, amplitude Pa)) for the figure. A run without the gauge, or a
    window it does not cover, is refused in one line."""
    lo, hi = float(band[0]), float(band[1])
    if not (0 <= lo < hi):
        raise ValueError(f"band must be 0 <= lo < hi Hz, got {band}")
    rows, spectra = [], {}
    for name, ds in datasets.items():
        metrics.data_window({name: ds["time"].values}, t_start, t_end)
        x = _gauge_pressure(name, ds, probe)
        f, a = metrics.amplitude_spectrum(x, t_start, t_end)
        k = (f >= lo) & (f <= hi)
        if not k.any():
            raise ValueError(f"{name}: no spectral line in [{lo:g}, {hi:g}] Hz (Nyquist {f[-1]:g} Hz)")
        j = int(np.argmax(np.where(k, a, -1.0)))
        spectra[name] = (f, a)
        rows.append({"run": name, "solver": ds.attrs["solver"], "resolution_m": float(ds.attrs["resolution_m"]),
                     "sound_speed_m_s": float(ds.attrs.get("sound_speed_m_s", np.nan)), "probe": probe,
                     "t_start_s": float(t_start), "t_end_s": float(t_end), "band_lo_hz": lo, "band_hi_hz": hi,
                     "peak_frequency_hz": float(f[j]), "peak_amplitude_pa": float(a[j]),
                     "band_rms_pa": metrics.band_rms(x, t_start, t_end, lo, hi)})
    return pd.DataFrame(rows, columns=SPECTRUM_COLUMNS), spectra


WALL_PROFILE_COLUMNS = ["comparison", "run", "solver", "resolution_m", "probe", "distance_m", "mean_pa", "mean_peak_pa",
                        "lag_s", "column_pressure_vs_reference", "wet_fraction", "dry"]


def wall_profile_table(comparison: dict, metrics: pd.DataFrame, paths: list[str], probe: str = "P1",
                       allow_partial: bool = False) -> pd.DataFrame:
    """Gauge ``probe`` and the comparison scene's interior gauges at its height (``sloshing.scene.Gauge.interior``),
    per run: the distance from ``probe``'s wall where each solver samples (``probes.sample_wall_distance_m``) beside the
    comparison table's (``metrics``, :func:`compare`) mean, mean peak, lag and column reading at that probe.
    ``dry``: the point never reads wet in the window (SPH: its kernel sum stays below gauge_min_kernel_sum, as in
    the layer next to DBC wall particles that the fluid does not fill: docs/results/interior). Empty when the scene has
    no interior gauges at ``probe``'s height. ``allow_partial``: as in :func:`compare`."""
    names = [comparison["reference"], *comparison["candidates"]]
    if len(names) != len(paths):
        raise ValueError(f"comparison {comparison['name']!r}: {len(names)} runs but {len(paths)} probe files")
    rows = []
    for n, path in zip(names, paths):
        ds = probes.open(path, allow_partial=allow_partial)
        s = scene.load(ds.attrs["scene"])
        inner = s.interior_at_height_of(probe)
        if not inner:
            continue
        dist = probes.sample_wall_distance_m(ds, s, wall_of=probe)
        m = metrics[metrics["run"] == n].set_index("probe")
        for g in (probe, *inner):
            r = m.loc[g]
            rows.append({"comparison": comparison["name"], "run": n, "solver": ds.attrs["solver"],
                         "resolution_m": float(ds.attrs["resolution_m"]), "probe": g,
                         "distance_m": float(dist.sel(probe=g)), "mean_pa": float(r["mean_pa"]),
                         "mean_peak_pa": float(r["mean_peak_pa"]), "lag_s": float(r.get("lag_s", np.nan)),
                         "column_pressure_vs_reference": float(r.get("column_pressure_vs_reference", np.nan)),
                         "wet_fraction": float(r["wet_fraction"]), "dry": bool(float(r["wet_fraction"]) == 0.0)})
    return pd.DataFrame(rows, columns=WALL_PROFILE_COLUMNS)


SAME_CASE_ATTRS = ("fill_depth_m", "motion_kind", "motion_frequency_hz", "settle_s")


def check_same_case(candidate: xr.Dataset, reference: xr.Dataset, names=("the candidate", "the reference")) -> None:
    """ValueError (one line) when the two files record a different fill, motion or settle time (probe attributes
    SAME_CASE_ATTRS, where both have them): their records are not of one case on one clock, and the candidate's
    cycles would be cut with the reference's period."""
    for k in SAME_CASE_ATTRS:
        a, b = candidate.attrs.get(k), reference.attrs.get(k)
        if a is None or b is None:
            continue
        same = (a == b) if isinstance(a, str) or isinstance(b, str) else bool(np.isclose(float(a), float(b)))
        if not same:
            raise ValueError(f"{names[0]} and {names[1]} are not the same case: {k} {a} against {b}")


def compare_pair(candidate: xr.Dataset, reference: xr.Dataset, t_start: float, t_end: float, period: float | None,
                 *, clip: bool = False, names: tuple[str, str] = ("the candidate", "the reference"),
                 same_case: bool = True) -> pd.DataFrame:
    """:func:`describe` of the candidate plus its RMSE against the reference, over one window.

    The window must lie inside both series (``sloshing.metrics.data_window``, which names the
    series that falls short) unless ``clip``, which cuts it to the span both cover; the window
    used is in the columns ``t_start_s``, ``t_end_s``. ``same_case``: refuse files of different cases
    (:func:`check_same_case`).
    """
    if same_case:
        check_same_case(candidate, reference, names)
    period = metrics.check_period(period)
    t0, t1 = metrics.data_window({names[0]: candidate["time"].values, names[1]: reference["time"].values},
                                 t_start, t_end, clip=clip)
    d = _describe(candidate, t0, t1, period)
    d["rmse_pa"] = metrics.rmse(candidate["pressure"], reference["pressure"], t0, t1).values
    if period is not None:
        # the lag of the candidate's impacts (positive: late) and the RMSE once it is removed (sloshing.metrics
        # lag_table, search over half the excitation period), and with wave probes in both files the same for
        # the free-surface elevation, a cleaner test of the lag than a gauge that is dry half the time (#14)
        lt = metrics.lag_table(candidate, reference, t0, t1, max_lag_s=0.5 * period)
        d["lag_s"] = d["probe"].astype(str).map(lt["lag_s"]).values
        d["lag_corrected_rmse_pa"] = d["probe"].astype(str).map(lt["lag_corrected_rmse_pa"]).values
        if probes.has_elevation(candidate) and probes.has_elevation(reference):
            # what each gauge reads under the same water column as the reference's (issue #14 item 3)
            prof = [metrics.column_pressure_profile(probes.total_pressure(x), probes.gauge_column_m(x), t0, t1, _rho_g(x))
                    for x in (candidate, reference)]
            d["column_pressure_vs_reference"] = metrics.column_pressure_vs_reference(*prof).values
            es = metrics.elevation_summary(candidate, reference, t0, t1, max_lag_s=0.5 * period)
            for w, r in es.iterrows():
                d[f"elevation_lag_{w}_s"] = r["lag_s"]
                d[f"elevation_rmse_{w}_m"] = r["rmse_m"]
    return d


def compare(comparison: dict, runs: dict, paths: list[str], gci_table: pd.DataFrame | str | Path | None = None,
            no_band: str | None = None, allow_partial: bool = False) -> pd.DataFrame:
    """The comparison table: one row per (run, probe), the reference first.

    ``gci_table``: the reference's mesh-series GCI (:func:`mesh_convergence_gci`, a table or
    its CSV); each row then says whether its mean and mean peak lie inside the reference's
    band (:func:`reference_bands`). Without one, ``no_band`` (default: none was given) is the
    stated reason in every row.

    Every run must cover the comparison's ``window_s``; a run that does not is refused in one
    line naming the run, its file, the window and the run's span (no silent clipping).
    Columns ``window_start_s``, ``window_end_s``: the window asked for; ``t_start_s``,
    ``t_end_s``: the window used (the same, since nothing is clipped).

    ``allow_partial``: a run that stopped early (probe file ``complete`` = 0, a recorded divergence) is compared
    too, over the same window, which it must still cover; column ``complete`` says which rows are such runs.
    """
    names = [comparison["reference"], *comparison["candidates"]]
    datasets = {n: probes.open(p, allow_partial=allow_partial) for n, p in zip(names, paths)}
    labels = {n: f"run {n!r} ({p})" for n, p in zip(names, paths)}
    ref_name = comparison["reference"]
    ref = datasets[ref_name]
    t0, t1 = comparison["window_s"]
    try:
        metrics.data_window({labels[n]: ds["time"].values for n, ds in datasets.items()}, t0, t1)
    except metrics.WindowError as exc:
        raise metrics.WindowError(f"comparison {comparison['name']!r}: {exc}") from None
    period = _period(ref)
    s = scene.load(runs[ref_name]["scene"])
    f_nat = s.natural_frequency() if comparison.get("frequency_check") else float("nan")
    rows = []
    for n, ds in datasets.items():
        if n == ref_name:
            tab = describe(ds, t0, t1, period, name=labels[n]).assign(rmse_pa=np.nan)
        else:
            tab = compare_pair(ds, ref, t0, t1, period, names=(labels[n], labels[ref_name]))
        for k, v in run_row(ds).items():
            tab[k] = v
        tab.insert(0, "run", n)
        tab.insert(1, "engine", runs[n]["solver"])
        tab.insert(2, "role", "reference" if n == ref_name else "candidate")
        tab["natural_frequency_hz"] = f_nat
        tab["frequency_error"] = (tab["dominant_frequency_hz"] - f_nat) / f_nat if comparison.get("frequency_check") else np.nan
        rows.append(tab)
    out = pd.concat(rows, ignore_index=True)
    out.insert(0, "comparison", comparison["name"])
    out["complete"] = out["run"].map({n: int(probes.is_complete(ds)) for n, ds in datasets.items()})
    out["window_start_s"], out["window_end_s"] = t0, t1
    if isinstance(gci_table, (str, Path)):
        gci_table = pd.read_csv(gci_table)
    if gci_table is not None and len(gci_table):
        w = (float(gci_table["window_start_s"].iloc[0]), float(gci_table["window_end_s"].iloc[0]))
        if not np.allclose(w, (t0, t1), rtol=0, atol=1e-9):
            raise ValueError(f"comparison {comparison['name']!r}: the reference's GCI table is over [{w[0]:g}, {w[1]:g}] s, "
                             f"the comparison over [{t0:g}, {t1:g}] s")
    if gci_table is None and no_band is None:
        no_band = "no mesh-series GCI was given for the reference"
    return reference_bands(out, gci_table, None if gci_table is not None else no_band)


def speed_vs_error(tables: list[pd.DataFrame]) -> pd.DataFrame:
    """Wall time against RMSE to the comparison's reference, per candidate run and probe."""
    df = pd.concat(tables, ignore_index=True)
    cand = df[df["role"] == "candidate"].copy()
    cols = ["comparison", "run", "engine", "solver", "dim", "resolution_m", "n_elements", "device", "probe", "wall_time_s", "wall_per_simulated_s", "rmse_pa", "mean_pa", "mean_peak_pa"]
    return cand[cols].reset_index(drop=True)


# --- mesh series and the reference's error bar (issue #13 item 3) --------------------------------------

GCI_QUANTITIES = {"mean": "mean_pa", "mean_peak": "mean_peak_pa"}  # GCI table quantity -> metrics column


LEGACY_SERIES = "mesh"  # the name of a campaign's one series in the old list form ``mesh_convergence: [runs]``


def mesh_series(camp: dict) -> dict[str, list[str]]:
    """The campaign's mesh series, name -> runs: config ``mesh_convergence: {name: [runs]}``, or the
    old list form ``mesh_convergence: [runs]`` as one series named ``"mesh"``; {} without one."""
    mc = camp.get("mesh_convergence")
    if not mc:
        return {}
    if isinstance(mc, (list, tuple)):
        return {LEGACY_SERIES: list(mc)}
    return {str(k): list(v) for k, v in mc.items()}


def _check_run_group(camp: dict, runs: list[str], where: str, same: tuple, at_least: int, too_few: str,
                     what_varies: str) -> None:
    """A named group of the campaign's runs (a mesh series, an ensemble): at least ``at_least`` distinct known
    runs that agree in every key of ``same``; ``ValueError`` in one line starting with ``where``."""
    if len(runs) < at_least:
        raise ValueError(f"{where}: {len(runs)} run(s), {too_few}")
    if len(set(runs)) != len(runs):
        raise ValueError(f"{where} names a run twice ({', '.join(runs)})")
    for r in runs:
        if r not in camp["runs"]:
            raise ValueError(f"{where} names unknown run {r!r}")
    first = camp["runs"][runs[0]]
    for r in runs[1:]:
        for k in same:
            if camp["runs"][r].get(k) != first.get(k):
                raise ValueError(f"{where}: runs {runs[0]} and {r} differ in {k} ({first.get(k)!r} vs "
                                 f"{camp['runs'][r].get(k)!r}); {what_varies}")


def check_mesh_series(name: str, camp: dict) -> dict[str, list[str]]:
    """The campaign's mesh series, checked: at least three runs of the campaign each, which differ
    only in ``resolution_m`` (same solver, scene, dim, end/settle times and options: a grid
    refinement study changes nothing else), all resolutions distinct. ``ValueError`` in one line."""
    keys = ("solver", "scene", "dim", "end_time_s", "settle_s", "options")
    for sname, runs in mesh_series(camp).items():
        where = f"config: campaign {name}: mesh_convergence {sname}"
        _check_run_group(camp, runs, where, keys, 3, "a GCI needs three", "a mesh series varies resolution_m only")
        res = [float(camp["runs"][r]["resolution_m"]) for r in runs]
        if len(set(res)) != len(res):
            raise ValueError(f"{where}: two runs share a resolution_m ({', '.join(f'{x:g}' for x in res)} m)")
    return mesh_series(camp)


ENSEMBLE_SAME = ("solver", "scene", "dim", "resolution_m", "end_time_s", "settle_s")


def check_ensembles(name: str, camp: dict) -> dict[str, dict]:
    """The campaign's ``ensembles`` ({name: {runs, window_s}}: runs of one case that differ in nothing physical,
    ``sloshing.ensemble``), checked: two or more distinct runs of the campaign each, which share solver, scene,
    dim, resolution and end/settle times (their options may differ: that is the perturbation), and a window of
    positive length. Returns them ({} when none). ``ValueError`` in one line."""
    ens = camp.get("ensembles") or {}
    for en, e in ens.items():
        where = f"config: campaign {name}: ensembles {en}"
        _check_run_group(camp, list(e["runs"]), where, ENSEMBLE_SAME, 2, "an ensemble needs two or more",
                         "an ensemble is one case")
        t0, t1 = (float(v) for v in e["window_s"])
        if not t1 > t0:
            raise ValueError(f"{where}: window [{t0:g}, {t1:g}] s is empty")
    return {en: {"runs": list(e["runs"]), "window_s": list(e["window_s"])} for en, e in ens.items()}


def ensemble_table(paths: list[str], names: list[str], window_s) -> pd.DataFrame:
    """``sloshing.ensemble.table`` of one configured ensemble's probe files over its window, with the scene's
    excitation period and the paper's nine cycles (fewer where the window is shorter)."""
    from sloshing import ensemble

    dss = [probes.open(p) for p in paths]
    period = _period(dss[0])
    t0, t1 = (float(v) for v in window_s)
    n_cyc = _n_cycles(period, t0, t1)
    return ensemble.table(dss, names, t0, t1, period if n_cyc >= 1 else None, n_cycles=max(n_cyc, 1))


def mesh_series_link(camp: dict, series: str | None = None) -> dict | None:
    """One mesh series of the campaign and the comparison it serves.

    ``series``: its name (None: the campaign's only series; ValueError when it has several).
    Returns None when the campaign has no series; else ``name``, ``runs`` (finest first, by the
    runs' nominal ``resolution_m``), ``finest``, and ``comparison`` / ``window_s``: the first
    comparison whose reference is the finest run (its window is the GCI's window, so that the
    error bar is of the very numbers the comparison reports), or None for both.
    """
    all_series = mesh_series(camp)
    if not all_series:
        return None
    if series is None:
        if len(all_series) != 1:
            raise ValueError(f"the campaign has {len(all_series)} mesh series ({', '.join(all_series)}): name one")
        series = next(iter(all_series))
    if series not in all_series:
        raise ValueError(f"the campaign has no mesh series {series!r} (it has {', '.join(all_series)})")
    runs = sorted(all_series[series], key=lambda r: float(camp["runs"][r]["resolution_m"]))
    comp = next((c for c in camp.get("comparisons", []) if c["reference"] == runs[0]), None)
    return {"name": series, "runs": runs, "finest": runs[0], "comparison": comp["name"] if comp else None,
            "window_s": [float(v) for v in comp["window_s"]] if comp else None}


def band_series(camp: dict, comparison: dict) -> tuple[str | None, str | None]:
    """(series, None): the mesh series whose GCI is ``comparison``'s reference error bar; (None, why)
    when there is none. A series serves a comparison when its finest run is the reference and its GCI
    is over the comparison's window (:func:`mesh_series_link`)."""
    ref = comparison["reference"]
    all_series = mesh_series(camp)
    if not all_series:
        return None, f"the campaign has no mesh series, so reference {ref} has no grid-convergence error bar"
    links = [mesh_series_link(camp, s) for s in all_series]
    having = [lk for lk in links if ref in lk["runs"]]
    if not having:
        return None, f"reference {ref} is in none of the campaign's mesh series ({', '.join(all_series)})"
    finest = [lk for lk in having if lk["finest"] == ref]
    if not finest:
        lk = having[0]
        return None, (f"reference {ref} is not the finest run of mesh series {lk['name']} ({lk['finest']}); "
                      "GCI_fine is the finest grid's error bar")
    win = [float(v) for v in comparison["window_s"]]
    for lk in finest:
        if lk["window_s"] == win:
            return lk["name"], None
    lk = finest[0]
    return None, (f"the GCI of mesh series {lk['name']} is over comparison {lk['comparison']}'s window "
                  f"[{lk['window_s'][0]:g}, {lk['window_s'][1]:g}] s, not this comparison's")


def no_band_reason(camp: dict, comparison: dict) -> str | None:
    """Why ``comparison``'s reference has no GCI error bar from the campaign's mesh series; None if it has one."""
    return band_series(camp, comparison)[1]


def mesh_series_files(campaign_name: str, series: str) -> dict[str, str]:
    """Workflow files of one mesh series: ``table`` (per mesh), ``gci`` (the GCI table), ``figure``."""
    d = f"results/{campaign_name}/mesh_convergence/{series}"
    return {"table": f"{d}/table.csv", "gci": f"{d}/gci.csv",
            "figure": f"results/{campaign_name}/figures/mesh_convergence/{series}.png"}


def gci_files(campaign_name: str, camp: dict, comparison: dict | None = None) -> list[str]:
    """Workflow inputs (a list, empty where none applies): with ``comparison``, the GCI table of the
    series that gives its reference a band (:func:`band_series`); without, those of every series."""
    if comparison is None:
        return [mesh_series_files(campaign_name, s)["gci"] for s in mesh_series(camp)]
    s, _ = band_series(camp, comparison)
    return [] if s is None else [mesh_series_files(campaign_name, s)["gci"]]


def _series(paths: list[str], names: list[str], window_s=None, allow_partial: bool = False):
    """The series' datasets finest first (nominal resolution), the window and period both tables use
    (``allow_partial``: as in :func:`compare`; the window must still lie inside every run)."""
    if len(paths) != len(names):
        raise ValueError(f"mesh convergence: {len(paths)} probe files but {len(names)} run names")
    dss = [probes.open(p, allow_partial=allow_partial) for p in paths]
    order = np.argsort([float(d.attrs["resolution_m"]) for d in dss], kind="stable")  # finest first
    dss, names, paths = [dss[i] for i in order], [names[i] for i in order], [paths[i] for i in order]
    period = _period(dss[0])
    if window_s is None:  # no comparison uses the finest run: the last nine periods all runs cover
        t_end = min(float(d["time"].values[-1]) for d in dss)
        t_start = max(float(dss[0].attrs.get("settle_s", 0.0)), t_end - PAPER_N_CYCLES * (period or 1.0))
    else:
        labels = {f"run {n!r} ({p})": d["time"].values for n, p, d in zip(names, paths, dss)}
        try:
            t_start, t_end = metrics.data_window(labels, float(window_s[0]), float(window_s[1]))
        except metrics.WindowError as exc:
            raise metrics.WindowError(f"mesh convergence: {exc}") from None
    return dss, names, period, t_start, t_end


def mesh_convergence(paths: list[str], names: list[str], probe: str = "P1", window_s=None,
                     allow_partial: bool = False) -> pd.DataFrame:
    """Each mesh against the finest at ``probe``: mean, mean peak, RMSE to the finest, cost.

    ``window_s``: the window of the comparison the series serves (:func:`mesh_series_link`);
    None: the last nine periods all runs cover, from the settling time at the earliest. The
    apparent order, Richardson extrapolation and GCI are in :func:`mesh_convergence_gci`.
    """
    dss, names, period, t_start, t_end = _series(paths, names, window_s, allow_partial)
    finest = dss[0]
    rows = []
    for n, d in zip(names, dss):
        tab = compare_pair(d, finest, t_start, t_end, period).set_index("probe").loc[probe]
        rows.append({"run": n, **run_row(d), "probe": probe, "mean_pa": tab["mean_pa"], "mean_peak_pa": tab["mean_peak_pa"],
                     "n_cycles": int(tab["n_cycles"]), "rmse_to_finest_pa": tab["rmse_pa"],
                     "window_start_s": t_start, "window_end_s": t_end})
    return pd.DataFrame(rows)


def mesh_convergence_gci(paths: list[str], names: list[str], window_s=None, comparison: str | None = None,
                         *, formal_order: float = 2.0, allow_partial: bool = False) -> pd.DataFrame:
    """The grid-convergence index of the mean and the mean peak at every gauge (``sloshing.gci``).

    Celik et al. (2008) / Roache (1997), from the three finest runs of the series (grid sizes from
    the cell counts, Celik eq. 1), over ``window_s`` with the cycle count the comparison uses
    (up to nine). One row per (probe, quantity): the three runs and values (finest first), the
    grid sizes and refinement ratios, status, apparent order p, the extrapolated value, GCI_fine
    (Pa and relative), the band's half-width ``u_pa`` and its kind ``u_method`` (``sloshing.gci``:
    GCI_fine, or for oscillatory convergence half the oscillation's range, Stern et al. 2001) and
    the band [phi1 - u, phi1 + u]; where there is none (order out of range, too few grids, ...)
    the band is empty and ``message`` says why.
    """
    from sloshing import gci

    dss, names, period, t_start, t_end = _series(paths, names, window_s, allow_partial)
    n_cyc = _n_cycles(period, t_start, t_end)
    head = {"series": " ".join(names), "comparison": comparison or "", "window_start_s": t_start,
            "window_end_s": t_end, "n_cycles": n_cyc}
    cols = ["probe", "quantity", "run1", "run2", "run3", "h1_m", "h2_m", "h3_m", "r21", "r32", "phi1_pa", "phi2_pa",
            "phi3_pa", "status", "p", "phi_ext_pa", "gci_fine_pa", "gci_fine_rel", "u_pa", "u_method", "band_lo_pa",
            "band_hi_pa", "gci_conservative_pa", "message"]
    probe_names = [str(p) for p in dss[0]["probe"].values]
    if len(dss) < 3:
        rows = [{"probe": pr, "quantity": q, "status": "not enough grids",
                 "message": f"not enough grids: the series has {len(dss)} run(s), the GCI needs three"}
                for pr in probe_names for q in GCI_QUANTITIES]
        return pd.DataFrame([{**head, **r} for r in rows]).reindex(columns=[*head, *cols])
    use = dss[:3]
    cells = [int(d.attrs["n_elements"]) for d in use]
    if not cells[0] > cells[1] > cells[2]:
        raise ValueError(f"mesh convergence: runs {', '.join(names[:3])} (finest first by resolution_m) have "
                         f"{', '.join(map(str, cells))} cells: the finer mesh must have more cells")
    tab = gci.probe_table(use, t_start, t_end, period if n_cyc >= 1 else None, n_cycles=max(n_cyc, 1),
                          formal_order=formal_order)
    if n_cyc < 1:
        extra = pd.DataFrame([{"probe": pr, "quantity": "mean_peak", "status": "not enough cycles",
                               "message": ("the motion has no excitation period: no mean peak" if period is None else
                                           f"no whole excitation cycle in [{t_start:g}, {t_end:g}] s: no mean peak")}
                              for pr in probe_names])
        tab = pd.concat([tab, extra], ignore_index=True)
    tab["run1"], tab["run2"], tab["run3"] = names[:3]  # probe_table sorts by cell count; checked above to agree
    tab["r21"] = tab["h2_m"] / tab["h1_m"]
    tab["r32"] = tab["h3_m"] / tab["h2_m"]
    _set_band(tab)
    if len(dss) > 3:
        tab["message"] = tab["message"] + f" (three finest of {len(dss)} runs)"
    for k, v in head.items():
        tab[k] = v
    return tab.reindex(columns=[*head, *cols])


def _set_band(tab: pd.DataFrame) -> None:
    """A GCI table's band [phi1 - u, phi1 + u] (empty where there is no u) and ``u_method`` "" where none."""
    u = pd.to_numeric(tab["u_pa"], errors="coerce")
    tab["u_method"] = tab["u_method"].fillna("")
    tab["band_lo_pa"] = np.where(u.notna(), tab["phi1_pa"] - u, np.nan)
    tab["band_hi_pa"] = np.where(u.notna(), tab["phi1_pa"] + u, np.nan)


def regrade_gci(table: pd.DataFrame, *, formal_order: float = 2.0) -> pd.DataFrame:
    """A GCI table (:func:`mesh_convergence_gci`'s columns) graded again by today's ``sloshing.gci`` from its
    own grid sizes and values (h1..h3, phi1..phi3), without the probe files: for a table kept as a record
    when the grading changes (e.g. the oscillatory band). Rows without three values (too few grids or
    cycles) are kept as they are. Raises ``ValueError`` (one line) on a table without those columns."""
    from sloshing import gci

    need = ["probe", "quantity", "h1_m", "h2_m", "h3_m", "phi1_pa", "phi2_pa", "phi3_pa", "status", "message"]
    missing = [c for c in need if c not in table.columns]
    if missing:
        raise ValueError(f"regrade: the GCI table lacks column(s) {', '.join(missing)}")
    rows = []
    for _, r in table.iterrows():
        row = r.to_dict()
        h = [r["h1_m"], r["h2_m"], r["h3_m"]]
        phi = [r["phi1_pa"], r["phi2_pa"], r["phi3_pa"]]
        if all(np.isfinite(float(x)) for x in (*h, *phi)):
            msg = str(r["message"])
            suffix = msg[msg.rfind(" (three finest of"):] if "(three finest of" in msg else ""
            row.update(gci.gci(h, phi, formal_order=formal_order).table_row())
            row["message"] += suffix
        rows.append(row)
    out = pd.DataFrame(rows)
    if "u_pa" not in out:  # rows kept as they were, from a table written before u_pa existed
        out["u_pa"], out["u_method"] = np.nan, ""
    for c in ("p", "phi_ext_pa", "gci_fine_pa", "gci_fine_rel", "u_pa", "gci_conservative_pa"):
        out[c] = pd.to_numeric(out[c], errors="coerce") if c in out else np.nan
    _set_band(out)
    cols = [c for c in table.columns]
    for c in ("u_pa", "u_method"):
        if c not in cols:
            cols.insert(cols.index("band_lo_pa") if "band_lo_pa" in cols else len(cols), c)
    return out.reindex(columns=cols)


def reference_bands(table: pd.DataFrame, gci_table: pd.DataFrame | None, no_band: str | None) -> pd.DataFrame:
    """The comparison table with the reference's numerical error bar and each row's verdict against it.

    Per quantity q in (mean, mean_peak), columns ``ref_<q>_u_pa`` (the band's half-width U),
    ``ref_<q>_u_method`` (``GCI_fine``, Celik et al. 2008; ``oscillation half-range`` where the
    series converges oscillatorily, Stern et al. 2001, ``sloshing.gci``), ``ref_<q>_gci_pa``
    (GCI_fine alone: empty where it does not exist), ``ref_<q>_band_lo_pa``,
    ``ref_<q>_band_hi_pa``, ``<q>_dev_over_ref_u`` ((value - phi1) / U), ``<q>_vs_ref_band``
    ("inside" / "outside" for candidates, "reference" for the reference, "no band" where none
    exists) and ``ref_<q>_band_note`` (the GCI's one-line message, or why there is no band). The
    band is [phi1 - U, phi1 + U], inclusive. A GCI table without ``u_pa`` (written before it
    existed) gives U = GCI_fine. The GCI table's fine-grid value must be the reference's value in
    the table (same file, window and cycles), else ValueError.
    """
    out = table.copy()
    ref_rows = out["role"] == "reference"
    for q, col in GCI_QUANTITIES.items():
        gci_pa, u_pa, lo, hi, dev = (np.full(len(out), np.nan) for _ in range(5))
        method = np.array([""] * len(out), dtype=object)
        verdict = np.array(["no band"] * len(out), dtype=object)
        note = np.array([no_band or ""] * len(out), dtype=object)
        for i, (probe, value, is_ref) in enumerate(zip(out["probe"], out[col], ref_rows)):
            if gci_table is None:
                verdict[i] = "reference" if is_ref else "no band"
                continue
            g = gci_table[(gci_table["probe"] == probe) & (gci_table["quantity"] == q)]
            if len(g) != 1:
                note[i] = f"the GCI table has no row for {probe} {q}"
                continue
            g = g.iloc[0]
            note[i] = str(g["message"])
            if is_ref and np.isfinite(g["phi1_pa"]) and not np.isclose(value, g["phi1_pa"], rtol=1e-9, atol=1e-9):
                raise ValueError(f"the GCI table's fine-grid {q} at {probe} ({g['phi1_pa']:.6g} Pa) is not the reference's "
                                 f"({value:.6g} Pa): it was computed from another file, window or cycle count")
            if is_ref:
                verdict[i] = "reference"
            gci_pa[i] = g["gci_fine_pa"]
            u = float(g["u_pa"]) if "u_pa" in g.index else float(g["gci_fine_pa"])
            if not np.isfinite(u):
                if not is_ref:
                    verdict[i] = f"no band ({g['status']})"
                continue
            u_pa[i], lo[i], hi[i] = u, g["phi1_pa"] - u, g["phi1_pa"] + u
            method[i] = str(g["u_method"]) if "u_method" in g.index and isinstance(g["u_method"], str) else "GCI_fine"
            if u > 0:
                dev[i] = (value - g["phi1_pa"]) / u
            if not is_ref:
                verdict[i] = "inside" if lo[i] <= value <= hi[i] else "outside"
        out[f"ref_{q}_u_pa"], out[f"ref_{q}_u_method"], out[f"ref_{q}_gci_pa"] = u_pa, method, gci_pa
        out[f"ref_{q}_band_lo_pa"], out[f"ref_{q}_band_hi_pa"] = lo, hi
        out[f"{q}_dev_over_ref_u"], out[f"{q}_vs_ref_band"], out[f"ref_{q}_band_note"] = dev, verdict, note
    return out

"""One factor at a time (issue #14 item 3): what each setting does to a candidate's error at a gauge.

A comparison with ``base: <run>`` names one candidate as the base; every other candidate of the same
engine differs from it in one thing (resolution, or one solver option). For each of them this module
tabulates, at one gauge, from the comparison table that ``sloshing.campaign.compare`` wrote and from the
runs' specs only (nothing typed in):

* ``change``: what differs from the base, read off the two run specs (:func:`change_label`);
* ``mean_peak_rel_error``: (candidate - reference) / |reference| of the mean peak (Trimulyono et al. 2019,
  doi:10.3390/jmse7080247, Sec. 5.1: mean of nine cycle maxima), and ``d_mean_peak_rel_error``, the
  change from the base's, in the same units (a fraction of the reference's mean peak): a positive
  change on a negative base error closes part of the gap, ``gap_closed`` = that part (1: all of it; large
  and meaningless where the base's own error is small);
* ``mean_error_pa``: candidate minus reference mean pressure (the paper's other metric; at a gauge that is
  dry part of the time it is set by how long it is wet), and ``d_mean_error_pa``;
* ``lag_s`` (positive: late; ``sloshing.metrics.lag``) and ``d_lag_s``; the same for the wave probes'
  elevation lag where both files have one (``elevation_lag_<W>_s``);
* ``wet_fraction`` (share of the window the gauge is under water by its total pressure,
  ``sloshing.metrics.wet_fraction``) and ``d_wet_fraction``, beside the reference's own
  (``reference_wet_fraction``, and ``reference_alpha_wet_fraction`` by the VOF fraction where present);
* ``wet_mean_pa`` / ``dry_mean_pa`` (and the reference's): what the gauge reads on average while wet and while
  dry (``sloshing.metrics.split_mean_pressure``), the two parts of the mean with the wet fraction;
* ``column_pressure_vs_reference``: what the gauge reads under the same water column (at the nearest wave probe)
  as the reference's, relative to it (``sloshing.metrics.column_pressure_vs_reference``): 1 puts a wet-time
  pressure deficit in the columns the run holds (the run-up), below 1 in the pressure under a given column;
* ``rmse_pa``, ``lag_corrected_rmse_pa`` and ``wall_time_s`` with ``cost_ratio`` = wall time / base's, and
  the load-independent work, ``particle_steps`` = steps x particles (elements), with ``work_ratio`` = that /
  base's (wall times on a shared CPU move with the load; the work does not);
* ``artificial_viscosity_m2_s``: the kinematic viscosity an SPH run's artificial viscosity amounts to
  (:func:`artificial_viscosity_m2_s`), which alpha, the sound speed and the resolution all set.

The effects are measured at the base's operating point: they add up only where the factors do not
interact, which this table does not test (a factorial design would).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

__all__ = ["change_label", "table", "check_base", "artificial_viscosity_m2_s"]


def artificial_viscosity_m2_s(attrs: dict) -> float:
    """The kinematic viscosity that an SPH run's Monaghan artificial viscosity is equivalent to [m^2/s]:
    nu = alpha h c0 / (2 (d + 2)), i.e. alpha h c0 / 8 in 2D and / 10 in 3D (Monaghan 2005, Rep. Prog. Phys.
    68, 1703, doi:10.1088/0034-4885/68/8/R01, Sec. 5.2), from the probe file's attributes ``visc_alpha``,
    ``smoothing_length_m``, ``sound_speed_m_s`` and ``dim``; NaN for a file without them (interFoam's). Water's
    own is 1e-6 m^2/s."""
    try:
        a, h, c, d = (float(attrs[k]) for k in ("visc_alpha", "smoothing_length_m", "sound_speed_m_s", "dim"))
    except (KeyError, TypeError, ValueError):
        return float("nan")
    return a * h * c / (2.0 * (d + 2.0))

# options that mean "the same as the base's own value" when null (sph RunConfig: the two-phase table values
# fall back to Table 3's coefh / coefsound, as one phase's): shown only if not null
_NULL_MEANS_BASE = ("coefh_two_phase", "coefsound_two_phase")


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def change_label(base: dict, spec: dict) -> str:
    """What run ``spec`` changes from run ``base`` (campaign run specs), e.g. ``"dp 4 mm"``,
    ``"coefsound 20 -> 40"``, ``"boundary mdbc"``, ``"air (two_phase riemann)"``; ``"(base)"`` if nothing."""
    parts = []
    for key in ("solver", "scene", "dim", "end_time_s", "settle_s"):
        if base.get(key) != spec.get(key):
            parts.append(f"{key} {_fmt(base.get(key))} -> {_fmt(spec.get(key))}")
    if not math.isclose(float(base["resolution_m"]), float(spec["resolution_m"]), rel_tol=1e-12):
        parts.append(f"dp {float(spec['resolution_m']) * 1e3:g} mm")
    bo, so = dict(base.get("options") or {}), dict(spec.get("options") or {})
    if int(so.get("phases", 1)) == 2 and int(bo.get("phases", 1)) != 2:
        parts.append(f"air (two_phase {so.get('two_phase', 'riemann')})")
        for k in ("phases", "two_phase"):
            so.pop(k, None)
        for k in _NULL_MEANS_BASE:
            if so.get(k, "absent") is None:
                so.pop(k)
    for k in sorted(set(bo) | set(so)):
        if bo.get(k, "unset") == so.get(k, "unset"):
            continue
        if k in bo and k in so:
            parts.append(f"{k} {_fmt(bo[k])} -> {_fmt(so[k])}")
        elif k in so:
            parts.append(f"{k} {_fmt(so[k])}")
        else:
            parts.append(f"{k} default (not {_fmt(bo[k])})")
    return ", ".join(parts) if parts else "(base)"


def check_base(name: str, comparison: dict) -> None:
    """A comparison's ``base`` must be one of its candidates. ``ValueError`` in one line."""
    b = comparison.get("base")
    if b is None:
        return
    if b not in comparison["candidates"]:
        raise ValueError(f"config: campaign {name}: comparison {comparison['name']}: base {b!r} is not one of its candidates")


def _one(df: pd.DataFrame, run: str, probe: str) -> pd.Series:
    r = df[(df["run"] == run) & (df["probe"].astype(str) == probe)]
    if len(r) != 1:
        raise ValueError(f"the comparison table has {len(r)} rows for run {run!r} at gauge {probe!r}, expected 1")
    return r.iloc[0]


def table(metrics: pd.DataFrame, comparison: dict, runs: dict, probe: str = "P1") -> pd.DataFrame:
    """The factor table of one comparison at ``probe`` (module docstring): the base first, then its
    engine's other candidates in config order. ``metrics``: the comparison's table (or a path)."""
    if not isinstance(metrics, pd.DataFrame):
        metrics = pd.read_csv(metrics)
    base = comparison.get("base")
    if base is None:
        raise ValueError(f"comparison {comparison['name']!r} has no base run")
    m = metrics[metrics["comparison"] == comparison["name"]] if "comparison" in metrics else metrics
    ref = _one(m, comparison["reference"], probe)
    engine = runs[base]["solver"]
    names = [base] + [c for c in comparison["candidates"] if c != base and runs[c]["solver"] == engine]
    wave_cols = sorted(c for c in m.columns if c.startswith("elevation_lag_") and c.endswith("_s"))
    ref_peak = float(ref["mean_peak_pa"])
    rows = []
    for n in names:
        r = _one(m, n, probe)
        err = (float(r["mean_peak_pa"]) - ref_peak) / abs(ref_peak)
        row = {
            "comparison": comparison["name"], "probe": probe, "run": n,
            "change": "(base)" if n == base else change_label(runs[base], runs[n]),
            "resolution_m": float(r["resolution_m"]),
            "mean_peak_pa": float(r["mean_peak_pa"]), "reference_mean_peak_pa": ref_peak,
            "mean_peak_rel_error": err,
            "mean_pa": float(r["mean_pa"]), "mean_error_pa": float(r["mean_pa"]) - float(ref["mean_pa"]),
            "lag_s": float(r.get("lag_s", np.nan)),
            "wet_fraction": float(r.get("wet_fraction", np.nan)),
            "reference_wet_fraction": float(ref.get("wet_fraction", np.nan)),
            "reference_alpha_wet_fraction": float(ref.get("alpha_wet_fraction", np.nan)),
            "wet_mean_pa": float(r.get("wet_mean_pa", np.nan)),
            "reference_wet_mean_pa": float(ref.get("wet_mean_pa", np.nan)),
            "dry_mean_pa": float(r.get("dry_mean_pa", np.nan)),
            "reference_dry_mean_pa": float(ref.get("dry_mean_pa", np.nan)),
            "column_pressure_vs_reference": float(r.get("column_pressure_vs_reference", np.nan)),
            "rmse_pa": float(r["rmse_pa"]),
            "lag_corrected_rmse_pa": float(r.get("lag_corrected_rmse_pa", np.nan)),
            "wall_time_s": float(r["wall_time_s"]), "device": r["device"],
            "particle_steps": float(r["n_steps"]) * float(r["n_elements"]),
            "artificial_viscosity_m2_s": float(r.get("artificial_viscosity_m2_s", np.nan)),
        }
        for c in wave_cols:
            row[c] = float(r[c])
        rows.append(row)
    out = pd.DataFrame(rows)
    b0 = out.iloc[0]
    out["d_mean_peak_rel_error"] = out["mean_peak_rel_error"] - b0["mean_peak_rel_error"]
    with np.errstate(divide="ignore", invalid="ignore"):
        out["gap_closed"] = (-out["d_mean_peak_rel_error"] / b0["mean_peak_rel_error"]
                             if b0["mean_peak_rel_error"] != 0 else np.nan)
    out["d_mean_error_pa"] = out["mean_error_pa"] - b0["mean_error_pa"]
    out["d_lag_s"] = out["lag_s"] - b0["lag_s"]
    out["d_wet_fraction"] = out["wet_fraction"] - b0["wet_fraction"]
    for c in wave_cols:
        out["d_" + c] = out[c] - b0[c]
    out["cost_ratio"] = out["wall_time_s"] / b0["wall_time_s"]
    out["work_ratio"] = out["particle_steps"] / b0["particle_steps"]
    return out

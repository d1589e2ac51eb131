"""Speed against error (issue #14 item 2): every run's cost next to its error against the reference.

Built only from the comparison tables that ``sloshing.campaign.compare`` writes
(``results/<campaign>/metrics/<comparison>.csv``: one row per run and gauge, with the run's
probe-file attributes ``wall_time_s`` and ``device``) and, optionally, the references'
grid-convergence tables (``sloshing.campaign.mesh_convergence_gci``, columns ``probe``,
``quantity``, ``gci_fine_pa``, ...). Nothing is typed in by hand.

Errors per (comparison, run, gauge), against the comparison's reference run:

* ``rmse_pa``: the RMSE of the pressure history (``sloshing.metrics.rmse``);
* ``mean_peak_error_pa``: candidate minus reference mean peak (mean of nine cycle maxima,
  Trimulyono et al. 2019, §5.1), and ``mean_peak_abs_error_pa`` = its magnitude, the
  figure's second error axis; ``mean_peak_rel_error`` = error / |reference|;
* the reference's own mesh uncertainty: ``ref_mean_peak_u_pa``, the half-width U of its
  mean peak's band (GCI_fine, Celik et al. 2008, J. Fluids Eng. 130, 078001, eq. 6; or, where
  the mesh series oscillates, half the oscillation's range, Stern et al. 2001, J. Fluids Eng.
  123, 793: ``sloshing.gci``), from the comparison table or a GCI table given here; a
  candidate whose |mean-peak error| is at most U (``mean_peak_within_ref_u``) is as close to
  the reference as the reference's mesh can tell. There is no band of an RMSE, so the RMSE
  axes carry none.

Pareto front (:func:`pareto_front`): among one comparison's candidates at one gauge, a run
is on the front when no other run is at least as fast AND at least as accurate with one of
the two strictly better (minimise wall time and error). Computed separately for each error.
Wall times are as measured on each run's own device (GPU for SPH, CPU cores for interFoam:
column ``device``), so the front mixes machines on purpose: it answers "what does this
accuracy cost on the hardware each solver runs on".
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["pareto_front", "table", "device_kind", "shared_wall_time", "ERRORS"]

# error columns drawn and given a Pareto flag, where the comparison tables carry them (the lag-corrected
# RMSE: sloshing.metrics.lag_table, once campaign.compare adds it)
ERRORS = {"rmse_pa": "RMSE (Pa)", "mean_peak_abs_error_pa": "|mean-peak error| (Pa)",
          "lag_corrected_rmse_pa": "lag-corrected RMSE (Pa)"}
_NEED = ("comparison", "run", "role", "engine", "probe", "wall_time_s", "device", "rmse_pa", "mean_peak_pa")
_KEEP = ("comparison", "run", "role", "engine", "solver", "dim", "resolution_m", "n_elements", "device", "device_kind",
         "probe", "wall_time_s", "wall_per_simulated_s", "rmse_pa", "lag_s", "lag_corrected_rmse_pa", "mean_peak_pa",
         "mean_peak_reference_pa", "mean_peak_error_pa", "mean_peak_abs_error_pa", "mean_peak_rel_error",
         "ref_mean_peak_u_pa", "mean_peak_within_ref_u", "pareto_rmse_pa", "pareto_mean_peak_abs_error_pa",
         "pareto_lag_corrected_rmse_pa", "batch_runs")


def shared_wall_time(rows: pd.DataFrame) -> pd.Series:
    """True for a run of a batch (sph.batch; probe attribute ``batch_runs`` > 1): its ``wall_time_s`` is the
    batch's, shared with the others, not its own cost. False where the column is absent or empty (one run)."""
    if "batch_runs" not in rows:
        return pd.Series(False, index=rows.index)
    return pd.to_numeric(rows["batch_runs"], errors="coerce").fillna(1).gt(1)


def pareto_front(cost, error) -> np.ndarray:
    """Boolean mask of the non-dominated points when minimising both ``cost`` and ``error``.

    Point i is dominated when some j has cost_j <= cost_i and error_j <= error_i with at
    least one strict. Equal points do not dominate each other (both stay on the front).
    Points with a NaN in either are never on the front and dominate nothing.
    """
    c = np.asarray(cost, dtype=float)
    e = np.asarray(error, dtype=float)
    if c.shape != e.shape or c.ndim != 1:
        raise ValueError(f"cost and error must be 1-D of one length, got {c.shape} and {e.shape}")
    ok = np.isfinite(c) & np.isfinite(e)
    front = ok.copy()
    for i in np.flatnonzero(ok):
        le = ok & (c <= c[i]) & (e <= e[i])
        lt = (c < c[i]) | (e < e[i])
        if np.any(le & lt):
            front[i] = False
    return front


def device_kind(device: str) -> str:
    """"GPU" for a CUDA device string (Warp: ``cuda:0``), "CPU" otherwise (``cpu``, ``cpu: 2 cores``)."""
    d = str(device).lower()
    return "GPU" if ("cuda" in d or "gpu" in d) else "CPU"


def table(metrics_tables, gci_tables: dict | None = None, probes=("P1", "P2")) -> pd.DataFrame:
    """One row per (comparison, run, gauge) for ``probes``: cost, errors, band, Pareto flags.

    ``metrics_tables``: comparison tables (DataFrames or CSV paths) as ``campaign.compare``
    writes them. ``gci_tables``: optional {comparison name: GCI table (DataFrame or CSV)} of
    the comparison's reference (its ``u_pa``, or ``gci_fine_pa`` in a table written before
    ``u_pa`` existed); where given it replaces the ``ref_mean_peak_u_pa`` of the comparison table. Reference rows are kept (role "reference", errors 0) so the figure can
    mark the reference's own cost; they take no part in the Pareto front. Raises
    ``ValueError`` (one line) on a table without the columns it needs or without a reference.
    """
    frames = [pd.read_csv(m) if isinstance(m, (str, Path)) else m for m in metrics_tables]
    if not frames:
        return pd.DataFrame(columns=list(_KEEP))
    df = pd.concat(frames, ignore_index=True)
    missing = [c for c in _NEED if c not in df.columns]
    if missing:
        raise ValueError(f"speed-vs-error: the comparison tables lack column(s) {', '.join(missing)}")
    df = df[df["probe"].isin(list(probes))].copy()
    out = []
    for comp, g in df.groupby("comparison", sort=False):
        ref = g[g["role"] == "reference"]
        if ref["run"].nunique() != 1:
            raise ValueError(f"speed-vs-error: comparison {comp!r} has {ref['run'].nunique()} reference runs, needs one")
        ref_mp = ref.set_index("probe")["mean_peak_pa"]
        g = g.copy()
        g["mean_peak_reference_pa"] = g["probe"].map(ref_mp).astype(float)
        g["mean_peak_error_pa"] = g["mean_peak_pa"] - g["mean_peak_reference_pa"]
        g["mean_peak_abs_error_pa"] = g["mean_peak_error_pa"].abs()
        with np.errstate(divide="ignore", invalid="ignore"):
            g["mean_peak_rel_error"] = g["mean_peak_error_pa"] / g["mean_peak_reference_pa"].abs()
        g.loc[g["role"] == "reference", "rmse_pa"] = 0.0  # the reference against itself
        ucol = next((c for c in ("ref_mean_peak_u_pa", "ref_mean_peak_gci_pa") if c in g), None)
        band = g[ucol] if ucol else pd.Series(np.nan, index=g.index)
        if gci_tables and comp in gci_tables:
            gt = gci_tables[comp]
            gt = pd.read_csv(gt) if isinstance(gt, (str, Path)) else gt
            for c in ("probe", "quantity", "gci_fine_pa"):
                if c not in gt.columns:
                    raise ValueError(f"speed-vs-error: the GCI table of {comp!r} lacks column {c!r}")
            mp = gt[gt["quantity"] == "mean_peak"].set_index("probe")["u_pa" if "u_pa" in gt.columns else "gci_fine_pa"]
            band = g["probe"].map(mp)
        g["ref_mean_peak_u_pa"] = band.astype(float)
        has = g["ref_mean_peak_u_pa"].notna() & (g["role"] == "candidate")
        g["mean_peak_within_ref_u"] = pd.Series(pd.NA, index=g.index, dtype="boolean")
        g.loc[has, "mean_peak_within_ref_u"] = g.loc[has, "mean_peak_abs_error_pa"] <= g.loc[has, "ref_mean_peak_u_pa"]
        if "lag_corrected_rmse_pa" in g:
            g.loc[g["role"] == "reference", "lag_corrected_rmse_pa"] = 0.0
        solo = ~shared_wall_time(g)        # a batch's shared wall time is not a run's own cost: off the front
        for err in [e for e in ERRORS if e in g]:
            flag = np.zeros(len(g), dtype=bool)
            for _, h in g[(g["role"] == "candidate") & solo].groupby("probe"):
                pos = g.index.get_indexer(h.index)
                flag[pos] = pareto_front(h["wall_time_s"], h[err])
            g[f"pareto_{err}"] = flag
        out.append(g)
    res = pd.concat(out, ignore_index=True)
    res["device_kind"] = res["device"].map(device_kind)
    return res[[c for c in _KEEP if c in res.columns]].reset_index(drop=True)

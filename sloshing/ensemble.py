"""The scatter of one case over runs that differ in nothing physical (solver-agnostic).

A mesh series bounds the discretisation error (``sloshing.gci``); it cannot tell how much a
result moves when the same case is run again with an input changed below any physical scale
(the motion table sampled at 0.5 instead of 2 ms, a summation order): in a violent roll the
mean of nine impact peaks is that sensitive (docs/results/reference/rolls). An ensemble of
such runs measures it. Per gauge and quantity (mean pressure over the window, mean peak over
``n_cycles`` periods from its start, as ``sloshing.metrics``): the members' values, their
mean, the sample standard deviation s (ddof = 1), the half-range (max - min)/2 and
s / |mean|; and for each member its RMSE against the first (the pressure history itself).

With n members the standard deviation's own relative uncertainty is about 1/sqrt(2 (n - 1))
(71 % for n = 2, 41 % for 4: the standard error of s for normal data; Taylor, "An Introduction to
Error Analysis", 2nd ed., 1997, ch. 5), so a four-member ensemble gives the scatter's size, not a
precise value.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

__all__ = ["table", "QUANTITIES"]

QUANTITIES = ("mean", "mean_peak")
# each member's cost and fingerprint, from its probe file (NaN where a solver does not write one)
MEMBER_ATTRS = ("n_steps", "wall_time_s", "motion_table_dt_s", "velocity_cap_step_share")


def table(datasets, names, t_start: float, t_end: float, period: float | None, *, n_cycles: int = 9) -> pd.DataFrame:
    """Ensemble statistics of ``datasets`` (``sloshing.probes`` datasets of one scene, solver, dimension
    and resolution; at least two) over ``[t_start, t_end]`` s.

    Returns one row per (probe, quantity) with columns ``n_members``, ``members`` (names, space
    separated), ``values_pa`` (space separated, members' order), ``mean_pa``, ``std_pa``,
    ``half_range_pa``, ``min_pa``, ``max_pa``, ``rel_std`` (std / |mean|), and one row per (probe,
    member) with ``quantity = "rmse_to_first"``, ``mean_pa`` = that RMSE (``std_pa`` empty) and the
    member's ``MEMBER_ATTRS`` (steps, wall time, motion-table step, share of steps at a velocity cap).
    Raises ``ValueError`` (one line) for fewer than two members, names that do not match, or runs
    of different cases.
    """
    from sloshing import metrics

    ds, names = list(datasets), [str(n) for n in names]
    if len(ds) < 2:
        raise ValueError(f"an ensemble needs at least two runs, got {len(ds)}")
    if len(names) != len(ds):
        raise ValueError(f"ensemble: {len(ds)} runs but {len(names)} names")
    for key in ("scene", "solver", "dim", "resolution_m"):
        vals = {str(d.attrs.get(key)) for d in ds}
        if len(vals) != 1:
            raise ValueError(f"ensemble: the runs differ in {key} ({', '.join(sorted(vals))}): not one case")
    metrics.data_window({n: d["time"].values for n, d in zip(names, ds)}, t_start, t_end)
    probes = [str(p) for p in ds[0]["probe"].values]
    per = metrics.run_values(ds, t_start, t_end, period, n_cycles)
    rows = []
    for probe in probes:
        for q in QUANTITIES:
            if q not in per:
                continue
            v = np.array([x[probe] for x in per[q]], dtype=float)
            mean = float(v.mean())
            std = float(v.std(ddof=1))
            rows.append({"probe": probe, "quantity": q, "n_members": len(v), "members": " ".join(names),
                         "values_pa": " ".join(f"{x:.6g}" for x in v), "mean_pa": mean, "std_pa": std,
                         "half_range_pa": 0.5 * float(v.max() - v.min()), "min_pa": float(v.min()),
                         "max_pa": float(v.max()), "rel_std": std / abs(mean) if mean != 0 else math.nan})
        for n, d in zip(names, ds):
            r = float(metrics.rmse(d["pressure"].sel(probe=probe), ds[0]["pressure"].sel(probe=probe), t_start, t_end))
            rows.append({"probe": probe, "quantity": "rmse_to_first", "n_members": len(ds), "members": n,
                         "values_pa": "", "mean_pa": r, **{k: d.attrs.get(k, np.nan) for k in MEMBER_ATTRS}})
    out = pd.DataFrame(rows)
    out.insert(0, "window_end_s", float(t_end))
    out.insert(0, "window_start_s", float(t_start))
    out.insert(0, "scene", str(ds[0].attrs.get("scene")))
    return out

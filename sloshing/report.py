"""The validation report: one self-contained HTML page per campaign.

Every number on the page is read from a results file (metrics CSVs, probe NetCDF
attributes, the speed-vs-error and mesh-convergence tables); figures are embedded as PNG.
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
from pathlib import Path

import numpy as np
import pandas as pd

from sloshing import metrics as _metrics
from sloshing import outputs, probes
from sloshing.campaign import HYDROSTATIC_TOLERANCE, run_row

FREQUENCY_TOLERANCE = 0.05  # issue #2/#3: free-surface frequency within 5 % of the eigen-solver's

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;color:#222;padding:0 1em}
h1{font-size:1.6em} h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;font-size:.85em;margin:.6em 0} td,th{border:1px solid #ddd;padding:.25em .5em;text-align:right;white-space:nowrap}
th{background:#f4f4f4} td.l,th.l{text-align:left} img{max-width:100%} .pass{color:#1a7f37;font-weight:600}
.fail{color:#cf222e;font-weight:600} .note{color:#555;font-size:.9em}
"""


def _img(path: str | Path) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img alt="{html.escape(Path(path).name)}" src="data:image/png;base64,{data}">'


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        if np.isnan(v):
            return "–"
        av = abs(v)
        return f"{v:.3g}" if (av < 1e-2 or av >= 1e4) and av != 0 else f"{v:.4g}"
    return html.escape(str(v))


def _table(df: pd.DataFrame, left: tuple[str, ...] = ("run", "scene", "engine", "probe", "solver", "device", "role", "comparison", "check")) -> str:
    head = "".join(f'<th class="{"l" if c in left else ""}">{html.escape(str(c))}</th>' for c in df.columns)
    rows = []
    for _, r in df.iterrows():
        rows.append("".join(f'<td class="{"l" if c in left else ""}">{_fmt(r[c])}</td>' for c in df.columns))
    body = "".join(f"<tr>{r}</tr>" for r in rows)
    return f'<div style="overflow-x:auto"><table><tr>{head}</tr>{body}</table></div>'


GCI_COLUMNS = ["probe", "quantity", "phi1_pa", "phi2_pa", "phi3_pa", "r21", "r32", "status", "p", "phi_ext_pa",
               "gci_fine_pa", "gci_fine_rel", "u_pa", "u_method", "band_lo_pa", "band_hi_pa", "gci_conservative_pa"]


def gci_section(g: pd.DataFrame) -> str:
    """HTML: the mesh series' GCI table and each row's plain statement (from the GCI CSV)."""
    if not len(g):
        return ""
    r0 = g.iloc[0]
    runs = [str(r0[k]) for k in ("run1", "run2", "run3") if isinstance(r0.get(k), str)]
    head = (f"<h4>Grid-convergence index of the finest mesh</h4><p>Runs {', '.join(f'<code>{html.escape(x)}</code>' for x in runs)} "
            f"(fine to coarse) over {_fmt(r0['window_start_s'])}–{_fmt(r0['window_end_s'])} s, mean peak over "
            f"{int(r0['n_cycles'])} cycles"
            + (f" (the window of comparison <code>{html.escape(str(r0['comparison']))}</code>)" if isinstance(r0["comparison"], str) and r0["comparison"] else "")
            + ". Celik et al. (2008), J. Fluids Eng. 130, 078001: apparent order p by fixed-point iteration, "
            "Richardson extrapolation and GCI_fine = 1.25 |phi1 − phi2| / (r21^p − 1) where p lies in (0.5, 4]; "
            "where the three values oscillate (no order), the band is half their range, U = (max − min)/2 (Stern, "
            "Wilson, Coleman &amp; Paterson 2001, J. Fluids Eng. 123, 793); otherwise the plain statement below and "
            "no band. The band is phi1 ± u_pa.</p>")
    msgs = "".join(f"<li>{html.escape(str(r['probe']))} {html.escape(str(r['quantity']))}: {html.escape(str(r['message']))}</li>"
                   for _, r in g.iterrows())
    return head + _table(g[[c for c in GCI_COLUMNS if c in g.columns]], left=("probe", "quantity", "status")) + f"<ul>{msgs}</ul>"


STABILITY_COLUMNS = ["run", "scene", "solver", "dim", "resolution_m", "variant", "reached_end", "end_time_s", "t_reached_s",
                     "n_steps", "wall_time_s", "device", "set_aside_particles", "set_aside_first", "skin_overruns",
                     "velocity_cap_step_share", "velocity_cap_longest_hold_s", "state", "error"]


def stability_section(t: pd.DataFrame) -> str:
    """HTML: the stability table (case x solver x resolution: reached the end? steps, wall time, where it
    stopped and why; stray SPH particles set aside where the probe files say), from ``stability.csv``."""
    n_bad = int((~t["reached_end"].astype(bool)).sum())
    view = t[[c for c in STABILITY_COLUMNS if c in t.columns]].copy()
    view["reached_end"] = ['<span class="pass">yes</span>' if v else '<span class="fail">NO</span>'
                           for v in t["reached_end"].astype(bool)]
    view = view.rename(columns={"reached_end": "reached end", "t_reached_s": "t reached (s)",
                                           "end_time_s": "end (s)", "set_aside_particles": "particles set aside",
                                           "set_aside_first": "first set aside",
                                           "skin_overruns": "lists rebuilt early (skin overruns)",
                                           "velocity_cap_step_share": "steps at the velocity cap (share)",
                                           "velocity_cap_longest_hold_s": "longest hold of the cap (s)",
                                           "error": "where it stopped and why"})
    head = "".join(f'<th class="l">{html.escape(str(c))}</th>' for c in view.columns)
    body = "".join("<tr>" + "".join(f'<td class="l">{v if c == "reached end" else _fmt(v)}</td>' for c, v in r.items())
                   + "</tr>" for _, r in view.iterrows())
    verdict = (f'<p class="fail">{n_bad} of {len(t)} run(s) did not reach their end time; the workflow\'s '
               "stability_check fails.</p>" if n_bad else
               f'<p class="pass">All {len(t)} run(s) reached their end time.</p>')
    return ("<h2>Stability</h2><p class=\"note\">One row per run, from each run's status record "
            "(<code>status.json</code> beside its probes; <code>sloshing.status</code>). Wall time is the solver's; "
            "for a stopped run, t reached is its last probe sample and the message is the solver's own "
            "(when and where).</p>" + verdict
            + f'<div style="overflow-x:auto"><table><tr>{head}</tr>{body}</table></div>')


FACTOR_COLUMNS = ("run", "change", "mean_peak_pa", "mean_peak_rel_error", "d_mean_peak_rel_error", "gap_closed",
                  "mean_pa", "mean_error_pa", "lag_s", "d_lag_s", "wet_fraction", "d_wet_fraction", "reference_wet_fraction",
                  "reference_alpha_wet_fraction", "rmse_pa", "lag_corrected_rmse_pa", "wall_time_s", "cost_ratio",
                  "work_ratio", "artificial_viscosity_m2_s", "wet_mean_pa", "reference_wet_mean_pa",
                  "column_pressure_vs_reference")


def factors_section(t: pd.DataFrame, figure: str, viscosity: str | None = None, column: str | None = None) -> str:
    """The one-factor-at-a-time table and figure of a comparison (sloshing.factors), its errors against the
    SPH runs' artificial viscosity (``viscosity``, sloshing.plots.viscosity_effects) and the gauge's pressure per
    water column (``column``, sloshing.plots.column_pressure) where given."""
    g = html.escape(str(t["probe"].iloc[0]))
    base = t.iloc[0]
    return "".join([
        f"<h3>One change at a time from <code>{html.escape(str(base['run']))}</code> at {g}</h3>",
        f'<p class="note">Each run changes one setting of the base (column <code>change</code>, read off the run specs). '
        f"The base's mean peak is {100 * base['mean_peak_rel_error']:+.1f} % off the reference's "
        f"({base['reference_mean_peak_pa']:.1f} Pa) and {1e3 * base['lag_s']:+.1f} ms late; <code>d_</code> columns are "
        "each run's change from the base (mean-peak error as a fraction of the reference), <code>gap_closed</code> the "
        "share of the base's mean-peak gap the change removes (negative: widens it). Wet fraction: the share of the window "
        f"the gauge is under water by its total pressure (≥ ρ<sub>w</sub>g × {1e3 * _metrics.WET_DEPTH_M:g} mm), the "
        "reference's also by its VOF fraction (α ≥ 0.5). <code>column_pressure_vs_reference</code>: what the gauge "
        "reads under the same water column at the nearest wave probe as the reference's, relative to it (the column "
        "figure's ratios, weighted by the reference's shares): 1 puts a wet-time deficit in the run-up, below 1 in the "
        "pressure under the column. Effects are measured at the base's operating point and add "
        "up only where the factors do not interact (sloshing/factors.py).</p>",
        _img(figure),
        (_img(viscosity) + '<p class="note">The same runs against the kinematic viscosity that each SPH run\'s '
         "artificial viscosity amounts to, α h c<sub>0</sub> / (2 (d + 2)) (Monaghan 2005, Rep. Prog. Phys. 68:1703): "
         "α, the sound speed and the resolution all set it.</p>") if viscosity else "",
        (_img(column) + f'<p class="note">What {g} reads per water column above it at the nearest wave probe, bin by '
         "bin (sloshing.campaign.column_table): where a run holds the reference's columns for the same shares of the "
         "window (right) but reads a lower ratio (left), its deficit is in the pressure under the column, not in the "
         "run-up at the wave probe.</p>") if column else "",
        _table(t[[c for c in FACTOR_COLUMNS if c in t.columns]])])


def checks(metrics: pd.DataFrame) -> pd.DataFrame:
    """Pass/fail lines: hydrostatics at rest, and free-decay frequency against the eigen-solver."""
    out = []
    for _, r in metrics.iterrows():
        if r["comparison"] == "rest" and r["hydrostatic_pa"] > 0:
            ratio = r["max_abs_over_hydrostatic"]
            out.append({"check": f"rest: max |p_hydrodynamic| / (rho g depth) at {r['probe']} <= {HYDROSTATIC_TOLERANCE:.0%}",
                        "run": r["run"], "value": ratio, "passed": bool(ratio <= HYDROSTATIC_TOLERANCE)})
        if not np.isnan(r.get("frequency_error", np.nan)) and r["probe"] == "P1":
            err = r["frequency_error"]
            out.append({"check": f"free decay: |f_dominant - f_eigen| / f_eigen at P1 <= {FREQUENCY_TOLERANCE:.0%} "
                                 f"(f_eigen = {r['natural_frequency_hz']:.4f} Hz, f = {r['dominant_frequency_hz']:.4f} Hz)",
                        "run": r["run"], "value": abs(err), "passed": bool(abs(err) <= FREQUENCY_TOLERANCE)})
    return pd.DataFrame(out, columns=["check", "run", "value", "passed"])


BAND_QUANTITIES = (("mean", "mean_pa", "mean"), ("mean_peak", "mean_peak_pa", "mean peak"))


def _pm(value, gci) -> str:
    """``value ± U`` where the reference has a band, the value alone otherwise."""
    if isinstance(gci, (float, np.floating)) and np.isfinite(gci):
        return f"{_fmt(value)} ± {_fmt(gci)}"
    return _fmt(value)


def _u(m, q: str):
    """The reference's band half-width for quantity ``q`` of a metrics table or one of its rows
    (``ref_<q>_u_pa``; a metrics file written before it existed has GCI_fine only)."""
    return m[f"ref_{q}_u_pa"] if f"ref_{q}_u_pa" in m else m[f"ref_{q}_gci_pa"]


def _dev(r, q: str):
    """A row's deviation from the reference in units of its band (``<q>_dev_over_ref_u``; older files: ``_gci``)."""
    return r[f"{q}_dev_over_ref_u"] if f"{q}_dev_over_ref_u" in r else r[f"{q}_dev_over_ref_gci"]


def _u_label(r, q: str) -> str:
    """How the band of row ``r`` was obtained, for a sentence."""
    meth = r.get(f"ref_{q}_u_method", "GCI_fine")
    return {"oscillation half-range": "U, oscillation half-range", "converged": "converged"}.get(meth, "GCI")


def _no_band_at_all(m: pd.DataFrame) -> str | None:
    """The one reason, when the comparison's reference has no band at any gauge for one stated reason
    (no mesh series, not its finest run, ...); None when there is a GCI table behind the comparison."""
    if "ref_mean_gci_pa" not in m.columns:
        return "the metrics file has no GCI columns"
    ref = m[m["role"] == "reference"]
    notes = {str(v) for q, _, _ in BAND_QUANTITIES for v in ref[f"ref_{q}_band_note"]}
    if len(ref) and all(_u(ref, q).isna().all() for q, _, _ in BAND_QUANTITIES) and len(notes) == 1:
        return notes.pop()
    return None


def comparison_table(m: pd.DataFrame) -> pd.DataFrame:
    """The comparison's table for the page: the reference's mean and mean peak as value ± U (GCI_fine, or the oscillation half-range) where
    its mesh series gives one (columns of the metrics CSV); the verdicts are in :func:`band_statements`."""
    cols = ["run", "role", "engine", "solver", "dim", "resolution_m", "probe", "mean_pa", "mean_peak_pa", "n_cycles",
            "rmse_pa", "max_abs_pa", "dominant_frequency_hz", "wall_time_s"]
    t = m[[c for c in cols if c in m.columns]].copy()
    if _no_band_at_all(m) is not None:
        return t
    for q, col, label in BAND_QUANTITIES:
        if col in t.columns:
            t[col] = [_pm(v, gg) if role == "reference" else _fmt(v) for v, gg, role in zip(m[col], _u(m, q), m["role"])]
    return t.rename(columns={"mean_pa": "mean_pa (ref ± U)", "mean_peak_pa": "mean_peak_pa (ref ± U)"})


def band_statements(m: pd.DataFrame) -> str:
    """HTML: the reference's error bar per gauge and quantity, then for every candidate whether its mean
    and mean peak lie inside it (or that no band exists, and why) — all read from the metrics CSV."""
    if "ref_mean_gci_pa" not in m.columns:
        return ""
    ref = m[m["role"] == "reference"]
    why = _no_band_at_all(m)
    if why is not None:
        return (f'<p class="note">No grid-convergence error bar on the reference: {html.escape(why)}; '
                "the candidates are compared by the metrics above only.</p>")
    items = []
    for _, r in ref.iterrows():
        for q, col, label in BAND_QUANTITIES:
            g = _u(r, q)
            note = html.escape(str(r[f"ref_{q}_band_note"])) if isinstance(r[f"ref_{q}_band_note"], str) else ""
            if np.isfinite(g):
                items.append(f"<li>{html.escape(r['probe'])} {label}: {_fmt(r[col])} ± {_fmt(g)} Pa ({_u_label(r, q)}), band "
                             f"[{_fmt(r[f'ref_{q}_band_lo_pa'])}, {_fmt(r[f'ref_{q}_band_hi_pa'])}] Pa "
                             f'<span class="note">({note})</span></li>')
            else:
                items.append(f"<li>{html.escape(r['probe'])} {label}: {_fmt(r[col])} Pa, <b>no error bar</b>: {note}</li>")
    parts = [f"<p>Reference <code>{html.escape(str(ref['run'].iloc[0]))}</code>, its mesh-series error bar U "
             "(GCI_fine, Celik et al. 2008, Fs = 1.25; half the range where the series oscillates, Stern et al. "
             "2001):</p>" if len(ref) else "", f"<ul>{''.join(items)}</ul>"]
    cand = m[m["role"] == "candidate"]
    if not len(cand):
        return "".join(parts)
    head = ("<tr><th class=\"l\">candidate</th><th class=\"l\">probe</th>"
            + "".join(f"<th>{label} (Pa)</th><th>ref. ± U (Pa)</th><th class=\"l\">in the band?</th>"
                      for _, _, label in BAND_QUANTITIES) + "</tr>")
    body = []
    for _, r in cand.iterrows():
        cells = [f'<td class="l">{html.escape(str(r["run"]))}</td><td class="l">{html.escape(str(r["probe"]))}</td>']
        for q, col, _ in BAND_QUANTITIES:
            v, g = str(r[f"{q}_vs_ref_band"]), _u(r, q)
            ref_v = ref.loc[ref["probe"] == r["probe"], col]
            bar = _pm(ref_v.iloc[0], g) if np.isfinite(g) and len(ref_v) else "–"
            if v in ("inside", "outside"):
                dev = _dev(r, q)
                verdict = (f'<span class="{"pass" if v == "inside" else "fail"}">{v}</span>'
                           + (f" ({dev:+.2f} U)" if np.isfinite(dev) else ""))
            else:
                verdict = html.escape(v)
            cells.append(f"<td>{_fmt(r[col])}</td><td>{bar}</td><td class=\"l\">{verdict}</td>")
        body.append(f"<tr>{''.join(cells)}</tr>")
    parts += ["<p>Each candidate against the reference's band [value − U, value + U] (inclusive; "
              "deviation from the reference in units of U):</p>",
              f'<div style="overflow-x:auto"><table>{head}{"".join(body)}</table></div>']
    return "".join(parts)


def ensemble_section(name: str, t: pd.DataFrame) -> str:
    """HTML: one ensemble's scatter (sloshing.ensemble): per gauge the members' mean and mean peak, their mean,
    standard deviation and half-range, and each member's RMSE against the first."""
    stats = t[t["quantity"] != "rmse_to_first"]
    r0 = t.iloc[0]
    members = str(stats["members"].iloc[0]) if len(stats) else ""
    view = stats[["probe", "quantity", "values_pa", "mean_pa", "std_pa", "half_range_pa", "rel_std"]].rename(
        columns={"values_pa": "members' values (Pa)", "mean_pa": "mean (Pa)", "std_pa": "std (Pa)",
                 "half_range_pa": "half-range (Pa)", "rel_std": "std / |mean|"})
    rm = t[t["quantity"] == "rmse_to_first"].pivot(index="members", columns="probe", values="mean_pa")
    rm = rm.reindex([m for m in members.split() if m in rm.index]).reset_index().rename(columns={"members": "run"})
    return (f"<h2>Ensemble <code>{html.escape(name)}</code>: one case run again with nothing physical changed</h2>"
            f'<p class="note">Runs {", ".join(f"<code>{html.escape(m)}</code>" for m in members.split())} of scene '
            f"<code>{html.escape(str(r0['scene']))}</code> over {_fmt(r0['window_start_s'])}–{_fmt(r0['window_end_s'])} s "
            "(sloshing/ensemble.py): the scatter a mesh series cannot see. With n members the standard deviation is "
            "itself uncertain by about 1/sqrt(2(n − 1)).</p>" + _table(view, left=("probe", "quantity", "members' values (Pa)"))
            + "<p>RMSE of each run's pressure history against the first (Pa):</p>" + _table(rm))


def openfoam_cost_section(t: pd.DataFrame) -> str:
    """HTML: interFoam wall time per simulated second against MPI ranks (``benchmarks/openfoam_ranks.py`` files,
    :func:`sloshing.throughput.load_openfoam_cost`); empty when no such file is committed."""
    if not len(t):
        return ""
    view = t[["source", "machine", "cpu_count", "utc", "dim", "cell_m", "cells", "ranks", "steps", "sim_s",
              "wall_s_per_sim_s", "speedup_vs_1_rank"]].rename(columns={
        "cpu_count": "cores", "cell_m": "cell (m)", "sim_s": "simulated (s)",
        "wall_s_per_sim_s": "wall s per simulated s", "speedup_vs_1_rank": "speed-up vs 1 rank"})
    return ("<h2>interFoam cost against MPI ranks (benchmark files)</h2>"
            '<p class="note">Measured by <code>benchmarks/openfoam_ranks.py</code> on the machine named (the runs one '
            "after the other, nothing else running; a ramped sway from t = 0), not by this campaign's runs: a rank "
            "that shares its core with other jobs waits at every halo exchange (openfoam_cases/TIMINGS.md).</p>"
            + _table(view))


def build(campaign_name: str, campaign: dict, metrics_paths: list[str], figures: list[str], sections: list[str],
          speed_csv: str | None, speed_png: str | None, convergence: list[dict], probe_paths: list[str], out: str | Path,
          throughput_csv: str | None = None, throughput_png: str | None = None, openfoam_cost_csv: str | None = None,
          stability_csv: str | None = None, factors: list[dict] | None = None,
          surfaces: dict[str, str] | None = None, ensembles: dict[str, str] | None = None,
          walls: dict[str, str] | None = None) -> Path:
    """The campaign's page. ``convergence``: one dict per mesh series, ``name``, ``table`` (per-mesh
    CSV), ``gci`` (GCI CSV), ``figure`` (PNG); each comparison whose reference a series serves
    (:func:`sloshing.campaign.band_series`) shows that series' figure: the reference ± GCI_fine with
    its candidates. ``stability_csv``: the campaign's stability table (:mod:`sloshing.status`); its
    runs' probe files may then be partial (``complete = 0``: a recorded divergence), and the runs
    table says so. ``speed_csv`` None: no speed-vs-error section (a campaign without comparisons).
    ``factors``: per comparison with a base run, ``comparison``, ``table`` (CSV of
    :func:`sloshing.factors.table`) and ``figure``, shown in that comparison's section.
    ``surfaces``: comparison name -> free-surface figure (:func:`sloshing.plots.free_surface_snapshots`).
    ``ensembles``: ensemble name -> its table (CSV of :func:`sloshing.campaign.ensemble_table`).
    ``walls``: comparison name -> wall-profile figure (:func:`sloshing.plots.wall_profile`)."""
    from sloshing.campaign import band_series

    outputs.check_target(out)  # before reading anything
    by_series = {c["name"]: c for c in convergence}
    by_factors = {f["comparison"]: f for f in factors or []}
    shown = set()
    metrics = pd.concat([pd.read_csv(p) for p in metrics_paths], ignore_index=True) if metrics_paths else pd.DataFrame()
    parts = [f"<h1>Sloshing validation report — campaign <code>{html.escape(campaign_name)}</code></h1>",
             f"<p>{html.escape(campaign['description'])}</p>",
             '<p class="note">Prismatic tank of Trimulyono, Hashimoto &amp; Matsuda (2019), J. Mar. Sci. Eng. 7(8):247, '
             "doi:10.3390/jmse7080247. Pressure is hydrodynamic (total minus the calm-tank pressure at the gauge, as in the paper; "
             "a gauge dry at rest reads 0 at rest in every solver). "
             f"Metrics: mean, mean of per-cycle peaks (up to 9 cycles, paper §5.1), RMSE against each comparison's reference. "
             f"Generated {_dt.datetime.now(_dt.timezone.utc):%Y-%m-%d %H:%M UTC}.</p>"]

    runs = []
    for p in probe_paths:
        # a stability campaign keeps a diverged run's probes so far (complete = 0); elsewhere refused
        ds = probes.open(p, allow_partial=bool(stability_csv))
        row = {"run": Path(p).parent.name, "scene": ds.attrs["scene"], **run_row(ds)}
        if stability_csv:
            row["complete"] = "yes" if probes.is_complete(ds) else "no (stopped early: stability table)"
        row["git_commit"] = row["git_commit"][:10] + ("-dirty" if row["git_commit"].endswith("-dirty") else "")
        runs.append(row)
    parts += ["<h2>Runs</h2>", _table(pd.DataFrame(runs))]

    if len(metrics):
        chk = checks(metrics)
        if len(chk):
            chk_html = chk.copy()
            chk_html["passed"] = ['<span class="pass">pass</span>' if v else '<span class="fail">FAIL</span>' for v in chk["passed"]]
            marks = "".join(f"<li>{m} — {html.escape(c)} ({html.escape(r)}: {_fmt(v)})</li>" for m, c, r, v in zip(chk_html["passed"], chk["check"], chk["run"], chk["value"]))
            parts += ["<h2>Checks</h2>", f"<ul>{marks}</ul>"]

    for comp, fig, sec in zip(campaign["comparisons"], figures, sections):
        m = metrics[metrics["comparison"] == comp["name"]]
        parts += [f"<h2>Comparison: {html.escape(comp['name'])}</h2>",
                  f"<p>Reference <code>{html.escape(comp['reference'])}</code>; window {comp['window_s'][0]}–{comp['window_s'][1]} s.</p>",
                  '<div style="display:flex;gap:1em;align-items:flex-start">', _img(sec), "</div>",
                  _table(comparison_table(m)), band_statements(m), _img(fig)]
        if comp["name"] in (surfaces or {}):
            parts += ["<h3>Free surface at the scene's snapshot instants</h3>",
                      '<p class="note">Tank frame; SPH particles blue (water) and red (air), interFoam cells by '
                      "alpha.water with its 0.5 contour; the paper's Fig. 11 shows the same instants of the 25 % "
                      "roll (experiment, two- and single-phase SPH).</p>", _img(surfaces[comp["name"]])]
        if comp["name"] in (walls or {}):
            parts += ["<h3>P1 and the points in the water at its height</h3>",
                      '<p class="note">Each solver\'s reading against the distance from P1\'s wall where it samples '
                      "(interFoam: P1 on the wall face, the points in the cells holding them; SPH: P1 gauge_offset_h h "
                      "in, the points where they are). Right: the reading per water column at W2 relative to the "
                      "reference's at the same gauge (sloshing.campaign.wall_profile_table). A deficit that shrinks "
                      "away from the wall is the wall treatment's; one that stays is the flow's.</p>",
                      _img(walls[comp["name"]])]
        if comp["name"] in by_factors:
            f = by_factors[comp["name"]]
            parts += [factors_section(pd.read_csv(f["table"]), f["figure"], f.get("viscosity"), f.get("column"))]
        sname, _ = band_series(campaign, comp)
        if sname in by_series:
            shown.add(sname)
            parts += [f"<h3>The reference's error bar: mesh series <code>{html.escape(sname)}</code></h3>",
                      '<p class="note">Mean and mean peak against grid size per gauge: the series\' meshes, the '
                      "reference (finest) ± GCI_fine as bar and band (hatched: ± half the range where the series oscillates), "
                      "the Richardson value at h = 0, and this "
                      "comparison's other candidates as stars at their own resolution.</p>",
                      _img(by_series[sname]["figure"])]

    for en, csv in (ensembles or {}).items():
        parts += [ensemble_section(en, pd.read_csv(csv))]
    if stability_csv:
        parts += [stability_section(pd.read_csv(stability_csv))]
    if speed_csv:
        parts += ["<h2>Speed against error</h2>",
                  '<p class="note">Each run\'s wall time (on its own device: GPU or CPU, column <code>device</code>) against '
                  "its error to the comparison's reference, at P1 and P2: RMSE, mean-peak error and, where the comparison "
                  "carries it, the RMSE once the impacts' lag is removed. The reference's mesh uncertainty U of its "
                  "mean peak (GCI_fine, or half the range of an oscillatory series) is the grey band on the mean-peak "
                  "panels (an RMSE has none); runs on the Pareto front "
                  "(none both faster and more accurate) are ringed and joined; the dotted line is the reference's own wall "
                  "time. The table has the numbers and the front flags (sloshing/speed_error.py).</p>",
                  _img(speed_png), _table(pd.read_csv(speed_csv))]
    if convergence:
        parts += ["<h2>Mesh convergence of the references</h2>"]
        for c in convergence:
            parts += [f"<h3>Mesh series <code>{html.escape(c['name'])}</code></h3>", _table(pd.read_csv(c["table"]))]
            if c["name"] not in shown:  # no comparison draws it
                parts += [_img(c["figure"])]
            parts += [gci_section(pd.read_csv(c["gci"]))]
    if throughput_csv:
        parts += ["<h2>SPH throughput (benchmark files)</h2>",
                  '<p class="note">Particle-steps per second measured by the benchmark scripts and committed under '
                  "<code>benchmarks/results/</code> (the device named in each row; GPU rows come from the lent "
                  "H100/H200 machine, CPU rows from a shared 2-core box), not by this campaign's runs.</p>",
                  _img(throughput_png), _table(pd.read_csv(throughput_csv))]
    if openfoam_cost_csv:
        parts += [openfoam_cost_section(pd.read_csv(openfoam_cost_csv))]

    with outputs.replacing(out) as tmp:
        tmp.write_text(f"<!doctype html><html><head><meta charset='utf-8'><title>Sloshing validation: {html.escape(campaign_name)}</title>"
                       f"<style>{CSS}</style></head><body>{''.join(parts)}</body></html>")
    return Path(out)

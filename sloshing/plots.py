"""Figures for the validation report (matplotlib, Agg backend, PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from sloshing import outputs  # noqa: E402
from sloshing.scene import Scene  # noqa: E402

def _style(solver: str) -> dict:
    """Dashed lines for SPH, solid for the mesh-based reference."""
    return dict(ls="--") if "sph" in solver.lower() else dict(ls="-")


def _save(fig, path: str | Path) -> Path:
    """PNG written atomically through ``sloshing.outputs.replacing`` (a bad target refused first)."""
    try:
        with outputs.replacing(path) as tmp:
            fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    finally:
        plt.close(fig)
    return Path(path)


def _note_figure(path: str | Path, text: str, figsize=(6, 2)) -> Path:
    """A figure that only says why there is nothing to draw (a rule's output must exist all the same)."""
    fig, ax = plt.subplots(figsize=figsize)
    ax.text(0.5, 0.5, text, ha="center", transform=ax.transAxes)
    ax.set_axis_off()
    return _save(fig, path)


def section(scene: Scene, path: str | Path) -> Path:
    """The tank section with the calm fill, the gauges (and their inward normals), the roll axis."""
    poly = scene.section_polygon()
    water = scene.fluid_polygon()
    fig, ax = plt.subplots(figsize=(5.2, 4.2))
    ax.fill(water[:, 0], water[:, 1], color="#9ecae1", label=f"water, d = {scene.fill_depth_m * 1e3:.1f} mm")
    closed = np.vstack([poly, poly[:1]])
    ax.plot(closed[:, 0], closed[:, 1], "k-", lw=2)
    for g in scene.gauges:
        if g.interior:   # a point in the water: no wall normal to draw
            ax.plot(g.x_m, g.z_m, "s", color="#d62728", ms=4, mfc="none")
            continue
        n = scene.gauge_normal(g.name)
        ax.plot(g.x_m, g.z_m, "o", color="#d62728", ms=7)
        ax.annotate("", xy=(g.x_m + 0.02 * n[0], g.z_m + 0.02 * n[1]), xytext=(g.x_m, g.z_m), arrowprops=dict(arrowstyle="->", color="#d62728"))
        ax.text(g.x_m + 0.03 * n[0] - 0.012, g.z_m + 0.03 * n[1], g.name, color="#d62728", fontsize=10, ha="right")
    if scene.motion.kind == "roll":
        ax.plot(0, scene.roll_axis_z_m, "kx", ms=9, label=f"roll axis, z = {scene.roll_axis_z_m:.3f} m")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), direction of motion")
    ax.set_ylabel("z (m)")
    m = scene.motion
    what = {"sway": f"sway {m.frequency_hz} Hz, {m.amplitude * 1e3:.2f} mm", "heave": f"heave {m.frequency_hz} Hz, {m.amplitude * 1e3:.2f} mm",
            "roll": f"roll {m.frequency_hz} Hz, {m.amplitude:.2f} deg", "rest": "at rest", "table": "motion table"}[m.kind]
    ax.set_title(f"{scene.name}\n{what}; f1 = {scene.natural_frequency():.3f} Hz", fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), fontsize=8, ncol=2, frameon=False)
    ax.margins(y=0.15)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def pressure_overlay(datasets: dict[str, xr.Dataset], path: str | Path, window_s: tuple[float, float] | None = None,
                     reference: str | None = None, xlim_s: tuple[float, float] | None = None,
                     probes: list[str] | None = None) -> Path:
    """Hydrodynamic pressure histories of several runs, one panel per probe (``probes``: only these); below them
    the wave-probe elevation ``elevation_m`` (mm, NaN gaps: dry or full line), one panel per wave probe, for the
    runs whose files carry it (``sloshing.probes`` contract version 3). ``xlim_s``: the time axis' span (s); only
    the samples inside it are drawn, so that the value axes scale to what is shown (an impact spike outside the
    span would otherwise flatten the panels)."""
    if xlim_s is not None:
        datasets = {n: ds.sel(time=slice(*xlim_s)) for n, ds in datasets.items()}
    first = next(iter(datasets.values()))
    if probes is None:
        probes = list(first["probe"].values)
    else:
        for n, ds in datasets.items():      # every file: a curve left out of a panel without a word misleads
            missing = [pr for pr in probes if pr not in ds["probe"].values]
            if missing:
                raise ValueError(f"no probe {', '.join(missing)} in {n} (it has {', '.join(map(str, ds['probe'].values))})")
    waves = list(dict.fromkeys(str(w) for ds in datasets.values() if "elevation_m" in ds.data_vars
                               for w in ds["wave_probe"].values))
    rows = [("p", pr) for pr in probes] + [("eta", w) for w in waves]
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.3 * len(rows)), sharex=True, squeeze=False)
    for name, ds in datasets.items():
        a = ds.attrs
        label = f"{name} ({a['solver']} {a['dim']}D, {float(a['resolution_m']) * 1e3:.1f} mm)"
        style = dict(color="k", lw=1.4, ls="-") if name == reference else dict(lw=0.9, **_style(a["solver"]))
        for ax, (kind, pr) in zip(axes[:, 0], rows):
            if kind == "p" and pr in ds["probe"].values:
                ax.plot(ds["time"].values, ds["pressure"].sel(probe=pr).values, label=label, **style)
            elif kind == "eta" and "elevation_m" in ds.data_vars and pr in ds["wave_probe"].values:
                ax.plot(ds["time"].values, 1e3 * ds["elevation_m"].sel(wave_probe=pr).values, label=label, **style)
    for ax, (kind, pr) in zip(axes[:, 0], rows):
        if kind == "p":
            ax.set_ylabel(f"{pr} (Pa)")
        else:
            x = next(float(ds["wave_x_m"].sel(wave_probe=pr)) for ds in datasets.values()
                     if "elevation_m" in ds.data_vars and pr in ds["wave_probe"].values)
            ax.set_ylabel(f"{pr} elevation (mm)\nx = {x * 1e3:+.0f} mm")
        ax.grid(alpha=0.3)
        if window_s is not None:
            ax.axvspan(*window_s, color="#ffe082", alpha=0.25, lw=0)
        if xlim_s is not None:
            ax.set_xlim(*xlim_s)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=7, loc="upper left", ncol=2)
    axes[0, 0].set_title("hydrodynamic pressure (total minus calm-tank pressure)"
                         + ("; free-surface elevation on the tank-frame verticals" if waves else "")
                         + "; shaded: metric window", fontsize=9)
    return _save(fig, path)


def speed_vs_error(table: pd.DataFrame, path: str | Path, probes=None) -> Path:
    """Wall time against error to the reference: one row of panels per comparison, one panel per
    (gauge, error), log-log.

    ``table``: :func:`sloshing.speed_error.table` (RMSE and |mean-peak error|, the reference's
    GCI_fine band on the mean-peak panels, Pareto flags, the reference's own cost as a dotted
    line); the older ``campaign.speed_vs_error`` table (candidates, RMSE only) draws its RMSE
    panels. Marker: square SPH, circle interFoam, hollow for a run of a batch (``batch_runs`` > 1: the batch's
    wall time, not the run's own; not on the front); colour: GPU red, CPU blue; ringed and joined
    by a step line: the Pareto front (``sloshing.speed_error.pareto_front``). ``probes``: the
    gauges (default: those in the table, sorted).
    """
    from sloshing import speed_error

    t = table.copy()
    if "role" not in t:
        t["role"] = "candidate"
    if "device_kind" not in t and "device" in t:
        t["device_kind"] = t["device"].map(speed_error.device_kind)
    errors = [e for e in speed_error.ERRORS if e in t.columns]
    gauges = list(probes) if probes is not None else sorted(t["probe"].unique()) if len(t) else []
    comps = list(dict.fromkeys(t["comparison"])) if "comparison" in t and len(t) else []
    comps = [c for c in comps if (t[(t["comparison"] == c)]["role"] == "candidate").any()]   # no empty rows
    if not comps or not gauges or not errors:
        return _note_figure(path, "no candidate runs in this campaign", figsize=(6, 3))
    ncol = len(gauges) * len(errors)
    fig, axes = plt.subplots(len(comps), ncol, figsize=(3.6 * ncol, 3.1 * len(comps)), squeeze=False)
    colour = {"GPU": "C3", "CPU": "C0"}
    for i, comp in enumerate(comps):
        for j, (gauge, err) in enumerate([(g, e) for g in gauges for e in errors]):
            ax = axes[i, j]
            g = t[(t["comparison"] == comp) & (t["probe"] == gauge)]
            cand = g[(g["role"] == "candidate") & np.isfinite(g[err]) & (g["wall_time_s"] > 0)]
            shared = speed_error.shared_wall_time(cand)           # the batch's wall time: hollow
            for k, r in cand.iterrows():
                sph = "sph" in str(r.get("engine", r.get("solver", ""))).lower()
                c = colour.get(r.get("device_kind", "CPU"), "C7")
                ax.scatter(r["wall_time_s"], r[err], marker="s" if sph else "o", s=36, zorder=3,
                           facecolors="none" if shared[k] else c, edgecolors=c, lw=1.2)
                label = str(r["run"]).removeprefix(f"{comp}-")
                ax.annotate(label, (r["wall_time_s"], r[err]), fontsize=6, xytext=(3, 3), textcoords="offset points")
            flag = f"pareto_{err}"
            on = cand[cand[flag]] if flag in cand else cand.iloc[speed_error.pareto_front(
                cand["wall_time_s"], cand[err]).nonzero()[0]]
            on = on.sort_values("wall_time_s")
            if len(on):
                ax.scatter(on["wall_time_s"], on[err], s=130, facecolors="none", edgecolors="k", lw=1.0, zorder=4)
                ax.plot(on["wall_time_s"], on[err], color="k", lw=0.8, drawstyle="steps-post", zorder=2)
            ref = g[g["role"] == "reference"]
            if len(ref) and ref["wall_time_s"].iloc[0] > 0:
                ax.axvline(ref["wall_time_s"].iloc[0], color="0.4", ls=":", lw=1)
                ax.annotate(f"reference {ref['run'].iloc[0]}", (ref["wall_time_s"].iloc[0], 0.02),
                            xycoords=("data", "axes fraction"), fontsize=6, rotation=90, va="bottom", ha="right", color="0.3")
            band = np.nan
            ucol = "ref_mean_peak_u_pa" if "ref_mean_peak_u_pa" in g else "ref_mean_peak_gci_pa"
            if err == "mean_peak_abs_error_pa" and ucol in g and g[ucol].notna().any():
                band = float(g[ucol].dropna().iloc[0])
            positive = len(cand) and (cand[err] > 0).all()
            if len(cand):
                ax.set_xscale("log")
                axs = [ax.xaxis, ax.yaxis] if positive else [ax.xaxis]
                if positive:
                    ax.set_yscale("log")
                for a in axs:  # ticks at 1, 2, 5 x 10^k, plain numbers
                    a.set_major_locator(mticker.LogLocator(subs=(1.0, 2.0, 5.0)))
                    a.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))
                    a.set_minor_formatter(mticker.NullFormatter())
            if np.isfinite(band) and band > 0:
                lo = ax.get_ylim()[0] if positive else 0.0
                ax.axhspan(min(lo, band), band, color="0.85", zorder=0, label="reference U (GCI$_{fine}$ or half-range)")
                ax.axhline(band, color="0.5", lw=0.8)
            ax.set_title(f"{comp}: {gauge}", fontsize=9)
            ax.set_xlabel("wall time (s)", fontsize=8)
            ax.set_ylabel(f"{speed_error.ERRORS[err]} at {gauge}", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3, which="both")
            if not len(cand):
                ax.text(0.5, 0.5, "no candidates", ha="center", transform=ax.transAxes, fontsize=8)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], marker="s", ls="", color="C3", label="SPH, GPU"),
               Line2D([], [], marker="s", ls="", color="C0", label="SPH, CPU"),
               Line2D([], [], marker="o", ls="", color="C0", label="interFoam, CPU"),
               Line2D([], [], marker="s", ls="", mfc="none", mec="C3", label="in a batch (its wall time, shared; off the front)"),
               Line2D([], [], marker="o", ls="", mfc="none", mec="k", ms=10, label="Pareto front"),
               Line2D([], [], ls=":", color="0.4", label="reference's wall time"),
               Patch(color="0.85", label="reference's mesh uncertainty (U: GCI_fine or the oscillation half-range, mean peak)")]
    fig.legend(handles=handles, loc="lower center", ncol=7, fontsize=7, bbox_to_anchor=(0.5, -0.01))
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return _save(fig, path)


_QUANTITY_STYLE = {"mean": dict(color="C0", marker="s", label="mean"),
                   "mean_peak": dict(color="C1", marker="o", label="mean peak")}


def mesh_convergence(table: pd.DataFrame, path: str | Path, gci: pd.DataFrame | None = None,
                     metrics: pd.DataFrame | None = None) -> Path:
    """Mean (top row) and mean peak (bottom row) against grid size, one column per gauge.

    ``gci``: :func:`sloshing.campaign.mesh_convergence_gci`'s table (grid sizes h: Celik's
    representative sizes from the cell counts): the three values, the finest mesh's error bar
    [phi1 - GCI, phi1 + GCI] (bar at h1, band shaded across the panel), the
    Richardson-extrapolated value at h = 0 (open marker); where no GCI exists the panel's title
    says why. ``metrics``: the served comparison's table; its candidates outside the series are
    drawn as stars at their own resolution (SPH: particle spacing dp). Without ``gci``: the
    per-mesh ``table`` (one gauge) only.
    """
    if gci is None or not len(gci):
        gci = pd.DataFrame({"probe": table["probe"].iloc[:1].repeat(2).values, "quantity": list(_QUANTITY_STYLE),
                            "status": "no GCI table", "gci_fine_pa": np.nan, "phi_ext_pa": np.nan, "p": np.nan})
        for k, (_, r) in enumerate(table.iloc[:3].iterrows(), start=1):
            gci[f"h{k}_m"] = r["resolution_m"]
            gci[f"phi{k}_pa"] = [r["mean_pa"], r["mean_peak_pa"]]
    probes = list(dict.fromkeys(gci["probe"]))
    fig, axes = plt.subplots(2, len(probes), figsize=(3.9 * len(probes), 6.4), squeeze=False)
    series = set(gci[[c for c in ("run1", "run2", "run3") if c in gci.columns]].values.ravel())
    cands = (metrics[(metrics["role"] == "candidate") & ~metrics["run"].isin(series)]
             if metrics is not None and len(metrics) else None)
    for j, probe in enumerate(probes):
        for i, (q, st) in enumerate(_QUANTITY_STYLE.items()):
            ax = axes[i, j]
            g = gci[(gci["probe"] == probe) & (gci["quantity"] == q)]
            title = f"{probe} {st['label']}"
            if len(g) and all(f"phi{k}_pa" in g.columns for k in (1, 2, 3)) and np.isfinite(g["phi1_pa"].iloc[0]):
                r = g.iloc[0]
                h = np.array([r["h1_m"], r["h2_m"], r["h3_m"]], dtype=float) * 1e3
                phi = np.array([r["phi1_pa"], r["phi2_pa"], r["phi3_pa"]], dtype=float)
                ax.plot(h, phi, ls="-", lw=1, ms=5, color=st["color"], marker=st["marker"], label="interFoam meshes")
                if np.isfinite(r["gci_fine_pa"]):
                    ax.axhspan(phi[0] - r["gci_fine_pa"], phi[0] + r["gci_fine_pa"], color=st["color"], alpha=0.12, lw=0)
                    ax.errorbar([h[0]], [phi[0]], yerr=[r["gci_fine_pa"]], color=st["color"], capsize=5, lw=2, zorder=5,
                                label="finest ± GCI_fine")
                    if np.isfinite(r["phi_ext_pa"]):
                        ax.plot([0.0], [r["phi_ext_pa"]], ls="none", marker=st["marker"], mfc="none", color=st["color"],
                                ms=7, label="Richardson, h = 0")
                    title += f": ± {r['gci_fine_pa']:.3g} Pa (p = {r['p']:.2f})"
                elif np.isfinite(r.get("u_pa", np.nan)):  # oscillatory: half the range (Stern et al. 2001)
                    u = float(r["u_pa"])
                    ax.axhspan(phi[0] - u, phi[0] + u, color=st["color"], alpha=0.07, lw=0, hatch="//")
                    ax.errorbar([h[0]], [phi[0]], yerr=[u], color=st["color"], capsize=5, lw=2, ls="none", zorder=5,
                                label="finest ± U (oscillation half-range)")
                    title += f": {r['status']}, ± {u:.3g} Pa (half-range)"
                else:
                    title += f": {r['status']}" + ("" if r["status"] == "no GCI table" else ", no GCI")
            else:
                title += ": no values"
            if cands is not None:
                for _, cr in cands[cands["probe"] == probe].iterrows():
                    v = cr.get(f"{q}_pa", np.nan)
                    if np.isfinite(v):
                        ax.plot([cr["resolution_m"] * 1e3], [v], ls="none", marker="*", ms=11, color=st["color"],
                                mec="k", mew=0.6)
                        ax.annotate(str(cr["run"]), (cr["resolution_m"] * 1e3, v), fontsize=7, xytext=(5, 2),
                                    textcoords="offset points")
            ax.set_xlim(left=-0.4)
            ax.set_title(title, fontsize=8.5)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel(f"{st['label']} pressure (Pa)")
            if i == 1:
                ax.set_xlabel("h (mm): mesh, or candidate's dp (*)", fontsize=8)
    axes[0, 0].legend(fontsize=7, loc="best")
    w = (f"; window {gci['window_start_s'].iloc[0]:g}-{gci['window_end_s'].iloc[0]:g} s"
         if "window_start_s" in gci.columns else "")
    fig.suptitle("interFoam mesh convergence: bar and band = finest mesh ± GCI_fine (Celik et al. 2008, Fs = 1.25), hatched: ± half the range (oscillatory, Stern et al. 2001)"
                 f"{w}", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def throughput(table: pd.DataFrame, path: str | Path, target_3d: float = 3.5e8, target_3d_min_particles: int = 5_000_000) -> Path:
    """Particle-steps/s against particle count (log-log), one series per (device, dim) of our runs, the best variant
    at each count; published figures of other codes (``published`` rows, sloshing.throughput) as labelled stars;
    issue #15's 3D target (>= 3.5e8 particle-steps/s at >= 5 M particles on one H100) as a dotted line."""
    fig, ax = plt.subplots(figsize=(6.8, 4.4))
    published = table["published"].astype(bool) if "published" in table else pd.Series(False, index=table.index)
    ours, theirs = table[~published], table[published]
    for (device, dim), g in ours.groupby(["device", "dim"]):
        g = g.groupby("particles", as_index=False)["particle_steps_per_s"].max()    # best variant (lanes) per size
        ax.plot(g["particles"], g["particle_steps_per_s"], marker="o" if dim == 2 else "s", ls="-" if dim == 2 else "--",
                label=f"{device}, {dim}D")
    for k, (_, r) in enumerate(theirs.iterrows()):
        ax.plot([r["particles"]], [r["particle_steps_per_s"]], marker="*", ms=11, ls="", color=f"C{6 + k % 4}",
                label=f"{r['code']} ({r['device']}, {int(r['dim'])}D; published, {r['source']})")
    if len(table):
        xmax = max(float(table["particles"].max()) * 1.5, target_3d_min_particles * 3)
        ax.hlines(target_3d, target_3d_min_particles, xmax, colors="k", linestyles=":", label="3D target (H100, #15)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(fontsize=6)
    else:
        ax.text(0.5, 0.5, "no benchmark results", ha="center", transform=ax.transAxes)
    ax.set_xlabel("particles (fluid + boundary)")
    ax.set_ylabel("particle-steps / s")
    ax.set_title("SPH throughput by device (published: other codes' own figures)", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def off_scale_limit(offsets: np.ndarray, factor: float = 10.0) -> float | None:
    """Half-width of a panel's value axis that keeps every run readable, or None when all fit: ``factor`` times the
    median |offset| of the runs from the panel's reference (the runs beyond it are drawn clipped at it, their
    values written beside them)."""
    a = np.abs(np.asarray(offsets, float))
    a = a[np.isfinite(a)]
    if a.size < 3:
        return None
    m = float(np.median(a))
    return factor * m if m > 0 and a.max() > factor * m else None


def factor_effects(table: pd.DataFrame, path: str | Path) -> Path:
    """One factor at a time (:func:`sloshing.factors.table`): per run, a bar of its mean-peak error
    (% of the reference), its mean error (Pa), its lag (ms) and its wet fraction at the gauge (and, for SPH runs, the
    kinematic viscosity its artificial viscosity amounts to, log scale), the base's value as a dashed
    line and the reference's wet fraction (by pressure; by the VOF fraction dotted) on the third panel.
    Labels: what each run changes from the base, and its work (particle-steps) relative to the base's. A bar more
    than ten times the panel's median offset is drawn clipped at that limit with its value written on it
    (:func:`off_scale_limit`), so that the other runs stay readable."""
    t = table.reset_index(drop=True)
    labels = [f"{c}  (×{r:.2g})" for c, r in zip(t["change"], t["work_ratio"])]
    y = np.arange(len(t))[::-1]
    nu = t["artificial_viscosity_m2_s"].to_numpy(float) if "artificial_viscosity_m2_s" in t else np.full(len(t), np.nan)
    with_nu = bool(np.isfinite(nu).any() and (nu[np.isfinite(nu)] > 0).any())
    fig, axes = plt.subplots(1, 4 + with_nu, figsize=(15 + 3.2 * with_nu, 0.42 * len(t) + 1.6), sharey=True)
    panels = [("mean_peak_rel_error", 100.0, "mean-peak error (% of reference)"),
              ("mean_error_pa", 1.0, "mean error (Pa)"),
              ("lag_s", 1e3, "lag (ms, + = late)"),
              ("wet_fraction", 100.0, "wet fraction (% of window)")]
    for ax, (col, scale, title) in zip(axes, panels):
        v = t[col].to_numpy(float) * scale
        ref = t["reference_wet_fraction"].iloc[0] * scale if col == "wet_fraction" else 0.0
        off = np.abs(v - ref)
        # grey: the base, and runs as close as the base (within 1e-9); green: closer; red: further
        colours = ["0.45" if i == 0 or abs(off[i] - off[0]) <= 1e-9 * max(1.0, off[0]) else
                   ("C2" if off[i] < off[0] else "C3") for i in range(len(t))]
        if col == "wet_fraction":
            ax.axvline(ref, color="k", lw=1.2, label="reference (pressure)")
            ra = t["reference_alpha_wet_fraction"].iloc[0] * scale
            if np.isfinite(ra):
                ax.axvline(ra, color="k", lw=1.0, ls=":", label="reference (VOF alpha ≥ 0.5)")
            ax.legend(fontsize=7, loc="lower right")
        shown = np.nan_to_num(v)
        cap = off_scale_limit(shown - ref)
        if cap is not None:                  # one wild run (e.g. a spike-ridden mean peak) would flatten the rest
            lo, hi = ref - cap, ref + cap
            for k in np.flatnonzero(np.abs(shown - ref) > cap):
                end = hi if shown[k] > ref else lo
                ax.annotate(f"{shown[k]:.3g} ▸" if shown[k] > ref else f"◂ {shown[k]:.3g}", (end, y[k]),
                            ha="right" if shown[k] > ref else "left", va="center", fontsize=7, color="w",
                            fontweight="bold")
            shown = np.clip(shown, lo, hi)
        ax.barh(y, shown, color=colours, height=0.6)
        ax.axvline(v[0], color="0.45", ls="--", lw=0.8)
        ax.axvline(0, color="k", lw=0.6)
        ax.set_title(title, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    if with_nu:                              # what alpha, c0 and h add up to (sloshing.factors.artificial_viscosity_m2_s)
        ax = axes[4]
        ax.barh(y, np.where(np.isfinite(nu), nu, 0.0), color="0.55", height=0.6)
        ax.set_xscale("log")
        ax.axvline(1e-6, color="C0", lw=1.0, ls=":", label="water, 1e-6")
        ax.set_title("artificial viscosity αhc₀/(2(d+2)) (m²/s)", fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3, which="both")
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_yticks(y, labels, fontsize=7)
    g = t["probe"].iloc[0]
    fig.suptitle(f"{t['comparison'].iloc[0]}: one change at a time from the base at {g} (green: closer to the "
                 "reference than the base, red: further; ×: particle-steps / base's)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def viscosity_effects(table: pd.DataFrame, path: str | Path, empty_ok: bool = False) -> Path:
    """Error at the gauge against the kinematic viscosity that each SPH run's artificial viscosity amounts to
    (``artificial_viscosity_m2_s`` of :func:`sloshing.factors.table`; log scale): the gauge's lag, the wave
    probes' elevation lags and the mean-peak error, one point per run, labelled with its change from the base.
    Runs whose change is not to alpha, c0 or dp (gauge offset, walls, air, delta-SPH form) are hollow: they
    share the base's viscosity and show what else moves the error. A point beyond three times a panel's median
    offset from zero is drawn at that limit with its value (:func:`off_scale_limit`). A table without an SPH
    run raises ValueError, or with ``empty_ok`` draws a panel that says so (the workflow's rule, whatever the
    base's engine)."""
    nu_col = table["artificial_viscosity_m2_s"] if "artificial_viscosity_m2_s" in table else pd.Series(np.nan, index=table.index)
    t = table[np.isfinite(nu_col.astype(float))].reset_index(drop=True)
    if t.empty:
        if not empty_ok:
            raise ValueError("no run of the table has an artificial viscosity (SPH runs' probe attributes)")
        return _note_figure(path, "no SPH run in this comparison: no artificial viscosity to draw")
    waves = [c for c in t.columns if c.startswith("elevation_lag_") and c.endswith("_s") and t[c].notna().any()]
    panels = ([("lag_s", 1e3, f"{t['probe'].iloc[0]} lag (ms, + = late)")]
              + [(c, 1e3, f"{c.removeprefix('elevation_lag_').removesuffix('_s')} elevation lag (ms)") for c in waves]
              + [("mean_peak_rel_error", 100.0, f"{t['probe'].iloc[0]} mean-peak error (% of reference)")])
    viscous = ("coefsound", "visc_alpha", "dp ")
    own = [c == "(base)" or all(part.strip().startswith(viscous) for part in str(c).split(","))
           for c in t["change"]]
    nu = t["artificial_viscosity_m2_s"].to_numpy(float)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.4 * len(panels), 3.8), squeeze=False)
    for ax, (col, scale, title) in zip(axes[0], panels):
        v = t[col].to_numpy(float) * scale
        cap = off_scale_limit(v, factor=3.0)
        shown = np.clip(v, -cap, cap) if cap is not None else v
        for k in range(len(t)):
            if not np.isfinite(v[k]):
                continue
            c = "C3" if own[k] else "0.4"
            ax.scatter(nu[k], shown[k], s=40, zorder=3, facecolors=c if own[k] else "none", edgecolors=c)
            txt = "base" if t["change"].iloc[k] == "(base)" else str(t["change"].iloc[k])
            if cap is not None and abs(v[k]) > cap:
                txt += f" ({v[k]:.3g}, off scale)"
            ax.annotate(txt, (nu[k], shown[k]), fontsize=6, xytext=(4, 2), textcoords="offset points")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xscale("log")
        ax.set_xlabel("artificial viscosity αhc₀/(2(d+2)) (m²/s)", fontsize=8)
        ax.set_title(title, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"{t['comparison'].iloc[0]}: error against the artificial viscosity (filled: runs that change α, c₀ "
                 "or dp; hollow: other changes, at the base's viscosity)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def column_pressure(table: pd.DataFrame, path: str | Path, reference: str | None = None) -> Path:
    """The gauge's total pressure per hydrostatic pressure of the water column above it at the nearest wave probe,
    against that column (``sloshing.campaign.column_table``: one line per run, each bin at its middle; left), and
    the share of the window the column spends in each bin (right). ``reference``: the run drawn in black. A table
    without rows (no run with wave probes) gives a panel that says so."""
    if table.empty:
        return _note_figure(path, "no run of this comparison has wave probes: no column to read the gauge against")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    runs = list(dict.fromkeys(table["run"]))
    cmap = plt.get_cmap("tab20")
    for k, run in enumerate(runs):
        t = table[table["run"] == run]
        mid = 0.5e3 * (t["column_lo_m"].to_numpy(float) + t["column_hi_m"].to_numpy(float))
        solver = str(t["solver"].iloc[0])
        style = (dict(color="k", lw=2.0, ls="-") if run == reference
                 else dict(color=cmap(k % 20), lw=1.0, **_style(solver)))
        label = f"{run} ({solver}, {1e3 * float(t['resolution_m'].iloc[0]):.1f} mm)"
        axes[0].plot(mid, t["ratio"].to_numpy(float), marker="o", ms=3, label=label, **style)
        axes[1].plot(mid, t["share"].to_numpy(float), marker="o", ms=3, **style)
    t0 = table.iloc[0]
    axes[0].axhline(1.0, color="0.5", lw=0.7)
    axes[0].set_ylabel(f"{t0['probe']} total pressure / ρg·column")
    axes[1].set_ylabel("share of the window")
    for ax in axes:
        ax.set_xlabel(f"water column above {t0['probe']} at {t0['wave_probe']} (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle(f"{t0['comparison']}: what {t0['probe']} reads per water column, {t0['t_start_s']:g}–"
                 f"{t0['t_end_s']:g} s (same shares, lower ratio: a lower pressure under the same column)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def wall_profile(table: pd.DataFrame, path: str | Path, reference: str | None = None) -> Path:
    """A gauge and the interior points at its height against the distance from the wall where each solver samples
    them (``sloshing.campaign.wall_profile_table``): mean peak (left) and the reading per water column relative to
    the reference's at the same point (right), one line per run; points that never read wet are left out and
    listed. ``reference``: the run drawn in black. An empty table gives a figure that says so."""
    if table.empty:
        return _note_figure(path, "the comparison's scene has no interior gauges at the gauge's height")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    cmap = plt.get_cmap("tab10")
    dry = []
    for k, run in enumerate(dict.fromkeys(table["run"])):
        t = table[table["run"] == run].sort_values("distance_m")
        dry += [f"{run} {p}" for p in t.loc[t["dry"], "probe"]]
        t = t[~t["dry"]]
        solver = str(t["solver"].iloc[0]) if len(t) else ""
        style = (dict(color="k", lw=2.0, ls="-") if run == reference
                 else dict(color=cmap(k % 10), lw=1.2, **_style(solver)))
        label = f"{run} ({solver}, {1e3 * float(table.loc[table['run'] == run, 'resolution_m'].iloc[0]):.1f} mm)"
        d_mm = 1e3 * t["distance_m"].to_numpy(float)
        axes[0].plot(d_mm, t["mean_peak_pa"].to_numpy(float), marker="o", ms=4, label=label, **style)
        ratio = np.ones(len(t)) if run == reference else t["column_pressure_vs_reference"].to_numpy(float)
        axes[1].plot(d_mm, ratio, marker="o", ms=4, **style)
    t0 = table.iloc[0]
    axes[0].set_ylabel("mean peak (Pa)")
    axes[1].set_ylabel("reading per water column / reference's at the point")
    axes[1].axhline(1.0, color="0.5", lw=0.7)
    for ax in axes:
        ax.set_xlabel(f"distance from {table['probe'].iloc[0]}'s wall where the pressure is sampled (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    note = f"; never wet: {', '.join(dry)}" if dry else ""
    fig.suptitle(f"{t0['comparison']}: {table['probe'].iloc[0]} and the points in the water at its height{note}",
                 fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def cycle_peaks(table: pd.DataFrame, path: str | Path, reference: str | None = None) -> Path:
    """Each cycle's maximum pressure at one gauge (``sloshing.campaign.cycle_peak_table``), one line per run, with
    each run's mean (the paper's mean peak, dashed) and median (dotted) drawn across: a mean pulled away from the
    median by a few cycles is a few spikes, not the impacts. ``reference``: the run drawn in black."""
    fig, ax = plt.subplots(figsize=(8, 4))
    cmap = plt.get_cmap("tab10")
    for k, run in enumerate(dict.fromkeys(table["run"])):
        t = table[table["run"] == run]
        solver = str(t["solver"].iloc[0])
        style = dict(color="k", lw=2.0, ls="-") if run == reference else dict(color=cmap(k % 10), lw=1.2, **_style(solver))
        pk = t["peak_pa"].to_numpy(float)
        ax.plot(t["cycle_start_s"].to_numpy(float), pk, marker="o", ms=4, **style,
                label=f"{run} ({solver}, {1e3 * float(t['resolution_m'].iloc[0]):.1f} mm): "
                      f"mean {np.mean(pk):.0f}, median {np.median(pk):.0f} Pa")
        ax.axhline(np.mean(pk), color=style["color"], lw=0.8, ls="--")
        ax.axhline(np.median(pk), color=style["color"], lw=0.8, ls=":")
    ax.set_xlabel("cycle start (s)")
    ax.set_ylabel(f"peak pressure per cycle at {table['probe'].iloc[0]} (Pa)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def spectra(spec: dict, table: pd.DataFrame, path: str | Path, reference: str | None = None) -> Path:
    """Amplitude spectra of one gauge (``sloshing.campaign.spectrum_table``), one line per run on a log scale, the
    table's band shaded and each run's largest peak in it marked. ``reference``: the run drawn in black."""
    fig, ax = plt.subplots(figsize=(8, 4))
    cmap = plt.get_cmap("tab10")
    rows = table.set_index("run")
    for k, (run, (f, a)) in enumerate(spec.items()):
        r = rows.loc[run]
        style = dict(color="k", lw=1.4) if run == reference else dict(color=cmap(k % 10), lw=0.9)
        c0 = "" if np.isnan(r["sound_speed_m_s"]) else f", c0 {r['sound_speed_m_s']:.1f} m/s"
        ax.semilogy(f[1:], np.maximum(a[1:], 1e-6), **style,
                    label=f"{run}{c0}: peak {r['peak_frequency_hz']:.0f} Hz, band RMS {r['band_rms_pa']:.1f} Pa")
        ax.plot([r["peak_frequency_hz"]], [max(r["peak_amplitude_pa"], 1e-6)], "v", color=style["color"], ms=6)
    b = table.iloc[0]
    ax.axvspan(b["band_lo_hz"], b["band_hi_hz"], color="0.9", zorder=0)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"amplitude at {b['probe']} (Pa), {b['t_start_s']:g}-{b['t_end_s']:g} s")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


WATER_COLOUR, AIR_COLOUR = "#2b6cb0", "#e05a47"   # blue water, red air, as the paper's Fig. 11


def free_surface_snapshots(datasets: dict[str, xr.Dataset], scene: Scene, path: str | Path,
                           reference: str | None = None) -> Path:
    """The free surface at the scene's snapshot instants (probe contract 4, ``snapshot_*``): one row per run that
    carries snapshots (the reference first), one column per requested instant, in the tank frame. Particles
    (SPH) are dots coloured by phase; cells (interFoam) are coloured by alpha.water, with its 0.5 contour."""
    from matplotlib.colors import LinearSegmentedColormap
    from matplotlib.tri import Triangulation

    from sloshing import probes as _probes

    order = ([reference] if reference in datasets else []) + [n for n in datasets if n != reference]
    rows = [(n, datasets[n], _probes.snapshots(datasets[n])) for n in order]
    rows = [r for r in rows if r[2]]
    if not rows:
        raise ValueError("no run of this comparison carries free-surface snapshots (probe contract 4)")
    instants = sorted({sh.request_s for _, _, shots in rows for sh in shots})
    poly = np.vstack([scene.section_polygon(), scene.section_polygon()[:1]])
    width, height = np.ptp(poly[:, 0]), np.ptp(poly[:, 1])
    pw = 3.4
    ph = pw * height / width + 0.35
    fig, axes = plt.subplots(len(rows), len(instants), figsize=(pw * len(instants), ph * len(rows)), squeeze=False)
    cmap = LinearSegmentedColormap.from_list("air_water", [AIR_COLOUR, "#f7f7f7", WATER_COLOUR])
    pts_per_m = 72.0 * pw * 0.92 / width
    for r, (name, ds, shots) in enumerate(rows):
        by_request = {sh.request_s: sh for sh in shots}
        spacing = float(ds.attrs.get("snapshot_spacing_m", 0.005))
        cells = ds.attrs.get("snapshot_points") == "cells"
        label = f"{name} ({ds.attrs.get('solver', '?')}, {1e3 * float(ds.attrs.get('resolution_m', 0)):g} mm, " \
                f"{int(ds.attrs.get('phases', 1))} phase{'s' if int(ds.attrs.get('phases', 1)) > 1 else ''})"
        for c, t_req in enumerate(instants):
            ax = axes[r, c]
            ax.plot(poly[:, 0], poly[:, 1], color="0.2", lw=1.0)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            for side in ax.spines.values():
                side.set_visible(False)
            sh = by_request.get(t_req)
            if sh is None:
                ax.text(0.5, 0.5, "not reached", transform=ax.transAxes, ha="center", va="center", color="0.4")
            elif cells and len(sh.x_m) >= 3:
                # alpha interpolated between cell centres (a Delaunay triangulation: no gaps where the hybrid
                # mesh's cells differ in size, as squares of the nominal cell size leave)
                tri = Triangulation(sh.x_m, sh.z_m)
                ax.tripcolor(tri, sh.alpha, cmap=cmap, vmin=0, vmax=1, shading="gouraud", rasterized=True)
                ax.tricontour(tri, sh.alpha, levels=[0.5], colors="k", linewidths=0.8)
            elif cells:
                ax.scatter(sh.x_m, sh.z_m, c=sh.alpha, cmap=cmap, vmin=0, vmax=1, marker="s", lw=0,
                           s=(spacing * pts_per_m) ** 2)
            else:
                water = sh.alpha >= 0.5
                size = max((0.9 * spacing * pts_per_m) ** 2, 0.5)
                ax.scatter(sh.x_m[~water], sh.z_m[~water], s=size, color=AIR_COLOUR, lw=0)
                ax.scatter(sh.x_m[water], sh.z_m[water], s=size, color=WATER_COLOUR, lw=0)
            when = f"t = {sh.time_s:.3f} s" if sh is not None else f"t = {t_req:.3f} s"
            ax.set_title(f"{label}\n{when}" if c == 0 else when, fontsize=8, loc="left")
    fig.suptitle(f"{scene.name}: free surface in the tank frame (blue water, red air; cells: alpha.water, "
                 "black line alpha = 0.5)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)

"""Command-line entry points and the error handling shared by the workflow adapters.

``python -m sloshing scenes``            list the shipped scenes with their first natural frequency
``python -m sloshing check <scene> [--end-time S]``  validate a scene as a run would (one-line error, exit 2)
``python -m sloshing motion <scene> -o motion.csv [--dt 0.001]``
``python -m sloshing metrics <candidate.nc> <reference.nc> --t-start S --t-end S [--period S] [--clip]``
``python -m sloshing plot <a.nc> [<b.nc> ...] --out fig.png [--names A B] [--reference A] [--window S E]
[--xlim S E] [--probes P1 P2]``  pressure (and wave-probe) histories of probe files, overlaid
``python -m sloshing speed-error <comparison.csv> [...] --out fig.png [--table t.csv]``  wall time against error
``python -m sloshing viscosity <factors.csv> --out fig.png``  a factor table's errors against each SPH run's artificial viscosity
``python -m sloshing column <reference.nc> <candidate.nc> [...] --window S E --out fig.png [--table t.csv] [--names ...]
[--probe P1]``  what a gauge reads per water column above it at the nearest wave probe, run by run
``python -m sloshing wall <reference.nc> <candidate.nc> [...] --window S E --out fig.png [--table t.csv] [--names ...]
[--probe P1] [--allow-partial]``  a wall gauge beside the interior gauges at its height, against the distance from
its wall where each solver samples
``python -m sloshing peaks <reference.nc> <candidate.nc> [...] --window S E --out fig.png [--table t.csv] [--names ...]
[--probe P1]``  each cycle's peak behind the mean peak, run by run, with its mean and median
``python -m sloshing spectrum <reference.nc> <candidate.nc> [...] --window S E --out fig.png [--band LO HI]
[--table t.csv] [--names ...] [--probe P1]``  amplitude spectra of a gauge, each run's peak in the band beside its c0
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import sys
import traceback
from typing import Callable

log = logging.getLogger("sloshing")

# Errors whose message is meant for the user as it stands (bad input, unstable runs).
USER_ERRORS: tuple[type[BaseException], ...] = (ValueError, FileNotFoundError, RuntimeError, KeyError)


def _one_line(exc: BaseException) -> str:
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def run_adapter(smk, fn: Callable[[], object]) -> None:
    """Run a workflow adapter: log to the rule's log file; a failure exits 1 with one line.

    Snakemake removes the outputs of a failed job, so no partial result survives.
    """
    logfile = smk.log[0] if len(smk.log) else None
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if logfile:
        handlers.append(logging.FileHandler(logfile, mode="w"))
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s", handlers=handlers, force=True)
    try:
        fn()
    except USER_ERRORS as exc:
        log.error("%s: %s", smk.rule, _one_line(exc))
        if logfile:
            with open(logfile, "a") as f:
                traceback.print_exc(file=f)
        sys.exit(1)


def job_wall_limit_s(smk) -> float | None:
    """A workflow job's own wall limit [s]: its ``runtime`` resource (minutes; the rules' default, a profile's
    or ``--set-resources``) less a margin for writing its files and Snakemake's bookkeeping (5 %, at least
    60 s); None when the job has no runtime resource. A solver that stops there writes a restart file and
    the next call of the same job resumes it."""
    minutes = getattr(getattr(smk, "resources", None), "runtime", None)
    if not isinstance(minutes, (int, float)) or minutes <= 0:
        return None
    seconds = 60.0 * float(minutes)
    return max(seconds - max(60.0, 0.05 * seconds), 0.5 * seconds)


@contextlib.contextmanager
def one_line_errors():
    """Turn user errors into a one-line message on stderr and exit status 2."""
    try:
        yield
    except USER_ERRORS as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        sys.exit(2)


def check(name_or_path: str, end_time_s: float | None = None) -> None:
    """Every scene-side check a solver run makes (``python -m sph run``, the interFoam generator).

    Scene YAML (YAML 1.2 floats, finite numbers) and schema; tank geometry, fill, gauges inside
    the section and on a wall, gauge y inside the tank length; the motion series both solvers
    consume, built to the run's end time (a motion table: columns, finite values, increasing
    time, span 0..end); the section's natural frequency. Raises on the first failure.
    """
    import math

    from sloshing import motion, scene

    s = scene.load(name_or_path)
    if end_time_s is not None:
        if not (math.isfinite(end_time_s) and end_time_s > 0):
            raise ValueError(f"--end-time must be a positive finite number of seconds, got {end_time_s:g}")
        s = s.with_overrides(end_time_s=end_time_s)
    ms = motion.series(s, dt_s=1e-3, end_time_s=s.end_time_s)
    if abs(ms.axis_z_m - s.roll_axis_z_m) > 0:
        raise ValueError(f"motion series roll axis z = {ms.axis_z_m} m differs from the scene's {s.roll_axis_z_m} m")
    print(f"{s.name}: tank {s.tank.name}, fill {s.fill_depth_m} m ({100 * s.fill_ratio:.0f} %), "
          f"water area {s.water_area_m2() * 1e4:.2f} cm^2, first natural frequency {s.natural_frequency():.4f} Hz")
    print(f"  motion {s.motion.kind}: {len(ms.time_s)} samples over {ms.time_s[0]:g}..{ms.end_time_s:g} s "
          f"(run 0..{s.end_time_s:g} s), max |x| {abs(ms.x_m).max() * 1e3:.3g} mm, "
          f"max |theta| {math.degrees(abs(ms.theta_rad).max()):.3g} deg")
    for g in s.gauges:
        where = "interior point" if g.interior else "inward normal ({:.3f}, {:.3f})".format(*s.gauge_normal(g.name))
        print(f"  {g.name}: x={g.x_m} z={g.z_m} m, {where}, "
              f"calm pressure {s.calm_pressure_pa(g.z_m, 1):.1f} Pa (water only) / {s.calm_pressure_pa(g.z_m, 2):.2f} Pa (with air)")
    print(f"OK: {s.name} passes every scene check a solver run makes")


def plot(files: list[str], out: str, names: list[str] | None = None, reference: str | None = None,
         window: list[float] | None = None, xlim: list[float] | None = None, probes_: list[str] | None = None) -> None:
    """``python -m sloshing plot``: every input checked (names unique and one per file, the reference among them,
    the figure's suffix, the files readable as the probe contract) before the figure is drawn; the PNG is written
    whole or not at all (``sloshing.outputs.replacing``)."""
    from pathlib import Path

    from sloshing import outputs, plots, probes

    names = names or [Path(f).name for f in files]
    if len(names) != len(files):
        raise ValueError(f"--names gives {len(names)} names for {len(files)} files")
    if len(set(names)) != len(names):
        raise ValueError(f"names must be unique: {' '.join(names)}")
    if reference is not None and reference not in names:
        raise ValueError(f"--reference {reference!r} is none of the names: {' '.join(names)}")
    if Path(out).suffix.lower() != ".png":
        raise ValueError(f"--out {out!r}: the figure is a PNG, its name must end in .png")
    for span, flag in ((window, "--window"), (xlim, "--xlim")):
        if span is not None and not span[0] < span[1]:
            raise ValueError(f"{flag} {span[0]:g} {span[1]:g}: the start must be before the end")
    outputs.check_target(out)
    datasets = {n: probes.open(f) for n, f in zip(names, files)}
    plots.pressure_overlay(datasets, out, tuple(window) if window else None, reference,     # written atomically
                           tuple(xlim) if xlim else None, probes_)
    print(f"wrote {out}")


def speed_error_figure(metrics_csvs: list[str], out: str, table_out: str | None = None) -> None:
    """``python -m sloshing speed-error``: the workflow's speed-against-error table and figure (rule speed_vs_error)
    from chosen comparison CSVs, e.g. one comparison of a campaign whose other runs are not made yet. Both
    outputs are checked before the work and written whole or not at all."""
    from pathlib import Path

    from sloshing import outputs, plots, speed_error

    if Path(out).suffix.lower() != ".png":
        raise ValueError(f"--out {out!r}: the figure is a PNG, its name must end in .png")
    table_out = table_out or str(Path(out).with_suffix(".csv"))
    for f in metrics_csvs:
        if not Path(f).is_file():
            raise FileNotFoundError(f"no comparison CSV {f}")
    outputs.check_target(out)
    outputs.check_target(table_out)
    table = speed_error.table(list(metrics_csvs))
    with outputs.replacing(table_out) as tmp:
        table.to_csv(tmp, index=False)
    plots.speed_vs_error(table, out)
    print(f"wrote {out} and {table_out}")


def viscosity_figure(table_csv: str, out: str) -> None:
    """``python -m sloshing viscosity``: a factor table's errors against each SPH run's artificial viscosity
    (sloshing.plots.viscosity_effects); the figure is written whole or not at all."""
    from pathlib import Path

    import pandas as pd

    from sloshing import outputs, plots

    if Path(out).suffix.lower() != ".png":
        raise ValueError(f"--out {out!r}: the figure is a PNG, its name must end in .png")
    if not Path(table_csv).is_file():
        raise FileNotFoundError(f"no factor table {table_csv}")
    t = pd.read_csv(table_csv)
    if "artificial_viscosity_m2_s" not in t:
        raise ValueError(f"{table_csv}: no column artificial_viscosity_m2_s (a factor table written before it existed: "
                         "run rule factors again)")
    outputs.check_target(out)
    plots.viscosity_effects(t, out)
    print(f"wrote {out}")


def _figure_inputs(files: list[str], names: list[str] | None, out: str, table_out: str | None) -> tuple[list[str], str]:
    """The run names (default: the file names) and the table's path (default: <out> with .csv) of a figure command,
    checked before anything is read: a PNG figure, one unique name per file, both targets writable."""
    from pathlib import Path

    from sloshing import outputs

    if Path(out).suffix.lower() != ".png":
        raise ValueError(f"--out {out!r}: the figure is a PNG, its name must end in .png")
    names = names or [Path(f).stem for f in files]
    if len(names) != len(files):
        raise ValueError(f"--names: {len(names)} name(s) for {len(files)} file(s)")
    if len(set(names)) != len(names):
        raise ValueError(f"--names must be unique (the file names repeat: give --names): {', '.join(names)}")
    table_out = table_out or str(Path(out).with_suffix(".csv"))
    for t in (out, table_out):
        outputs.check_target(t)
    return names, table_out


def wall_figure(files: list[str], names: list[str] | None, window: tuple[float, float], probe: str, out: str,
                table_out: str | None, allow_partial: bool = False) -> None:
    """``python -m sloshing wall``: a wall gauge and the interior gauges at its height (sloshing.campaign
    .wall_profile_table) of probe files (the first is the reference) over ``window`` (s), as a table (CSV, default
    <out> with .csv) and sloshing.plots.wall_profile's figure, each written whole or not at all. The files must be
    of one scene with interior gauges at ``probe``'s height; ``allow_partial`` takes runs that stopped early over a
    window they cover."""
    from sloshing import campaign, outputs, plots, probes

    names, table_out = _figure_inputs(files, names, out, table_out)
    heads = [probes.open(f, allow_partial=allow_partial) for f in files]
    scenes = {ds.attrs["scene"] for ds in heads}
    if len(scenes) != 1:
        raise ValueError(f"the files are of {len(scenes)} scenes ({', '.join(sorted(scenes))}): a wall profile compares runs of one")
    comp = {"name": "wall", "reference": names[0], "candidates": names[1:], "window_s": [float(v) for v in window]}
    runs = {n: {"scene": ds.attrs["scene"], "solver": ds.attrs["solver"]} for n, ds in zip(names, heads)}
    if not campaign.has_interior_profile({"runs": runs}, comp, probe):
        raise ValueError(f"scene {scenes.pop()} has no interior gauges at gauge {probe}'s height (or no gauge {probe})")
    m = campaign.compare(comp, runs, list(files), no_band="not computed by this command", allow_partial=allow_partial)
    t = campaign.wall_profile_table(comp, m, list(files), probe=probe, allow_partial=allow_partial)
    with outputs.replacing(table_out) as tmp:
        t.to_csv(tmp, index=False)
    plots.wall_profile(t, out, reference=names[0])
    print(f"wrote {out} and {table_out}")


def peaks_figure(files: list[str], names: list[str] | None, window: tuple[float, float], probe: str, out: str,
                 table_out: str | None) -> None:
    """``python -m sloshing peaks``: sloshing.campaign.cycle_peak_table of probe files (the first is the reference,
    whose scene gives the excitation period) over ``window`` (s) at ``probe``, as a table (CSV, default <out> with
    .csv) and sloshing.plots.cycle_peaks' figure, each written whole or not at all; prints each run's mean (the
    paper's mean peak) and median of the cycle peaks."""
    from sloshing import campaign, outputs, plots, probes

    names, table_out = _figure_inputs(files, names, out, table_out)
    dss = [probes.open(f) for f in files]
    period = _period_or_scene(None, dss[0])
    if period is None:
        raise ValueError(f"{files[0]}: its scene has no excitation (motion_frequency_hz): no cycles to take peaks in")
    t = campaign.cycle_peak_table(dict(zip(names, dss)), float(window[0]), float(window[1]), period, probe)
    with outputs.replacing(table_out) as tmp:
        t.to_csv(tmp, index=False)
    plots.cycle_peaks(t, out, reference=names[0])
    for run, g in t.groupby("run", sort=False):
        print(f"{run}: {len(g)} cycles of {period:.6g} s, mean peak {g['peak_pa'].mean():.1f} Pa, "
              f"median {g['peak_pa'].median():.1f} Pa")
    print(f"wrote {out} and {table_out}")


def spectrum_figure(files: list[str], names: list[str] | None, window: tuple[float, float], probe: str,
                    band: tuple[float, float], out: str, table_out: str | None) -> None:
    """``python -m sloshing spectrum``: sloshing.campaign.spectrum_table of probe files (the first is the reference)
    over ``window`` (s) at ``probe``, the table (CSV, default <out> with .csv) and sloshing.plots.spectra's figure,
    each written whole or not at all; prints each run's peak in ``band`` (Hz) and the band's RMS."""
    from sloshing import campaign, outputs, plots, probes

    names, table_out = _figure_inputs(files, names, out, table_out)
    dss = [probes.open(f) for f in files]
    t, spec = campaign.spectrum_table(dict(zip(names, dss)), float(window[0]), float(window[1]), tuple(band), probe)
    with outputs.replacing(table_out) as tmp:
        t.to_csv(tmp, index=False)
    plots.spectra(spec, t, out, reference=names[0])
    for r in t.itertuples():
        c0 = "c0 n/a" if r.sound_speed_m_s != r.sound_speed_m_s else f"c0 {r.sound_speed_m_s:.2f} m/s"
        print(f"{r.run}: {c0}, peak in {r.band_lo_hz:g}-{r.band_hi_hz:g} Hz at "
              f"{r.peak_frequency_hz:.1f} Hz ({r.peak_amplitude_pa:.2f} Pa), band RMS {r.band_rms_pa:.2f} Pa")
    print(f"wrote {out} and {table_out}")


def column_figure(files: list[str], names: list[str] | None, window: tuple[float, float], probe: str, out: str,
                  table_out: str | None) -> None:
    """``python -m sloshing column``: sloshing.campaign.column_table of probe files (the first is the reference) over
    ``window`` (s) at ``probe``, as a table (CSV, default <out> with .csv) and sloshing.plots.column_pressure's
    figure, each written whole or not at all; files without wave probes (or the gauge) are named and left out."""
    from sloshing import campaign, outputs, plots

    names, table_out = _figure_inputs(files, names, out, table_out)
    comp = {"name": "column", "reference": names[0], "candidates": names[1:], "window_s": [float(v) for v in window]}
    t = campaign.column_table(comp, list(files), probe=probe)   # no rows: no wave probes, gauge or column reading
    bare = [n for n in names if n not in set(t["run"])]
    if names[0] in bare:
        raise ValueError(f"the reference {files[0]} has no wave probes (elevation_m), no gauge {probe} or no column "
                         "reading in the window: no column to read it against")
    with outputs.replacing(table_out) as tmp:
        t.to_csv(tmp, index=False)
    plots.column_pressure(t, out, reference=names[0])
    if bare:
        print(f"left out (no wave probes, no gauge {probe} or no column reading in the window): {', '.join(bare)}")
    print(f"wrote {out} and {table_out}")


def stability(probe_files: list[str], out: str | None) -> None:
    """The stability table (sloshing.status.gather) of the runs whose probe files are given, each named by its
    own status record; to ``out`` (CSV, written whole or not at all) or printed."""
    from sloshing import outputs, status

    if out:
        outputs.check_target(out)
    names = [status.read_status(status.status_path(p)).run for p in probe_files]
    table = status.gather(probe_files, names)
    if out:
        with outputs.replacing(out) as tmp:
            table.to_csv(tmp, index=False)
        print(f"wrote {out}: {len(table)} run(s), {int(table['reached_end'].astype(bool).sum())} reached their end")
    else:
        print(table.to_string(index=False))


def _period_or_scene(period: float | None, ds) -> float | None:
    """``period`` (s) if given, else the excitation period of the probe file's scene (None without motion)."""
    if period is None and ds.attrs.get("motion_frequency_hz", 0) > 0:
        return 1.0 / float(ds.attrs["motion_frequency_hz"])
    return period


def ensemble(files: list[str], names: list[str] | None, t_start: float, t_end: float, period: float | None,
             out: str | None) -> None:
    """sloshing.ensemble.table of the probe files, to ``out`` (CSV) or printed."""
    from pathlib import Path

    from sloshing import ensemble as ens
    from sloshing import metrics, outputs, probes

    if out:
        outputs.check_target(out)
    period = metrics.check_period(period)  # before any file is read
    dss = [probes.open(f) for f in files]
    period = _period_or_scene(period, dss[0])
    tab = ens.table(dss, names or [Path(f).stem for f in files], t_start, t_end, period)
    if out:
        with outputs.replacing(out) as tmp:
            tab.to_csv(tmp, index=False)
        print(f"wrote {out}")
    stats = tab[tab["quantity"] != "rmse_to_first"]
    print(stats[["probe", "quantity", "n_members", "values_pa", "mean_pa", "std_pa", "half_range_pa", "rel_std"]]
          .to_string(index=False))


def regrade(table: str, out: str) -> None:
    """``table`` graded again (sloshing.campaign.regrade_gci) into ``out``; one line per row that changed."""
    import pandas as pd

    from sloshing import campaign, outputs

    outputs.check_target(out)
    old = pd.read_csv(table)
    new = campaign.regrade_gci(old)
    with outputs.replacing(out) as tmp:
        new.to_csv(tmp, index=False)
    for (_, a), (_, b) in zip(old.iterrows(), new.iterrows()):
        if str(a["message"]) != str(b["message"]):
            print(f"{b['probe']} {b['quantity']}: {b['message']}")
    print(f"wrote {out}: {len(new)} row(s)")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m sloshing", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    sub.add_parser("scenes", help="list the shipped scenes")
    c = sub.add_parser("check", help="validate a scene as a solver run would, and print its geometry summary")
    c.add_argument("scene")
    c.add_argument("--end-time", type=float, default=None,
                   help="the run's end time (s), as a solver's --end-time; default: settle_s + duration_s")
    m = sub.add_parser("motion", help="write a scene's motion series")
    m.add_argument("scene")
    m.add_argument("-o", "--out", required=True)
    m.add_argument("--dt", type=float, default=1e-3, help="sampling step (s)")
    k = sub.add_parser("metrics", help="the paper's metrics of a candidate against a reference")
    k.add_argument("candidate")
    k.add_argument("reference")
    k.add_argument("--t-start", type=float, required=True)
    k.add_argument("--t-end", type=float, required=True)
    k.add_argument("--period", type=float, default=None, help="excitation period (s); default: the scene's")
    k.add_argument("--clip", action="store_true",
                   help="cut the window to the span both files cover (default: refuse a window outside the data)")
    k.add_argument("--allow-different-cases", action="store_true",
                   help="compare files whose fill, motion or settle time differ (default: refuse)")
    o = sub.add_parser("plot", help="pressure (and wave-probe) histories of probe files, overlaid")
    o.add_argument("files", nargs="+", help="probe NetCDF files (sloshing.probes contract)")
    o.add_argument("--out", required=True, help="figure (PNG)")
    o.add_argument("--names", nargs="+", default=None, help="legend names, one per file (default: the file names)")
    o.add_argument("--reference", default=None, help="the name drawn as the reference (black)")
    o.add_argument("--window", type=float, nargs=2, default=None, metavar=("S", "E"), help="shade a metric window (s)")
    o.add_argument("--xlim", type=float, nargs=2, default=None, metavar=("S", "E"), help="time axis span (s)")
    o.add_argument("--probes", nargs="+", default=None, help="only these pressure probes (default: all)")
    e = sub.add_parser("speed-error", help="wall time against error of the runs of comparison CSVs (rule compare's)")
    e.add_argument("metrics", nargs="+", help="comparison CSVs (results/<campaign>/metrics/<comparison>.csv)")
    e.add_argument("--out", required=True, help="figure (PNG)")
    e.add_argument("--table", default=None, help="the figure's numbers (CSV; default: <out> with .csv)")
    v = sub.add_parser("viscosity", help="error against the artificial viscosity's kinematic viscosity, from a factor "
                                         "table (rule factors' results/<campaign>/factors/<comparison>.csv)")
    v.add_argument("table", help="factor table (CSV)")
    v.add_argument("--out", required=True, help="figure (PNG)")
    def run_figure_parser(cmd: str, help_: str, files_help: str, probe_help: str) -> argparse.ArgumentParser:
        """A figure command over probe files (the reference first) in one window at one gauge."""
        f = sub.add_parser(cmd, help=help_)
        f.add_argument("files", nargs="+", help=files_help)
        f.add_argument("--window", type=float, nargs=2, required=True, metavar=("S", "E"), help="window (s)")
        f.add_argument("--probe", default="P1", help=probe_help)
        f.add_argument("--names", nargs="+", default=None, help="run names, one per file (default: the file names)")
        f.add_argument("--out", required=True, help="figure (PNG)")
        f.add_argument("--table", default=None, help="the figure's numbers (CSV; default: <out> with .csv)")
        return f

    run_figure_parser("column", "what a gauge reads per water column above it at the nearest wave probe, bin by bin, "
                      "for probe files with wave probes (the first file is the reference)",
                      "probe files: the reference first", "the gauge (default P1)")
    w = run_figure_parser("wall", "a wall gauge beside the interior gauges at its height, against the distance from "
                          "its wall where each solver samples (the first file is the reference)",
                          "probe files of one scene with interior gauges: the reference first",
                          "the wall gauge (default P1)")
    run_figure_parser("peaks", "each cycle's peak pressure behind the mean peak (the paper's cycles), run by run, with "
                      "its mean and median (the first file is the reference)", "probe files: the reference first",
                      "the gauge (default P1)")
    q = run_figure_parser("spectrum", "amplitude spectra of a gauge and each run's largest peak in a frequency band "
                          "beside its sound speed (is a ripple acoustic?; the first file is the reference)",
                          "probe files: the reference first", "the gauge (default P1)")
    q.add_argument("--band", type=float, nargs=2, default=(20.0, 400.0), metavar=("LO", "HI"),
                   help="frequency band of the peak and the RMS (Hz; default 20 400)")
    w.add_argument("--allow-partial", action="store_true", help="take runs that stopped early (complete = 0) over a "
                                                                "window they still cover")
    b = sub.add_parser("stability", help="the stability table of any runs, from the status records beside their "
                                         "probe files (rule stability's, for a subset of a campaign)")
    b.add_argument("probes", nargs="+", help="probe files (results/<campaign>/<solver>/<run>/probes.nc)")
    b.add_argument("--out", default=None, help="table (CSV); default: printed")
    n = sub.add_parser("ensemble", help="the scatter of one case over runs that differ in nothing physical "
                                        "(sloshing.ensemble): mean, standard deviation, half-range per gauge")
    n.add_argument("files", nargs="+", help="probe files of one case (two or more)")
    n.add_argument("--names", nargs="+", default=None, help="member names (default: the file names)")
    n.add_argument("--t-start", type=float, required=True)
    n.add_argument("--t-end", type=float, required=True)
    n.add_argument("--period", type=float, default=None, help="excitation period (s); default: the scene's")
    n.add_argument("--out", default=None, help="table (CSV; written whole or not at all); default: printed")
    r = sub.add_parser("gci", help="grade a GCI table (rule mesh_convergence's gci.csv) again with today's "
                                   "sloshing.gci, from its own grid sizes and values")
    r.add_argument("table", help="GCI table (CSV)")
    r.add_argument("--out", required=True, help="the regraded table (CSV; written whole or not at all)")
    args = p.parse_args(argv)

    with one_line_errors():
        if args.cmd == "scenes":
            from sloshing import scene

            for name in scene.list_scenes():
                s = scene.load(name)
                print(f"{name:32s} fill {s.fill_depth_m:.4f} m  {s.motion.kind:6s} f1 = {s.natural_frequency():.3f} Hz")
        elif args.cmd == "check":
            check(args.scene, args.end_time)
        elif args.cmd == "motion":
            from sloshing import motion, outputs, scene

            outputs.check_target(args.out)  # before the work
            motion.series(scene.load(args.scene), dt_s=args.dt).to_csv(args.out)
        elif args.cmd == "plot":
            plot(args.files, args.out, args.names, args.reference, args.window, args.xlim, args.probes)
        elif args.cmd == "stability":
            stability(args.probes, args.out)
        elif args.cmd == "ensemble":
            ensemble(args.files, args.names, args.t_start, args.t_end, args.period, args.out)
        elif args.cmd == "gci":
            regrade(args.table, args.out)
        elif args.cmd == "speed-error":
            speed_error_figure(args.metrics, args.out, args.table)
        elif args.cmd == "viscosity":
            viscosity_figure(args.table, args.out)
        elif args.cmd == "column":
            column_figure(args.files, args.names, tuple(args.window), args.probe, args.out, args.table)
        elif args.cmd == "spectrum":
            spectrum_figure(args.files, args.names, tuple(args.window), args.probe, tuple(args.band), args.out,
                            args.table)
        elif args.cmd == "peaks":
            peaks_figure(args.files, args.names, tuple(args.window), args.probe, args.out, args.table)
        elif args.cmd == "wall":
            wall_figure(args.files, args.names, tuple(args.window), args.probe, args.out, args.table, args.allow_partial)
        elif args.cmd == "metrics":
            from sloshing import campaign, probes

            from sloshing import metrics

            period = metrics.check_period(args.period)  # before any file is read
            cand, ref = probes.open(args.candidate), probes.open(args.reference)
            period = _period_or_scene(period, ref)
            df = campaign.compare_pair(cand, ref, args.t_start, args.t_end, period, clip=args.clip,
                                       names=(args.candidate, args.reference),
                                       same_case=not args.allow_different_cases)
            t0, t1 = float(df["t_start_s"].iloc[0]), float(df["t_end_s"].iloc[0])
            clipped = (t0, t1) != (args.t_start, args.t_end)
            note = f" (asked [{args.t_start:g}, {args.t_end:g}] s, clipped to the data by --clip)" if clipped else ""
            cyc = f"; mean peak over {int(df['n_cycles'].iloc[0])} cycles of {period:.6g} s" if period else "; no period: no mean peak"
            print(f"window used: [{t0:.9g}, {t1:.9g}] s{note}{cyc}")
            print(df.to_string(index=False))
    return 0

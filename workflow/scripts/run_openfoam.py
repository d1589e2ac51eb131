"""Adapter: one interFoam run of a prepared scene and motion series -> probe contract.

Output safety (issue #10): the output path is checked before any work
(``sloshing.outputs.check_target``). Snakemake deletes an older ``probes.nc`` before the job
starts, and a plain rerun does NOT regenerate a missing intermediate file when the files
downstream of it (metrics, report) exist and are up to date (Snakemake's rule, snakemake
issue #1978): after a Ctrl-C the old metrics stood and "Nothing to be done" was said with
``probes.nc`` missing. So the job first puts a placeholder at the output path (plain text
saying a run is in progress: not NetCDF, so ``sloshing.probes.open`` refuses it in one line),
and an interrupted run (Ctrl-C, SIGTERM) replaces it with what the solver had sampled,
marked ``complete = 0`` (``openfoam_cases.partial_dataset``; refused by
``sloshing.probes.open`` unless ``allow_partial``). Snakemake keeps an interrupted job's
output flagged incomplete, so the next run reruns the job (``--rerun-incomplete``, set in the
ci profile) or stops and names the file, instead of using stale results; a ``kill -9`` leaves
the placeholder and Snakemake's flag the same way. A failed run leaves no file (Snakemake
removes a failed job's outputs); success replaces the placeholder atomically. The case
directory is locked for the run (``openfoam_cases.case.case_lock``).

Status record (``sloshing.status``): ``status.json`` beside ``probes.nc`` says running, complete,
diverged, failed or interrupted, with steps, wall time and the stop's where and when; it is not
a Snakemake output, so it survives a failed job. With the run's ``on_divergence: record`` (a
campaign key, common.smk) a divergence (the watchdog, or the solver dying mid-run) is recorded,
the probes so far are written marked ``complete = 0`` and the job succeeds; the campaign's
``stability_check`` target then fails.
"""

import os
import sys
import time
from pathlib import Path

from sloshing.cli import run_adapter


def _is_divergence(exc):
    """The solver stopped mid-run: the watchdog, or a crash (SIGFPE, FOAM FATAL) at a named time."""
    import openfoam_cases

    if isinstance(exc, openfoam_cases.OpenFOAMInterruptedError):
        return False
    return isinstance(exc, openfoam_cases.OpenFOAMDivergedError) or (
        isinstance(exc, openfoam_cases.OpenFOAMRunError) and "at t = " in str(exc))


def main():
    import openfoam_cases
    from sloshing import motion, outputs, probes, scene, status

    out = outputs.check_target(snakemake.output.probes)  # noqa: F821
    t_start = time.time()
    with outputs.replacing(out) as tmp:  # first: Snakemake has just deleted any older file
        tmp.write_text(f"openfoam_run in progress (pid {os.getpid()}, started {time.ctime(t_start)}): not a result\n")
    spec = snakemake.params.spec  # noqa: F821
    case_dir = snakemake.params.case_dir  # noqa: F821
    threads = snakemake.threads  # noqa: F821
    s = scene.load(snakemake.input.scene)  # noqa: F821
    # the campaign's motion series (rule prepare_run), unless the run asks for its own sampling of the scene's
    # motion (option motion_dt_s: an ensemble member, sloshing.ensemble), which openfoam_cases then samples
    ms = None if "motion_dt_s" in spec.get("options", {}) else motion.read_csv(snakemake.input.motion)  # noqa: F821
    with status.recording.for_run(
        out, run=snakemake.wildcards.run, solver="openfoam", spec=spec, scene=s,  # noqa: F821
        device=f"cpu: {threads} cores", is_divergence=_is_divergence,
        is_interrupt=lambda e: isinstance(e, openfoam_cases.OpenFOAMInterruptedError),
    ) as rec:
        try:
            ds = openfoam_cases.run(
                s, cell_m=spec["resolution_m"], dim=spec["dim"], end_time_s=s.end_time_s, threads=threads,
                case_dir=case_dir, motion=ms, **spec.get("options", {}),
            )
        except (KeyboardInterrupt, openfoam_cases.OpenFOAMInterruptedError):
            part = _write_partial(s, case_dir, out, threads, t_start)
            if part is not None:
                rec.from_dataset(part)  # the record says how far it got
            raise
        except Exception as exc:
            if _is_divergence(exc):
                rec.partial = _partial(s, case_dir, threads, t_start)
                if rec.partial is not None:
                    rec.from_dataset(rec.partial)  # steps, wall time and the last sample's time
            raise
        rec.from_dataset(ds)
    if rec.diverged:
        if rec.partial is None:
            raise RuntimeError(f"diverged before the first probe sample ({rec.status.error}); "
                               f"recorded in {status.status_path(out)}")
        probes.write(rec.partial, out)
        print(f"diverged, recorded: {rec.status.error}; the probes up to t = {rec.status.t_reached_s} s are in {out}, "
              "marked complete = 0", file=sys.stderr)
        return
    probes.write(ds, out)


def _partial(s, case_dir, threads, t_start):
    """The probes this run's case sampled before it stopped (complete = 0), or None."""
    import openfoam_cases
    from openfoam_cases import case as ocase

    meta = Path(case_dir) / ocase.META_NAME
    if not (meta.is_file() and meta.stat().st_mtime >= t_start - 1.0):
        return None
    try:
        return openfoam_cases.partial_dataset(s, case_dir, threads)
    except Exception:  # noqa: BLE001 - nothing sampled yet
        return None


def _write_partial(s, case_dir, out, threads, t_start):
    """Best effort: the probes this run sampled so far, marked complete = 0, at the output path
    (never those of an older case: the case must have been written by this run); returns them or None."""
    import openfoam_cases
    from openfoam_cases import case as ocase
    from sloshing import probes

    try:
        meta = Path(case_dir) / ocase.META_NAME
        if not (meta.is_file() and meta.stat().st_mtime >= t_start - 1.0):
            raise RuntimeError("interrupted before this run's case was written")
        ds = openfoam_cases.partial_dataset(s, case_dir, threads)
        probes.write(ds, out)
        t = float(ds.time[-1]) if ds.sizes["time"] else 0.0
        print(f"interrupted: the probes up to t = {t:g} s are in {out}, marked complete = 0", file=sys.stderr)
        return ds
    except Exception as exc:  # noqa: BLE001 - nothing sampled yet, or a second signal: no file is written
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"interrupted: {out} is the in-progress placeholder, no partial result ({why})", file=sys.stderr)
        return None


run_adapter(snakemake, main)  # noqa: F821

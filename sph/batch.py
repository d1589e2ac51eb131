"""Several independent runs side by side on one device (issue #15 item 3).

A 2D paper run (25 k particles) leaves most of a GPU idle: its kernels fill a few of the card's
multiprocessors and the step time is set by launch latency. :func:`run_batch` gives each run its own
:class:`~sph.solver.Solver` and, on CUDA, its own stream; a round enqueues one CUDA graph of every
unfinished run (``Solver.issue_chunk``) until ``check_every_s`` of wall time has passed, then checks each
(``Solver.poll``). The graphs of different streams execute concurrently, so the card fills up.

Each run's answer is the one it gives alone: the solvers share nothing but the device, and a run's steps,
list rebuilds and sorts fall on the same absolute steps as in a run of its own (CPU: bit for bit, tested in
tests/test_sph_batch.py). A run that blows up is reported (where and when) and the others go on.
Wall time: a run's ``wall_time`` is the batch's elapsed time until it finished (the device was shared),
and its probe file says how many runs shared it (attribute ``batch_runs``).

A run that blows up in a batch with restart files leaves its record beside its restart file
(:func:`diverged_record_path`: its probes so far, the error and its fingerprint), so that a later call that
resumes the others reports it at once instead of running it again from t = 0 (it has no state to resume from);
a record of another run (its fingerprint differs) is set aside as ``<file>.stale``.
"""
from __future__ import annotations

import json
import os
import sys
import time as _time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import warp as wp

from .config import RunConfig
from .solver import SimulationError, Solver, WallLimitReached

__all__ = ["BatchJob", "BatchResult", "run_batch", "diverged_record_path"]


@dataclass
class BatchJob:
    """One run of a batch: a scene (name, path or sloshing.scene.Scene), its RunConfig, and optionally the
    shared motion series (sloshing.motion.MotionSeries; None derives it from the scene)."""

    name: str
    scene: Any
    config: RunConfig
    motion: Any = None


@dataclass
class BatchResult:
    """What became of one job: its solver, and either its probe dataset or the blow-up message with the probes
    up to the blow-up (``partial``, marked complete = 0)."""

    job: BatchJob
    solver: Solver
    dataset: Any = None
    error: str | None = None
    wall_s: float = 0.0
    partial: Any = None

    @property
    def ok(self) -> bool:
        return self.error is None


def diverged_record_path(restart_file: str) -> Path:
    """Where a run that blew up keeps its record: ``restart.npz`` -> ``restart.diverged.nc`` (probe NetCDF)."""
    p = Path(restart_file)
    return p.with_name(p.name.removesuffix(".npz") + ".diverged.nc")


def _save_diverged(s: Solver, partial, error: str) -> None:
    import sloshing.probes

    ds = partial.copy()
    ds.attrs.update(batch_diverged_error=error, batch_fingerprint=json.dumps(s.fingerprint()))
    path = diverged_record_path(s.cfg.control.restart_file)
    try:
        sloshing.probes.write(ds, path)
    except (sloshing.probes.ProbeContractError, OSError) as e:   # the blow-up is still reported; only its record is lost
        print(f"[sph] could not keep the blow-up record {path} ({e}); a later call runs it again", file=sys.stderr,
              flush=True)


def _load_diverged(s: Solver):
    """(error, partial probes) from this run's record, or None: no record, or one of another run (set aside)."""
    import sloshing.probes

    path = diverged_record_path(s.cfg.control.restart_file)
    if not path.exists():
        return None
    ds = sloshing.probes.open(path, allow_partial=True)
    differs = s.fingerprint_differs(json.loads(ds.attrs.get("batch_fingerprint", "{}")))
    if differs:      # as Solver.resume(stale="set_aside") does with a restart file of another run
        os.replace(path, str(path) + ".stale")
        print(f"[sph] {path} is the record of another run ({differs}): set aside as {path}.stale", file=sys.stderr,
              flush=True)
        return None
    error = str(ds.attrs.pop("batch_diverged_error"))
    ds.attrs.pop("batch_fingerprint")
    return f"{error} (recorded by an earlier call in {path}; delete it to run again)", ds


def _check_one_device(jobs: list[BatchJob]) -> None:
    devices = {j.config.control.device for j in jobs}
    if len(devices) != 1:
        raise ValueError(f"a batch runs on one device; its jobs ask for {', '.join(sorted(map(str, devices)))}")


def run_batch(jobs: list[BatchJob], on_done: Callable[[BatchResult], None] | None = None,
              progress: bool = False, stale_restart: str = "refuse") -> list[BatchResult]:
    """Run every job to its end time side by side on their common device; returns the results in job order.

    ``on_done(result)`` is called as each run finishes (or blows up), so that its probe file can be written
    while the others go on. Bad input (sph.geometry.InputError, ValueError) is raised before any run starts.

    Restart files (each run's Control.restart_file): a run resumes from its own (``stale_restart`` as
    Solver.resume's ``stale``), writes it every restart_every_s and at its end; when the first run's wall
    limit is reached every unfinished run writes its file and WallLimitReached names them (its ``times_s``: each
    one's simulated time [s]; the same call again resumes them all; the finished ones come back at once from their
    end-time files)."""
    from . import api

    if not jobs:
        raise ValueError("a batch needs at least one job")
    names = [j.name for j in jobs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"batch job names must be unique, repeated: {', '.join(dup)}")
    _check_one_device(jobs)
    solvers = [api.make_solver(j.scene, j.config, motion=j.motion) for j in jobs]
    dev = solvers[0].device
    if dev.is_cuda:
        for s in solvers:
            s.stream = wp.Stream(dev)
        wp.synchronize_device(dev)           # set-up (default stream) done before the streams start
    for s in solvers:
        s.batch_size = len(solvers)
        s.resume(stale=stale_restart)
    results = [BatchResult(job=j, solver=s) for j, s in zip(jobs, solvers)]
    active = list(range(len(jobs)))
    t_sim = {i: solvers[i].time_now() for i in active}
    wall0 = {i: solvers[i].wall_time for i in active}
    last = {i: -1.0 for i in active}
    t0 = _time.perf_counter()
    recorded = {}
    for i, s in enumerate(solvers):
        if s.cfg.control.restart_file and not s.host_steps:   # not resumed: a run that blew up in an earlier call?
            rec = _load_diverged(s)
            if rec is not None:
                recorded[i] = rec

    def finish(i: int, error: str | None):
        s, r = solvers[i], results[i]
        wp.synchronize_device(dev)
        r.wall_s = _time.perf_counter() - t0
        s.wall_time = wall0[i] + r.wall_s
        if error is None:
            r.dataset = api.to_dataset(s)
            if s.cfg.control.restart_file:
                s.save_checkpoint(s.cfg.control.restart_file)
                diverged_record_path(s.cfg.control.restart_file).unlink(missing_ok=True)
        r.error = error
        if error is not None and r.partial is None:
            r.partial = api.to_dataset(s, complete=False)
            if s.cfg.control.restart_file:
                _save_diverged(s, r.partial, error)
                Path(s.cfg.control.restart_file).unlink(missing_ok=True)   # resuming it would repeat the blow-up
        active.remove(i)
        if progress:
            msg = s.summary() if error is None else f"[sph] {r.job.name}: {error}"
            print(f"[sph batch] {r.job.name} finished ({len(active)} still running): {msg}", file=sys.stderr,
                  flush=True)
        if on_done is not None:
            on_done(r)

    for i, (error, partial) in recorded.items():
        results[i].partial = partial
        finish(i, error)
    while active:
        need = {i: solvers[i].steps_before_check(solvers[i].next_stop(), t_sim[i]) for i in active}
        tw = _time.perf_counter()
        while _time.perf_counter() - tw < min(solvers[i].cfg.control.check_every_s for i in active):
            pending = [i for i in active if need[i] > 0]
            if not pending:
                break
            for i in pending:
                with solvers[i].stream_scope():
                    need[i] -= solvers[i].issue_chunk(need[i])
            if not dev.is_cuda:
                break
        for i in list(active):
            s = solvers[i]
            try:
                t_sim[i] = s.poll(t_sim[i], s.next_stop())
            except SimulationError as e:
                finish(i, str(e))
                continue
            while s.snapshot_due():              # free-surface snapshots (Solver.take_snapshot)
                s.take_snapshot()
            if progress and s.cfg.control.progress:      # a run's own progress: false holds in a batch
                last[i] = s.report_progress(t_sim[i], wall0[i] + _time.perf_counter() - t0, last[i], s.end_time,
                                            tag=f" [{results[i].job.name}]")
            if t_sim[i] >= s.end_time - 1e-12:      # poll has checked the error record up to here
                finish(i, None)
            elif s.restart_tick(wall0[i] + _time.perf_counter() - t0):
                stopped = [k for k in active if k != i]
                for k in list(stopped):
                    if solvers[k].cfg.control.restart_file:
                        try:
                            solvers[k].save_checkpoint(solvers[k].cfg.control.restart_file,
                                                       wall_time_s=wall0[k] + _time.perf_counter() - t0)
                        except SimulationError as e:     # blew up since its last poll: recorded, not resumed
                            finish(k, str(e))
                            stopped.remove(k)
                for k in [i, *stopped]:
                    solvers[k].wall_time = wall0[k] + _time.perf_counter() - t0
                times = {results[k].job.name: solvers[k].time_now() for k in [i, *stopped]}
                names = ", ".join(f"{name} at t = {t:.4f} s" for name, t in times.items())
                raise WallLimitReached(f"wall limit {s.cfg.control.wall_limit_s:g} s reached: restart files written "
                                       f"for {names}; run again to resume", times_s=times)
    return results

"""Adapter: one `sph batch` call for a named batch of a campaign's SPH runs (sph/batch.py) -> one probe
contract file per run, as `sph_run` writes it (same options, same answer: tests/test_sph_batch.py), and one
status record per run (sloshing.status; running while the batch runs, then complete or diverged).

A run that blows up: with the campaign's `on_divergence: record` its probes so far are written marked
complete = 0 and the job succeeds (stability_check then fails); otherwise the job fails and Snakemake removes
every output of the batch - the log names the runs that had been written so that a rerun can leave the failed
one out of the batch.

Restart files as sph_run's (restart.npz beside each run's probes): at the job's wall limit (its `runtime`
resource less a margin) every unfinished run writes its own, is recorded as interrupted, and the job fails; the
next call resumes them all (finished runs come back at once from their end-time files, and a run that blew up
from its record, restart.diverged.nc: sph/batch.py). A run that blows up is recorded diverged at once. They are
removed once every output of the batch is written."""

from sloshing.cli import job_wall_limit_s, run_adapter


def main():
    import logging
    from pathlib import Path

    import sph
    from sph.batch import BatchJob, diverged_record_path
    from sph.batch_cli import execute
    from sloshing import motion, probes, scene, status

    smk = snakemake  # noqa: F821
    log = logging.getLogger("sph_batch")
    pairs, specs, scenes, started, recs, restarts = [], {}, {}, {}, {}, []
    limit = job_wall_limit_s(smk)
    for name, spec, sc, mo, out in zip(smk.params.names, smk.params.specs, smk.input.scenes, smk.input.motions,
                                       smk.output.probes):
        s = scene.load(sc)
        restarts.append(Path(out).with_name("restart.npz"))
        options = {"restart_file": str(restarts[-1]), "wall_limit_s": limit, **spec.get("options", {})}
        config = sph.RunConfig.flat(dim=spec["dim"], dp=spec["resolution_m"], end_time=s.end_time_s, **options)
        pairs.append((BatchJob(name=name, scene=s, config=config, motion=motion.read_csv(mo)), out))
        specs[name], scenes[name] = spec, s
        rec = recs[name] = status.recording.for_run(out, run=name, solver="sph", spec=spec, scene=s,
                                                    device=config.control.device or "default",
                                                    is_interrupt=lambda e: isinstance(e, sph.WallLimitReached))
        started[name] = rec.__enter__().status.started_utc     # "running" until its outcome below
    log.info("batch %s: %d runs", smk.params.batch, len(pairs))

    def written(r, o):
        log.info("%s written to %s: %s", r.job.name, o, r.solver.summary())
        recs.pop(r.job.name)
        status.record_outcome(o, run=r.job.name, solver="sph", spec=specs[r.job.name], scene=scenes[r.job.name],
                              ds=r.dataset, started_utc=started[r.job.name])

    def failed(r, o):       # at once, so that a wall-limit exit of the others does not record it as interrupted
        recs.pop(r.job.name, None)
        status.record_outcome(o, run=r.job.name, solver="sph", spec=specs[r.job.name], scene=scenes[r.job.name],
                              ds=r.partial, error=r.error, diverged=True, started_utc=started[r.job.name])
        if specs[r.job.name].get("on_divergence") == "record":
            probes.write(r.partial, o)
            log.info("%s diverged (recorded, probes so far marked complete = 0): %s", r.job.name, r.error)

    try:
        results = execute(pairs, progress=True, on_written=written, stale_restart="set_aside", on_failed=failed)
    except sph.WallLimitReached as e:
        for name, rec in recs.items():   # the runs still going: interrupted at their own time, resumed next call
            t = e.times_s.get(name)
            own = e if t is None else sph.WallLimitReached(f"restart file written at t = {t:.4f} s; {e}", t_s=t)
            rec.__exit__(type(own), own, None)
        raise
    bad = [r for r in results if not r.ok]
    unrecorded = [r for r in bad if specs[r.job.name].get("on_divergence") != "record"]
    if unrecorded:
        ok = ", ".join(r.job.name for r in results if r.ok) or "none"
        raise sph.SimulationError(f"batch {smk.params.batch}: {len(unrecorded)} of {len(results)} run(s) failed "
                                  f"(written: {ok}): " + "; ".join(f"{r.job.name}: {r.error}" for r in unrecorded))
    for path in restarts:     # every output is written: the restart files and the blow-up records go
        path.unlink(missing_ok=True)
        diverged_record_path(path).unlink(missing_ok=True)


run_adapter(snakemake, main)  # noqa: F821

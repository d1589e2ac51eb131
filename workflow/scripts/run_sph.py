"""Adapter: one Warp SPH run of a prepared scene and motion series -> probe contract.

Status record (sloshing.status): status.json beside probes.nc says running, complete, diverged (a blow-up:
where and when), failed or interrupted (the job's wall limit: its `runtime` resource less a margin,
sloshing.cli.job_wall_limit_s). The run writes restart.npz beside its probes every 10 min of wall time and
where it stops at the wall limit; the next call of the job resumes from it (one whose options changed sets it
aside as restart.npz.stale) and removes it once probes.nc is written. With the run's `on_divergence: record` (a campaign key) a blow-up is
recorded, the probes so far are written marked complete = 0 and the job succeeds; the campaign's
stability_check then fails. Otherwise a blow-up fails the job (Snakemake removes its output).
"""

from sloshing.cli import job_wall_limit_s, run_adapter


def main():
    from pathlib import Path

    import sph
    from sloshing import motion, probes, scene, status

    spec = snakemake.params.spec  # noqa: F821
    out = snakemake.output.probes  # noqa: F821
    restart = Path(out).with_name("restart.npz")
    s = scene.load(snakemake.input.scene)  # noqa: F821
    ms = motion.read_csv(snakemake.input.motion)  # noqa: F821
    options = {"restart_file": str(restart), "wall_limit_s": job_wall_limit_s(snakemake),  # noqa: F821
               **spec.get("options", {})}
    config = sph.RunConfig.flat(dim=spec["dim"], dp=spec["resolution_m"], end_time=s.end_time_s, **options)
    solver = sph.make_solver(s, config, motion=ms)
    with status.recording.for_run(out, run=snakemake.wildcards.run, solver="sph", spec=spec, scene=s,  # noqa: F821
                                  device=str(solver.device),
                                  is_divergence=lambda e: isinstance(e, sph.SimulationError),
                                  is_interrupt=lambda e: isinstance(e, sph.WallLimitReached)) as rec:
        solver.resume(stale="set_aside")
        try:
            solver.run()
        except sph.SimulationError:
            rec.partial = sph.to_dataset(solver, complete=False)     # the probes up to the blow-up
            rec.from_dataset(rec.partial)
            raise
        ds = sph.to_dataset(solver)
        rec.from_dataset(ds)
    probes.write(rec.partial if rec.diverged else ds, out)
    restart.unlink(missing_ok=True)


run_adapter(snakemake, main)  # noqa: F821

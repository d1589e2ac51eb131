# Stage 2: the solvers. Each writes the probe contract (sloshing.probes) for one run.


# openfoam_run: Snakemake deletes an older probes.nc before the job and does not regenerate a
# missing intermediate file while its downstream files are up to date (snakemake issue #1978),
# so the adapter keeps a placeholder, or on Ctrl-C/SIGTERM the probes so far marked complete = 0,
# at the output path: Snakemake flags it incomplete and the next run reruns the job
# (--rerun-incomplete) or names the file. The case directory is locked for the run.
rule openfoam_run:
    input:
        scene="results/{campaign}/openfoam/{run}/scene.yaml",
        motion="results/{campaign}/openfoam/{run}/motion.csv",
    output:
        probes="results/{campaign}/openfoam/{run}/probes.nc",
    params:
        spec=run_spec,
        case_dir=lambda wc: f"results/{wc.campaign}/openfoam/{wc.run}/case",
    # one MPI rank unless a profile says more (slurm: 16, ci: 2): on a 2-core box an interFoam job then runs beside
    # an SPH job or another mesh instead of waiting for both cores (two ranks on shared cores ran 3x slower than
    # one, openfoam_cases/TIMINGS.md)
    threads: 1
    resources:
        mem_mb=4000,
        runtime=600,
    log:
        "results/{campaign}/logs/openfoam/{run}.log",
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/run_openfoam.py"


# sph_batches (config): the named runs of a batch are made by one `sph batch` call (rule sph_batch_<name>,
# below) on one GPU, side by side; the other SPH runs by sph_run, one solver call each.
import re as _re

_SPH_BATCHES = CAMPAIGNS[CAMPAIGN].get("sph_batches") or {}
_BATCHED = sorted(r for runs in _SPH_BATCHES.values() for r in runs)
_NOT_BATCHED = ("(?!(?:" + "|".join(_re.escape(r) for r in _BATCHED) + ")$)" if _BATCHED else "") + "[A-Za-z0-9_.-]+"


rule sph_run:
    wildcard_constraints:
        run=_NOT_BATCHED,
    input:
        scene="results/{campaign}/sph/{run}/scene.yaml",
        motion="results/{campaign}/sph/{run}/motion.csv",
    output:
        probes="results/{campaign}/sph/{run}/probes.nc",
    params:
        spec=run_spec,
    threads: 1
    resources:
        mem_mb=4000,
        gpu=1,
        runtime=600,
    log:
        "results/{campaign}/logs/sph/{run}.log",
    conda:
        "../envs/sloshing.yaml"
    script:
        "../scripts/run_sph.py"


for _batch, _runs in _SPH_BATCHES.items():

    rule:
        name:
            f"sph_batch_{_batch}"
        input:
            scenes=[f"results/{CAMPAIGN}/sph/{r}/scene.yaml" for r in _runs],
            motions=[f"results/{CAMPAIGN}/sph/{r}/motion.csv" for r in _runs],
        output:
            probes=[f"results/{CAMPAIGN}/sph/{r}/probes.nc" for r in _runs],
        params:
            batch=_batch,
            names=list(_runs),
            specs=[CAMPAIGNS[CAMPAIGN]["runs"][r] for r in _runs],
        threads: 1
        resources:
            mem_mb=8000,
            gpu=1,
            runtime=600,
        log:
            f"results/{CAMPAIGN}/logs/sph/batch-{_batch}.log",
        conda:
            "../envs/sloshing.yaml"
        script:
            "../scripts/run_sph_batch.py"


rule sph_all:
    """Every SPH run of the active campaign (batches included): the GPU half of a campaign, e.g. on a GPU box
    whose results/<campaign>/sph/ then travel to the CPU box (README, "A GPU box and a CPU box")."""
    input:
        [f"results/{CAMPAIGN}/sph/{r}/probes.nc" for r, spec in CAMPAIGNS[CAMPAIGN]["runs"].items()
         if spec["solver"] == "sph"],

# A SLURM cluster through Snakemake's executor plugin (pip install snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --config campaign=paper
# SPH runs ask for one GPU; interFoam runs for MPI ranks on CPU nodes. Adjust partitions to your site.
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true
show-failed-logs: true
default-resources:
  mem_mb: 4000
  runtime: 120
  slurm_partition: cpu
set-threads:
  openfoam_run: 16
set-resources:
  openfoam_run:
    mem_mb: 16000
    runtime: 1440
    tasks: 16
  sph_run:
    mem_mb: 16000
    runtime: 240
    slurm_partition: gpu
    gpu: 1
    gres: "gpu:1"
  # one job per sph_batches entry (workflow/rules/solvers.smk): several runs side by side on one GPU
  sph_batch_gpu-2d-coarse: &gpu_batch
    mem_mb: 16000
    runtime: 480
    slurm_partition: gpu
    gpu: 1
    gres: "gpu:1"
  sph_batch_gpu-2d-cs: *gpu_batch
  sph_batch_gpu-2d-fine: *gpu_batch
  sph_batch_gpu-2d-fine-air: *gpu_batch
  sph_batch_gpu-2d-mokos: *gpu_batch
  sph_batch_hard-2d: *gpu_batch

# Snakemake 7.21 (Debian 12) on a Slurm cluster, its built-in executor:
#   snakemake --profile workflow/profiles/slurm --config sessions=data/sessions out=runs/workflow
# Each job is one sbatch with the rule's threads (--cpus-per-task), mem_mb
# (--mem) and runtime in minutes (--time); the figures are docs/workflow.md's
# measurements with a margin. Run from a login node in the checkout, on a
# file system the compute nodes share.
slurm: true
jobs: 100
# A shared file system can show a job's outputs on the login node late.
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
default-resources:
  - mem_mb=1000
  - runtime=15
  # Uncomment and fill in where the cluster needs them (sbatch --account, --partition):
  # - slurm_account=LAB
  # - slurm_partition=PARTITION
set-threads:
  - fit=8
  - sweep_points=4
set-resources:
  - track:mem_mb=2000
  - track:runtime=30
  - reconstruct:mem_mb=2000
  - reconstruct:runtime=30
  - simulate:mem_mb=1000
  - simulate:runtime=15
  - compare:mem_mb=1000
  - compare:runtime=15
  - fit:mem_mb=4000
  - fit:runtime=240
  - sweep_points:mem_mb=1000
  - sweep_points:runtime=60

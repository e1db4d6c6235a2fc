#!/bin/bash
# The thesis's chapter 3 sweep on a Slurm cluster (docs/cluster.md): one MPI rank per node, each
# running as many runs at once as it has cores; rank 0 hands out the runs and writes sweep.h5.
#
#   sbatch cases/chapter3/slurm_sweep.sh                 # from the checkout, on a shared filesystem
#   sbatch --nodes=8 cases/chapter3/slurm_sweep.sh --seeds 3
#
# Arguments go to `mushy sweep`. Killed at the time limit, the same command submitted again
# reuses every finished run and resumes the others from their checkpoints (same --out).
#SBATCH --job-name=mushy-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=12:00:00
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail

# The checkout and the results must be on a filesystem every node sees (home, /scratch):
# each run's folder is written on the node that runs it and read by rank 0.
root="${MUSHY_ROOT:-$SLURM_SUBMIT_DIR}"
mushy="${MUSHY_BIN:-$root/build/bin/mushy}"
out="${MUSHY_OUT:-$root/results/thesis_study_sweep}"

# srun starts the ranks; Debian's Open MPI takes them over PMIx. Without PMIx support in Slurm:
#   mpirun --map-by ppr:1:node --bind-to none "$mushy" sweep ...
srun --mpi=pmix --cpu-bind=cores "$mushy" sweep "$root/cases/chapter3/thesis_study.sweep.toml" \
  --out "$out" "$@"

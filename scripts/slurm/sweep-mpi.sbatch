#!/bin/bash
# A crossdyn sweep as one MPI job: srun starts one rank per task and the
# ranks share the cases through crossdyn's work queue (rank 0 hands them
# out, largest expected cost first, and runs cases itself); rank 0 writes
# the index (docs/sweeps.md, "Slurm"). Resubmitting the same job continues
# a sweep that was cut off: done cases are skipped.
#
#   sbatch --ntasks=64 --export=ALL,SWEEP=SWEEP.ini,OUT=DIR scripts/slurm/sweep-mpi.sbatch
#
# crossdyn must be built against the cluster's MPI (CMake finds it; the
# Debian build uses Open MPI). srun needs Slurm's PMI for that MPI
# (--mpi=pmix for Open MPI 4 built with PMIx; `srun --mpi=list`); or
# replace the srun line by `mpirun crossdyn sweep ...`. Environment:
#   SWEEP, OUT (required), CROSSDYN (default crossdyn), SRUN_MPI (pmix)
#SBATCH --job-name=crossdyn-sweep-mpi
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --output=slurm-%j.out
set -euo pipefail
: "${SWEEP:?set SWEEP=the sweep file}" "${OUT:?set OUT=the sweep directory}"
bin=${CROSSDYN:-crossdyn}
export OMP_NUM_THREADS=1
exec srun --mpi="${SRUN_MPI:-pmix}" "$bin" sweep "$SWEEP" -o "$OUT"

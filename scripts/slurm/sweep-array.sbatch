#!/bin/bash
# A crossdyn sweep as a Slurm job array: one case per array task, one core
# per task (docs/sweeps.md, "Slurm"). Submit with the array size from
# `crossdyn sweep SWEEP.ini --list` (cases 0 .. N-1) and, as a second job
# after it, the index:
#
#   N=$(crossdyn sweep SWEEP.ini --list | grep -vc '^#')
#   jid=$(sbatch --parsable --array=0-$((N-1))%200 \
#           --export=ALL,SWEEP=SWEEP.ini,OUT=DIR scripts/slurm/sweep-array.sbatch)
#   sbatch --dependency=afterany:$jid --export=ALL,SWEEP=SWEEP.ini,OUT=DIR,INDEX=1 \
#          scripts/slurm/sweep-array.sbatch
#
# (%200: at most 200 tasks at once, the array throttle.) A task whose case
# file is complete does nothing, so resubmitting the same array reruns only
# the cases that failed or were cut off (time limit, node failure). Each
# task's own exit status is the case's (0 done, 3 solver failure, ...); the
# index job exits 5 when some cases are not done. Environment:
#   SWEEP     the sweep file (required)
#   OUT       the sweep's directory (required)
#   CROSSDYN  the program (default: crossdyn on PATH)
#   INDEX=1   write OUT/index.csv and OUT/index.h5 instead of a case
#SBATCH --job-name=crossdyn-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${SWEEP:?set SWEEP=the sweep file}" "${OUT:?set OUT=the sweep directory}"
bin=${CROSSDYN:-crossdyn}
export OMP_NUM_THREADS=1
if [ "${INDEX:-0}" = 1 ]; then
  exec "$bin" sweep "$SWEEP" -o "$OUT" --index
fi
exec "$bin" sweep "$SWEEP" -o "$OUT" --case "${SLURM_ARRAY_TASK_ID:?not an array task}" --quiet

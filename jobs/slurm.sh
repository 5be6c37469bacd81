#!/bin/bash
# parsph on a Slurm cluster: one MPI rank per socket, numba threads inside each rank.
# Slurm sends SIGUSR1 to every task 5 minutes before the time limit (--signal); parsph then
# finishes its step, writes a checkpoint and exits with status 4, and this script requeues
# itself so that the next allocation continues from the latest checkpoint.
#
#   sbatch jobs/slurm.sh                      (edit the lines marked EDIT first)
#SBATCH --job-name=parsph-dam-break
#SBATCH --nodes=2                             # EDIT: nodes
#SBATCH --ntasks-per-node=2                   # EDIT: ranks per node (one per socket)
#SBATCH --cpus-per-task=16                    # EDIT: cores per socket -> numba threads
#SBATCH --time=12:00:00                       # EDIT: wall-time limit
#SBATCH --signal=USR1@300                     # SIGUSR1 to every task 300 s before the limit
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=parsph-%j.log

set -u
CASE=${CASE:-dam_break}                                   # EDIT: case and parameters
ARGS=${ARGS:-"--set dx=0.0183 --t-end 6 --output-every 0.05 --checkpoint-every 0.1"}
OUT=${OUT:-output/$CASE}
REPO=${REPO:-$SLURM_SUBMIT_DIR}

# EDIT: your site's modules for Open MPI and parallel HDF5 (h5py must be built against them:
# see scripts/bootstrap.sh), or activate the environment made by `make bootstrap`.
# module load openmpi hdf5-mpi
source "$REPO/.venv/bin/activate"
export NUMBA_NUM_THREADS=$SLURM_CPUS_PER_TASK
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$REPO/.numba-cache}

RESTART=()
if compgen -G "$OUT/checkpoints/*.h5" >/dev/null; then
    RESTART=(--restart latest)
fi

srun --kill-on-bad-exit=1 python -m parsph "$CASE" $ARGS --out "$OUT" "${RESTART[@]}"
STATUS=$?

if [[ $STATUS -eq 4 ]]; then
    echo "parsph: stopped at a checkpoint; requeueing to continue"
    scontrol requeue "$SLURM_JOB_ID"
fi
exit $STATUS

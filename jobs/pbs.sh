#!/bin/bash
# parsph on a PBS Pro / Torque cluster. PBS has no "signal before the limit" option, so
# this script sends SIGUSR1 to mpirun itself shortly before the wall-time limit (mpirun
# forwards SIGUSR1 to every rank; SIGTERM to mpirun would kill them at once). parsph then
# writes a checkpoint and exits with status 4, and the script resubmits itself.
#
#   qsub jobs/pbs.sh                          (edit the lines marked EDIT first)
#PBS -N parsph-dam-break
#PBS -l select=2:ncpus=32:mpiprocs=2          # EDIT: nodes, cores, ranks per node
#PBS -l walltime=12:00:00                     # EDIT: wall-time limit (keep LIMIT_S in step)
#PBS -j oe

set -u
cd "${PBS_O_WORKDIR:-.}"
CASE=${CASE:-dam_break}                                   # EDIT: case and parameters
ARGS=${ARGS:-"--set dx=0.0183 --t-end 6 --output-every 0.05 --checkpoint-every 0.1"}
OUT=${OUT:-output/$CASE}
LIMIT_S=${LIMIT_S:-43200}                                 # EDIT: the walltime in seconds
MARGIN_S=${MARGIN_S:-300}
RANKS=$(wc -l < "$PBS_NODEFILE")

# EDIT: modules for Open MPI and parallel HDF5, or the environment of `make bootstrap`.
# module load openmpi hdf5-mpi
source .venv/bin/activate
export NUMBA_NUM_THREADS=${NUMBA_NUM_THREADS:-16}         # EDIT: cores per rank

RESTART=()
if compgen -G "$OUT/checkpoints/*.h5" >/dev/null; then
    RESTART=(--restart latest)
fi

mpirun -n "$RANKS" --hostfile "$PBS_NODEFILE" -x NUMBA_NUM_THREADS \
    python -m parsph "$CASE" $ARGS --out "$OUT" "${RESTART[@]}" &
PID=$!
( sleep $((LIMIT_S - MARGIN_S)) && kill -USR1 "$PID" 2>/dev/null ) &
TIMER=$!
wait "$PID"; STATUS=$?
kill "$TIMER" 2>/dev/null

if [[ $STATUS -eq 4 ]]; then
    echo "parsph: stopped at a checkpoint; resubmitting to continue"
    qsub -v CASE="$CASE",ARGS="$ARGS",OUT="$OUT" "$0"
fi
exit $STATUS

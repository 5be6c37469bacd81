#!/bin/bash
# parsph on a PBS Pro / OpenPBS cluster, chained across wall-time limits (see jobs/README.md).
#
#   bash jobs/pbs.sh         submit: edit the settings below first, or give them in the
#                            environment (NODES=4 OUT=runs/a bash jobs/pbs.sh)
#
# The same chain as jobs/slurm.sh (jobs/chain.sh): the script submits itself, once per
# allocation; each allocation first submits its successor (-W depend=afterany on itself),
# then runs parsph on every rank with mpirun. PBS has no "signal before the limit": the
# script sends SIGUSR1 to mpirun SIGNAL_LEAD seconds before WALLTIME, and mpirun forwards it
# to every rank (SIGTERM to mpirun, as PBS sends at the limit, kills the ranks at once);
# parsph finishes its step, writes a checkpoint and exits with status 4, and the successor
# continues with --restart latest. When the run is done or fails, the successor is deleted.
# An allocation killed at its limit leaves the successor to go on from the last periodic
# checkpoint (--checkpoint-every). OUT/chain.log: a line for each start and end of an
# allocation; OUT/pbs-JOBID.log: its output. `qdel` of the running and the queued job (both
# named JOB_NAME) stops the chain.

# --- settings ------------------------------------------------------------------------------
CASE=${CASE:-dam_break}                 # a case name (python -m parsph --list) or case file
ARGS=${ARGS:-"--set dx=0.0183 --t-end 6 --output-every 0.05 --checkpoint-every 0.1"}
OUT=${OUT:-output/$CASE}                # output directory, on a file system all nodes see
NODES=${NODES:-2}                       # nodes of each allocation
RANKS_PER_NODE=${RANKS_PER_NODE:-2}     # MPI ranks per node (one per socket to start with)
THREADS=${THREADS:-16}                  # numba threads per rank: the cores of each rank
WALLTIME=${WALLTIME:-12:00:00}          # time limit of each allocation, HH:MM:SS
SIGNAL_LEAD=${SIGNAL_LEAD:-300}         # SIGUSR1 to the ranks this many s before it (0: none)
QSUB_OPTS=${QSUB_OPTS:-}                # more qsub options: "-q workq -A project"
JOB_NAME=${JOB_NAME:-parsph}
# Less often changed: the repository and its environment (VENV="" for modules alone), a
# command put before `python -m parsph` on each rank, the numba cache (empty:
# ${TMPDIR:-/tmp}/parsph-numba-USER, local to each node), the resource request (empty:
# select=NODES:ncpus=RANKS_PER_NODE*THREADS:mpiprocs=RANKS_PER_NODE, one chunk per node).
REPO=${REPO:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
VENV=${VENV-$REPO/.venv}
LAUNCHER=${LAUNCHER:-}
NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-}
SELECT=${SELECT:-}
# -------------------------------------------------------------------------------------------

set -u -o pipefail
SCHEDULER_SETTINGS=(QSUB_OPTS SELECT)
if [[ -n ${PARSPH_CHAIN:-} ]]; then  # an allocation: the settings of the first submission
    # shellcheck source=/dev/null
    source "$PARSPH_CHAIN" || exit 2
fi
# shellcheck source=jobs/chain.sh
source "$REPO/jobs/chain.sh" || exit 2

seconds() {  # [[HH:]MM:]SS -> seconds
    local s=0 part parts
    IFS=: read -ra parts <<<"$1"
    for part in "${parts[@]}"; do
        s=$((s * 60 + 10#$part))
    done
    echo "$s"
}

submit() {  # submit [AFTER]: an allocation of the chain, started once job AFTER has ended
    local opts=(-N "$JOB_NAME" -l "walltime=$WALLTIME" -r n -j oe -o "$OUT/pbs.log"
                -v "PARSPH_CHAIN=$OUT/chain.settings")
    if [[ -n $SELECT ]]; then
        opts+=(-l "$SELECT")
    else  # PBS Pro: one chunk per node
        opts+=(-l "select=$NODES:ncpus=$((RANKS_PER_NODE * THREADS)):mpiprocs=$RANKS_PER_NODE"
               -l place=scatter)
    fi
    [[ -n $1 ]] && opts+=(-W "depend=afterany:$1")
    local extra=()
    read -ra extra <<<"$QSUB_OPTS"
    qsub "${opts[@]}" "${extra[@]}" "$SCRIPT"
}
cancel() { qdel "$1"; }
alive() {  # queued, running or exiting (not finished: F in PBS Pro, C in Torque)
    local state
    state=$(qstat -f "$1" 2>/dev/null | awk '$1 == "job_state" {print $3}')
    [[ -n $state && $state != [CF] ]]
}
launch() {
    # one rank per RANKS_PER_NODE slot of each node, each bound to THREADS cores; the
    # environment the ranks need passed on (-x) where it is set
    local pass=() v
    for v in PATH LD_LIBRARY_PATH PYTHONPATH VIRTUAL_ENV NUMBA_NUM_THREADS NUMBA_CACHE_DIR \
        PARSPH_ALLOCATION HDF5_USE_FILE_LOCKING; do
        [[ -n ${!v+set} ]] && pass+=(-x "$v")
    done
    mpirun -n "$((NODES * RANKS_PER_NODE))" --hostfile "$PBS_NODEFILE" \
        --map-by "ppr:$RANKS_PER_NODE:node:PE=$THREADS" --bind-to core --report-bindings \
        "${pass[@]}" "$@" &
    local pid=$!
    if ((SIGNAL_LEAD > 0)); then  # SIGUSR1 SIGNAL_LEAD s before the limit (SECONDS: since start)
        (sleep $(($(seconds "$WALLTIME") - SIGNAL_LEAD - SECONDS)) && kill -USR1 "$pid") &
    fi
    local timer=$! status
    wait "$pid"
    status=$?
    ((SIGNAL_LEAD > 0)) && kill "$timer" 2>/dev/null
    return "$status"
}

if [[ -z ${PARSPH_CHAIN:-} ]]; then  # the submission
    if [[ ${PBS_ENVIRONMENT:-} == PBS_BATCH ]]; then
        say "this script submits itself: run 'bash jobs/pbs.sh', not qsub"
        exit 2
    fi
    SCRIPT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")
    WORKDIR=$PWD
    chain_submit_first
fi

# --- an allocation of the chain -----------------------------------------------------------
JOB=$PBS_JOBID
cd "$WORKDIR" || exit 2
exec >>"$OUT/pbs-$JOB.log" 2>&1
chain_begin
# EDIT: your site's modules for Open MPI and parallel HDF5 (h5py must be built against them:
# see scripts/bootstrap.sh); where the file system refuses locks, parsph says so: then
# export HDF5_USE_FILE_LOCKING=FALSE here.
# module load openmpi hdf5-mpi
chain_environment
chain_run
chain_end

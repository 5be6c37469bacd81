#!/bin/bash
# parsph on a Slurm cluster, chained across wall-time limits (see jobs/README.md).
#
#   bash jobs/slurm.sh       submit: edit the settings below first, or give them in the
#                            environment (NODES=4 OUT=runs/a bash jobs/slurm.sh)
#
# The script submits itself, once per allocation. Each allocation first submits its
# successor (--dependency=afterany on itself), then runs parsph on every rank with srun.
# Slurm sends SIGUSR1 to every rank SIGNAL_LEAD to SIGNAL_LEAD + 30 seconds before the time
# limit; parsph finishes its step, writes a checkpoint and exits with status 4, and the
# successor continues with --restart latest. When the run is done or fails, the successor is
# cancelled. An allocation killed at its limit without a final checkpoint (no signal, or a
# write too slow) leaves the successor to go on from the last periodic one
# (--checkpoint-every). OUT/chain.log: a line for each start and end of an allocation;
# OUT/slurm-JOBID.log: its output. `scancel --name=JOB_NAME` stops the chain.

# --- settings ------------------------------------------------------------------------------
CASE=${CASE:-dam_break}                 # a case name (python -m parsph --list) or case file
ARGS=${ARGS:-"--set dx=0.0183 --t-end 6 --output-every 0.05 --checkpoint-every 0.1"}
OUT=${OUT:-output/$CASE}                # output directory, on a file system all nodes see
NODES=${NODES:-2}                       # nodes of each allocation
RANKS_PER_NODE=${RANKS_PER_NODE:-2}     # MPI ranks per node (one per socket to start with)
THREADS=${THREADS:-16}                  # numba threads per rank: the cores of each rank
WALLTIME=${WALLTIME:-12:00:00}          # time limit of each allocation
SIGNAL_LEAD=${SIGNAL_LEAD:-300}         # SIGUSR1 to the ranks this many s before it (0: none)
SBATCH_OPTS=${SBATCH_OPTS:-}            # more sbatch options: "--partition=x --account=y"
JOB_NAME=${JOB_NAME:-parsph}
# Less often changed: the repository and its environment (VENV="" for modules alone), a
# command put before `python -m parsph` on each rank (the tests use one), the numba cache
# (empty: ${TMPDIR:-/tmp}/parsph-numba-USER, local to each node).
REPO=${REPO:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
VENV=${VENV-$REPO/.venv}
LAUNCHER=${LAUNCHER:-}
NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-}
# -------------------------------------------------------------------------------------------

set -u -o pipefail
SCHEDULER_SETTINGS=(SBATCH_OPTS)
if [[ -n ${PARSPH_CHAIN:-} ]]; then  # an allocation: the settings of the first submission
    # shellcheck source=/dev/null
    source "$PARSPH_CHAIN" || exit 2
fi
# shellcheck source=jobs/chain.sh
source "$REPO/jobs/chain.sh" || exit 2

submit() {  # submit [AFTER]: an allocation of the chain, started once job AFTER has ended
    local opts=(--parsable --job-name="$JOB_NAME" --nodes="$NODES"
                --ntasks-per-node="$RANKS_PER_NODE" --cpus-per-task="$THREADS"
                --time="$WALLTIME" --no-requeue --chdir="$WORKDIR"
                --output="$OUT/slurm-%j.log" --export="ALL,PARSPH_CHAIN=$OUT/chain.settings")
    # to the ranks (every process of the job steps), not to the batch shell (B:)
    ((SIGNAL_LEAD > 0)) && opts+=(--signal="USR1@$SIGNAL_LEAD")
    [[ -n $1 ]] && opts+=(--dependency="afterany:$1")
    local extra=() clean=() v
    read -ra extra <<<"$SBATCH_OPTS"
    # this job's own SLURM_* variables (SLURM_NTASKS, ...) must not reach the next one
    for v in $(compgen -e SLURM_); do
        [[ $v == SLURM_CONF ]] || clean+=(-u "$v")
    done
    env "${clean[@]}" sbatch "${opts[@]}" "${extra[@]}" "$SCRIPT" | cut -d';' -f1
}
cancel() { scancel "$1"; }
alive() { [[ -n $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; }
launch() {
    # exit status 4 is a clean stop: no --kill-on-bad-exit, which kills the ranks still
    # writing when the first one leaves (srun then returns a signal's status); --wait ends
    # a step two minutes after its first rank left, should the others hang
    srun --kill-on-bad-exit=0 --wait=120 --nodes="$NODES" --ntasks-per-node="$RANKS_PER_NODE" \
        --cpus-per-task="$THREADS" "$@"
}

if [[ -z ${PARSPH_CHAIN:-} ]]; then  # the submission
    if [[ -n ${SLURM_JOB_ID:-} && ${BASH_SOURCE[0]} == */slurm_script ]]; then
        say "this script submits itself: run 'bash jobs/slurm.sh', not sbatch"
        exit 2
    fi
    SCRIPT=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")
    WORKDIR=$PWD
    chain_submit_first
fi

# --- an allocation of the chain -----------------------------------------------------------
JOB=$SLURM_JOB_ID
chain_begin
# EDIT: your site's modules for Open MPI and parallel HDF5 (h5py must be built against them:
# see scripts/bootstrap.sh); where the file system refuses locks, parsph says so: then
# export HDF5_USE_FILE_LOCKING=FALSE here.
# module load openmpi hdf5-mpi
chain_environment
# since Slurm 22.05, srun does not take --cpus-per-task from the allocation (launch passes
# it; this is for any other srun): without it a binding task plugin would put all the
# threads of a rank on one CPU
export SRUN_CPUS_PER_TASK=$THREADS
chain_run
chain_end

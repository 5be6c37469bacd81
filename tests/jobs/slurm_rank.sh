#!/bin/bash
# LAUNCHER of jobs/slurm.sh in tests/jobs/test_slurm.py: runs its arguments (python -m parsph
# ...) on one rank, and makes the ranks behave as on a big cluster:
# - rank 1 leaves LATE_S seconds after the others when parsph stops at a checkpoint (exit 4),
#   as ranks do where a checkpoint write or the shutdown takes long;
# - in allocation DEAF_AT of the chain (PARSPH_ALLOCATION, set by the job script) the ranks
#   block SIGUSR1 and SIGTERM, as a run that cannot stop in time: Slurm kills it at the time
#   limit, and the next allocation has the last periodic checkpoint to go on from;
# - in allocation FINAL_AT the run ends soon: --t-end becomes the next point of the
#   checkpoint grid after the checkpoint it continues from (where the uninterrupted run of
#   the test has a checkpoint too), so that the chain has as many allocations whatever the
#   speed of the machine.
# Slurm signals every process of a step, this shell too: the signals are for parsph alone.
trap '' USR1 TERM
args=("$@")
if [[ ${PARSPH_ALLOCATION:-} == "${FINAL_AT:-none}" ]]; then
    out='' every=''
    for ((i = 0; i < ${#args[@]} - 1; i++)); do
        [[ ${args[i]} == --out ]] && out=${args[i + 1]}
        [[ ${args[i]} == --checkpoint-every ]] && every=${args[i + 1]}
    done
    t_end=$(python -c 'import glob, math, sys, h5py
out, every = sys.argv[1], float(sys.argv[2])
with h5py.File(sorted(glob.glob(out + "/checkpoints/*.h5"))[-1], "r") as f:
    t = float(f.attrs["time"])
print(repr((math.floor(t / every + 1e-9) + 1) * every))' "$out" "$every") || exit 3
    for ((i = 0; i < ${#args[@]} - 1; i++)); do
        [[ ${args[i]} == --t-end ]] && args[i + 1]=$t_end
    done
    [[ ${SLURM_PROCID} == 0 ]] && echo "final allocation: --t-end $t_end" >&2
fi
if [[ ${PARSPH_ALLOCATION:-} == "${DEAF_AT:-none}" ]]; then
    echo "rank ${SLURM_PROCID}: SIGUSR1 and SIGTERM blocked in this allocation" >&2
    python -c 'import os, signal, sys
signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGUSR1, signal.SIGTERM})
os.execvp(sys.argv[1], sys.argv[1:])' "${args[@]}"
else
    "${args[@]}"
fi
status=$?
if [[ ${SLURM_PROCID} == 1 && $status == 4 ]]; then
    echo "rank 1: leaving ${LATE_S:-5} s after the others" >&2
    sleep "${LATE_S:-5}"
fi
exit $status

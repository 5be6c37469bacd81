#!/usr/bin/env bash
# Run a command under mpirun with only rank 0's output shown (the others' exit status still
# counts): keeps the pytest summary of an MPI run readable.
if [[ "${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}" != 0 ]]; then
    exec "$@" >/dev/null 2>&1
fi
exec "$@"

#!/usr/bin/env bash
# Bootstrap parsph on a Debian machine: system MPI/HDF5, a .venv in the repository root,
# h5py built from source against parallel HDF5, parsph itself (editable, with the test
# and plot extras), and Debian's ParaView (optional: reader tests and the demo's 3-D view).
# Every step is skipped when its result is already there, so a second call takes about a
# second.
#
# Usage: scripts/bootstrap.sh            (from anywhere; acts on the repository it lives in)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$root/.venv"
py="$venv/bin/python"
debs=(openmpi-bin libopenmpi-dev libhdf5-openmpi-dev pkg-config)

say() { printf 'bootstrap: %s\n' "$*" >&2; }

# missing_debs PKG...: the packages among PKG that are not installed, into the array `missing`
missing_debs() {
    missing=()
    local d
    for d in "$@"; do
        dpkg-query -W -f='${Status}' "$d" 2>/dev/null | grep -q "install ok installed" || missing+=("$d")
    done
}

# optional_debs "WHAT THEY ARE FOR" "WHAT SKIPS WITHOUT THEM" PKG...: install them (as root,
# without recommends) or say how; a failure is reported and the bootstrap goes on.
optional_debs() {
    local why=$1 without=$2
    shift 2
    missing_debs "$@"
    ((${#missing[@]})) || return 0
    if [[ $(id -u) -eq 0 ]]; then
        say "installing $why: ${missing[*]}"
        export DEBIAN_FRONTEND=noninteractive
        { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" \
            >/dev/null; } || say "could not install ${missing[*]}: going on without them"
    else
        say "optional Debian packages missing ($without): ${missing[*]}"
        say "run: sudo apt-get install -y --no-install-recommends ${missing[*]}"
    fi
}

# 1. Debian packages.
missing_debs "${debs[@]}"
if ((${#missing[@]})); then
    if [[ $(id -u) -eq 0 ]]; then
        say "installing Debian packages: ${missing[*]}"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq "${missing[@]}" >/dev/null
    else
        say "missing Debian packages: ${missing[*]}"
        say "run: sudo apt-get install -y ${missing[*]}"
        exit 1
    fi
fi

# 2. The virtual environment.
if [[ ! -x "$py" ]]; then
    say "creating $venv"
    python3 -m venv "$venv"
    "$py" -m pip install -q --upgrade pip
fi

# 3. h5py against parallel HDF5 (built once; the wheel stays in pip's cache).
if ! "$py" -c 'import h5py, sys; sys.exit(0 if h5py.get_config().mpi else 1)' 2>/dev/null; then
    say "building h5py against parallel HDF5 (a few minutes the first time)"
    "$py" -m pip install -q --upgrade "numpy>=1.24" "mpi4py>=3.1" "cython>=3" pkgconfig "setuptools>=77" wheel
    CC=mpicc HDF5_MPI=ON HDF5_PKGCONFIG_NAME=hdf5-openmpi CFLAGS="-g0 -O2" \
        "$py" -m pip install -q --no-build-isolation --no-binary=h5py --force-reinstall --no-deps h5py
    "$py" -c 'import h5py, sys; sys.exit(0 if h5py.get_config().mpi else 1)' \
        || { say "h5py was built without MPI support"; exit 1; }
fi

# 4. parsph itself, re-installed only when pyproject.toml changes.
stamp="$venv/.parsph-installed"
want=$(sha256sum "$root/pyproject.toml" | cut -d' ' -f1)
if [[ ! -f "$stamp" || $(cat "$stamp") != "$want" ]] || ! "$py" -c 'import parsph' 2>/dev/null; then
    say "installing parsph (editable, with test and plot extras)"
    "$py" -m pip install -q -e "${root}[test,plots]"
    echo "$want" >"$stamp"
fi

# 5. ParaView 5.11 (Debian's: its Xdmf3 and XDMF readers test the XDMF sidecar, pvbatch draws
#    the demo's 3-D view) and Xvfb for pvbatch to draw on without a display; without
#    recommends: about 190 packages, 1.1 GB, a minute and a half. Optional: the tests that
#    need it skip and `make demo` leaves the view out when it is missing.
optional_debs "ParaView for the XDMF reader tests and the 3-D view" \
    "XDMF reader tests skip, no 3-D view" paraview python3-paraview xvfb

# 6. Slurm 22.05 and munge (Debian's: tests/jobs/test_slurm.py runs jobs/slurm.sh under a
#    single-node Slurm that it starts and stops itself) and shellcheck (the job scripts are
#    checked with it); without recommends: 7 packages on this image, 31 MB, well under a minute.
#    Optional: the tests that need them skip when they are missing.
optional_debs "Slurm and shellcheck for the job-script tests" \
    "the Slurm and shellcheck tests skip" slurmctld slurmd slurm-client munge shellcheck

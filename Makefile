# parsph: the two commands of the README, and their pieces.
#   make demo   run the main job (the 3-D dam break on 2 ranks to t = 1 s), bootstrapping what is missing
#   make test   run the test suite (serial, validation, and MPI on 2, 3 and 4 ranks)
PY      := .venv/bin/python
MPIRUN  := mpirun --oversubscribe
export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1
export OMPI_MCA_btl_vader_single_copy_mechanism := none
export NUMBA_NUM_THREADS ?= 1

.PHONY: bootstrap demo test test-serial test-mpi test-slurm bench clean

bootstrap:
	@bash scripts/bootstrap.sh

demo: bootstrap
	$(MPIRUN) -n 2 $(PY) -m parsph dam_break --t-end 1.0 --out output/dam_break --balance-cost work --progress-every 20
	$(PY) -m parsph.post dam_break output/dam_break > output/dam_break/metrics.txt
	@if $(PY) -c 'from parsph.post.view import check; check()' 2>/dev/null; then \
	    $(PY) -m parsph.post view output/dam_break --time 0.6; \
	else echo "no ParaView pvbatch (or no display/Xvfb): the 3-D view view_0.6s.png is left out"; fi
	@echo "demo output: output/dam_break (open dam_break.xdmf in ParaView); figures:"
	@echo "  output/dam_break/heights.png pressures.png side_view.png metrics.json view_0.6s.png"

test-serial: bootstrap
	$(PY) -m pytest -q --color=no -p no:cacheprovider tests/unit tests/validation tests/jobs

test-mpi: bootstrap
	$(MPIRUN) -n 2 scripts/rank0-output.sh $(PY) -m pytest -q --color=no -p no:cacheprovider --with-mpi tests/mpi
	$(MPIRUN) -n 3 scripts/rank0-output.sh $(PY) -m pytest -q --color=no -p no:cacheprovider --with-mpi tests/mpi
	$(MPIRUN) -n 4 scripts/rank0-output.sh $(PY) -m pytest -q --color=no -p no:cacheprovider --with-mpi tests/mpi

test: test-serial test-mpi

# jobs/slurm.sh under a single-node Slurm (part of test-serial; about 3 minutes)
test-slurm: bootstrap
	$(PY) -m pytest -q --color=no -p no:cacheprovider tests/jobs/test_slurm.py

bench: bootstrap
	$(PY) -m parsph.bench --particles 100000 --steps 20

clean:
	rm -rf output .pytest_cache
